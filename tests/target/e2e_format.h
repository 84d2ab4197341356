/*
 * e2e_format.h - the end-to-end input of the target test and bench: a
 * short simulated stream, recorded on the host by gen_e2e.c, replayed on
 * the target through semihosting, and the host float32 build's result on
 * it (the reference the target must match). Fixed-size little-endian
 * records (host x86-64 and Cortex-M4 agree on this layout; the header
 * checks the sizes). e2e_feed() is THE driver loop: the host reference
 * and the target run exactly this code on exactly these records.
 */
#ifndef E2E_FORMAT_H
#define E2E_FORMAT_H

#include <stdint.h>
#include "sc_instance.h" /* the inspection header: looks inside sc_calib_t */

#define E2E_MAGIC 0x45324553u      /* "SE2E" */
#define E2E_REF_MAGIC 0x46455253u  /* "SREF" */
#define E2E_VERSION 1u

enum { E2E_IMU = 1, E2E_TEMP = 2 };

typedef struct {
    uint32_t magic, version, n_records, rec_size;
    uint32_t grade, seed, n_imu, n_temp;
    /* the stream's description (imu_config_t), as float32 bit patterns */
    float sample_rate_hz, dtheta_lsb, dtheta_lsb_lo, dv_lsb;
    float temp_lsb_c, latitude_rad, gravity, t_ref_c;
} e2e_header_t;

typedef struct {
    uint32_t type;          /* E2E_IMU or E2E_TEMP */
    int32_t seq;
    int64_t utime;          /* us */
    int32_t a[3];           /* IMU: dtheta counts; TEMP: counts of accel x, y, z */
    int32_t b[3];           /* IMU: dv counts;     TEMP: counts of gyro x, y, z */
    uint32_t status;        /* IMU status bits / temperature invalid mask */
    uint32_t pad;
} e2e_rec_t;

/* What a run returned, call by call. */
typedef struct {
    uint32_t imu_ok, imu_rejected, imu_error;
    uint32_t temp_ok, temp_rejected, temp_error;
    uint32_t steps, step_errors;
} e2e_tally_t;

typedef struct {
    uint32_t magic, version, n_params, phase;
    uint32_t rec_size, ref_size, n_states, pad;
    sc_counters_t cnt;
    e2e_tally_t tally;
    float duration_s;
    float value[SC_N_PARAMS];   /* SI */
    float sigma[SC_N_PARAMS];
    float sigma0[SC_N_PARAMS];
    float truth[SC_N_PARAMS];   /* the simulator's truth, SI */
    float att_sigma_rad[3];
} e2e_ref_t;

/* The configuration both sides use: the grade's defaults with the
 * stream's description, as run_sim does. */
static inline sc_status_t e2e_config(const e2e_header_t *h, sc_config_t *c)
{
    sc_status_t st = sc_config_default(c, (sc_grade_t)h->grade);
    if (st != SC_OK) {
        return st;
    }
    c->sample_rate_hz = h->sample_rate_hz;
    c->dtheta_lsb = h->dtheta_lsb;
    c->dtheta_lsb_lo = h->dtheta_lsb_lo;
    c->dv_lsb = h->dv_lsb;
    c->temp_lsb_c = h->temp_lsb_c;
    c->latitude_rad = h->latitude_rad;
    c->gravity = h->gravity;
    c->t_ref_c = h->t_ref_c;
    return SC_OK;
}

/* A measuring wrapper around each library call (the target defines it to
 * count instructions and stack; the host does not). kind: E2E_CALL_*. */
#ifndef E2E_CALL
#define E2E_CALL(kind, c, stmt) stmt
#endif
enum { E2E_CALL_IMU = 0, E2E_CALL_STEP = 1, E2E_CALL_TEMP = 2 };

/* One record into the calibration, and the filter cycle when one is due
 * (the firmware's scheduler in its simplest form). */
static inline void e2e_feed(sc_calib_t *c, const e2e_rec_t *r, e2e_tally_t *t)
{
    sc_status_t st;
    if (r->type == E2E_IMU) {
        E2E_CALL(E2E_CALL_IMU, c, st = sc_push_imu(c, r->utime, r->seq, r->a, r->b, r->status));
        if (st == SC_OK) {
            t->imu_ok++;
        } else if (st == SC_E_REJECTED) {
            t->imu_rejected++;
        } else {
            t->imu_error++;
        }
        if (sc_pending(c)) {
            t->steps++;
            E2E_CALL(E2E_CALL_STEP, c, st = sc_step(c));
            if (st != SC_OK) {
                t->step_errors++;
            }
        }
    } else {
        const int16_t tc[6] = {(int16_t)r->a[0], (int16_t)r->a[1], (int16_t)r->a[2],
                               (int16_t)r->b[0], (int16_t)r->b[1], (int16_t)r->b[2]};
        E2E_CALL(E2E_CALL_TEMP, c, st = sc_push_temperature(c, r->utime, tc, r->status));
        if (st == SC_OK) {
            t->temp_ok++;
        } else if (st == SC_E_REJECTED) {
            t->temp_rejected++;
        } else {
            t->temp_error++;
        }
    }
}

#endif /* E2E_FORMAT_H */

/*
 * sc_calib.h - the public API of selfcal: calibrate an IMU on a rough
 * single-axis turntable with a horizontal axis, using no turntable data, in
 * one run while its temperature changes (docs/MODEL.md).
 *
 * Use (one sc_calib_t per unit, caller-allocated, no heap, no globals):
 *
 *     static sc_calib_t cal;                  // sizeof(sc_calib_t): sc_calib_sizeof()
 *     sc_config_t cfg;
 *     sc_config_default(&cfg, SC_GRADE_NAV);
 *     cfg.dtheta_lsb = 1e-7f; cfg.dv_lsb = 1e-6f; ...  // from the IMU's data sheet
 *     sc_init(&cal, &cfg);
 *     // IMU interrupt / task, every sample:
 *     sc_push_imu(&cal, utime_us, seq, dtheta_counts, dv_counts, status);
 *     // temperature task, every reading:
 *     sc_push_temperature(&cal, utime_us, temp_counts, invalid_mask);
 *     // the scheduler, whenever sc_pending(&cal) says a filter cycle is due:
 *     sc_step(&cal);
 *     // at the end (or at any time):
 *     sc_get_result(&cal, &result);           // estimates, sigmas, counters
 *
 * Cost (measured values: bench/baseline.txt, `make bench`): sc_push_imu
 * does intake, compensation, strapdown and the model's sums, O(1) per
 * sample; the sample that closes an interval (every filter_period_us) also
 * latches it and applies the feedback, O(n); a sample after a short gap
 * bridges up to max_bridge missing samples, each costing one sample.
 * sc_step runs the filter cycle (rows, structured time update, three
 * scalar updates, releases, health): O(n^2), n = SC_N_STATES.
 * sc_push_temperature is O(1). If the caller is late and the latch is
 * still full when the next interval would close, the open interval simply
 * grows (no data is lost; the late cycle is counted).
 *
 * One execution context per instance: sc_push_imu and sc_step both modify
 * it (the closing sample latches and applies feedback, a bridged gap
 * inflates the covariance), so sc_step must not be preempted by
 * sc_push_imu on the same instance. Queue samples in the driver's interrupt
 * and call both from one task (docs/FIRMWARE.md).
 *
 * Every function returns SC_OK or a negative sc_status_t. Bad input never
 * crashes and never corrupts the filter: it is rejected and counted in
 * sc_counters_t (sc_get_result).
 */
#ifndef SC_CALIB_H
#define SC_CALIB_H

#include <stdbool.h>
#include "sc_types.h"

/* status bits of an IMU sample (docs/INTERFACES.md imu_raw_t.status) */
#define SC_IMU_GYRO_SAT 0x1u
#define SC_IMU_ACC_SAT 0x2u
#define SC_IMU_FAULT 0x4u

/* Parameter groups (bit mask of sc_config_t.groups). A group that is not
 * estimated is held at its configured value (zero by default). */
#define SC_GROUP_ACC_BIAS 0x001u
#define SC_GROUP_ACC_GAMMA 0x002u
#define SC_GROUP_GYRO_BIAS 0x004u
#define SC_GROUP_GYRO_THETA 0x008u
#define SC_GROUP_ACC_BIAS_TC 0x010u
#define SC_GROUP_ACC_SCALE_TC 0x020u
#define SC_GROUP_GYRO_BIAS_TC 0x040u
#define SC_GROUP_GYRO_SCALE_TC 0x080u
#define SC_GROUP_GYRO_BIAS_TDOT 0x100u
#define SC_GROUP_GYRO_GSENS 0x200u
#define SC_GROUP_LEVER 0x400u
#define SC_GROUP_ALL 0x7FFu
/* the groups that need a temperature (its value or its rate) */
#define SC_GROUP_TEMPERATURE (SC_GROUP_ACC_BIAS_TC | SC_GROUP_ACC_SCALE_TC | SC_GROUP_GYRO_BIAS_TC \
                              | SC_GROUP_GYRO_SCALE_TC | SC_GROUP_GYRO_BIAS_TDOT)

/* How the unit moves, which decides where the interval measurement's model
 * (rotation about a fixed point) holds. TABLE: everywhere (a turntable, or
 * a unit at rest). HAND: only at rest (moved by a hand, which translates it
 * too): an interval is measured only when the rest detector saw the whole of
 * it at rest, else it only propagates (counted: sc_counters_t.moving). */
#define SC_MOTION_TABLE 0
#define SC_MOTION_HAND 1

typedef struct {
    sc_grade_t grade;           /* nominal a priori model (docs/MODEL.md) */
    /* the sensor stream (imu_config_t) */
    sc_real_t sample_rate_hz;   /* nominal IMU rate (default 100) */
    sc_real_t dtheta_lsb;       /* rad per count, high part */
    sc_real_t dtheta_lsb_lo;    /* low part: exact LSB = hi + lo (0 if exact) */
    sc_real_t dv_lsb;           /* m/s per count */
    sc_real_t temp_lsb_c;       /* deg C per count (default 1/256) */
    sc_real_t latitude_rad;
    sc_real_t gravity;          /* local g, m/s^2 */
    sc_real_t t_ref_c;          /* reference temperature (default 25 C) */
    /* the filter */
    int32_t filter_period_us;   /* default 100000 (10 Hz) */
    uint32_t groups;            /* estimated groups (default SC_GROUP_ALL) */
    sc_real_t sigma0[SC_N_STATES]; /* a priori sigmas, internal units (sc_state_info) */
    sc_real_t p0[SC_N_STATES];  /* a priori values (e.g. a previous result), internal */
    sc_real_t gyro_arw;         /* rad/sqrt(s) */
    sc_real_t acc_vrw;          /* (m/s)/sqrt(s) */
    sc_real_t gyro_bias_rw;     /* bias instability as a random walk of the gyro
                                   biases, rad/s/sqrt(s) (0: none; consumer
                                   grade 0.7 deg/h/sqrt(s)); 0 .. 1e-2 */
    sc_real_t acc_bias_rw;      /* the same for the accelerometer biases,
                                   (m/s^2)/sqrt(s) (consumer 7 ug/sqrt(s)); 0 .. 1 */
    sc_real_t gate_chi2;        /* innovation gate per component (default 25 = 5 sigma) */
    int16_t gyrocompass;        /* 1: initial azimuth from the Earth rate (nav) */
    int16_t motion;             /* SC_MOTION_TABLE (default) or SC_MOTION_HAND */
    int32_t align_s;            /* static time needed before the filter starts, 1..3600 s (default 10) */
    int32_t max_bridge;         /* lost samples bridged by interpolation (default 5) */
    sc_real_t max_rate;         /* rad/s, larger increments are absurd (default 20; 0 < . < 1e4) */
    sc_real_t max_accel;        /* m/s^2, larger increments are absurd (default 200; 0 < . < 1e5) */
    sc_thermal_config_t thermal;
} sc_config_t;

/* Fills cfg with the defaults of a grade (sample rate 100 Hz, LSBs of
 * docs/MODEL.md, latitude 55.75 deg, g 9.8155). */
sc_status_t sc_config_default(sc_config_t *cfg, sc_grade_t grade);

/* The one validation of a configuration, used by sc_init and by
 * sc_checkpoint_load for the configuration it restores: SC_OK, or SC_E_ARG
 * for anything the filter could not run with (a rate, LSB, gravity,
 * latitude, period, time, noise density, gate, a priori sigma or value,
 * reference temperature or thermal setting out of its documented range or
 * not finite). */
sc_status_t sc_config_check(const sc_config_t *cfg);

/* What was rejected and why; nothing is silently lost. */
typedef struct {
    uint32_t samples;           /* IMU samples offered */
    uint32_t used;              /* integrated */
    uint32_t lost;              /* samples that never arrived (seq gaps) */
    uint32_t bridged;           /* lost or rejected samples bridged by interpolation */
    uint32_t rej_status;        /* saturation / fault flags */
    uint32_t rej_duplicate;     /* repeated seq */
    uint32_t rej_order;         /* seq or utime going backward */
    uint32_t rej_range;         /* absurd counts */
    uint32_t time_anomalies;    /* utime step inconsistent with seq (nominal dt used) */
    uint32_t realignments;      /* attitude lost (long gap), re-aligned */
    uint32_t cycles;            /* filter cycles run */
    uint32_t late_cycles;       /* intervals stretched because sc_step was late */
    uint32_t meas_used;         /* scalar measurements used */
    uint32_t meas_rejected;     /* scalar measurements rejected by the gate */
    uint32_t meas_deferred;     /* |f| - g components left out while second order (see sc_step) */
    uint32_t numeric_errors;    /* filter operations refused (health) */
    uint32_t temp_substituted;  /* cycles where a temperature channel was substituted */
    uint32_t no_temperature;    /* cycles without any valid temperature: propagated
                                   only, unless the unit has no temperature sensor
                                   (none ever valid, or every channel stuck): then
                                   measured at t_ref, the temperature groups
                                   unobserved (sc_result_t.groups_unobserved) */
    uint32_t reinflations;      /* covariance re-inflated or frame states reset (health) */
    uint32_t innov_biased;      /* episodes of biased innovations (health) */
    uint32_t moving;            /* SC_MOTION_HAND: intervals not wholly at rest, propagated only */
} sc_counters_t;

/* What the filter's own statistics say about the result (sc_step). */
typedef enum {
    SC_HEALTH_OK = 0,           /* innovations consistent with the covariance */
    SC_HEALTH_RECOVERING = 1,   /* re-inflated within the last SC_HEALTH_NIS_WINDOW
                                   measurements: sigmas larger, estimates settling */
    SC_HEALTH_DIVERGED = 2,     /* re-inflated more than SC_HEALTH_MAX_REINFLATIONS
                                   times: the model does not fit this unit (wrong
                                   grade or noise densities, a sensor fault); do
                                   not use the result */
    SC_HEALTH_INCONSISTENT = 3, /* the innovations were biased at some time
                                   (counters.innov_biased): something the model
                                   does not have happened (a bias jump, a
                                   disturbance, a linearisation that broke down);
                                   the estimates may be off by more than their
                                   sigmas: check before using the result */
    SC_HEALTH_NOT_STARTED = 4,  /* no filter cycle ran (never at rest long enough
                                   to align, or no data): nothing was learned */
    SC_HEALTH_NO_MEASUREMENT = 5, /* cycles ran but no measurement was used (all
                                   gated out, deferred or without temperature):
                                   nothing was learned */
    SC_HEALTH_NUMERIC_ERROR = 6 /* a filter operation was refused at some time
                                   (counters.numeric_errors): do not use the
                                   result */
} sc_health_t;

typedef enum {
    SC_PHASE_WAIT_STATIC = 0,   /* waiting for a static period to align */
    SC_PHASE_RUNNING = 1        /* calibrating */
} sc_phase_t;

typedef struct {
    sc_phase_t phase;
    int n;                          /* SC_N_PARAMS */
    sc_real_t value[SC_N_PARAMS];   /* SI */
    sc_real_t sigma[SC_N_PARAMS];   /* SI */
    sc_real_t sigma0[SC_N_PARAMS];  /* SI */
    const char *name[SC_N_PARAMS];  /* docs/INTERFACES.md names */
    const char *unit[SC_N_PARAMS];  /* SI unit strings */
    sc_real_t t_ref_c;
    sc_real_t duration_s;           /* time covered by used samples */
    sc_real_t att_sigma_rad[3];     /* attitude error sigma, E N U */
    sc_real_t earth_h[2];           /* horizontal Earth rate in the computed frame, rad/s */
    sc_real_t earth_sigma[2];
    sc_counters_t counters;
    sc_health_t health;
    sc_real_t nis;                  /* mean nu^2/s over the recent measurements (expected 1) */
    uint32_t groups_fixed;          /* SC_GROUP_* held at their a priori by the configuration */
    uint32_t groups_unobserved;     /* SC_GROUP_* the run could not estimate: the
                                       temperature groups when no cycle had a
                                       temperature (no sensor) */
    sc_thermal_stats_t thermal;
} sc_result_t;

/* One calibration, owned by the caller (static, no heap). Its inside is
 * private to the library (sc_instance.h, for verification tools only); the
 * size follows the options of sc_config.h. */
/* Its size in bytes: reals of the U-D factors and their workspace, of the
 * per-state vectors (configuration, estimates, rows: 10 n), of the fixed
 * parts (strapdown, thermal, model sums: 477, plus the optional groups'),
 * and about 500 bytes of integers. sc_calib.c refuses to build if the instance
 * does not fit; a test keeps the bound within 16 bytes of it. */
#define SC_CALIB_REALS                                                          \
    (SC_UD_NMAX * (SC_UD_NMAX - 1) / 2 + SC_UD_NMAX + SC_UD_MMAX * SC_UD_NMAX   \
     + (SC_UD_MMAX + 2) * (SC_UD_MMAX + SC_UD_RMAX) + SC_UD_MMAX * (SC_UD_MMAX - 1) / 2 \
     + SC_UD_MMAX + 10 * SC_N_STATES + 479 + 33 * SC_WITH_LEVER + 72 * SC_WITH_GSENS)
#define SC_CALIB_BYTES \
    ((SC_REAL_DOUBLE ? 8 : 4) * SC_CALIB_REALS + 496 + 8 * ((SC_WITH_LEVER) || (SC_WITH_GSENS)))
#define SC_CALIB_WORDS ((SC_CALIB_BYTES + 7) / 8)
typedef struct sc_calib {
    union {
        double d;
        int64_t i;
        void *p;
    } opaque_[SC_CALIB_WORDS];
} sc_calib_t;

/* sizeof(sc_calib_t) for callers that cannot see the build's options. */
size_t sc_calib_sizeof(void);

/* Initialises a calibration. SC_E_ARG for an invalid configuration. */
sc_status_t sc_init(sc_calib_t *c, const sc_config_t *cfg);

/* One IMU sample: utime (end of the sample interval, us), seq (+1 per
 * sample), increments in counts, status bits SC_IMU_*. Returns SC_OK when
 * integrated (or used for alignment), SC_E_REJECTED when rejected (counted),
 * SC_E_ARG for NULL pointers. */
sc_status_t sc_push_imu(sc_calib_t *c, int64_t utime_us, int32_t seq,
                        const int32_t dtheta_counts[3], const int32_t dv_counts[3],
                        uint32_t status);

/* One temperature reading: counts of accel x,y,z then gyro x,y,z; bit i of
 * invalid_mask set = channel i invalid. */
sc_status_t sc_push_temperature(sc_calib_t *c, int64_t utime_us, const int16_t counts[6],
                                uint32_t invalid_mask);

/* 1 when a filter cycle is latched and sc_step should run. */
int sc_pending(const sc_calib_t *c);

/* Runs the latched filter cycle, if any (SC_OK also when none is pending). */
sc_status_t sc_step(sc_calib_t *c);

/* Estimates, sigmas, a priori sigmas, names and units (SI), counters. */
sc_status_t sc_get_result(const sc_calib_t *c, sc_result_t *r);

/* "ok", "recovering", "diverged", "inconsistent", "not_started",
 * "no_measurement", "numeric_error" (the JSON's words). */
const char *sc_health_str(sc_health_t h);

/* Navigation mode: the coefficients of a result applied to raw data. */
typedef struct {
    sc_real_t p[SC_N_STATES];   /* internal units, as sc_calib_t.p */
    sc_real_t t_ref_c;
} sc_coeffs_t;

sc_status_t sc_coeffs_from_calib(const sc_calib_t *c, sc_coeffs_t *out);

/* Compensated increments (rad, m/s) from raw counts over dt_s seconds at
 * temperatures temp_c[6] and rates temp_rate_c_s[6] (accel x,y,z, gyro x,y,z). */
sc_status_t sc_compensate(const sc_coeffs_t *k, const sc_real_t dtheta_lsb,
                          const sc_real_t dv_lsb, const int32_t dtheta_counts[3],
                          const int32_t dv_counts[3], sc_real_t dt_s,
                          const sc_real_t temp_c[6], const sc_real_t temp_rate_c_s[6],
                          sc_real_t dtheta_out[3], sc_real_t dv_out[3]);

/* Checkpoint: the whole state, versioned, with a CRC-32. */
#define SC_CHECKPOINT_MAGIC 0x53434B50u /* "SCKP" */
#define SC_CHECKPOINT_VERSION 6u
size_t sc_checkpoint_size(void);
/* Writes sc_checkpoint_size() bytes; SC_E_ARG if cap is smaller. */
sc_status_t sc_checkpoint_save(const sc_calib_t *c, uint8_t *buf, size_t cap, size_t *len);
/* SC_E_FORMAT (wrong magic, version, size or build, or an intact record of
 * a state the library could not be in: a configuration sc_config_check
 * refuses or constants not derived from it, wrong dimension, unknown
 * phase, D not positive, a non-finite estimate), SC_E_CRC (corrupted); c
 * is untouched on error. */
sc_status_t sc_checkpoint_load(sc_calib_t *c, const uint8_t *buf, size_t len);

#endif /* SC_CALIB_H */

/*
 * sc_intake.h - the first stage of the data flow: every IMU sample is
 * checked here before anything integrates it (sequence, time stamp, status
 * flags, plausibility), and rest is detected here for the alignment.
 *
 * sc_intake_check is pure in the sense that matters for testing and
 * fuzzing: it reads only its own state, the configuration and the sample,
 * and writes only its own
 * state, the intake counters and a verdict, and never touches the filter.
 * The orchestrator (sc_calib.c) acts on the verdict: it integrates the
 * sample, bridges a short gap with the verdict's increments, or restarts
 * the alignment after a long one.
 *
 * Time. All differences of utime are computed saturating (sc_time_diff_us,
 * sc_math.h),
 * so no pair of int64 time stamps overflows; a step that disagrees with the
 * nominal period by more than half a period is a time anomaly (counted,
 * the nominal period used instead).
 *
 * Rest detection works on blocks of `block_len` samples (0.1 s). A block is
 * at rest when its mean rate is below rate_thr and its |f| within g_tol of
 * gravity (both from what the a priori errors allow: SC_REST_SIGMAS of the
 * gyro bias on the rate, of the accelerometer bias and scale on |f|, so a
 * unit with a large turn-on bias still aligns), and its mean specific force
 * stays within jitter_thr of the run's first block (so a slow rotation,
 * whose mean rate may look like a bias, is not rest: at 1 deg/s about a
 * horizontal axis f turns by 17 mg in a second). Once `blocks_needed`
 * consecutive blocks are at rest, the integer sums of the run give the mean
 * raw rate and specific force exactly (int64 counts) for the alignment.
 *
 * Cost: sc_intake_check is a few comparisons; sc_rest_push a few integer
 * adds per sample and about 40 flops per block.
 */
#ifndef SC_INTAKE_H
#define SC_INTAKE_H

#include <stdbool.h>
#include "sc_calib.h"

typedef struct {
    int64_t last_utime_us;           /* the last good sample's time (the
                                        sequence's time after a jump) */
    int64_t jump_utime_us;           /* the last time stamp that jumped */
    int32_t last_seq;
    int32_t rej_since_good;          /* rejected samples since the last good one */
    int32_t last_dth[3], last_dv[3]; /* last good sample, for bridging */
    int32_t nominal_dt_us;           /* 1 / sample_rate_hz */
    int32_t max_dth_counts, max_dv_counts; /* plausibility limits per sample */
    bool have_last;                  /* last_* hold a good sample */
    uint8_t jump_run;                /* consecutive consistent jumps */
} sc_intake_t;

/* What the orchestrator must do with a sample. */
typedef enum {
    SC_INTAKE_PLAIN = 0,    /* integrate it over v->dt_us (the only field set) */
    SC_INTAKE_FIRST = 1,    /* the first good sample: it only starts the clock */
    SC_INTAKE_GAP = 2,      /* samples are missing before it: bridge v->bridge_n
                               of them, or restart if v->restart; then integrate */
    SC_INTAKE_REJECTED = 3  /* rejected and counted */
} sc_intake_kind_t;

typedef struct {
    int32_t dt_us;          /* the sample's period (nominal if its step was absurd) */
    int32_t bridge_n;       /* SC_INTAKE_GAP: missing samples to bridge (0: restart) */
    int32_t restart;        /* SC_INTAKE_GAP: 1, a gap too long to bridge */
    int64_t prev_utime_us;  /* SC_INTAKE_GAP: the previous good sample's time */
    int32_t bth[3], bv[3];  /* SC_INTAKE_GAP: the bridged samples' increments, counts */
    sc_real_t bridge_dmax;  /* SC_INTAKE_GAP: largest rate change over the gap, rad */
} sc_intake_verdict_t;

/* Limits from a validated configuration (sc_config_check). */
void sc_intake_init(sc_intake_t *in, const sc_config_t *cfg);

/* Checks one sample against the intake state and the (validated)
 * configuration it was initialised with, and says what to do with it
 * (*v as the kind says). Rejections (duplicate, order, status, range) and
 * the intake counters samples, used, lost, time_anomalies are counted in
 * cnt. The common case (the next sequence number, a plausible period, no
 * flag, plausible counts) takes a short path. */
sc_intake_kind_t sc_intake_check(sc_intake_t *in, const sc_config_t *cfg, sc_counters_t *cnt,
                            int64_t utime_us, int32_t seq,
                            const int32_t dtheta_counts[3], const int32_t dv_counts[3],
                            uint32_t status, sc_intake_verdict_t *v);

/* Rest detection. The thresholds (the rest from the configuration). */
typedef struct {
    int32_t block_len;      /* samples per block, >= 1 */
    int32_t blocks_needed;  /* consecutive blocks at rest before alignment */
    sc_real_t rate_thr;     /* rad/s */
    sc_real_t g_tol;        /* m/s^2 */
    sc_real_t jitter_thr;   /* m/s^2 */
} sc_rest_cfg_t;

typedef struct {
    sc_rest_cfg_t cfg;
    int64_t blk_dth[3], blk_dv[3];   /* current block, counts */
    int64_t run_dth[3], run_dv[3];   /* current run at rest, counts */
    int32_t blk_n;
    int32_t run_blocks;
    int32_t run_samples;
    sc_real_t ref_f[3];              /* mean specific force of the run's first block */
    sc_real_t w_prev[3];             /* mean rate of the last whole block, rad/s */
    int32_t steady_samples;          /* current run of steady rotation (whole blocks) */
} sc_rest_t;

/* Whether the interval of the last n samples has a measurement whose model
 * holds with SC_MOTION_HAND: 1 at rest for those samples and a block before
 * them, 2 turning steadily (a turntable) for them and SC_STEADY_MIN_S
 * before, else 0; the samples since the last whole block pass the same
 * test. */
int sc_rest_measurable(const sc_rest_t *a, const sc_config_t *cfg, int32_t n);

/* The detector's thresholds for a configuration (docs/MODEL.md "Rest"). */
void sc_rest_cfg_from(const sc_config_t *cfg, sc_rest_cfg_t *rc);

/* SC_E_ARG for a NULL or invalid configuration. */
sc_status_t sc_rest_init(sc_rest_t *a, const sc_rest_cfg_t *cfg);

/* Restarts the detection (e.g. after a data gap). */
void sc_rest_restart(sc_rest_t *a);

/* Adds one sample (cfg: the configuration the thresholds were made from);
 * *ready is set to 1 when the run at rest is long enough. */
sc_status_t sc_rest_push(sc_rest_t *a, const sc_config_t *cfg, const int32_t dtheta[3],
                         const int32_t dv[3], int *ready);

/* Mean raw rate (rad/s) and specific force (m/s^2) of the run at rest.
 * SC_E_STATE if there is none. */
sc_status_t sc_rest_means(const sc_rest_t *a, const sc_config_t *cfg, sc_real_t w_mean[3],
                          sc_real_t f_mean[3]);

#endif /* SC_INTAKE_H */

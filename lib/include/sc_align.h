/*
 * sc_align.h - detection of a static period from the data and coarse
 * initial alignment (levelling; azimuth by gyrocompassing or arbitrary).
 *
 * The detector works on blocks of `block_len` samples (0.1 s at 100 Hz).
 * A block is static when its mean angular rate is below rate_thr, its mean
 * specific force is within g_tol of the configured gravity, and it differs
 * from the previous block by less than jitter_thr. Once `blocks_needed`
 * consecutive blocks are static, the integer sums of the run give the mean
 * raw rate and specific force exactly (int64 counts), and sc_align_level
 * turns them into an initial attitude.
 *
 * The coarse alignment is only the filter's linearisation point: the filter
 * itself completes levelling and gyrocompassing over the rest of the static
 * period, with the correct correlations to the sensor biases (sc_calib.c).
 * Cost: a few integer adds per sample, ~40 flops per block.
 */
#ifndef SC_ALIGN_H
#define SC_ALIGN_H

#include "sc_types.h"

typedef struct {
    int32_t block_len;      /* samples per block, >= 1 */
    int32_t blocks_needed;  /* consecutive static blocks before alignment */
    sc_real_t rate_thr;     /* rad/s */
    sc_real_t g_tol;        /* m/s^2 */
    sc_real_t jitter_thr;   /* m/s^2 */
    sc_real_t gravity;      /* m/s^2 */
    sc_real_t dtheta_lsb;   /* rad per count */
    sc_real_t dv_lsb;       /* m/s per count */
    sc_real_t dt_s;         /* nominal sample period, s */
} sc_align_cfg_t;

typedef struct {
    sc_align_cfg_t cfg;
    int64_t blk_dth[3], blk_dv[3];   /* current block, counts */
    int64_t run_dth[3], run_dv[3];   /* current static run, counts */
    int32_t blk_n;
    int32_t run_blocks;
    int32_t run_samples;
    sc_real_t prev_f[3];
    int32_t has_prev;
} sc_align_t;

sc_status_t sc_align_init(sc_align_t *a, const sc_align_cfg_t *cfg);

/* Restarts the detection (e.g. after a data gap). */
void sc_align_restart(sc_align_t *a);

/* Adds one sample; *ready is set to 1 when the static run is long enough. */
sc_status_t sc_align_push(sc_align_t *a, const int32_t dtheta[3], const int32_t dv[3],
                          int *ready);

/* Mean raw rate (rad/s) and specific force (m/s^2) of the static run. */
sc_status_t sc_align_means(const sc_align_t *a, sc_real_t w_mean[3], sc_real_t f_mean[3]);

/* Coarse attitude (instrument -> computed level frame) from a compensated
 * mean specific force and rate. With gyrocompass != 0 the computed frame's
 * north is where the horizontal rate points (nav grade); otherwise the
 * azimuth is arbitrary (the instrument y axis projected to the horizontal,
 * or x if y is near vertical). SC_E_STATE when the specific force is too
 * small or the rate too nearly vertical to gyrocompass. */
sc_status_t sc_align_level(const sc_real_t f_mean[3], const sc_real_t w_mean[3],
                           int gyrocompass, sc_real_t q_out[4]);

#endif /* SC_ALIGN_H */

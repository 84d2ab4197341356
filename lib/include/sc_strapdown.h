/*
 * sc_strapdown.h - strapdown attitude integrator: gyro and accelerometer
 * increments (integer counts) -> attitude of the instrument in the local
 * level reference frame, and the specific-force velocity increment of each
 * filter interval projected to that frame (issue 3).
 *
 * FRAMES. Reference = East-North-Up fixed to the Earth at latitude phi.
 * Inertial = the reference frame frozen at t0 (the init time). The Earth
 * rate in reference axes is u = Omega (0, cos phi, sin phi), Omega =
 * SC_EARTH_RATE_RAD_S; gyros measure absolute (inertial) rate. A vector
 * fixed to the Earth turns by +u (t - t0) in inertial axes, so
 *     C_ref(t) = R(-u (t - t0)) C_in(t),
 * with C = "instrument -> frame" (v_frame = C v_instrument), quaternions
 * scalar-first Hamilton as in sc_math.h. Attitude error x (reference axes):
 * C' = (I + [x x]) C, C' computed, C true.
 *
 * Time is integer microseconds (int64) and is never accumulated in floating
 * point; each sample brings its own period dt_us.
 *
 * USE
 *   sc_strapdown_init(&sd, &cfg, q0, t0_us);
 *   for each IMU sample:
 *       sc_strapdown_step(&sd, dtheta_counts, dtheta_corr, dv_counts,
 *                         dv_corr, dt_us, C_mid);    // C_mid: see below
 *       ... the caller's per-sample parameter sums use C_mid ...
 *       if (the caller's filter interval is over) {
 *           sc_strapdown_end_interval(&sd, &iv);     // iv.dv_ref, duration
 *           ... filter time and measurement update ...
 *           sc_strapdown_correct_attitude(&sd, x);   // feedback, then x = 0
 *       }
 * The caller decides where an interval ends; it may hold 0 to
 * SC_STRAPDOWN_MAX_SAMPLES samples (an empty interval is a no-op that
 * reports n_samples = 0); intervals need not be of equal length, and the
 * attitude accuracy does not depend on their length (see FOLDS).
 *
 * INCREMENTS. corrected dtheta = dtheta_counts * dtheta_lsb + dtheta_corr
 * (rad, instrument axes), corrected dv = dv_counts * dv_lsb + dv_corr (m/s);
 * the corrections are the calibration's compensation, computed by the
 * caller, small (|corr| ~ 1e-2 |increment| or less, not required).
 *
 * PRECISION DESIGN (float32 build: < 1 arcsec = 4.85e-6 rad over 3 h at
 * 100 Hz, 1.08 million samples; tests/test_strapdown.c measures it)
 *  1. Gyro counts are summed exactly as integers (int64).
 *  2. The LSB is a float-float pair hi + lo (lo = LSB - hi). A float LSB
 *     alone ((float)1e-7 is 1.2e-8 off) leaves 4.5 arcsec after 300 turns
 *     (measured).
 *  3. The rotation vector of each fold (see FOLDS)
 *         phi = sum(counts) * LSB + sum(corr) + beta
 *     is formed in float-float; sum(corr) is a float-float (Knuth two-sum)
 *     running sum, so a constant correction does not leave the same
 *     rounding in every fold; beta (coning, small) is float.
 *  4. beta: Savage's two-sample multi-sample coning term
 *         beta += 1/2 (alpha_{k-1} + dtheta_{k-1}/6) x dtheta_k
 *     (alpha = running sum of dtheta since the fold). The 1/6 term
 *     (intra-sample coning for a linearly varying rate) is what keeps the
 *     test's cone (1 deg half-angle at 0.5 Hz) below 1 arcsec: without it
 *     the same counts give 173 arcsec in 3 h, without any coning term
 *     17,000 (measured).
 *  5. The long-running attitude is the inertial quaternion (instrument ->
 *     inertial) in float-float, rotated by q(phi) at every fold: cos and
 *     sin(x)/x by Horner in x = |phi|^2/4 (3 terms for |phi| < 0.063 rad,
 *     6 up to 0.5 rad, the angle halved and the result squared back above),
 *     then renormalised by one float-float Newton step for 1/|q|.
 *  6. The Earth rotation is applied analytically from the integer time,
 *     C_ref(t) = R(-u (t - t0)) C_in(t), the angle Omega (t - t0) formed in
 *     float-float and reduced modulo 2 pi (days of run time lose nothing),
 *     then float sin/cos: ~1e-7 rad that does not accumulate.
 *  7. Between folds the per-sample attitude is float and never
 *     accumulated: q_start q(phi_mid), q_start re-derived from the
 *     float-float state at every fold.
 * Plain float32 integration (q <- q q(dtheta), normalised, every sample)
 * rounds by ~6e-8 per step, and a constant rotation makes every step's
 * rounding the same: on the test's counts it is 353 arcsec off after 3 h.
 * Measured here, 10 deg/s about a horizontal axis for 3 h: 0.067 arcsec
 * (float build, attitude output; 0.027 for the float-float state itself,
 * the same as the double build, i.e. the counts' quantisation). The error
 * grows with the rate (the coning term of nearly parallel float vectors in
 * the float build, the truncated rotation-vector series in both): over 3 h
 * 0.15 (float) / 0.025 (double) arcsec at 30 deg/s, 0.83 / 0.44 at 100 deg/s
 * (measured, not in the suite; 400 deg/s is tested for 10 min).
 *
 * FOLDS. The float-float update ("fold") happens at every interval end and,
 * within a longer interval, before a sample once SC_STRAPDOWN_FOLD_SAMPLES
 * samples or SC_STRAPDOWN_FOLD_ANGLE_RAD of rotation have gone by since the
 * last fold. The rotation-vector series is then always short: one
 * second-order rotation vector over 1 s of the test's cone would be
 * 69 arcsec off, and 10-sample folds of 0.7 rad (400 deg/s) 5.6 arcsec in
 * 10 min. A caller whose intervals are at most SC_STRAPDOWN_FOLD_SAMPLES
 * long never sees a fold inside sc_strapdown_step.
 *
 * VELOCITY. Over each interval
 *     dv_ref = sum_k C'_mid,k (dv_k + 1/12 dtheta_k x (dv_k - dv_{k-1})
 *              + 1/24 (dtheta_k - dtheta_{k-1}) x dv_k
 *              + 1/24 dtheta_k x (dtheta_k x dv_k))
 * that is, Savage's rotation compensation and sculling for rate and force
 * linear over each sample, referred to the mid-time attitude (where the
 * first-order term 1/2 dtheta x dv and the Earth-rate term vanish).
 * dv_ref / duration is the average specific force in reference axes over
 * the interval, (0, 0, g) at rest. Float sums: a ~0.03 ug floor on the
 * mean (measured), far below the accelerometer noise.
 *
 * The first sample after init has no predecessor; it is treated as its own
 * (constant rate and force over the two samples), so its C_mid is off by
 * about (dtheta_2 - dtheta_1)/8, the slope it cannot know yet (0.45 arcsec on
 * the test's cone).
 *
 * COST (callgrind, x86-64, -O2, float build; Thumb-2 is said to be within
 * about 10%): sc_strapdown_step about 575 instructions (straight-line),
 * a fold about 3.5 thousand (once per 10 samples: about 350 per sample;
 * its float-float series are compiled for size, lib/src/sc_attr.h). No loop depends on data except
 * the angle halving of a fold above 0.5 rad. Stack: about 140 bytes in
 * sc_strapdown_step, 400 with a fold (arm-none-eabi-gcc -fstack-usage).
 *
 * FLOAT BUILD. No double arithmetic at run time; int64 integer arithmetic
 * and int64 <-> float conversions (per fold) only. The float-float code
 * needs FLT_EVAL_METHOD == 0 and no contraction into FMA (sc_ff.h).
 */
#ifndef SC_STRAPDOWN_H
#define SC_STRAPDOWN_H

#include <stdint.h>
#include "sc_types.h"
#include "sc_ff.h"

/* Largest number of samples in one interval (sc_strapdown_step returns
 * SC_E_STATE when the interval is full). With SC_STRAPDOWN_MAX_DT_US it
 * keeps an interval's duration in int32 microseconds (below 2^31). These
 * options would belong in sc_config.h; they are here, with #ifndef
 * defaults, until the lead moves them. */
#ifndef SC_STRAPDOWN_MAX_SAMPLES
#define SC_STRAPDOWN_MAX_SAMPLES 1000
#endif
/* Most samples between two folds (float-float attitude updates, see
 * FOLDS above); at least 1. */
#ifndef SC_STRAPDOWN_FOLD_SAMPLES
#define SC_STRAPDOWN_FOLD_SAMPLES 10
#endif
/* A fold also happens before a sample once the rotation since the last
 * fold exceeds this angle (rad): this bounds the truncation of the
 * rotation-vector series at high rates (above 0.25 rad per 10 samples,
 * 143 deg/s at 100 Hz; below that the folds follow the sample count). */
#ifndef SC_STRAPDOWN_FOLD_ANGLE_RAD
#define SC_STRAPDOWN_FOLD_ANGLE_RAD SC_R(0.25)
#endif
/* Largest accepted sample period, microseconds. */
#ifndef SC_STRAPDOWN_MAX_DT_US
#define SC_STRAPDOWN_MAX_DT_US 1000000
#endif

/* Earth rotation rate, rad/s (docs/MODEL.md). */
#define SC_EARTH_RATE_RAD_S SC_R(7.292115e-5)

typedef struct {
    /* rad per gyro count, as hi + lo with lo = LSB - hi rounded (a host
     * caller: hi = (float)lsb, lo = (float)(lsb - (double)hi)). lo may be
     * 0, at the cost of the LSB's own rounding (1.2e-8 relative for 1e-7
     * in float: 4.5 arcsec after 300 turns). */
    sc_real_t dtheta_lsb_hi;
    sc_real_t dtheta_lsb_lo;
    /* m/s per accelerometer count, likewise. */
    sc_real_t dv_lsb_hi;
    sc_real_t dv_lsb_lo;
    /* geodetic latitude, rad, |latitude| <= pi/2 */
    sc_real_t latitude_rad;
} sc_strapdown_config_t;

/* What sc_strapdown_end_interval reports about the interval just closed. */
typedef struct {
    int32_t n_samples;      /* samples in the interval */
    int32_t duration_us;    /* sum of their dt_us */
    sc_real_t dv_ref[3];    /* specific-force velocity increment, reference
                             * axes, m/s (see VELOCITY above) */
} sc_strapdown_interval_t;

/*
 * The whole integrator state: a plain struct without pointers, so the
 * caller may checkpoint and restore it with memcpy. Fields are readable
 * (t_us is the time at the end of the last sample) but only the functions
 * below may change them. sizeof: 224 bytes (float build), 384 (double).
 */
typedef struct {
    sc_ff_t q_in[4];            /* instrument -> inertial at t_fold_us */
    sc_ff_t dtheta_lsb;         /* rad per count */
    sc_ff_t sum_dtheta_corr[3]; /* sum of dtheta_corr since the fold, rad */
    int64_t sum_dtheta_counts[3]; /* since the fold */
    int64_t t0_us;              /* init time: inertial = reference at t0 */
    int64_t t_fold_us;          /* time of the last fold (of q_in, q_start) */
    int64_t t_us;               /* end of the last sample */
    sc_real_t q_start[4];       /* instrument -> reference at t_fold_us */
    sc_real_t dv_lsb_hi, dv_lsb_lo;
    sc_real_t earth_rate_n;     /* Omega cos(phi), rad/s */
    sc_real_t earth_rate_u;     /* Omega sin(phi), rad/s */
    sc_real_t alpha[3];         /* sum of dtheta since the fold, rad */
    sc_real_t beta[3];          /* coning term since the fold, rad */
    sc_real_t dv_ref[3];        /* velocity increment of the interval, ref axes */
    sc_real_t dtheta_prev[3];   /* previous sample (kept across intervals) */
    sc_real_t dv_prev[3];
    int32_t n_samples;          /* samples in the current interval */
    int32_t interval_us;        /* duration of the current interval */
    int32_t n_fold;             /* samples since the last fold */
    int32_t have_prev;          /* dtheta_prev, dv_prev hold a sample */
    int32_t magic;              /* SC_STRAPDOWN_MAGIC once initialised */
} sc_strapdown_t;

#define SC_STRAPDOWN_MAGIC 0x53445731 /* "SDW1" */

/*
 * Starts the integrator at time t0_us with the attitude q0 (instrument ->
 * reference, normalised here). The inertial frame is the reference frame at
 * t0. Errors: SC_E_ARG for a NULL pointer, a non-positive or non-finite LSB
 * hi part, |lo| >= hi, or |latitude| > pi/2 (or non-finite); SC_E_NAN for a
 * q0 with a zero or non-finite norm. On error *sd is untouched.
 */
sc_status_t sc_strapdown_init(sc_strapdown_t *sd, const sc_strapdown_config_t *cfg,
                              const sc_real_t q0[4], int64_t t0_us);

/*
 * One IMU sample: increments over the sample period dt_us (integer counts
 * plus the caller's corrections, see above). Adds it to the current
 * interval and advances t_us by dt_us.
 *
 * C_mid (may be NULL) receives C' at the MID TIME of the sample,
 * t_us - dt_us/2 (t_us after this call): the reference <- instrument
 * matrix (flat row-major [9], v_ref = C v_instr), reference frame at that
 * time. To second order it is the attitude at that time for a rate linear
 * over the sample (slope from the previous sample): the rotation from the
 * mid time to the sample end is dtheta/2 + (dtheta - dtheta_prev)/8, not
 * just dtheta/2. It is the matrix that projects this sample's increments:
 * C_mid dv is the integral of C f dt to first order (VELOCITY has the rest).
 * Float accuracy (~1e-7 rad), not accumulated. C_mid is written only on
 * success and may be the caller's matrix of the previous sample. The
 * corrected increments this sample used (counts x LSB + correction) are
 * left in sd->dtheta_prev and sd->dv_prev until the next call.
 *
 * Cost: about 575 instructions (see COST above); when a fold is due inside
 * a long interval (see FOLDS), that call also does the fold (~3.5k).
 * Errors, each leaving *sd untouched: SC_E_ARG for a NULL pointer (other
 * than C_mid) or dt_us outside 1..SC_STRAPDOWN_MAX_DT_US (zero, negative,
 * or a gap: the intake should restart the integrator after a gap);
 * SC_E_NAN for a non-finite correction; SC_E_STATE if *sd is not
 * initialised or the interval already holds SC_STRAPDOWN_MAX_SAMPLES
 * samples (end it first). The counts themselves are not checked: any int32
 * is valid (saturation flags are the intake's business). The slope terms
 * assume roughly equal sample periods (jitter of a few percent is fine).
 */
sc_status_t sc_strapdown_step(sc_strapdown_t *sd,
                              const int32_t dtheta_counts[3], const sc_real_t dtheta_corr[3],
                              const int32_t dv_counts[3], const sc_real_t dv_corr[3],
                              int32_t dt_us, sc_real_t C_mid[9]);

/*
 * Closes the current interval: folds the rotation since the last fold into
 * the float-float inertial attitude, reports the interval in *out (may be
 * NULL: n_samples, duration_us, dv_ref) and starts the next interval at
 * t_us. An interval of 0 samples changes nothing and reports n_samples = 0,
 * duration 0 and a zero dv_ref. Cost: one fold, ~2.6k instructions (none
 * if the interval is empty).
 * Errors: SC_E_ARG (NULL sd), SC_E_STATE (not initialised), SC_E_NAN if the
 * accumulated rotation is not finite (cannot happen from finite inputs;
 * *sd is then untouched).
 */
sc_status_t sc_strapdown_end_interval(sc_strapdown_t *sd, sc_strapdown_interval_t *out);

/*
 * Attitude feedback: C' <- R(-x) C' with x the attitude error in reference
 * axes (rad) at the current time t_us, i.e. (I - [x x]) C' to first order
 * but applied exactly as a rotation of any size. Applied to the
 * float-float inertial quaternion (x is turned into inertial axes with the
 * Earth rotation at t_us), which stays normalised (one Newton step). Best
 * called between intervals; called within one, it also corrects the rest
 * of that interval, but the dv_ref accumulated so far is not re-rotated.
 * Cost: about 3k instructions.
 * Errors: SC_E_ARG (NULL), SC_E_STATE (not initialised), SC_E_NAN
 * (non-finite x); *sd is untouched on error.
 */
sc_status_t sc_strapdown_correct_attitude(sc_strapdown_t *sd, const sc_real_t x_ref[3]);

/*
 * The attitude at t_us (end of the last sample), instrument -> reference,
 * as a normalised quaternion (float accuracy, ~1e-7 rad).
 * Errors: SC_E_ARG (NULL), SC_E_STATE (not initialised).
 */
/* [lib/ref: verification builds only, not in the firmware library] */
sc_status_t sc_strapdown_attitude(const sc_strapdown_t *sd, sc_real_t q_ref[4]);

/*
 * Quaternion of the reference frame's Earth rotation since t0 at time
 * t_us: E = R(-u (t_us - t0)), so that q_ref = E * q_in. Exposed for the
 * caller's and the tests' use (for example to express an inertial
 * quantity in reference axes). Errors: SC_E_ARG (NULL), SC_E_STATE.
 */
/* [lib/ref: verification builds only, not in the firmware library] */
sc_status_t sc_strapdown_earth_rotation(const sc_strapdown_t *sd, int64_t t_us, sc_real_t E[4]);

#endif /* SC_STRAPDOWN_H */

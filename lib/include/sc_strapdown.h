/*
 * sc_strapdown.h - strapdown attitude integrator: gyro and accelerometer
 * increments (integer counts) -> attitude of the instrument in the local
 * level reference frame, and the specific-force velocity increment of each
 * filter interval projected to that frame (issue 3).
 *
 * Frames. Reference = East-North-Up fixed to the Earth at latitude phi.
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
 * HOW IT IS USED
 *   sc_strapdown_init(&sd, &cfg, q0, t0_us);
 *   for each IMU sample:
 *       sc_strapdown_step(&sd, dtheta_counts, dtheta_corr, dv_counts,
 *                         dv_corr, dt_us, C_mid);    // C_mid: see below
 *       ... the caller's per-sample parameter sums use C_mid ...
 *       if (the caller's filter interval is over) {
 *           sc_strapdown_end_interval(&sd, &iv);     // iv.dv_ref / duration
 *           ... filter time and measurement update ...
 *           sc_strapdown_correct_attitude(&sd, x);   // feedback, then x = 0
 *       }
 * The caller decides where an interval ends; it may hold 0 to
 * SC_STRAPDOWN_MAX_SAMPLES samples (an empty interval is a no-op that
 * reports n_samples = 0). Intervals need not be of equal length.
 *
 * Per-sample increments. corrected dtheta = dtheta_counts * dtheta_lsb +
 * dtheta_corr (rad, instrument axes), corrected dv = dv_counts * dv_lsb +
 * dv_corr (m/s); the corrections are the calibration's compensation, computed
 * by the caller, small (|corr| ~ 1e-2 |increment| or less).
 *
 * THE PRECISION DESIGN (float32 build: < 1 arcsec = 4.85e-6 rad over
 * 3 h at 100 Hz, about 1.1 million samples; see tests/test_strapdown.c)
 *  1. Gyro counts are summed exactly as integers over an interval (int64).
 *  2. The LSB is a float-float pair hi + lo (lo = LSB - hi). A float LSB
 *     alone (1e-7 is 3e-8 off in float) would give a scale error of
 *     3e-8 * 1885 rad = 12 arcsec over 300 turns.
 *  3. The interval rotation vector phi = sum(counts) * LSB (float-float)
 *     + sum(corr) (float-float, Knuth two-sum per sample, so a constant
 *     correction does not leave the same rounding in every interval)
 *     + beta (coning, float: it is small, and zero for a fixed axis).
 *  4. Coning: Savage's two-sample multi-sample form,
 *         beta += 1/2 (alpha_{k-1} + dtheta_{k-1}/6) x dtheta_k,
 *     alpha = running sum of dtheta within the interval. The 1/6 term
 *     (intra-sample coning for a linearly varying rate) is what keeps a
 *     0.1-1 Hz, 1 deg cone below 1 arcsec over 3 h; without it the
 *     residual coning drift is of order Omega_c beta^2/2 (Omega_c h)^2/6.
 *  5. The long-running attitude is the inertial quaternion (instrument ->
 *     inertial) in float-float, updated once per interval with q(phi)
 *     from a float-float series (cos and sin(x)/x by Horner in x = |phi|^2/4,
 *     halving phi until |phi| <= 0.5 rad and squaring back), then
 *     renormalised by one float-float Newton step. Per interval this is
 *     about 2-3 thousand instructions; the error per interval is ~1e-13 rad,
 *     ~1e-8 rad after 1e5 intervals.
 *  6. The Earth rotation is applied analytically from the integer time,
 *     C_ref(t) = R(-u (t - t0)) C_in(t), with the angle Omega (t - t0)
 *     formed in float-float and reduced modulo 2 pi (so days of run time
 *     do not lose accuracy), then evaluated with float sin/cos: an error
 *     of ~1e-7 rad that does not accumulate.
 *  7. Within an interval the per-sample attitude is float and never
 *     accumulated: C_k = C_start R(alpha_k + beta_k), with C_start
 *     re-derived from the float-float state at every interval start.
 * Why not plain float32: each quaternion update rounds by ~6e-8; over
 * 1.1e6 steps, and with a constant rotation making every step's rounding
 * the same, this adds up linearly (the test shows it failing).
 *
 * VELOCITY. Over each interval
 *     dv_ref = sum_k C'_mid,k (dv_k + 1/12 (dv_{k-1} x dtheta_k
 *              + dtheta_{k-1} x dv_k) + 1/24 dtheta_k x (dtheta_k x dv_k))
 * which is Savage's rotation compensation plus sculling, referred to the
 * half-sample attitude (the first-order rotation term 1/2 dtheta x dv
 * vanishes there; the Earth-rate term vanishes because C'_mid includes the
 * Earth rotation at the sample midpoint). dv_ref / duration is the average
 * specific force in reference axes over the interval, (0, 0, g) at rest.
 *
 * COST (x86-64 callgrind, see the report in the issue; Thumb-2 similar):
 * sc_strapdown_step a few hundred instructions, sc_strapdown_end_interval
 * a few thousand; no loops depending on data except the angle halving
 * (only for |phi| > 0.5 rad per interval).
 *
 * FLOAT BUILD. No double arithmetic at run time; int64 integer arithmetic
 * and int64 <-> float conversions (per interval) only.
 */
#ifndef SC_STRAPDOWN_H
#define SC_STRAPDOWN_H

#include <stdint.h>
#include "sc_types.h"
#include "sc_ff.h"

/* Largest number of samples in one interval (sc_strapdown_step returns
 * SC_E_STATE when the interval is full). Bounds the time within an interval
 * (int32 microseconds) and the exactness of the count sums. */
#ifndef SC_STRAPDOWN_MAX_SAMPLES
#define SC_STRAPDOWN_MAX_SAMPLES 1000
#endif
/* Largest accepted sample period, microseconds. */
#ifndef SC_STRAPDOWN_MAX_DT_US
#define SC_STRAPDOWN_MAX_DT_US 1000000
#endif

/* Earth rotation rate, rad/s (MODEL.md). */
#define SC_EARTH_RATE_RAD_S SC_R(7.292115e-5)

typedef struct {
    /* rad per gyro count, as hi + lo with lo = LSB - hi (lo may be 0, at
     * the cost of the LSB's own rounding: 3e-8 relative for 1e-7 in float). */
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
    sc_real_t phi[3];       /* rotation vector of the interval, instrument
                             * axes at its start, rad (rounded to sc_real_t) */
} sc_strapdown_interval_t;

/*
 * The whole integrator state: a plain struct without pointers, so the
 * caller may checkpoint and restore it with memcpy. Fields are readable
 * (t_us is the time at the end of the last sample) but only the functions
 * below may change them. sizeof: 216 bytes (float build), 384 (double).
 */
typedef struct {
    sc_ff_t q_in[4];            /* instrument -> inertial at t_start_us */
    sc_ff_t dtheta_lsb;         /* rad per count */
    sc_ff_t sum_dtheta_corr[3]; /* sum of dtheta_corr in the interval, rad */
    int64_t sum_dtheta_counts[3];
    int64_t t0_us;              /* init time: inertial = reference at t0 */
    int64_t t_start_us;         /* start of the current interval */
    int64_t t_us;               /* end of the last sample */
    sc_real_t q_start[4];       /* instrument -> reference at t_start_us */
    sc_real_t dv_lsb_hi, dv_lsb_lo;
    sc_real_t earth_rate_n;     /* Omega cos(phi), rad/s */
    sc_real_t earth_rate_u;     /* Omega sin(phi), rad/s */
    sc_real_t alpha[3];         /* sum of dtheta in the interval, rad */
    sc_real_t beta[3];          /* coning term of the interval, rad */
    sc_real_t dv_ref[3];        /* interval velocity increment, ref axes */
    sc_real_t dtheta_prev[3];   /* previous sample (kept across intervals) */
    sc_real_t dv_prev[3];
    int32_t n_samples;          /* samples in the current interval */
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
 * C_mid (may be NULL) receives C' at the middle of the sample: the
 * reference <- instrument matrix (flat row-major [9], v_ref = C v_instr)
 * after half of this sample's rotation, with the reference frame taken at
 * the sample's mid time t_us - dt_us/2. For a rate constant over the sample
 * this is the attitude at the mid time; it is the matrix that projects this
 * sample's increments (C_mid * dv ~ integral of C f dt to second order).
 * Float accuracy (~1e-7 rad), not accumulated.
 *
 * Cost: a few hundred instructions (see COST above).
 * Errors, each leaving *sd untouched: SC_E_ARG for a NULL pointer (other
 * than C_mid) or dt_us outside 1..SC_STRAPDOWN_MAX_DT_US; SC_E_NAN for a
 * non-finite correction; SC_E_STATE if *sd is not initialised or the
 * interval already holds SC_STRAPDOWN_MAX_SAMPLES samples (end it first).
 */
sc_status_t sc_strapdown_step(sc_strapdown_t *sd,
                              const int32_t dtheta_counts[3], const sc_real_t dtheta_corr[3],
                              const int32_t dv_counts[3], const sc_real_t dv_corr[3],
                              int32_t dt_us, sc_real_t C_mid[9]);

/*
 * Closes the current interval: rotates the float-float inertial attitude by
 * the interval's rotation vector, reports the interval in *out (may be
 * NULL) and starts the next interval at t_us. An interval of 0 samples
 * changes nothing and reports n_samples = 0, duration 0, zero vectors.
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
 * Earth rotation at t_us), which stays normalised. Best called between
 * intervals; called within one, it also corrects the rest of that interval,
 * but the dv_ref accumulated so far is not re-rotated.
 * Errors: SC_E_ARG (NULL), SC_E_STATE (not initialised), SC_E_NAN
 * (non-finite x); *sd is untouched on error.
 */
sc_status_t sc_strapdown_correct_attitude(sc_strapdown_t *sd, const sc_real_t x_ref[3]);

/*
 * The attitude at t_us (end of the last sample), instrument -> reference,
 * as a normalised quaternion (float accuracy, ~1e-7 rad).
 * Errors: SC_E_ARG (NULL), SC_E_STATE (not initialised).
 */
sc_status_t sc_strapdown_attitude(const sc_strapdown_t *sd, sc_real_t q_ref[4]);

/*
 * Quaternion of the reference frame's Earth rotation since t0 at time
 * t_us: E = R(-u (t_us - t0)), so that q_ref = E * q_in. Exposed for the
 * caller's and the tests' use (for example to express an inertial
 * quantity in reference axes). Errors: SC_E_ARG (NULL), SC_E_STATE.
 */
sc_status_t sc_strapdown_earth_rotation(const sc_strapdown_t *sd, int64_t t_us, sc_real_t E[4]);

#endif /* SC_STRAPDOWN_H */

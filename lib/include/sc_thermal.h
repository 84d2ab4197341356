/*
 * sc_thermal.h - temperature counts -> T (deg C) and dT/dt (C/s) for the six
 * temperature sensors of the unit (docs/MODEL.md "dT/dt ... must be estimated").
 *
 * Channels: 0..2 accelerometer x, y, z; 3..5 gyro x, y, z (the order of
 * temperature_t in docs/INTERFACES.md). Input: one call per temperature message
 * with its utime (us), six int16 counts and the invalid bitmask. Output: a
 * query at any time t (normally the filter's measurement time, which is not
 * synchronous with the temperature samples) gives per channel T(t), dT/dt(t),
 * whether the channel's own estimate is valid and whether it was substituted.
 *
 * ESTIMATOR. Each channel is a 2-state Kalman filter of the constant-rate
 * model  d/dt [T, Tdot] = [Tdot, w],  w white with PSD q (C^2/s^3),
 * measured as z = T + v, var(v) = R = noise_c^2 + lsb_c^2/12 (sensor noise
 * plus uniform quantisation; at the defaults 0.005 C and 1/256 C the noise
 * dithers the quantiser, so quantisation acts as extra white noise). The
 * exact discrete model is used with the real sample spacing dt (jitter and
 * missing samples are handled by the time update alone). After the start-up
 * transient the gain is that of the steady-state alpha-beta tracker; in
 * continuous time with r = R*dt:
 *     bandwidth       w0   = (q / r)^(1/4)                        rad/s
 *     rate estimate   Tdot_est = w0^2/(s^2 + sqrt2 w0 s + w0^2) Tdot
 *                     (2nd-order Butterworth of the true rate)
 *     rate lag        tau_lag = sqrt2 / w0   (DC group delay: on a curved
 *                     profile Tdot_est(t) ~ Tdot(t - tau_lag); zero error on
 *                     a linear ramp: the tracker is type 2)
 *     rate noise      sigma_rate = sqrt(r w0^3 / (2 sqrt2))
 *     T noise         sigma_T    = sqrt(r 3 w0 / (2 sqrt2))
 *     T on constant curvature: T_est = T - Tddot / w0^2 (tiny: 4e-4 C for
 *                     the A = 20 C, tau = 600 s self-heating at its start)
 * sc_thermal_expected() evaluates these for a configuration.
 *
 * TUNING. q is the one knob; it trades rate noise (~ w0^1.5) against lag
 * (~ 1/w0). sc_thermal_tune_for_lag() sets q for a chosen lag. The default
 * lag is 4 s: at 10 Hz and the default noise that is w0 = 0.354 rad/s,
 * q = 4.1e-8 C^2/s^3, predicted sigma_rate = 2.0e-4 C/s, sigma_T = 1.0e-3 C.
 * Why 4 s: the lag biases gyro.bias_tdot by about -tau_lag/tau for a
 * self-heating time constant tau (below), -0.7 % at tau = 600 s, far inside
 * the 10x-below-a-priori goal; the rate noise, times bias_tdot = 30 deg/h
 * per C/s, is 0.006 deg/h over a ~4 s correlation time, far below the nav
 * gyro's own ARW over the same time (~0.15 deg/h). Its errors-in-variables
 * attenuation of bias_tdot, sigma_rate^2 / var_p (below), is 0.08 % on the
 * single exponential but 1.2 % in the full model on a two-time-constant
 * record, where little of Tdot is independent of T: shortening the lag
 * trades lag bias for noise bias (~ tau_lag^-3), and 4 s is close to the
 * minimum of their sum there.
 *
 * MEASURED at the defaults (tests/test_thermal.c: 10 Hz with +-3 ms jitter,
 * 0.005 C Gaussian noise, 1/256 C quantisation, six channels pooled, query
 * 37 ms after each sample, first 60 s skipped; the float build prints the
 * same digits as the double build):
 *   linear ramp 0.01 C/s, 60 -> 96 C: rate bias -5e-8 C/s, rate RMS 2.03e-4
 *       C/s, T bias -4e-6 C, T RMS 0.99e-3 C (naive sample difference:
 *       rate RMS 7.3e-2 C/s)
 *   self-heating A = 20 C, tau = 600 s: lag 3.99 s, rate RMS 2.11e-4 C/s
 *       (2.02e-4 after removing the lag)
 *   self-heating 6 C / 200 s + 14 C / 1500 s: lag 3.99 s, rate RMS 2.18e-4
 *   chamber sinusoid +-5 C, 1800 s (+-0.017 C/s): lag 3.99 s, rate RMS
 *       2.66e-4 C/s (2.02e-4 after removing the lag)
 *   chamber triangle +-0.01 C/s (rate steps 0.02 C/s): equivalent delay
 *       4.01 s, rate error < 1e-3 C/s from 14.9 s after a corner, bias on
 *       the straight parts < 5e-7 C/s
 *   after a (re)start: valid (rate sigma < 1e-3 C/s) after 3.2 s
 *
 * EFFECT ON gyro.bias_tdot. If Tdot_est(t) = Tdot(t - tau_lag) ~ Tdot -
 * tau_lag Tddot, a true drift k Tdot fitted by k_est Tdot_est gives, to first
 * order, k_est = k (1 + tau_lag beta - sigma_rate^2 / var_p), where beta is
 * the Tdot-coefficient of the least-squares projection of Tddot onto the
 * other regressors and var_p the variance of Tdot not explained by them
 * (the second term is the errors-in-variables attenuation by the rate
 * noise). For a single exponential Tddot = -Tdot/tau, so beta = -1/tau and
 * k_est = k (1 - tau_lag/tau) ~ k / (1 + tau_lag/tau); but then 1, T and
 * Tdot are collinear (corr(T, Tdot) = -1), so bias_tdot is only separable
 * if bias_tc is known (fit {1, Tdot_est}). Measured, k = 30 deg/h per C/s:
 *   tau = 600 s, fit {1, Tdot_est}: k_est/k - 1 = -0.74 % (29.78), predicted
 *       -0.74 % = -0.66 % lag + -0.08 % noise
 *   200 s + 1500 s, fit {1, T_est, Tdot_est} (the calibration's model):
 *       -3.36 % (28.99), predicted -3.47 % = -2.26 % lag + -1.21 % noise.
 * The lag term grows with tau_lag and the noise term as tau_lag^-3; for the
 * two-time-constant record their sum is near its minimum at 4-4.5 s. A
 * calibration that can run tau_lag behind real time can remove the lag term
 * by pairing the estimate queried at t + tau_lag with the gyro data of t.
 *
 * VALIDITY. A channel's own estimate is valid when it has been
 * (re)initialised, its rate sigma (from the filter covariance) is below
 * rate_sigma_valid_c_s (about 3 s of samples after a (re)start), it is not
 * stuck, and its last accepted sample is at most gap_us before the query
 * time. Queries more than gap_us before the newest message time are also
 * invalid (the estimate is only extrapolated over short spans).
 *
 * ROBUSTNESS (every outcome counted in sc_thermal_stats_t):
 *  - a sample whose invalid bit is set is not used (rej_flagged);
 *  - a message whose utime is not later than the previous accepted one is
 *    rejected whole (rej_time) and changes nothing else;
 *  - a message more than gap_us after the previous one (gaps) restarts every
 *    channel: T from the next sample, rate from zero with sigma
 *    SC_THERMAL_RATE_SIGMA0; a channel without accepted samples for more than
 *    gap_us restarts the same way; each restart of a channel that had an
 *    estimate counts in reinits;
 *  - a count at int16 full scale (-32768, 32767: saturation/error codes) or
 *    outside [min_c, max_c] is rejected (rej_absurd);
 *  - a channel whose count has not changed for stuck_us while the noise model
 *    says it must move is declared stuck (stuck_events), its estimate is
 *    dropped, its samples are rejected (rej_stuck) until the count changes,
 *    then it restarts. "Must move": noise_c >= lsb_c/2 (the noise alone
 *    changes the count with probability >= 0.32 per sample, so 100 equal
 *    samples have probability < 1e-16), or |Tdot_est| at the start of the
 *    run times its duration reaches 2 LSB. A frozen reading is used for up
 *    to stuck_us before it is detected (it pulls the rate towards zero).
 *  - at query time an invalid channel is substituted by the mean of the valid
 *    channels of its kind (accelerometer or gyro), else of all valid
 *    channels; out->substituted says which. No valid channel: SC_E_STATE with
 *    all outputs 0. No output is ever NaN or infinite.
 *
 * COST (callgrind, x86-64 -O2, float build; double within 5 %): 877
 * instructions per update (a message of six channels: about 30 flops and one
 * division per channel), 352 per query. Fixed: no loop but over the six
 * channels. Cortex-M4F (-O2): 3.0 KiB of code, at most 64 bytes of stack,
 * no soft-double calls.
 *
 * MEMORY: sc_thermal_t is 296 bytes (float), 480 bytes (double); plain
 * data, no pointers: checkpoint and restore it with memcpy.
 *
 * NUMERICS: T is held per channel as an offset from the last accepted count
 * (exact integer) so float round-off of T ~ 100 C cannot bias the rate; time
 * differences are int64 us, converted to real seconds only when they are
 * within gap_us (int32 range).
 */
#ifndef SC_THERMAL_H
#define SC_THERMAL_H

#include "sc_types.h"

#define SC_THERMAL_NCH 6        /* channels: accel x,y,z then gyro x,y,z */
#define SC_THERMAL_ACC_MASK 0x07u
#define SC_THERMAL_GYRO_MASK 0x38u
#define SC_THERMAL_ALL_MASK 0x3Fu

/* Rate sigma (C/s) a channel starts with after a (re)start; it exceeds any
 * self-heating or chamber rate, so it barely pulls the first estimate. */
#ifndef SC_THERMAL_RATE_SIGMA0
#define SC_THERMAL_RATE_SIGMA0 SC_R(0.1)
#endif

/* sc_thermal_config_t and sc_thermal_stats_t: sc_types.h */

/* Per-channel state (internal; documented for checkpoint readers). */
typedef struct {
    sc_real_t t_rel_c;          /* T - last_counts * lsb, at the state time */
    sc_real_t rate_c_s;         /* dT/dt */
    sc_real_t p11, p12, p22;    /* covariance (C^2, C^2/s, C^2/s^2) */
    sc_real_t run_rate_c_s;     /* rate estimate when the count last changed */
    int32_t age_us;             /* state time - last accepted sample time */
    int32_t run_us;             /* time the count has been unchanged */
    int16_t last_counts;        /* last plausible count (T origin when live) */
    uint8_t flags;              /* SC_THERMAL_F_* (internal) */
} sc_thermal_channel_t;

/* What sc_thermal_init derives from a configuration. */
typedef struct {
    sc_real_t lsb_c, r_c2, q, p22_valid;
    int32_t gap_us, stuck_us;
    int16_t min_counts, max_counts;      /* plausible counts, inclusive */
} sc_thermal_consts_t;

typedef struct {
    int64_t t_us;               /* time of the newest accepted message */
    sc_thermal_channel_t ch[SC_THERMAL_NCH];
    sc_thermal_stats_t stats;
    sc_thermal_consts_t k;      /* derived from the configuration */
    uint8_t flags;              /* started, noise dithers (internal) */
} sc_thermal_t;

typedef struct {
    sc_real_t temp_c[SC_THERMAL_NCH];    /* T at the query time, deg C */
    sc_real_t rate_c_s[SC_THERMAL_NCH];  /* dT/dt, C/s */
    uint8_t valid;              /* bit i: channel i's own estimate is valid */
    uint8_t substituted;        /* bit i: channel i holds a substitute */
    uint8_t stuck;              /* bit i: channel i is declared stuck */
    uint8_t ever;               /* bit i: channel i has had an estimate */
} sc_thermal_out_t;

/* Predicted steady-state behaviour of a configuration (continuous-time
 * formulas above) at a nominal sample period. */
typedef struct {
    sc_real_t bandwidth_rad_s;  /* w0 */
    sc_real_t lag_s;            /* tau_lag = sqrt2 / w0 */
    sc_real_t rate_noise_c_s;   /* sigma_rate */
    sc_real_t temp_noise_c;     /* sigma_T */
} sc_thermal_expect_t;

/* Defaults above. SC_E_ARG if cfg is NULL. */
sc_status_t sc_thermal_config_default(sc_thermal_config_t *cfg);

/* Sets cfg->rate_psd so that the rate lag is lag_s at the nominal sample
 * period period_us, from cfg's lsb_c and noise_c: q = (sqrt2/lag)^4 R dt.
 * SC_E_ARG for NULL, lag_s not in (0, 1000], period_us not in (0, 10 s]
 * or lsb_c/noise_c out of range. */
/* [lib/ref: verification builds only, not in the firmware library] */
sc_status_t sc_thermal_tune_for_lag(sc_thermal_config_t *cfg, sc_real_t lag_s,
                                    int32_t period_us);

/* Predicted bandwidth, lag and noise of cfg at period_us. SC_E_ARG as above. */
/* [lib/ref: verification builds only, not in the firmware library] */
sc_status_t sc_thermal_expected(const sc_thermal_config_t *cfg, int32_t period_us,
                                sc_thermal_expect_t *out);

/* Initialises th (all channels without estimate, stats zero). cfg NULL means
 * the defaults. SC_E_ARG for NULL th or a configuration out of range
 * (lsb_c <= 0, noise_c < 0, rate_psd <= 0, rate_sigma_valid_c_s <= 0,
 * min_c >= max_c, gap_us not in (0, 60 s], stuck_us <= 0, non-finite). */
sc_status_t sc_thermal_init(sc_thermal_t *th, const sc_thermal_config_t *cfg);

/* One temperature message: utime_us, counts[6] (accel x,y,z, gyro x,y,z),
 * invalid_mask bit i = channel i invalid (bits 6.. ignored). Time-updates
 * every live channel to utime_us and measurement-updates it with its
 * sample. Returns SC_OK if at least one sample was used, SC_E_REJECTED if
 * none was (including a non-increasing utime), SC_E_ARG for NULL. Cost: one
 * 2-state update per channel (see COST). */
sc_status_t sc_thermal_update(sc_thermal_t *th, int64_t utime_us,
                              const int16_t counts[SC_THERMAL_NCH],
                              uint32_t invalid_mask);

/* T and dT/dt of every channel at t_us, extrapolated from the newest
 * estimate by the rate (t_us may be before or after the newest sample, by
 * at most gap_us). Does not modify th. SC_OK if every channel has a value
 * (own or substituted), SC_E_STATE if no channel is valid (outputs 0),
 * SC_E_ARG for NULL. */
sc_status_t sc_thermal_query(const sc_thermal_t *th, int64_t t_us,
                             sc_thermal_out_t *out);

/* Copy of the counters. SC_E_ARG for NULL. */
sc_status_t sc_thermal_get_stats(const sc_thermal_t *th, sc_thermal_stats_t *out);

/* The constants sc_thermal_init derives from cfg (a restored checkpoint
 * must hold exactly these). SC_E_ARG for a configuration it refuses. */
sc_status_t sc_thermal_consts(const sc_thermal_config_t *cfg, sc_thermal_consts_t *k);

#endif /* SC_THERMAL_H */

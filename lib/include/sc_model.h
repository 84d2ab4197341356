/*
 * sc_model.h - the calibration model: compensation of raw increments with
 * the current estimates, the per-sample sums an interval needs, and the
 * rows of F (attitude rows only) and H built from them (docs/MODEL.md).
 *
 * Conventions. Instrument frame b, computed level frame c (E, N, U).
 * C' (flat row-major [9]) maps b -> c. Parameter values p are kept in the
 * internal units of sc_params.h (mg, ppm, deg/h, ...), indexed by state.
 * The error state is dp = p_true - p_estimate; after compensation with the
 * estimates the residual sensor errors are, to first order,
 *     dw = Mg [ (dTheta + diag(ds_g dT_g)) w + db_g + db_g,tc dT_g + db_g,tdot dTdot_g + dGs f ]
 *     df = Ma [ (dGamma + diag(ds_a dT_a)) f + db_a + db_a,tc dT_a ] + (w' x + [w x]^2) dr
 * (the last term with the lever-arm group: the accelerometers sit at r from
 * the rotation centre, instrument axes, w the rate relative to the Earth;
 * the estimate's own lever effect is removed from the increments)
 * with Mg = (I + Theta^ + diag(s_g^ dT_g))^-1, Ma likewise (the estimates'
 * own scale), so the Jacobians stay exact for the large MEMS errors too.
 * Error dynamics in the computed frame (derivation: docs/MODEL-NOTES.md):
 *     dx/dt = -u^ x x + C' dw + (du_E, du_N, 0)
 * and the measurement of one interval [t0, t1] of length T:
 *     z = (1/T) sum C' dv^ - f_ref = xbar x f_ref + (1/T) int C' df dt
 * where xbar, the mean attitude error over the interval, equals
 * x(t1) - int (t1 - t)/T C' dw dt: that correction (Bh below) keeps the
 * interval-averaged measurement free of a half-interval lag.
 *
 * Cost: sc_model_acc_sample is 63 multiply-adds (base groups);
 * sc_model_build is O(n) with small constants. No state, no allocation.
 */
#ifndef SC_MODEL_H
#define SC_MODEL_H

#include "sc_types.h"
#include "sc_params.h"

/* Compensation terms built from the estimates and the temperatures. */
typedef struct {
    sc_real_t Mg[9], Eg[9];  /* (I + A_g)^-1 and (I + A_g)^-1 - I, gyros */
    sc_real_t Ma[9], Ea[9];  /* the same for the accelerometers */
    sc_real_t bg[3];         /* total gyro bias, rad/s (incl. temperature terms) */
    sc_real_t ba[3];         /* total accelerometer bias, m/s^2 */
    sc_real_t mbg[3], mba[3];/* Mg bg, Ma ba: the per-sample bias terms / dt */
#if SC_WITH_GSENS
    sc_real_t Gs[9];         /* g-sensitivity, rad/s per m/s^2 */
#endif
#if SC_WITH_LEVER
    sc_real_t lever[3];      /* m, instrument axes */
#endif
} sc_comp_t;

/* Temperatures as the model uses them (deg C and C/s; dT = T - t_ref). */
typedef struct {
    sc_real_t dT_a[3];
    sc_real_t dT_g[3];
    sc_real_t Tdot_g[3];
} sc_model_temps_t;

/* Builds the compensation from estimates p[SC_N_STATES] (internal units).
 * SC_E_NAN if the estimates are not finite or I + A is singular. */
sc_status_t sc_model_comp(const sc_real_t p[SC_N_STATES], const sc_model_temps_t *t,
                          sc_comp_t *out);

/* Corrections to add to raw increments (dtheta_raw = counts * LSB, rad;
 * dv_raw, m/s) over dt_s seconds so that raw + corr is the compensated
 * increment. w_prev (lever-arm group only, else ignored; may be NULL) is
 * the previous sample's compensated rate, rad/s: read, then set to this
 * sample's. The
 * lever effect of sample s is (w_s - w_{s-1}) x r + w_s x (w_s x r) dt,
 * the same discrete form as the sums of sc_model_acc_sample. */
void sc_model_correction(const sc_comp_t *c, const sc_real_t dtheta_raw[3],
                         const sc_real_t dv_raw[3], sc_real_t dt_s, sc_real_t w_prev[3],
                         sc_real_t corr_dtheta[3], sc_real_t corr_dv[3]);

/* Compensated rate (rad/s) of a raw increment over dt_s, without the
 * g-sensitivity: what the lever-arm terms use. When the compensation
 * changes (at an interval boundary) the caller re-derives w_prev of
 * sc_model_correction from the previous raw sample with it, so that a new
 * estimate does not look like an angular acceleration. */
#if SC_WITH_LEVER
void sc_model_comp_rate(const sc_comp_t *c, const sc_real_t dtheta_raw[3], sc_real_t dt_s,
                        sc_real_t w[3]);
#endif

/* Per-interval sums. While an interval runs, the sums of its two halves
 * (split at `split` s from its start, normally half the filter period) are
 * kept apart: G0, G1 (and A1 with the g-sensitivity group) hold the first
 * half's, G0t, G1t (A1t) the second half's. sc_model_acc_finish turns them
 * into each sum's total (G0, G1, A1) and its first moment in time
 * (G0t = sum C' dt tau, tau the time of the sample's midpoint since the
 * interval start, and so on), the moment from a fit linear in time over
 * the interval. Done this way the per-sample work is 63 multiply-adds
 * instead of 99; the moments are needed only for the half-interval term
 * Bh, see there for what the fit costs in accuracy. */
typedef struct {
    sc_real_t T;          /* interval length so far, s */
    sc_real_t T1;         /* of which in the first half, s */
    sc_real_t split;      /* start of the second half, s from the interval start */
    sc_real_t G0[9];      /* sum C' dt                        (b -> c) */
    sc_real_t G1[27];     /* G1[3*(3l+j)+r] = sum C'[r][l] dtheta_j */
    sc_real_t G0t[9];     /* sum C' dt tau                    (when finished) */
    sc_real_t G1t[27];    /* sum C'[r][l] dtheta_j tau        (when finished) */
    sc_real_t A1[27];     /* A1[3*(3l+j)+r] = sum C'[r][l] dv_j */
#if SC_WITH_GSENS
    sc_real_t A1t[27];
#endif
#if SC_WITH_LEVER
    sc_real_t L[9];       /* sum C' ([dw x] + [w x]^2 dt)  (dw: rate change) */
    sc_real_t w_prev[3];  /* previous sample's rate, rad/s (kept across intervals) */
#endif
    int32_t n;            /* samples in the interval */
    int32_t finished;     /* sc_model_acc_finish done: totals and moments */
} sc_model_acc_t;

/* Clears the sums of a new interval whose second half starts split_s after
 * its start (the lever group's previous rate is kept). */
void sc_model_acc_reset(sc_model_acc_t *a, sc_real_t split_s);

/* Adds one sample: C' at the sample's midpoint, compensated increments,
 * dt_s its length. Not after sc_model_acc_finish. dv is the specific-force
 * increment the scale and misalignment columns (and the g-sensitivity
 * ones) are built on: the library passes the noise-free g C'^T e3 dt rather
 * than the measured increment, whose noise is also in z
 * (docs/MODEL-NOTES.md). */
void sc_model_acc_sample(sc_model_acc_t *a, const sc_real_t C[9],
                         const sc_real_t dtheta[3], const sc_real_t dv[3], sc_real_t dt_s);

/* The angle an interval (finished) turned, rad: |sum C' dtheta|, the
 * compensated increments in the computed frame (from G1). */
sc_real_t sc_model_acc_turn(const sc_model_acc_t *a);

/* Ends the interval's sums: halves -> totals and moments. If a half is
 * empty (an interval shorter than the split) the moments take the sums as
 * constant over the interval. SC_E_STATE if empty or already finished. */
sc_status_t sc_model_acc_finish(sc_model_acc_t *a);

/* The rows of one filter cycle. phi_top is row-major 3 x n: the attitude
 * rows of the transition matrix over the interval, [A | B] with
 * A = I - [u^ x] T (columns 0..2) and B the parameters' and Earth-rate
 * states' effect (mrad per internal unit); the other rows of Phi are the
 * identity. H is row-major 3 x n (mg per internal unit); z in mg; r_mg2
 * the measurement variance per component (mg^2). */
typedef struct {
    sc_real_t phi_top[3 * SC_N_STATES];
    sc_real_t H[3 * SC_N_STATES];
    sc_real_t z[3];
    sc_real_t r_mg2;
    sc_real_t q_att_mrad2; /* attitude process noise over the interval, mrad^2 */
    sc_real_t r3_mg2;      /* variance the |f| - g component is used with:
                              r_mg2, plus the shared second-order term
                              of sc_model_magnitude */
} sc_model_rows_t;

typedef struct {
    sc_real_t gravity;      /* m/s^2, f_ref = (0, 0, gravity) */
    sc_real_t u_hat[3];     /* Earth rate used by the integrator, computed frame, rad/s */
    sc_real_t gyro_arw;     /* rad/sqrt(s) */
    sc_real_t acc_vrw;      /* (m/s)/sqrt(s) */
    sc_real_t dv_lsb;       /* m/s per count (quantisation noise of the mean) */
} sc_model_env_t;

/* Builds A, B, H, z, r for the interval in `a` (finished) with velocity
 * increment dv_ref (computed frame, m/s). SC_E_STATE for an empty or
 * unfinished interval,
 * SC_E_NAN for non-finite inputs. */
sc_status_t sc_model_build(const sc_model_acc_t *a, const sc_comp_t *c,
                           const sc_model_temps_t *t, const sc_model_env_t *env,
                           const sc_real_t dv_ref[3], sc_model_rows_t *out);

/* The third component, |f| - g, carries a second-order term
 * q = g |x_h|^2 / 2 of the horizontal tilt error x_h (docs/MODEL-NOTES.md
 * "The magnitude's second-order term"). Given the tilt block of P (Pt,
 * mrad^2, row-major 2 x 2) and of the mean (x_tilt, mrad), this sets
 * o->r3_mg2, the variance the component is used with: r_mg2 plus var(q)
 * as if shared by SC_MAG_SHARED_S seconds of intervals of length T s. It
 * returns 1 when the component is to be deferred: E[q]^2 above
 * SC_MAG_DEFER_RATIO r_mg2 (no inflation can represent a bias shared by
 * every measurement; the information comes back whenever the tilt is
 * resolved). O(1). */
int sc_model_magnitude(const sc_real_t Pt[4], const sc_real_t x_tilt[2], sc_real_t gravity,
                       sc_real_t T, sc_model_rows_t *o);

#endif /* SC_MODEL_H */

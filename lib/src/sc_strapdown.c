/*
 * sc_strapdown.c - strapdown attitude integrator (see sc_strapdown.h for
 * the frames, the API and the precision design).
 *
 * Split of the work:
 *  - per sample (sc_strapdown_step, float): corrected increments, exact
 *    integer count sums, float-float correction sums, the coning term, the
 *    mid-time attitude q_start q(phi_mid) with the Earth rotation since the
 *    last fold, and the velocity increment (sculling);
 *  - per fold (fold(), float-float; at every interval end and at least
 *    every SC_STRAPDOWN_FOLD_SAMPLES samples or SC_STRAPDOWN_FOLD_ANGLE_RAD):
 *    the rotation vector since the last fold, q(phi), the inertial
 *    quaternion update and renormalisation, and the float start attitude
 *    q_start = E(t) q_in for the samples that follow.
 */
#include <string.h>
#include "sc_strapdown_priv.h"
#include "sc_math.h"
#include "sc_attr.h"

/*
 * Float-float constants. In the float build the low parts are rounded from
 * double constant expressions at COMPILE time (static const initialisers
 * must be constant expressions), so no double arithmetic runs on the target.
 * In the double build the float-float pair is double-double; Omega's low
 * part is left 0 (its double rounding is 1e-16 relative, 1e-16 rad/3 h).
 */
#if SC_REAL_DOUBLE
static const sc_real_t omega_us_hi = 7.292115e-11; /* rad per microsecond */
static const sc_real_t omega_us_lo = 0.0;
static const sc_real_t two_pi_hi = 6.283185307179586;
static const sc_real_t two_pi_lo = 2.4492935982947064e-16;
/* below this |phi|^2 the per-sample float series is exact to 1e-15 */
#define SMALL_ANGLE2 SC_R(1e-2)
#else
static const sc_real_t omega_us_hi = (float)7.292115e-11;
static const sc_real_t omega_us_lo = (float)(7.292115e-11 - (double)(float)7.292115e-11);
static const sc_real_t two_pi_hi = (float)6.283185307179586;
static const sc_real_t two_pi_lo = (float)(6.283185307179586 - (double)(float)6.283185307179586);
/* below this |phi|^2 the per-sample float series is exact to 1e-7 */
#define SMALL_ANGLE2 SC_R(1.0)
#endif

#define ONE_SIXTH (SC_R(1.0) / SC_R(6.0))
#define ONE_TWELFTH (SC_R(1.0) / SC_R(12.0))
#define ONE_24TH (SC_R(1.0) / SC_R(24.0))

/* ------------------------------------------------------------------ */
/* float helpers                                                       */

/* Quaternion of a rotation vector r (rad), float. Series up to |r|^6 for
 * small angles (per-sample and per-interval angles: no libm call), the
 * exact sin/cos form otherwise. */
static inline void quat_of_rotvec(const sc_real_t r[3], sc_real_t q[4])
{
    sc_real_t a2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    sc_real_t s;
    if (a2 < SMALL_ANGLE2) {
        q[0] = SC_R(1.0) - a2 * (SC_R(1.0) / SC_R(8.0)
               - a2 * (SC_R(1.0) / SC_R(384.0) - a2 * (SC_R(1.0) / SC_R(46080.0))));
        s = SC_R(0.5) - a2 * (SC_R(1.0) / SC_R(48.0)
            - a2 * (SC_R(1.0) / SC_R(3840.0) - a2 * (SC_R(1.0) / SC_R(645120.0))));
        q[1] = s * r[0];
        q[2] = s * r[1];
        q[3] = s * r[2];
    } else {
        sc_quat_from_rotvec(r, q);
    }
}

static inline void cross3(const sc_real_t a[3], const sc_real_t b[3], sc_real_t o[3])
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}

static inline void v3_copy(const sc_real_t a[3], sc_real_t o[3])
{
    o[0] = a[0];
    o[1] = a[1];
    o[2] = a[2];
}

/* o = ka a + kb b (o may alias a or b) */
static inline void v3_lin2(sc_real_t ka, const sc_real_t a[3], sc_real_t kb, const sc_real_t b[3],
                           sc_real_t o[3])
{
    o[0] = ka * a[0] + kb * b[0];
    o[1] = ka * a[1] + kb * b[1];
    o[2] = ka * a[2] + kb * b[2];
}

/* q *= 1/|q| to first order (|q| within ~1e-5 of 1): 11 operations. */
static inline void quat_renorm1(sc_real_t q[4])
{
    sc_real_t n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    sc_real_t f = SC_R(1.5) - SC_R(0.5) * n2;
    q[0] *= f;
    q[1] *= f;
    q[2] *= f;
    q[3] *= f;
}

/* ------------------------------------------------------------------ */
/* float-float helpers                                                 */

/* Hamilton product in float-float: out[i] = sum_k +-p[k] q[i ^ k], the
 * signs as bits of NEG (bit 4 i + k set: minus). A loop rather than the 16
 * products written out: the same arithmetic in a quarter of the code
 * (it runs once per fold). */
static void ff_quat_mul(const sc_ff_t p[4], const sc_ff_t q[4], sc_ff_t out[4])
{
    /* minus: i = 0: k = 1, 2, 3; i = 1: k = 3; i = 2: k = 1; i = 3: k = 2 */
    static const unsigned NEG = 0x428Eu;
    unsigned i, k;
    for (i = 0; i < 4u; i++) {
        sc_ff_t acc = sc_ff_mul(p[0], q[i]);
        for (k = 1; k < 4u; k++) {
            const sc_ff_t t = sc_ff_mul(p[k], q[i ^ k]);
            acc = ((NEG >> (4u * i + k)) & 1u) != 0u ? sc_ff_sub(acc, t) : sc_ff_add(acc, t);
        }
        out[i] = acc;
    }
}

/* Normalises q: one float-float Newton step for |q|^-1 from the
 * float estimate (quadratic convergence: u -> u^2). */
SC_COLD static sc_status_t ff_quat_normalize(sc_ff_t q[4])
{
    sc_ff_t n2 = sc_ff_add(sc_ff_add(sc_ff_sqr(q[0]), sc_ff_sqr(q[1])),
                           sc_ff_add(sc_ff_sqr(q[2]), sc_ff_sqr(q[3])));
    sc_real_t r0, d;
    sc_ff_t t, r;
    int i;
    if (!sc_isfinite(n2.hi) || !(n2.hi > SC_R(0.0))) {
        return SC_E_NAN;
    }
    r0 = SC_R(1.0) / sc_sqrt(n2.hi);
    t = sc_ff_mul_r(sc_ff_mul_r(n2, r0), r0);     /* ~1 */
    d = (SC_R(1.0) - t.hi) - t.lo;                 /* exact first difference */
    r = sc_ff_fast_two_sum(r0, SC_R(0.5) * r0 * d);
    for (i = 0; i < 4; i++) {
        q[i] = sc_ff_mul(q[i], r);
    }
    return SC_OK;
}

/* 1 - x v / d: one Horner step of the series below (one copy for both) */
static SC_NOINLINE sc_ff_t ff_one_minus_ratio(sc_ff_t x, sc_ff_t v, sc_real_t d)
{
    return sc_ff_sub(sc_ff_make(SC_R(1.0), SC_R(0.0)), sc_ff_div_r(sc_ff_mul(x, v), d));
}

/*
 * Quaternion of the rotation vector phi in float-float:
 * q = (cos(a/2), sin(a/2)/a phi), a = |phi|, by Horner in x = a^2/4:
 * cos = 1 - x/(1*2) (1 - x/(3*4) (1 - ...)), sin(y)/y = 1 - x/(2*3) (1 - ...).
 * phi is halved until a <= 0.5 (x <= 1/16; 6 terms leave < 2e-16) and the
 * result squared back; typical interval angles (a < 0.063, x < 1e-3) need
 * only 3 terms (last omitted term < 3e-17).
 */
SC_COLD static void ff_quat_of_rotvec(const sc_ff_t phi_in[3], sc_ff_t q[4])
{
    const sc_ff_t one = sc_ff_make(SC_R(1.0), SC_R(0.0));
    sc_ff_t phi[3], a2, x, c, s;
    int halvings = 0, n, nterms, i;
    for (i = 0; i < 3; i++) {
        phi[i] = phi_in[i];
    }
    a2 = sc_ff_add(sc_ff_add(sc_ff_sqr(phi[0]), sc_ff_sqr(phi[1])), sc_ff_sqr(phi[2]));
    while (a2.hi > SC_R(0.25) && halvings < 64) {
        for (i = 0; i < 3; i++) {
            phi[i] = sc_ff_scale(phi[i], SC_R(0.5));
        }
        a2 = sc_ff_scale(a2, SC_R(0.25));
        halvings++;
    }
    x = sc_ff_scale(a2, SC_R(0.25));
    nterms = (x.hi < SC_R(1e-3)) ? 3 : 6;
    c = one;
    s = one;
    for (n = nterms; n >= 1; n--) {
        sc_real_t k2 = (sc_real_t)(2 * n);
        c = ff_one_minus_ratio(x, c, (k2 - SC_R(1.0)) * k2);
        s = ff_one_minus_ratio(x, s, k2 * (k2 + SC_R(1.0)));
    }
    s = sc_ff_scale(s, SC_R(0.5));
    q[0] = c;
    for (i = 0; i < 3; i++) {
        q[i + 1] = sc_ff_mul(s, phi[i]);
    }
    while (halvings-- > 0) {
        /* q^2 = (w^2 - |v|^2, 2 w v) for a rotation quaternion */
        sc_ff_t v2 = sc_ff_add(sc_ff_add(sc_ff_sqr(q[1]), sc_ff_sqr(q[2])), sc_ff_sqr(q[3]));
        sc_ff_t w2 = sc_ff_scale(q[0], SC_R(2.0));
        for (i = 1; i < 4; i++) {
            q[i] = sc_ff_mul(w2, q[i]);
        }
        q[0] = sc_ff_sub(sc_ff_sqr(q[0]), v2);
    }
}

/* ------------------------------------------------------------------ */
/* Earth rotation                                                      */

/* E = R(-u dt) for dt_us microseconds: the angle Omega dt in float-float,
 * reduced modulo 2 pi, then float sin/cos (error ~1e-7 rad, any dt). */
SC_COLD SC_NOINLINE void sc_strapdown_earth_quat(const sc_strapdown_t *sd, int64_t dt_us, sc_real_t E[4])
{
    const sc_ff_t omega = sc_ff_make(omega_us_hi, omega_us_lo);
    const sc_ff_t two_pi = sc_ff_make(two_pi_hi, two_pi_lo);
    sc_ff_t a = sc_ff_mul(sc_ff_from_i64(dt_us), omega);
    sc_real_t turns = sc_floor(a.hi / two_pi_hi);
    sc_real_t c, s, ch, sh, inv_omega = SC_R(1.0) / SC_EARTH_RATE_RAD_S;
    a = sc_ff_sub(a, sc_ff_mul_r(two_pi, turns));
    a = sc_ff_scale(a, SC_R(0.5));
    c = sc_cos(a.hi);
    s = sc_sin(a.hi);
    ch = c - s * a.lo;
    sh = s + c * a.lo;
    E[0] = ch;
    E[1] = SC_R(0.0);
    E[2] = -sh * (sd->earth_rate_n * inv_omega);
    E[3] = -sh * (sd->earth_rate_u * inv_omega);
    (void)sc_quat_normalize(E); /* unit by construction; fails only if not finite */
}

/* q_start = E(t_fold) * q_in (float), the reference attitude at the
 * last fold. */
static void refresh_start(sc_strapdown_t *sd)
{
    sc_real_t E[4], qi[4];
    int i;
    sc_strapdown_earth_quat(sd, sd->t_fold_us - sd->t0_us, E);
    for (i = 0; i < 4; i++) {
        qi[i] = sd->q_in[i].hi;
    }
    sc_quat_mul(E, qi, sd->q_start);
    (void)sc_quat_normalize(sd->q_start); /* product of unit quaternions: cannot fail */
}

static void reset_fold(sc_strapdown_t *sd)
{
    int i;
    for (i = 0; i < 3; i++) {
        sd->sum_dtheta_counts[i] = 0;
        sd->sum_dtheta_corr[i] = sc_ff_make(SC_R(0.0), SC_R(0.0));
        sd->alpha[i] = SC_R(0.0);
        sd->beta[i] = SC_R(0.0);
    }
    sd->n_fold = 0;
    sd->t_fold_us = sd->t_us;
}

static void reset_interval(sc_strapdown_t *sd)
{
    sd->dv_ref[0] = SC_R(0.0);
    sd->dv_ref[1] = SC_R(0.0);
    sd->dv_ref[2] = SC_R(0.0);
    sd->n_samples = 0;
    sd->interval_us = 0;
}

/*
 * The fold: rotates the float-float inertial attitude by the rotation
 * vector accumulated since the last fold,
 *   phi = sum(counts) * LSB + sum(corr) + beta   (float-float),
 * and restarts the rotation accumulators and the float start attitude at
 * t_us. Commits nothing unless it succeeds (SC_E_NAN: not finite, which
 * finite inputs cannot produce). About 2.5 thousand instructions.
 */
SC_SMALL static sc_status_t fold(sc_strapdown_t *sd)
{
    sc_ff_t phi[3], dq[4], qn[4];
    int i;
    if (sd->n_fold == 0) {
        return SC_OK;
    }
    for (i = 0; i < 3; i++) {
        phi[i] = sc_ff_mul(sc_ff_from_i64(sd->sum_dtheta_counts[i]), sd->dtheta_lsb);
        phi[i] = sc_ff_add(phi[i], sd->sum_dtheta_corr[i]);
        phi[i] = sc_ff_add_r(phi[i], sd->beta[i]);
        if (!sc_isfinite(phi[i].hi) || !sc_isfinite(phi[i].lo)) {
            return SC_E_NAN;
        }
    }
    ff_quat_of_rotvec(phi, dq);
    ff_quat_mul(sd->q_in, dq, qn);
    if (ff_quat_normalize(qn) != SC_OK) {
        return SC_E_NAN;
    }
    for (i = 0; i < 4; i++) {
        sd->q_in[i] = qn[i];
    }
    reset_fold(sd);
    refresh_start(sd);
    return SC_OK;
}

SC_COLD static int lsb_ok(sc_real_t hi, sc_real_t lo)
{
    return sc_isfinite(hi) && sc_isfinite(lo) && hi > SC_R(0.0) && sc_fabs(lo) < hi;
}

/* ------------------------------------------------------------------ */
/* API                                                                 */

SC_COLD sc_status_t sc_strapdown_init(sc_strapdown_t *sd, const sc_strapdown_config_t *cfg,
                              const sc_real_t q0[4], int64_t t0_us)
{
    sc_strapdown_t s;
    sc_real_t q[4];
    int i;
    if (sd == NULL || cfg == NULL || q0 == NULL) {
        return SC_E_ARG;
    }
    if (!lsb_ok(cfg->dtheta_lsb_hi, cfg->dtheta_lsb_lo) ||
        !lsb_ok(cfg->dv_lsb_hi, cfg->dv_lsb_lo) ||
        !sc_isfinite(cfg->latitude_rad) ||
        sc_fabs(cfg->latitude_rad) > SC_R(1.5707963267948966)) {
        return SC_E_ARG;
    }
    (void)memset(&s, 0, sizeof s); /* padding too: the state is copied and checkpointed whole */
    for (i = 0; i < 4; i++) {
        q[i] = q0[i];
    }
    if (sc_quat_normalize(q) != SC_OK) {
        return SC_E_NAN;
    }
    for (i = 0; i < 4; i++) {
        s.q_in[i] = sc_ff_make(q[i], SC_R(0.0));
    }
    if (ff_quat_normalize(s.q_in) != SC_OK) {
        return SC_E_NAN;
    }
    s.dtheta_lsb = sc_ff_make(cfg->dtheta_lsb_hi, cfg->dtheta_lsb_lo);
    s.dv_lsb_hi = cfg->dv_lsb_hi;
    s.dv_lsb_lo = cfg->dv_lsb_lo;
    s.earth_rate_n = SC_EARTH_RATE_RAD_S * sc_cos(cfg->latitude_rad);
    s.earth_rate_u = SC_EARTH_RATE_RAD_S * sc_sin(cfg->latitude_rad);
    s.t0_us = t0_us;
    s.t_us = t0_us;
    for (i = 0; i < 3; i++) {
        s.dtheta_prev[i] = SC_R(0.0);
        s.dv_prev[i] = SC_R(0.0);
    }
    s.have_prev = 0;
    reset_fold(&s);
    reset_interval(&s);
    refresh_start(&s);
    s.magic = SC_STRAPDOWN_MAGIC;
    *sd = s;
    return SC_OK;
}

sc_status_t sc_strapdown_step(sc_strapdown_t *sd,
                              const int32_t dtheta_counts[3], const sc_real_t dtheta_corr[3],
                              const int32_t dv_counts[3], const sc_real_t dv_corr[3],
                              int32_t dt_us, sc_real_t C_mid[9])
{
    sc_real_t th[3], dv[3], a[3], b[3], c[3], r[3], qr[4], qm[4], C_local[9];
    sc_real_t *const C = C_mid != NULL ? C_mid : C_local;
    const sc_real_t *thp, *dvp;
    sc_real_t tau, ea, eb;

    if (sd == NULL || dtheta_counts == NULL || dtheta_corr == NULL ||
        dv_counts == NULL || dv_corr == NULL) {
        return SC_E_ARG;
    }
    if (sd->magic != SC_STRAPDOWN_MAGIC) {
        return SC_E_STATE;
    }
    if (dt_us <= 0 || dt_us > SC_STRAPDOWN_MAX_DT_US) {
        return SC_E_ARG;
    }
    /* one test for the six: a NaN or infinity in any of them makes the sum
     * non-finite (so would a sum beyond FLT_MAX: rejected as well) */
    if (!sc_isfinite(((dtheta_corr[0] + dtheta_corr[1]) + (dtheta_corr[2] + dv_corr[0]))
                     + (dv_corr[1] + dv_corr[2]))) {
        return SC_E_NAN;
    }
    if (sd->n_samples >= SC_STRAPDOWN_MAX_SAMPLES) {
        return SC_E_STATE;
    }
    if (sd->n_fold >= SC_STRAPDOWN_FOLD_SAMPLES ||
        sd->alpha[0] * sd->alpha[0] + sd->alpha[1] * sd->alpha[1] + sd->alpha[2] * sd->alpha[2] >
            SC_STRAPDOWN_FOLD_ANGLE_RAD * SC_STRAPDOWN_FOLD_ANGLE_RAD) {
        sc_status_t st = fold(sd);
        if (st != SC_OK) {
            return st;
        }
    }

    /* Corrected increments (float; the exact sums are kept separately).
     * The first sample after init has no predecessor: it is taken as its
     * own (constant rate and force), so that the slope terms vanish. */
    th[0] = sd->dtheta_lsb.hi * (sc_real_t)dtheta_counts[0] + dtheta_corr[0];
    th[1] = sd->dtheta_lsb.hi * (sc_real_t)dtheta_counts[1] + dtheta_corr[1];
    th[2] = sd->dtheta_lsb.hi * (sc_real_t)dtheta_counts[2] + dtheta_corr[2];
    dv[0] = sd->dv_lsb_hi * (sc_real_t)dv_counts[0] + (sd->dv_lsb_lo * (sc_real_t)dv_counts[0] + dv_corr[0]);
    dv[1] = sd->dv_lsb_hi * (sc_real_t)dv_counts[1] + (sd->dv_lsb_lo * (sc_real_t)dv_counts[1] + dv_corr[1]);
    dv[2] = sd->dv_lsb_hi * (sc_real_t)dv_counts[2] + (sd->dv_lsb_lo * (sc_real_t)dv_counts[2] + dv_corr[2]);
    if (!sd->have_prev) {
        v3_copy(th, sd->dtheta_prev);
        v3_copy(dv, sd->dv_prev);
        sd->have_prev = 1;
    }
    thp = sd->dtheta_prev;
    dvp = sd->dv_prev;

    /* Rotation vector from the interval start to this sample's mid time
     * (Bortz, second order, like the interval's own): with the rate linear
     * over the sample (slope from the previous one) the rotation from the
     * sample start to its mid time is th_m = 3/8 dtheta + 1/8 dtheta_prev,
     *   phi_mid = alpha + beta + th_m + 1/2 alpha x th_m.
     * Then the coning update, Savage's two-sample form:
     *   beta += 1/2 (alpha + dtheta_prev/6) x dtheta,  alpha += dtheta.
     * The third-order terms of the composition log(exp(phi) exp(dtheta))
     * (Baker-Campbell-Hausdorff: 1/2 beta x dtheta, 1/12 (alpha - dtheta)
     * x (alpha x dtheta)) are left out: with folds limited to
     * SC_STRAPDOWN_FOLD_ANGLE_RAD they changed the 3-hour error at 100 deg/s
     * from 0.44 to 0.25 arcsec (double build; float 0.83 to 0.67) and
     * nothing at 10 deg/s, for 2 more cross products per sample. */
    v3_lin2(SC_R(0.375), th, SC_R(0.125), thp, b);
    cross3(sd->alpha, b, c);
    r[0] = (sd->alpha[0] + sd->beta[0]) + (b[0] + SC_R(0.5) * c[0]);
    r[1] = (sd->alpha[1] + sd->beta[1]) + (b[1] + SC_R(0.5) * c[1]);
    r[2] = (sd->alpha[2] + sd->beta[2]) + (b[2] + SC_R(0.5) * c[2]);
    v3_lin2(SC_R(1.0), sd->alpha, ONE_SIXTH, thp, a);
    cross3(a, th, c);
    v3_lin2(SC_R(1.0), sd->beta, SC_R(0.5), c, sd->beta);
    v3_lin2(SC_R(1.0), sd->alpha, SC_R(1.0), th, sd->alpha);
    sd->sum_dtheta_counts[0] += dtheta_counts[0];
    sd->sum_dtheta_counts[1] += dtheta_counts[1];
    sd->sum_dtheta_counts[2] += dtheta_counts[2];
    sd->sum_dtheta_corr[0] = sc_ff_add_r(sd->sum_dtheta_corr[0], dtheta_corr[0]);
    sd->sum_dtheta_corr[1] = sc_ff_add_r(sd->sum_dtheta_corr[1], dtheta_corr[1]);
    sd->sum_dtheta_corr[2] = sc_ff_add_r(sd->sum_dtheta_corr[2], dtheta_corr[2]);

    /* q_mid = (1, -u tau/2) q_start q(phi_mid): the Earth rotation from the
     * last fold to the mid time, u = (0, u_n, u_u), (u tau)^2 < 1e-9
     * neglected; t_us - t_fold <= FOLD_SAMPLES * MAX_DT_US fits int32. */
    quat_of_rotvec(r, qr);
    sc_quat_mul(sd->q_start, qr, qm);
    tau = ((sc_real_t)(int32_t)(sd->t_us - sd->t_fold_us) + SC_R(0.5) * (sc_real_t)dt_us)
          * SC_R(1e-6);
    ea = SC_R(-0.5) * tau * sd->earth_rate_n;
    eb = SC_R(-0.5) * tau * sd->earth_rate_u;
    qr[0] = qm[0] - (ea * qm[2] + eb * qm[3]);
    qr[1] = qm[1] + (ea * qm[3] - eb * qm[2]);
    qr[2] = qm[2] + (ea * qm[0] + eb * qm[1]);
    qr[3] = qm[3] + (eb * qm[0] - ea * qm[1]);
    quat_renorm1(qr);
    sc_quat_to_dcm(qr, C);

    /* Velocity increment referred to the mid-time attitude. With s the time
     * from the mid time, rate w0 + w1 s and force f0 + f1 s (slopes from the
     * previous sample), integral of C f = C_mid (dv + integral theta(s) x f
     * + 1/2 integral theta(s) x (theta(s) x f)), which is
     *   v = dv + 1/12 dtheta x (dv - dv_prev) + 1/24 (dtheta - dtheta_prev) x dv
     *          + 1/24 dtheta x (dtheta x dv)
     *     = dv + dtheta x (dv/8 - dv_prev/12 + (dtheta x dv)/24)
     *          - 1/24 dtheta_prev x dv
     * (sculling and rotation compensation: Savage's terms referred to the
     * mid time, where the first-order term 1/2 dtheta x dv vanishes). */
    cross3(th, dv, c);
    a[0] = SC_R(0.125) * dv[0] - ONE_TWELFTH * dvp[0] + ONE_24TH * c[0];
    a[1] = SC_R(0.125) * dv[1] - ONE_TWELFTH * dvp[1] + ONE_24TH * c[1];
    a[2] = SC_R(0.125) * dv[2] - ONE_TWELFTH * dvp[2] + ONE_24TH * c[2];
    cross3(th, a, b);
    cross3(thp, dv, c);
    a[0] = dv[0] + (b[0] - ONE_24TH * c[0]);
    a[1] = dv[1] + (b[1] - ONE_24TH * c[1]);
    a[2] = dv[2] + (b[2] - ONE_24TH * c[2]);
    sd->dv_ref[0] += C[0] * a[0] + C[1] * a[1] + C[2] * a[2];
    sd->dv_ref[1] += C[3] * a[0] + C[4] * a[1] + C[5] * a[2];
    sd->dv_ref[2] += C[6] * a[0] + C[7] * a[1] + C[8] * a[2];
    v3_copy(th, sd->dtheta_prev);
    v3_copy(dv, sd->dv_prev);
    sd->n_samples++;
    sd->n_fold++;
    sd->interval_us += dt_us;
    sd->t_us += dt_us;
    return SC_OK;
}

sc_status_t sc_strapdown_end_interval(sc_strapdown_t *sd, sc_strapdown_interval_t *out)
{
    sc_status_t st;
    int i;
    if (sd == NULL) {
        return SC_E_ARG;
    }
    if (sd->magic != SC_STRAPDOWN_MAGIC) {
        return SC_E_STATE;
    }
    st = fold(sd); /* nothing to do for an empty interval */
    if (st != SC_OK) {
        return st;
    }
    if (out != NULL) {
        out->n_samples = sd->n_samples;
        out->duration_us = sd->interval_us;
        for (i = 0; i < 3; i++) {
            out->dv_ref[i] = sd->dv_ref[i];
        }
    }
    reset_interval(sd);
    return SC_OK;
}

SC_COLD sc_status_t sc_strapdown_correct_attitude(sc_strapdown_t *sd, const sc_real_t x_ref[3])
{
    sc_real_t E[4], Ec[4], x_in[3];
    sc_ff_t phi[3], dq[4], qn[4];
    int i;
    if (sd == NULL || x_ref == NULL) {
        return SC_E_ARG;
    }
    if (sd->magic != SC_STRAPDOWN_MAGIC) {
        return SC_E_STATE;
    }
    for (i = 0; i < 3; i++) {
        if (!sc_isfinite(x_ref[i])) {
            return SC_E_NAN;
        }
    }
    /* C_ref' = R(-x) E C_in  =>  C_in' = R(-E^T x) C_in, E^T x = E* x E */
    sc_strapdown_earth_quat(sd, sd->t_us - sd->t0_us, E);
    Ec[0] = E[0];
    Ec[1] = -E[1];
    Ec[2] = -E[2];
    Ec[3] = -E[3];
    sc_quat_rotate(Ec, x_ref, x_in);
    for (i = 0; i < 3; i++) {
        phi[i] = sc_ff_make(-x_in[i], SC_R(0.0));
    }
    ff_quat_of_rotvec(phi, dq);
    ff_quat_mul(dq, sd->q_in, qn);
    if (ff_quat_normalize(qn) != SC_OK) {
        return SC_E_NAN;
    }
    for (i = 0; i < 4; i++) {
        sd->q_in[i] = qn[i];
    }
    refresh_start(sd);
    return SC_OK;
}


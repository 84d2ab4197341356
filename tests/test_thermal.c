/*
 * test_thermal.c - the temperature pipeline (sc_thermal): accuracy, lag and
 * noise of T and dT/dt against analytic profiles, the lag's effect on
 * gyro.bias_tdot, and the defined outcomes for bad input.
 *
 * Every profile is sampled like the real sensor: 10 Hz with +-3 ms jitter,
 * 0.005 C Gaussian noise (deterministic PRNG), quantised to 1/256 C, six
 * channels with independent noise; the estimate is queried 37 ms after each
 * sample (the filter's clock is not the temperature clock) and compared with
 * the truth at the query time. Metrics are pooled over the six channels and
 * skip the first 60 s (start-up transient, 15 lags).
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "sc_thermal.h"

#define NCH SC_THERMAL_NCH
#define LSB (1.0 / 256.0)
#define NOISE 0.005
#define PERIOD_US 100000
#define JITTER_US 3000
#define QUERY_OFFSET_US 37000
#define SKIP_S 60.0
#define PI 3.14159265358979323846

/* Stated bounds at the default tuning (design lag 4.0 s). */
#define RATE_NOISE_TARGET 3e-4   /* C/s RMS: "well below 1e-3" */
#define LAG_DESIGN 4.0
#define LAG_TOL 0.5              /* s */
#define RAMP_BIAS_TOL 1e-5       /* C/s, 0.1 % of the 0.01 C/s ramp */

/* ---- deterministic noise ------------------------------------------------ */

typedef struct { uint64_t s; int have; double spare; } rng_t;

static uint64_t rng_u64(rng_t *r)
{
    uint64_t z = (r->s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static double rng_uniform(rng_t *r) /* (0, 1) */
{
    return ((double)(rng_u64(r) >> 11) + 0.5) / 9007199254740992.0;
}

static double rng_gauss(rng_t *r)
{
    double u, v;
    if (r->have) {
        r->have = 0;
        return r->spare;
    }
    u = rng_uniform(r);
    v = rng_uniform(r);
    r->spare = sqrt(-2.0 * log(u)) * sin(2.0 * PI * v);
    r->have = 1;
    return sqrt(-2.0 * log(u)) * cos(2.0 * PI * v);
}

/* ---- analytic profiles -------------------------------------------------- */

enum { P_RAMP, P_EXP, P_SIN, P_TRI };

typedef struct {
    int kind;
    double a, b, c, d, e; /* see prof_* */
} profile_t;

/* RAMP: a + b t.  EXP: a - b exp(-t/c) - d exp(-t/e).
 * SIN: a + b sin(2 pi t / c).  TRI: a + b * (distance along a triangle of
 * half period c): rate +b for c seconds, then -b for c seconds. */
static double prof_T(const profile_t *p, double t)
{
    double ph;
    switch (p->kind) {
    case P_RAMP: return p->a + p->b * t;
    case P_EXP: return p->a - p->b * exp(-t / p->c) - (p->d != 0 ? p->d * exp(-t / p->e) : 0);
    case P_SIN: return p->a + p->b * sin(2 * PI * t / p->c);
    default:
        ph = fmod(t, 2 * p->c);
        return p->a + p->b * (ph < p->c ? ph : 2 * p->c - ph);
    }
}

static double prof_Td(const profile_t *p, double t)
{
    switch (p->kind) {
    case P_RAMP: return p->b;
    case P_EXP:
        return p->b / p->c * exp(-t / p->c) + (p->d != 0 ? p->d / p->e * exp(-t / p->e) : 0);
    case P_SIN: return p->b * 2 * PI / p->c * cos(2 * PI * t / p->c);
    default: return fmod(t, 2 * p->c) < p->c ? p->b : -p->b;
    }
}

static double prof_Tdd(const profile_t *p, double t)
{
    double w;
    switch (p->kind) {
    case P_EXP:
        return -p->b / (p->c * p->c) * exp(-t / p->c) -
               (p->d != 0 ? p->d / (p->e * p->e) * exp(-t / p->e) : 0);
    case P_SIN:
        w = 2 * PI / p->c;
        return -p->b * w * w * sin(w * t);
    default: return 0;
    }
}

/* ---- the record of a run ------------------------------------------------ */

typedef struct {
    int n;
    double *t;          /* query time, s */
    double *T, *Td, *Tdd; /* truth at the query time */
    double *eT[NCH], *eTd[NCH]; /* estimates */
    double *fd[NCH];    /* naive finite difference of the last two samples */
    unsigned char *valid;
} record_t;

static void record_free(record_t *r)
{
    int i;
    free(r->t); free(r->T); free(r->Td); free(r->Tdd); free(r->valid);
    for (i = 0; i < NCH; i++) {
        free(r->eT[i]); free(r->eTd[i]); free(r->fd[i]);
    }
    memset(r, 0, sizeof *r);
}

static int16_t quantise(double T)
{
    double c = floor(T / LSB + 0.5);
    if (c > 32767) c = 32767;
    if (c < -32768) c = -32768;
    return (int16_t)c;
}

/* Runs the estimator over duration_s of profile p; cfg NULL = defaults. */
static void run_profile(const profile_t *p, const sc_thermal_config_t *cfg, double duration_s,
                        uint64_t seed, record_t *rec)
{
    sc_thermal_t th;
    rng_t rng = {seed, 0, 0};
    int n = (int)(duration_s * 1e6 / PERIOD_US), k, i;
    double prev_T[NCH], prev_t = 0;
    memset(rec, 0, sizeof *rec);
    rec->t = calloc((size_t)n, sizeof(double));
    rec->T = calloc((size_t)n, sizeof(double));
    rec->Td = calloc((size_t)n, sizeof(double));
    rec->Tdd = calloc((size_t)n, sizeof(double));
    rec->valid = calloc((size_t)n, 1);
    for (i = 0; i < NCH; i++) {
        rec->eT[i] = calloc((size_t)n, sizeof(double));
        rec->eTd[i] = calloc((size_t)n, sizeof(double));
        rec->fd[i] = calloc((size_t)n, sizeof(double));
    }
    rec->n = n;
    assert_int_equal(sc_thermal_init(&th, cfg), SC_OK);
    for (k = 0; k < n; k++) {
        int64_t ts = (int64_t)k * PERIOD_US +
                     (int64_t)floor((rng_uniform(&rng) * 2 - 1) * JITTER_US);
        int64_t tq = (int64_t)k * PERIOD_US + QUERY_OFFSET_US;
        double t = (double)ts * 1e-6;
        int16_t counts[NCH];
        sc_thermal_out_t out;
        for (i = 0; i < NCH; i++) {
            counts[i] = quantise(prof_T(p, t) + NOISE * rng_gauss(&rng));
        }
        assert_int_equal(sc_thermal_update(&th, ts, counts, 0), SC_OK);
        (void)sc_thermal_query(&th, tq, &out);
        rec->t[k] = (double)tq * 1e-6;
        rec->T[k] = prof_T(p, rec->t[k]);
        rec->Td[k] = prof_Td(p, rec->t[k]);
        rec->Tdd[k] = prof_Tdd(p, rec->t[k]);
        rec->valid[k] = out.valid;
        for (i = 0; i < NCH; i++) {
            rec->eT[i][k] = (double)out.temp_c[i];
            rec->eTd[i][k] = (double)out.rate_c_s[i];
            rec->fd[i][k] = k > 0 ? (counts[i] * LSB - prev_T[i]) / (t - prev_t) : 0;
            prev_T[i] = counts[i] * LSB;
        }
        prev_t = t;
    }
}

static int first_index(const record_t *r, double t_from)
{
    int k = 0;
    while (k < r->n && r->t[k] < t_from) k++;
    return k;
}

/* Bias and RMS of a rate series (est[ch][k]) against the truth, pooled. */
static void rate_error(const record_t *r, double *const est[NCH], double t_from,
                       double *bias, double *rms)
{
    double s = 0, s2 = 0;
    long m = 0;
    int k, i;
    for (k = first_index(r, t_from); k < r->n; k++) {
        for (i = 0; i < NCH; i++) {
            double e = est[i][k] - r->Td[k];
            s += e;
            s2 += e * e;
            m++;
        }
    }
    *bias = s / (double)m;
    *rms = sqrt(s2 / (double)m);
}

static void temp_error(const record_t *r, double t_from, double *bias, double *rms)
{
    double s = 0, s2 = 0;
    long m = 0;
    int k, i;
    for (k = first_index(r, t_from); k < r->n; k++) {
        for (i = 0; i < NCH; i++) {
            double e = r->eT[i][k] - r->T[k];
            s += e;
            s2 += e * e;
            m++;
        }
    }
    *bias = s / (double)m;
    *rms = sqrt(s2 / (double)m);
}

/* Effective lag: the shift s minimising sum (Td_est(t) - Td(t - s))^2 over
 * the record (Gauss-Newton on the analytic truth); also the RMS residual
 * after the shift (the rate noise proper). */
static double fit_lag(const record_t *r, const profile_t *p, double t_from, double *rms_after)
{
    double s = 0;
    int it, k, i, k0 = first_index(r, t_from);
    for (it = 0; it < 8; it++) {
        double num = 0, den = 0, ss = 0;
        long m = 0;
        for (k = k0; k < r->n; k++) {
            double td = prof_Td(p, r->t[k] - s), tdd = prof_Tdd(p, r->t[k] - s);
            for (i = 0; i < NCH; i++) {
                double res = r->eTd[i][k] - td;
                num += res * tdd;
                den += tdd * tdd;
                ss += res * res;
                m++;
            }
        }
        s -= num / den;
        *rms_after = sqrt(ss / (double)m);
    }
    return s;
}

/* ---- least squares with standardised columns (ncol <= 3) --------------- */

static void lsq(int ncol, long m, double (*row)(void *, long, int), void *ctx,
                double (*yfun)(void *, long), double coef[3])
{
    double mean[3] = {0}, scale[3] = {1, 1, 1}, A[3][4] = {{0}};
    long j;
    int a, b, c;
    for (a = 1; a < ncol; a++) { /* column 0 is the constant */
        double s = 0, s2 = 0;
        for (j = 0; j < m; j++) s += row(ctx, j, a);
        mean[a] = s / (double)m;
        for (j = 0; j < m; j++) { double d = row(ctx, j, a) - mean[a]; s2 += d * d; }
        scale[a] = sqrt(s2 / (double)m);
    }
    for (j = 0; j < m; j++) {
        double x[3], y = yfun(ctx, j);
        x[0] = 1;
        for (a = 1; a < ncol; a++) x[a] = (row(ctx, j, a) - mean[a]) / scale[a];
        for (a = 0; a < ncol; a++) {
            for (b = 0; b < ncol; b++) A[a][b] += x[a] * x[b];
            A[a][ncol] += x[a] * y;
        }
    }
    for (a = 0; a < ncol; a++) { /* Gauss-Jordan, the matrix is SPD */
        for (b = 0; b < ncol; b++) {
            double f;
            if (b == a) continue;
            f = A[b][a] / A[a][a];
            for (c = a; c <= ncol; c++) A[b][c] -= f * A[a][c];
        }
    }
    for (a = 0; a < ncol; a++) coef[a] = A[a][ncol] / A[a][a];
    for (a = 1; a < ncol; a++) { coef[a] /= scale[a]; coef[0] -= coef[a] * mean[a]; }
}

/* Rows are (k, channel) pairs from index k0 on. */
typedef struct {
    const record_t *r;
    int k0;
    int use_T;          /* regressors {1, T_est, Td_est} or {1, Td_est} */
    double k_true;
} fitctx_t;

static double fit_row(void *vc, long j, int col)
{
    const fitctx_t *f = vc;
    long k = f->k0 + j / NCH;
    int ch = (int)(j % NCH);
    if (f->use_T && col == 1) return f->r->eT[ch][k];
    return f->r->eTd[ch][k];
}

static double fit_y(void *vc, long j) /* true drift k * Td, deg/h */
{
    const fitctx_t *f = vc;
    return f->k_true * f->r->Td[f->k0 + j / NCH];
}

typedef struct { const record_t *r; int k0; } projctx_t;

static double proj_row(void *vc, long j, int col)
{
    const projctx_t *f = vc;
    return col == 1 ? f->r->T[f->k0 + j] : f->r->Td[f->k0 + j];
}

static double proj_y(void *vc, long j)
{
    const projctx_t *f = vc;
    return f->r->Tdd[f->k0 + j];
}

/* Variance of the true Td left after regressing it on {1, T} (use_T) or
 * on {1}: the part of Td the fit can attribute to bias_tdot. */
static double partial_var_Td(const record_t *r, int k0, int use_T)
{
    double mT = 0, mD = 0, sTT = 0, sTD = 0, slope = 0, s2 = 0;
    int k, m = r->n - k0;
    for (k = k0; k < r->n; k++) { mT += r->T[k]; mD += r->Td[k]; }
    mT /= m;
    mD /= m;
    for (k = k0; k < r->n; k++) {
        sTT += (r->T[k] - mT) * (r->T[k] - mT);
        sTD += (r->T[k] - mT) * (r->Td[k] - mD);
    }
    if (use_T) slope = sTD / sTT;
    for (k = k0; k < r->n; k++) {
        double e = r->Td[k] - mD - slope * (r->T[k] - mT);
        s2 += e * e;
    }
    return s2 / m;
}

/* ---- properties ---------------------------------------------------------- */

static void test_defaults_match_the_documented_tuning(void **state)
{
    sc_thermal_config_t cfg;
    sc_thermal_expect_t ex;
    (void)state;
    assert_int_equal(sc_thermal_config_default(&cfg), SC_OK);
    assert_int_equal(sc_thermal_expected(&cfg, PERIOD_US, &ex), SC_OK);
    printf("thermal defaults: q %.3g C^2/s^3, w0 %.4f rad/s, lag %.3f s, "
           "rate noise %.3g C/s, T noise %.3g C; sizeof(sc_thermal_t) %zu bytes (%s)\n",
           (double)cfg.rate_psd, (double)ex.bandwidth_rad_s, (double)ex.lag_s,
           (double)ex.rate_noise_c_s, (double)ex.temp_noise_c, sizeof(sc_thermal_t),
           SC_REAL_NAME);
    assert_float_equal(ex.lag_s, LAG_DESIGN, 1e-3);
    assert_true(ex.rate_noise_c_s < RATE_NOISE_TARGET);
}

static void test_linear_ramp_rate_is_unbiased_and_below_noise_target(void **state)
{
    /* 60 C -> 96 C at 0.01 C/s: also exercises float T near 100 C */
    const profile_t p = {P_RAMP, 60.0, 0.01, 0, 0, 0};
    record_t r;
    double b, rms, tb, trms;
    (void)state;
    run_profile(&p, NULL, 3600, 11, &r);
    rate_error(&r, r.eTd, SKIP_S, &b, &rms);
    temp_error(&r, SKIP_S, &tb, &trms);
    printf("ramp 0.01 C/s: rate bias %.3g C/s, rate RMS %.3g C/s; T bias %.3g C, T RMS %.3g C\n",
           b, rms, tb, trms);
    assert_true(fabs(b) < RAMP_BIAS_TOL);
    assert_true(rms < RATE_NOISE_TARGET);
    assert_true(fabs(tb) < 1e-4);
    assert_true(trms < 2e-3);
    record_free(&r);
}

static void check_curved(const char *name, const profile_t *p, double dur, uint64_t seed,
                         double *lag_out)
{
    record_t r;
    double b, rms, tb, trms, lag, rms_after;
    run_profile(p, NULL, dur, seed, &r);
    rate_error(&r, r.eTd, SKIP_S, &b, &rms);
    temp_error(&r, SKIP_S, &tb, &trms);
    lag = fit_lag(&r, p, SKIP_S, &rms_after);
    printf("%s: lag %.3f s; rate bias %.3g, RMS %.3g C/s (RMS after the lag shift %.3g); "
           "T bias %.3g, RMS %.3g C\n", name, lag, b, rms, rms_after, tb, trms);
    assert_true(fabs(lag - LAG_DESIGN) < LAG_TOL);
    assert_true(rms < RATE_NOISE_TARGET);
    assert_true(rms_after < RATE_NOISE_TARGET);
    assert_true(trms < 2e-3);
    if (lag_out) *lag_out = lag;
    record_free(&r);
}

static void test_exponential_self_heating_lag_and_rms(void **state)
{
    const profile_t p = {P_EXP, 45.0, 20.0, 600.0, 0, 1};
    (void)state;
    check_curved("self-heating A=20 C tau=600 s", &p, 3600, 21, NULL);
}

static void test_multi_time_constant_self_heating_lag_and_rms(void **state)
{
    const profile_t p = {P_EXP, 45.0, 6.0, 200.0, 14.0, 1500.0};
    (void)state;
    check_curved("self-heating 6 C/200 s + 14 C/1500 s", &p, 3600, 22, NULL);
}

static void test_sinusoid_chamber_lag_both_signs(void **state)
{
    /* 25 +- 5 C, period 1800 s: dT/dt within +-0.0175 C/s, both signs */
    const profile_t p = {P_SIN, 25.0, 5.0, 1800.0, 0, 0};
    (void)state;
    check_curved("chamber sinusoid 5 C / 1800 s", &p, 3600, 23, NULL);
}

/* Triangle (sawtooth with both slopes): the rate steps by 0.02 C/s at each
 * corner. Equivalent delay = integral of (true - est) over the transient
 * divided by the step; settling = last time |error| > 1e-3 C/s. Between
 * corners the rate is unbiased for both signs. */
static void test_triangle_chamber_corner_delay_and_settling(void **state)
{
    const double half = 900.0, rate = 0.01;
    const profile_t p = {P_TRI, 20.0, rate, half, 0, 0};
    record_t r;
    int corner, k, i;
    double worst_settle = 0, delay_sum = 0;
    double sp = 0, sm = 0;
    long np = 0, nm = 0;
    (void)state;
    run_profile(&p, NULL, 4 * half, 24, &r);
    for (corner = 1; corner <= 3; corner++) {
        double tc = corner * half, dv = (corner % 2) ? -2 * rate : 2 * rate;
        double area = 0, settle = 0;
        for (k = first_index(&r, tc); k + 1 < r.n && r.t[k] < tc + 120; k++) {
            double dt = r.t[k + 1] - r.t[k];
            for (i = 0; i < NCH; i++) {
                double e = r.Td[k] - r.eTd[i][k];
                area += e * dt / NCH;
                if (fabs(e) > 1e-3) settle = r.t[k] - tc;
            }
        }
        if (settle > worst_settle) worst_settle = settle;
        delay_sum += area / dv;
    }
    for (k = first_index(&r, SKIP_S); k < r.n; k++) { /* away from corners */
        double ph = fmod(r.t[k], half);
        if (ph < 120 || ph > half - 1) continue;
        for (i = 0; i < NCH; i++) {
            double e = r.eTd[i][k] - r.Td[k];
            if (r.Td[k] > 0) { sp += e; np++; } else { sm += e; nm++; }
        }
    }
    printf("chamber triangle +-0.01 C/s: corner delay %.3f s, settles to 1e-3 C/s in %.1f s; "
           "rate bias on the rising ramps %.3g, falling %.3g C/s\n",
           delay_sum / 3, worst_settle, sp / np, sm / nm);
    assert_true(fabs(delay_sum / 3 - LAG_DESIGN) < LAG_TOL);
    assert_true(worst_settle < 20.0);
    assert_true(fabs(sp / np) < 2e-5 && fabs(sm / nm) < 2e-5);
    record_free(&r);
}

/* The lag biases gyro.bias_tdot. Truth: drift k Td (k = 30 deg/h per C/s),
 * fitted by least squares over the record. Prediction (first order):
 *   k_est/k - 1 = tau_lag * beta - sigma_n^2 / var_partial(Td)
 * with beta the Td-coefficient of the projection of Tdd on the other
 * regressors (= -1/tau for one exponential: k_est = k (1 - tau_lag/tau) ~
 * k / (1 + tau_lag/tau)), and the second term the errors-in-variables
 * attenuation by the rate noise sigma_n. */
static void check_tdot_bias(const char *name, const profile_t *p, int use_T, uint64_t seed,
                            double *rel_out, double *pred_out)
{
    const double k_true = 30.0;
    record_t r;
    fitctx_t fc;
    projctx_t pc;
    double coef[3], beta, lag, rms_after, rel, pred_lag, pred_eiv, pred;
    int k0;
    run_profile(p, NULL, 3600, seed, &r);
    k0 = first_index(&r, SKIP_S);
    lag = fit_lag(&r, p, SKIP_S, &rms_after);
    fc.r = &r; fc.k0 = k0; fc.use_T = use_T; fc.k_true = k_true;
    lsq(use_T ? 3 : 2, (long)(r.n - k0) * NCH, fit_row, &fc, fit_y, coef);
    rel = coef[use_T ? 2 : 1] / k_true - 1;
    pc.r = &r; pc.k0 = k0;
    if (use_T) {
        double c[3];
        lsq(3, r.n - k0, proj_row, &pc, proj_y, c);
        beta = c[2];
    } else {
        /* single exponential: Tdd = -Td / tau exactly */
        beta = -1.0 / p->c;
    }
    pred_lag = lag * beta;
    pred_eiv = -rms_after * rms_after / partial_var_Td(&r, k0, use_T);
    pred = pred_lag + pred_eiv;
    printf("%s: bias_tdot k_est/k - 1 = %.4f%% (k = 30 -> %.3f deg/h per C/s); predicted %.4f%% "
           "= lag %.3f s x beta %.3g 1/s (%.4f%%) + noise attenuation (%.4f%%)\n",
           name, 100 * rel, coef[use_T ? 2 : 1], 100 * pred, lag, beta, 100 * pred_lag,
           100 * pred_eiv);
    assert_true(fabs(rel - pred) < 0.15 * fabs(pred) + 2e-4);
    if (rel_out) *rel_out = rel;
    if (pred_out) *pred_out = pred;
    record_free(&r);
}

static void test_lag_biases_bias_tdot_as_predicted_single_exponential(void **state)
{
    /* {1, Td_est}: with one exponential 1, T and Td are collinear, so T
     * cannot be a separate regressor (MODEL.md); bias_tc is taken as known. */
    const profile_t p = {P_EXP, 45.0, 20.0, 600.0, 0, 1};
    double rel, pred;
    record_t r;
    double mT = 0, mD = 0, sTT = 0, sDD = 0, sTD = 0;
    int k, k0;
    (void)state;
    check_tdot_bias("self-heating tau=600 s, fit {1, Tdot_est}", &p, 0, 31, &rel, &pred);
    /* why not {1, T, Tdot_est}: T and Tdot are perfectly correlated */
    run_profile(&p, NULL, 3600, 31, &r);
    k0 = first_index(&r, SKIP_S);
    for (k = k0; k < r.n; k++) { mT += r.T[k]; mD += r.Td[k]; }
    mT /= r.n - k0;
    mD /= r.n - k0;
    for (k = k0; k < r.n; k++) {
        sTT += (r.T[k] - mT) * (r.T[k] - mT);
        sDD += (r.Td[k] - mD) * (r.Td[k] - mD);
        sTD += (r.T[k] - mT) * (r.Td[k] - mD);
    }
    printf("single exponential: corr(T, Tdot) = %.9f (bias_tc and bias_tdot not separable)\n",
           sTD / sqrt(sTT * sDD));
    assert_true(sTD / sqrt(sTT * sDD) < -0.999999);
    record_free(&r);
    /* the first-order formula k/(1 + tau_lag/tau) itself: */
    assert_true(fabs(rel - (1.0 / (1.0 + LAG_DESIGN / 600.0) - 1.0)) < 0.2 * LAG_DESIGN / 600.0);
}

static void test_lag_biases_bias_tdot_as_predicted_multi_time_constant(void **state)
{
    const profile_t p = {P_EXP, 45.0, 6.0, 200.0, 14.0, 1500.0};
    (void)state;
    check_tdot_bias("self-heating 200 s + 1500 s, fit {1, T_est, Tdot_est}", &p, 1, 32, NULL,
                    NULL);
}

/* Queries are asynchronous: on a 0.02 C/s ramp, a query 70 ms after the
 * sample must be extrapolated by the rate (holding the sample would be
 * 1.4e-3 C behind). Also: a query exactly at the sample time returns the
 * updated estimate, and the query does not change the state. */
static void test_async_query_extrapolates_by_the_rate(void **state)
{
    sc_thermal_t th, copy;
    sc_thermal_out_t out;
    rng_t rng = {41, 0, 0};
    double s_q = 0, s_h = 0;
    long m = 0;
    int k, i;
    (void)state;
    assert_int_equal(sc_thermal_init(&th, NULL), SC_OK);
    for (k = 0; k < 20000; k++) {
        int64_t ts = (int64_t)k * PERIOD_US;
        int16_t c[NCH];
        double t = ts * 1e-6;
        for (i = 0; i < NCH; i++) c[i] = quantise(20 + 0.02 * t + NOISE * rng_gauss(&rng));
        assert_int_equal(sc_thermal_update(&th, ts, c, 0), SC_OK);
        if (k * 0.1 < SKIP_S) continue;
        assert_int_equal(sc_thermal_query(&th, ts, &out), SC_OK);
        memcpy(&copy, &th, sizeof th);
        assert_int_equal(sc_thermal_query(&th, ts + 70000, &out), SC_OK);
        assert_memory_equal(&copy, &th, sizeof th);
        for (i = 0; i < NCH; i++) {
            double truth = 20 + 0.02 * (t + 0.07);
            double held = (double)out.temp_c[i] - (double)out.rate_c_s[i] * 0.07;
            s_q += (double)out.temp_c[i] - truth;
            s_h += held - truth;
            m++;
        }
    }
    printf("async query 70 ms after the sample, 0.02 C/s: T bias %.3g C (held: %.3g C)\n",
           s_q / m, s_h / m);
    assert_true(fabs(s_q / m) < 1e-4);
    assert_true(s_h / m < -1.2e-3);
}

/* ---- robustness ---------------------------------------------------------- */

/* Feeds n messages of a constant-ish temperature (noise on) starting at
 * t0_us, period PERIOD_US, with invalid mask `mask`. */
static void feed(sc_thermal_t *th, rng_t *rng, int64_t t0_us, int n, double T, double rate,
                 uint32_t mask)
{
    int k, i;
    for (k = 0; k < n; k++) {
        int64_t ts = t0_us + (int64_t)k * PERIOD_US;
        int16_t c[NCH];
        for (i = 0; i < NCH; i++) c[i] = quantise(T + rate * ts * 1e-6 + NOISE * rng_gauss(rng));
        (void)sc_thermal_update(th, ts, c, mask);
    }
}

static void assert_finite_out(const sc_thermal_out_t *o)
{
    int i;
    for (i = 0; i < NCH; i++) {
        assert_true(isfinite((double)o->temp_c[i]));
        assert_true(isfinite((double)o->rate_c_s[i]));
    }
}

static void test_invalid_flag_rejected_and_counted(void **state)
{
    sc_thermal_t th;
    sc_thermal_out_t out;
    int16_t c[NCH] = {5120, 5120, 5120, 5120, 5120, 5120}; /* 20 C */
    rng_t rng = {51, 0, 0};
    (void)state;
    assert_int_equal(sc_thermal_init(&th, NULL), SC_OK);
    feed(&th, &rng, 0, 100, 20.0, 0, 0);
    /* a flagged sample with a wild value must not move the estimate */
    c[1] = 12800; /* 50 C */
    assert_int_equal(sc_thermal_update(&th, 100 * PERIOD_US, c, 1u << 1), SC_OK);
    assert_int_equal(th.stats.rej_flagged, 1);
    assert_int_equal(sc_thermal_query(&th, 100 * PERIOD_US, &out), SC_OK);
    assert_float_equal(out.temp_c[1], 20.0, 0.01);
    /* all flagged: nothing used */
    assert_int_equal(sc_thermal_update(&th, 101 * PERIOD_US, c, 0x3F), SC_E_REJECTED);
    assert_int_equal(th.stats.rej_flagged, 7);
    /* bits above 5 are ignored */
    c[1] = 5120;
    assert_int_equal(sc_thermal_update(&th, 102 * PERIOD_US, c, 0xFFFFFFC0u), SC_OK);
    assert_int_equal(th.stats.rej_flagged, 7);
}

static void test_repeated_and_backward_utime_rejected(void **state)
{
    sc_thermal_t th, before;
    int16_t c[NCH] = {5120, 5120, 5120, 5120, 5120, 5120};
    rng_t rng = {52, 0, 0};
    (void)state;
    assert_int_equal(sc_thermal_init(&th, NULL), SC_OK);
    feed(&th, &rng, 1000000, 50, 20.0, 0, 0);
    memcpy(&before, &th, sizeof th);
    assert_int_equal(sc_thermal_update(&th, th.t_us, c, 0), SC_E_REJECTED);      /* repeated */
    assert_int_equal(sc_thermal_update(&th, th.t_us - 1, c, 0), SC_E_REJECTED);  /* backward */
    assert_int_equal(sc_thermal_update(&th, INT64_MIN, c, 0), SC_E_REJECTED);    /* far back */
    assert_int_equal(th.stats.rej_time, 3);
    before.stats.rej_time = 3;
    assert_memory_equal(&before, &th, sizeof th); /* nothing else changed */
}

static void test_gap_reinitialises_rate_and_is_counted(void **state)
{
    sc_thermal_t th;
    sc_thermal_out_t out;
    rng_t rng = {53, 0, 0};
    int k;
    (void)state;
    assert_int_equal(sc_thermal_init(&th, NULL), SC_OK);
    feed(&th, &rng, 0, 600, 20.0, 0.01, 0); /* 60 s of 0.01 C/s */
    assert_int_equal(sc_thermal_query(&th, th.t_us, &out), SC_OK);
    assert_int_equal(out.valid, 0x3F);
    /* 5 s gap, and after it the temperature falls at 0.01 C/s */
    feed(&th, &rng, 65000000, 1, 20.0 + 0.01 * 65 * 2, -0.01, 0);
    assert_int_equal(th.stats.gaps, 1);
    assert_int_equal(th.stats.reinits, 6);
    assert_int_equal(sc_thermal_query(&th, th.t_us, &out), SC_E_STATE); /* settling */
    assert_float_equal(th.ch[0].rate_c_s, 0.0, 0.0);
    /* the rate re-converges to the new slope within a few seconds */
    for (k = 1; k < 300; k++) {
        feed(&th, &rng, 65000000 + (int64_t)k * PERIOD_US, 1, 20.0 + 0.01 * 65 * 2, -0.01, 0);
        if (sc_thermal_query(&th, th.t_us, &out) == SC_OK && out.valid == 0x3F) break;
    }
    printf("after a gap: valid again after %.1f s\n", k * 0.1);
    assert_true(k * 0.1 < 6.0);
    feed(&th, &rng, 65000000 + (int64_t)k * PERIOD_US, 300, 20.0 + 0.01 * 65 * 2, -0.01, 0);
    assert_int_equal(sc_thermal_query(&th, th.t_us, &out), SC_OK);
    assert_float_equal(out.rate_c_s[3], -0.01, 2e-3);
    /* a gap just at the limit (2 s) is not a gap */
    feed(&th, &rng, th.t_us + 2000000, 1, 20.0 + 0.01 * 65 * 2, -0.01, 0);
    assert_int_equal(th.stats.gaps, 1);
    assert_int_equal(th.stats.reinits, 6);
}

static void test_channel_outage_longer_than_gap_restarts_channel(void **state)
{
    sc_thermal_t th;
    sc_thermal_out_t out;
    rng_t rng = {54, 0, 0};
    (void)state;
    assert_int_equal(sc_thermal_init(&th, NULL), SC_OK);
    feed(&th, &rng, 0, 300, 20.0, 0, 0);
    feed(&th, &rng, 30000000, 15, 20.0, 0, 1u << 4); /* 1.5 s flagged: still live */
    assert_int_equal(sc_thermal_query(&th, th.t_us, &out), SC_OK);
    assert_int_equal(out.valid, 0x3F);
    feed(&th, &rng, 31500000, 10, 20.0, 0, 1u << 4); /* 2.5 s flagged: dropped */
    assert_int_equal(sc_thermal_query(&th, th.t_us, &out), SC_OK);
    assert_int_equal(out.valid, 0x2F);
    assert_int_equal(out.substituted, 1u << 4);
    feed(&th, &rng, 32500000, 1, 20.0, 0, 0);
    assert_int_equal(th.stats.reinits, 1);
    assert_int_equal(th.stats.gaps, 0);
}

static void test_stuck_channel_invalid_until_it_moves(void **state)
{
    sc_thermal_t th;
    sc_thermal_out_t out;
    rng_t rng = {55, 0, 0};
    int k, i;
    int64_t t = 0;
    (void)state;
    assert_int_equal(sc_thermal_init(&th, NULL), SC_OK);
    feed(&th, &rng, 0, 300, 30.0, 0.005, 0);
    /* channel 2 freezes at one count for 12 s while the others move */
    for (k = 0; k < 120; k++) {
        int16_t c[NCH];
        t = 30000000 + (int64_t)k * PERIOD_US;
        for (i = 0; i < NCH; i++) {
            c[i] = quantise(30.0 + 0.005 * t * 1e-6 + NOISE * rng_gauss(&rng));
        }
        c[2] = 7777;
        (void)sc_thermal_update(&th, t, c, 0);
        if (k == 95) { /* 9.5 s frozen: not yet stuck */
            assert_int_equal(th.stats.stuck_events, 0);
        }
    }
    assert_int_equal(th.stats.stuck_events, 1);
    assert_true(th.stats.rej_stuck >= 15);
    assert_int_equal(sc_thermal_query(&th, t, &out), SC_OK);
    assert_int_equal(out.stuck, 1u << 2);
    assert_int_equal(out.valid & (1u << 2), 0);
    assert_int_equal(out.substituted, 1u << 2);
    assert_float_equal(out.temp_c[2], (out.temp_c[0] + out.temp_c[1]) / 2, 1e-4);
    /* it moves again: restarts, and is valid once its rate has settled */
    feed(&th, &rng, t + PERIOD_US, 100, 30.0, 0.005, 0);
    assert_int_equal(th.stats.stuck_events, 1);
    assert_int_equal(th.stats.reinits, 1);
    assert_int_equal(sc_thermal_query(&th, th.t_us, &out), SC_OK);
    assert_int_equal(out.stuck, 0);
    assert_int_equal(out.valid, 0x3F);
}

/* A quiet sensor (noise well below 1 LSB) at a constant temperature may
 * legitimately show one count for ever: not stuck. The same sensor frozen
 * while its rate says it must have moved 2 LSB is stuck. */
static void test_constant_count_not_stuck_when_noise_model_allows_it(void **state)
{
    sc_thermal_t th;
    sc_thermal_config_t cfg;
    int16_t c[NCH] = {5120, 5120, 5120, 5120, 5120, 5120};
    int k, i;
    (void)state;
    assert_int_equal(sc_thermal_config_default(&cfg), SC_OK);
    cfg.noise_c = 0.0005;
    assert_int_equal(sc_thermal_init(&th, &cfg), SC_OK);
    for (k = 0; k < 1200; k++) {
        assert_int_equal(sc_thermal_update(&th, (int64_t)k * PERIOD_US, c, 0), SC_OK);
    }
    assert_int_equal(th.stats.stuck_events, 0);
    /* now a 0.01 C/s ramp (exact counts), then channel 0 freezes */
    for (k = 1200; k < 1800; k++) {
        for (i = 0; i < NCH; i++) c[i] = quantise(20.0 + 0.01 * (k - 1200) * 0.1);
        assert_int_equal(sc_thermal_update(&th, (int64_t)k * PERIOD_US, c, 0), SC_OK);
    }
    for (k = 1800; k < 2000; k++) {
        for (i = 0; i < NCH; i++) c[i] = quantise(20.0 + 0.01 * (k - 1200) * 0.1);
        c[0] = 7000;
        (void)sc_thermal_update(&th, (int64_t)k * PERIOD_US, c, 0);
    }
    assert_int_equal(th.stats.stuck_events, 1);
    assert_true(th.ch[0].flags & 0x02);
}

static void test_absurd_count_rejected(void **state)
{
    sc_thermal_t th;
    sc_thermal_out_t out;
    rng_t rng = {56, 0, 0};
    int16_t c[NCH] = {INT16_MIN, INT16_MAX, -15361 /* -60.004 C */, 5120, 5120, 5120};
    (void)state;
    assert_int_equal(sc_thermal_init(&th, NULL), SC_OK);
    feed(&th, &rng, 0, 100, 20.0, 0, 0);
    assert_int_equal(sc_thermal_update(&th, 100 * PERIOD_US, c, 0), SC_OK);
    assert_int_equal(th.stats.rej_absurd, 3);
    c[0] = c[1] = c[2] = -15360; /* exactly -60 C is plausible */
    assert_int_equal(sc_thermal_update(&th, 101 * PERIOD_US, c, 0x38), SC_OK);
    assert_int_equal(th.stats.rej_absurd, 3);
    assert_int_equal(th.stats.accepted, 600 + 3 + 3);
    /* a custom narrow range */
    {
        sc_thermal_config_t cfg;
        int16_t h[NCH] = {5120, 5120, 5120, 5120, 5120, 21000 /* 82 C */};
        assert_int_equal(sc_thermal_config_default(&cfg), SC_OK);
        cfg.max_c = 80;
        assert_int_equal(sc_thermal_init(&th, &cfg), SC_OK);
        assert_int_equal(sc_thermal_update(&th, 0, h, 0), SC_OK);
        assert_int_equal(th.stats.rej_absurd, 1);
        assert_int_equal(sc_thermal_query(&th, 0, &out), SC_E_STATE); /* rates not settled */
    }
}

static void test_dead_channel_substituted_by_mean_of_same_kind(void **state)
{
    sc_thermal_t th;
    sc_thermal_out_t out;
    rng_t rng = {57, 0, 0};
    (void)state;
    assert_int_equal(sc_thermal_init(&th, NULL), SC_OK);
    feed(&th, &rng, 0, 200, 20.0, 0, 1u << 4); /* gyro y never valid */
    assert_int_equal(sc_thermal_query(&th, th.t_us + 50000, &out), SC_OK);
    assert_int_equal(out.valid, 0x2F);
    assert_int_equal(out.substituted, 1u << 4);
    assert_float_equal(out.temp_c[4], (out.temp_c[3] + out.temp_c[5]) / 2, 1e-5);
    assert_float_equal(out.rate_c_s[4], (out.rate_c_s[3] + out.rate_c_s[5]) / 2, 1e-7);
    assert_finite_out(&out);
}

static void test_substitution_falls_back_to_other_kind_then_no_valid_status(void **state)
{
    sc_thermal_t th;
    sc_thermal_out_t out;
    rng_t rng = {58, 0, 0};
    int i;
    (void)state;
    assert_int_equal(sc_thermal_init(&th, NULL), SC_OK);
    /* all accelerometer channels dead, gyro channels at 20 C */
    feed(&th, &rng, 0, 200, 20.0, 0, SC_THERMAL_ACC_MASK);
    assert_int_equal(sc_thermal_query(&th, th.t_us, &out), SC_OK);
    assert_int_equal(out.valid, SC_THERMAL_GYRO_MASK);
    assert_int_equal(out.substituted, SC_THERMAL_ACC_MASK);
    for (i = 0; i < 3; i++) {
        assert_float_equal(out.temp_c[i],
                           (out.temp_c[3] + out.temp_c[4] + out.temp_c[5]) / 3, 1e-5);
    }
    /* every channel dead for longer than the gap: no valid temperature */
    feed(&th, &rng, th.t_us + PERIOD_US, 30, 20.0, 0, SC_THERMAL_ALL_MASK);
    assert_int_equal(sc_thermal_query(&th, th.t_us, &out), SC_E_STATE);
    assert_int_equal(out.valid, 0);
    assert_int_equal(out.substituted, 0);
    for (i = 0; i < NCH; i++) {
        assert_true(out.temp_c[i] == 0 && out.rate_c_s[i] == 0);
    }
    /* before any sample */
    assert_int_equal(sc_thermal_init(&th, NULL), SC_OK);
    assert_int_equal(sc_thermal_query(&th, 0, &out), SC_E_STATE);
    assert_finite_out(&out);
}

/* Random garbage: counts anywhere in int16, random masks, repeated and
 * backward times (small and huge), gaps up to 100 s and a jump by 2^62 us,
 * channels frozen for up to 30 s, queries up to +-3 s (and 2^62 us) from
 * the newest message. Outputs are always finite, masks consistent, the
 * covariance stays non-negative. */
static void test_dead_channels_never_produce_nan(void **state)
{
    sc_thermal_t th;
    sc_thermal_out_t out;
    rng_t rng = {59, 0, 0};
    int64_t t = 0;
    int frozen[NCH] = {0};
    int k, i;
    (void)state;
    assert_int_equal(sc_thermal_init(&th, NULL), SC_OK);
    for (k = 0; k < 100000; k++) {
        int16_t c[NCH];
        uint64_t u = rng_u64(&rng);
        uint32_t mask = (u & 7) == 0 ? (uint32_t)(u >> 8) & 0x3F : 0;
        int64_t tm, off;
        unsigned sel = (unsigned)(u >> 16) & 1023;
        if (sel < 16) tm = t;                                            /* repeated */
        else if (sel < 32) tm = t - (int64_t)(rng_u64(&rng) % 5000000);  /* backward */
        else if (sel < 34) tm = t < 0 ? t : t - ((int64_t)1 << 62);      /* far back */
        else if (sel < 48) tm = t + (int64_t)(rng_u64(&rng) % 100000000); /* gap */
        else if (sel < 49 && t < ((int64_t)1 << 61)) tm = t + ((int64_t)1 << 62);
        else tm = t + 90000 + (int64_t)(rng_u64(&rng) % 20000);
        if (tm > t) t = tm;
        for (i = 0; i < NCH; i++) {
            uint64_t v = rng_u64(&rng);
            if (frozen[i] > 0) {
                frozen[i]--;
                c[i] = th.ch[i].last_counts;
                continue;
            }
            if ((v & 1023) == 0) frozen[i] = (int)((v >> 20) % 300);
            if ((v & 31) == 1) c[i] = (int16_t)(uint16_t)(v >> 16);          /* anything */
            else c[i] = quantise(25 + 10 * sin(k * 1e-3) + NOISE * rng_gauss(&rng));
        }
        (void)sc_thermal_update(&th, tm, c, mask);
        off = (u >> 40) % 64 == 0 ? ((int64_t)1 << 62) * (((u >> 50) & 1) ? 1 : -1)
                                  : (int64_t)(rng_u64(&rng) % 6000000) - 3000000;
        if ((off > 0 && th.t_us > INT64_MAX - off) || (off < 0 && th.t_us < INT64_MIN - off)) {
            off = 0;
        }
        (void)sc_thermal_query(&th, th.t_us + off, &out);
        assert_finite_out(&out);
        assert_int_equal(out.valid & out.substituted, 0);
        if (out.valid) assert_int_equal(out.valid | out.substituted, 0x3F);
        for (i = 0; i < NCH; i++) {
            assert_true(th.ch[i].p11 >= 0 && th.ch[i].p22 >= 0);
            assert_true(isfinite((double)th.ch[i].t_rel_c) && isfinite((double)th.ch[i].rate_c_s));
        }
    }
    printf("garbage run: %u messages, %u samples used, rejected: time %u, flagged %u, "
           "absurd %u, stuck %u; stuck events %u, gaps %u, reinits %u\n",
           th.stats.messages, th.stats.accepted, th.stats.rej_time, th.stats.rej_flagged,
           th.stats.rej_absurd, th.stats.rej_stuck, th.stats.stuck_events, th.stats.gaps,
           th.stats.reinits);
    assert_true(th.stats.rej_time > 0 && th.stats.gaps > 0 && th.stats.rej_absurd > 0);
    assert_true(th.stats.stuck_events > 0 && th.stats.rej_flagged > 0 && th.stats.reinits > 0);
}

/* ---- the tests catch a broken estimator --------------------------------- */

/* The naive difference of the last two samples, scored by the same metric
 * as the estimator, fails the noise target by two orders of magnitude. */
static void test_naive_finite_difference_fails_noise_target(void **state)
{
    const profile_t p = {P_RAMP, 20.0, 0.01, 0, 0, 0};
    record_t r;
    double b, rms, b2, rms2;
    (void)state;
    run_profile(&p, NULL, 600, 61, &r);
    rate_error(&r, r.fd, SKIP_S, &b, &rms);
    rate_error(&r, r.eTd, SKIP_S, &b2, &rms2);
    printf("naive finite difference: rate RMS %.3g C/s (estimator %.3g C/s)\n", rms, rms2);
    assert_true(rms > 100 * RATE_NOISE_TARGET);
    assert_true(rms2 < RATE_NOISE_TARGET);
    record_free(&r);
}

/* An estimator with a deliberate extra lag (tuned for 6 s instead of 4 s)
 * fails the lag bound; its noise alone would pass, so only the lag test
 * catches it. */
static void test_extra_lag_estimator_fails_lag_bound(void **state)
{
    const profile_t p = {P_EXP, 45.0, 20.0, 600.0, 0, 1};
    sc_thermal_config_t cfg;
    record_t r;
    double lag, rms_after, b, rms;
    (void)state;
    assert_int_equal(sc_thermal_config_default(&cfg), SC_OK);
    assert_int_equal(sc_thermal_tune_for_lag(&cfg, 6.0, PERIOD_US), SC_OK);
    run_profile(&p, &cfg, 3600, 62, &r);
    lag = fit_lag(&r, &p, SKIP_S, &rms_after);
    rate_error(&r, r.eTd, SKIP_S, &b, &rms);
    printf("estimator with extra lag: lag %.3f s (bound %.1f +- %.1f), rate RMS %.3g C/s\n", lag,
           LAG_DESIGN, LAG_TOL, rms);
    assert_false(fabs(lag - LAG_DESIGN) < LAG_TOL);
    assert_true(rms < RATE_NOISE_TARGET);
    assert_float_equal(lag, 6.0, LAG_TOL);
    record_free(&r);
}

/* ---- interface ----------------------------------------------------------- */

static void test_config_validation_and_null_arguments(void **state)
{
    sc_thermal_config_t cfg, bad;
    sc_thermal_t th;
    sc_thermal_out_t out;
    sc_thermal_stats_t st;
    sc_thermal_expect_t ex;
    int16_t c[NCH] = {0};
    (void)state;
    assert_int_equal(sc_thermal_config_default(NULL), SC_E_ARG);
    assert_int_equal(sc_thermal_config_default(&cfg), SC_OK);
    assert_int_equal(sc_thermal_init(NULL, &cfg), SC_E_ARG);
    bad = cfg; bad.lsb_c = 0; assert_int_equal(sc_thermal_init(&th, &bad), SC_E_ARG);
    bad = cfg; bad.noise_c = -1; assert_int_equal(sc_thermal_init(&th, &bad), SC_E_ARG);
    bad = cfg; bad.noise_c = (sc_real_t)NAN; assert_int_equal(sc_thermal_init(&th, &bad), SC_E_ARG);
    bad = cfg; bad.rate_psd = 0; assert_int_equal(sc_thermal_init(&th, &bad), SC_E_ARG);
    bad = cfg; bad.rate_psd = (sc_real_t)INFINITY;
    assert_int_equal(sc_thermal_init(&th, &bad), SC_E_ARG);
    bad = cfg; bad.rate_sigma_valid_c_s = 0; assert_int_equal(sc_thermal_init(&th, &bad), SC_E_ARG);
    bad = cfg; bad.min_c = 200; assert_int_equal(sc_thermal_init(&th, &bad), SC_E_ARG);
    bad = cfg; bad.min_c = 140; bad.max_c = 150; /* above the int16 range */
    assert_int_equal(sc_thermal_init(&th, &bad), SC_E_ARG);
    bad = cfg; bad.gap_us = 0; assert_int_equal(sc_thermal_init(&th, &bad), SC_E_ARG);
    bad = cfg; bad.gap_us = 61000000; assert_int_equal(sc_thermal_init(&th, &bad), SC_E_ARG);
    bad = cfg; bad.stuck_us = 0; assert_int_equal(sc_thermal_init(&th, &bad), SC_E_ARG);
    assert_int_equal(sc_thermal_tune_for_lag(&cfg, 0, PERIOD_US), SC_E_ARG);
    assert_int_equal(sc_thermal_tune_for_lag(&cfg, 4, 0), SC_E_ARG);
    assert_int_equal(sc_thermal_tune_for_lag(NULL, 4, PERIOD_US), SC_E_ARG);
    assert_int_equal(sc_thermal_expected(&cfg, PERIOD_US, NULL), SC_E_ARG);
    assert_int_equal(sc_thermal_init(&th, NULL), SC_OK);
    assert_int_equal(sc_thermal_update(NULL, 0, c, 0), SC_E_ARG);
    assert_int_equal(sc_thermal_update(&th, 0, NULL, 0), SC_E_ARG);
    assert_int_equal(sc_thermal_query(NULL, 0, &out), SC_E_ARG);
    assert_int_equal(sc_thermal_query(&th, 0, NULL), SC_E_ARG);
    assert_int_equal(sc_thermal_get_stats(&th, NULL), SC_E_ARG);
    assert_int_equal(sc_thermal_get_stats(&th, &st), SC_OK);
    /* tune_for_lag round-trips through expected() */
    assert_int_equal(sc_thermal_tune_for_lag(&cfg, 2.5, 50000), SC_OK);
    assert_int_equal(sc_thermal_expected(&cfg, 50000, &ex), SC_OK);
    assert_float_equal(ex.lag_s, 2.5, 1e-4);
}

/* The state is plain data: a memcpy checkpoint resumes bit-identically. */
static void test_state_checkpoints_with_memcpy(void **state)
{
    sc_thermal_t a, b;
    sc_thermal_out_t oa, ob;
    rng_t ra = {71, 0, 0}, rb;
    (void)state;
    assert_int_equal(sc_thermal_init(&a, NULL), SC_OK);
    feed(&a, &ra, 0, 500, 30.0, 0.01, 0);
    memcpy(&b, &a, sizeof a);
    rb = ra;
    feed(&a, &ra, 50000000, 500, 30.0, 0.01, 1u << 2);
    feed(&b, &rb, 50000000, 500, 30.0, 0.01, 1u << 2);
    assert_memory_equal(&a, &b, sizeof a);
    assert_int_equal(sc_thermal_query(&a, a.t_us + 1234, &oa), SC_OK);
    assert_int_equal(sc_thermal_query(&b, b.t_us + 1234, &ob), SC_OK);
    assert_memory_equal(&oa, &ob, sizeof oa);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_match_the_documented_tuning),
        cmocka_unit_test(test_linear_ramp_rate_is_unbiased_and_below_noise_target),
        cmocka_unit_test(test_exponential_self_heating_lag_and_rms),
        cmocka_unit_test(test_multi_time_constant_self_heating_lag_and_rms),
        cmocka_unit_test(test_sinusoid_chamber_lag_both_signs),
        cmocka_unit_test(test_triangle_chamber_corner_delay_and_settling),
        cmocka_unit_test(test_lag_biases_bias_tdot_as_predicted_single_exponential),
        cmocka_unit_test(test_lag_biases_bias_tdot_as_predicted_multi_time_constant),
        cmocka_unit_test(test_async_query_extrapolates_by_the_rate),
        cmocka_unit_test(test_invalid_flag_rejected_and_counted),
        cmocka_unit_test(test_repeated_and_backward_utime_rejected),
        cmocka_unit_test(test_gap_reinitialises_rate_and_is_counted),
        cmocka_unit_test(test_channel_outage_longer_than_gap_restarts_channel),
        cmocka_unit_test(test_stuck_channel_invalid_until_it_moves),
        cmocka_unit_test(test_constant_count_not_stuck_when_noise_model_allows_it),
        cmocka_unit_test(test_absurd_count_rejected),
        cmocka_unit_test(test_dead_channel_substituted_by_mean_of_same_kind),
        cmocka_unit_test(test_substitution_falls_back_to_other_kind_then_no_valid_status),
        cmocka_unit_test(test_dead_channels_never_produce_nan),
        cmocka_unit_test(test_naive_finite_difference_fails_noise_target),
        cmocka_unit_test(test_extra_lag_estimator_fails_lag_bound),
        cmocka_unit_test(test_config_validation_and_null_arguments),
        cmocka_unit_test(test_state_checkpoints_with_memcpy),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* test_covan.c - the covariance tool's U-D run (the library's own filter)
 * against a plain dense double-precision covariance recursion of the same
 * model on the same plan: P form, Phi P Phi^T + Q, Joseph-form scalar
 * updates, built from the library's own rows (sc_calib_t.rows after each
 * sc_step) and mirroring the library's decisions in that cycle (how many of
 * the three components it used, from its counters; the variance the third
 * was used with, rows.r3_mg2; the turn of the tilt states by the azimuth the
 * latch applied; the release of the accelerometer scale-error products,
 * recomputed from the library's means and the dense P).
 *
 * Tolerance on every sigma (41 states, every cycle): 1e-6 relative in the
 * double build; in the float build the U-D factors are float32 while the
 * reference is double, so 1e-3 relative is asserted there (observed ~7e-5). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "covan_core.h"

#define N SC_N_STATES
#if SC_REAL_DOUBLE
#define TOL 1e-6
#else
#define TOL 1e-3
#endif

typedef struct {
    int init;
    double P[N * N], M[N * N];
    sc_counters_t before;
    double psi; /* azimuth the latch applied (rad), 0 if none */
    double x_pre[N];   /* the library's mean before sc_step */
    int att_applied;
    double e_unres[3]; /* the mirror's own E[e_j^2] of the previous cycle */
    double max_rel;
    int max_at_cycle, max_state;
    long steps, updates, deferred, earth_mag;
    int bad; /* decisions the mirror cannot reproduce (rejections, errors) */
} dense_t;

static void time_update(dense_t *d, const double *phi_top, double q)
{
    int i, j, k;
    /* M = Phi P: rows 0..2 from phi_top, the rest identity */
    for (i = 0; i < N; i++) {
        for (j = 0; j < N; j++) {
            if (i < 3) {
                double s = 0.0;
                for (k = 0; k < N; k++) {
                    s += phi_top[i * N + k] * d->P[k * N + j];
                }
                d->M[i * N + j] = s;
            } else {
                d->M[i * N + j] = d->P[i * N + j];
            }
        }
    }
    /* P = M Phi^T + Q */
    for (i = 0; i < N; i++) {
        for (j = 0; j < N; j++) {
            if (j < 3) {
                double s = 0.0;
                for (k = 0; k < N; k++) {
                    s += d->M[i * N + k] * phi_top[j * N + k];
                }
                d->P[i * N + j] = s;
            } else {
                d->P[i * N + j] = d->M[i * N + j];
            }
        }
    }
    for (i = 0; i < 3; i++) {
        d->P[i * N + i] += q;
    }
    for (i = 0; i < N; i++) {
        for (j = i + 1; j < N; j++) {
            const double a = 0.5 * (d->P[i * N + j] + d->P[j * N + i]);
            d->P[i * N + j] = d->P[j * N + i] = a;
        }
    }
}

/* Joseph form, Pout = (I - K h) P (I - K h)^T + r K K^T, K = P h / (h P h + r),
 * evaluated through the rank-one structure of I - K h (O(n^2), no
 * algebraic simplification: A = (I - K h) P, then A (I - K h)^T). */
static void joseph(dense_t *d, const double *h, double r)
{
    double Ph[N], K[N], Ah[N], s = r;
    int i, j;
    for (i = 0; i < N; i++) {
        double a = 0.0;
        for (j = 0; j < N; j++) {
            a += d->P[i * N + j] * h[j];
        }
        Ph[i] = a;
    }
    for (i = 0; i < N; i++) {
        s += h[i] * Ph[i];
    }
    for (i = 0; i < N; i++) {
        K[i] = Ph[i] / s;
    }
    /* A = P - K (h^T P) = P - K Ph^T (P symmetric) */
    for (i = 0; i < N; i++) {
        for (j = 0; j < N; j++) {
            d->M[i * N + j] = d->P[i * N + j] - K[i] * Ph[j];
        }
    }
    for (i = 0; i < N; i++) {
        double a = 0.0;
        for (j = 0; j < N; j++) {
            a += d->M[i * N + j] * h[j];
        }
        Ah[i] = a;
    }
    for (i = 0; i < N; i++) {
        for (j = 0; j < N; j++) {
            d->P[i * N + j] = d->M[i * N + j] - Ah[i] * K[j] + r * K[i] * K[j];
        }
    }
    for (i = 0; i < N; i++) {
        for (j = i + 1; j < N; j++) {
            const double a = 0.5 * (d->P[i * N + j] + d->P[j * N + i]);
            d->P[i * N + j] = d->P[j * N + i] = a;
        }
    }
}

/* P <- T P T^T, T = I + k e_i e_m^T */
static void shear(dense_t *d, int i, int m, double k)
{
    int j;
    for (j = 0; j < N; j++) {
        d->P[i * N + j] += k * d->P[m * N + j];
    }
    for (j = 0; j < N; j++) {
        d->P[j * N + i] += k * d->P[j * N + m];
    }
}

/* The library's release of the scale-error products (sc_calib.c,
 * release_scale_products), recomputed in double from the dense P: the tilt
 * change of this cycle's updates from the library's means before and after
 * (undoing the subtraction of what was applied and the turn), the shears of
 * the bias states by the revealed e, and the variance released. */
static void release(dense_t *d, const sc_calib_t *cal, const double *phi, const double dxc[2])
{
    static const int gam_r[6] = {0, 1, 1, 2, 2, 2};
    static const int gam_c[6] = {0, 0, 1, 0, 1, 2};
    const double gm = (double)sc_inspect(cal)->cfg.gravity * 1e-3;
    const double kg = (double)sc_state_info(SC_X_ACC_GAMMA)->unit->si_per_unit
                      / (double)sc_state_info(SC_X_ACC_BIAS)->unit->si_per_unit;
    const sc_model_acc_t *a = &sc_inspect(cal)->acc_latched;
    const double cs = cos(d->psi), sn = sin(d->psi);
    const double p0 = (double)sc_inspect(cal)->x[0] - dxc[0], p1 = (double)sc_inspect(cal)->x[1] - dxc[1];
    double xs[2], dx[2], v[3], eh[3], q[3] = {0.0, 0.0, 0.0};
    int i, k, m;
    /* before the turn: x = R(psi) x_post; before the subtraction: + x_pre */
    xs[0] = cs * p0 - sn * p1;
    xs[1] = sn * p0 + cs * p1;
    for (i = 0; i < 2; i++) {
        double xa = 0.0;
        for (k = 0; k < N; k++) {
            xa += phi[i * N + k] * d->x_pre[k];
        }
        dx[i] = xs[i] + (d->att_applied ? d->x_pre[i] : 0.0) - xa;
    }
    for (i = 0; i < 3; i++) {
        const double c0 = (double)a->G0[i] / (double)a->T, c1 = (double)a->G0[3 + i] / (double)a->T;
        eh[i] = gm * (c0 * dx[1] - c1 * dx[0]);
        v[i] = gm * gm * (c0 * c0 * (d->P[N + 1] + xs[1] * xs[1])
                          - 2.0 * c0 * c1 * (d->P[1] + xs[0] * xs[1])
                          + c1 * c1 * (d->P[0] + xs[0] * xs[0]));
    }
    for (m = 0; m < 6; m++) {
        const int r = SC_X_ACC_BIAS + gam_r[m], g = SC_X_ACC_GAMMA + m, j = gam_c[m];
        const double xg = (double)sc_inspect(cal)->x[g];
        shear(d, r, g, -eh[j] * kg);
        if (d->e_unres[j] - v[j] > 0.0) {
            q[gam_r[m]] += (d->P[g * N + g] + xg * xg) * kg * kg * (d->e_unres[j] - v[j]);
        }
    }
    for (i = 0; i < 3; i++) {
        d->e_unres[i] = v[i];
        d->P[(SC_X_ACC_BIAS + i) * N + SC_X_ACC_BIAS + i] += q[i];
    }
}

/* The library's use of the known horizontal Earth-rate magnitude
 * (sc_calib.c, use_earth_magnitude), recomputed in double from the dense P
 * and the library's applied Earth rate u^ (unchanged by sc_step): same
 * decision, same row h and variance *r (returned 1 if used). The constants
 * must match sc_calib.c. The Earth-rate block of P is not changed by the
 * release or the tilt turn that come before it in the library. */
static int earth_mag(const dense_t *d, const sc_calib_t *cal, double *h, double *r, double *s)
{
    const double gain = 4.0, floor_degh = 1e-3, bias = 1e-3;
    const int e = SC_X_EARTH;
    const double si = (double)sc_state_info(e)->unit->si_per_unit;
    const double U = (double)sc_inspect(cal)->u_sd[1] / si;
    const double pee = d->P[e * N + e], pen = d->P[e * N + e + 1], pnn = d->P[(e + 1) * N + e + 1];
    const double v0 = (double)sc_inspect(cal)->u_hat[0] / si, v1 = (double)sc_inspect(cal)->u_hat[1] / si;
    const double vn = sqrt(v0 * v0 + v1 * v1);
    double n0, n1, var_n, var_p;
    int i;
    if (!(vn > 0.5 * U)) {
        return 0;
    }
    n0 = v0 / vn;
    n1 = v1 / vn;
    var_n = n0 * n0 * pee + 2.0 * n0 * n1 * pen + n1 * n1 * pnn;
    var_p = n1 * n1 * pee - 2.0 * n0 * n1 * pen + n0 * n0 * pnn;
    *r = 0.75 * var_p * var_p / (U * U) + floor_degh * floor_degh;
    if (!(var_p < 2.0 * U * bias * (double)sc_inspect(cal)->cfg.sigma0[SC_X_GYRO_BIAS]) || !(var_n > gain * *r)) {
        return 0;
    }
    *r = *r * var_n / (var_n - *r);
    *s = var_n + *r;
    for (i = 0; i < N; i++) {
        h[i] = 0.0;
    }
    h[e] = n0;
    h[e + 1] = n1;
    /* the innovation the library had, from its mean after the update:
     * x_e = x_e,pre + K_e nu, nu = z - h x_e,pre, h K = var_n / s, so
     * nu = (z - h x_e) s / r with z = U - |u^| */
    return 1;
}

static void hook(void *user, const sc_calib_t *cal, int post)
{
    dense_t *d = user;
    int i, k;
    if (!post) {
        if (!d->init) {
            sc_real_t P[N * N];
            assert_int_equal(sc_ud_to_cov(&sc_inspect(cal)->ud, P), SC_OK);
            for (i = 0; i < N * N; i++) {
                d->P[i] = (double)P[i];
            }
            d->init = 1;
        }
        d->before = sc_inspect(cal)->cnt;
        d->psi = sc_inspect(cal)->att_applied ? (double)sc_inspect(cal)->x[SC_X_ATT + 2] * 1e-3 : 0.0;
        d->att_applied = sc_inspect(cal)->att_applied;
        for (i = 0; i < N; i++) {
            d->x_pre[i] = (double)sc_inspect(cal)->x[i];
        }
        return;
    }
    {
        const sc_model_rows_t *o = &sc_inspect(cal)->rows;
        const unsigned used = sc_inspect(cal)->cnt.meas_used - d->before.meas_used;
        const unsigned rej = sc_inspect(cal)->cnt.meas_rejected - d->before.meas_rejected;
        const unsigned num = sc_inspect(cal)->cnt.numeric_errors - d->before.numeric_errors;
        double phi[3 * N], h[N], hm[N], rm = 0.0, sm = 1.0, dxc[2];
        sc_real_t var[N];
        int em;
        if (sc_inspect(cal)->cnt.cycles == d->before.cycles) {
            d->bad++; /* sc_step failed before the time update */
            return;
        }
        if (rej != 0 || num != 0) {
            d->bad++;
        }
        d->deferred += sc_inspect(cal)->cnt.meas_deferred - d->before.meas_deferred;
        for (i = 0; i < 3 * N; i++) {
            phi[i] = (double)o->phi_top[i];
        }
        time_update(d, phi, (double)o->q_att_mrad2);
        for (k = 0; k < (int)used; k++) {
            for (i = 0; i < N; i++) {
                h[i] = (double)o->H[k * N + i];
            }
            joseph(d, h, k == 2 ? (double)o->r3_mg2 : (double)o->r_mg2);
            d->updates++;
        }
        em = used > 0 && earth_mag(d, cal, hm, &rm, &sm);
        dxc[0] = dxc[1] = 0.0;
        if (em) {
            /* what the library's Earth-magnitude update (after the release
             * and the turn) moved the tilt means by, so that the release
             * sees the tilt change of this cycle's measurements only */
            const int e = SC_X_EARTH;
            const double si = (double)sc_state_info(e)->unit->si_per_unit;
            const double v0 = (double)sc_inspect(cal)->u_hat[0] / si, v1 = (double)sc_inspect(cal)->u_hat[1] / si;
            const double z = (double)sc_inspect(cal)->u_sd[1] / si - sqrt(v0 * v0 + v1 * v1);
            const double nu = (z - hm[e] * (double)sc_inspect(cal)->x[e] - hm[e + 1] * (double)sc_inspect(cal)->x[e + 1])
                              * sm / rm;
            const double cs = cos(d->psi), sn = sin(d->psi);
            double kt[2];
            for (i = 0; i < 2; i++) {
                kt[i] = (d->P[i * N + e] * hm[e] + d->P[i * N + e + 1] * hm[e + 1]) / sm * nu;
            }
            dxc[0] = cs * kt[0] + sn * kt[1];
            dxc[1] = -sn * kt[0] + cs * kt[1];
        }
        if (used > 0) {
            release(d, cal, phi, dxc);
        }
        if (d->psi != 0.0) {
            /* the tilt states turn with the frame: P <- T P T^T, rows and
             * columns 0, 1 by R(-psi) */
            const double cs = cos(d->psi), sn = sin(d->psi);
            for (i = 0; i < N; i++) {
                const double a = d->P[0 * N + i], b = d->P[1 * N + i];
                d->P[0 * N + i] = cs * a + sn * b;
                d->P[1 * N + i] = -sn * a + cs * b;
            }
            for (i = 0; i < N; i++) {
                const double a = d->P[i * N + 0], b = d->P[i * N + 1];
                d->P[i * N + 0] = cs * a + sn * b;
                d->P[i * N + 1] = -sn * a + cs * b;
            }
        }
        if (em) {
            joseph(d, hm, rm);
            d->updates++;
            d->earth_mag++;
        }
        d->steps++;
        assert_int_equal(sc_ud_variances(&sc_inspect(cal)->ud, var), SC_OK);
        for (i = 0; i < N; i++) {
            const double su = sqrt((double)var[i]), sd = sqrt(d->P[i * N + i]);
            const double rel = fabs(su - sd) / sd;
            if (!(rel <= d->max_rel)) {
                d->max_rel = rel;
                d->max_at_cycle = (int)sc_inspect(cal)->cnt.cycles;
                d->max_state = i;
            }
        }
    }
}

static void run_case(const covan_opts_t *o, const char *label)
{
    dense_t *d = calloc(1, sizeof *d);
    covan_out_t out;
    assert_non_null(d);
    assert_int_equal(covan_run(o, &out, hook, d), 0);
    printf("# %s: %ld cycles, %ld scalar updates (%ld of the Earth-rate magnitude), %ld deferred; max rel sigma diff %.3g "
           "(state %s, cycle %d); tolerance %.0e\n",
           label, d->steps, d->updates, d->earth_mag, d->deferred, d->max_rel,
           sc_state_info(d->max_state)->name, d->max_at_cycle, TOL);
    assert_int_equal(d->bad, 0);
    assert_true(d->steps > 1000);
    assert_int_equal(out.cnt.realignments, 0);
    assert_int_equal(out.cnt.bridged, 0);
    assert_true(d->max_rel < TOL);
    covan_out_free(&out);
    free(d);
}

static void test_three_cycles_self_heating(void **state)
{
    covan_opts_t o;
    (void)state;
    covan_opts_default(&o);
    o.po.t_rotate = 60.0; /* short cycles: the test stays fast */
    run_case(&o, "three-cycles, self-heating, nav");
}

static void test_multi_axis_chamber(void **state)
{
    covan_opts_t o;
    (void)state;
    covan_opts_default(&o);
    o.plan = COVAN_PLAN_MULTI_AXIS;
    o.profile = COVAN_PROF_CHAMBER;
    o.po.n_blocks = 1;
    run_case(&o, "multi-axis, chamber, nav");
}

static void test_mems_deferral(void **state)
{
    /* MEMS grade: the |f| - g component is deferred at the start, so the
     * mirror must follow the library's per-cycle decisions */
    covan_opts_t o;
    (void)state;
    covan_opts_default(&o);
    o.grade = SC_GRADE_MEMS;
    o.po.t_rotate = 60.0;
    o.duration = 500.0;
    run_case(&o, "three-cycles (cut at 500 s), self-heating, mems");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_three_cycles_self_heating),
        cmocka_unit_test(test_multi_axis_chamber),
        cmocka_unit_test(test_mems_deferral),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* test_covan.c - the covariance tool's U-D run (the library's own filter)
 * against a plain dense double-precision covariance recursion of the same
 * model on the same plan: P form, Phi P Phi^T + Q, Joseph-form scalar
 * updates, built from the library's own rows (sc_calib_t.rows after each
 * sc_step) and mirroring the library's decisions in that cycle (how many of
 * the three components it used, from its counters; the variance the third
 * was used with, rows.r3_mg2; the turn of the tilt states by the azimuth the
 * latch applied).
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
    double max_rel;
    int max_at_cycle, max_state;
    long steps, updates, deferred;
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

static void hook(void *user, const sc_calib_t *cal, int post)
{
    dense_t *d = user;
    int i, k;
    if (!post) {
        if (!d->init) {
            sc_real_t P[N * N];
            assert_int_equal(sc_ud_to_cov(&cal->ud, P), SC_OK);
            for (i = 0; i < N * N; i++) {
                d->P[i] = (double)P[i];
            }
            d->init = 1;
        }
        d->before = cal->cnt;
        d->psi = cal->att_applied ? (double)cal->x[SC_X_ATT + 2] * 1e-3 : 0.0;
        return;
    }
    {
        const sc_model_rows_t *o = &cal->rows;
        const unsigned used = cal->cnt.meas_used - d->before.meas_used;
        const unsigned rej = cal->cnt.meas_rejected - d->before.meas_rejected;
        const unsigned num = cal->cnt.numeric_errors - d->before.numeric_errors;
        double phi[3 * N], h[N];
        sc_real_t var[N];
        if (cal->cnt.cycles == d->before.cycles) {
            d->bad++; /* sc_step failed before the time update */
            return;
        }
        if (rej != 0 || num != 0) {
            d->bad++;
        }
        d->deferred += cal->cnt.meas_deferred - d->before.meas_deferred;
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
        d->steps++;
        assert_int_equal(sc_ud_variances(&cal->ud, var), SC_OK);
        for (i = 0; i < N; i++) {
            const double su = sqrt((double)var[i]), sd = sqrt(d->P[i * N + i]);
            const double rel = fabs(su - sd) / sd;
            if (!(rel <= d->max_rel)) {
                d->max_rel = rel;
                d->max_at_cycle = (int)cal->cnt.cycles;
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
    printf("# %s: %ld cycles, %ld scalar updates, %ld deferred; max rel sigma diff %.3g "
           "(state %s, cycle %d); tolerance %.0e\n",
           label, d->steps, d->updates, d->deferred, d->max_rel,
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

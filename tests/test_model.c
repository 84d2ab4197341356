/*
 * test_model.c - the F and H rows of sc_model against finite differences of
 * the nonlinear model: a unit turning at 10 deg/s about a skew body axis in
 * gravity, on the rotating Earth, with every sensor error of MODEL.md and
 * non-zero temperatures. For each state k, the estimate is perturbed by
 * eps_k (dp = eps e_k), the raw increments are compensated by the library,
 * the computed attitude is integrated exactly (double), and the resulting
 * attitude error x(t1) and measurement z are compared with the library's
 * columns B[:, k] (phi_top) and H[:, k]. Catches sign, frame, unit and
 * half-interval errors.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "sc_model.h"
#include "sc_math.h"

#define NS SC_N_STATES
#define NSAMP 10
#define DT 0.01
#define G 9.8155
#define OMEGA_E 7.292115e-5
#define LAT 0.97302106

typedef struct { double w, x, y, z; } qd_t;

static qd_t qmul(qd_t a, qd_t b)
{
    qd_t r;
    r.w = a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z;
    r.x = a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y;
    r.y = a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x;
    r.z = a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w;
    return r;
}

static qd_t qrot(const double v[3])
{
    const double a = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    const double s = a > 1e-300 ? sin(a / 2) / a : 0.5;
    qd_t q = {cos(a / 2), s * v[0], s * v[1], s * v[2]};
    return q;
}

static void qdcm(qd_t q, double C[9])
{
    const double w = q.w, x = q.x, y = q.y, z = q.z;
    C[0] = w * w + x * x - y * y - z * z; C[1] = 2 * (x * y - w * z); C[2] = 2 * (x * z + w * y);
    C[3] = 2 * (x * y + w * z); C[4] = w * w - x * x + y * y - z * z; C[5] = 2 * (y * z - w * x);
    C[6] = 2 * (x * z - w * y); C[7] = 2 * (y * z + w * x); C[8] = w * w - x * x - y * y + z * z;
}

/* The experiment: true motion and sensor errors. */
static double axis_b[3], rate, u_true[3];
static qd_t q0; /* true attitude at t = 0, body -> ENU */
static double p_true[NS]; /* internal units (att, earth: 0) */
static sc_model_temps_t temps;

static qd_t true_att(double t)
{
    const double e[3] = {-u_true[0] * t, -u_true[1] * t, -u_true[2] * t};
    const double b[3] = {axis_b[0] * rate * t, axis_b[1] * rate * t, axis_b[2] * rate * t};
    return qmul(qmul(qrot(e), q0), qrot(b));
}

static double si(int k)
{
    return (double)sc_state_info(k)->unit->si_per_unit;
}

/* Sensor error matrices and biases of parameter vector p (internal). */
static void sensor(const double *p, double Ag[9], double bg[3], double Aa[9], double ba[3])
{
    static const int gr[6] = {0, 1, 1, 2, 2, 2}, gc[6] = {0, 0, 1, 0, 1, 2};
    int i;
    memset(Aa, 0, 9 * sizeof(double));
    for (i = 0; i < 9; i++) {
        Ag[i] = p[SC_X_GYRO_THETA + i] * si(SC_X_GYRO_THETA + i);
    }
    for (i = 0; i < 6; i++) {
        Aa[3 * gr[i] + gc[i]] = p[SC_X_ACC_GAMMA + i] * si(SC_X_ACC_GAMMA + i);
    }
    for (i = 0; i < 3; i++) {
        Ag[4 * i] += p[SC_X_GYRO_SCALE_TC + i] * si(SC_X_GYRO_SCALE_TC + i) * (double)temps.dT_g[i];
        Aa[4 * i] += p[SC_X_ACC_SCALE_TC + i] * si(SC_X_ACC_SCALE_TC + i) * (double)temps.dT_a[i];
        bg[i] = p[SC_X_GYRO_BIAS + i] * si(SC_X_GYRO_BIAS + i)
              + p[SC_X_GYRO_BIAS_TC + i] * si(SC_X_GYRO_BIAS_TC + i) * (double)temps.dT_g[i]
              + p[SC_X_GYRO_BIAS_TDOT + i] * si(SC_X_GYRO_BIAS_TDOT + i) * (double)temps.Tdot_g[i];
        ba[i] = p[SC_X_ACC_BIAS + i] * si(SC_X_ACC_BIAS + i)
              + p[SC_X_ACC_BIAS_TC + i] * si(SC_X_ACC_BIAS_TC + i) * (double)temps.dT_a[i];
    }
}

/* Raw increments of sample k (exact: Simpson on 16 sub-steps for dv). */
static void raw_sample(int k, double dth[3], double dv[3])
{
    double Ag[9], bg[3], Aa[9], ba[3], w[3], f[3] = {0, 0, 0};
    int i, j, s;
    sensor(p_true, Ag, bg, Aa, ba);
    for (i = 0; i < 3; i++) {
        w[i] = axis_b[i] * rate;
    }
    for (s = 0; s <= 16; s++) {
        const double t = (k + s / 16.0) * DT, wt = (s == 0 || s == 16) ? 1 : (s % 2 ? 4 : 2);
        double C[9], fb[3];
        qdcm(true_att(t), C);
        for (i = 0; i < 3; i++) {
            fb[i] = C[6 + i] * G; /* C^T (0, 0, g) */
        }
        for (i = 0; i < 3; i++) {
            f[i] += wt * fb[i] * DT / 48.0;
        }
    }
#if SC_WITH_LEVER
    {
        /* constant rate: only the centripetal term w x (w x r) */
        double r[3], a1[3], a2[3];
        for (i = 0; i < 3; i++) {
            r[i] = p_true[SC_X_LEVER + i] * si(SC_X_LEVER + i);
        }
        a1[0] = w[1] * r[2] - w[2] * r[1]; a1[1] = w[2] * r[0] - w[0] * r[2]; a1[2] = w[0] * r[1] - w[1] * r[0];
        a2[0] = w[1] * a1[2] - w[2] * a1[1]; a2[1] = w[2] * a1[0] - w[0] * a1[2]; a2[2] = w[0] * a1[1] - w[1] * a1[0];
        for (i = 0; i < 3; i++) {
            f[i] += a2[i] * DT;
        }
    }
#endif
    for (i = 0; i < 3; i++) {
        double a = 0, b = 0;
        for (j = 0; j < 3; j++) {
            a += ((i == j) + Ag[3 * i + j]) * w[j] * DT;
            b += ((i == j) + Aa[3 * i + j]) * f[j];
#if SC_WITH_GSENS
            a += p_true[SC_X_GYRO_GSENS + 3 * i + j] * si(SC_X_GYRO_GSENS + 3 * i + j) * f[j];
#endif
        }
        dth[i] = a + bg[i] * DT;
        dv[i] = b + ba[i] * DT;
    }
}

typedef struct {
    double x[3];        /* attitude error at t1, mrad */
    double z[3];        /* measurement, mg (E, N, |f| - g) */
    sc_model_rows_t rows;
} outcome_t;

/* One interval with estimates p_hat (internal units), filter Earth rate
 * u_hat and initial attitude error x0 (mrad). */
static void run(const double *p_hat, const double u_hat[3], const double x0[3], outcome_t *o)
{
    sc_real_t pr[NS];
    sc_comp_t comp;
    sc_model_acc_t acc;
    sc_real_t w_prev[3];
    sc_model_env_t env;
    double dvref[3] = {0, 0, 0}, f[3], fn, C[9], Ct[9];
    const double x0r[3] = {x0[0] * 1e-3, x0[1] * 1e-3, x0[2] * 1e-3};
    qd_t qc = qmul(qrot(x0r), true_att(0.0));
    int i, k;
    for (i = 0; i < NS; i++) {
        pr[i] = (sc_real_t)p_hat[i];
    }
    assert_int_equal(sc_model_comp(pr, &temps, &comp), SC_OK);
    sc_model_acc_reset(&acc, (sc_real_t)(NSAMP * DT / 2));
#if SC_WITH_LEVER
    {
        /* the previous sample (same motion) under the same compensation */
        double dth[3], dv[3];
        sc_real_t rth[3];
        raw_sample(0, dth, dv);
        for (i = 0; i < 3; i++) {
            rth[i] = (sc_real_t)dth[i];
        }
        sc_model_comp_rate(&comp, rth, (sc_real_t)DT, w_prev);
        for (i = 0; i < 3; i++) {
            acc.w_prev[i] = w_prev[i];
        }
    }
#else
    w_prev[0] = w_prev[1] = w_prev[2] = (sc_real_t)0.0; /* ignored without a lever */
#endif
    for (k = 0; k < NSAMP; k++) {
        double dth[3], dv[3], th_c[3], v_c[3], Cm[9];
        sc_real_t rth[3], rv[3], cth[3], cv[3], Cr[9], thr[3], vr[3];
        const double eh[3] = {-u_hat[0] * DT / 2, -u_hat[1] * DT / 2, -u_hat[2] * DT / 2};
        raw_sample(k, dth, dv);
        for (i = 0; i < 3; i++) {
            rth[i] = (sc_real_t)dth[i];
            rv[i] = (sc_real_t)dv[i];
        }
        sc_model_correction(&comp, rth, rv, (sc_real_t)DT, w_prev, cth, cv);
        for (i = 0; i < 3; i++) {
            th_c[i] = dth[i] + (double)cth[i];
            v_c[i] = dv[i] + (double)cv[i];
        }
        {
            const double hth[3] = {th_c[0] / 2, th_c[1] / 2, th_c[2] / 2};
            qdcm(qmul(qmul(qrot(eh), qc), qrot(hth)), Cm);
        }
        for (i = 0; i < 9; i++) {
            Cr[i] = (sc_real_t)Cm[i];
        }
        for (i = 0; i < 3; i++) {
            thr[i] = (sc_real_t)th_c[i];
            vr[i] = (sc_real_t)v_c[i];
            dvref[i] += Cm[3 * i] * v_c[0] + Cm[3 * i + 1] * v_c[1] + Cm[3 * i + 2] * v_c[2];
        }
        sc_model_acc_sample(&acc, Cr, thr, vr, (sc_real_t)DT);
        {
            const double e[3] = {-u_hat[0] * DT, -u_hat[1] * DT, -u_hat[2] * DT};
            qc = qmul(qmul(qrot(e), qc), qrot(th_c));
        }
    }
    /* x from C' C^T = I + [x x] */
    qdcm(qc, C);
    qdcm(true_att(NSAMP * DT), Ct);
    {
        double E[9];
        int a, b, m;
        for (a = 0; a < 3; a++) {
            for (b = 0; b < 3; b++) {
                E[3 * a + b] = 0;
                for (m = 0; m < 3; m++) {
                    E[3 * a + b] += C[3 * a + m] * Ct[3 * b + m];
                }
            }
        }
        o->x[0] = (E[7] - E[5]) / 2 * 1e3;
        o->x[1] = (E[2] - E[6]) / 2 * 1e3;
        o->x[2] = (E[3] - E[1]) / 2 * 1e3;
    }
    for (i = 0; i < 3; i++) {
        f[i] = dvref[i] / (NSAMP * DT);
    }
    fn = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    o->z[0] = f[0] / 9.80665e-3;
    o->z[1] = f[1] / 9.80665e-3;
    o->z[2] = (fn - G) / 9.80665e-3;
    env.gravity = (sc_real_t)G;
    for (i = 0; i < 3; i++) {
        env.u_hat[i] = (sc_real_t)u_hat[i];
    }
    env.gyro_arw = (sc_real_t)1e-6;
    env.acc_vrw = (sc_real_t)1e-5;
    env.dv_lsb = (sc_real_t)1e-6;
    {
        sc_real_t dvr[3] = {(sc_real_t)dvref[0], (sc_real_t)dvref[1], (sc_real_t)dvref[2]};
        assert_int_equal(sc_model_acc_finish(&acc), SC_OK);
        assert_int_equal(sc_model_build(&acc, &comp, &temps, &env, dvr, &o->rows), SC_OK);
    }
}

static void setup_experiment(void)
{
    const double a[3] = {0.8, 0.5, 0.33};
    const double r0[3] = {0.3, -0.2, 1.1};
    const double n = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    int i;
    for (i = 0; i < 3; i++) {
        axis_b[i] = a[i] / n;
    }
    rate = 10.0 * 3.14159265358979323846 / 180.0;
    u_true[0] = 0.0;
    u_true[1] = OMEGA_E * cos(LAT);
    u_true[2] = OMEGA_E * sin(LAT);
    q0 = qrot(r0);
    /* a unit with errors of a few a priori sigmas (nav), warm, heating */
    for (i = 0; i < NS; i++) {
        p_true[i] = i < SC_N_NAV ? 0.0 : (double)sc_state_sigma0(i, SC_GRADE_NAV) * sin(1.7 * i + 0.3) * 2.0;
#if SC_WITH_LEVER
        /* at the centre: the lever effect's dependence on the gyro errors
         * (neglected by the model, 2 |w| |r| per unit rate error) stays out;
         * the lever columns do not depend on the lever itself */
        if (i >= SC_X_LEVER && i < SC_X_LEVER + 3) {
            p_true[i] = 0.0;
        }
#endif
    }
    for (i = 0; i < 3; i++) {
        temps.dT_a[i] = (sc_real_t)(8.0 + i);
        temps.dT_g[i] = (sc_real_t)(10.0 - 2.0 * i);
        temps.Tdot_g[i] = (sc_real_t)(0.01 + 0.004 * i);
    }
}

static double col_norm(const sc_real_t *M, int stride, int k, int rows)
{
    double s = 0;
    int r;
    for (r = 0; r < rows; r++) {
        s += (double)M[r * stride + k] * (double)M[r * stride + k];
    }
    return sqrt(s);
}

#if SC_REAL_DOUBLE
#define REL_TOL 2e-3
#else
#define REL_TOL 2e-2
#endif

/* Every column of phi_top (attitude rows of F) and of H agrees with the
 * finite difference of the nonlinear model. */
static void test_F_and_H_match_finite_differences(void **state)
{
    static outcome_t ref, per;
    const double zero3[3] = {0, 0, 0};
    double worst_b = 0, worst_h = 0;
    int k, r, checked = 0;
    (void)state;
    setup_experiment();
    run(p_true, u_true, zero3, &ref);
    for (k = 0; k < NS; k++) {
        double p_hat[NS], uh[3] = {u_true[0], u_true[1], u_true[2]}, x0[3] = {0, 0, 0};
        const double eps = k < 3 ? 0.2 : (double)sc_state_sigma0(k, SC_GRADE_NAV) * 0.5;
        double nb, nh, tol_b, tol_h;
        memcpy(p_hat, p_true, sizeof p_hat);
        if (k < 3) {
            x0[k] = eps;                         /* x(t0) = eps e_k */
        } else if (k < SC_N_NAV) {
            uh[k - 3] -= eps * si(k);            /* du = u - u^ = eps */
        } else {
            p_hat[k] -= eps;                     /* dp = p - p^ = eps */
        }
        run(p_hat, uh, x0, &per);
        nb = col_norm(ref.rows.phi_top, NS, k, 3);
        nh = col_norm(ref.rows.H, NS, k, 3);
        /* a column the model says is zero may have a second-order trace: the
         * g-sensitivity estimate times an accelerometer error, ~1 nrad per mg */
        tol_b = REL_TOL * nb + (nb == 0.0 ? 5e-6 : 1e-9);
        tol_h = 0.0; /* per row below */
        nh = nh > 0 ? nh : 1.0;
        for (r = 0; r < 3; r++) {
            const double fd_b = (per.x[r] - ref.x[r]) / eps;
            const double fd_h = (per.z[r] - ref.z[r]) / eps;
            const double eb = fabs(fd_b - (double)ref.rows.phi_top[r * NS + k]);
            /* z = H_x x(t1) + H_k dp with x(t1) = phi_top dp: the total change */
            double hk = k < 3 ? 0.0 : (double)ref.rows.H[r * NS + k];
            double eh, mag = fabs(hk);
            int j;
            for (j = 0; j < 3; j++) {
                const double c = (double)ref.rows.H[r * NS + j] * (double)ref.rows.phi_top[j * NS + k];
                hk += c;
                mag += fabs(c);
            }
            eh = fabs(fd_h - hk);
            /* 1 % of the row's contributions: the terms of first order in
             * the interval's rotation angle (1.7e-2 rad) that the model
             * neglects reach 0.8 % on the gyro rows (measured; up to 8e-6 mg per unit
             * absolute where contributions cancel: 8 ng, below any noise), while a sign,
             * unit or half-interval error is 50 % or more */
            tol_h = 1e-2 * mag + 1e-5;
            if (eb > tol_b || eh > tol_h) {
                printf("    %s row %d: B %.6g fd %.6g | H x(t1)-total %.6g fd %.6g\n", sc_state_info(k)->name, r,
                       (double)ref.rows.phi_top[r * NS + k], fd_b, hk, fd_h);
            }
            if (nb > 0 && eb / nb > worst_b) worst_b = eb / nb;
            if (eh / tol_h > worst_h) worst_h = eh / tol_h;
            assert_true(eb <= tol_b);
            assert_true(eh <= tol_h);
        }
        checked++;
    }
    printf("    %d states: worst relative column error F %.2e; H error at %.0f %% of its tolerance\n", checked, worst_b, 100 * worst_h);
}

/* The check above would catch a broken column: flip the sign of one. */
static void test_finite_difference_check_catches_a_sign_error(void **state)
{
    static outcome_t ref, per;
    const double zero3[3] = {0, 0, 0};
    double p_hat[NS];
    const int k = SC_X_GYRO_THETA + 5;
    const double eps = 300.0;
    int r, caught = 0;
    (void)state;
    setup_experiment();
    run(p_true, u_true, zero3, &ref);
    memcpy(p_hat, p_true, sizeof p_hat);
    p_hat[k] -= eps;
    run(p_hat, u_true, zero3, &per);
    for (r = 0; r < 3; r++) {
        const double fd = (per.x[r] - ref.x[r]) / eps;
        const double wrong = -(double)ref.rows.phi_top[r * NS + k];
        if (fabs(fd - wrong) > REL_TOL * col_norm(ref.rows.phi_top, NS, k, 3) + 1e-9) {
            caught = 1;
        }
    }
    assert_true(caught);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_F_and_H_match_finite_differences),
        cmocka_unit_test(test_finite_difference_check_catches_a_sign_error),
    };
    return cmocka_run_group_tests_name("model", tests, NULL, NULL);
}

/*
 * test_ud.c - the U-D factor operations of sc_ud against the dense double
 * reference (tests/support/ref_dense), their error paths, and the float32
 * case that motivates the factor form.
 *
 * How accuracy is measured. Every operation starts from factors held in
 * sc_real_t; the reference starts from P0 = U D U^T formed in double from
 * exactly those factors, so that only the operation's own rounding is
 * measured. The result's factors are also reconstructed in double. The error
 * is ||P_ud - P_ref||_F / ||P_ref||_F ("relative P error"), except for the
 * measurement update, where it is ||P_ud - P_ref||_F / ||P_prior||_F: the
 * double Joseph reference itself has an absolute error of a few eps
 * ||P_prior||, which relative to a nearly singular posterior (a very
 * accurate measurement at small n) reached 4e-12 while Bierman's own error,
 * checked once offline against a long-double reference (not part of this
 * suite), stayed below 2.2e-15 for every kappa; measured relative to the
 * prior the reference is good to ~1e-15.
 *
 * Problems: P = Q diag(lambda) Q^T with Q random orthogonal and lambda
 * log-spaced from 1 to 1/kappa (ref_random_spd), n = 1..SC_UD_NMAX (39).
 * kappa = 1 and 1e2 are "well conditioned"; kappa up to 1e8 is tested in
 * both builds (the factors are generated in double and rounded, so they are
 * exact even where float could not factor such a P itself).
 *
 * Tolerances (relative P error), stated once here and printed by each test
 * with the largest error observed:
 *   double build: 1e-12 for every operation and every kappa <= 1e8 (the
 *     brief's requirement is 1e-10 when well conditioned). These operations
 *     are backward stable, so their error relative to ||P|| does not grow
 *     with kappa; observed errors are at most 2e-15.
 *   float build: 2e-5 (about 170 eps_float) for every kappa <= 1e8, same
 *     reason; observed errors are at most 1.6e-6.
 *   dense factorisation from a dense P: same tolerance, but rounding a P of
 *     kappa = 1e8 to float can leave it indefinite (its smallest eigenvalue
 *     is below the rounding error; seen in 3 of 190 random P, none at 1e7),
 *     where SC_E_NOT_POSDEF is the right answer, so the float build tests
 *     sc_ud_factor for kappa <= 1e6.
 *   structured vs dense Thornton ("equal to rounding"): relative P
 *     difference <= 50 n eps, factor elements within 100 n eps.
 *   float32 stress case: see the comment above its test.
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
#include "sc_ud.h"
#include "sc_math.h"
#include "ref_dense.h"

#define NM SC_UD_NMAX

#if SC_REAL_DOUBLE
#define TOL_P 1e-12
#define FACTOR_KAPPA_MAX 1e8
#define STRESS_TOL_P 1e-12
#define STRESS_TOL_HPH 1e-12
#else
#define TOL_P 2e-5
#define FACTOR_KAPPA_MAX 1e6
#define STRESS_TOL_P 5e-4
#define STRESS_TOL_HPH 5e-3
#endif

static const double kappas[] = {1.0, 1e2, 1e4, 1e6, 1e8};
#define NKAPPA ((int)(sizeof kappas / sizeof kappas[0]))
#define TRIALS 2

/* ---- helpers ------------------------------------------------------------ */

/* |a - b| <= tol in double (CMocka 1.1.5's assert_float_equal works in
 * float, which would hide double-build errors). */
#define assert_close(a, b, tol)                                                        \
    do {                                                                               \
        double a_ = (double)(a), b_ = (double)(b), t_ = (double)(tol);                 \
        if (!(fabs(a_ - b_) <= t_)) {                                                  \
            fail_msg("%s = %.17g, %s = %.17g: |diff| %.3g > %.3g", #a, a_, #b, b_,     \
                     fabs(a_ - b_), t_);                                               \
        }                                                                              \
    } while (0)

static sc_real_t next_up(sc_real_t a)
{
#if SC_REAL_DOUBLE
    return nextafter(a, INFINITY);
#else
    return nextafterf(a, INFINITY);
#endif
}

static double uel(const sc_ud_t *ud, int i, int j)
{
    return i == j ? 1.0 : (i < j ? (double)ud->u[SC_UD_IDX(i, j)] : 0.0);
}

/* P = U D U^T in double from the sc_real_t factors. */
static void ud_to_double(const sc_ud_t *ud, double *P)
{
    int n = ud->n, i, j, k;
    for (i = 0; i < n; i++) {
        for (k = i; k < n; k++) {
            double s = 0.0;
            for (j = k; j < n; j++) {
                s += uel(ud, i, j) * (double)ud->d[j] * uel(ud, k, j);
            }
            P[i * n + k] = s;
            P[k * n + i] = s;
        }
    }
}

/* Random factors of a P with condition number ~kappa; P0 = their exact P. */
static void random_factor(ref_rng_t *g, int n, double kappa, sc_ud_t *ud, double *P0)
{
    static double P[NM * NM], U[NM * NM], D[NM];
    int i, j, rc;
    ref_random_spd(g, n, kappa, 1.0, P);
    rc = ref_ud_factor(n, P, U, D);
    assert_int_equal(rc, 0);
    memset(ud, 0, sizeof *ud);
    ud->n = n;
    for (j = 0; j < n; j++) {
        for (i = 0; i < j; i++) {
            ud->u[SC_UD_IDX(i, j)] = (sc_real_t)U[i * n + j];
        }
        ud->d[j] = (sc_real_t)D[j];
    }
    ud_to_double(ud, P0);
}

static int same_factor(const sc_ud_t *a, const sc_ud_t *b)
{
    int n = a->n;
    if (a->n != b->n) {
        return 0;
    }
    if (n < 1 || n > NM) {
        return 1;
    }
    return memcmp(a->u, b->u, sizeof(sc_real_t) * (size_t)SC_UD_NPACKED(n)) == 0 &&
           memcmp(a->d, b->d, sizeof(sc_real_t) * (size_t)n) == 0;
}

/* The accuracy check every operation test uses (and the "can fail" tests
 * apply to broken results). */
static int p_close(int n, const double *P, const double *Pref, double tol, double *err)
{
    double e = ref_rel_err_fro(n, n, P, Pref);
    if (err != NULL) {
        *err = e;
    }
    return e <= tol; /* false for NaN */
}

static void to_real(int len, const double *a, sc_real_t *out)
{
    int i;
    for (i = 0; i < len; i++) {
        out[i] = (sc_real_t)a[i];
    }
}

static void to_double(int len, const sc_real_t *a, double *out)
{
    int i;
    for (i = 0; i < len; i++) {
        out[i] = (double)a[i];
    }
}

/* ||P - Pref||_F / ||Pbase||_F <= tol (measurement updates: Pbase = prior). */
static int p_close_rel_to(int n, const double *P, const double *Pref, const double *Pbase,
                          double tol, double *err)
{
    double e = ref_rel_err_fro(n, n, P, Pref) * ref_norm_fro(n, n, Pref) / ref_norm_fro(n, n, Pbase);
    if (err != NULL) {
        *err = e;
    }
    return e <= tol;
}

static void report(const char *what, const double *maxerr, double tol)
{
    int k;
    printf("    %-26s max rel P error (tol %.0e):", what, tol);
    for (k = 0; k < NKAPPA; k++) {
        if (maxerr[k] >= 0.0) {
            printf(" k=%.0e:%.1e", kappas[k], maxerr[k]);
        }
    }
    printf("\n");
}

/* A random transition of the calibration's shape: A near a small rotation,
 * B small dense coupling, written as the first m rows of Phi; the dense Phi
 * (n x n) is [[A, B], [0, I]]. */
static void random_structured_phi(ref_rng_t *g, int n, int m, double *phi_top, double *phi)
{
    int i, j;
    for (i = 0; i < m; i++) {
        for (j = 0; j < n; j++) {
            if (j < m) {
                phi_top[i * n + j] = (i == j ? 1.0 : 0.0) + 0.01 * ref_rng_normal(g);
            } else {
                phi_top[i * n + j] = 0.05 * ref_rng_normal(g);
            }
        }
    }
    ref_identity(n, phi);
    for (i = 0; i < m; i++) {
        for (j = 0; j < n; j++) {
            phi[i * n + j] = phi_top[i * n + j];
        }
    }
}

/* ---- the reference itself ---------------------------------------------- */

/* The helpers other tests rely on do what ref_dense.h says: requested
 * condition number, determinism, Cholesky / U-D factor round trips,
 * rejection of an indefinite matrix, an accurate quadratic form. */
static void test_reference_helpers_behave_as_documented(void **state)
{
    static double P[NM * NM], L[NM * NM], U[NM * NM], Pr[NM * NM], LLt[NM * NM];
    double D[NM], h[NM], a, b, c;
    ref_rng_t g, g2;
    int i;
    (void)state;
    ref_rng_seed(&g, 7);
    g2 = g;
    a = ref_rng_normal(&g);
    assert_true(a == ref_rng_normal(&g2)); /* same seed, same stream */
    ref_rng_seed(&g, 7);
    assert_true(a == ref_rng_normal(&g));
    ref_random_spd(&g, NM, 1e6, 2.0, P);
    c = ref_cond_spd(NM, P);
    assert_true(fabs(c / 1e6 - 1.0) < 1e-6);
    assert_int_equal(ref_cholesky(NM, P, L), 0);
    ref_mat_mul_bt(NM, NM, NM, L, L, LLt);
    assert_true(ref_rel_err_fro(NM, NM, LLt, P) < 1e-14);
    assert_int_equal(ref_ud_factor(NM, P, U, D), 0);
    ref_ud_to_cov(NM, U, D, Pr);
    assert_true(ref_rel_err_max(NM, NM, Pr, P) < 1e-14);
    P[5 * NM + 5] = -1.0;
    assert_int_equal(ref_cholesky(NM, P, NULL), 6);
    /* (1e16 + 1 - 1e16) * 1 : plain double gives 0 or 2, the accurate sum 1 */
    {
        const double x[3] = {1e16, 1.0, -1e16}, y[3] = {1.0, 1.0, 1.0};
        assert_true(ref_dot_accurate(3, x, y) == 1.0);
    }
    for (i = 0; i < NM; i++) {
        h[i] = ref_rng_normal(&g);
    }
    ref_random_spd(&g, NM, 1e2, 1.0, P);
    b = 0.0;
    for (i = 0; i < NM * NM; i++) {
        b += h[i / NM] * P[i] * h[i % NM];
    }
    assert_true(fabs(ref_quad_form(NM, P, h) - b) <= 1e-13 * fabs(b));
}

/* ---- factorisation, reconstruction -------------------------------------- */

static void test_factor_reconstructs_P(void **state)
{
    static double Pd[NM * NM], Pin[NM * NM], Pud[NM * NM];
    static sc_real_t P[NM * NM];
    double maxerr[NKAPPA];
    ref_rng_t g;
    int n, k, t;
    (void)state;
    ref_rng_seed(&g, 101);
    for (k = 0; k < NKAPPA; k++) {
        maxerr[k] = -1.0;
        if (kappas[k] > FACTOR_KAPPA_MAX) {
            continue;
        }
        maxerr[k] = 0.0;
        for (n = 1; n <= NM; n++) {
            for (t = 0; t < TRIALS; t++) {
                sc_ud_t ud;
                double e;
                ref_random_spd(&g, n, kappas[k], 1.0, Pd);
                to_real(n * n, Pd, P);
                to_double(n * n, P, Pin); /* the input as the library sees it */
                assert_int_equal(sc_ud_factor(&ud, n, P), SC_OK);
                assert_int_equal(ud.n, n);
                ud_to_double(&ud, Pud);
                if (!p_close(n, Pud, Pin, TOL_P, &e)) {
                    fail_msg("factor n=%d kappa=%g err %g", n, kappas[k], e);
                }
                if (e > maxerr[k]) {
                    maxerr[k] = e;
                }
            }
        }
    }
    report("factor (backward error)", maxerr, TOL_P);
}

static void test_factor_reads_only_upper_triangle(void **state)
{
    static double Pd[NM * NM];
    static sc_real_t P[NM * NM], P2[NM * NM];
    sc_ud_t a, b;
    ref_rng_t g;
    int i, j, n = NM;
    (void)state;
    ref_rng_seed(&g, 102);
    ref_random_spd(&g, n, 1e3, 1.0, Pd);
    to_real(n * n, Pd, P);
    memcpy(P2, P, sizeof P);
    for (i = 0; i < n; i++) {
        for (j = 0; j < i; j++) {
            P2[i * n + j] = (sc_real_t)NAN; /* lower triangle garbage */
        }
    }
    assert_int_equal(sc_ud_factor(&a, n, P), SC_OK);
    assert_int_equal(sc_ud_factor(&b, n, P2), SC_OK);
    assert_true(same_factor(&a, &b));
}

/* P := T P T^T, T = [[A, 0], [0, I]]: against the dense product; the
 * trailing block's factors are untouched; errors leave the factor as it was. */
static void test_transform_leading_matches_dense_product(void **state)
{
    static double P0[NM * NM], Pref[NM * NM], P1[NM * NM];
    ref_rng_t g;
    int t;
    (void)state;
    ref_rng_seed(&g, 461);
    for (t = 0; t < 12; t++) {
        const int n = t < 6 ? NM : 1 + t;
        const int k = 1 + t % (n < 2 ? n : 2);
        sc_real_t A[SC_UD_MMAX * SC_UD_MMAX];
        double Ad[SC_UD_MMAX * SC_UD_MMAX];
        sc_ud_t ud, ud0;
        int i, j, m, l;
        random_factor(&g, n, t % 2 ? 1e6 : 1e2, &ud, P0);
        ud0 = ud;
        for (i = 0; i < k * k; i++) {
            /* a rotation-like matrix: identity plus a random part */
            A[i] = (sc_real_t)((i % (k + 1) == 0 ? 1.0 : 0.0) + 0.3 * (ref_rng_uniform(&g) - 0.5));
            Ad[i] = (double)A[i];
        }
        /* Pref = T P0 T^T */
        for (i = 0; i < n; i++) {
            for (j = 0; j < n; j++) {
                double s = 0.0;
                for (m = 0; m < n; m++) {
                    const double ti = i < k ? (m < k ? Ad[i * k + m] : 0.0) : (m == i ? 1.0 : 0.0);
                    if (ti == 0.0) {
                        continue;
                    }
                    for (l = 0; l < n; l++) {
                        const double tj = j < k ? (l < k ? Ad[j * k + l] : 0.0) : (l == j ? 1.0 : 0.0);
                        s += ti * P0[m * n + l] * tj;
                    }
                }
                Pref[i * n + j] = s;
            }
        }
        assert_int_equal(sc_ud_transform_leading(&ud, k, A), SC_OK);
        ud_to_double(&ud, P1);
        assert_true(p_close(n, P1, Pref, TOL_P, NULL));
        for (j = k; j < n; j++) {
            for (i = k; i < j; i++) {
                assert_true(ud.u[SC_UD_IDX(i, j)] == ud0.u[SC_UD_IDX(i, j)]);
            }
            assert_true(ud.d[j] == ud0.d[j]);
        }
        ud = ud0;
        assert_int_equal(sc_ud_transform_leading(&ud, 0, A), SC_E_DIM);
        assert_int_equal(sc_ud_transform_leading(&ud, 3, A), SC_E_DIM);
        assert_int_equal(sc_ud_transform_leading(NULL, k, A), SC_E_ARG);
        assert_int_equal(sc_ud_transform_leading(&ud, k, NULL), SC_E_ARG);
        A[0] = (sc_real_t)NAN;
        assert_int_equal(sc_ud_transform_leading(&ud, k, A), SC_E_NAN);
        for (i = 0; i < k * k; i++) {
            A[i] = (sc_real_t)0.0; /* singular */
        }
        assert_int_equal(sc_ud_transform_leading(&ud, k, A), SC_E_NOT_POSDEF);
        assert_true(same_factor(&ud, &ud0));
    }
}

static void test_to_cov_and_variances_match_factors(void **state)
{
    static double P0[NM * NM], Pc[NM * NM];
    static sc_real_t P[NM * NM];
    sc_real_t var[NM];
    sc_ud_t ud;
    ref_rng_t g;
    int n, i, j;
    (void)state;
    ref_rng_seed(&g, 103);
    for (n = 1; n <= NM; n++) {
        random_factor(&g, n, 1e4, &ud, P0);
        assert_int_equal(sc_ud_to_cov(&ud, P), SC_OK);
        assert_int_equal(sc_ud_variances(&ud, var), SC_OK);
        for (i = 0; i < n; i++) {
            for (j = 0; j < n; j++) {
                assert_true(P[i * n + j] == P[j * n + i]); /* exactly symmetric */
            }
            assert_close(var[i], P0[i * n + i], 50 * SC_REAL_EPS * P0[i * n + i]);
        }
        to_double(n * n, P, Pc);
        assert_true(p_close(n, Pc, P0, TOL_P, NULL));
    }
}

static void test_init_diag_gives_identity_U(void **state)
{
    sc_real_t var[NM];
    static double P0[NM * NM];
    sc_ud_t ud;
    int i, j, n = NM;
    (void)state;
    memset(&ud, 0x7f, sizeof ud); /* garbage */
    for (i = 0; i < n; i++) {
        var[i] = (sc_real_t)(0.5 + i);
    }
    assert_int_equal(sc_ud_init_diag(&ud, n, var), SC_OK);
    ud_to_double(&ud, P0);
    for (i = 0; i < n; i++) {
        for (j = 0; j < n; j++) {
            assert_true(P0[i * n + j] == (i == j ? (double)var[i] : 0.0));
        }
    }
}

/* ---- Bierman -------------------------------------------------------------- */

static void test_bierman_matches_joseph_update(void **state)
{
    static double P0[NM * NM], Pref[NM * NM], Pud[NM * NM];
    double hd[NM], maxerr[NKAPPA];
    sc_real_t h[NM];
    ref_rng_t g;
    int n, k, t, i;
    (void)state;
    ref_rng_seed(&g, 201);
    for (k = 0; k < NKAPPA; k++) {
        maxerr[k] = 0.0;
        for (n = 1; n <= NM; n++) {
            for (t = 0; t < 2 * TRIALS; t++) {
                sc_ud_t ud;
                sc_real_t r;
                double hph = 0.0, e;
                random_factor(&g, n, kappas[k], &ud, P0);
                ref_rng_normal_vec(&g, n, 1.0, hd);
                to_real(n, hd, h);
                to_double(n, h, hd);
                for (i = 0; i < n * n; i++) {
                    hph += hd[i / n] * P0[i] * hd[i % n];
                }
                /* alternately an ordinary and a very accurate measurement */
                r = (sc_real_t)(hph * ((t & 1) ? 1e-4 : 0.3));
                ref_joseph_update(n, P0, hd, (double)r, Pref, NULL, NULL);
                assert_int_equal(sc_ud_bierman_update(&ud, NULL, h, 0, r, 0, NULL, NULL), SC_OK);
                ud_to_double(&ud, Pud);
                if (!p_close_rel_to(n, Pud, Pref, P0, TOL_P, &e)) {
                    fail_msg("bierman n=%d kappa=%g err %g", n, kappas[k], e);
                }
                if (e > maxerr[k]) {
                    maxerr[k] = e;
                }
            }
        }
    }
    report("bierman vs Joseph (/|P0|)", maxerr, TOL_P);
}

/* nu = z - h x, s = h P h^T + r, x' = x + K nu with K = P h^T / s. */
static void test_bierman_returns_innovation_and_updates_state_with_kalman_gain(void **state)
{
    static double P0[NM * NM], Pref[NM * NM];
    double hd[NM], xd[NM], K[NM], sref, hx = 0.0, nuref, scale = 0.0, err = 0.0;
    sc_real_t h[NM], x[NM], nu, s, z, r = (sc_real_t)0.05;
    sc_ud_t ud;
    ref_rng_t g;
    int n = NM, i;
    (void)state;
    ref_rng_seed(&g, 202);
    random_factor(&g, n, 1e3, &ud, P0);
    ref_rng_normal_vec(&g, n, 1.0, hd);
    to_real(n, hd, h);
    to_double(n, h, hd);
    ref_rng_normal_vec(&g, n, 0.3, xd);
    to_real(n, xd, x);
    to_double(n, x, xd);
    z = (sc_real_t)0.7;
    for (i = 0; i < n; i++) {
        hx += hd[i] * xd[i];
    }
    nuref = (double)z - hx;
    ref_joseph_update(n, P0, hd, (double)r, Pref, K, &sref);
    assert_int_equal(sc_ud_bierman_update(&ud, x, h, z, r, 0, &nu, &s), SC_OK);
    assert_close(nu, nuref, 20 * SC_REAL_EPS * (fabs(hx) + fabs((double)z) + 1.0));
    assert_close(s, sref, 20 * SC_REAL_EPS * sref);
    for (i = 0; i < n; i++) {
        double xe = xd[i] + K[i] * nuref;
        if (fabs(K[i] * nuref) > scale) {
            scale = fabs(K[i] * nuref);
        }
        if (fabs((double)x[i] - xe) > err) {
            err = fabs((double)x[i] - xe);
        }
    }
    printf("    state update: max |x - x_ref| = %.2e (scale max|K nu| = %.2e)\n", err, scale);
    assert_true(err <= 1e3 * SC_REAL_EPS * (scale + 1.0));
}

/* x == NULL: covariance-only analysis, same U, D as with a state. */
static void test_bierman_without_state_updates_covariance_only(void **state)
{
    static double P0[NM * NM];
    sc_real_t h[NM], x[NM] = {0};
    double hd[NM];
    sc_ud_t a, b;
    sc_real_t nu, s;
    ref_rng_t g;
    (void)state;
    ref_rng_seed(&g, 203);
    random_factor(&g, NM, 1e2, &a, P0);
    b = a;
    ref_rng_normal_vec(&g, NM, 1.0, hd);
    to_real(NM, hd, h);
    assert_int_equal(sc_ud_bierman_update(&a, NULL, h, (sc_real_t)0.25, (sc_real_t)0.1, 0, &nu, &s), SC_OK);
    assert_close(nu, 0.25, 0.0);
    assert_int_equal(sc_ud_bierman_update(&b, x, h, (sc_real_t)0.25, (sc_real_t)0.1, 0, NULL, NULL), SC_OK);
    assert_true(same_factor(&a, &b));
}

static void test_gate_rejection_leaves_factors_and_state_unchanged(void **state)
{
    static double P0[NM * NM];
    double hd[NM];
    sc_real_t h[NM], x[NM], x0[NM], nu, s, gate = (sc_real_t)9.0, z_edge;
    sc_ud_t ud, ud0;
    ref_rng_t g;
    int i;
    (void)state;
    ref_rng_seed(&g, 204);
    random_factor(&g, NM, 1e2, &ud, P0);
    ref_rng_normal_vec(&g, NM, 1.0, hd);
    to_real(NM, hd, h);
    for (i = 0; i < NM; i++) {
        x[i] = (sc_real_t)0.0;
    }
    memcpy(x0, x, sizeof x);
    ud0 = ud;
    /* s first (a measurement far outside the gate: rejected) */
    assert_int_equal(sc_ud_bierman_update(&ud, x, h, (sc_real_t)1e6, (sc_real_t)0.1, gate, &nu, &s),
                     SC_E_REJECTED);
    assert_true(same_factor(&ud, &ud0));
    assert_memory_equal(x, x0, sizeof x);
    assert_close(nu, 1e6, 0.0);
    /* just outside 3 sigma: rejected, untouched; just inside: accepted */
    z_edge = sc_sqrt(gate * s);
    assert_int_equal(sc_ud_bierman_update(&ud, x, h, z_edge * (sc_real_t)1.001, (sc_real_t)0.1, gate, &nu, NULL),
                     SC_E_REJECTED);
    assert_true(same_factor(&ud, &ud0));
    assert_memory_equal(x, x0, sizeof x);
    assert_int_equal(sc_ud_bierman_update(&ud, x, h, z_edge * (sc_real_t)0.999, (sc_real_t)0.1, gate, &nu, NULL),
                     SC_OK);
    assert_false(same_factor(&ud, &ud0));
    /* gate 0 disables the gate */
    ud = ud0;
    assert_int_equal(sc_ud_bierman_update(&ud, NULL, h, (sc_real_t)1e6, (sc_real_t)0.1, 0, NULL, NULL), SC_OK);
}

/* ---- time updates ----------------------------------------------------------- */

static sc_ud_dense_ws_t dws;
static sc_ud_struct_ws_t sws;

static void test_thornton_matches_dense_propagation(void **state)
{
    static double P0[NM * NM], Pref[NM * NM], Pud[NM * NM], phid[NM * NM], Gd[NM * SC_UD_RMAX];
    static sc_real_t phi[NM * NM], G[NM * SC_UD_RMAX];
    double qd[SC_UD_RMAX], maxerr[NKAPPA];
    sc_real_t q[SC_UD_RMAX];
    ref_rng_t g;
    int n, k, t, i;
    (void)state;
    ref_rng_seed(&g, 301);
    for (k = 0; k < NKAPPA; k++) {
        maxerr[k] = 0.0;
        for (n = 1; n <= NM; n++) {
            for (t = 0; t < TRIALS; t++) {
                sc_ud_t ud;
                int r = (n + t) % (SC_UD_RMAX + 1); /* 0..RMAX */
                double e;
                random_factor(&g, n, kappas[k], &ud, P0);
                ref_identity(n, phid);
                for (i = 0; i < n * n; i++) {
                    phid[i] += 0.3 * ref_rng_normal(&g) / sqrt((double)n);
                }
                to_real(n * n, phid, phi);
                to_double(n * n, phi, phid);
                ref_rng_normal_vec(&g, n * r, 0.1, Gd);
                to_real(n * r, Gd, G);
                to_double(n * r, G, Gd);
                for (i = 0; i < r; i++) {
                    q[i] = (sc_real_t)ref_rng_range(&g, 0.1, 1.0);
                    qd[i] = (double)q[i];
                }
                ref_cov_propagate(n, r, phid, P0, Gd, qd, Pref);
                assert_int_equal(sc_ud_thornton(&ud, phi, r, r ? G : NULL, r ? q : NULL, &dws), SC_OK);
                ud_to_double(&ud, Pud);
                if (!p_close(n, Pud, Pref, TOL_P, &e)) {
                    fail_msg("thornton n=%d r=%d kappa=%g err %g", n, r, kappas[k], e);
                }
                if (e > maxerr[k]) {
                    maxerr[k] = e;
                }
            }
        }
    }
    report("thornton vs Phi P Phi'+GQG'", maxerr, TOL_P);
}

/* The structured update on random Phi of the calibration's shape (n = 39,
 * m = 3, r = 1..6) equals the dense Thornton update to rounding, and both
 * match the reference. "Equal to rounding": relative P difference below
 * 50 n eps, every D element within 100 n eps relative, U elements within
 * 100 n eps absolute (|U| = O(1) for these problems). */
static void test_structured_equals_dense_thornton_on_calibration_shape(void **state)
{
    static double P0[NM * NM], Pref[NM * NM], Ps[NM * NM], Pdn[NM * NM], phid[NM * NM], ptd[SC_UD_MMAX * NM];
    static sc_real_t phi[NM * NM], pt[SC_UD_MMAX * NM];
    double Gd[NM * SC_UD_RMAX], qd[SC_UD_RMAX], worst_p = 0.0, worst_f = 0.0;
    sc_real_t G[NM * SC_UD_RMAX], Ga[SC_UD_MMAX * SC_UD_RMAX], q[SC_UD_RMAX];
    const int n = NM, m = SC_UD_MMAX;
    const double tol_eq = 100.0 * n * SC_REAL_EPS;
    ref_rng_t g;
    int r, k, i, j;
    (void)state;
    ref_rng_seed(&g, 302);
    for (r = 1; r <= SC_UD_RMAX; r++) {
        for (k = 0; k < NKAPPA; k++) {
            sc_ud_t us, ud;
            double e;
            random_factor(&g, n, kappas[k], &us, P0);
            ud = us;
            random_structured_phi(&g, n, m, ptd, phid);
            to_real(m * n, ptd, pt);
            to_double(m * n, pt, ptd);
            for (i = 0; i < n * n; i++) {
                phi[i] = (sc_real_t)phid[i];
            }
            to_double(n * n, phi, phid);
            memset(Gd, 0, sizeof Gd);
            for (i = 0; i < m; i++) {
                for (j = 0; j < r; j++) {
                    Ga[i * r + j] = (sc_real_t)(0.01 * ref_rng_normal(&g));
                    Gd[i * r + j] = (double)Ga[i * r + j];
                }
            }
            to_real(n * r, Gd, G);
            for (j = 0; j < r; j++) {
                q[j] = (sc_real_t)ref_rng_range(&g, 0.5, 2.0);
                qd[j] = (double)q[j];
            }
            ref_cov_propagate(n, r, phid, P0, Gd, qd, Pref);
            assert_int_equal(sc_ud_time_update_structured(&us, m, pt, r, Ga, q, &sws), SC_OK);
            assert_int_equal(sc_ud_thornton(&ud, phi, r, G, q, &dws), SC_OK);
            ud_to_double(&us, Ps);
            ud_to_double(&ud, Pdn);
            assert_true(p_close(n, Ps, Pref, TOL_P, NULL));
            e = ref_rel_err_fro(n, n, Ps, Pdn);
            if (e > worst_p) {
                worst_p = e;
            }
            assert_true(e <= 50.0 * n * SC_REAL_EPS);
            if (kappas[k] <= 1e4) { /* factor elements: compare where they are well determined */
                for (j = 0; j < n; j++) {
                    double de = fabs((double)us.d[j] / (double)ud.d[j] - 1.0);
                    if (de > worst_f) {
                        worst_f = de;
                    }
                    assert_true(de <= tol_eq);
                }
                for (i = 0; i < SC_UD_NPACKED(n); i++) {
                    double ue = fabs((double)us.u[i] - (double)ud.u[i]);
                    if (ue > worst_f) {
                        worst_f = ue;
                    }
                    assert_true(ue <= tol_eq);
                }
            }
        }
    }
    printf("    structured vs dense Thornton: max rel P diff %.2e (tol %.1e), max factor diff %.2e (tol %.1e)\n",
           worst_p, 50.0 * n * SC_REAL_EPS, worst_f, tol_eq);
}

/* The structured update matches the reference for every n, m <= min(n, MMAX),
 * r = 0..RMAX and kappa (including m == n: no B at all). */
static void test_structured_matches_dense_propagation(void **state)
{
    static double P0[NM * NM], Pref[NM * NM], Pud[NM * NM], phid[NM * NM], ptd[SC_UD_MMAX * NM];
    static sc_real_t pt[SC_UD_MMAX * NM];
    double Gd[NM * SC_UD_RMAX], qd[SC_UD_RMAX], maxerr[NKAPPA];
    sc_real_t Ga[SC_UD_MMAX * SC_UD_RMAX], q[SC_UD_RMAX];
    ref_rng_t g;
    int n, k, i, j;
    (void)state;
    ref_rng_seed(&g, 303);
    for (k = 0; k < NKAPPA; k++) {
        maxerr[k] = 0.0;
        for (n = 1; n <= NM; n++) {
            int m = 1 + n % (n < SC_UD_MMAX ? n : SC_UD_MMAX);
            int r = n % (SC_UD_RMAX + 1);
            sc_ud_t ud;
            double e;
            random_factor(&g, n, kappas[k], &ud, P0);
            random_structured_phi(&g, n, m, ptd, phid);
            to_real(m * n, ptd, pt);
            to_double(m * n, pt, ptd);
            ref_identity(n, phid);
            for (i = 0; i < m * n; i++) {
                phid[i] = ptd[i];
            }
            memset(Gd, 0, sizeof Gd);
            for (i = 0; i < m; i++) {
                for (j = 0; j < r; j++) {
                    Ga[i * r + j] = (sc_real_t)(0.1 * ref_rng_normal(&g));
                    Gd[i * r + j] = (double)Ga[i * r + j];
                }
            }
            for (j = 0; j < r; j++) {
                q[j] = (sc_real_t)ref_rng_range(&g, 0.5, 2.0);
                qd[j] = (double)q[j];
            }
            ref_cov_propagate(n, r, phid, P0, Gd, qd, Pref);
            assert_int_equal(sc_ud_time_update_structured(&ud, m, pt, r, r ? Ga : NULL, r ? q : NULL, &sws), SC_OK);
            ud_to_double(&ud, Pud);
            if (!p_close(n, Pud, Pref, TOL_P, &e)) {
                fail_msg("structured n=%d m=%d r=%d kappa=%g err %g", n, m, r, kappas[k], e);
            }
            if (e > maxerr[k]) {
                maxerr[k] = e;
            }
        }
    }
    report("structured vs reference", maxerr, TOL_P);
}

static void test_structured_leaves_lower_block_untouched(void **state)
{
    static double P0[NM * NM], phid[NM * NM], ptd[SC_UD_MMAX * NM];
    static sc_real_t pt[SC_UD_MMAX * NM];
    sc_real_t Ga[SC_UD_MMAX * 3], q[3] = {1, 2, 3};
    const int n = NM, m = SC_UD_MMAX;
    sc_ud_t ud, ud0;
    ref_rng_t g;
    int i, j;
    (void)state;
    ref_rng_seed(&g, 304);
    random_factor(&g, n, 1e4, &ud, P0);
    ud0 = ud;
    random_structured_phi(&g, n, m, ptd, phid);
    to_real(m * n, ptd, pt);
    for (i = 0; i < m * 3; i++) {
        Ga[i] = (sc_real_t)(0.1 * ref_rng_normal(&g));
    }
    assert_int_equal(sc_ud_time_update_structured(&ud, m, pt, 3, Ga, q, &sws), SC_OK);
    for (j = m; j < n; j++) {
        for (i = m; i < j; i++) {
            assert_true(ud.u[SC_UD_IDX(i, j)] == ud0.u[SC_UD_IDX(i, j)]);
        }
        assert_true(ud.d[j] == ud0.d[j]);
    }
}

/* ---- rank-one updates ---------------------------------------------------- */

static void test_rank1_matches_dense_sum(void **state)
{
    static double P0[NM * NM], Pref[NM * NM], Pud[NM * NM];
    double vd[NM], maxerr[NKAPPA];
    sc_real_t v[NM];
    ref_rng_t g;
    int n, k, t, i, j;
    (void)state;
    ref_rng_seed(&g, 401);
    for (k = 0; k < NKAPPA; k++) {
        maxerr[k] = 0.0;
        for (n = 1; n <= NM; n++) {
            for (t = 0; t < TRIALS; t++) {
                sc_ud_t ud;
                sc_real_t c = (sc_real_t)ref_rng_range(&g, 0.01, 1.0);
                double e;
                random_factor(&g, n, kappas[k], &ud, P0);
                ref_rng_normal_vec(&g, n, 1.0, vd);
                if (t == 1 && n > 2) {
                    vd[n - 1] = 0.0; /* trailing zeros are skipped */
                    vd[n - 2] = 0.0;
                }
                to_real(n, vd, v);
                to_double(n, v, vd);
                for (i = 0; i < n; i++) {
                    for (j = 0; j < n; j++) {
                        Pref[i * n + j] = P0[i * n + j] + (double)c * vd[i] * vd[j];
                    }
                }
                assert_int_equal(sc_ud_rank1_update(&ud, c, v), SC_OK);
                ud_to_double(&ud, Pud);
                if (!p_close(n, Pud, Pref, TOL_P, &e)) {
                    fail_msg("rank1 n=%d kappa=%g err %g", n, kappas[k], e);
                }
                if (e > maxerr[k]) {
                    maxerr[k] = e;
                }
            }
        }
    }
    report("rank1 vs P + c v v'", maxerr, TOL_P);
}

static void test_add_diag_matches_rank1_with_unit_vector(void **state)
{
    static double P0[NM * NM], Pref[NM * NM], Pa[NM * NM], Pr[NM * NM];
    double worst = 0.0;
    sc_real_t e_k[NM];
    ref_rng_t g;
    int n, k;
    (void)state;
    ref_rng_seed(&g, 402);
    for (n = 1; n <= NM; n++) {
        for (k = 0; k < n; k++) {
            sc_ud_t a, b;
            sc_real_t q = (sc_real_t)ref_rng_range(&g, 0.01, 1.0);
            double e;
            random_factor(&g, n, 1e6, &a, P0);
            b = a;
            memset(e_k, 0, sizeof e_k);
            e_k[k] = 1;
            memcpy(Pref, P0, sizeof(double) * (size_t)(n * n));
            Pref[k * n + k] += (double)q;
            assert_int_equal(sc_ud_add_diag(&a, k, q), SC_OK);
            assert_int_equal(sc_ud_rank1_update(&b, q, e_k), SC_OK);
            ud_to_double(&a, Pa);
            ud_to_double(&b, Pr);
            assert_true(p_close(n, Pa, Pref, TOL_P, &e));
            if (e > worst) {
                worst = e;
            }
            assert_true(p_close(n, Pa, Pr, TOL_P, NULL));
        }
    }
    printf("    add_diag vs P + q e_k e_k': max rel P error %.1e (tol %.0e)\n", worst, TOL_P);
}

/* sc_ud_cov_leading against the dense P for k = 1, 2 at every size;
 * k = 3 refused. */
static void test_cov_leading_matches_dense(void **state)
{
    static double P0[NM * NM];
    double worst = 0.0;
    ref_rng_t g;
    int n, k, i, j;
    (void)state;
    ref_rng_seed(&g, 404);
    for (n = 1; n <= NM; n++) {
        sc_ud_t a;
        sc_real_t L[4];
        random_factor(&g, n, 1e6, &a, P0);
        for (k = 1; k <= 2 && k <= n; k++) {
            assert_int_equal(sc_ud_cov_leading(&a, k, L), SC_OK);
            for (i = 0; i < k; i++) {
                for (j = 0; j < k; j++) {
                    const double ref = P0[i * n + j];
                    const double e = fabs((double)L[i * k + j] - ref)
                                     / sqrt(P0[i * n + i] * P0[j * n + j]);
                    if (e > worst) {
                        worst = e;
                    }
                    assert_true(e < TOL_P);
                }
            }
        }
        assert_int_equal(sc_ud_cov_leading(&a, 3, L), SC_E_DIM);
        assert_int_equal(sc_ud_cov_leading(&a, 0, L), SC_E_DIM);
        assert_int_equal(sc_ud_cov_leading(NULL, 1, L), SC_E_ARG);
    }
    printf("    cov_leading vs P(0:k, 0:k): max error %.1e of sqrt(P_ii P_jj) (tol %.0e)\n",
           worst, TOL_P);
}

/* sc_ud_shear: state i := state i + k state m is P := T P T^T with
 * T = I + k e_i e_m^T and x := T x, against the dense product, for every
 * pair i < m; sc_ud_variance against the diagonal of P; bad arguments
 * leave the factor unchanged. */
static void test_shear_and_variance_match_dense(void **state)
{
    static double P0[NM * NM], Pref[NM * NM], Pa[NM * NM];
    double worst = 0.0, worst_v = 0.0;
    sc_real_t x[NM];
    ref_rng_t g;
    const int n = NM;
    int i, m, r, c;
    (void)state;
    ref_rng_seed(&g, 403);
    for (i = 0; i < n; i++) {
        for (m = i + 1; m < n; m++) {
            sc_ud_t a, b;
            const double k = ref_rng_range(&g, -3.0, 3.0);
            double x0[NM], e;
            random_factor(&g, n, 1e6, &a, P0);
            for (r = 0; r < n; r++) {
                x[r] = (sc_real_t)ref_rng_range(&g, -1.0, 1.0);
                x0[r] = (double)x[r];
            }
            /* T P T^T: row i += k row m, then column i += k column m */
            memcpy(Pref, P0, sizeof(double) * (size_t)(n * n));
            for (c = 0; c < n; c++) {
                Pref[i * n + c] += k * P0[m * n + c];
            }
            for (r = 0; r < n; r++) {
                Pref[r * n + i] += k * Pref[r * n + m];
            }
            b = a;
            assert_int_equal(sc_ud_shear(&a, x, i, m, (sc_real_t)k), SC_OK);
            ud_to_double(&a, Pa);
            assert_true(p_close(n, Pa, Pref, TOL_P, &e));
            if (e > worst) {
                worst = e;
            }
            for (r = 0; r < n; r++) {
                const double want = r == i ? x0[i] + (double)(sc_real_t)k * x0[m] : x0[r];
                assert_true(fabs((double)x[r] - want) <= 1e-5 * (1.0 + fabs(want)));
            }
            for (r = 0; r < n; r++) {
                sc_real_t v;
                assert_int_equal(sc_ud_variance(&a, r, &v), SC_OK);
                e = fabs((double)v - Pa[r * n + r]) / Pa[r * n + r];
                if (e > worst_v) {
                    worst_v = e;
                }
                assert_true(e < TOL_P);
            }
            /* refused: i >= m, out of range, NULL, non-finite k */
            a = b;
            assert_int_equal(sc_ud_shear(&a, x, m, i, SC_R(1.0)), SC_E_DIM);
            assert_int_equal(sc_ud_shear(&a, x, i, n, SC_R(1.0)), SC_E_DIM);
            assert_int_equal(sc_ud_shear(&a, NULL, i, m, SC_R(1.0)), SC_E_ARG);
            assert_int_equal(sc_ud_shear(&a, x, i, m, (sc_real_t)NAN), SC_E_NAN);
            assert_memory_equal(&a, &b, sizeof a);
        }
    }
    {
        sc_ud_t a;
        sc_real_t v = SC_R(7.0);
        random_factor(&g, n, 1e6, &a, P0);
        assert_int_equal(sc_ud_variance(&a, n, &v), SC_E_DIM);
        assert_int_equal(sc_ud_variance(&a, -1, &v), SC_E_DIM);
        assert_int_equal(sc_ud_variance(&a, 0, NULL), SC_E_ARG);
        assert_true(v == SC_R(7.0));
    }
    printf("    shear vs T P T': max rel P error %.1e; variance vs diag(P) %.1e (tol %.0e)\n",
           worst, worst_v, TOL_P);
}

/* P(0:k, 0:k) = diag(var), P(0:k, k:n) = 0, the trailing block unchanged
 * bit for bit; errors leave the factor unchanged. */
static void test_reset_leading_gives_fresh_uncorrelated_leading_states(void **state)
{
    static double P0[NM * NM], P1[NM * NM];
    sc_real_t var[NM];
    const int n = NM, ks[3] = {1, 3, NM};
    ref_rng_t g;
    int t, i, j;
    (void)state;
    ref_rng_seed(&g, 450);
    for (i = 0; i < n; i++) {
        var[i] = (sc_real_t)(0.25 + i);
    }
    for (t = 0; t < 3; t++) {
        const int k = ks[t];
        sc_ud_t ud, ud0;
        random_factor(&g, n, 1e4, &ud, P0);
        ud0 = ud;
        assert_int_equal(sc_ud_reset_leading(&ud, k, var), SC_OK);
        ud_to_double(&ud, P1);
        for (i = 0; i < n; i++) {
            for (j = 0; j < n; j++) {
                if (i < k || j < k) {
                    assert_true(P1[i * n + j] == (i == j ? (double)var[i] : 0.0));
                } else {
                    assert_true(P1[i * n + j] == P0[i * n + j]);
                }
            }
        }
        for (j = k; j < n; j++) {
            for (i = k; i < j; i++) {
                assert_true(ud.u[SC_UD_IDX(i, j)] == ud0.u[SC_UD_IDX(i, j)]);
            }
            assert_true(ud.d[j] == ud0.d[j]);
        }
        ud = ud0;
        assert_int_equal(sc_ud_reset_leading(&ud, 0, var), SC_E_DIM);
        assert_int_equal(sc_ud_reset_leading(&ud, n + 1, var), SC_E_DIM);
        assert_int_equal(sc_ud_reset_leading(&ud, k, NULL), SC_E_ARG);
        var[0] = 0;
        assert_int_equal(sc_ud_reset_leading(&ud, k, var), SC_E_ARG);
        var[0] = (sc_real_t)NAN;
        assert_int_equal(sc_ud_reset_leading(&ud, k, var), SC_E_NAN);
        var[0] = (sc_real_t)0.25;
        assert_true(same_factor(&ud, &ud0));
    }
}

/* ---- float32 stress case ------------------------------------------------- */

/*
 * The classic failure of the conventional covariance update (Bierman 1977,
 * ch. II; Grewal & Andrews, ch. 6): a state subspace measured repeatedly
 * with a measurement far more accurate than the prior. Here n = 39 states,
 * prior variances log-uniform in [0.1, 10] (scaled engineering units),
 * three fixed measurement rows on the first six states (random
 * coefficients, like tilt and accelerometer bias/scale seen through
 * gravity), r = 1e-9, each row applied 20 times (60 updates). The exact
 * result has condition number ~3e12 (>= 1e8): variances ~5e-11 along the
 * measured directions, ~1..10 elsewhere.
 *
 * Conventional float32: P := P - K (h P), K = P h^T / s, all in float.
 * U-D: sc_ud_bierman_update in sc_real_t (float in the float build).
 * Reference: Joseph form in double.
 *
 * Asserted: the conventional float P is not positive definite (Cholesky of
 * its symmetric part fails, minimum eigenvalue < 0) while the U-D result
 * has all D > 0, is within STRESS_TOL_P relative P error of the Joseph
 * reference, and its variance along each measured row, h P h^T (~5e-11, the
 * number the conventional filter gets with the wrong sign), is within
 * STRESS_TOL_HPH relative of the exact value.
 *
 * The exact h P h^T: the posterior of a linear-Gaussian problem does not
 * depend on how the measurements are sequenced, so with eps = r / reps and
 * M = H P0 H^T (3 x 3), H P H^T = M - M (M + eps I)^{-1} M
 * = eps (I - eps (M + eps I)^{-1}), which double evaluates without
 * cancellation. The double Joseph reference is NOT accurate enough for
 * this: its h P h^T is off by up to ~1e-4 relative (absolute error ~eps
 * ||P||), which the test prints.
 */
/* diag(eps (I - eps (M + eps I)^{-1})), M = H P0 H^T, P0 = diag(var). */
static void stress_exact_hph(const float H[3][NM], const sc_real_t *var, double eps, double out[3])
{
    double S[9], C[9], det;
    int i, j, k;
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            double m = 0.0;
            for (k = 0; k < NM; k++) {
                m += (double)H[i][k] * (double)var[k] * (double)H[j][k];
            }
            S[3 * i + j] = m + (i == j ? eps : 0.0);
        }
    }
    /* cofactors: S^{-1} = C^T / det, S symmetric */
    C[0] = S[4] * S[8] - S[5] * S[7];
    C[4] = S[0] * S[8] - S[2] * S[6];
    C[8] = S[0] * S[4] - S[1] * S[3];
    det = S[0] * C[0] - S[1] * (S[3] * S[8] - S[5] * S[6]) + S[2] * (S[3] * S[7] - S[4] * S[6]);
    for (i = 0; i < 3; i++) {
        out[i] = eps * (1.0 - eps * C[4 * i] / det);
    }
}

#define STRESS_SUB 6
#define STRESS_REPS 20
#define STRESS_R 1e-9

static void conventional_update_f32(int n, float *P, const float *h, float r)
{
    float Ph[NM], hP[NM], K[NM], s = r;
    int i, j;
    for (i = 0; i < n; i++) {
        float a = 0.0f;
        for (j = 0; j < n; j++) {
            a += P[i * n + j] * h[j];
        }
        Ph[i] = a;
    }
    for (i = 0; i < n; i++) {
        s += h[i] * Ph[i];
    }
    for (i = 0; i < n; i++) {
        K[i] = Ph[i] / s;
    }
    for (j = 0; j < n; j++) {
        float a = 0.0f;
        for (i = 0; i < n; i++) {
            a += h[i] * P[i * n + j];
        }
        hP[j] = a;
    }
    for (i = 0; i < n; i++) {
        for (j = 0; j < n; j++) {
            P[i * n + j] -= K[i] * hP[j];
        }
    }
}

typedef struct {
    double Pref[NM * NM], Pud[NM * NM], Pconv[NM * NM];
    double hph_exact[3];
    float H[3][NM];
    sc_ud_t ud;
} stress_t;

static void run_stress(stress_t *st)
{
    static float Pc[NM * NM];
    sc_real_t var[NM], h[NM];
    double hd[NM];
    const int n = NM;
    ref_rng_t g;
    int i, j, k;
    ref_rng_seed(&g, 1);
    for (i = 0; i < n; i++) {
        var[i] = (sc_real_t)pow(10.0, ref_rng_range(&g, -1.0, 1.0));
    }
    assert_int_equal(sc_ud_init_diag(&st->ud, n, var), SC_OK);
    memset(st->Pref, 0, sizeof st->Pref);
    memset(Pc, 0, sizeof Pc);
    for (i = 0; i < n; i++) {
        st->Pref[i * n + i] = (double)var[i];
        Pc[i * n + i] = (float)var[i];
    }
    memset(st->H, 0, sizeof st->H);
    for (j = 0; j < 3; j++) {
        for (i = 0; i < STRESS_SUB; i++) {
            st->H[j][i] = (float)ref_rng_normal(&g);
        }
    }
    for (k = 0; k < STRESS_REPS; k++) {
        for (j = 0; j < 3; j++) {
            for (i = 0; i < n; i++) {
                hd[i] = (double)st->H[j][i];
                h[i] = (sc_real_t)st->H[j][i];
            }
            ref_joseph_update(n, st->Pref, hd, STRESS_R, st->Pref, NULL, NULL);
            conventional_update_f32(n, Pc, st->H[j], (float)STRESS_R);
            assert_int_equal(sc_ud_bierman_update(&st->ud, NULL, h, 0, (sc_real_t)STRESS_R, 0, NULL, NULL), SC_OK);
        }
    }
    ud_to_double(&st->ud, st->Pud);
    for (i = 0; i < n * n; i++) {
        st->Pconv[i] = (double)Pc[i];
    }
    stress_exact_hph((const float(*)[NM])st->H, var, STRESS_R / STRESS_REPS, st->hph_exact);
}

/* h P h^T of a dense P, accurately (double-double): the plain double sum of
 * terms ~10 cancelling to ~5e-11 would itself be off by ~1e-4 relative. */
static double hph(const double *P, const float *h)
{
    double hd[NM];
    int i;
    for (i = 0; i < NM; i++) {
        hd[i] = (double)h[i];
    }
    return ref_quad_form(NM, P, hd);
}

/* h P h^T from the factors: sum_j d_j f_j^2, f = U^T h with each f_j an
 * accurate dot product (positive terms, no cancellation left). */
static double ud_hph(const sc_ud_t *ud, const float *h)
{
    double col[NM], hd[NM], s = 0.0;
    int i, j;
    for (i = 0; i < NM; i++) {
        hd[i] = (double)h[i];
    }
    for (j = 0; j < NM; j++) {
        double f;
        for (i = 0; i <= j; i++) {
            col[i] = uel(ud, i, j);
        }
        f = ref_dot_accurate(j + 1, col, hd);
        s += (double)ud->d[j] * f * f;
    }
    return s;
}

/* The check applied to a result (its dense P, and its factors if it has
 * them): relative P error against the Joseph reference, and worst relative
 * error of h P h^T over the three measured rows against the exact value. */
static int stress_close(const stress_t *st, const double *P, const sc_ud_t *ud,
                        double *perr, double *hperr)
{
    int j;
    *perr = ref_rel_err_fro(NM, NM, P, st->Pref);
    *hperr = 0.0;
    for (j = 0; j < 3; j++) {
        double a = st->hph_exact[j], b = ud != NULL ? ud_hph(ud, st->H[j]) : hph(P, st->H[j]);
        double e = fabs(b - a) / a;
        if (!(e <= *hperr)) {
            *hperr = e;
        }
    }
    return *perr <= STRESS_TOL_P && *hperr <= STRESS_TOL_HPH;
}

static void test_float32_stress_ud_stays_posdef_where_conventional_fails(void **state)
{
    static stress_t st;
    static double sym[NM * NM], eig[NM];
    double perr, hperr, cond, conv_min, hph_conv[3], ref_hperr = 0.0;
    int j, chol;
    (void)state;
    run_stress(&st);
    ref_sym_eig(NM, st.Pref, eig);
    cond = eig[NM - 1] / eig[0];
    memcpy(sym, st.Pconv, sizeof sym);
    ref_symmetrize(NM, sym);
    chol = ref_cholesky(NM, sym, NULL);
    ref_sym_eig(NM, sym, eig);
    conv_min = eig[0];
    for (j = 0; j < 3; j++) {
        hph_conv[j] = hph(st.Pconv, st.H[j]);
    }
    for (j = 0; j < 3; j++) {
        double e = fabs(hph(st.Pref, st.H[j]) / st.hph_exact[j] - 1.0);
        ref_hperr = e > ref_hperr ? e : ref_hperr;
    }
    printf("    exact h P h' = %.4e %.4e %.4e; double Joseph reference: condition number %.2e, "
           "its h P h' off by up to %.1e relative\n",
           st.hph_exact[0], st.hph_exact[1], st.hph_exact[2], cond, ref_hperr);
    printf("    conventional float32: Cholesky %s (pivot %d), min eigenvalue %.3e, h P h' = %.3e %.3e %.3e\n",
           chol ? "FAILS" : "ok", chol, conv_min, hph_conv[0], hph_conv[1], hph_conv[2]);
    assert_true(cond >= 1e8);
    assert_true(chol != 0);
    assert_true(conv_min < 0.0);
    for (j = 0; j < NM; j++) {
        assert_true(st.ud.d[j] > 0);
    }
    assert_int_equal(ref_cholesky(NM, st.Pud, NULL), 0);
    stress_close(&st, st.Pud, &st.ud, &perr, &hperr);
    ref_sym_eig(NM, st.Pud, eig);
    printf("    U-D %s: all D > 0, min eigenvalue %.3e, rel P error %.2e (tol %.0e), max rel h P h' error %.2e (tol %.0e)\n",
           SC_REAL_NAME, eig[0], perr, STRESS_TOL_P, hperr, STRESS_TOL_HPH);
    assert_true(stress_close(&st, st.Pud, &st.ud, &perr, &hperr));
}

/* ---- the checks can fail ------------------------------------------------- */

/* Each accuracy check above flags a deliberately broken result whose error
 * is small but well above the tolerance. */

static void test_reconstruction_check_catches_nudged_U_element(void **state)
{
    static double P0[NM * NM], Pb[NM * NM];
    sc_ud_t ud;
    ref_rng_t g;
    (void)state;
    ref_rng_seed(&g, 501);
    random_factor(&g, NM, 1e2, &ud, P0);
    assert_true(p_close(NM, P0, P0, TOL_P, NULL));
    ud.u[SC_UD_IDX(3, 20)] += (sc_real_t)(1e3 * TOL_P);
    ud_to_double(&ud, Pb);
    assert_false(p_close(NM, Pb, P0, TOL_P, NULL));
}

static void test_bierman_check_catches_scaled_D(void **state)
{
    static double P0[NM * NM], Pref[NM * NM], Pud[NM * NM];
    double hd[NM], e;
    sc_real_t h[NM];
    sc_ud_t ud;
    ref_rng_t g;
    int i;
    (void)state;
    ref_rng_seed(&g, 502);
    random_factor(&g, NM, 1e2, &ud, P0);
    ref_rng_normal_vec(&g, NM, 1.0, hd);
    to_real(NM, hd, h);
    to_double(NM, h, hd);
    ref_joseph_update(NM, P0, hd, 0.1, Pref, NULL, NULL);
    assert_int_equal(sc_ud_bierman_update(&ud, NULL, h, 0, (sc_real_t)0.1, 0, NULL, NULL), SC_OK);
    ud_to_double(&ud, Pud);
    assert_true(p_close_rel_to(NM, Pud, Pref, P0, TOL_P, &e));
    for (i = 0; i < NM; i++) {
        ud.d[i] *= (sc_real_t)(1.0 + 1e3 * TOL_P);
    }
    ud_to_double(&ud, Pud);
    assert_false(p_close_rel_to(NM, Pud, Pref, P0, TOL_P, &e));
    /* and a no-op "update" (the factor on entry) is far off */
    assert_false(p_close_rel_to(NM, P0, Pref, P0, TOL_P, &e));
}

static void test_thornton_check_catches_scaled_D_element(void **state)
{
    static double P0[NM * NM], Pref[NM * NM], Pud[NM * NM], phid[NM * NM];
    static sc_real_t phi[NM * NM];
    sc_ud_t ud;
    ref_rng_t g;
    int i;
    (void)state;
    ref_rng_seed(&g, 503);
    random_factor(&g, NM, 1e2, &ud, P0);
    ref_identity(NM, phid);
    for (i = 0; i < NM * NM; i++) {
        phid[i] += 0.05 * ref_rng_normal(&g);
    }
    to_real(NM * NM, phid, phi);
    to_double(NM * NM, phi, phid);
    ref_cov_propagate(NM, 0, phid, P0, NULL, NULL, Pref);
    assert_int_equal(sc_ud_thornton(&ud, phi, 0, NULL, NULL, &dws), SC_OK);
    ud_to_double(&ud, Pud);
    assert_true(p_close(NM, Pud, Pref, TOL_P, NULL));
    ud.d[0] *= (sc_real_t)(1.0 + 1e4 * TOL_P);
    ud_to_double(&ud, Pud);
    assert_false(p_close(NM, Pud, Pref, TOL_P, NULL));
}

/* A structured update whose cross block is A Uab only (the B Ub term
 * forgotten) is flagged by the comparison with the dense reference. */
static void test_structured_check_catches_cross_block_without_B_Ub(void **state)
{
    static double P0[NM * NM], Pref[NM * NM], Pud[NM * NM], phid[NM * NM], ptd[SC_UD_MMAX * NM];
    static sc_real_t pt[SC_UD_MMAX * NM];
    const int n = NM, m = SC_UD_MMAX;
    sc_ud_t ud, ud0;
    ref_rng_t g;
    int i, j, k;
    (void)state;
    ref_rng_seed(&g, 504);
    random_factor(&g, n, 1e2, &ud, P0);
    ud0 = ud;
    random_structured_phi(&g, n, m, ptd, phid);
    to_real(m * n, ptd, pt);
    to_double(m * n, pt, ptd);
    for (i = 0; i < m * n; i++) {
        phid[i] = ptd[i];
    }
    ref_cov_propagate(n, 0, phid, P0, NULL, NULL, Pref);
    assert_int_equal(sc_ud_time_update_structured(&ud, m, pt, 0, NULL, NULL, &sws), SC_OK);
    ud_to_double(&ud, Pud);
    assert_true(p_close(n, Pud, Pref, TOL_P, NULL));
    /* broken: Uab' = A Uab */
    for (j = m; j < n; j++) {
        for (i = 0; i < m; i++) {
            double s = 0.0;
            for (k = 0; k < m; k++) {
                s += (double)pt[i * n + k] * (double)ud0.u[SC_UD_IDX(k, j)];
            }
            ud.u[SC_UD_IDX(i, j)] = (sc_real_t)s;
        }
    }
    ud_to_double(&ud, Pud);
    assert_false(p_close(n, Pud, Pref, TOL_P, NULL));
}

static void test_rank1_check_catches_nudged_U_element(void **state)
{
    static double P0[NM * NM], Pref[NM * NM], Pud[NM * NM];
    double vd[NM];
    sc_real_t v[NM];
    sc_ud_t ud;
    ref_rng_t g;
    int i, j;
    (void)state;
    ref_rng_seed(&g, 505);
    random_factor(&g, NM, 1e2, &ud, P0);
    ref_rng_normal_vec(&g, NM, 1.0, vd);
    to_real(NM, vd, v);
    to_double(NM, v, vd);
    for (i = 0; i < NM; i++) {
        for (j = 0; j < NM; j++) {
            Pref[i * NM + j] = P0[i * NM + j] + 0.5 * vd[i] * vd[j];
        }
    }
    assert_int_equal(sc_ud_rank1_update(&ud, (sc_real_t)0.5, v), SC_OK);
    ud_to_double(&ud, Pud);
    assert_true(p_close(NM, Pud, Pref, TOL_P, NULL));
    ud.u[SC_UD_IDX(0, 1)] += (sc_real_t)(1e3 * TOL_P);
    ud_to_double(&ud, Pud);
    assert_false(p_close(NM, Pud, Pref, TOL_P, NULL));
}

/* The stress check flags the conventional float32 result. */
static void test_stress_check_catches_conventional_update(void **state)
{
    static stress_t st;
    double perr, hperr;
    (void)state;
    run_stress(&st);
    assert_false(stress_close(&st, st.Pconv, NULL, &perr, &hperr));
    printf("    conventional float32 against the same check: rel P error %.2e, max rel h P h' error %.2e\n",
           perr, hperr);
}

/* The "unchanged" check (same_factor) sees a one-ulp change of any element. */
static void test_unchanged_check_catches_one_ulp_change(void **state)
{
    static double P0[NM * NM];
    sc_ud_t a, b;
    ref_rng_t g;
    (void)state;
    ref_rng_seed(&g, 506);
    random_factor(&g, NM, 1e2, &a, P0);
    b = a;
    assert_true(same_factor(&a, &b));
    b.u[SC_UD_NPACKED(NM) - 1] = next_up(b.u[SC_UD_NPACKED(NM) - 1]);
    assert_false(same_factor(&a, &b));
    b = a;
    b.d[0] = next_up(b.d[0]);
    assert_false(same_factor(&a, &b));
}

/* For n = 1 the packed U is empty; the one array slot (and the workspace's)
 * is not part of the factor, and garbage there must not matter. */
static void test_unused_storage_of_one_state_is_ignored(void **state)
{
    sc_real_t P[1] = {2}, phi[1] = {3}, q[1] = {1}, G[1] = {1}, pt[SC_UD_MMAX * 2] = {1, 0};
    sc_ud_t ud;
    (void)state;
    memset(&ud, 0, sizeof ud);
    ud.u[0] = (sc_real_t)NAN;
    assert_int_equal(sc_ud_factor(&ud, 1, P), SC_OK);
    ud.u[0] = (sc_real_t)NAN;
    dws.u[0] = (sc_real_t)NAN;
    assert_int_equal(sc_ud_thornton(&ud, phi, 1, G, q, &dws), SC_OK);
    assert_close(ud.d[0], 19.0, 0.0); /* 3 * 2 * 3 + 1 */
    /* m = 1 of n = 2: the 1 x 1 MWGS leaves ws->ua unused */
    sws.ua[0] = (sc_real_t)NAN;
    P[0] = 1;
    assert_int_equal(sc_ud_init_diag(&ud, 1, P), SC_OK);
    {
        sc_real_t var[2] = {1, 1};
        assert_int_equal(sc_ud_init_diag(&ud, 2, var), SC_OK);
    }
    assert_int_equal(sc_ud_time_update_structured(&ud, 1, pt, 1, G, q, &sws), SC_OK);
    assert_close(ud.d[0], 2.0, 0.0);
}

/* ---- error paths ----------------------------------------------------------- */

static void fill_ok(sc_ud_t *ud, int n)
{
    static double P0[NM * NM];
    ref_rng_t g;
    ref_rng_seed(&g, 601);
    random_factor(&g, n, 10.0, ud, P0);
}

static void test_dimension_errors_are_reported(void **state)
{
    static sc_real_t P[NM * NM], big[NM * NM];
    sc_real_t var[NM], h[NM], q[SC_UD_RMAX + 1];
    sc_ud_t ud, ud0;
    int i, bad[3] = {0, -1, NM + 1};
    (void)state;
    for (i = 0; i < NM; i++) {
        var[i] = 1;
        h[i] = 1;
        P[i * NM + i] = 1;
    }
    for (i = 0; i <= SC_UD_RMAX; i++) {
        q[i] = 1;
    }
    for (i = 0; i < 3; i++) {
        fill_ok(&ud, 5);
        ud0 = ud;
        assert_int_equal(sc_ud_init_diag(&ud, bad[i], var), SC_E_DIM);
        assert_int_equal(sc_ud_factor(&ud, bad[i], P), SC_E_DIM);
        assert_true(same_factor(&ud, &ud0));
        ud.n = bad[i];
        assert_int_equal(sc_ud_to_cov(&ud, big), SC_E_DIM);
        assert_int_equal(sc_ud_variances(&ud, var), SC_E_DIM);
        assert_int_equal(sc_ud_bierman_update(&ud, NULL, h, 0, 1, 0, NULL, NULL), SC_E_DIM);
        assert_int_equal(sc_ud_thornton(&ud, big, 0, NULL, NULL, &dws), SC_E_DIM);
        assert_int_equal(sc_ud_time_update_structured(&ud, 1, big, 0, NULL, NULL, &sws), SC_E_DIM);
        assert_int_equal(sc_ud_rank1_update(&ud, 1, h), SC_E_DIM);
        assert_int_equal(sc_ud_add_diag(&ud, 0, 1), SC_E_DIM);
    }
    fill_ok(&ud, 5);
    ud0 = ud;
    assert_int_equal(sc_ud_thornton(&ud, big, -1, big, q, &dws), SC_E_DIM);
    assert_int_equal(sc_ud_thornton(&ud, big, SC_UD_RMAX + 1, big, q, &dws), SC_E_DIM);
    assert_int_equal(sc_ud_time_update_structured(&ud, 0, big, 0, NULL, NULL, &sws), SC_E_DIM);
    assert_int_equal(sc_ud_time_update_structured(&ud, SC_UD_MMAX + 1, big, 0, NULL, NULL, &sws), SC_E_DIM);
    assert_int_equal(sc_ud_time_update_structured(&ud, 1, big, SC_UD_RMAX + 1, big, q, &sws), SC_E_DIM);
    assert_int_equal(sc_ud_time_update_structured(&ud, 1, big, -1, big, q, &sws), SC_E_DIM);
    assert_int_equal(sc_ud_add_diag(&ud, -1, 1), SC_E_DIM);
    assert_int_equal(sc_ud_add_diag(&ud, 5, 1), SC_E_DIM);
    assert_true(same_factor(&ud, &ud0));
    fill_ok(&ud, 2); /* m > n */
    ud0 = ud;
    assert_int_equal(sc_ud_time_update_structured(&ud, 3, big, 0, NULL, NULL, &sws), SC_E_DIM);
    assert_true(same_factor(&ud, &ud0));
}

static void test_null_arguments_are_rejected(void **state)
{
    static sc_real_t P[NM * NM];
    sc_real_t v[NM], q[1] = {1};
    sc_ud_t ud, ud0;
    int i;
    (void)state;
    for (i = 0; i < NM; i++) {
        v[i] = 1;
    }
    fill_ok(&ud, 4);
    ud0 = ud;
    assert_int_equal(sc_ud_init_diag(NULL, 4, v), SC_E_ARG);
    assert_int_equal(sc_ud_init_diag(&ud, 4, NULL), SC_E_ARG);
    assert_int_equal(sc_ud_factor(NULL, 4, P), SC_E_ARG);
    assert_int_equal(sc_ud_factor(&ud, 4, NULL), SC_E_ARG);
    assert_int_equal(sc_ud_to_cov(NULL, P), SC_E_ARG);
    assert_int_equal(sc_ud_to_cov(&ud, NULL), SC_E_ARG);
    assert_int_equal(sc_ud_variances(&ud, NULL), SC_E_ARG);
    assert_int_equal(sc_ud_bierman_update(NULL, NULL, v, 0, 1, 0, NULL, NULL), SC_E_ARG);
    assert_int_equal(sc_ud_bierman_update(&ud, NULL, NULL, 0, 1, 0, NULL, NULL), SC_E_ARG);
    assert_int_equal(sc_ud_thornton(NULL, P, 0, NULL, NULL, &dws), SC_E_ARG);
    assert_int_equal(sc_ud_thornton(&ud, NULL, 0, NULL, NULL, &dws), SC_E_ARG);
    assert_int_equal(sc_ud_thornton(&ud, P, 0, NULL, NULL, NULL), SC_E_ARG);
    assert_int_equal(sc_ud_thornton(&ud, P, 1, NULL, q, &dws), SC_E_ARG);
    assert_int_equal(sc_ud_thornton(&ud, P, 1, P, NULL, &dws), SC_E_ARG);
    assert_int_equal(sc_ud_time_update_structured(NULL, 1, P, 0, NULL, NULL, &sws), SC_E_ARG);
    assert_int_equal(sc_ud_time_update_structured(&ud, 1, NULL, 0, NULL, NULL, &sws), SC_E_ARG);
    assert_int_equal(sc_ud_time_update_structured(&ud, 1, P, 0, NULL, NULL, NULL), SC_E_ARG);
    assert_int_equal(sc_ud_time_update_structured(&ud, 1, P, 1, NULL, q, &sws), SC_E_ARG);
    assert_int_equal(sc_ud_rank1_update(NULL, 1, v), SC_E_ARG);
    assert_int_equal(sc_ud_rank1_update(&ud, 1, NULL), SC_E_ARG);
    assert_int_equal(sc_ud_add_diag(NULL, 0, 1), SC_E_ARG);
    assert_true(same_factor(&ud, &ud0));
}

/* Negative variances, weights, thresholds: SC_E_ARG, factor unchanged. */
static void test_out_of_range_arguments_are_rejected(void **state)
{
    static sc_real_t phi[NM * NM];
    sc_real_t h[NM], q[2] = {1, -1};
    sc_ud_t ud, ud0;
    const int n = 6;
    int i;
    (void)state;
    fill_ok(&ud, n);
    ud0 = ud;
    for (i = 0; i < n; i++) {
        h[i] = 1;
        phi[i * n + i] = 1;
    }
    assert_int_equal(sc_ud_bierman_update(&ud, NULL, h, 0, 0, 0, NULL, NULL), SC_E_ARG);
    assert_int_equal(sc_ud_bierman_update(&ud, NULL, h, 0, -1, 0, NULL, NULL), SC_E_ARG);
    assert_int_equal(sc_ud_bierman_update(&ud, NULL, h, 0, 1, -1, NULL, NULL), SC_E_ARG);
    assert_int_equal(sc_ud_thornton(&ud, phi, 2, phi, q, &dws), SC_E_ARG);
    assert_int_equal(sc_ud_time_update_structured(&ud, 1, phi, 2, phi, q, &sws), SC_E_ARG);
    assert_int_equal(sc_ud_rank1_update(&ud, -1, h), SC_E_ARG);
    assert_int_equal(sc_ud_add_diag(&ud, 2, -1), SC_E_ARG);
    assert_true(same_factor(&ud, &ud0));
}

static void test_nan_inputs_are_rejected_and_leave_factors_unchanged(void **state)
{
    static double P0[NM * NM];
    static sc_real_t P[NM * NM], phi[NM * NM], pt[SC_UD_MMAX * NM];
    const sc_real_t bad[2] = {(sc_real_t)NAN, (sc_real_t)INFINITY};
    sc_real_t h[NM], x[NM], x0[NM], v[NM], G[NM * 2], q[2] = {1, 1}, nu = 42, s = 42;
    const int n = 8;
    sc_ud_t ud, ud0;
    ref_rng_t g;
    int b, i;
    (void)state;
    ref_rng_seed(&g, 602);
    for (b = 0; b < 2; b++) {
        const sc_real_t B = bad[b];
        random_factor(&g, n, 1e2, &ud, P0);
        ud0 = ud;
        for (i = 0; i < n * n; i++) {
            P[i] = (sc_real_t)P0[i];
            phi[i] = (sc_real_t)((i % (n + 1)) == 0);
        }
        for (i = 0; i < NM; i++) { /* whole arrays: they are compared whole */
            h[i] = (sc_real_t)0.5;
            x[i] = (sc_real_t)0.1;
            v[i] = 1;
        }
        for (i = 0; i < 2 * n; i++) {
            G[i] = (sc_real_t)0.1;
        }
        for (i = 0; i < SC_UD_MMAX * n; i++) {
            pt[i] = phi[i];
        }
        memcpy(x0, x, sizeof x);

        P[1 * n + 5] = B;
        assert_int_equal(sc_ud_factor(&ud, n, P), SC_E_NAN);
        assert_true(same_factor(&ud, &ud0));
        P[1 * n + 5] = (sc_real_t)P0[1 * n + 5];
        v[3] = B;
        assert_int_equal(sc_ud_init_diag(&ud, n, v), SC_E_NAN);
        assert_int_equal(sc_ud_rank1_update(&ud, 1, v), SC_E_NAN);
        v[3] = 1;
        assert_int_equal(sc_ud_rank1_update(&ud, B, v), SC_E_NAN);
        assert_int_equal(sc_ud_add_diag(&ud, 3, B), SC_E_NAN);
        assert_true(same_factor(&ud, &ud0));

        h[2] = B;
        assert_int_equal(sc_ud_bierman_update(&ud, x, h, 0, 1, 0, &nu, &s), SC_E_NAN);
        h[2] = (sc_real_t)0.5;
        x[7] = B;
        assert_int_equal(sc_ud_bierman_update(&ud, x, h, 0, 1, 0, &nu, &s), SC_E_NAN);
        x[7] = (sc_real_t)0.1;
        assert_int_equal(sc_ud_bierman_update(&ud, x, h, B, 1, 0, &nu, &s), SC_E_NAN);
        assert_int_equal(sc_ud_bierman_update(&ud, x, h, 0, B, 0, &nu, &s), SC_E_NAN);
        assert_int_equal(sc_ud_bierman_update(&ud, x, h, 0, 1, B, &nu, &s), SC_E_NAN);
        assert_true(same_factor(&ud, &ud0));
        assert_memory_equal(x, x0, sizeof x);
        assert_true(nu == 42 && s == 42); /* outputs untouched on error */

        phi[2 * n + 6] = B;
        assert_int_equal(sc_ud_thornton(&ud, phi, 2, G, q, &dws), SC_E_NAN);
        phi[2 * n + 6] = 0;
        G[5] = B;
        assert_int_equal(sc_ud_thornton(&ud, phi, 2, G, q, &dws), SC_E_NAN);
        assert_int_equal(sc_ud_time_update_structured(&ud, 3, pt, 2, G, q, &sws), SC_E_NAN);
        G[5] = (sc_real_t)0.1;
        q[1] = B;
        assert_int_equal(sc_ud_thornton(&ud, phi, 2, G, q, &dws), SC_E_NAN);
        assert_int_equal(sc_ud_time_update_structured(&ud, 3, pt, 2, G, q, &sws), SC_E_NAN);
        q[1] = 1;
        pt[1 * n + 7] = B; /* in B */
        assert_int_equal(sc_ud_time_update_structured(&ud, 3, pt, 2, G, q, &sws), SC_E_NAN);
        pt[1 * n + 7] = 0;
        pt[2 * n + 0] = B; /* in A */
        assert_int_equal(sc_ud_time_update_structured(&ud, 3, pt, 2, G, q, &sws), SC_E_NAN);
        pt[2 * n + 0] = 0;
        assert_true(same_factor(&ud, &ud0));

        /* a corrupted factor: non-finite U element */
        ud.u[SC_UD_IDX(2, 6)] = B;
        ud0 = ud;
        assert_int_equal(sc_ud_bierman_update(&ud, x, h, 0, 1, 0, NULL, NULL), SC_E_NAN);
        assert_int_equal(sc_ud_thornton(&ud, phi, 2, G, q, &dws), SC_E_NAN);
        assert_int_equal(sc_ud_time_update_structured(&ud, 3, pt, 2, G, q, &sws), SC_E_NAN);
        assert_true(same_factor(&ud, &ud0));
        /* the rank-one update meets it mid-way: documented to invalidate */
        assert_int_equal(sc_ud_rank1_update(&ud, 1, v), SC_E_NAN);
        assert_int_equal(ud.n, 0);
        assert_int_equal(sc_ud_bierman_update(&ud, x, h, 0, 1, 0, NULL, NULL), SC_E_DIM);
    }
}

static void test_non_positive_D_is_reported(void **state)
{
    static double P0[NM * NM];
    static sc_real_t P[NM * NM], phi[NM * NM], pt[SC_UD_MMAX * NM];
    sc_real_t var[NM], h[NM], x[NM];
    const int n = 6;
    sc_ud_t ud, ud0;
    ref_rng_t g;
    int i;
    (void)state;
    ref_rng_seed(&g, 603);
    for (i = 0; i < n; i++) {
        var[i] = 1;
    }
    var[4] = 0;
    assert_int_equal(sc_ud_init_diag(&ud, n, var), SC_E_NOT_POSDEF);
    var[4] = -1;
    assert_int_equal(sc_ud_init_diag(&ud, n, var), SC_E_NOT_POSDEF);

    /* indefinite P: factor fails and leaves the factor invalid */
    random_factor(&g, n, 10.0, &ud, P0);
    for (i = 0; i < n * n; i++) {
        P[i] = (sc_real_t)P0[i];
    }
    P[0] = -P[0];
    assert_int_equal(sc_ud_factor(&ud, n, P), SC_E_NOT_POSDEF);
    assert_int_equal(ud.n, 0);
    assert_int_equal(sc_ud_add_diag(&ud, 0, 1), SC_E_DIM);

    /* singular new P: time updates fail, factor unchanged */
    random_factor(&g, n, 10.0, &ud, P0);
    ud0 = ud;
    memset(phi, 0, sizeof phi);
    for (i = 1; i < n; i++) {
        phi[i * n + i] = 1; /* row 0 of Phi is zero, no noise */
    }
    assert_int_equal(sc_ud_thornton(&ud, phi, 0, NULL, NULL, &dws), SC_E_NOT_POSDEF);
    memset(pt, 0, sizeof pt);
    pt[1 * n + 1] = 1;
    pt[2 * n + 2] = 1;
    assert_int_equal(sc_ud_time_update_structured(&ud, 3, pt, 0, NULL, NULL, &sws), SC_E_NOT_POSDEF);
    assert_true(same_factor(&ud, &ud0));

    /* Bierman: an updated D element underflowing to 0 */
    for (i = 0; i < n; i++) {
        var[i] = 1;
        h[i] = 0;
        x[i] = 0;
    }
#if SC_REAL_DOUBLE
    var[0] = (sc_real_t)1e-200;
    h[0] = (sc_real_t)1e150;
    assert_int_equal(sc_ud_init_diag(&ud, n, var), SC_OK);
    ud0 = ud;
    assert_int_equal(sc_ud_bierman_update(&ud, x, h, 0, (sc_real_t)1e-200, 0, NULL, NULL), SC_E_NOT_POSDEF);
#else
    var[0] = (sc_real_t)1e-20;
    h[0] = (sc_real_t)1e15;
    assert_int_equal(sc_ud_init_diag(&ud, n, var), SC_OK);
    ud0 = ud;
    assert_int_equal(sc_ud_bierman_update(&ud, x, h, 0, (sc_real_t)1e-20, 0, NULL, NULL), SC_E_NOT_POSDEF);
#endif
    assert_true(same_factor(&ud, &ud0));

    /* a corrupted factor with D <= 0 is refused, unchanged */
    random_factor(&g, n, 10.0, &ud, P0);
    ud.d[3] = 0;
    ud0 = ud;
    for (i = 0; i < n; i++) {
        h[i] = 1;
    }
    assert_int_equal(sc_ud_bierman_update(&ud, x, h, 0, 1, 0, NULL, NULL), SC_E_NOT_POSDEF);
    assert_int_equal(sc_ud_rank1_update(&ud, 1, h), SC_E_NOT_POSDEF);
    assert_int_equal(sc_ud_add_diag(&ud, 5, 1), SC_E_NOT_POSDEF);
    assert_true(same_factor(&ud, &ud0));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reference_helpers_behave_as_documented),
        cmocka_unit_test(test_factor_reconstructs_P),
        cmocka_unit_test(test_factor_reads_only_upper_triangle),
        cmocka_unit_test(test_to_cov_and_variances_match_factors),
        cmocka_unit_test(test_init_diag_gives_identity_U),
        cmocka_unit_test(test_bierman_matches_joseph_update),
        cmocka_unit_test(test_bierman_returns_innovation_and_updates_state_with_kalman_gain),
        cmocka_unit_test(test_bierman_without_state_updates_covariance_only),
        cmocka_unit_test(test_gate_rejection_leaves_factors_and_state_unchanged),
        cmocka_unit_test(test_thornton_matches_dense_propagation),
        cmocka_unit_test(test_structured_equals_dense_thornton_on_calibration_shape),
        cmocka_unit_test(test_structured_matches_dense_propagation),
        cmocka_unit_test(test_structured_leaves_lower_block_untouched),
        cmocka_unit_test(test_rank1_matches_dense_sum),
        cmocka_unit_test(test_add_diag_matches_rank1_with_unit_vector),
        cmocka_unit_test(test_shear_and_variance_match_dense),
        cmocka_unit_test(test_cov_leading_matches_dense),
        cmocka_unit_test(test_reset_leading_gives_fresh_uncorrelated_leading_states),
        cmocka_unit_test(test_transform_leading_matches_dense_product),
        cmocka_unit_test(test_float32_stress_ud_stays_posdef_where_conventional_fails),
        cmocka_unit_test(test_reconstruction_check_catches_nudged_U_element),
        cmocka_unit_test(test_bierman_check_catches_scaled_D),
        cmocka_unit_test(test_thornton_check_catches_scaled_D_element),
        cmocka_unit_test(test_structured_check_catches_cross_block_without_B_Ub),
        cmocka_unit_test(test_rank1_check_catches_nudged_U_element),
        cmocka_unit_test(test_stress_check_catches_conventional_update),
        cmocka_unit_test(test_unchanged_check_catches_one_ulp_change),
        cmocka_unit_test(test_unused_storage_of_one_state_is_ignored),
        cmocka_unit_test(test_dimension_errors_are_reported),
        cmocka_unit_test(test_null_arguments_are_rejected),
        cmocka_unit_test(test_out_of_range_arguments_are_rejected),
        cmocka_unit_test(test_nan_inputs_are_rejected_and_leave_factors_unchanged),
        cmocka_unit_test(test_non_positive_D_is_reported),
    };
    setvbuf(stdout, NULL, _IONBF, 0);
    return cmocka_run_group_tests_name("ud", tests, NULL, NULL);
}

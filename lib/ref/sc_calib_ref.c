/*
 * sc_calib_ref.c - a calibration's posterior as if its prior had been
 * another: what a repeated pass over the same recording needs (host_sim
 * --passes). Built into the host library and the test images, never into
 * the firmware's libselfcal.a.
 *
 * A pass started from cfg.p0 = m, cfg.sigma0 = s (a previous pass's
 * estimate and a few of its sigmas, so that every linearisation, and every
 * second-order term the filter must bound, is taken close to the truth) has
 * the prior N(m, S), S = diag(s^2), where the user's is N(p0, S0). In the
 * linear-Gaussian model the data's information is the posterior's less the
 * prior's, J = P^-1 - S^-1, so the posterior under the user's prior is
 *   P' = (J + S0^-1)^-1 = (I + P D)^-1 P,   D = S0^-1 - S^-1,
 *   x' = x + (I + P D)^-1 P (S0^-1 (p0 - x) - S^-1 (m - x)):
 * the data count once, the prior is the user's (docs/MODEL-NOTES.md "Large
 * initial errors"). With s = sigma0 (D = 0) it is the recentring
 * x' = x + P S^-1 (p0 - m), P' = P. The frame states (attitude, Earth
 * rate) keep their prior and are not swapped.
 */
#include <string.h>
#include "sc_instance.h"
#include "sc_attr.h"
#include "sc_math.h"

#define N SC_N_STATES

/* the prior sc_init gave state k: a held group's variance is scaled down */
static sc_real_t prior_var(const sc_instance_t *c, const sc_real_t *sigma0, int k)
{
    const sc_real_t s = sc_estimated(c, k) ? sigma0[k] : sigma0[k] * SC_FIXED_SIGMA_SCALE;
    return s * s;
}

/* A X = B in place for the n x n A and the n x m B (row-major), partial
 * pivoting; 0 if A is singular. */
static int solve(sc_real_t *A, sc_real_t *B, int n, int m)
{
    int i, j, k;
    for (k = 0; k < n; k++) {
        int piv = k;
        for (i = k + 1; i < n; i++) {
            piv = sc_fabs(A[i * n + k]) > sc_fabs(A[piv * n + k]) ? i : piv;
        }
        if (!(sc_fabs(A[piv * n + k]) > SC_R(0.0))) {
            return 0;
        }
        if (piv != k) {
            for (j = 0; j < n; j++) {
                const sc_real_t t = A[k * n + j];
                A[k * n + j] = A[piv * n + j];
                A[piv * n + j] = t;
            }
            for (j = 0; j < m; j++) {
                const sc_real_t t = B[k * m + j];
                B[k * m + j] = B[piv * m + j];
                B[piv * m + j] = t;
            }
        }
        for (i = k + 1; i < n; i++) {
            const sc_real_t f = A[i * n + k] / A[k * n + k];
            for (j = k; j < n; j++) {
                A[i * n + j] -= f * A[k * n + j];
            }
            for (j = 0; j < m; j++) {
                B[i * m + j] -= f * B[k * m + j];
            }
        }
    }
    for (k = n - 1; k >= 0; k--) {
        for (j = 0; j < m; j++) {
            sc_real_t s = B[k * m + j];
            for (i = k + 1; i < n; i++) {
                s -= A[k * n + i] * B[i * m + j];
            }
            B[k * m + j] = s / A[k * n + k];
        }
    }
    return 1;
}

SC_COLD sc_status_t sc_recentre_prior(sc_calib_t *cal, const sc_real_t p0[SC_N_STATES],
                                      const sc_real_t sigma0[SC_N_STATES])
{
    /* host only: not reentrant */
    static sc_real_t P[N * N];
    static sc_real_t M[N * N], B[N * (N + 1)];
    sc_instance_t *c;
    sc_real_t w[N], d[N], xn[N];
    sc_status_t st;
    int i, k, swap = 0;
    if (cal == NULL || p0 == NULL || sigma0 == NULL) {
        return SC_E_ARG;
    }
    c = sc_inspect_mut(cal);
    st = sc_ud_to_cov(&c->ud, P);
    if (st != SC_OK) {
        return st;
    }
    for (k = 0; k < N; k++) {
        const sc_real_t vm = prior_var(c, c->cfg.sigma0, k), vu = prior_var(c, sigma0, k);
        const sc_real_t est = c->p[k] + c->x[k];
        if (!sc_isfinite(p0[k]) || !sc_isfinite(sigma0[k]) || !(vu > SC_R(0.0))) {
            return SC_E_NAN;
        }
        if (k < SC_N_NAV) {
            w[k] = SC_R(0.0);
            d[k] = SC_R(0.0);
        } else {
            w[k] = (p0[k] - est) / vu - (c->cfg.p0[k] - est) / vm;
            d[k] = SC_R(1.0) / vu - SC_R(1.0) / vm;
        }
        swap = swap || d[k] != SC_R(0.0);
    }
    /* M = I + P D; B = [P w | P] */
    for (i = 0; i < N; i++) {
        sc_real_t a = SC_R(0.0);
        for (k = 0; k < N; k++) {
            const sc_real_t pik = P[i * N + k];
            M[i * N + k] = (i == k ? SC_R(1.0) : SC_R(0.0)) + pik * d[k];
            a += pik * w[k];
            B[i * (N + 1) + 1 + k] = pik;
        }
        B[i * (N + 1)] = a;
    }
    if (!solve(M, B, N, N + 1)) {
        return SC_E_NAN;
    }
    for (i = 0; i < N; i++) {
        xn[i] = c->x[i] + B[i * (N + 1)];
        if (!sc_isfinite(xn[i])) {
            return SC_E_NAN;
        }
        for (k = 0; k < N; k++) {
            /* symmetric: the mean of the two triangles */
            const sc_real_t v = SC_R(0.5) * (B[i * (N + 1) + 1 + k] + B[k * (N + 1) + 1 + i]);
            if (!sc_isfinite(v)) {
                return SC_E_NAN;
            }
            P[i * N + k] = v;
        }
    }
    if (swap) {
        st = sc_ud_factor(&c->ud, N, P);
        if (st != SC_OK) {
            return st;
        }
    }
    (void)memcpy(c->x, xn, sizeof c->x);
    /* memmove: the caller may pass the instance's own arrays */
    (void)memmove(c->cfg.p0, p0, sizeof c->cfg.p0);
    (void)memmove(c->cfg.sigma0, sigma0, sizeof c->cfg.sigma0);
    return SC_OK;
}

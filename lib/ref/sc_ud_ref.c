/*
 * sc_ud_ref.c - the dense U-D reference operations: factorisation of a
 * full P, reconstruction of P, the dense Thornton time update and the
 * general rank-one update. They
 * are what the tests, covan and the benches check the production kernels
 * against (sc_ud.h gives their contracts); no filter path calls them, so
 * they are built into the host library and the target test images, never
 * into the firmware's libselfcal.a.
 */
#include "sc_ud_priv.h"
#include "sc_attr.h"

/*
 * Outer-product (right-looking) factorisation from the last column: with
 * the upper triangle of P copied into (u, d), for j = n-1 down to 1:
 * d_j = P_jj, U_kj = P_kj / d_j, and P := P - d_j u_j u_j^T on the leading
 * j x j block, where u_j is column j of U. Backward stable like Cholesky:
 * U D U^T equals P to about n eps |P| whatever the condition number, as long
 * as no pivot goes <= 0.
 */
SC_COLD sc_status_t sc_ud_factor(sc_ud_t *ud, int n, const sc_real_t *P)
{
    int i, j, k;
    if (ud == NULL || P == NULL) {
        return SC_E_ARG;
    }
    if (!n_ok(n)) {
        return SC_E_DIM;
    }
    for (i = 0; i < n; i++) {
        for (j = i; j < n; j++) {
            if (!sc_isfinite(P[i * n + j])) {
                return SC_E_NAN;
            }
        }
    }
    for (j = 0; j < n; j++) {
        sc_real_t *colj = COL(ud->u, j);
        for (i = 0; i < j; i++) {
            colj[i] = P[i * n + j];
        }
        ud->d[j] = P[j * n + j];
    }
    ud->n = n;
    for (j = n - 1; j >= 0; j--) {
        sc_real_t *colj = COL(ud->u, j);
        sc_real_t dj = ud->d[j], inv;
        if (!sc_isfinite(dj)) {
            ud->n = 0;
            return SC_E_NAN;
        }
        if (!(dj > SC_R(0.0))) {
            ud->n = 0;
            return SC_E_NOT_POSDEF;
        }
        inv = SC_R(1.0) / dj;
        for (k = 0; k < j; k++) {
            sc_real_t *colk = COL(ud->u, k);
            sc_real_t beta = colj[k]; /* the reduced P_kj */
            sc_real_t ukj = beta * inv;
            colj[k] = ukj;
            for (i = 0; i < k; i++) {
                colk[i] -= beta * colj[i]; /* colj[i], i < k, is already U_ij */
            }
            ud->d[k] -= beta * ukj;
        }
    }
    for (j = 0; j < SC_UD_NPACKED(n); j++) {
        if (!sc_isfinite(ud->u[j])) {
            ud->n = 0;
            return SC_E_NAN;
        }
    }
    return SC_OK;
}

SC_COLD sc_status_t sc_ud_to_cov(const sc_ud_t *ud, sc_real_t *P)
{
    sc_status_t st = check_factor(ud);
    int n, i, j, k;
    if (st != SC_OK) {
        return st;
    }
    if (P == NULL) {
        return SC_E_ARG;
    }
    n = ud->n;
    for (i = 0; i < n * n; i++) {
        P[i] = SC_R(0.0);
    }
    /* P = sum_j d_j u_j u_j^T, u_j = column j of U (u_jj = 1): upper part. */
    for (j = 0; j < n; j++) {
        const sc_real_t *col = COL(ud->u, j);
        sc_real_t dj = ud->d[j];
        for (i = 0; i < j; i++) {
            sc_real_t a = dj * col[i];
            for (k = i; k < j; k++) {
                P[i * n + k] += a * col[k];
            }
            P[i * n + j] += a;
        }
        P[j * n + j] += dj;
    }
    for (i = 0; i < n; i++) {
        for (k = i; k < n; k++) {
            if (!sc_isfinite(P[i * n + k])) {
                return SC_E_NAN;
            }
            P[k * n + i] = P[i * n + k];
        }
    }
    return SC_OK;
}

/* ---- dense Thornton time update ----------------------------------------- */

SC_COLD sc_status_t sc_ud_thornton(sc_ud_t *ud, const sc_real_t *phi, int r,
                           const sc_real_t *G, const sc_real_t *q,
                           sc_ud_dense_ws_t *ws)
{
    sc_status_t st = check_factor(ud);
    int n, nc, i, j, k;
    if (st != SC_OK) {
        return st;
    }
    if (phi == NULL || ws == NULL) {
        return SC_E_ARG;
    }
    if (r < 0 || r > SC_UD_RMAX) {
        return SC_E_DIM;
    }
    if (r > 0 && (G == NULL || q == NULL)) {
        return SC_E_ARG;
    }
    st = check_q(r, q);
    if (st != SC_OK) {
        return st;
    }
    n = ud->n;
    nc = n + r;
    /* W = [Phi U | G]: (Phi U)(i, j) = Phi(i, j) + sum_{k<j} Phi(i, k) U(k, j). */
    for (i = 0; i < n; i++) {
        const sc_real_t *prow = phi + i * n;
        sc_real_t *wi = ws->w + i * nc;
        for (j = 0; j < n; j++) {
            wi[j] = prow[j] + dot(prow, COL(ud->u, j), j);
        }
        for (k = 0; k < r; k++) {
            wi[n + k] = G[i * r + k];
        }
    }
    for (j = 0; j < n; j++) {
        ws->dw[j] = ud->d[j];
    }
    for (k = 0; k < r; k++) {
        ws->dw[n + k] = q[k];
    }
    /* Non-finite phi, G or U reach some row of W, and every row is a pivot
     * of the MWGS, whose d_j check catches them. */
    st = sc_ud_mwgs(ws->w, n, nc, ws->dw, ws->v, ws->u, ws->d);
    if (st != SC_OK) {
        return st;
    }
    for (k = 0; k < SC_UD_NPACKED(n); k++) {
        ud->u[k] = ws->u[k];
    }
    for (j = 0; j < n; j++) {
        ud->d[j] = ws->d[j];
    }
    return SC_OK;
}


sc_status_t sc_ud_rank1_update(sc_ud_t *ud, sc_real_t c, const sc_real_t *v)
{
    sc_real_t w[SC_UD_NMAX];
    sc_status_t st = check_factor(ud);
    int j, jtop = -1;
    if (st != SC_OK) {
        return st;
    }
    if (v == NULL) {
        return SC_E_ARG;
    }
    if (!sc_isfinite(c)) {
        return SC_E_NAN;
    }
    if (c < SC_R(0.0)) {
        return SC_E_ARG;
    }
    for (j = 0; j < ud->n; j++) {
        if (!sc_isfinite(v[j])) {
            return SC_E_NAN;
        }
        w[j] = v[j];
        if (v[j] != SC_R(0.0)) {
            jtop = j;
        }
    }
    st = check_d(ud);
    if (st != SC_OK || c == SC_R(0.0)) {
        return st;
    }
    return sc_ud_agee_turner(ud, c, w, jtop);
}

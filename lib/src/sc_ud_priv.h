/* sc_ud_priv.h - private to the U-D code (lib/src/sc_ud.c and the dense
 * reference operations of lib/ref/sc_ud_ref.c): argument checks, the dot
 * product, the packed column of U and the modified weighted Gram-Schmidt
 * factorisation both time updates end in. */
#ifndef SC_UD_PRIV_H
#define SC_UD_PRIV_H

#include "sc_ud.h"
#include "sc_math.h"

#define COL(u, j) ((u) + SC_UD_IDX(0, (j)))

static inline int n_ok(int n)
{
    return n >= 1 && n <= SC_UD_NMAX;
}

static inline sc_status_t check_factor(const sc_ud_t *ud)
{
    if (ud == NULL) {
        return SC_E_ARG;
    }
    return n_ok(ud->n) ? SC_OK : SC_E_DIM;
}

/* SC_OK if every D element is finite and > 0. */
static inline sc_status_t check_d(const sc_ud_t *ud)
{
    int j;
    for (j = 0; j < ud->n; j++) {
        if (!sc_isfinite(ud->d[j])) {
            return SC_E_NAN;
        }
        if (!(ud->d[j] > SC_R(0.0))) {
            return SC_E_NOT_POSDEF;
        }
    }
    return SC_OK;
}

/* SC_OK if the r noise variances are finite and >= 0 (r == 0: q unused). */
static inline sc_status_t check_q(int r, const sc_real_t *q)
{
    int k;
    for (k = 0; k < r; k++) {
        if (!sc_isfinite(q[k])) {
            return SC_E_NAN;
        }
        if (q[k] < SC_R(0.0)) {
            return SC_E_ARG;
        }
    }
    return SC_OK;
}

static inline sc_real_t dot(const sc_real_t *a, const sc_real_t *b, int len)
{
    sc_real_t s = SC_R(0.0);
    int k;
    for (k = 0; k < len; k++) {
        s += a[k] * b[k];
    }
    return s;
}

/* The U-D factors of W diag(dw) W^T (rows x cols, row-major; W is
 * destroyed, v is scratch of length cols; u packed and d are outputs).
 * SC_E_NAN, SC_E_NOT_POSDEF for a non-finite or non-positive pivot. */
sc_status_t sc_ud_mwgs(sc_real_t *w, int rows, int cols, const sc_real_t *dw,
                       sc_real_t *v, sc_real_t *u, sc_real_t *d);

/* P += c v v^T on the factors, for v zero beyond jtop (Agee-Turner; v is
 * scratch). Errors as sc_ud_rank1_update's. */
sc_status_t sc_ud_agee_turner(sc_ud_t *ud, sc_real_t c, sc_real_t *v, int jtop);

#endif /* SC_UD_PRIV_H */

/*
 * sc_ud.c - U-D factor operations (P = U D U^T). The only code that reads or
 * writes U and D. See sc_ud.h for the storage layout and the contracts.
 *
 * References: G. J. Bierman, "Factorization Methods for Discrete Sequential
 * Estimation", 1977 (scalar update, Agee-Turner); C. L. Thornton and
 * G. J. Bierman, "Gram-Schmidt algorithms for covariance propagation", 1975
 * (MWGS time update); Grewal & Andrews, "Kalman Filtering", ch. 6.
 *
 * Error policy: validate first, then compute. The measurement update and the
 * rank-one updates work in place (the point of the U-D form is O(n^2) work
 * without an n^2 copy), so everything they can fail on is checked before
 * the first store: inputs, the existing D, every new D element and the
 * innovation. What can still fail afterwards is overflow of a U element or
 * of x, which with finite factors needs P entries near the real type's
 * range; that is detected (through the gain vector in Bierman's update, a
 * per-column sum in Agee-Turner's) and the factor is marked invalid
 * (n = 0). The time updates compute into the workspace and commit at the
 * end.
 *
 * Cost: the inner loops of the production kernels (Bierman, structured
 * time update) are register-blocked -- two columns of U per sweep, three
 * rows of Phi per sweep. They carry no unroll hint: on the Cortex-M4 it
 * cost instructions (no cache, a cheap branch), and flash. The dense reference
 * operations (factorisation of P, reconstruction, dense Thornton) are in
 * lib/ref/sc_ud_ref.c: verification code, not linked into a firmware.
 */
#include "sc_ud_priv.h"
#include "sc_attr.h"


/* ---- initialisation, factorisation, reconstruction ---------------------- */

SC_COLD sc_status_t sc_ud_init_diag(sc_ud_t *ud, int n, const sc_real_t *var)
{
    int j;
    if (ud == NULL || var == NULL) {
        return SC_E_ARG;
    }
    if (!n_ok(n)) {
        return SC_E_DIM;
    }
    for (j = 0; j < n; j++) {
        if (!sc_isfinite(var[j])) {
            return SC_E_NAN;
        }
        if (!(var[j] > SC_R(0.0))) {
            return SC_E_NOT_POSDEF;
        }
    }
    for (j = 0; j < SC_UD_NPACKED(n); j++) {
        ud->u[j] = SC_R(0.0);
    }
    for (j = 0; j < n; j++) {
        ud->d[j] = var[j];
    }
    ud->n = n;
    return SC_OK;
}

SC_COLD sc_status_t sc_ud_variances(const sc_ud_t *ud, sc_real_t *var)
{
    sc_status_t st = check_factor(ud);
    int i, j;
    if (st != SC_OK) {
        return st;
    }
    if (var == NULL) {
        return SC_E_ARG;
    }
    for (i = 0; i < ud->n; i++) {
        var[i] = ud->d[i];
    }
    for (j = 1; j < ud->n; j++) {
        const sc_real_t *col = COL(ud->u, j);
        sc_real_t dj = ud->d[j];
        for (i = 0; i < j; i++) {
            var[i] += dj * col[i] * col[i];
        }
    }
    for (i = 0; i < ud->n; i++) {
        if (!sc_isfinite(var[i])) {
            return SC_E_NAN;
        }
    }
    return SC_OK;
}

SC_COLD sc_status_t sc_ud_variance(const sc_ud_t *ud, int k, sc_real_t *var)
{
    sc_status_t st = check_factor(ud);
    sc_real_t v;
    int j;
    if (st != SC_OK) {
        return st;
    }
    if (var == NULL) {
        return SC_E_ARG;
    }
    if (k < 0 || k >= ud->n) {
        return SC_E_DIM;
    }
    v = ud->d[k];
    {
        int base = SC_UD_IDX(0, k + 1); /* column j starts here */
        for (j = k + 1; j < ud->n; j++) {
            const sc_real_t ukj = ud->u[base + k];
            v += ud->d[j] * ukj * ukj;
            base += j;
        }
    }
    if (!sc_isfinite(v)) {
        return SC_E_NAN;
    }
    *var = v;
    return SC_OK;
}

/* ---- Bierman scalar measurement update ---------------------------------- */

/*
 * Bierman's update in its normalised-gain form. With f = U^T h,
 * g_j = d_j f_j, alpha_{-1} = r, alpha_j = alpha_{j-1} + g_j f_j (so
 * alpha_{n-1} = h P h^T + r = s) and k_j = g_j / alpha_j:
 *   d_j'  = d_j alpha_{j-1} / alpha_j
 *   U_ij' = U_ij - f_j c_i,     c_i += k_j U_ij',    i < j,   then c_j = k_j,
 * and at the end c = P h^T / s = K. (This is Bierman's b-vector form with
 * c = b / alpha_{j-1}: U_ij' = U_ij + b_i p_j with p_j = -f_j / alpha_{j-1},
 * and b_i + U_ij g_j = alpha_j c_i + g_j U_ij' gives the c recursion.)
 *
 * Pass 1 computes f, k, D', s and h x -- everything the gate and the error
 * checks need -- without storing into the factor or x. Pass 2 updates U in
 * place. Because c accumulates the NEW U elements, a U_ij' that overflowed
 * leaves c_i non-finite for good (inf and NaN absorb every later addition),
 * so checking K = c once at the end detects it without a test in the inner
 * loop (the one blind spot would be k_j underflowing to 0 while f_j c_i
 * overflows, which needs D elements some 600 decades apart in double, 80 in
 * float). c and k share one array: c_j takes the value k_j exactly when
 * column j has been used.
 *
 * Both passes work on two columns per sweep: in pass 1 one load of h_i
 * serves f_j and f_{j+1}; in pass 2 c_i is loaded and stored once for the
 * pair, the second column using the c_i the first has just updated. Same
 * operations as one column at a time, about a third fewer instructions.
 */
/* One step of the alpha recursion for column j (pass 1): k_j, d_j', and
 * alpha_{j-1} -> alpha_j. Returns 0 if d_j is not a finite positive number or
 * d_j' underflows to 0. */
SC_SMALL static int bierman_step(sc_real_t dj, sc_real_t fj, sc_real_t *alpha, sc_real_t *kj, sc_real_t *dnj)
{
    const sc_real_t gj = dj * fj;
    const sc_real_t an = *alpha + gj * fj;
    const sc_real_t inv = SC_R(1.0) / an;
    *kj = gj * inv;
    *dnj = dj * (*alpha * inv);
    *alpha = an;
    return sc_isfinite(dj) && *dnj > SC_R(0.0);
}

SC_SMALL sc_status_t sc_ud_bierman_update(sc_ud_t *ud, sc_real_t *x, const sc_real_t *h,
                                 sc_real_t z, sc_real_t r, sc_real_t gate,
                                 sc_real_t *nu, sc_real_t *s)
{
    sc_real_t f[SC_UD_NMAX];   /* U^T h */
    sc_real_t kc[SC_UD_NMAX];  /* k, then c (the gain) */
    sc_real_t dn[SC_UD_NMAX];  /* new D */
    sc_real_t alpha, hx = SC_R(0.0), innov, check = SC_R(0.0);
    sc_status_t st = check_factor(ud);
    sc_real_t *col;
    int n, i, j, ok = 1, bad = 0;

    if (st != SC_OK) {
        return st;
    }
    if (h == NULL) {
        return SC_E_ARG;
    }
    if (!sc_isfinite(z) || !sc_isfinite(r) || !sc_isfinite(gate)) {
        return SC_E_NAN;
    }
    if (!(r > SC_R(0.0)) || gate < SC_R(0.0)) {
        return SC_E_ARG;
    }
    n = ud->n;

    /* Pass 1: no store into *ud or x. Column j starts j(j-1)/2 into u.
     * f is computed two columns at a time (one load of h_i serves both),
     * then the alpha recursion runs over the pair. */
    alpha = r;
    for (j = 0, col = ud->u; j + 1 < n; col = &col[2 * j + 1], j += 2) {
        const sc_real_t *c1 = col + j; /* column j + 1 */
        const sc_real_t hj = h[j];
        sc_real_t s0 = hj, s1 = h[j + 1] + c1[j] * hj;
        for (i = 0; i < j; i++) {
            const sc_real_t hi = h[i];
            s0 += col[i] * hi;
            s1 += c1[i] * hi;
        }
        f[j] = s0;
        f[j + 1] = s1;
        ok &= bierman_step(ud->d[j], s0, &alpha, &kc[j], &dn[j]);
        ok &= bierman_step(ud->d[j + 1], s1, &alpha, &kc[j + 1], &dn[j + 1]);
    }
    if (j < n) {
        f[j] = h[j] + dot(col, h, j);
        ok &= bierman_step(ud->d[j], f[j], &alpha, &kc[j], &dn[j]);
    }
    if (x != NULL) {
        hx = dot(h, x, n);
    }
    innov = z - hx;
    /* alpha is r > 0 plus the terms d_j f_j^2 >= 0: finite iff every f_j
     * (hence every U element met and every h_j) was finite. Then every k_j
     * is finite too (|k_j| <= 1 / |f_j| and <= d_j |f_j| / r). */
    if (!ok) { /* a d_j' not > 0: a bad D on entry is reported first */
        st = check_d(ud);
        if (st != SC_OK) {
            return st;
        }
    }
    if (!sc_isfinite(alpha) || !sc_isfinite(innov)) {
        return SC_E_NAN;
    }
    if (!ok) {
        return SC_E_NOT_POSDEF; /* d_j alpha_{j-1} / alpha_j underflowed to 0 */
    }
    if (nu != NULL) {
        *nu = innov;
    }
    if (s != NULL) {
        *s = alpha;
    }
    if (gate > SC_R(0.0) && innov * innov > gate * alpha) {
        return SC_E_REJECTED;
    }

    /* Pass 2: in place, columns (j, j+1) in one sweep so that c_i is loaded
     * and stored once per pair. c_0 = k_0 already. */
    for (j = 1, col = ud->u; j + 1 < n; col = &col[2 * j + 1], j += 2) {
        sc_real_t *c1 = col + j; /* column j + 1 */
        const sc_real_t f0 = f[j], k0 = kc[j], f1 = f[j + 1], k1 = kc[j + 1];
        sc_real_t u1;
        for (i = 0; i < j; i++) {
            const sc_real_t u0 = col[i] - f0 * kc[i];
            const sc_real_t ci = kc[i] + k0 * u0;
            const sc_real_t v1 = c1[i] - f1 * ci;
            col[i] = u0;
            c1[i] = v1;
            kc[i] = ci + k1 * v1;
        }
        u1 = c1[j] - f1 * kc[j]; /* row j of column j+1: c_j is k_j here */
        c1[j] = u1;
        kc[j] += k1 * u1;
    }
    if (j < n) {
        const sc_real_t fj = f[j], kj = kc[j];
        for (i = 0; i < j; i++) {
            const sc_real_t unew = col[i] - fj * kc[i];
            col[i] = unew;
            kc[i] += kj * unew;
        }
    }
    /* K = c: a non-finite K_j means an overflow somewhere in U (see above);
     * x_j + K_j innov may overflow too. v - v is 0 for a finite v and NaN
     * otherwise (not folded: no -ffast-math), so one sum checks them all. */
    for (j = 0; j < n; j++) {
        ud->d[j] = dn[j];
        check += kc[j] - kc[j];
        if (x != NULL) {
            x[j] += kc[j] * innov;
            check += x[j] - x[j];
        }
    }
    if (!sc_isfinite(check)) {
        bad = 1;
    }
    if (bad != 0) {
        ud->n = 0;
        return SC_E_NAN;
    }
    return SC_OK;
}

/* ---- MWGS, shared by both time updates ---------------------------------- */

/*
 * Modified weighted Gram-Schmidt (Thornton): the rows w_0..w_{rows-1} (each
 * of length cols, stride cols) with weights dw give P = W diag(dw) W^T =
 * U D U^T. For j = rows-1 down to 0: d_j = |w_j|^2_dw, and every earlier row
 * is projected off w_j immediately (the "modified" order, which is what
 * keeps the computed U, D accurate when rows are nearly dependent):
 * U_ij = <w_i, w_j>_dw / d_j, w_i -= U_ij w_j. u (packed) and d are outputs;
 * v is scratch of length cols. W is destroyed.
 */
SC_COLD SC_NOINLINE sc_status_t sc_ud_mwgs(sc_real_t *w, int rows, int cols, const sc_real_t *dw,
                           sc_real_t *v, sc_real_t *u, sc_real_t *d)
{
    int i, j, k;
    for (j = rows - 1; j >= 0; j--) {
        sc_real_t *wj = w + j * cols;
        sc_real_t *ucol = COL(u, j);
        sc_real_t dj = SC_R(0.0), inv;
        for (k = 0; k < cols; k++) {
            v[k] = dw[k] * wj[k];
            dj += v[k] * wj[k];
        }
        if (!sc_isfinite(dj)) {
            return SC_E_NAN;
        }
        if (!(dj > SC_R(0.0))) {
            return SC_E_NOT_POSDEF;
        }
        d[j] = dj;
        inv = SC_R(1.0) / dj;
        for (i = 0; i < j; i++) {
            sc_real_t *wi = w + i * cols;
            const sc_real_t uij = dot(wi, v, cols) * inv;
            ucol[i] = uij;
            for (k = 0; k < cols; k++) {
                wi[k] -= uij * wj[k];
            }
        }
    }
    for (k = 0; k < SC_UD_NPACKED(rows); k++) {
        if (!sc_isfinite(u[k])) {
            return SC_E_NAN;
        }
    }
    return SC_OK;
}

/* ---- structured time update ---------------------------------------------- */

/*
 * Derivation. Partition the states into the first m ("a", the attitude
 * error) and the remaining n - m ("b", the parameters):
 *
 *   U = [ Ua  Uab ]   D = diag(Da, Db),   Phi = [ A  B ],   G = [ Ga ]
 *       [ 0   Ub  ]                             [ 0  I ]        [ 0  ]
 *
 *   Phi U = [ A Ua   C  ]   with  C = A Uab + B Ub,
 *           [ 0      Ub ]
 *
 *   P' = Phi U D U^T Phi^T + G Q G^T = W diag(Da, Db, q) W^T,
 *   W  = [ A Ua  C   Ga ]
 *        [ 0     Ub  0  ].
 *
 * Take the candidate U' = [[Ua', C], [0, Ub]], D' = diag(Da', Db). Then
 *   U' D' U'^T = [ Ua' Da' Ua'^T + C Db C^T    C Db Ub^T  ]
 *                [ Ub Db C^T                   Ub Db Ub^T ]
 * which equals P' block by block iff
 *   Ua' Da' Ua'^T = (A Ua) Da (A Ua)^T + Ga Q Ga^T,
 * the U-D factors of an m x (m + r) weighted matrix [A Ua | Ga], diag(Da, q):
 * a small MWGS. U' is unit upper triangular and D' > 0, so by uniqueness of
 * the U-D factorisation this is the factor of P', exactly, not an
 * approximation. Ub and Db never change.
 *
 * Computation: the first m rows of Phi U are, for every column J,
 *   (Phi U)(i, J) = Phi(i, J) + sum_{k<J} Phi(i, k) U(k, J),
 * a dot product of row i of phi_top = [A B] with the contiguous packed
 * column J of U. For J < m that is A Ua, for J >= m it is C (the unit
 * diagonal of Ub supplies the B(i, J - m) term). Cost m n (n - 1) / 2
 * multiply-adds. The m rows are done three at a time so that each U element
 * is loaded once for three multiply-adds (m = 3 here). The rows are staged
 * column-major (top[J*m + i]) so that committing C is a contiguous copy.
 */
SC_SMALL static sc_real_t top_rows_of_phi_u(const sc_real_t *phi_top, int m, int n,
                                   const sc_real_t *u, sc_real_t *top)
{
    sc_real_t check = SC_R(0.0); /* v - v: 0 for finite v, NaN otherwise */
    const sc_real_t *col;
    int i = 0, J, k;
    for (; i + 3 <= m; i += 3) {
        const sc_real_t *a0 = phi_top + i * n, *a1 = a0 + n, *a2 = a1 + n;
        for (J = 0, col = u; J < n; col = &col[J], J++) {
            sc_real_t s0 = a0[J], s1 = a1[J], s2 = a2[J];
                for (k = 0; k < J; k++) {
                const sc_real_t c = col[k];
                s0 += a0[k] * c;
                s1 += a1[k] * c;
                s2 += a2[k] * c;
            }
            top[J * m + i] = s0;
            top[J * m + i + 1] = s1;
            top[J * m + i + 2] = s2;
            check += (s0 - s0) + (s1 - s1) + (s2 - s2);
        }
    }
    for (; i < m; i++) {
        const sc_real_t *a0 = phi_top + i * n;
        for (J = 0, col = u; J < n; col = &col[J], J++) {
            const sc_real_t s0 = a0[J] + dot(a0, col, J);
            top[J * m + i] = s0;
            check += s0 - s0;
        }
    }
    return check;
}

SC_SMALL sc_status_t sc_ud_time_update_structured(sc_ud_t *ud, int m, const sc_real_t *phi_top,
                                         int r, const sc_real_t *Ga, const sc_real_t *q,
                                         sc_ud_struct_ws_t *ws)
{
    sc_status_t st = check_factor(ud);
    sc_real_t *col;
    int n, nc, i, j, k;
    if (st != SC_OK) {
        return st;
    }
    if (phi_top == NULL || ws == NULL) {
        return SC_E_ARG;
    }
    n = ud->n;
    if (m < 1 || m > SC_UD_MMAX || m > n || r < 0 || r > SC_UD_RMAX) {
        return SC_E_DIM;
    }
    if (r > 0 && (Ga == NULL || q == NULL)) {
        return SC_E_ARG;
    }
    st = check_q(r, q);
    if (st != SC_OK) {
        return st;
    }
    nc = m + r;

    /* Every element of the first m rows of Phi U must be finite (a
     * non-finite phi_top or U element shows up in them). */
    if (!sc_isfinite(top_rows_of_phi_u(phi_top, m, n, ud->u, ws->top))) {
        return SC_E_NAN;
    }
    /* W_a = [A Ua | Ga] with weights [Da | q]. */
    for (i = 0; i < m; i++) {
        for (j = 0; j < m; j++) {
            ws->w[i * nc + j] = ws->top[j * m + i];
        }
        for (k = 0; k < r; k++) {
            ws->w[i * nc + m + k] = Ga[i * r + k];
        }
    }
    for (j = 0; j < m; j++) {
        ws->dw[j] = ud->d[j];
    }
    for (k = 0; k < r; k++) {
        ws->dw[m + k] = q[k];
    }
    st = sc_ud_mwgs(ws->w, m, nc, ws->dw, ws->v, ws->ua, ws->da);
    if (st != SC_OK) {
        return st;
    }
    /* Commit: Ua', Da', Uab' = C. */
    for (j = 1; j < m; j++) {
        col = COL(ud->u, j);
        for (i = 0; i < j; i++) {
            col[i] = ws->ua[SC_UD_IDX(i, j)];
        }
    }
    for (j = m, col = COL(ud->u, m); j < n; col = &col[j], j++) {
        const sc_real_t *t = ws->top + j * m;
        if (m == 3) { /* the attitude rows: the case this filter lives in */
            col[0] = t[0];
            col[1] = t[1];
            col[2] = t[2];
        } else {
            for (i = 0; i < m; i++) {
                col[i] = t[i];
            }
        }
    }
    for (j = 0; j < m; j++) {
        ud->d[j] = ws->da[j];
    }
    return SC_OK;
}

/* ---- Agee-Turner rank-one update ----------------------------------------- */

/*
 * P + c v v^T with c >= 0, columns j = jtop down to 0 (v_j = 0 above jtop):
 *   d_j' = d_j + c v_j^2,  beta = c v_j / d_j',
 *   v_i -= v_j U_ij,  U_ij' = U_ij + beta v_i (new v_i),  i < j,
 *   c   := c d_j / d_j'.
 * Every D element only grows, so nothing can go non-positive: the update is
 * unconditionally stable. A zero v_j changes nothing in column j (beta = 0,
 * c unchanged) and is skipped. v is destroyed.
 */
SC_COLD SC_NOINLINE sc_status_t sc_ud_agee_turner(sc_ud_t *ud, sc_real_t c, sc_real_t *v, int jtop)
{
    int i, j;
    for (j = jtop; j >= 0 && c > SC_R(0.0); j--) {
        const sc_real_t sj = v[j];
        sc_real_t dj, dt, b, beta, colsum = SC_R(0.0);
        sc_real_t *col;
        if (sj == SC_R(0.0)) {
            continue;
        }
        dj = ud->d[j];
        dt = dj + c * sj * sj;
        b = c / dt;
        beta = sj * b;
        c = b * dj;
        col = COL(ud->u, j);
        for (i = 0; i < j; i++) {
            const sc_real_t vi = v[i] - sj * col[i];
            const sc_real_t unew = col[i] + beta * vi;
            v[i] = vi;
            col[i] = unew;
            colsum += unew;
        }
        ud->d[j] = dt;
        if (!sc_isfinite(dt) || !sc_isfinite(colsum) || !sc_isfinite(c)) {
            ud->n = 0;
            return SC_E_NAN;
        }
    }
    return SC_OK;
}

SC_COLD sc_status_t sc_ud_add_diag(sc_ud_t *ud, int k, sc_real_t q)
{
    sc_real_t w[SC_UD_NMAX];
    sc_status_t st = check_factor(ud);
    sc_real_t dk, dt, beta, shrink, colsum = SC_R(0.0);
    sc_real_t *col;
    int i;
    if (st != SC_OK) {
        return st;
    }
    if (k < 0 || k >= ud->n) {
        return SC_E_DIM;
    }
    if (!sc_isfinite(q)) {
        return SC_E_NAN;
    }
    if (q < SC_R(0.0)) {
        return SC_E_ARG;
    }
    st = check_d(ud);
    if (st != SC_OK || q == SC_R(0.0)) {
        return st;
    }
    /* Column k of Agee-Turner with v = e_k (v_k = 1): d_k' = d_k + q,
     * beta = q / d_k', v_i = -U_ik, U_ik' = U_ik (1 - beta) = U_ik d_k / d_k',
     * then the general update of columns k-1..0 with c = q d_k / d_k'. */
    dk = ud->d[k];
    dt = dk + q;
    beta = q / dt;
    shrink = dk / dt;
    col = COL(ud->u, k);
    for (i = 0; i < k; i++) {
        const sc_real_t unew = col[i] * shrink;
        w[i] = -col[i];
        col[i] = unew;
        colsum += unew;
    }
    ud->d[k] = dt;
    if (!sc_isfinite(dt) || !sc_isfinite(colsum)) {
        ud->n = 0;
        return SC_E_NAN;
    }
    return sc_ud_agee_turner(ud, beta * dk, w, k - 1);
}

SC_COLD sc_status_t sc_ud_shear(sc_ud_t *ud, sc_real_t *x, int i, int m, sc_real_t k)
{
    int j;
    if (ud == NULL || x == NULL) {
        return SC_E_ARG;
    }
    if (ud->n < 1 || ud->n > SC_UD_NMAX || i < 0 || i >= m || m >= ud->n) {
        return SC_E_DIM;
    }
    if (!sc_isfinite(k)) {
        return SC_E_NAN;
    }
    x[i] += k * x[m];
    ud->u[SC_UD_IDX(i, m)] += k;
    {
        int base = SC_UD_IDX(0, m + 1); /* column j starts here */
        for (j = m + 1; j < ud->n; j++) {
            ud->u[base + i] += k * ud->u[base + m];
            base += j;
        }
    }
    return SC_OK;
}

SC_COLD sc_status_t sc_ud_cov_pair(const sc_ud_t *ud, int i, sc_real_t P[3])
{
    const sc_status_t st = check_factor(ud);
    sc_real_t a, b;
    int j;
    if (st != SC_OK) {
        return st;
    }
    if (P == NULL) {
        return SC_E_ARG;
    }
    if (i < 0 || i + 1 >= ud->n) {
        return SC_E_DIM;
    }
    /* P = U D U^T on rows i, i + 1: the diagonal of U is 1, below it 0 */
    a = ud->u[SC_UD_IDX(i, i + 1)];
    P[0] = ud->d[i] + a * a * ud->d[i + 1];
    P[1] = a * ud->d[i + 1];
    P[2] = ud->d[i + 1];
    for (j = i + 2; j < ud->n; j++) {
        a = ud->u[SC_UD_IDX(i, j)];
        b = ud->u[SC_UD_IDX(i + 1, j)];
        P[0] += a * a * ud->d[j];
        P[1] += a * b * ud->d[j];
        P[2] += b * b * ud->d[j];
    }
    return SC_OK;
}

SC_COLD sc_status_t sc_ud_reset_leading(sc_ud_t *ud, int k, const sc_real_t *var)
{
    int i, j;
    if (ud == NULL || var == NULL) {
        return SC_E_ARG;
    }
    if (ud->n < 1 || ud->n > SC_UD_NMAX || k < 1 || k > ud->n) {
        return SC_E_DIM;
    }
    for (i = 0; i < k; i++) {
        if (!sc_isfinite(var[i])) {
            return SC_E_NAN;
        }
        if (!(var[i] > SC_R(0.0))) {
            return SC_E_ARG;
        }
    }
    for (j = 1; j < ud->n; j++) {
        const int top = j < k ? j : k;
        for (i = 0; i < top; i++) {
            ud->u[SC_UD_IDX(i, j)] = SC_R(0.0);
        }
    }
    for (i = 0; i < k; i++) {
        ud->d[i] = var[i];
    }
    return SC_OK;
}



SC_SMALL sc_status_t sc_ud_cov_leading(const sc_ud_t *ud, int k, sc_real_t *P)
{
    sc_real_t s00, s01 = SC_R(0.0), s11 = SC_R(0.0);
    int m, base;
    if (ud == NULL || P == NULL) {
        return SC_E_ARG;
    }
    if (ud->n < 1 || ud->n > SC_UD_NMAX || k < 1 || k > 2 || k > ud->n) {
        return SC_E_DIM;
    }
    /* P(i, j) = sum_{m >= max(i, j)} U(i, m) U(j, m) D(m), U(i, i) = 1,
     * for i, j < 2: rows 0 and 1 of U are the first two elements of every
     * column from the second on */
    s00 = ud->d[0];
    if (ud->n >= 2) {
        const sc_real_t u01 = ud->u[SC_UD_IDX(0, 1)];
        s00 += u01 * u01 * ud->d[1];
        s01 += u01 * ud->d[1];
        s11 += ud->d[1];
    }
    base = SC_UD_IDX(0, 2); /* column m starts here */
    for (m = 2; m < ud->n; m++) {
        const sc_real_t a = ud->u[base], b = ud->u[base + 1], dm = ud->d[m];
        s00 += a * a * dm;
        s01 += a * b * dm;
        s11 += b * b * dm;
        base += m;
    }
    if (k == 1) {
        P[0] = s00;
    } else {
        P[0] = s00;
        P[1] = s01;
        P[2] = s01;
        P[3] = s11;
    }
    return SC_OK;
}

SC_COLD sc_status_t sc_ud_transform_leading(sc_ud_t *ud, int k, const sc_real_t *A)
{
    sc_real_t nd0, nd1 = SC_R(0.0), nu01 = SC_R(0.0), sum = SC_R(0.0);
    int col;
    if (ud == NULL || A == NULL) {
        return SC_E_ARG;
    }
    if (ud->n < 1 || ud->n > SC_UD_NMAX || k < 1 || k > 2 || k > ud->n) {
        return SC_E_DIM;
    }
    if (!sc_isfinite(A[0]) || (k == 2 && !sc_isfinite((A[1] + A[2]) + A[3]))) {
        return SC_E_NAN;
    }
    if (k == 1) {
        nd0 = A[0] * A[0] * ud->d[0];
    } else {
        /* Q = (A Ua) Da (A Ua)^T, Ua = [[1, u01], [0, 1]]; then its U-D
         * factor: d1' = q11, u01' = q01 / q11, d0' = q00 - u01' q01 */
        const sc_real_t d0 = ud->d[0], d1 = ud->d[1], u01 = ud->u[SC_UD_IDX(0, 1)];
        const sc_real_t m01 = A[0] * u01 + A[1], m11 = A[2] * u01 + A[3];
        const sc_real_t q00 = A[0] * A[0] * d0 + m01 * m01 * d1;
        const sc_real_t q01 = A[0] * A[2] * d0 + m01 * m11 * d1;
        const sc_real_t q11 = A[2] * A[2] * d0 + m11 * m11 * d1;
        if (!sc_isfinite((q00 + q01) + q11)) {
            return SC_E_NAN;
        }
        if (!(q11 > SC_R(0.0))) {
            return SC_E_NOT_POSDEF;
        }
        nd1 = q11;
        nu01 = q01 / q11;
        nd0 = q00 - nu01 * q01;
    }
    if (!sc_isfinite(nd0)) {
        return SC_E_NAN;
    }
    if (!(nd0 > SC_R(0.0))) {
        return SC_E_NOT_POSDEF;
    }
    /* the cross block A Uab, column by column (column col's first k
     * entries are contiguous in the packed storage) */
    for (col = k; col < ud->n; col++) {
        sc_real_t *uc = &ud->u[SC_UD_IDX(0, col)];
        if (k == 1) {
            uc[0] *= A[0];
            sum += uc[0];
        } else {
            const sc_real_t u0 = uc[0], u1 = uc[1];
            uc[0] = A[0] * u0 + A[1] * u1;
            uc[1] = A[2] * u0 + A[3] * u1;
            sum += uc[0] + uc[1]; /* not finite iff some entry is (or all near overflow) */
        }
    }
    if (!sc_isfinite(sum)) {
        ud->n = 0; /* overflow from finite inputs: the factor is invalid */
        return SC_E_NAN;
    }
    ud->d[0] = nd0;
    if (k == 2) {
        ud->d[1] = nd1;
        ud->u[SC_UD_IDX(0, 1)] = nu01;
    }
    return SC_OK;
}

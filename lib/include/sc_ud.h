/*
 * sc_ud.h - U-D factorised covariance: P = U D U^T, U unit upper triangular,
 * D diagonal and positive. The filter never forms P; these functions are the
 * only code that reads or writes U and D.
 *
 * Operations (n = state dimension, cost in multiply-adds):
 *   sc_ud_init_diag              U = I, D = given variances            O(n^2) (clears U)
 *   sc_ud_factor                 dense SPD P -> U, D                    n^3/6
 *   sc_ud_to_cov                 U, D -> dense P (tests, diagnostics)   n^3/6
 *   sc_ud_variances              diag(P) (sigmas for reports)           n^2/2
 *   sc_ud_bierman_update         scalar measurement update + state      1.5 n^2
 *   sc_ud_thornton               time update, dense Phi (reference)     n^3/2 + n^2 (n + r)
 *   sc_ud_time_update_structured time update, Phi = [[A, B], [0, I]]    m n^2 / 2
 *   sc_ud_rank1_update           P + c v v^T (Agee-Turner), c >= 0     n^2
 *   sc_ud_add_diag               P + q e_k e_k^T                        k^2
 *   sc_ud_reset_leading          fresh variances for the first k states k n (stores)
 *   sc_ud_transform_leading      P := T P T^T, T = [[A, 0], [0, I]]      k^2 n
 *
 * Storage. U's strictly upper triangle is packed column by column:
 *   U(i, j), 0 <= i < j < n, lives at u[SC_UD_IDX(i, j)] = u[j*(j-1)/2 + i],
 * the unit diagonal is implicit and D is a separate array. Why:
 *   - memory: n(n-1)/2 + n reals instead of n^2 (for n = 41, 820 + 41 reals =
 *     3444 bytes in float, against 6724 for a square U; the 8 KiB RAM budget
 *     per calibration instance cannot afford the square form);
 *   - every kernel here walks U by columns (Bierman's f = U^T h and its
 *     column updates, Agee-Turner, the cross block A Uab + B Ub, which is a
 *     dot product of a row of Phi with a column of U): a column is one
 *     contiguous run of j reals, so the inner loops are unit-stride;
 *   - the offset of column j does not depend on n, so the factors of the
 *     leading k states are the first k(k-1)/2 entries of the same array.
 *
 * Conventions for every function:
 *   - dense matrices are flat row-major sc_real_t arrays (M[i*cols + j]);
 *     vectors are plain arrays; nothing is allocated, nothing is printed;
 *   - the state dimension is ud->n, set by sc_ud_init_diag / sc_ud_factor;
 *     a factor with n outside 1..SC_UD_NMAX is rejected with SC_E_DIM;
 *   - errors: SC_E_ARG (required pointer NULL, or a variance / weight /
 *     threshold out of range), SC_E_DIM (n, m, r or k out of range), SC_E_NAN
 *     (non-finite input or result), SC_E_NOT_POSDEF (a D element would be
 *     <= 0), SC_E_REJECTED (innovation gate, Bierman only);
 *   - on any error the factors (and the state vector) are left exactly as
 *     they were, with two documented exceptions that leave the factor
 *     INVALID (ud->n = 0, every later call returns SC_E_DIM until it is
 *     re-initialised with sc_ud_init_diag or sc_ud_factor):
 *       * sc_ud_factor when the dense P turns out not to be positive definite
 *         (the old contents are already overwritten: factor is an init);
 *       * sc_ud_bierman_update / sc_ud_rank1_update / sc_ud_add_diag /
 *         sc_ud_transform_leading when a
 *         result overflows to +-inf after all inputs were checked, or the
 *         factor held a non-finite U element on entry (rank-one only). With
 *         finite factors this needs |P| entries near the real type's range
 *         (1e38 in float), i.e. an already broken filter.
 *     Both time updates compute into the caller's workspace and commit only
 *     on success, so they never modify the factor on error.
 *   - a float build (SC_REAL_DOUBLE = 0) does all arithmetic in float.
 *
 * Numerics: the factor form keeps P symmetric and positive definite by
 * construction (every D element is checked > 0), and like a Cholesky factor
 * U D^(1/2) has only the square root of P's condition number, which is what
 * lets float32 carry a P with condition number 1e8 and beyond where the
 * conventional P - K h P update fails: in test_ud.c's stress case
 * (condition number 3e12) the float32 U-D filter keeps every variance along
 * the measured directions within 5.1e-4 relative of the exact value, while
 * the conventional float32 update turns them negative.
 */
#ifndef SC_UD_H
#define SC_UD_H

#include "sc_types.h"

/* Packed index of U(i, j), 0 <= i < j. */
#define SC_UD_IDX(i, j) ((j) * ((j) - 1) / 2 + (i))

/* Number of U elements of n states, n(n-1)/2 (0 for n = 1). */
#define SC_UD_NPACKED(n) ((n) * ((n) - 1) / 2)

/* Array length for the packed U of up to n states: SC_UD_NPACKED(n), but at
 * least 1 so that n = 1 still gives a legal C array (that element is then
 * not part of the factor: loop over SC_UD_NPACKED, not SC_UD_ULEN). */
#define SC_UD_ULEN(n) ((n) > 1 ? SC_UD_NPACKED(n) : 1)

/* The factors of one covariance. Size: sizeof(int) + (SC_UD_ULEN(NMAX) +
 * NMAX) reals, e.g. 3448 bytes for n = 41 in float. Copy it
 * with plain assignment or memcpy; it holds no pointers. */
typedef struct {
    int n;                             /* state dimension, 1..SC_UD_NMAX */
    sc_real_t u[SC_UD_ULEN(SC_UD_NMAX)]; /* U(i, j) at SC_UD_IDX(i, j) */
    sc_real_t d[SC_UD_NMAX];           /* D(j), all > 0 */
} sc_ud_t;

/* Workspace of sc_ud_thornton (the dense reference path): n x (n + r)
 * weighted matrix, weights and the new factors before they are committed.
 * n (n + r) + n (n + 1) / 2 + 2 (n + r) reals: 11.3 KiB in float for n = 41,
 * r = 6. Keep it out
 * of the firmware's RAM budget: production code uses the structured update. */
typedef struct {
    sc_real_t w[SC_UD_NMAX * (SC_UD_NMAX + SC_UD_RMAX)];
    sc_real_t dw[SC_UD_NMAX + SC_UD_RMAX];
    sc_real_t v[SC_UD_NMAX + SC_UD_RMAX];
    sc_real_t u[SC_UD_ULEN(SC_UD_NMAX)];
    sc_real_t d[SC_UD_NMAX];
} sc_ud_dense_ws_t;

/* Workspace of sc_ud_time_update_structured: the first m rows of Phi U
 * (m x n, staged column-major) and the m x (m + r) Gram-Schmidt block. For
 * n = 41, m = 3, r = 6: 123 + 27 + 9 + 9 + 3 + 3 reals = 696 bytes in float. */
typedef struct {
    sc_real_t top[SC_UD_MMAX * SC_UD_NMAX];
    sc_real_t w[SC_UD_MMAX * (SC_UD_MMAX + SC_UD_RMAX)];
    sc_real_t dw[SC_UD_MMAX + SC_UD_RMAX];
    sc_real_t v[SC_UD_MMAX + SC_UD_RMAX];
    sc_real_t ua[SC_UD_ULEN(SC_UD_MMAX)];
    sc_real_t da[SC_UD_MMAX];
} sc_ud_struct_ws_t;

/*
 * U = I, D = var: a diagonal covariance (e.g. the a priori sigmas squared,
 * in the filter's scaled units). var has n elements, each finite and > 0.
 * Errors: SC_E_ARG (NULL), SC_E_DIM (n), SC_E_NAN, SC_E_NOT_POSDEF (var <= 0);
 * *ud is unchanged on error. Cost O(n^2) stores (clears the packed U).
 */
sc_status_t sc_ud_init_diag(sc_ud_t *ud, int n, const sc_real_t *var);

/*
 * U, D of a dense symmetric positive definite n x n P (row-major). Only the
 * upper triangle P[i*n + j], i <= j, is read; the lower one is ignored.
 * Errors: SC_E_ARG, SC_E_DIM (n), SC_E_NAN (a non-finite element of the
 * upper triangle: *ud unchanged), SC_E_NOT_POSDEF (a pivot <= 0: P is not
 * numerically positive definite in the real type; *ud is left INVALID,
 * ud->n = 0). Cost n^3/6 multiply-adds, no workspace.
 */
/* [lib/ref: verification builds only, not in the firmware library] */
sc_status_t sc_ud_factor(sc_ud_t *ud, int n, const sc_real_t *P);

/*
 * P = U D U^T into the dense row-major n x n array P (both triangles
 * written, exactly symmetric). For tests and diagnostics: the filter never
 * needs P. Errors: SC_E_ARG, SC_E_DIM (ud->n), SC_E_NAN (non-finite result;
 * P then holds partial results). Cost n^3/6.
 */
/* [lib/ref: verification builds only, not in the firmware library] */
sc_status_t sc_ud_to_cov(const sc_ud_t *ud, sc_real_t *P);

/*
 * var[i] = P(i, i) = D(i) + sum_{j > i} D(j) U(i, j)^2, i = 0..n-1: the
 * variances (sigma^2) of the states, without forming P. Errors: SC_E_ARG,
 * SC_E_DIM, SC_E_NAN (non-finite result). Cost n^2/2.
 */
sc_status_t sc_ud_variances(const sc_ud_t *ud, sc_real_t *var);

/*
 * *var = P(k, k) alone, 0 <= k < n. Errors as sc_ud_variances, SC_E_DIM for
 * k out of range. Cost n - k.
 */
sc_status_t sc_ud_variance(const sc_ud_t *ud, int k, sc_real_t *var);

/*
 * Bierman scalar measurement update for z = h x_true + v, var(v) = r.
 *
 *   x      state correction estimate (n), updated in place: x += K nu.
 *          May be NULL for covariance-only analysis: x is then taken as 0
 *          (nu = z) and nothing is written.
 *   h      measurement row (n), in the state's units.
 *   z      measurement, same unit as h x.
 *   r      measurement noise variance, finite and > 0.
 *   gate   chi-square threshold on nu^2 / s (1 degree of freedom, e.g. 9
 *          for a 3-sigma gate); 0 disables gating; must be finite, >= 0.
 *   nu     (may be NULL) innovation z - h x, computed with the x on entry.
 *   s      (may be NULL) innovation variance h P h^T + r.
 *
 * nu and s are computed in the same pass as f = U^T h, before anything is
 * written; if gate > 0 and nu^2 > gate * s the call returns SC_E_REJECTED
 * with *nu and *s set and U, D, x untouched. Otherwise U, D become the
 * factors of P - P h^T h P / s and x += (P h^T / s) nu.
 *
 * *nu and *s are written on SC_OK and SC_E_REJECTED only.
 * Errors (all with U, D, x unchanged, except as noted in the file header):
 * SC_E_ARG (ud or h NULL, r <= 0, gate < 0), SC_E_DIM (ud->n), SC_E_NAN
 * (non-finite h, z, r, gate, x or factor element, or non-finite nu / s),
 * SC_E_NOT_POSDEF (a D element of the factor <= 0, or an updated D element
 * underflowing to 0, e.g. r and D near the smallest normal number).
 * Cost: 1.5 n^2 + O(n) multiply-adds and n divisions; stack 3n reals
 * (492 bytes in float for n = 41). Measured cost: bench/baseline.txt.
 */
sc_status_t sc_ud_bierman_update(sc_ud_t *ud, sc_real_t *x, const sc_real_t *h,
                                 sc_real_t z, sc_real_t r, sc_real_t gate,
                                 sc_real_t *nu, sc_real_t *s);

/*
 * Thornton time update, dense:  P := Phi P Phi^T + G diag(q) G^T.
 *
 *   phi  n x n transition matrix (row-major), any values.
 *   r    number of process-noise inputs, 0..SC_UD_RMAX.
 *   G    n x r noise input matrix (row-major); may be NULL if r == 0.
 *   q    r noise variances (>= 0, same time base as Phi: q = spectral
 *        density * dt for a discretised white noise); NULL if r == 0.
 *   ws   caller's workspace (contents on entry irrelevant, garbage after).
 *
 * Forms W = [Phi U | G] and orthogonalises its rows (modified weighted
 * Gram-Schmidt) with weights diag(D, q); the new factors are computed in ws
 * and copied into *ud only on success.
 * Errors (factor unchanged): SC_E_ARG (NULL, q < 0), SC_E_DIM (ud->n, r),
 * SC_E_NAN (non-finite phi, G, q or result), SC_E_NOT_POSDEF (the new P is
 * singular in the real type, e.g. a zero row of Phi without noise).
 * Cost: n^3/2 (Phi U) + n^2 (n + r) (MWGS) multiply-adds, n divisions. This
 * is the reference / benchmark path; see sc_ud_time_update_structured.
 */
/* [lib/ref: verification builds only, not in the firmware library] */
sc_status_t sc_ud_thornton(sc_ud_t *ud, const sc_real_t *phi, int r,
                           const sc_real_t *G, const sc_real_t *q,
                           sc_ud_dense_ws_t *ws);

/*
 * Structured time update for the transition this filter has:
 *
 *   Phi = [ A  B ]   A m x m, B m x (n - m)      G = [ Ga ]   Ga m x r
 *         [ 0  I ]   (only the first m rows       [ 0  ]   (noise only on
 *                     differ from the identity)              the first m states)
 *
 *   P := Phi P Phi^T + G diag(q) G^T, exactly (not an approximation).
 *
 *   m        1..SC_UD_MMAX and <= n (3 here: the attitude rows).
 *   phi_top  the first m rows of Phi, m x n row-major: phi_top[i*n + k] is
 *            A(i, k) for k < m and B(i, k - m) for k >= m.
 *   r, Ga, q noise inputs as in sc_ud_thornton, Ga m x r (NULL if r == 0).
 *   ws       caller's workspace.
 *
 * Derivation (.c file has the details). Partition U = [[Ua, Uab], [0, Ub]],
 * D = diag(Da, Db). Then Phi U = [[A Ua, C], [0, Ub]] with C = A Uab + B Ub,
 * and P' = [A Ua | C | Ga; 0 | Ub | 0] diag(Da, Db, q) [...]^T. Because U is
 * upper triangular, the trailing block of P' is Ub Db Ub^T, so (by
 * uniqueness of the U-D factorisation) Ub' = Ub, Db' = Db, the cross block
 * is Uab' = C, and what remains of the top-left block,
 * A Ua Da Ua^T A^T + Ga Q Ga^T, is factored by an m x (m + r) MWGS of
 * [A Ua | Ga] with weights diag(Da, q) giving Ua', Da'.
 *
 * Only the first m rows of U and Da change; Ub and Db are not touched (bit
 * for bit). Computed in ws, committed on success.
 * Errors (factor unchanged): SC_E_ARG (NULL, q < 0), SC_E_DIM (ud->n, m, r),
 * SC_E_NAN (non-finite input or result), SC_E_NOT_POSDEF (new Da element
 * <= 0: A singular without noise on that direction).
 * Cost: m n (n - 1) / 2 multiply-adds for the first m rows of Phi U, plus
 * O(m^2 (m + r)); m divisions. For n = 41, m = 3: about 2.5k multiply-adds,
 * against about 110k for sc_ud_thornton (measured: bench/baseline.txt).
 */
sc_status_t sc_ud_time_update_structured(sc_ud_t *ud, int m, const sc_real_t *phi_top,
                                         int r, const sc_real_t *Ga, const sc_real_t *q,
                                         sc_ud_struct_ws_t *ws);

/*
 * Agee-Turner rank-one update P := P + c v v^T, c >= 0 (parameter random
 * walk over one direction, covariance inflation). v has n elements and is
 * not modified (a copy on the stack is worked on). c == 0 returns SC_OK
 * without change. Trailing zeros of v cost nothing (columns j above the
 * last non-zero v_j are skipped).
 * Errors: SC_E_ARG (NULL, c < 0), SC_E_DIM, SC_E_NAN (non-finite c or v:
 * unchanged; overflow or a non-finite U on entry: factor INVALID),
 * SC_E_NOT_POSDEF (a D element <= 0 on entry: unchanged).
 * Cost n^2 multiply-adds (at most), n divisions; stack n reals.
 */
/* [lib/ref: verification builds only, not in the firmware library] */
sc_status_t sc_ud_rank1_update(sc_ud_t *ud, sc_real_t c, const sc_real_t *v);

/*
 * P := P + q e_k e_k^T: adds the variance q >= 0 to state k (0 <= k < n),
 * e.g. the random walk of one parameter over a time step. The same
 * Agee-Turner update with v = e_k, starting at column k: cost k^2
 * multiply-adds instead of n^2, so the states with the largest index are the
 * cheapest to drive with noise. Errors as sc_ud_rank1_update, SC_E_DIM for
 * k out of range.
 */
sc_status_t sc_ud_add_diag(sc_ud_t *ud, int k, sc_real_t q);

/*
 * sc_ud_shear: state i := state i + k state m, for i < m: x_i += k x_m and
 * P := T P T^T with T = I + k e_i e_m^T (a change of what state i means,
 * e.g. a bias state that turns out to have carried k times another
 * parameter). With U unit upper triangular, T U is row i of U plus k times
 * row m, still unit upper triangular (row m is zero left of column m), so
 * U := T U and D stays: exact. Errors (unchanged): SC_E_ARG (NULL),
 * SC_E_DIM (not 0 <= i < m < n), SC_E_NAN (non-finite k). Cost n - m.
 */
sc_status_t sc_ud_shear(sc_ud_t *ud, sc_real_t *x, int i, int m, sc_real_t k);

/* The covariance of states i and i + 1 from the factors: P[0] = P(i, i),
 * P[1] = P(i, i + 1), P[2] = P(i + 1, i + 1). SC_E_ARG, SC_E_DIM (i out of
 * range). Cost: 3 (n - i - 2) multiply-adds. */
sc_status_t sc_ud_cov_pair(const sc_ud_t *ud, int i, sc_real_t P[3]);

/*
 * sc_ud_reset_leading: gives the first k states fresh, uncorrelated
 * variances var[0..k-1] and leaves the covariance of the others untouched:
 * P(0:k, 0:k) = diag(var), P(0:k, k:n) = 0. With U upper triangular the
 * first k rows of U only carry the first states' variances and their
 * correlations, so this is exact: U(i, j) = 0 for i < k, D(i) = var[i].
 * Used on re-alignment (the attitude and frame states are lost, the sensor
 * parameters are not). Errors (factor unchanged): SC_E_ARG (NULL, var <= 0),
 * SC_E_DIM (k outside 1..n), SC_E_NAN (non-finite var). Cost: k n.
 */
sc_status_t sc_ud_reset_leading(sc_ud_t *ud, int k, const sc_real_t *var);

/*
 * sc_ud_cov_leading: the leading k x k block of P (row-major into P,
 * k*k reals), k = 1 or 2: the tilt states' covariance that the filter's
 * second-order terms need. Errors: SC_E_ARG (NULL), SC_E_DIM (k outside
 * 1..min(2, n)). Cost: 3 n multiply-adds.
 */
sc_status_t sc_ud_cov_leading(const sc_ud_t *ud, int k, sc_real_t *P);

/*
 * sc_ud_transform_leading: P := T P T^T with T = [[A, 0], [0, I]], A k x k
 * (row-major), k = 1 or 2 (closed form): a linear change of the first k states
 * only (e.g. turning two of them by a known angle). With U partitioned as
 * in the structured time update, T U = [[A Ua, A Uab], [0, Ub]], so Ub and
 * Db stay, the cross block becomes A Uab and only the k x k block
 * A Ua Da Ua^T A^T is re-factored. Exact. Errors (factor unchanged):
 * SC_E_ARG (NULL), SC_E_DIM (k), SC_E_NAN (non-finite A or leading block),
 * SC_E_NOT_POSDEF (A singular); a cross block that overflows to +-inf
 * (impossible for finite factors and a rotation) leaves the factor INVALID,
 * like the rank-one updates. Cost: k^2 (n - k) multiply-adds plus a few:
 * about 170 for k = 2, n = 41.
 */
sc_status_t sc_ud_transform_leading(sc_ud_t *ud, int k, const sc_real_t *A);

#endif /* SC_UD_H */

/*
 * ref_dense.h - dense double-precision reference linear algebra for tests
 * and benchmarks (test support only; never linked into the library).
 *
 * Everything here is deliberately the textbook formula in double, so that a
 * test can compare an optimised or factorised sc_real_t routine against it:
 *   - covariance propagation P' = Phi P Phi^T + G diag(q) G^T,
 *   - the Joseph-form scalar measurement update,
 *   - Cholesky, dense U-D factorisation, a symmetric eigen-solver (cyclic
 *     Jacobi), condition numbers,
 *   - random SPD matrices with a chosen condition number,
 *   - double-double dot products / quadratic forms for quantities that
 *     plain double loses to cancellation,
 *   - a small deterministic PRNG (splitmix64; same numbers on every host).
 *
 * Accuracy of the reference itself: a dense update in double has an
 * absolute error of a few eps ||P_prior||. Compare posteriors relative to
 * ||P_prior|| (not to a nearly singular ||P_post||), and evaluate a variance
 * along a direction the filter has pinned (h P h^T << ||P||) with
 * ref_quad_form or from factors, never with a plain double sum: in
 * test_ud.c's stress case the double Joseph reference is off by ~1e-4
 * relative along such directions, while a double U-D filter is right to 1e-15.
 *
 * Conventions: every matrix is a flat row-major double array, A[i*cols + j];
 * dimensions are passed explicitly (int, >= 1); outputs may NOT alias inputs
 * unless a function says so. Functions that need scratch space allocate it
 * with calloc (tests only) and abort() if that fails. Cost is O(n^3) for the
 * matrix functions; fine for n up to a few hundred.
 */
#ifndef REF_DENSE_H
#define REF_DENSE_H

#include <stdint.h>

/* ---- deterministic PRNG ------------------------------------------------ */

/* splitmix64 state. Seed it with ref_rng_seed; copy it to fork a stream. */
typedef struct {
    uint64_t s;
} ref_rng_t;

void ref_rng_seed(ref_rng_t *g, uint64_t seed);
/* Next 64 random bits. */
uint64_t ref_rng_u64(ref_rng_t *g);
/* Uniform in [0, 1) with 53 random bits. */
double ref_rng_uniform(ref_rng_t *g);
/* Uniform in [lo, hi). */
double ref_rng_range(ref_rng_t *g, double lo, double hi);
/* Standard normal (Box-Muller, no cached second value: every call uses two
 * uniforms, so a stream's values do not depend on call parity). */
double ref_rng_normal(ref_rng_t *g);
/* Fills a[0..len-1] with independent N(0, sigma^2) values. */
void ref_rng_normal_vec(ref_rng_t *g, int len, double sigma, double *a);

/* ---- basic dense operations -------------------------------------------- */

/* A = I (n x n). */
void ref_identity(int n, double *A);
/* C = A B; A is rows x inner, B is inner x cols, C is rows x cols. */
void ref_mat_mul(int rows, int inner, int cols, const double *A, const double *B, double *C);
/* C = A B^T; A is rows x inner, B is cols x inner, C is rows x cols. */
void ref_mat_mul_bt(int rows, int inner, int cols, const double *A, const double *B, double *C);
/* At = A^T; A is rows x cols. */
void ref_transpose(int rows, int cols, const double *A, double *At);
/* A = (A + A^T) / 2 in place (n x n). */
void ref_symmetrize(int n, double *A);
/* Frobenius norm of a rows x cols matrix. */
double ref_norm_fro(int rows, int cols, const double *A);
/* ||A - B||_F / ||B||_F (B is the reference; returns ||A - B||_F when
 * ||B||_F == 0). */
double ref_rel_err_fro(int rows, int cols, const double *A, const double *B);
/* max_ij |A_ij - B_ij| / max_ij |B_ij| (same convention for zero B). */
double ref_rel_err_max(int rows, int cols, const double *A, const double *B);

/* ---- accurate sums (double-double, error-free transformations) ----------- */

/* sum_k a[k] b[k] computed in double-double arithmetic (TwoSum/TwoProduct,
 * Ogita-Rump-Oishi "Dot2") and rounded once: as accurate as if computed in
 * twice the precision, so even a result with heavy cancellation is correct
 * to about eps relative plus eps^2 sum |a_k b_k|. Needs IEEE double without
 * FMA contraction of the splitting (the -std=c99 default of GCC). */
double ref_dot_accurate(int len, const double *a, const double *b);

/* h^T P h for a dense n x n P, in double-double arithmetic (see above): use
 * it for a variance along a direction that P has almost pinned, where the
 * plain double sum loses everything to cancellation. */
double ref_quad_form(int n, const double *P, const double *h);

/* ---- Kalman filter reference formulas ---------------------------------- */

/* Pout = Phi P Phi^T + G diag(q) G^T. Phi, P, Pout are n x n, G is n x r
 * (r may be 0, then G and q may be NULL). Pout may alias P. The result is
 * symmetrised. */
void ref_cov_propagate(int n, int r, const double *Phi, const double *P,
                       const double *G, const double *q, double *Pout);

/* Joseph-form scalar update for z = h x + v, var(v) = r > 0:
 *   s = h P h^T + r,  K = P h^T / s,
 *   Pout = (I - K h) P (I - K h)^T + K r K^T.
 * P, Pout are n x n (Pout may alias P); h has n elements. K (n, may be
 * NULL) receives the gain, *s_out (may be NULL) the innovation variance. */
void ref_joseph_update(int n, const double *P, const double *h, double r,
                       double *Pout, double *K, double *s_out);

/* ---- factorisations, eigenvalues, condition ---------------------------- */

/* Cholesky A = L L^T of a symmetric n x n A (only the lower triangle is
 * read); L is n x n lower triangular (upper part zeroed). Returns 0 on
 * success, or k + 1 if pivot k was <= 0 or not finite (A not numerically
 * SPD); L is then incomplete. L may be NULL (test for SPD only). */
int ref_cholesky(int n, const double *A, double *L);

/* U-D factorisation A = U D U^T of a symmetric n x n A (only the upper
 * triangle is read): U dense n x n unit upper triangular (lower part
 * zeroed), D n positive pivots. Returns 0 on success or k + 1 if pivot k
 * was <= 0 or not finite. Use it to build exact factors of a chosen P. */
int ref_ud_factor(int n, const double *A, double *U, double *D);

/* A = U D U^T (n x n) from a dense unit upper triangular U and D. */
void ref_ud_to_cov(int n, const double *U, const double *D, double *A);

/* Eigenvalues of a symmetric n x n A (only (A + A^T)/2 is used) by cyclic
 * Jacobi, sorted ascending into eig[0..n-1]. Accurate to about
 * n * eps * ||A||_2 absolutely. Returns the number of sweeps (>= 0), or -1
 * if it did not converge in 100 sweeps (eig then holds the diagonal reached). */
int ref_sym_eig(int n, const double *A, double *eig);

/* Spectral condition number lambda_max / lambda_min of a symmetric A;
 * +inf if lambda_min <= 0. */
double ref_cond_spd(int n, const double *A);

/* ---- random test problems ---------------------------------------------- */

/* Q (n x n) random orthogonal (Haar-distributed: QR of a Gaussian matrix
 * with the sign of R's diagonal fixed). */
void ref_random_orthogonal(ref_rng_t *g, int n, double *Q);

/* P (n x n) = scale * Q diag(lambda) Q^T, Q random orthogonal and lambda
 * log-spaced from 1 down to 1/cond (cond >= 1; for n == 1, P = scale).
 * The spectral condition number of P is cond up to rounding
 * (about cond * n * eps). */
void ref_random_spd(ref_rng_t *g, int n, double cond, double scale, double *P);

#endif /* REF_DENSE_H */

/* ref_dense.c - dense double reference formulas for tests (see ref_dense.h). */
#include "ref_dense.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Zeroed scratch of count doubles; aborts if out of memory (tests only). */
static double *dalloc(int count)
{
    double *p = (double *)calloc((size_t)(count > 0 ? count : 1), sizeof(double));
    if (p == NULL) {
        abort();
    }
    return p;
}

/* ---- PRNG ---------------------------------------------------------------- */

void ref_rng_seed(ref_rng_t *g, uint64_t seed)
{
    g->s = seed;
}

uint64_t ref_rng_u64(ref_rng_t *g)
{
    uint64_t z = (g->s += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

double ref_rng_uniform(ref_rng_t *g)
{
    return (double)(ref_rng_u64(g) >> 11) * (1.0 / 9007199254740992.0);
}

double ref_rng_range(ref_rng_t *g, double lo, double hi)
{
    return lo + (hi - lo) * ref_rng_uniform(g);
}

double ref_rng_normal(ref_rng_t *g)
{
    const double two_pi = 6.283185307179586476925286766559;
    double u1 = ref_rng_uniform(g);
    double u2 = ref_rng_uniform(g);
    if (u1 < 1e-300) {
        u1 = 1e-300;
    }
    return sqrt(-2.0 * log(u1)) * cos(two_pi * u2);
}

void ref_rng_normal_vec(ref_rng_t *g, int len, double sigma, double *a)
{
    int i;
    for (i = 0; i < len; i++) {
        a[i] = sigma * ref_rng_normal(g);
    }
}

/* ---- basic operations ------------------------------------------------------ */

void ref_identity(int n, double *A)
{
    int i;
    memset(A, 0, (size_t)n * (size_t)n * sizeof(double));
    for (i = 0; i < n; i++) {
        A[i * n + i] = 1.0;
    }
}

void ref_mat_mul(int rows, int inner, int cols, const double *A, const double *B, double *C)
{
    int i, j, k;
    for (i = 0; i < rows; i++) {
        for (j = 0; j < cols; j++) {
            double s = 0.0;
            for (k = 0; k < inner; k++) {
                s += A[i * inner + k] * B[k * cols + j];
            }
            C[i * cols + j] = s;
        }
    }
}

void ref_mat_mul_bt(int rows, int inner, int cols, const double *A, const double *B, double *C)
{
    int i, j, k;
    for (i = 0; i < rows; i++) {
        for (j = 0; j < cols; j++) {
            double s = 0.0;
            for (k = 0; k < inner; k++) {
                s += A[i * inner + k] * B[j * inner + k];
            }
            C[i * cols + j] = s;
        }
    }
}

void ref_transpose(int rows, int cols, const double *A, double *At)
{
    int i, j;
    for (i = 0; i < rows; i++) {
        for (j = 0; j < cols; j++) {
            At[j * rows + i] = A[i * cols + j];
        }
    }
}

void ref_symmetrize(int n, double *A)
{
    int i, j;
    for (i = 0; i < n; i++) {
        for (j = i + 1; j < n; j++) {
            double m = 0.5 * (A[i * n + j] + A[j * n + i]);
            A[i * n + j] = m;
            A[j * n + i] = m;
        }
    }
}

double ref_norm_fro(int rows, int cols, const double *A)
{
    double s = 0.0;
    int k;
    for (k = 0; k < rows * cols; k++) {
        s += A[k] * A[k];
    }
    return sqrt(s);
}

double ref_rel_err_fro(int rows, int cols, const double *A, const double *B)
{
    double e = 0.0, b = 0.0;
    int k;
    for (k = 0; k < rows * cols; k++) {
        double d = A[k] - B[k];
        e += d * d;
        b += B[k] * B[k];
    }
    return b > 0.0 ? sqrt(e / b) : sqrt(e);
}

double ref_rel_err_max(int rows, int cols, const double *A, const double *B)
{
    double e = 0.0, b = 0.0;
    int k;
    for (k = 0; k < rows * cols; k++) {
        double d = fabs(A[k] - B[k]);
        if (!(d <= e)) {
            e = d; /* also propagates NaN */
        }
        if (fabs(B[k]) > b) {
            b = fabs(B[k]);
        }
    }
    return b > 0.0 ? e / b : e;
}

/* ---- double-double helpers -------------------------------------------- */

/* s + e == a + b exactly (Knuth). */
static void two_sum(double a, double b, double *s, double *e)
{
    volatile double x = a + b; /* volatile: no reassociation, no extended precision */
    double z = x - a;
    *s = x;
    *e = (a - (x - z)) + (b - z);
}

/* p + e == a * b exactly (Dekker/Veltkamp split, no FMA needed). */
static void two_prod(double a, double b, double *p, double *e)
{
    const double split = 134217729.0; /* 2^27 + 1 */
    volatile double x = a * b;
    volatile double ca = split * a, cb = split * b;
    double ah = ca - (ca - a), al = a - ah;
    double bh = cb - (cb - b), bl = b - bh;
    *p = x;
    *e = ((ah * bh - x) + ah * bl + al * bh) + al * bl;
}

typedef struct {
    double hi, lo;
} dd_acc_t;

static void dd_add_prod(dd_acc_t *acc, double a, double b)
{
    double p, pe, s, se;
    two_prod(a, b, &p, &pe);
    two_sum(acc->hi, p, &s, &se);
    acc->hi = s;
    acc->lo += se + pe;
}

double ref_dot_accurate(int len, const double *a, const double *b)
{
    dd_acc_t acc = {0.0, 0.0};
    int k;
    for (k = 0; k < len; k++) {
        dd_add_prod(&acc, a[k], b[k]);
    }
    return acc.hi + acc.lo;
}

double ref_quad_form(int n, const double *P, const double *h)
{
    dd_acc_t acc = {0.0, 0.0};
    int i, j;
    for (i = 0; i < n; i++) {
        for (j = 0; j < n; j++) {
            /* h_i P_ij h_j = (p + pe) h_j with p + pe == h_i P_ij exactly */
            double p, pe;
            two_prod(h[i], P[i * n + j], &p, &pe);
            dd_add_prod(&acc, p, h[j]);
            dd_add_prod(&acc, pe, h[j]);
        }
    }
    return acc.hi + acc.lo;
}

/* ---- Kalman filter formulas --------------------------------------------- */

void ref_cov_propagate(int n, int r, const double *Phi, const double *P,
                       const double *G, const double *q, double *Pout)
{
    double *T = dalloc(n * n);
    double *R = dalloc(n * n);
    int i, j, k;
    ref_mat_mul(n, n, n, Phi, P, T);     /* T = Phi P */
    ref_mat_mul_bt(n, n, n, T, Phi, R);  /* R = Phi P Phi^T */
    for (i = 0; i < n; i++) {
        for (j = 0; j < n; j++) {
            double s = 0.0;
            for (k = 0; k < r; k++) {
                s += G[i * r + k] * q[k] * G[j * r + k];
            }
            R[i * n + j] += s;
        }
    }
    ref_symmetrize(n, R);
    memcpy(Pout, R, (size_t)n * (size_t)n * sizeof(double));
    free(T);
    free(R);
}

void ref_joseph_update(int n, const double *P, const double *h, double r,
                       double *Pout, double *K, double *s_out)
{
    double *Ph = dalloc(n);
    double *k = dalloc(n);
    double *IKH = dalloc(n * n);
    double *T = dalloc(n * n);
    double *R = dalloc(n * n);
    double s = r;
    int i, j;
    for (i = 0; i < n; i++) {
        double a = 0.0;
        for (j = 0; j < n; j++) {
            a += P[i * n + j] * h[j];
        }
        Ph[i] = a;
    }
    for (i = 0; i < n; i++) {
        s += h[i] * Ph[i];
    }
    for (i = 0; i < n; i++) {
        k[i] = Ph[i] / s;
    }
    for (i = 0; i < n; i++) {
        for (j = 0; j < n; j++) {
            IKH[i * n + j] = (i == j ? 1.0 : 0.0) - k[i] * h[j];
        }
    }
    ref_mat_mul(n, n, n, IKH, P, T);
    ref_mat_mul_bt(n, n, n, T, IKH, R);
    for (i = 0; i < n; i++) {
        for (j = 0; j < n; j++) {
            R[i * n + j] += k[i] * r * k[j];
        }
    }
    ref_symmetrize(n, R);
    memcpy(Pout, R, (size_t)n * (size_t)n * sizeof(double));
    if (K != NULL) {
        memcpy(K, k, (size_t)n * sizeof(double));
    }
    if (s_out != NULL) {
        *s_out = s;
    }
    free(Ph);
    free(k);
    free(IKH);
    free(T);
    free(R);
}

/* ---- factorisations ----------------------------------------------------- */

int ref_cholesky(int n, const double *A, double *L)
{
    double *W = dalloc(n * n);
    int i, j, k, rc = 0;
    memset(W, 0, (size_t)n * (size_t)n * sizeof(double));
    for (j = 0; j < n && rc == 0; j++) {
        double d = A[j * n + j];
        for (k = 0; k < j; k++) {
            d -= W[j * n + k] * W[j * n + k];
        }
        if (!(d > 0.0) || !isfinite(d)) {
            rc = j + 1;
            break;
        }
        d = sqrt(d);
        W[j * n + j] = d;
        for (i = j + 1; i < n; i++) {
            double s = A[i * n + j];
            for (k = 0; k < j; k++) {
                s -= W[i * n + k] * W[j * n + k];
            }
            W[i * n + j] = s / d;
        }
    }
    if (L != NULL) {
        memcpy(L, W, (size_t)n * (size_t)n * sizeof(double));
    }
    free(W);
    return rc;
}

int ref_ud_factor(int n, const double *A, double *U, double *D)
{
    double *W = dalloc(n * n);
    int i, j, k;
    for (i = 0; i < n; i++) {
        for (j = 0; j < n; j++) {
            W[i * n + j] = j >= i ? A[i * n + j] : 0.0;
        }
    }
    /* Column j = n-1 .. 0: D_j = W_jj, U_kj = W_kj / D_j, then remove
     * D_j u_j u_j^T from the leading j x j block (upper part of W). */
    for (j = n - 1; j >= 0; j--) {
        double dj = W[j * n + j];
        if (!(dj > 0.0) || !isfinite(dj)) {
            free(W);
            return j + 1;
        }
        D[j] = dj;
        for (k = 0; k < j; k++) {
            W[k * n + j] /= dj;
        }
        for (k = 0; k < j; k++) {
            for (i = 0; i <= k; i++) {
                W[i * n + k] -= dj * W[i * n + j] * W[k * n + j];
            }
        }
    }
    for (i = 0; i < n; i++) {
        for (j = 0; j < n; j++) {
            U[i * n + j] = j > i ? W[i * n + j] : (i == j ? 1.0 : 0.0);
        }
    }
    free(W);
    return 0;
}

void ref_ud_to_cov(int n, const double *U, const double *D, double *A)
{
    int i, j, k;
    for (i = 0; i < n; i++) {
        for (k = i; k < n; k++) {
            double s = 0.0;
            for (j = k; j < n; j++) {
                s += U[i * n + j] * D[j] * U[k * n + j];
            }
            A[i * n + k] = s;
            A[k * n + i] = s;
        }
    }
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int ref_sym_eig(int n, const double *A, double *eig)
{
    double *S = dalloc(n * n);
    int i, j, k, sweep, result = -1;
    for (i = 0; i < n; i++) {
        for (j = 0; j < n; j++) {
            S[i * n + j] = 0.5 * (A[i * n + j] + A[j * n + i]);
        }
    }
    for (sweep = 0; sweep < 100; sweep++) {
        double off = 0.0, diag = 0.0;
        for (i = 0; i < n; i++) {
            diag += S[i * n + i] * S[i * n + i];
            for (j = i + 1; j < n; j++) {
                off += S[i * n + j] * S[i * n + j];
            }
        }
        if (off <= 1e-32 * diag || off == 0.0) {
            result = sweep;
            break;
        }
        for (i = 0; i < n - 1; i++) {
            for (j = i + 1; j < n; j++) {
                double apq = S[i * n + j], app, aqq, theta, t, c, s;
                if (apq == 0.0) {
                    continue;
                }
                app = S[i * n + i];
                aqq = S[j * n + j];
                theta = (aqq - app) / (2.0 * apq);
                t = (theta >= 0.0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1.0));
                c = 1.0 / sqrt(t * t + 1.0);
                s = t * c;
                for (k = 0; k < n; k++) { /* columns i, j */
                    double ski = S[k * n + i], skj = S[k * n + j];
                    S[k * n + i] = c * ski - s * skj;
                    S[k * n + j] = s * ski + c * skj;
                }
                for (k = 0; k < n; k++) { /* rows i, j */
                    double sik = S[i * n + k], sjk = S[j * n + k];
                    S[i * n + k] = c * sik - s * sjk;
                    S[j * n + k] = s * sik + c * sjk;
                }
            }
        }
    }
    for (i = 0; i < n; i++) {
        eig[i] = S[i * n + i];
    }
    qsort(eig, (size_t)n, sizeof(double), cmp_double);
    free(S);
    return result;
}

double ref_cond_spd(int n, const double *A)
{
    double *e = dalloc(n);
    double c;
    ref_sym_eig(n, A, e);
    c = e[0] > 0.0 ? e[n - 1] / e[0] : INFINITY;
    free(e);
    return c;
}

/* ---- random problems ------------------------------------------------------ */

void ref_random_orthogonal(ref_rng_t *g, int n, double *Q)
{
    /* Householder QR of a Gaussian matrix; Q = H_0 H_1 ... H_{n-2} with the
     * signs chosen so that diag(R) > 0 (Haar measure). */
    double *A = dalloc(n * n);
    double *v = dalloc(n);
    double *sgn = dalloc(n);
    int i, j, k;
    ref_rng_normal_vec(g, n * n, 1.0, A);
    ref_identity(n, Q);
    for (k = 0; k < n; k++) {
        double alpha = 0.0, vnorm2 = 0.0;
        for (i = k; i < n; i++) {
            alpha += A[i * n + k] * A[i * n + k];
        }
        alpha = sqrt(alpha);
        if (A[k * n + k] > 0.0) {
            alpha = -alpha;
        }
        /* R_kk = alpha; the Haar sign fix multiplies column k of Q by
         * sign(alpha) at the end. */
        sgn[k] = alpha < 0.0 ? -1.0 : 1.0;
        for (i = 0; i < n; i++) {
            v[i] = i < k ? 0.0 : A[i * n + k];
        }
        v[k] -= alpha;
        for (i = k; i < n; i++) {
            vnorm2 += v[i] * v[i];
        }
        if (vnorm2 == 0.0) {
            continue;
        }
        for (j = k; j < n; j++) { /* A = (I - 2 v v^T / |v|^2) A */
            double s = 0.0;
            for (i = k; i < n; i++) {
                s += v[i] * A[i * n + j];
            }
            s *= 2.0 / vnorm2;
            for (i = k; i < n; i++) {
                A[i * n + j] -= s * v[i];
            }
        }
        for (i = 0; i < n; i++) { /* Q = Q (I - 2 v v^T / |v|^2) */
            double s = 0.0;
            for (j = k; j < n; j++) {
                s += Q[i * n + j] * v[j];
            }
            s *= 2.0 / vnorm2;
            for (j = k; j < n; j++) {
                Q[i * n + j] -= s * v[j];
            }
        }
    }
    for (i = 0; i < n; i++) {
        for (j = 0; j < n; j++) {
            Q[i * n + j] *= sgn[j];
        }
    }
    free(A);
    free(v);
    free(sgn);
}

void ref_random_spd(ref_rng_t *g, int n, double cond, double scale, double *P)
{
    double *Q = dalloc(n * n);
    double *lam = dalloc(n);
    int i, j, k;
    if (cond < 1.0) {
        cond = 1.0;
    }
    ref_random_orthogonal(g, n, Q);
    for (k = 0; k < n; k++) {
        lam[k] = n == 1 ? 1.0 : pow(cond, -(double)k / (double)(n - 1));
    }
    for (i = 0; i < n; i++) {
        for (j = i; j < n; j++) {
            double s = 0.0;
            for (k = 0; k < n; k++) {
                s += Q[i * n + k] * lam[k] * Q[j * n + k];
            }
            P[i * n + j] = scale * s;
            P[j * n + i] = scale * s;
        }
    }
    free(Q);
    free(lam);
}

/*
 * bench_ud.c - instruction counts of the U-D filter kernels for the
 * calibration's shape (n = 39 states, m = 3 attitude rows, r = 3 noise
 * inputs), against the dense Thornton update and a naive dense
 * conventional covariance filter. Counted by callgrind, never timed.
 *
 * Protocol shared by every bench/bench_*.c (scripts/bench.sh drives it):
 *   bench_x --list       one line per kernel, tab-separated:
 *                        name, baseline kernel or "-", goal or "-", description
 *                        (goal G: the kernel must be >= G times cheaper than
 *                        its baseline)
 *   bench_x NAME K       runs kernel NAME K times; callgrind collection is
 *                        toggled on around each call only (the setup and the
 *                        restoring of the inputs between calls are not
 *                        counted). Run under
 *                        valgrind --tool=callgrind --collect-atstart=no.
 * Every call starts from the same inputs, so each of the K calls costs the
 * same; bench.sh divides the total by K.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "sc_ud.h"
#include "ref_dense.h"

#if defined(__has_include)
#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#define HAVE_CALLGRIND 1
#endif
#endif
#ifndef HAVE_CALLGRIND
/* Without the header the counts come out as zero and bench.sh says why. */
#define CALLGRIND_TOGGLE_COLLECT
#endif

#define N 39
#define M 3
#define R 3
#define NMEAS 3

#if N > SC_UD_NMAX || M > SC_UD_MMAX || R > SC_UD_RMAX
#error "bench_ud needs SC_UD_NMAX >= 39, SC_UD_MMAX >= 3, SC_UD_RMAX >= 3"
#endif

/* Inputs (set up once) and the state every call starts from. */
static sc_ud_t ud0, ud;
static sc_real_t x0[N], x[N];
static sc_real_t phi[N * N], phi_top[M * N], G[N * R], Ga[M * R], q[R];
static sc_real_t h[NMEAS][N], z[NMEAS], rvar[NMEAS];
static sc_real_t P0[N * N], P[N * N];
static sc_ud_dense_ws_t dws;
static sc_ud_struct_ws_t sws;
static volatile int sink;

static void setup(void)
{
    static double Pd[N * N], U[N * N], D[N];
    ref_rng_t g;
    int i, j;
    ref_rng_seed(&g, 2024);
    ref_random_spd(&g, N, 1e4, 1.0, Pd);
    if (ref_ud_factor(N, Pd, U, D) != 0) {
        abort();
    }
    memset(&ud0, 0, sizeof ud0);
    ud0.n = N;
    for (j = 0; j < N; j++) {
        for (i = 0; i < j; i++) {
            ud0.u[SC_UD_IDX(i, j)] = (sc_real_t)U[i * N + j];
        }
        ud0.d[j] = (sc_real_t)D[j];
    }
    if (sc_ud_to_cov(&ud0, P0) != SC_OK) {
        abort();
    }
    /* Phi = [[A, B], [0, I]]: A near identity, B dense and small */
    for (i = 0; i < M; i++) {
        for (j = 0; j < N; j++) {
            phi_top[i * N + j] = (sc_real_t)((j == i ? 1.0 : 0.0) + (j < M ? 0.001 : 0.01) * ref_rng_normal(&g));
        }
    }
    for (i = 0; i < N; i++) {
        for (j = 0; j < N; j++) {
            phi[i * N + j] = i < M ? phi_top[i * N + j] : (sc_real_t)(i == j ? 1.0 : 0.0);
        }
    }
    memset(G, 0, sizeof G);
    for (i = 0; i < M; i++) {
        for (j = 0; j < R; j++) {
            Ga[i * R + j] = (sc_real_t)(0.01 * ref_rng_normal(&g));
            G[i * R + j] = Ga[i * R + j];
        }
    }
    for (j = 0; j < R; j++) {
        q[j] = (sc_real_t)ref_rng_range(&g, 0.5, 2.0);
    }
    for (i = 0; i < NMEAS; i++) {
        for (j = 0; j < N; j++) {
            h[i][j] = (sc_real_t)ref_rng_normal(&g);
        }
        z[i] = (sc_real_t)(0.1 * ref_rng_normal(&g));
        rvar[i] = (sc_real_t)0.5;
    }
    for (j = 0; j < N; j++) {
        x0[j] = (sc_real_t)(0.01 * ref_rng_normal(&g));
    }
}

static void restore(void)
{
    ud = ud0;
    memcpy(x, x0, sizeof x);
    memcpy(P, P0, sizeof P);
}

/* ---- naive dense conventional filter, in sc_real_t ----------------------- */

/* P := Phi P Phi^T + G diag(q) G^T, textbook triple loops. */
static void conv_propagate(void)
{
    static sc_real_t T[N * N];
    int i, j, k;
    for (i = 0; i < N; i++) {
        for (j = 0; j < N; j++) {
            sc_real_t s = 0;
            for (k = 0; k < N; k++) {
                s += phi[i * N + k] * P[k * N + j];
            }
            T[i * N + j] = s;
        }
    }
    for (i = 0; i < N; i++) {
        for (j = 0; j < N; j++) {
            sc_real_t s = 0;
            for (k = 0; k < N; k++) {
                s += T[i * N + k] * phi[j * N + k];
            }
            for (k = 0; k < R; k++) {
                s += G[i * R + k] * q[k] * G[j * R + k];
            }
            P[i * N + j] = s;
        }
    }
}

/* Conventional scalar update: K = P h / s, x += K nu, P -= K (P h)^T. */
static void conv_update(const sc_real_t *hv, sc_real_t zv, sc_real_t r)
{
    sc_real_t Ph[N], s = r, nu = zv, kf;
    int i, j;
    for (i = 0; i < N; i++) {
        sc_real_t a = 0;
        for (j = 0; j < N; j++) {
            a += P[i * N + j] * hv[j];
        }
        Ph[i] = a;
        s += hv[i] * a;
        nu -= hv[i] * x[i];
    }
    kf = 1 / s;
    for (i = 0; i < N; i++) {
        sc_real_t ki = Ph[i] * kf;
        x[i] += ki * nu;
        for (j = 0; j < N; j++) {
            P[i * N + j] -= ki * Ph[j];
        }
    }
}

/* ---- kernels --------------------------------------------------------------- */

static int k_thornton(void)
{
    return sc_ud_thornton(&ud, phi, R, G, q, &dws);
}

static int k_structured(void)
{
    return sc_ud_time_update_structured(&ud, M, phi_top, R, Ga, q, &sws);
}

static int k_bierman(void)
{
    return sc_ud_bierman_update(&ud, x, h[0], z[0], rvar[0], 0, NULL, NULL);
}

static int k_rank1(void)
{
    return sc_ud_rank1_update(&ud, (sc_real_t)0.01, h[0]);
}

static int k_add_diag(void)
{
    return sc_ud_add_diag(&ud, N - 1, (sc_real_t)0.01);
}

static int k_conventional(void)
{
    conv_propagate();
    conv_update(h[0], z[0], rvar[0]);
    return 0;
}

static int three_bierman(void)
{
    int i, st = 0;
    for (i = 0; i < NMEAS; i++) {
        st |= sc_ud_bierman_update(&ud, x, h[i], z[i], rvar[i], 0, NULL, NULL);
    }
    return st;
}

static int k_cycle_dense(void)
{
    return k_thornton() | three_bierman();
}

static int k_cycle_structured(void)
{
    return k_structured() | three_bierman();
}

static int k_cycle_conventional(void)
{
    int i;
    conv_propagate();
    for (i = 0; i < NMEAS; i++) {
        conv_update(h[i], z[i], rvar[i]);
    }
    return 0;
}

typedef struct {
    const char *name, *baseline, *goal, *desc;
    int (*fn)(void);
} kernel_t;

static const kernel_t kernels[] = {
    {"thornton_dense", "-", "-", "sc_ud_thornton, dense Phi (n x n), G n x r", k_thornton},
    {"structured", "thornton_dense", "50", "sc_ud_time_update_structured, Phi=[[A,B],[0,I]]", k_structured},
    {"bierman", "thornton_dense", "-", "one sc_ud_bierman_update (with state)", k_bierman},
    {"rank1", "thornton_dense", "-", "sc_ud_rank1_update, dense v", k_rank1},
    {"add_diag_last", "thornton_dense", "-", "sc_ud_add_diag, k = n-1", k_add_diag},
    {"conventional_dense", "thornton_dense", "-", "naive Phi P Phi'+GQG' + one P - K h P update", k_conventional},
    {"cycle_dense", "-", "-", "dense Thornton + 3 Bierman", k_cycle_dense},
    {"cycle_structured", "cycle_dense", "15", "structured + 3 Bierman", k_cycle_structured},
    {"cycle_conventional", "cycle_dense", "-", "naive propagate + 3 conventional updates", k_cycle_conventional},
};
#define NKERNELS ((int)(sizeof kernels / sizeof kernels[0]))

int main(int argc, char **argv)
{
    int i, k, calls;
    if (argc == 2 && strcmp(argv[1], "--list") == 0) {
        for (i = 0; i < NKERNELS; i++) {
            printf("%s\t%s\t%s\t%s (n=%d m=%d r=%d, %s)\n", kernels[i].name, kernels[i].baseline,
                   kernels[i].goal, kernels[i].desc, N, M, R, SC_REAL_NAME);
        }
        return 0;
    }
    if (argc != 3 || (calls = atoi(argv[2])) < 1) {
        fprintf(stderr, "usage: %s --list | %s KERNEL CALLS\n", argv[0], argv[0]);
        return 2;
    }
    for (i = 0; i < NKERNELS && strcmp(argv[1], kernels[i].name) != 0; i++) {
    }
    if (i == NKERNELS) {
        fprintf(stderr, "%s: unknown kernel '%s'\n", argv[0], argv[1]);
        return 2;
    }
    setup();
    for (k = 0; k < calls; k++) {
        int st;
        restore();
        CALLGRIND_TOGGLE_COLLECT;
        st = kernels[i].fn();
        CALLGRIND_TOGGLE_COLLECT;
        if (st != 0) {
            fprintf(stderr, "%s: kernel %s failed (%d)\n", argv[0], kernels[i].name, st);
            return 1;
        }
        sink = (int)(ud.d[0] > 0) + (int)(P[0] > 0);
    }
    return 0;
}

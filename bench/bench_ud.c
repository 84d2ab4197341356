/*
 * bench_ud.c - instruction counts of the U-D filter kernels for the
 * calibration's shape (n = 39 states, m = 3 attitude rows, r = 3 noise
 * inputs), against the dense Thornton update and a naive dense
 * conventional covariance filter. Counted by callgrind, never timed.
 *
 * The bench protocol: bench_harness.h (scripts/bench.sh drives it).
 */
#include <stdlib.h>
#include <string.h>
#include "sc_ud.h"
#include "ref_dense.h"
#include "bench_harness.h"

#define N 39
#define M 3
#define R 3
#define NMEAS 3
#include "bench_ud_inputs.h"

static sc_real_t P0[N * N], P[N * N];
static ref_rng_t g;

static sc_real_t draw(ud_input_t what)
{
    switch (what) {
    case UD_IN_A:
        return (sc_real_t)(0.001 * ref_rng_normal(&g));
    case UD_IN_B:
    case UD_IN_GA:
    case UD_IN_X:
        return (sc_real_t)(0.01 * ref_rng_normal(&g));
    case UD_IN_Q:
        return (sc_real_t)ref_rng_range(&g, 0.5, 2.0);
    case UD_IN_Z:
        return (sc_real_t)(0.1 * ref_rng_normal(&g));
    default:
        return (sc_real_t)ref_rng_normal(&g);
    }
}

static int setup(void)
{
    static double Pd[N * N], U[N * N], D[N];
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
    bench_ud_fill_inputs(draw);
    return 0;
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

static int k_cycle_conventional(void)
{
    int i;
    conv_propagate();
    for (i = 0; i < NMEAS; i++) {
        conv_update(h[i], z[i], rvar[i]);
    }
    return 0;
}

static const bench_kernel_t kernels[] = {
    {"thornton_dense", "-", "-", "sc_ud_thornton, dense Phi (n x n), G n x r",
     k_thornton, BENCH_RESTORE(restore)},
    {"structured", "thornton_dense", "-", "sc_ud_time_update_structured, Phi=[[A,B],[0,I]]",
     k_structured, BENCH_RESTORE(restore)},
    {"bierman", "thornton_dense", "-", "one sc_ud_bierman_update (with state)",
     k_bierman, BENCH_RESTORE(restore)},
    {"rank1", "thornton_dense", "-", "sc_ud_rank1_update, dense v",
     k_rank1, BENCH_RESTORE(restore)},
    {"add_diag_last", "thornton_dense", "-", "sc_ud_add_diag, k = n-1",
     k_add_diag, BENCH_RESTORE(restore)},
    {"conventional_dense", "thornton_dense", "-", "naive Phi P Phi'+GQG' + one P - K h P update",
     k_conventional, BENCH_RESTORE(restore)},
    {"cycle_dense", "-", "-", "dense Thornton + 3 Bierman", k_cycle_dense, BENCH_RESTORE(restore)},
    {"cycle_structured", "cycle_dense", "-", "structured + 3 Bierman",
     k_cycle_structured, BENCH_RESTORE(restore)},
    {"cycle_conventional", "cycle_dense", "-", "naive propagate + 3 conventional updates",
     k_cycle_conventional, BENCH_RESTORE(restore)},
};

int main(int argc, char **argv)
{
    char suffix[64];
    snprintf(suffix, sizeof suffix, "n=%d m=%d r=%d, %s", N, M, R, SC_REAL_NAME);
    return bench_main(argc, argv, kernels, (int)(sizeof kernels / sizeof kernels[0]), suffix, setup);
}

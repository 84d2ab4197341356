/*
 * bench_ud_inputs.h - the U-D kernels of the calibration's shape and their
 * inputs, shared by bench_ud.c (host) and bench_target.c (host and
 * Cortex-M4F); static definitions, one translation unit each. Before
 * including, define N (states), M (attitude rows), R (noise inputs) and
 * NMEAS (scalar updates per cycle) and include sc_ud.h.
 *
 * The inputs: ud0 (the bench fills it), Phi = [[A, B], [0, I]] with A (m x m)
 * near identity and B (m x (n - m)) dense and small, G = [Ga; 0], q,
 * NMEAS measurement rows h with z and r = 0.5, and a state x0; every value
 * is drawn by the bench's draw(what) in one fixed order
 * (bench_ud_fill_inputs), so a bench keeps its own distribution.
 */
#ifndef BENCH_UD_INPUTS_H
#define BENCH_UD_INPUTS_H

#if N > SC_UD_NMAX || M > SC_UD_MMAX || R > SC_UD_RMAX
#error "the U-D benches need SC_UD_NMAX >= N, SC_UD_MMAX >= M, SC_UD_RMAX >= R"
#endif

static sc_ud_t ud0, ud;
static sc_real_t x0[N], x[N];
static sc_real_t phi[N * N], phi_top[M * N], G[N * R], Ga[M * R], q[R];
static sc_real_t h[NMEAS][N], z[NMEAS], rvar[NMEAS];
static sc_ud_dense_ws_t dws;
static sc_ud_struct_ws_t sws;

/* What draw() is asked for. */
typedef enum {
    UD_IN_A = 0, /* an element of A off its identity (j < m) */
    UD_IN_B,     /* an element of B */
    UD_IN_GA,    /* an element of Ga */
    UD_IN_Q,     /* a noise variance */
    UD_IN_H,     /* an element of a measurement row */
    UD_IN_Z,     /* a measurement */
    UD_IN_X      /* an element of x0 */
} ud_input_t;

static void bench_ud_fill_inputs(sc_real_t (*draw)(ud_input_t what))
{
    int i, j;
    for (i = 0; i < M; i++) {
        for (j = 0; j < N; j++) {
            phi_top[i * N + j] = (j == i ? SC_R(1.0) : SC_R(0.0)) + draw(j < M ? UD_IN_A : UD_IN_B);
        }
    }
    for (i = 0; i < N; i++) {
        for (j = 0; j < N; j++) {
            phi[i * N + j] = i < M ? phi_top[i * N + j] : (i == j ? SC_R(1.0) : SC_R(0.0));
        }
    }
    memset(G, 0, sizeof G);
    for (i = 0; i < M; i++) {
        for (j = 0; j < R; j++) {
            Ga[i * R + j] = draw(UD_IN_GA);
            G[i * R + j] = Ga[i * R + j];
        }
    }
    for (j = 0; j < R; j++) {
        q[j] = draw(UD_IN_Q);
    }
    for (i = 0; i < NMEAS; i++) {
        for (j = 0; j < N; j++) {
            h[i][j] = draw(UD_IN_H);
        }
        z[i] = draw(UD_IN_Z);
        rvar[i] = SC_R(0.5);
    }
    for (j = 0; j < N; j++) {
        x0[j] = draw(UD_IN_X);
    }
}

/* ---- kernels: O(n^2 r) dense-free time update, O(n^2) per scalar update,
 * O(n^3) dense Thornton for comparison ------------------------------------- */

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

#endif /* BENCH_UD_INPUTS_H */

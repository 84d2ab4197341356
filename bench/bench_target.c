/*
 * bench_target.c - the firmware's per-call costs, counted the same way on
 * the host and on the Cortex-M4F target:
 *   imu_sample     sc_push_imu in steady state (running, table turning,
 *                  mid-interval): intake, compensation, strapdown, sums
 *   imu_close      the one sample in ten that closes the filter interval
 *                  (end of interval, feedback, next compensation)
 *   temperature    sc_push_temperature (six channels)
 *   filter_cycle   sc_step at the build's n (SC_N_STATES = 41): rows,
 *                  structured time update, three Bierman updates
 *   thornton_dense, structured, bierman, cycle_dense, cycle_structured:
 *                  the U-D kernels at the n = 39, m = 3, r = 3
 * The calibration kernels start from snapshots of a real run: the e2e
 * experiment (tests/target/e2e_plan.h), 30 s in, table turning. Every call
 * starts from the same state (restored, not counted).
 *
 * Host: the bench protocol of bench_ud.c (scripts/bench.sh drives it):
 *   bench_target --list | bench_target NAME K   (callgrind toggled around
 *   each call); the records come from the simulator in-process.
 * Target (bench_target_O2.elf / _Os.elf under QEMU -icount shift=0): the
 *   records come from DIR/e2e_stream.bin through semihosting; every kernel
 *   runs K times, and K restores alone are timed too, so
 *       instructions = 40 * (ticks(restore + kernel) - ticks(restore)) / K
 *   exactly up to 80 / K. Output: one line "BENCH<TAB>name<TAB>count" each.
 *   Command line: bench_target_O2.elf [DIR [K]] (default build/target 50).
 */
#include <string.h>
#include "sc_instance.h" /* the inspection header: looks inside sc_calib_t */
#include "sc_ud.h"
#include "../tests/target/e2e_format.h"

#if defined(__arm__)
#define BENCH_TARGET 1
#include <stdlib.h>
#include "port_m4.h"
#else
#define BENCH_TARGET 0
#include <stdio.h>
#include <stdlib.h>
#include "../tests/target/e2e_plan.h"
#if defined(__has_include)
#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#define HAVE_CALLGRIND 1
#endif
#endif
#ifndef HAVE_CALLGRIND
#define CALLGRIND_TOGGLE_COLLECT
#endif
#endif

#define N 39
#define M 3
#define R 3
#define NMEAS 3
#define SNAP_AFTER_US 30000000 /* 30 s into the run: the first rotation */

#if N > SC_UD_NMAX || M > SC_UD_MMAX || R > SC_UD_RMAX
#error "bench_target needs SC_UD_NMAX >= 39, SC_UD_MMAX >= 3, SC_UD_RMAX >= 3"
#endif

/* ---- records ------------------------------------------------------------ */

static e2e_header_t hdr;
#if BENCH_TARGET
#define STREAM_CAP (2u * 1024u * 1024u)
static uint8_t stream[STREAM_CAP] __attribute__((aligned(8)));
static uint32_t rec_next;

static int source_open(const char *dir)
{
    char path[200];
    long n, got = 0;
    int fd;
    if (strlen(dir) + 20 > sizeof path) {
        return -1;
    }
    strcpy(path, dir);
    strcat(path, "/e2e_stream.bin");
    fd = sc_m4_semi_open(path, SC_M4_OPEN_RB);
    if (fd < 0) {
        sc_m4_printf("bench_target: cannot open %s\n", path);
        return -1;
    }
    n = sc_m4_semi_flen(fd);
    if (n < (long)sizeof hdr || (uint32_t)n > STREAM_CAP) {
        (void)sc_m4_semi_close(fd);
        return -1;
    }
    while (got < n) {
        const long r = sc_m4_semi_read(fd, stream + got, 65536u);
        if (r <= 0) {
            break;
        }
        got += r;
    }
    (void)sc_m4_semi_close(fd);
    memcpy(&hdr, stream, sizeof hdr);
    if (got != n || hdr.magic != E2E_MAGIC || hdr.rec_size != sizeof(e2e_rec_t)
        || (long)sizeof hdr + (long)hdr.n_records * (long)sizeof(e2e_rec_t) != n) {
        sc_m4_printf("bench_target: %s is not an e2e stream\n", path);
        return -1;
    }
    rec_next = 0;
    return 0;
}

static int source_next(e2e_rec_t *r)
{
    if (rec_next >= hdr.n_records) {
        return 0;
    }
    memcpy(r, stream + sizeof hdr + (size_t)rec_next * sizeof *r, sizeof *r);
    rec_next++;
    return 1;
}
#else
static sc_sim_t sim;

static int source_open(const char *dir)
{
    sc_sim_config_t s;
    (void)dir;
    if (e2e_sim_config(&s, 1) != SC_OK || sc_sim_init(&sim, &s) != SC_OK) {
        return -1;
    }
    e2e_header_from_sim(&s, &hdr);
    return 0;
}

static int source_next(e2e_rec_t *r)
{
    sc_sim_event_t ev;
    while (sc_sim_next(&sim, &ev) == 1) {
        if (e2e_rec_from_event(&ev, r)) {
            return 1;
        }
    }
    return 0;
}
#endif

/* ---- calibration snapshots ------------------------------------------------ */

static sc_calib_t cal, snap_mid, snap_close, snap_step, snap_temp;
static e2e_rec_t rec_mid, rec_close, rec_temp;

static int setup_calib(const char *dir)
{
    sc_config_t cfg;
    e2e_rec_t r;
    int have = 0; /* bits: mid, close, step, temp */
    int64_t t0 = -1;
    if (source_open(dir) != 0 || e2e_config(&hdr, &cfg) != SC_OK || sc_init(&cal, &cfg) != SC_OK) {
        return -1;
    }
    while (have != 15 && source_next(&r)) {
        const int late = t0 >= 0 && r.utime - t0 >= SNAP_AFTER_US && sc_inspect(&cal)->phase == SC_PHASE_RUNNING;
        if (t0 < 0) {
            t0 = r.utime;
        }
        if (r.type == E2E_IMU) {
            const int64_t left = sc_inspect(&cal)->interval_start_us + sc_inspect(&cal)->cfg.filter_period_us - r.utime;
            if (late && !(have & 1) && left > 20000 && !sc_pending(&cal)) {
                snap_mid = cal;
                rec_mid = r;
                have |= 1;
            } else if (late && !(have & 2) && left <= 0 && !sc_pending(&cal)) {
                snap_close = cal;
                rec_close = r;
                have |= 2;
            }
            (void)sc_push_imu(&cal, r.utime, r.seq, r.a, r.b, r.status);
            if (sc_pending(&cal)) {
                if (late && (have & 2) && !(have & 4)) {
                    snap_step = cal;
                    have |= 4;
                }
                (void)sc_step(&cal);
            }
        } else {
            const int16_t tc[6] = {(int16_t)r.a[0], (int16_t)r.a[1], (int16_t)r.a[2],
                                   (int16_t)r.b[0], (int16_t)r.b[1], (int16_t)r.b[2]};
            if (late && !(have & 8)) {
                snap_temp = cal;
                rec_temp = r;
                have |= 8;
            }
            (void)sc_push_temperature(&cal, r.utime, tc, r.status);
        }
    }
    return have == 15 ? 0 : -1;
}

/* ---- U-D kernel inputs (same LCG on host and target) ---------------------- */

static sc_ud_t ud0, ud;
static sc_real_t x0[N], x[N];
static sc_real_t phi[N * N], phi_top[M * N], G[N * R], Ga[M * R], q[R];
static sc_real_t h[NMEAS][N], z[NMEAS], rvar[NMEAS];
static sc_ud_dense_ws_t dws;
static sc_ud_struct_ws_t sws;

static uint32_t lcg = 2024u;
static sc_real_t urand(void) /* uniform in [-0.5, 0.5) */
{
    lcg = lcg * 1664525u + 1013904223u;
    return (sc_real_t)(lcg >> 8) * (SC_R(1.0) / SC_R(16777216.0)) - SC_R(0.5);
}

static void setup_ud(void)
{
    int i, j;
    memset(&ud0, 0, sizeof ud0);
    ud0.n = N;
    for (j = 0; j < N; j++) {
        for (i = 0; i < j; i++) {
            ud0.u[SC_UD_IDX(i, j)] = SC_R(0.2) * urand();
        }
        ud0.d[j] = SC_R(1.0) + urand();
    }
    for (i = 0; i < M; i++) {
        for (j = 0; j < N; j++) {
            phi_top[i * N + j] = (j == i ? SC_R(1.0) : SC_R(0.0))
                                 + (j < M ? SC_R(0.002) : SC_R(0.02)) * urand();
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
            Ga[i * R + j] = SC_R(0.02) * urand();
            G[i * R + j] = Ga[i * R + j];
        }
    }
    for (j = 0; j < R; j++) {
        q[j] = SC_R(1.0) + urand();
    }
    for (i = 0; i < NMEAS; i++) {
        for (j = 0; j < N; j++) {
            h[i][j] = urand();
        }
        z[i] = SC_R(0.1) * urand();
        rvar[i] = SC_R(0.5);
    }
    for (j = 0; j < N; j++) {
        x0[j] = SC_R(0.01) * urand();
    }
}

/* ---- kernels --------------------------------------------------------------- */

static int three_bierman(void)
{
    int i, st = 0;
    for (i = 0; i < NMEAS; i++) {
        st |= sc_ud_bierman_update(&ud, x, h[i], z[i], rvar[i], 0, NULL, NULL);
    }
    return st;
}

static int k_imu_sample(void)
{
    return sc_push_imu(&cal, rec_mid.utime, rec_mid.seq, rec_mid.a, rec_mid.b, rec_mid.status);
}

static int k_imu_close(void)
{
    const int st = sc_push_imu(&cal, rec_close.utime, rec_close.seq, rec_close.a, rec_close.b,
                               rec_close.status);
    return st != SC_OK ? st : sc_pending(&cal) ? SC_OK : -100; /* it must close */
}

static int k_temperature(void)
{
    const int16_t tc[6] = {(int16_t)rec_temp.a[0], (int16_t)rec_temp.a[1], (int16_t)rec_temp.a[2],
                           (int16_t)rec_temp.b[0], (int16_t)rec_temp.b[1], (int16_t)rec_temp.b[2]};
    return sc_push_temperature(&cal, rec_temp.utime, tc, rec_temp.status);
}

static int k_filter_cycle(void)
{
    const uint32_t before = sc_inspect(&cal)->cnt.cycles;
    const int st = sc_step(&cal);
    return st != SC_OK ? st : sc_inspect(&cal)->cnt.cycles == before + 1u ? SC_OK : -100;
}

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

static int k_cycle_dense(void)
{
    return k_thornton() | three_bierman();
}

static int k_cycle_structured(void)
{
    return k_structured() | three_bierman();
}

static void restore_ud(void)
{
    ud = ud0;
    memcpy(x, x0, sizeof x);
}
static void restore_mid(void)
{
    cal = snap_mid;
}
static void restore_close(void)
{
    cal = snap_close;
}
static void restore_step(void)
{
    cal = snap_step;
}
static void restore_temp(void)
{
    cal = snap_temp;
}

typedef struct {
    const char *name, *baseline, *goal, *desc;
    int (*fn)(void);
    void (*restore)(void);
} kernel_t;

static const kernel_t kernels[] = {
    {"imu_sample", "-", "-", "sc_push_imu, running, mid-interval (n=41)", k_imu_sample, restore_mid},
    {"imu_close", "-", "-", "sc_push_imu closing an interval (n=41)", k_imu_close, restore_close},
    {"temperature", "-", "-", "sc_push_temperature, 6 channels", k_temperature, restore_temp},
    {"filter_cycle", "-", "-", "sc_step: rows + structured TU + 3 Bierman (n=41)", k_filter_cycle,
     restore_step},
    {"thornton_dense", "-", "-", "sc_ud_thornton, dense Phi (n=39 r=3)", k_thornton, restore_ud},
    {"structured", "thornton_dense", "-", "sc_ud_time_update_structured (n=39 m=3 r=3)",
     k_structured, restore_ud},
    {"bierman", "-", "-", "one sc_ud_bierman_update (n=39)", k_bierman, restore_ud},
    {"cycle_dense", "-", "-", "dense Thornton + 3 Bierman (n=39)", k_cycle_dense, restore_ud},
    {"cycle_structured", "cycle_dense", "-", "structured + 3 Bierman (n=39)", k_cycle_structured,
     restore_ud},
};
#define NKERNELS ((int)(sizeof kernels / sizeof kernels[0]))

static volatile int sink;

#if BENCH_TARGET
static uint32_t ticks_since(uint32_t a)
{
    return (a - sc_m4_systick_now()) & 0xFFFFFFu;
}

int main(void)
{
    static char cmd[256];
    const char *dir = "build/target";
    long calls = 50;
    char *p, *args[3] = {NULL, NULL, NULL};
    int i, na = 0;
    sc_m4_systick_start(0);
    if (sc_m4_semi_cmdline(cmd, sizeof cmd) == 0) {
        for (p = cmd; *p != '\0' && na < 3;) {
            while (*p == ' ') {
                *p++ = '\0';
            }
            if (*p == '\0') {
                break;
            }
            args[na++] = p;
            while (*p != '\0' && *p != ' ') {
                p++;
            }
        }
    }
    if (na > 1) {
        dir = args[1];
    }
    if (na > 2) {
        calls = strtol(args[2], NULL, 10);
        if (calls < 1 || calls > 1000) {
            calls = 50;
        }
    }
    setup_ud();
    if (setup_calib(dir) != 0) {
        sc_m4_printf("bench_target: setup failed\n");
        return 1;
    }
    sc_m4_printf("bench_target: %u records, %ld calls per kernel, sizeof(sc_calib_t) %u\n",
                 hdr.n_records, calls, (unsigned)sizeof(sc_calib_t));
    for (i = 0; i < NKERNELS; i++) {
        uint32_t a, t1, t0;
        long k;
        int st;
        kernels[i].restore();
        st = kernels[i].fn();
        if (st != 0) {
            sc_m4_printf("bench_target: kernel %s failed (%d)\n", kernels[i].name, st);
            return 1;
        }
        a = sc_m4_systick_now();
        for (k = 0; k < calls; k++) {
            kernels[i].restore();
            sink += kernels[i].fn();
        }
        t1 = ticks_since(a);
        a = sc_m4_systick_now();
        for (k = 0; k < calls; k++) {
            kernels[i].restore();
            sink += 0;
        }
        t0 = ticks_since(a);
        sc_m4_printf("BENCH\t%s\t%lu\t%s\n", kernels[i].name,
                     (unsigned long)(((uint64_t)(t1 - t0) * 40u + (uint64_t)calls / 2u)
                                     / (uint64_t)calls),
                     kernels[i].desc);
    }
    return 0;
}
#else
int main(int argc, char **argv)
{
    int i, k, calls;
    if (argc == 2 && strcmp(argv[1], "--list") == 0) {
        for (i = 0; i < NKERNELS; i++) {
            printf("%s\t%s\t%s\t%s (%s)\n", kernels[i].name, kernels[i].baseline, kernels[i].goal,
                   kernels[i].desc, SC_REAL_NAME);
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
    setup_ud();
    if (setup_calib(NULL) != 0) {
        fprintf(stderr, "%s: setup failed\n", argv[0]);
        return 1;
    }
    for (k = 0; k < calls; k++) {
        int st;
        kernels[i].restore();
        CALLGRIND_TOGGLE_COLLECT;
        st = kernels[i].fn();
        CALLGRIND_TOGGLE_COLLECT;
        if (st != 0) {
            fprintf(stderr, "%s: kernel %s failed (%d)\n", argv[0], kernels[i].name, st);
            return 1;
        }
        sink += st;
    }
    return 0;
}
#endif

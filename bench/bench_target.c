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
 * Host: the bench protocol of bench_harness.h (scripts/bench.sh drives it):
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
#endif
#include "bench_harness.h"

#define N 39
#define M 3
#define R 3
#define NMEAS 3
#define SNAP_AFTER_US 30000000 /* 30 s into the run: the first rotation */

#include "bench_ud_inputs.h"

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

static uint32_t lcg = 2024u;
static sc_real_t urand(void) /* uniform in [-0.5, 0.5) */
{
    lcg = lcg * 1664525u + 1013904223u;
    return (sc_real_t)(lcg >> 8) * (SC_R(1.0) / SC_R(16777216.0)) - SC_R(0.5);
}

static sc_real_t draw(ud_input_t what)
{
    switch (what) {
    case UD_IN_A:
        return SC_R(0.002) * urand();
    case UD_IN_B:
    case UD_IN_GA:
        return SC_R(0.02) * urand();
    case UD_IN_Q:
        return SC_R(1.0) + urand();
    case UD_IN_Z:
        return SC_R(0.1) * urand();
    case UD_IN_X:
        return SC_R(0.01) * urand();
    default:
        return urand();
    }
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
    bench_ud_fill_inputs(draw);
}

/* ---- kernels --------------------------------------------------------------- */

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

static void restore_ud(void)
{
    ud = ud0;
    memcpy(x, x0, sizeof x);
}

static const bench_kernel_t kernels[] = {
    {"imu_sample", "-", "-", "sc_push_imu, running, mid-interval (n=41)",
     k_imu_sample, BENCH_SNAPSHOT(snap_mid, cal)},
    {"imu_close", "-", "-", "sc_push_imu closing an interval (n=41)",
     k_imu_close, BENCH_SNAPSHOT(snap_close, cal)},
    {"temperature", "-", "-", "sc_push_temperature, 6 channels",
     k_temperature, BENCH_SNAPSHOT(snap_temp, cal)},
    {"filter_cycle", "-", "-", "sc_step: rows + structured TU + 3 Bierman (n=41)", k_filter_cycle,
     BENCH_SNAPSHOT(snap_step, cal)},
    {"thornton_dense", "-", "-", "sc_ud_thornton, dense Phi (n=39 r=3)",
     k_thornton, BENCH_RESTORE(restore_ud)},
    {"structured", "thornton_dense", "-", "sc_ud_time_update_structured (n=39 m=3 r=3)",
     k_structured, BENCH_RESTORE(restore_ud)},
    {"bierman", "-", "-", "one sc_ud_bierman_update (n=39)", k_bierman, BENCH_RESTORE(restore_ud)},
    {"cycle_dense", "-", "-", "dense Thornton + 3 Bierman (n=39)",
     k_cycle_dense, BENCH_RESTORE(restore_ud)},
    {"cycle_structured", "cycle_dense", "-", "structured + 3 Bierman (n=39)",
     k_cycle_structured, BENCH_RESTORE(restore_ud)},
};
#define NKERNELS ((int)(sizeof kernels / sizeof kernels[0]))

#if BENCH_TARGET
static volatile int sink;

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
        bench_restore(&kernels[i]);
        st = kernels[i].fn();
        if (st != 0) {
            sc_m4_printf("bench_target: kernel %s failed (%d)\n", kernels[i].name, st);
            return 1;
        }
        a = sc_m4_systick_now();
        for (k = 0; k < calls; k++) {
            bench_restore(&kernels[i]);
            sink += kernels[i].fn();
        }
        t1 = ticks_since(a);
        a = sc_m4_systick_now();
        for (k = 0; k < calls; k++) {
            bench_restore(&kernels[i]);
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
static int setup(void)
{
    setup_ud();
    return setup_calib(NULL);
}

int main(int argc, char **argv)
{
    return bench_main(argc, argv, kernels, NKERNELS, SC_REAL_NAME, setup);
}
#endif

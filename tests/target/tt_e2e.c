/*
 * tt_e2e.c - the end-to-end calibration on the target: the recorded stream
 * (gen_e2e.c, read through semihosting) through the float32 library with
 * the same driver loop as the host (e2e_feed), a checkpoint to the
 * emulated flash half-way with a restore into wiped memory, then the
 * result compared with the host float32 build's on the same input, stored
 * and loaded back as navigation mode would. Every library call of the run
 * is measured: instructions (SysTick under -icount shift=0) and stack
 * (painting), worst case and mean per kind of call.
 *
 * Tolerances (the host and the target execute the same C with the same
 * IEEE single-precision operations and no FMA contraction under -std=c99;
 * what differs is libm: sinf/cosf/atan2f/asinf of glibc against newlib):
 *   counters, phase, per-call return tallies: equal;
 *   each estimate: |target - host| <= 0.01 sigma (host's sigma);
 *   each sigma:    |target - host| <= 0.001 sigma.
 */
#include "tt.h"
#include "sc_store.h"
#include "sc_math.h"

#define E2E_CALL(kind, c, stmt)                                      \
    do {                                                             \
        const sc_phase_t before_ = sc_inspect(c)->phase;                     \
        uint32_t ins_, stack_;                                       \
        const uint32_t sp_ = tt_sp();                                \
        tt_paint(sp_);                                               \
        TT_INSNS(ins_, stmt);                                        \
        stack_ = tt_used(sp_);                                       \
        account((kind), (c), before_, ins_, stack_);                 \
    } while (0)
static void account(int kind, const sc_calib_t *c, sc_phase_t before, uint32_t ins,
                    uint32_t stack);
#include "e2e_format.h"

/* per kind of call: IMU (split below), step, temperature */
enum { K_IMU_ALIGN = 0, K_IMU_ALIGNED, K_IMU_RUN, K_IMU_CLOSE, K_STEP, K_TEMP, K_N };
static const char *const kname[K_N] = {
    "sc_push_imu (aligning)", "sc_push_imu (alignment done)", "sc_push_imu (running)",
    "sc_push_imu (closes interval)", "sc_step (filter cycle)", "sc_push_temperature"};
static uint32_t kmax_ins[K_N], kmax_stack[K_N], kcount[K_N];
static uint64_t ksum_ins[K_N];

static void account(int kind, const sc_calib_t *c, sc_phase_t before, uint32_t ins,
                    uint32_t stack)
{
    int k = kind == E2E_CALL_STEP ? K_STEP : kind == E2E_CALL_TEMP ? K_TEMP : K_IMU_RUN;
    if (kind == E2E_CALL_IMU) {
        if (before == SC_PHASE_WAIT_STATIC) {
            k = sc_inspect(c)->phase == SC_PHASE_RUNNING ? K_IMU_ALIGNED : K_IMU_ALIGN;
        } else if (sc_pending(c)) {
            k = K_IMU_CLOSE;
        }
    }
    kcount[k]++;
    ksum_ins[k] += ins;
    kmax_ins[k] = ins > kmax_ins[k] ? ins : kmax_ins[k];
    kmax_stack[k] = stack > kmax_stack[k] ? stack : kmax_stack[k];
}


#define STREAM_CAP (2u * 1024u * 1024u)
static uint8_t stream[STREAM_CAP] __attribute__((aligned(8)));
static e2e_ref_t ref;
static sc_calib_t cal;
static uint8_t scratch[sizeof(sc_calib_t) + 64] __attribute__((aligned(8)));
static sc_m4_flash_t flash;
static int have_input;
static const char *in_dir;

static long read_file(const char *dir, const char *name, void *buf, uint32_t cap)
{
    char path[200];
    long n, got = 0;
    int fd;
    if (strlen(dir) + strlen(name) + 2 > sizeof path) {
        return -1;
    }
    strcpy(path, dir);
    strcat(path, "/");
    strcat(path, name);
    fd = sc_m4_semi_open(path, SC_M4_OPEN_RB);
    if (fd < 0) {
        sc_m4_printf("    cannot open %s through semihosting\n", path);
        return -1;
    }
    n = sc_m4_semi_flen(fd);
    if (n < 0 || (uint32_t)n > cap) {
        sc_m4_printf("    %s: length %ld (capacity %u)\n", path, n, (unsigned)cap);
        (void)sc_m4_semi_close(fd);
        return -1;
    }
    while (got < n) {
        const uint32_t k = (uint32_t)(n - got) > 65536u ? 65536u : (uint32_t)(n - got);
        const long r = sc_m4_semi_read(fd, (uint8_t *)buf + got, k);
        if (r <= 0) {
            break;
        }
        got += r;
    }
    (void)sc_m4_semi_close(fd);
    return got == n ? n : -1;
}

static void test_e2e_input(void)
{
    const e2e_header_t *h = (const e2e_header_t *)stream;
    long n = read_file(in_dir, "e2e_stream.bin", stream, STREAM_CAP);
    TT_CHECK(n > (long)sizeof *h);
    if (n <= (long)sizeof *h) {
        return;
    }
    TT_EQ(h->magic, E2E_MAGIC);
    TT_EQ(h->version, E2E_VERSION);
    TT_EQ(h->rec_size, sizeof(e2e_rec_t));
    TT_EQ((long)sizeof *h + (long)h->n_records * (long)sizeof(e2e_rec_t), n);
    n = read_file(in_dir, "e2e_ref.bin", &ref, sizeof ref);
    TT_EQ(n, sizeof ref);
    TT_EQ(ref.magic, E2E_REF_MAGIC);
    TT_EQ(ref.ref_size, sizeof ref);
    TT_EQ(ref.n_params, SC_N_PARAMS);
    TT_EQ(ref.n_states, SC_N_STATES);
    have_input = tt_checks_failed == 0;
    if (have_input) {
        sc_m4_printf("    %u records (%u IMU at %s Hz, %u temperature), host float32 reference\n",
                     h->n_records, h->n_imu, tt_f(h->sample_rate_hz), h->n_temp);
    }
}

static void test_e2e_run_matches_host(void)
{
    static const sc_port_storage_geom_t geom = {128u * 1024u, 2048u, 8u};
    const e2e_header_t *h = (const e2e_header_t *)stream;
    const e2e_rec_t *recs = (const e2e_rec_t *)(stream + sizeof *h);
    sc_store_cfg_t ckr;
    e2e_tally_t tally;
    sc_config_t cfg;
    sc_result_t res;
    uint32_t i, ck_ins = 0, ld_ins = 0, ck_stack = 0, ld_stack = 0;
    float worst_v = 0.0f, worst_s = 0.0f;
    int worst_vi = 0, worst_si = 0, exact = 0;
    uint64_t t0;
    if (!have_input) {
        TT_CHECK(have_input);
        return;
    }
    TT_EQ(e2e_config(h, &cfg), SC_OK);
    TT_EQ(sc_init(&cal, &cfg), SC_OK);
    TT_EQ(sc_m4_flash_init(&flash, &geom, 1), SC_PORT_OK);
    TT_EQ(sc_port_store_config(&ckr, &flash, 16384, (uint32_t)sc_checkpoint_size() + 64u), SC_PORT_OK);
    memset(&tally, 0, sizeof tally);
    t0 = sc_m4_ticks();
    for (i = 0; i < h->n_records; i++) {
        e2e_feed(&cal, &recs[i], &tally);
        if (i == h->n_records / 2) {
            /* a reset half-way: checkpoint to flash, wipe, restore */
            sc_status_t st;
            TT_STACK(ck_stack, TT_INSNS(ck_ins, st = sc_store_save_checkpoint(&ckr, &cal, scratch,
                                                                             sizeof scratch)));
            TT_EQ(st, SC_OK);
            memset(&cal, 0xA5, sizeof cal);
            memset(scratch, 0, sizeof scratch);
            TT_STACK(ld_stack, TT_INSNS(ld_ins, st = sc_store_load_checkpoint(&ckr, &cal, scratch,
                                                                             sizeof scratch)));
            TT_EQ(st, SC_OK);
        }
    }
    sc_m4_printf("    run: %u records in %lu instructions (incl. measuring), checkpoint save %u "
                 "/ load %u instructions, stack %u / %u bytes\n",
                 h->n_records, (unsigned long)((sc_m4_ticks() - t0) * 40u), ck_ins, ld_ins,
                 ck_stack, ld_stack);
    TT_EQ(sc_get_result(&cal, &res), SC_OK);
    TT_EQ(res.phase, ref.phase);
    TT_EQ(res.counters.samples, ref.cnt.samples);
    TT_EQ(res.counters.used, ref.cnt.used);
    TT_EQ(res.counters.cycles, ref.cnt.cycles);
    TT_EQ(res.counters.meas_used, ref.cnt.meas_used);
    TT_EQ(res.counters.meas_rejected, ref.cnt.meas_rejected);
    TT_EQ(res.counters.numeric_errors, ref.cnt.numeric_errors);
    TT_EQ(res.counters.realignments, ref.cnt.realignments);
    TT_CHECK(memcmp(&res.counters, &ref.cnt, sizeof ref.cnt) == 0);
    TT_CHECK(memcmp(&tally, &ref.tally, sizeof tally) == 0);
    TT_CHECK(res.counters.cycles > 1000u);
    for (i = 0; i < SC_N_PARAMS; i++) {
        const float s = ref.sigma[i];
        const float dv = sc_fabs(res.value[i] - ref.value[i]) / s;
        const float ds = sc_fabs(res.sigma[i] - ref.sigma[i]) / s;
        exact += res.value[i] == ref.value[i] && res.sigma[i] == ref.sigma[i];
        if (dv > worst_v) {
            worst_v = dv;
            worst_vi = (int)i;
        }
        if (ds > worst_s) {
            worst_s = ds;
            worst_si = (int)i;
        }
        TT_CHECK(dv <= 0.01f);
        TT_CHECK(ds <= 0.001f);
    }
    sc_m4_printf("    target vs host float32: %d of %d parameters bit-identical; worst "
                 "|d value|/sigma %s (%s), worst |d sigma|/sigma %s (%s)\n",
                 exact, SC_N_PARAMS, tt_f(worst_v), res.name[worst_vi], tt_f(worst_s),
                 res.name[worst_si]);
    {
        /* the calibration did calibrate: errors against the simulator's truth */
        float ss = 0.0f;
        int n = 0;
        for (i = 0; i < SC_N_PARAMS; i++) {
            if (res.sigma[i] < 0.5f * res.sigma0[i]) {
                const float r = (res.value[i] - ref.truth[i]) / res.sigma[i];
                ss += r * r;
                n++;
            }
        }
        sc_m4_printf("    %d parameters with sigma < sigma0 / 2, RMS error/sigma %s\n", n,
                     tt_f(n > 0 ? sc_sqrt(ss / (float)n) : 0.0f));
        TT_CHECK(n >= 20);
        TT_CHECK(n > 0 && sc_sqrt(ss / (float)n) < 3.0f);
    }
}

/* What the firmware does at the end: store the result, and at the next
 * boot load it and compensate raw data with it. */
static void test_e2e_store_and_apply(void)
{
    sc_store_cfg_t rr;
    sc_store_result_t r, back;
    sc_real_t a[3], b[3], a2[3], b2[3];
    const int32_t dth[3] = {1000, -2000, 3000}, dv[3] = {10, 20, 98155};
    const sc_real_t T[6] = {30, 30, 30, 31, 31, 31}, Td[6] = {0, 0, 0, 0.01f, 0.01f, 0.01f};
    sc_coeffs_t k;
    uint32_t s_ins, l_ins, s_st, l_st, c_ins, c_st;
    sc_status_t st;
    if (!have_input) {
        TT_CHECK(have_input);
        return;
    }
    TT_EQ(sc_port_store_config(&rr, &flash, 0, (uint32_t)sizeof r), SC_PORT_OK);
    TT_EQ(sc_store_result_from_calib(&cal, &r), SC_OK);
    TT_STACK(s_st, TT_INSNS(s_ins, st = sc_store_save_result(&rr, &r)));
    TT_EQ(st, SC_OK);
    memset(&back, 0, sizeof back);
    TT_STACK(l_st, TT_INSNS(l_ins, st = sc_store_load_result(&rr, &back)));
    TT_EQ(st, SC_OK);
    TT_CHECK(memcmp(&r, &back, sizeof r) == 0);
    TT_EQ(sc_coeffs_from_calib(&cal, &k), SC_OK);
    TT_EQ(sc_compensate(&k, 1e-7f, 1e-6f, dth, dv, 0.01f, T, Td, a, b), SC_OK);
    TT_STACK(c_st, TT_INSNS(c_ins, st = sc_compensate(&back.coeffs, 1e-7f, 1e-6f, dth, dv, 0.01f,
                                                      T, Td, a2, b2)));
    TT_EQ(st, SC_OK);
    TT_CHECK(memcmp(a, a2, sizeof a) == 0 && memcmp(b, b2, sizeof b) == 0);
    sc_m4_printf("    result record: save %u instructions %u bytes stack, load %u instructions %u "
                 "bytes stack; navigation mode sc_compensate %u instructions %u bytes stack\n",
                 s_ins, s_st, l_ins, l_st, c_ins, c_st);
}

static void test_e2e_cost_report(void)
{
    int k;
    if (!have_input) {
        TT_CHECK(have_input);
        return;
    }
    sc_m4_printf("    %-30s %7s %12s %12s %12s\n", "call (whole e2e run)", "calls",
                 "mean instr", "max instr", "max stack B");
    for (k = 0; k < K_N; k++) {
        sc_m4_printf("    %-30s %7u %12lu %12u %12u\n", kname[k], kcount[k],
                     (unsigned long)(kcount[k] ? ksum_ins[k] / kcount[k] : 0u), kmax_ins[k],
                     kmax_stack[k]);
    }
    sc_m4_printf("    (instructions from SysTick under -icount shift=0, resolution 40; stack from "
                 "painting %u bytes below the caller)\n", TT_STACK_PAINT_BYTES);
    for (k = 0; k < K_N; k++) {
        TT_CHECK(kmax_stack[k] < TT_STACK_PAINT_BYTES); /* else the measure saturated */
    }
    TT_CHECK(kcount[K_STEP] > 1000u && kcount[K_IMU_RUN] > 10000u);
}

void tt_e2e_tests(const char *dir)
{
    in_dir = dir;
    tt_run("e2e_input_through_semihosting", test_e2e_input);
    tt_run("e2e_calibration_matches_host_float32", test_e2e_run_matches_host);
    tt_run("e2e_result_stored_loaded_applied", test_e2e_store_and_apply);
    tt_run("e2e_cost_and_stack_of_every_call", test_e2e_cost_report);
}

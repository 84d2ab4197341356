/* test_rel_matrix.c - the bad-input matrix (docs/RELIABILITY.md): every row
 * injects one fault, through the library API directly (rows A*) or through
 * the truth simulator's fault hooks on a short calibration plan (rows S*),
 * and asserts its defined outcome: rejected and counted, degraded but
 * consistent, or refused; never a crash, never a non-positive D, never a
 * non-finite estimate, and no false confidence. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "run_sim.h"

/* ---------------------------------------------------------------- health */

static void assert_healthy(const sc_calib_t *c)
{
    sc_real_t var[SC_UD_NMAX];
    static sc_result_t r;
    int i;
    assert_int_equal(sc_inspect(c)->ud.n, SC_N_STATES);
    assert_int_equal(sc_ud_variances(&sc_inspect(c)->ud, var), SC_OK);
    for (i = 0; i < sc_inspect(c)->ud.n; i++) {
        assert_true(isfinite((double)sc_inspect(c)->ud.d[i]) && sc_inspect(c)->ud.d[i] > 0);
        assert_true(isfinite((double)var[i]) && var[i] > 0);
    }
    assert_int_equal(sc_get_result(c, &r), SC_OK);
    for (i = 0; i < SC_N_PARAMS; i++) {
        assert_true(isfinite((double)r.value[i]));
        assert_true(isfinite((double)r.sigma[i]) && r.sigma[i] > 0);
        /* no estimate can be more confident than its a priori was */
        assert_true(r.sigma[i] <= r.sigma0[i] * (sc_real_t)1.0001);
    }
}

/* ----------------------------------------------- rows A: the API directly */

typedef struct {
    sc_calib_t c;
    int64_t t;
    int32_t seq;
    int32_t th[3], dv[3];
    int16_t temp[6];
    uint32_t tmask;
    uint32_t rng;
} api_t;

static api_t A;

static void api_start(void)
{
    sc_config_t cfg;
    int i;
    memset(&A, 0, sizeof A);
    assert_int_equal(sc_config_default(&cfg, SC_GRADE_NAV), SC_OK);
    assert_int_equal(sc_init(&A.c, &cfg), SC_OK);
    A.t = 1000000;
    A.dv[2] = 98155; /* 1 g over 10 ms at 1e-6 m/s per count */
    A.th[1] = 4;     /* about the Earth rate's north part, counts per 10 ms */
    A.th[2] = 6;
    for (i = 0; i < 6; i++) {
        A.temp[i] = 25 * 256;
    }
    A.rng = 12345u;
}

static sc_status_t api_push(int64_t t, int32_t seq, const int32_t th[3], const int32_t dv[3],
                            uint32_t st)
{
    const sc_status_t s = sc_push_imu(&A.c, t, seq, th, dv, st);
    if (sc_pending(&A.c)) {
        assert_int_equal(sc_step(&A.c), SC_OK);
    }
    return s;
}

/* n good samples at 100 Hz, a temperature (dithered by one count, as a real
 * sensor's noise does) every 10th */
static void api_run(int n)
{
    int k, i;
    for (k = 0; k < n; k++) {
        A.t += 10000;
        A.seq++;
        assert_int_equal(api_push(A.t, A.seq, A.th, A.dv, 0u), SC_OK);
        if (A.seq % 10 == 0) {
            int16_t tc[6];
            for (i = 0; i < 6; i++) {
                A.rng = A.rng * 1664525u + 1013904223u;
                tc[i] = (int16_t)(A.temp[i] + (int16_t)((A.rng >> 30) & 1u));
            }
            assert_int_equal(sc_push_temperature(&A.c, A.t, tc, A.tmask), SC_OK);
        }
    }
}

static const sc_counters_t *api_cnt(void)
{
    return &sc_inspect(&A.c)->cnt;
}

/* the unit aligned and calibrating: 15 s static */
static void api_running(void)
{
    api_start();
    api_run(1500);
    assert_int_equal(sc_inspect(&A.c)->phase, SC_PHASE_RUNNING);
}

static void test_A01_lost_single_sample_is_bridged_and_counted(void **state)
{
    (void)state;
    api_running();
    A.seq++;
    A.t += 10000; /* one sample never arrives */
    api_run(100);
    assert_int_equal(api_cnt()->lost, 1);
    assert_int_equal(api_cnt()->bridged, 1);
    assert_int_equal(api_cnt()->realignments, 0);
    assert_healthy(&A.c);
}

static void test_A02_lost_burst_within_max_bridge_is_bridged(void **state)
{
    (void)state;
    api_running();
    A.seq += 5;
    A.t += 50000; /* max_bridge = 5 */
    api_run(100);
    assert_int_equal(api_cnt()->lost, 5);
    assert_int_equal(api_cnt()->bridged, 5);
    assert_int_equal(api_cnt()->realignments, 0);
    assert_healthy(&A.c);
}

static void test_A03_lost_burst_beyond_max_bridge_realigns(void **state)
{
    (void)state;
    api_running();
    A.seq += 50;
    A.t += 500000;
    api_run(1500); /* static again: re-aligns */
    assert_int_equal(api_cnt()->lost, 50);
    assert_int_equal(api_cnt()->bridged, 0);
    assert_int_equal(api_cnt()->realignments, 1);
    assert_int_equal(sc_inspect(&A.c)->phase, SC_PHASE_RUNNING);
    assert_healthy(&A.c);
}

static void test_A04_repeated_sample_is_rejected(void **state)
{
    (void)state;
    api_running();
    assert_int_equal(api_push(A.t, A.seq, A.th, A.dv, 0u), SC_E_REJECTED);
    assert_int_equal(api_push(A.t + 10000, A.seq, A.th, A.dv, 0u), SC_E_REJECTED);
    api_run(100);
    assert_int_equal(api_cnt()->rej_duplicate, 2);
    assert_int_equal(api_cnt()->lost, 0);
    assert_int_equal(api_cnt()->bridged, 0);
    assert_healthy(&A.c);
}

/* The early one bridges the late one's slot (counted lost: it had not
 * arrived); the late one is then rejected as out of order. Both counted. */
static void test_A05_reordered_pair_late_one_rejected_gap_bridged(void **state)
{
    (void)state;
    api_running();
    assert_int_equal(api_push(A.t + 20000, A.seq + 2, A.th, A.dv, 0u), SC_OK);
    assert_int_equal(api_push(A.t + 10000, A.seq + 1, A.th, A.dv, 0u), SC_E_REJECTED);
    A.t += 20000;
    A.seq += 2;
    api_run(100);
    assert_int_equal(api_cnt()->lost, 1);
    assert_int_equal(api_cnt()->bridged, 1);
    assert_int_equal(api_cnt()->rej_order, 1);
    assert_healthy(&A.c);
}

/* utime going backward (seq +1): rejected as out of order; the next good
 * sample bridges its slot. Note (finding F2): the slot is counted in both
 * rej_order and lost. */
static void test_A06_utime_backward_is_rejected(void **state)
{
    (void)state;
    api_running();
    assert_int_equal(api_push(A.t - 5000, A.seq + 1, A.th, A.dv, 0u), SC_E_REJECTED);
    A.seq++;
    A.t += 10000;
    api_run(100);
    assert_int_equal(api_cnt()->rej_order, 1);
    assert_int_equal(api_cnt()->bridged, 1);
    assert_int_equal(api_cnt()->lost, 0); /* F2 fixed: rejected, not lost */
    assert_healthy(&A.c);
}

/* utime jumps 5 s forward with seq + 1: the sample is used with the nominal
 * period at the sequence's time, counted as a time anomaly; after
 * SC_TIME_REBASE_SAMPLES samples agree on the new clock it is the time base
 * (each of them counted), and the stream continues on it. */
static void test_A07_time_jump_forward_uses_nominal_dt(void **state)
{
    double d0;
    (void)state;
    api_running();
    d0 = (double)sc_inspect(&A.c)->duration_s;
    A.t += 5000000;
    api_run(100);
    assert_int_equal(api_cnt()->time_anomalies, SC_TIME_REBASE_SAMPLES);
    assert_int_equal(api_cnt()->rej_order, 0);
    assert_int_equal(api_cnt()->lost, 0);
    assert_int_equal(api_cnt()->realignments, 0);
    /* 100 samples integrated over 1 s, not 6 s */
    assert_true(fabs((double)sc_inspect(&A.c)->duration_s - d0 - 1.0) < 2e-3); /* float: summed per sample */
    assert_healthy(&A.c);
}

/* The clock stalls for 20 samples (utime constant, seq advances): every
 * stalled sample is rejected as out of order; when it moves again the gap
 * (20 > max_bridge) forces a re-alignment. F2: counted lost as well. */
static void test_A08_stalled_clock_rejects_then_realigns(void **state)
{
    int k;
    (void)state;
    api_running();
    for (k = 1; k <= 20; k++) {
        assert_int_equal(api_push(A.t, A.seq + k, A.th, A.dv, 0u), SC_E_REJECTED);
    }
    A.seq += 20;
    A.t += 200000;
    api_run(1500);
    assert_int_equal(api_cnt()->rej_order, 20);
    assert_int_equal(api_cnt()->lost, 0); /* F2 fixed: rejected, not lost */
    assert_int_equal(api_cnt()->realignments, 1);
    assert_int_equal(sc_inspect(&A.c)->phase, SC_PHASE_RUNNING);
    assert_healthy(&A.c);
}

/* The clock runs fast: 50 steps of 4 ms (outside [0.5, 1.5] x nominal):
 * every one is a time anomaly, integrated with the nominal period. */
static void test_A09_slow_clock_is_a_counted_time_anomaly(void **state)
{
    int k;
    (void)state;
    api_running();
    for (k = 0; k < 50; k++) {
        A.t += 4000;
        A.seq++;
        assert_int_equal(api_push(A.t, A.seq, A.th, A.dv, 0u), SC_OK);
    }
    api_run(100);
    assert_int_equal(api_cnt()->time_anomalies, 50);
    assert_int_equal(api_cnt()->realignments, 0);
    assert_healthy(&A.c);
}

static void test_A10_saturation_and_fault_flags_are_rejected_and_bridged(void **state)
{
    static const uint32_t st[3] = {SC_IMU_GYRO_SAT, SC_IMU_ACC_SAT, SC_IMU_FAULT};
    int k;
    (void)state;
    api_running();
    for (k = 0; k < 3; k++) {
        A.t += 10000;
        A.seq++;
        assert_int_equal(api_push(A.t, A.seq, A.th, A.dv, st[k]), SC_E_REJECTED);
    }
    /* unknown status bits are not faults */
    A.t += 10000;
    A.seq++;
    assert_int_equal(api_push(A.t, A.seq, A.th, A.dv, 0x80u), SC_OK);
    api_run(100);
    assert_int_equal(api_cnt()->rej_status, 3);
    assert_int_equal(api_cnt()->bridged, 3);
    assert_int_equal(api_cnt()->lost, 0);
    assert_healthy(&A.c);
}

static void test_A11_int32_extreme_counts_are_rejected(void **state)
{
    static const int32_t ext[4] = {INT32_MAX, INT32_MIN, INT32_MAX - 1, INT32_MIN + 1};
    int k, ax;
    (void)state;
    api_running();
    for (k = 0; k < 4; k++) {
        for (ax = 0; ax < 6; ax++) {
            int32_t th[3] = {A.th[0], A.th[1], A.th[2]}, dv[3] = {A.dv[0], A.dv[1], A.dv[2]};
            if (ax < 3) {
                th[ax] = ext[k];
            } else {
                dv[ax - 3] = ext[k];
            }
            A.t += 10000;
            A.seq++;
            assert_int_equal(api_push(A.t, A.seq, th, dv, 0u), SC_E_REJECTED);
            /* one good sample after each: bridges one */
            A.t += 10000;
            A.seq++;
            assert_int_equal(api_push(A.t, A.seq, A.th, A.dv, 0u), SC_OK);
        }
    }
    api_run(100);
    assert_int_equal(api_cnt()->rej_range, 24);
    assert_int_equal(api_cnt()->bridged, 24);
    assert_int_equal(api_cnt()->lost, 0);
    assert_healthy(&A.c);
}

static void test_A12_null_arguments_are_refused(void **state)
{
    static sc_result_t r;
    const int16_t tc[6] = {0};
    (void)state;
    api_running();
    assert_int_equal(sc_push_imu(NULL, A.t, A.seq, A.th, A.dv, 0u), SC_E_ARG);
    assert_int_equal(sc_push_imu(&A.c, A.t + 10000, A.seq + 1, NULL, A.dv, 0u), SC_E_ARG);
    assert_int_equal(sc_push_imu(&A.c, A.t + 10000, A.seq + 1, A.th, NULL, 0u), SC_E_ARG);
    assert_int_equal(sc_push_temperature(NULL, A.t, tc, 0u), SC_E_ARG);
    assert_int_equal(sc_push_temperature(&A.c, A.t, NULL, 0u), SC_E_ARG);
    assert_int_equal(sc_step(NULL), SC_E_ARG);
    assert_int_equal(sc_get_result(NULL, &r), SC_E_ARG);
    assert_int_equal(sc_get_result(&A.c, NULL), SC_E_ARG);
    assert_int_equal(sc_checkpoint_load(&A.c, NULL, 0), SC_E_ARG);
    api_run(10);
    assert_healthy(&A.c);
}

/* A dead temperature channel (invalid bit): its samples are rejected
 * (thermal.rej_flagged) and the channel substituted (temp_substituted). */
static void test_A13_dead_temperature_channel_is_substituted(void **state)
{
    static sc_result_t r;
    (void)state;
    api_running();
    A.tmask = 1u << 4; /* gyro y */
    api_run(600);
    assert_int_equal(sc_get_result(&A.c, &r), SC_OK);
    printf("    dead: rej_flagged %u temp_substituted %u\n", r.thermal.rej_flagged, r.counters.temp_substituted);
    assert_int_equal(r.thermal.rej_flagged, 60);
    assert_true(r.counters.temp_substituted >= 35); /* 39 of 60 cycles: from gap_us = 2 s on */
    assert_int_equal(r.counters.no_temperature, 0);
    assert_healthy(&A.c);
}

/* Out of range / full-scale temperature counts: rejected (rej_absurd),
 * substituted. 150 C is above max_c (130), -32768 and 32767 are the
 * sensor's error codes. */
static void test_A14_out_of_range_temperature_is_rejected(void **state)
{
    static sc_result_t r;
    (void)state;
    api_running();
    A.temp[0] = (int16_t)(150 * 256);
    A.temp[3] = INT16_MIN;
    A.temp[5] = INT16_MAX;
    api_run(600);
    assert_int_equal(sc_get_result(&A.c, &r), SC_OK);
    printf("    range: rej_absurd %u temp_substituted %u\n", r.thermal.rej_absurd, r.counters.temp_substituted);
    assert_int_equal(r.thermal.rej_absurd, 3 * 60);
    assert_true(r.counters.temp_substituted >= 35); /* 39 of 60 cycles: from gap_us = 2 s on */
    assert_healthy(&A.c);
}

/* A stuck channel (count frozen): declared stuck, its samples rejected and
 * the channel substituted until it moves. */
static void test_A15_stuck_temperature_channel_is_detected(void **state)
{
    static sc_result_t r;
    int k, i;
    (void)state;
    api_running();
    for (k = 0; k < 1500; k++) {
        A.t += 10000;
        A.seq++;
        assert_int_equal(api_push(A.t, A.seq, A.th, A.dv, 0u), SC_OK);
        if (A.seq % 10 == 0) {
            int16_t tc[6];
            for (i = 0; i < 6; i++) {
                A.rng = A.rng * 1664525u + 1013904223u;
                tc[i] = (int16_t)(A.temp[i] + (int16_t)((A.rng >> 30) & 1u));
            }
            tc[1] = 6400; /* accel y frozen */
            assert_int_equal(sc_push_temperature(&A.c, A.t, tc, 0u), SC_OK);
        }
    }
    assert_int_equal(sc_get_result(&A.c, &r), SC_OK);
    printf("    stuck: stuck_events %u rej_stuck %u temp_substituted %u\n", r.thermal.stuck_events,
           r.thermal.rej_stuck, r.counters.temp_substituted);
    assert_true(r.thermal.stuck_events >= 1);
    assert_true(r.thermal.rej_stuck > 0);
    assert_true(r.counters.temp_substituted > 0);
    assert_healthy(&A.c);
}

/* Temperature messages with a utime going backward or repeated: rejected
 * whole (thermal.rej_time). */
static void test_A16_temperature_time_backward_is_rejected(void **state)
{
    static sc_result_t r;
    (void)state;
    api_running();
    assert_int_equal(sc_push_temperature(&A.c, A.t - 100000, A.temp, 0u), SC_E_REJECTED);
    assert_int_equal(sc_push_temperature(&A.c, A.t, A.temp, 0u), SC_E_REJECTED);
    api_run(10);
    assert_int_equal(sc_get_result(&A.c, &r), SC_OK);
    assert_int_equal(r.thermal.rej_time, 2);
    assert_healthy(&A.c);
}

/* ------------------------------------- rows H: hostile input, round two */

/* A time stamp at INT64_MIN + 10, then one at INT64_MAX (seq + 1 each),
 * in a running filter: no signed overflow (UBSan in SAN=1), both taken at
 * the sequence's time and counted; the stream goes on at its own time and
 * nothing after them is rejected as out of order. */
static void test_H01_extreme_time_stamps_are_counted_jumps(void **state)
{
    (void)state;
    api_running();
    A.seq++;
    assert_int_equal(api_push(INT64_MIN + 10, A.seq, A.th, A.dv, 0u), SC_OK);
    A.seq++;
    assert_int_equal(api_push(INT64_MAX, A.seq, A.th, A.dv, 0u), SC_OK);
    A.t += 20000;
    api_run(300);
    assert_int_equal(api_cnt()->time_anomalies, 2);
    assert_int_equal(api_cnt()->rej_order, 0);
    assert_int_equal(api_cnt()->realignments, 0);
    assert_int_equal(api_cnt()->lost, 0);
    assert_healthy(&A.c);
}

/* One time stamp with a flipped high bit (+2^62), the others right: one
 * counted anomaly, every later sample used. */
static void test_H02_one_flipped_time_bit_is_one_anomaly(void **state)
{
    (void)state;
    api_running();
    A.seq++;
    A.t += 10000;
    assert_int_equal(api_push(A.t + (INT64_C(1) << 62), A.seq, A.th, A.dv, 0u), SC_OK);
    api_run(300);
    assert_int_equal(api_cnt()->time_anomalies, 1);
    assert_int_equal(api_cnt()->rej_order, 0);
    assert_int_equal(api_cnt()->realignments, 0);
    assert_healthy(&A.c);
}

/* A checkpoint whose CRC is right but whose contents the library could not
 * be in is refused with SC_E_FORMAT, for each way the configuration or what
 * is derived from it can be impossible; the intact one loads. */
typedef void (*ck_mut_t)(sc_instance_t *c);
static void mut_bridge(sc_instance_t *c) { c->cfg.max_bridge = INT32_MAX; }
static void mut_rate(sc_instance_t *c) { c->cfg.sample_rate_hz = 0; }
static void mut_period(sc_instance_t *c) { c->cfg.filter_period_us = 0; }
static void mut_gate(sc_instance_t *c) { c->cfg.gate_chi2 = (sc_real_t)NAN; }
static void mut_sigma(sc_instance_t *c) { c->cfg.sigma0[SC_X_ACC_GAMMA] = -1; }
static void mut_noise(sc_instance_t *c) { c->cfg.gyro_arw = (sc_real_t)NAN; }
static void mut_nominal(sc_instance_t *c) { c->in.nominal_dt_us = 0; }
static void mut_limit(sc_instance_t *c) { c->in.max_dth_counts = INT32_MAX; }
static void mut_block(sc_instance_t *c) { c->rest.cfg.block_len = 0; }
static void mut_gap(sc_instance_t *c) { c->thermal.k.gap_us = INT32_MAX; }
static void test_H03_impossible_checkpoint_contents_are_refused(void **state)
{
    static const ck_mut_t muts[] = {mut_bridge, mut_rate, mut_period, mut_gate, mut_sigma,
                                    mut_noise, mut_nominal, mut_limit, mut_block, mut_gap};
    static uint8_t buf[sizeof(sc_calib_t) + 64];
    static sc_calib_t saved, victim;
    size_t len = 0, k;
    (void)state;
    api_running();
    saved = A.c;
    assert_int_equal(sc_checkpoint_save(&saved, buf, sizeof buf, &len), SC_OK);
    assert_int_equal(sc_checkpoint_load(&victim, buf, len), SC_OK);
    for (k = 0; k < sizeof muts / sizeof muts[0]; k++) {
        saved = A.c;
        muts[k](sc_inspect_mut(&saved));
        assert_int_equal(sc_checkpoint_save(&saved, buf, sizeof buf, &len), SC_OK); /* CRC right */
        memset(&victim, 0x5A, sizeof victim);
        assert_int_equal(sc_checkpoint_load(&victim, buf, len), SC_E_FORMAT);
        assert_int_equal(((uint8_t *)&victim)[17], 0x5A); /* untouched */
    }
}

/* sc_init refuses every configuration the filter could not run with, and
 * sc_config_check says the same. */
typedef void (*cfg_mut_t)(sc_config_t *c);
static void c_arw(sc_config_t *c) { c->gyro_arw = (sc_real_t)NAN; }
static void c_vrw(sc_config_t *c) { c->acc_vrw = (sc_real_t)INFINITY; }
static void c_gate(sc_config_t *c) { c->gate_chi2 = (sc_real_t)INFINITY; }
static void c_period(sc_config_t *c) { c->filter_period_us = INT32_MAX; }
static void c_p0(sc_config_t *c) { c->p0[SC_X_GYRO_BIAS] = (sc_real_t)1e30; }
static void c_tref(sc_config_t *c) { c->t_ref_c = (sc_real_t)1e30; }
static void c_sig_neg(sc_config_t *c) { c->sigma0[SC_X_ACC_GAMMA] = -1; }
static void c_sig_big(sc_config_t *c) { c->sigma0[SC_X_ACC_BIAS] = (sc_real_t)1e30; }
static void c_bridge(sc_config_t *c) { c->max_bridge = INT32_MAX; }
static void c_groups(sc_config_t *c) { c->groups = 0x80000000u; }
static void c_gc(sc_config_t *c) { c->gyrocompass = 2; }
static void c_lo(sc_config_t *c) { c->dtheta_lsb_lo = (sc_real_t)NAN; }
static void c_lsb(sc_config_t *c) { c->dv_lsb = (sc_real_t)INFINITY; }
static void c_sing(sc_config_t *c) { c->p0[SC_X_ACC_GAMMA] = (sc_real_t)-1e6; } /* scale -1 */
static void c_tiny(sc_config_t *c) { c->sigma0[SC_X_GYRO_THETA] = (sc_real_t)1e-30; }
/* no count between the plausible limits (found by fuzz_config) */
static void c_counts(sc_config_t *c)
{
    c->temp_lsb_c = 1;
    c->thermal.min_c = (sc_real_t)10.2;
    c->thermal.max_c = (sc_real_t)10.8;
}
static void test_H04_unusable_configurations_are_refused(void **state)
{
    static const cfg_mut_t muts[] = {c_arw, c_vrw, c_gate, c_period, c_p0, c_tref, c_sig_neg,
                                     c_sig_big, c_bridge, c_groups, c_gc, c_lo, c_lsb, c_sing,
                                     c_tiny, c_counts};
    static sc_calib_t c;
    sc_config_t cfg;
    size_t k;
    (void)state;
    for (k = 0; k < sizeof muts / sizeof muts[0]; k++) {
        assert_int_equal(sc_config_default(&cfg, SC_GRADE_MEMS), SC_OK);
        assert_int_equal(sc_config_check(&cfg), SC_OK);
        muts[k](&cfg);
        assert_int_equal(sc_config_check(&cfg), SC_E_ARG);
        assert_int_equal(sc_init(&c, &cfg), SC_E_ARG);
    }
}

/* Navigation-mode compensation with a non-finite LSB is refused. */
static void test_H05_compensate_refuses_a_nan_lsb(void **state)
{
    static const int32_t th[3] = {1, 2, 3}, dv[3] = {0, 0, 98155};
    static const sc_real_t T[6] = {25, 25, 25, 25, 25, 25}, R[6] = {0};
    sc_coeffs_t k;
    sc_real_t o1[3], o2[3];
    (void)state;
    api_running();
    assert_int_equal(sc_coeffs_from_calib(&A.c, &k), SC_OK);
    assert_int_equal(sc_compensate(&k, (sc_real_t)1e-7, (sc_real_t)1e-6, th, dv, (sc_real_t)0.01,
                                   T, R, o1, o2), SC_OK);
    assert_int_equal(sc_compensate(&k, (sc_real_t)NAN, (sc_real_t)1e-6, th, dv, (sc_real_t)0.01,
                                   T, R, o1, o2), SC_E_ARG);
    assert_int_equal(sc_compensate(&k, (sc_real_t)1e-7, (sc_real_t)INFINITY, th, dv,
                                   (sc_real_t)0.01, T, R, o1, o2), SC_E_ARG);
}

/* Health is never ok when nothing was learned: a unit that never came to
 * rest (rotating at 5 deg/s) is not_started; a running filter whose
 * temperature sensor was lost (so it only propagates) is no_measurement.
 * Without any temperature sensor the filter still measures (the
 * temperature groups reported unobserved). */
static void test_H06_health_says_when_nothing_was_learned(void **state)
{
    sc_result_t r;
    int k;
    (void)state;
    api_start();
    A.th[0] = 8727; /* 5 deg/s about x */
    for (k = 0; k < 3000; k++) {
        A.t += 10000;
        A.seq++;
        assert_int_equal(api_push(A.t, A.seq, A.th, A.dv, 0u), SC_OK);
    }
    assert_int_equal(sc_get_result(&A.c, &r), SC_OK);
    assert_int_equal(r.health, SC_HEALTH_NOT_STARTED);
    assert_string_equal(sc_health_str(r.health), "not_started");
    api_start();
    for (k = 0; k < 3000; k++) { /* at rest, no temperature */
        A.t += 10000;
        A.seq++;
        assert_int_equal(api_push(A.t, A.seq, A.th, A.dv, 0u), SC_OK);
    }
    assert_int_equal(sc_get_result(&A.c, &r), SC_OK);
    assert_true(r.counters.cycles > 0u);
    assert_true(r.counters.meas_used > 0u);
    assert_int_equal(r.counters.no_temperature, r.counters.cycles);
    assert_int_equal(r.groups_unobserved, SC_GROUP_TEMPERATURE);
    api_start(); /* temperatures for 5 s, then the sensor is lost before the alignment */
    api_run(500);
    for (k = 0; k < 3000; k++) {
        A.t += 10000;
        A.seq++;
        assert_int_equal(api_push(A.t, A.seq, A.th, A.dv, 0u), SC_OK);
    }
    assert_int_equal(sc_get_result(&A.c, &r), SC_OK);
    assert_true(r.counters.cycles > 0u);
    assert_int_equal(r.counters.meas_used, 0);
    assert_int_equal(r.health, SC_HEALTH_NO_MEASUREMENT);
    assert_string_equal(sc_health_str(r.health), "no_measurement");
}

/* A unit that sends a constant temperature (it has no sensor) is declared
 * stuck after stuck_us; that is no reason to stop measuring: the
 * temperature terms are held, everything else goes on. */
static void test_H07_constant_temperature_never_stops_the_measurements(void **state)
{
    sc_result_t r;
    uint32_t used_at_20s = 0;
    int k;
    (void)state;
    api_start();
    for (k = 1; k <= 6000; k++) {
        A.t += 10000;
        A.seq++;
        assert_int_equal(api_push(A.t, A.seq, A.th, A.dv, 0u), SC_OK);
        if (k % 10 == 0) {
            (void)sc_push_temperature(&A.c, A.t, A.temp, 0u); /* stuck: rejected, counted */
        }
        if (k == 2000) {
            used_at_20s = api_cnt()->meas_used;
        }
    }
    assert_int_equal(sc_get_result(&A.c, &r), SC_OK);
    printf("    constant temperature: stuck %u, used %u (%u at 20 s), health %s\n", r.thermal.stuck_events, r.counters.meas_used, used_at_20s, sc_health_str(r.health));
    assert_true(r.thermal.stuck_events >= 6u);
    assert_true(r.counters.meas_used > used_at_20s + 3u * 300u); /* 40 s more, measured */
    assert_int_equal(r.health, SC_HEALTH_OK);
    assert_healthy(&A.c);
}

/* Rest detection from what the a priori errors allow: with a priori sigmas
 * of a low-cost unit (gyro bias 2 deg/s, accelerometer bias 30 mg, scale
 * 3 %), a unit at rest with a 4 deg/s gyro bias and a 10 % accelerometer
 * scale error aligns; the same configuration never calls a 2 deg/s
 * rotation about a horizontal axis rest (its specific force turns). */
static void rest_config(sc_config_t *cfg)
{
    int i;
    assert_int_equal(sc_config_default(cfg, SC_GRADE_MEMS), SC_OK);
    for (i = 0; i < 3; i++) {
        cfg->sigma0[SC_X_GYRO_BIAS + i] = (sc_real_t)7200.0; /* deg/h */
        cfg->sigma0[SC_X_ACC_BIAS + i] = (sc_real_t)30.0;    /* mg */
    }
    for (i = 0; i < 6; i++) {
        cfg->sigma0[SC_X_ACC_GAMMA + i] = (sc_real_t)30000.0; /* ppm */
    }
}

static void test_H08_large_turn_on_bias_and_scale_error_still_align(void **state)
{
    sc_config_t cfg;
    int k;
    (void)state;
    api_start();
    rest_config(&cfg);
    assert_int_equal(sc_init(&A.c, &cfg), SC_OK);
    A.th[0] = 6981;                      /* 4 deg/s over 10 ms at 1e-7 rad per count */
    A.dv[2] = (int32_t)(98155 * 1.10);   /* 10 % scale error */
    for (k = 0; k < 1500; k++) {
        A.t += 10000;
        A.seq++;
        assert_int_equal(api_push(A.t, A.seq, A.th, A.dv, 0u), SC_OK);
    }
    assert_int_equal(sc_inspect(&A.c)->phase, SC_PHASE_RUNNING);
}

static void test_H09_slow_rotation_is_not_rest(void **state)
{
    sc_config_t cfg;
    const double w = 2.0 * 3.14159265358979 / 180.0, g = 9.8155, dt = 0.01;
    double carry[2] = {0.0, 0.0};
    int k, j;
    (void)state;
    api_start();
    rest_config(&cfg);
    assert_int_equal(sc_init(&A.c, &cfg), SC_OK);
    A.th[0] = (int32_t)(w * dt / 1e-7 + 0.5);
    A.th[1] = A.th[2] = 0;
    for (k = 0; k < 6000; k++) { /* 60 s, 120 deg about x */
        const double a = w * dt * (k + 0.5), f[2] = {g * sin(a), g * cos(a)};
        int32_t dv[3] = {0, 0, 0};
        for (j = 0; j < 2; j++) {
            const double v = f[j] * dt / 1e-6 + carry[j];
            dv[1 + j] = (int32_t)floor(v + 0.5);
            carry[j] = v - dv[1 + j];
        }
        A.t += 10000;
        A.seq++;
        assert_int_equal(api_push(A.t, A.seq, A.th, dv, 0u), SC_OK);
    }
    assert_int_equal(sc_inspect(&A.c)->phase, SC_PHASE_WAIT_STATIC);
}

/* The consumer grade's own defaults: the 4 deg/s bias and 10 % scale error
 * of H08 align with them, in its 5 s alignment time. */
static void test_H10_consumer_grade_aligns_a_large_bias(void **state)
{
    sc_config_t cfg;
    sc_grade_noise_t nz;
    int k;
    (void)state;
    api_start();
    assert_int_equal(sc_config_default(&cfg, SC_GRADE_CONSUMER), SC_OK);
    assert_int_equal(sc_config_check(&cfg), SC_OK);
    assert_int_equal(sc_grade_noise(SC_GRADE_CONSUMER, &nz), SC_OK);
    assert_true(cfg.sigma0[SC_X_GYRO_BIAS] > (sc_real_t)3600.0); /* above 1 deg/s */
    assert_true(cfg.sigma0[SC_X_ACC_BIAS] >= (sc_real_t)20.0);    /* tens of mg */
    assert_true(cfg.sigma0[SC_X_ACC_GAMMA] >= (sc_real_t)10000.0 && cfg.sigma0[SC_X_GYRO_THETA] >= (sc_real_t)10000.0);
    assert_int_equal(cfg.align_s, 5);
    assert_int_equal(cfg.motion, SC_MOTION_TABLE);
    assert_int_equal(cfg.gyrocompass, 0);
    assert_int_equal(sc_init(&A.c, &cfg), SC_OK);
    A.th[0] = 6981;                      /* 4 deg/s */
    A.dv[2] = (int32_t)(98155 * 1.10);   /* 10 % scale error */
    for (k = 0; k < 700; k++) {          /* 7 s */
        A.t += 10000;
        A.seq++;
        assert_int_equal(api_push(A.t, A.seq, A.th, A.dv, 0u), SC_OK);
    }
    assert_int_equal(sc_inspect(&A.c)->phase, SC_PHASE_RUNNING);
    cfg.motion = 2;
    assert_int_equal(sc_config_check(&cfg), SC_E_ARG);
}

/* A unit started from a previous result (a second session, or host_sim
 * --passes): p0 holds the 4 deg/s bias and the 10 % scale error, sigma0 a
 * hundredth of the consumer grade's. The rest detector's bounds are the a
 * priori values plus four sigmas, so it aligns; with p0 = 0 and the same
 * sigmas the same data are not rest. */
static void test_H13_started_from_a_previous_result_aligns(void **state)
{
    sc_config_t cfg;
    int k, pass;
    (void)state;
    for (pass = 0; pass < 2; pass++) {
        api_start();
        assert_int_equal(sc_config_default(&cfg, SC_GRADE_CONSUMER), SC_OK);
        for (k = SC_N_NAV; k < SC_N_STATES; k++) {
            cfg.sigma0[k] *= (sc_real_t)0.01;
        }
        if (pass == 0) {
            cfg.p0[SC_X_GYRO_BIAS] = (sc_real_t)14400.0;    /* deg/h: 4 deg/s */
            cfg.p0[SC_X_ACC_GAMMA + 5] = (sc_real_t)1e5;  /* ppm: zz 10 % */
        }
        assert_int_equal(sc_config_check(&cfg), SC_OK);
        assert_int_equal(sc_init(&A.c, &cfg), SC_OK);
        A.th[0] = 6981;                    /* 4 deg/s */
        A.dv[2] = (int32_t)(98155 * 1.10); /* 10 % scale error */
        for (k = 0; k < 700; k++) {        /* 7 s, alignment 5 s */
            A.t += 10000;
            A.seq++;
            assert_int_equal(api_push(A.t, A.seq, A.th, A.dv, 0u), SC_OK);
        }
        assert_int_equal(sc_inspect(&A.c)->phase, pass == 0 ? SC_PHASE_RUNNING : SC_PHASE_WAIT_STATIC);
    }
}

/* 15 s at rest, a turn about x of `angle` rad in `turn_s` seconds, with a
 * hand's profile (minimum jerk: the rate never steady) or a table's
 * (constant rate), then 15 s at rest. Returns counters.moving; the
 * measurements used 0.3 s into the turn and at its end. */
static uint32_t turn_run(int16_t motion, int table, double angle, double turn_s,
                         uint32_t *used_turn_start, uint32_t *used_turn_end)
{
    sc_config_t cfg;
    const double g = 9.8155, dt = 0.01;
    const long k0 = 1500, k1 = 1500 + (long)(turn_s / dt + 0.5), kend = k1 + 1500;
    double carry[3] = {0.0, 0.0, 0.0}, a_prev = 0.0;
    long k;
    int j;
    api_start();
    assert_int_equal(sc_config_default(&cfg, SC_GRADE_MEMS), SC_OK);
    cfg.motion = motion;
    assert_int_equal(sc_init(&A.c, &cfg), SC_OK);
    for (k = 0; k < kend; k++) {
        const double tau = k < k0 ? 0.0 : k >= k1 ? 1.0 : (double)(k + 1 - k0) / (double)(k1 - k0);
        const double a = angle * (table ? tau : tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau));
        const double am = 0.5 * (a + a_prev);
        const double f[2] = {g * sin(am), g * cos(am)};
        const double th = (a - a_prev) / 1e-7 + carry[2];
        int32_t dth[3] = {(int32_t)floor(th + 0.5), 4, 6};
        int32_t dv[3] = {0, 0, 0};
        carry[2] = th - dth[0];
        for (j = 0; j < 2; j++) {
            const double v = f[j] * dt / 1e-6 + carry[j];
            dv[1 + j] = (int32_t)floor(v + 0.5);
            carry[j] = v - dv[1 + j];
        }
        a_prev = a;
        if (k == k0 + 30) {
            *used_turn_start = api_cnt()->meas_used;
        }
        if (k == k1) {
            *used_turn_end = api_cnt()->meas_used;
        }
        A.t += 10000;
        A.seq++;
        assert_int_equal(api_push(A.t, A.seq, dth, dv, 0u), SC_OK);
    }
    assert_int_equal(sc_inspect(&A.c)->phase, SC_PHASE_RUNNING);
    return api_cnt()->moving;
}

/* SC_MOTION_HAND, a hand's 90 deg turn in 2 s: its intervals (and a block
 * after it) only propagate, counted as moving; measured again at rest.
 * SC_MOTION_TABLE measures the same samples throughout. */
static void test_H11_hand_motion_is_measured_at_rest_only(void **state)
{
    uint32_t s0, s1, moving;
    sc_result_t r;
    (void)state;
    moving = turn_run(SC_MOTION_HAND, 0, 1.5707963, 2.0, &s0, &s1);
    assert_int_equal(sc_get_result(&A.c, &r), SC_OK);
    printf("    hand: moving %u of %u cycles, used %u (%u in the turn, %u at its end), health %s\n",
           moving, r.counters.cycles, r.counters.meas_used, s0, s1, sc_health_str(r.health));
    assert_true(moving >= 20u && moving <= 24u); /* the 2 s turn, and a block after it */
    assert_int_equal(s1, s0);                    /* nothing measured while turning */
    assert_true(r.counters.meas_used > s1 + 2u * 100u); /* measured again at rest */
    assert_int_equal(r.health, SC_HEALTH_OK);
    assert_healthy(&A.c);
    moving = turn_run(SC_MOTION_TABLE, 0, 1.5707963, 2.0, &s0, &s1);
    printf("    table: moving %u, used %u in the turn, %u at its end\n", moving, s0, s1);
    assert_int_equal(moving, 0u);
    assert_true(s1 >= s0 + 2u * 15u); /* the table's turn is measured */
}

/* SC_MOTION_HAND on a turntable: a steady 10 deg/s turn of 20 s is measured
 * once it has lasted SC_STEADY_MIN_S; only its start (and the rest's first
 * block after it) propagate. */
static void test_H12_steady_turn_is_measured_with_motion_hand(void **state)
{
    uint32_t s0, s1, moving;
    sc_result_t r;
    (void)state;
    moving = turn_run(SC_MOTION_HAND, 1, 20.0 * 0.17453293, 20.0, &s0, &s1);
    assert_int_equal(sc_get_result(&A.c, &r), SC_OK);
    printf("    steady turn: moving %u of %u cycles, used %u in the turn's first 0.3 s, %u at its end, "
           "health %s\n", moving, r.counters.cycles, s0, s1, sc_health_str(r.health));
    assert_true(moving >= 10u && moving <= 16u); /* its first second, and the block boundaries */
    assert_true(s1 >= s0 + 2u * 180u);            /* the other 19 s are measured */
    assert_int_equal(r.health, SC_HEALTH_OK);
    assert_healthy(&A.c);
}

/* ------------------------------------- rows S: the simulator, a short plan */

static run_sim_out_t g_out;

/* about 9.5 min: 60 s static, x/y/z cycles of 2 x 60 s rotations, tumbles */
static void short_plan(sc_sim_config_t *s, sc_config_t *c, uint64_t seed)
{
    sc_sim_plan_opts_t po;
    sc_sim_config_default(s);
    s->seed = seed;
    sc_sim_plan_opts_default(&po);
    po.t_initial = 60.0;
    po.t_pause = 10.0;
    po.t_rotate = 60.0;
    po.t_remount = 30.0;
    assert_int_equal(sc_sim_plan_three_cycles(s, &po), SC_OK);
    sc_config_default(c, SC_GRADE_NAV);
}

/* worst |error| / sigma over all parameters; every sigma > 0, finite */
static double worst_ratio(const run_sim_out_t *o)
{
    double w = 0.0;
    int i;
    for (i = 0; i < SC_N_PARAMS; i++) {
        const double r = fabs(o->err[i] / o->sigma[i]);
        assert_true(isfinite(r) && o->sigma[i] > 0.0);
        assert_true(o->sigma[i] <= o->sigma0[i] * 1.0001);
        if (r > w) {
            w = r;
        }
    }
    return w;
}

/* parameters whose sigma shrank at least 3x */
static int n_learned(const run_sim_out_t *o)
{
    int i, n = 0;
    for (i = 0; i < SC_N_PARAMS; i++) {
        n += o->sigma0[i] / o->sigma[i] >= 3.0;
    }
    return n;
}

static int g_clean_learned;

static void test_S01_clean_short_plan_reference(void **state)
{
    sc_sim_config_t s;
    sc_config_t c;
    double w;
    (void)state;
    short_plan(&s, &c, 31);
    assert_int_equal(run_sim(&s, &c, &g_out), 0);
    w = worst_ratio(&g_out);
    g_clean_learned = n_learned(&g_out);
    printf("    clean: worst |err|/sigma %.2f, %d of %d parameters learned (sigma0/sigma >= 3)\n",
           w, g_clean_learned, SC_N_PARAMS);
    assert_int_equal(g_out.res.phase, SC_PHASE_RUNNING);
    assert_int_equal(g_out.res.counters.numeric_errors, 0);
    assert_true(w < 4.5);
}

/* random single losses, 1 %: bridged, counted, consistent */
static void test_S02_random_loss_is_bridged_and_consistent(void **state)
{
    sc_sim_config_t s;
    sc_config_t c;
    double w;
    const sc_counters_t *k = &g_out.res.counters;
    (void)state;
    short_plan(&s, &c, 31);
    s.imu_drop_prob = 0.01;
    assert_int_equal(run_sim(&s, &c, &g_out), 0);
    w = worst_ratio(&g_out);
    printf("    1%% loss: lost %u bridged %u realign %u, worst |err|/sigma %.2f\n", k->lost,
           k->bridged, k->realignments, w);
    assert_true(k->lost > 400 && k->lost < 700);
    assert_true(k->bridged >= k->lost - 10 * k->realignments);
    assert_true(labs((long)(k->lost + k->used)
                     - lround(sc_sim_plan_duration(&s) * s.sample_rate)) <= 1);
    assert_true(w < 4.5);
}

/* fault hooks of the S rows */
typedef struct {
    int kind;
    double t_from;
    int16_t stuck;
    int have_stuck;
    sc_sim_rng_t rng;
    long n;
    int phase50;
} sfault_t;
static sfault_t g_f;

enum { F_BURSTS = 1, F_STUCK_TEMP, F_NOISY_TEMP, F_HOT_TEMP, F_VIB50, F_REORDER };

static sc_sim_fault_action_t sfault(void *user, sc_sim_event_t *ev)
{
    sfault_t *f = user;
    if (ev->type == SC_SIM_EV_IMU) {
        const double t = ev->imu.t;
        if (f->kind == F_BURSTS && t > 100.0 && fmod(t, 100.0) < 0.2) {
            f->n++;
            return SC_SIM_FAULT_DROP;  /* 20-sample bursts every 100 s */
        }
        if (f->kind == F_VIB50) {
            /* 50 Hz vibration at the 100 Hz rate: its increments alternate in
             * sign (0.2 deg/s and 0.05 g peak over a half period). The sim has
             * no vibration model: it is added to the counts. */
            const int32_t s = (ev->imu.seq & 1) ? 1 : -1;
            const double w = 2.0 * SC_SIM_PI * 50.0;
            const double dth = 2.0 * 0.2 * SC_SIM_DEG / w, ddv = 2.0 * 0.05 * SC_SIM_G0 / w;
            int i;
            for (i = 0; i < 3; i++) {
                ev->imu.dtheta[i] += s * (int32_t)lround(dth / 1e-7 * (i == 1 ? 0.5 : 1.0));
                ev->imu.dv[i] += s * (int32_t)lround(ddv / 1e-6 * (i == 2 ? 1.0 : 0.3));
            }
        }
        if (f->kind == F_REORDER && t > 100.0 && ((long)(t * 100.0 + 0.5) % 997) == 0) {
            f->n++;
            return SC_SIM_FAULT_DUPLICATE;
        }
    } else if (ev->temp.t >= f->t_from) {
        if (f->kind == F_STUCK_TEMP) {
            if (!f->have_stuck) {
                f->stuck = ev->temp.gyro[0];
                f->have_stuck = 1;
            }
            ev->temp.gyro[0] = f->stuck;
        } else if (f->kind == F_NOISY_TEMP) {
            /* accel y: 0.5 C RMS white noise */
            ev->temp.accel[1] = (int16_t)(ev->temp.accel[1]
                                          + lround(0.5 * 256.0 * sc_sim_rng_gauss(&f->rng)));
        } else if (f->kind == F_HOT_TEMP) {
            ev->temp.gyro[2] = (int16_t)(140 * 256); /* beyond max_c = 130 C */
        }
    }
    return SC_SIM_FAULT_PASS;
}

static double run_faulted(int kind, double t_from, sc_sim_config_t *s)
{
    sc_config_t c;
    short_plan(s, &c, 31);
    memset(&g_f, 0, sizeof g_f);
    g_f.kind = kind;
    g_f.t_from = t_from;
    sc_sim_rng_seed(&g_f.rng, 99);
    s->fault_cb = sfault;
    s->fault_user = &g_f;
    assert_int_equal(run_sim(s, &c, &g_out), 0);
    assert_int_equal(g_out.res.phase, SC_PHASE_RUNNING);
    return worst_ratio(&g_out);
}

/* bursts of 20 lost samples (> max_bridge) during the motion: each forces a
 * re-alignment (attitude lost), all counted; the result stays consistent. */
static void test_S03_loss_bursts_realign_and_stay_consistent(void **state)
{
    sc_sim_config_t s;
    const sc_counters_t *k = &g_out.res.counters;
    double w;
    (void)state;
    w = run_faulted(F_BURSTS, 0.0, &s);
    printf("    bursts: %ld dropped, lost %u realign %u, worst |err|/sigma %.2f\n", g_f.n, k->lost,
           k->realignments, w);
    assert_int_equal(k->lost, (uint32_t)g_f.n);
    assert_true(k->realignments >= 3);
    assert_true(w < 4.5);
}

/* repeated samples inside the motion: rejected, counted, no effect */
static void test_S04_repeated_samples_in_motion_are_rejected(void **state)
{
    sc_sim_config_t s;
    const sc_counters_t *k = &g_out.res.counters;
    double w;
    (void)state;
    w = run_faulted(F_REORDER, 0.0, &s);
    printf("    repeats: %ld injected, rej_duplicate %u, worst |err|/sigma %.2f\n", g_f.n,
           k->rej_duplicate, w);
    assert_int_equal(k->rej_duplicate, (uint32_t)g_f.n);
    assert_int_equal(k->lost, 0);
    assert_true(w < 4.5);
}

/* gyro x temperature frozen from 200 s: detected as stuck, substituted */
static void test_S05_stuck_temperature_channel_degrades_consistently(void **state)
{
    sc_sim_config_t s;
    double w;
    (void)state;
    w = run_faulted(F_STUCK_TEMP, 200.0, &s);
    printf("    stuck gyro x temperature: stuck_events %u rej_stuck %u substituted %u, worst %.2f\n",
           g_out.res.thermal.stuck_events, g_out.res.thermal.rej_stuck,
           g_out.res.counters.temp_substituted, w);
    assert_true(g_out.res.thermal.stuck_events >= 1);
    assert_true(g_out.res.counters.temp_substituted > 0);
    assert_true(w < 4.5);
}

/* accel y temperature with 0.5 C RMS noise: used (not detectable as
 * invalid), degraded but consistent */
static void test_S06_noisy_temperature_channel_degrades_consistently(void **state)
{
    sc_sim_config_t s;
    double w;
    (void)state;
    w = run_faulted(F_NOISY_TEMP, 0.0, &s);
    printf("    noisy accel y temperature: worst |err|/sigma %.2f, meas_rejected %u\n", w,
           g_out.res.counters.meas_rejected);
    assert_true(w < 4.5);
}

/* gyro z temperature reads 140 C (beyond the plausible range) from 200 s:
 * rejected, substituted */
static void test_S07_temperature_outside_range_is_rejected(void **state)
{
    sc_sim_config_t s;
    double w;
    (void)state;
    w = run_faulted(F_HOT_TEMP, 200.0, &s);
    printf("    140 C gyro z: rej_absurd %u substituted %u, worst %.2f\n",
           g_out.res.thermal.rej_absurd, g_out.res.counters.temp_substituted, w);
    assert_true(g_out.res.thermal.rej_absurd > 1000);
    assert_true(g_out.res.counters.temp_substituted > 1000);
    assert_true(w < 4.5);
}

/* 50 Hz vibration (aliased at the 100 Hz rate) on top of the motion */
static void test_S08_mains_vibration_stays_consistent(void **state)
{
    sc_sim_config_t s;
    double w;
    (void)state;
    w = run_faulted(F_VIB50, 0.0, &s);
    printf("    50 Hz vibration: worst |err|/sigma %.2f, meas_rejected %u of %u\n", w,
           g_out.res.counters.meas_rejected,
           g_out.res.counters.meas_rejected + g_out.res.counters.meas_used);
    assert_int_equal(g_out.res.counters.numeric_errors, 0);
    assert_true(w < 4.5);
}

/* A unit left static: the rotation-dependent parameters (scale factors,
 * misalignments, and what needs more than one attitude) cannot be learned:
 * their sigmas must stay near sigma0, and every error within its sigma. */
static void test_S09_static_unit_claims_no_false_confidence(void **state)
{
    sc_sim_config_t s;
    sc_config_t c;
    double w;
    int learned;
    (void)state;
    sc_sim_config_default(&s);
    s.seed = 31;
    sc_sim_plan_clear(&s);
    assert_int_equal(sc_sim_plan_static(&s, 570.0), SC_OK);
    sc_config_default(&c, SC_GRADE_NAV);
    assert_int_equal(run_sim(&s, &c, &g_out), 0);
    w = worst_ratio(&g_out);
    learned = n_learned(&g_out);
    printf("    static: %d parameters learned (clean plan: %d), worst |err|/sigma %.2f\n",
           learned, g_clean_learned, w);
    assert_true(w < 4.5);
    assert_true(learned <= 8); /* measured 4; the three-axis plan learns 30 */
}

/* Rotation about one instrument axis only (x along the table axis, no
 * re-mount): fewer parameters observable than with three; the rest keep
 * their sigmas, all errors within them. */
/* Bias instability: biases that wander (Gauss-Markov, 5 deg/h and 0.2 mg,
 * 600 s) on the short plan, MEMS grade. With the random walk that matches
 * them over the run (sigma sqrt(2 / tau)) in gyro_bias_rw / acc_bias_rw the
 * estimates are consistent; without it the bias sigmas claim more than the
 * errors allow. Pooled over 3 seeds and the 36 parameters. */
static void bias_runs(int with_walk, double *rms, double *worst, double *rms_bias)
{
    sc_sim_config_t s;
    sc_config_t c;
    double ss = 0.0, sb = 0.0;
    int seed, i, n = 0, nb = 0;
    *worst = 0.0;
    for (seed = 1; seed <= 3; seed++) {
        short_plan(&s, &c, (uint64_t)(60 + seed));
        s.grade = SC_GRADE_MEMS;
        s.gyro_bi_sigma = 5.0 * 4.84813681109536e-6;
        s.acc_bi_sigma = 0.2 * 9.80665e-3;
        s.gyro_bi_tau = s.acc_bi_tau = 600.0;
        assert_int_equal(sc_config_default(&c, SC_GRADE_MEMS), SC_OK);
        if (with_walk) {
            c.gyro_bias_rw = (sc_real_t)(s.gyro_bi_sigma * sqrt(2.0 / s.gyro_bi_tau));
            c.acc_bias_rw = (sc_real_t)(s.acc_bi_sigma * sqrt(2.0 / s.acc_bi_tau));
        }
        assert_int_equal(run_sim(&s, &c, &g_out), 0);
        assert_int_equal(g_out.res.counters.numeric_errors, 0);
        for (i = 0; i < SC_N_PARAMS; i++) {
            const double r = g_out.err[i] / g_out.sigma[i];
            const int k = SC_N_NAV + i;
            ss += r * r;
            n++;
            if (fabs(r) > *worst) {
                *worst = fabs(r);
            }
            if ((k >= SC_X_ACC_BIAS && k < SC_X_ACC_BIAS + 3) || (k >= SC_X_GYRO_BIAS && k < SC_X_GYRO_BIAS + 3)) {
                sb += r * r;
                nb++;
            }
        }
    }
    *rms = sqrt(ss / n);
    *rms_bias = sqrt(sb / nb);
}

static void test_S11_bias_instability_with_its_random_walk_is_consistent(void **state)
{
    double rms, worst, rmsb, rms0, worst0, rmsb0;
    (void)state;
    bias_runs(1, &rms, &worst, &rmsb);
    bias_runs(0, &rms0, &worst0, &rmsb0);
    printf("    wandering biases, with their random walk: RMS |err|/sigma %.2f (biases %.2f), worst %.2f; "
           "without: %.2f (biases %.2f), worst %.2f\n", rms, rmsb, worst, rms0, rmsb0, worst0);
    assert_true(rms >= 0.7 && rms <= 1.3);
    assert_true(worst < 4.0);
    assert_true(rmsb0 > 1.5 * rmsb); /* the walk is what makes it consistent */
}

static void test_S10_one_axis_rotation_keeps_unobservable_sigmas(void **state)
{
    sc_sim_config_t s;
    sc_config_t c;
    double w;
    int learned, k;
    (void)state;
    sc_sim_config_default(&s);
    s.seed = 31;
    sc_sim_plan_clear(&s);
    assert_int_equal(sc_sim_plan_static(&s, 60.0), SC_OK);
    for (k = 0; k < 2; k++) {
        assert_int_equal(sc_sim_plan_rotate(&s, 0, 10.0 * SC_SIM_DEG, 120.0), SC_OK);
        assert_int_equal(sc_sim_plan_static(&s, 10.0), SC_OK);
        assert_int_equal(sc_sim_plan_rotate(&s, 0, -10.0 * SC_SIM_DEG, 120.0), SC_OK);
        assert_int_equal(sc_sim_plan_static(&s, 10.0), SC_OK);
    }
    sc_config_default(&c, SC_GRADE_NAV);
    assert_int_equal(run_sim(&s, &c, &g_out), 0);
    w = worst_ratio(&g_out);
    learned = n_learned(&g_out);
    printf("    one axis: %d parameters learned (three axes: %d), worst |err|/sigma %.2f\n",
           learned, g_clean_learned, w);
    assert_true(w < 4.5);
    assert_true(learned <= 24); /* measured 17; the three-axis plan learns 30 */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_A01_lost_single_sample_is_bridged_and_counted),
        cmocka_unit_test(test_A02_lost_burst_within_max_bridge_is_bridged),
        cmocka_unit_test(test_A03_lost_burst_beyond_max_bridge_realigns),
        cmocka_unit_test(test_A04_repeated_sample_is_rejected),
        cmocka_unit_test(test_A05_reordered_pair_late_one_rejected_gap_bridged),
        cmocka_unit_test(test_A06_utime_backward_is_rejected),
        cmocka_unit_test(test_A07_time_jump_forward_uses_nominal_dt),
        cmocka_unit_test(test_A08_stalled_clock_rejects_then_realigns),
        cmocka_unit_test(test_A09_slow_clock_is_a_counted_time_anomaly),
        cmocka_unit_test(test_A10_saturation_and_fault_flags_are_rejected_and_bridged),
        cmocka_unit_test(test_A11_int32_extreme_counts_are_rejected),
        cmocka_unit_test(test_A12_null_arguments_are_refused),
        cmocka_unit_test(test_A13_dead_temperature_channel_is_substituted),
        cmocka_unit_test(test_A14_out_of_range_temperature_is_rejected),
        cmocka_unit_test(test_A15_stuck_temperature_channel_is_detected),
        cmocka_unit_test(test_A16_temperature_time_backward_is_rejected),
        cmocka_unit_test(test_H01_extreme_time_stamps_are_counted_jumps),
        cmocka_unit_test(test_H02_one_flipped_time_bit_is_one_anomaly),
        cmocka_unit_test(test_H03_impossible_checkpoint_contents_are_refused),
        cmocka_unit_test(test_H04_unusable_configurations_are_refused),
        cmocka_unit_test(test_H05_compensate_refuses_a_nan_lsb),
        cmocka_unit_test(test_H06_health_says_when_nothing_was_learned),
        cmocka_unit_test(test_H07_constant_temperature_never_stops_the_measurements),
        cmocka_unit_test(test_H08_large_turn_on_bias_and_scale_error_still_align),
        cmocka_unit_test(test_H09_slow_rotation_is_not_rest),
        cmocka_unit_test(test_H10_consumer_grade_aligns_a_large_bias),
        cmocka_unit_test(test_H11_hand_motion_is_measured_at_rest_only),
        cmocka_unit_test(test_H12_steady_turn_is_measured_with_motion_hand),
        cmocka_unit_test(test_H13_started_from_a_previous_result_aligns),
        cmocka_unit_test(test_S01_clean_short_plan_reference),
        cmocka_unit_test(test_S02_random_loss_is_bridged_and_consistent),
        cmocka_unit_test(test_S03_loss_bursts_realign_and_stay_consistent),
        cmocka_unit_test(test_S04_repeated_samples_in_motion_are_rejected),
        cmocka_unit_test(test_S05_stuck_temperature_channel_degrades_consistently),
        cmocka_unit_test(test_S06_noisy_temperature_channel_degrades_consistently),
        cmocka_unit_test(test_S07_temperature_outside_range_is_rejected),
        cmocka_unit_test(test_S08_mains_vibration_stays_consistent),
        cmocka_unit_test(test_S09_static_unit_claims_no_false_confidence),
        cmocka_unit_test(test_S10_one_axis_rotation_keeps_unobservable_sigmas),
        cmocka_unit_test(test_S11_bias_instability_with_its_random_walk_is_consistent),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

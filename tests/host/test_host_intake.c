/* test_host_intake.c - host_sim's receiver in-process (host_sim/hs_intake.h,
 * hs_units.h): malformed input (truncated payload, wrong fingerprint,
 * foreign message on our channel, oversized arrays, random bytes), unknown
 * unit_ids, too many units, refused configurations, seq gaps, duplicates
 * and the end of a run: never a crash, everything counted, and the good
 * data still calibrates. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "hs_intake.h"
#include "hs_units.h"
#include "sch_channels.h"
#include "selfcal_control_t.h"

#define RATE 100.0
#define DTH_LSB 1e-7
#define DV_LSB 1e-6
#define G 9.8155

static uint8_t g_buf[8192];
static hs_units_t g_units;
static hs_intake_t g_in;
static long g_ticks;

static void on_tick(void *user, hs_units_t *t, hs_unit_t *u, int64_t utime)
{
    (void)user;
    (void)t;
    (void)u;
    (void)utime;
    g_ticks++;
}

static int setup(void **state)
{
    (void)state;
    g_ticks = 0;
    hs_units_init(&g_units, SC_GRADE_NAV, 1000000, on_tick, NULL);
    hs_intake_init(&g_in, &g_units);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    hs_units_free(&g_units);
    return 0;
}

static void deliver(const char *channel, int len)
{
    hs_intake_message(&g_in, channel, g_buf, len);
}

static int enc_config(int32_t unit, double dth_lsb)
{
    selfcal_imu_config_t m;
    memset(&m, 0, sizeof m);
    m.unit_id = unit;
    m.sample_rate_hz = RATE;
    m.dtheta_lsb = dth_lsb;
    m.dv_lsb = DV_LSB;
    m.temp_lsb = 1.0 / 256.0;
    m.latitude = 0.973;
    m.gravity = G;
    m.name = (char *)"test unit";
    return selfcal_imu_config_t_encode(g_buf, 0, (int)sizeof g_buf, &m);
}

/* A static sample: gravity along z, no rotation (alignment needs this). */
static int enc_imu(int32_t unit, int32_t seq)
{
    selfcal_imu_raw_t m;
    memset(&m, 0, sizeof m);
    m.unit_id = unit;
    m.seq = seq;
    m.utime = (int64_t)(seq + 1) * 10000;
    m.dv[2] = (int32_t)(G / RATE / DV_LSB + 0.5);
    return selfcal_imu_raw_t_encode(g_buf, 0, (int)sizeof g_buf, &m);
}

static int enc_temperature(int32_t unit, int32_t seq)
{
    selfcal_temperature_t m;
    int i;
    memset(&m, 0, sizeof m);
    m.unit_id = unit;
    m.seq = seq;
    m.utime = (int64_t)seq * 100000;
    for (i = 0; i < 3; i++) {
        m.accel[i] = 25 * 256;
        m.gyro[i] = 25 * 256;
    }
    return selfcal_temperature_t_encode(g_buf, 0, (int)sizeof g_buf, &m);
}

static int enc_control(int32_t unit, const char *cmd)
{
    selfcal_control_t m;
    memset(&m, 0, sizeof m);
    m.unit_id = unit;
    m.command = (char *)cmd;
    return selfcal_control_t_encode(g_buf, 0, (int)sizeof g_buf, &m);
}

/* Unit 1 configured, then `n` samples with temperature readings. */
static void feed_unit1(int32_t seq0, int n)
{
    int k;
    for (k = 0; k < n; k++) {
        const int32_t seq = seq0 + k;
        deliver(SCH_CH_IMU_RAW, enc_imu(1, seq));
        if (seq % 10 == 0) {
            deliver(SCH_CH_TEMPERATURE, enc_temperature(1, seq / 10));
        }
    }
}

static const hs_unit_t *unit(int32_t id)
{
    int i;
    for (i = 0; i < g_units.n; i++) {
        if (g_units.unit[i].unit_id == id) {
            return &g_units.unit[i];
        }
    }
    return NULL;
}

static void test_good_stream_calibrates(void **state)
{
    sc_result_t r;
    (void)state;
    deliver(SCH_CH_IMU_CONFIG, enc_config(1, DTH_LSB));
    feed_unit1(0, 2000);
    assert_int_equal(g_units.n, 1);
    assert_int_equal(g_in.st.used[SCH_T_IMU_RAW], 2000);
    assert_int_equal(g_in.st.used[SCH_T_TEMPERATURE], 200);
    assert_int_equal(hs_intake_malformed(&g_in.st), 0);
    assert_int_equal(hs_unit_result(unit(1), &r), SC_OK);
    assert_int_equal(r.counters.samples, 2000);
    assert_int_equal(r.phase, SC_PHASE_RUNNING); /* aligned after 10 s static */
    assert_int_equal(g_ticks, 19);               /* one per second of stream */
}

static void test_malformed_messages_counted_and_skipped(void **state)
{
    sc_result_t r;
    int len, k;
    (void)state;
    deliver(SCH_CH_IMU_CONFIG, enc_config(1, DTH_LSB));
    feed_unit1(0, 500);
    /* truncated payloads, at every length */
    len = enc_imu(1, 500);
    for (k = 0; k < len; k++) {
        deliver(SCH_CH_IMU_RAW, k);
    }
    /* wrong fingerprint */
    len = enc_imu(1, 500);
    g_buf[3] ^= 1;
    deliver(SCH_CH_IMU_RAW, len);
    /* a foreign message on our channel: a temperature reading as a sample */
    deliver(SCH_CH_IMU_RAW, enc_temperature(1, 50));
    /* a control message on the truth channel */
    deliver(SCH_CH_TRUTH, enc_control(-1, "end"));
    /* trailing garbage after a good sample */
    len = enc_imu(1, 500);
    g_buf[len] = 0x42;
    deliver(SCH_CH_IMU_RAW, len + 1);
    feed_unit1(500, 500);
    assert_int_equal(g_in.st.malformed[SCH_T_IMU_RAW], len + 3);
    assert_int_equal(g_in.st.malformed[SCH_T_PARAMS], 1);
    assert_int_equal(g_in.st.reason[-SCH_WIRE_TRUNCATED], len);
    assert_int_equal(g_in.st.reason[-SCH_WIRE_FINGERPRINT], 3);
    assert_int_equal(g_in.st.reason[-SCH_WIRE_TRAILING], 1);
    assert_false(hs_intake_done(&g_in)); /* the "end" on the wrong channel did nothing */
    assert_int_equal(hs_unit_result(unit(1), &r), SC_OK);
    assert_int_equal(r.counters.samples, 1000); /* nothing good was lost */
    assert_int_equal(r.counters.lost, 0);
}

static void test_random_bytes_on_every_channel(void **state)
{
    static const char *const ch[] = {SCH_CH_IMU_CONFIG, SCH_CH_IMU_RAW, SCH_CH_TEMPERATURE,
                                     SCH_CH_TURNTABLE, SCH_CH_TRUTH, SCH_CH_CONTROL};
    uint64_t x = 12345;
    sc_result_t r;
    int it, c, k;
    (void)state;
    deliver(SCH_CH_IMU_CONFIG, enc_config(1, DTH_LSB));
    feed_unit1(0, 300);
    for (it = 0; it < 3000; it++) {
        for (c = 0; c < 6; c++) {
            const int len = (int)(x % 300);
            for (k = 0; k < len; k++) {
                x = x * 6364136223846793005ull + 1442695040888963407ull;
                g_buf[k] = (uint8_t)(x >> 56);
            }
            deliver(ch[c], len);
        }
    }
    feed_unit1(300, 300);
    assert_int_equal(hs_intake_malformed(&g_in.st), 6 * 3000);
    assert_int_equal(hs_unit_result(unit(1), &r), SC_OK);
    assert_int_equal(r.counters.samples, 600);
    assert_int_equal(g_units.n, 1);
}

static void test_unknown_units_and_too_many_units(void **state)
{
    int32_t id;
    (void)state;
    /* data of a unit that never sent imu_config_t: ignored, counted, no slot taken */
    deliver(SCH_CH_IMU_RAW, enc_imu(99, 0));
    deliver(SCH_CH_TEMPERATURE, enc_temperature(99, 0));
    assert_int_equal(g_units.n, 0);
    assert_int_equal(g_units.unknown_unit, 2);
    /* HS_MAX_UNITS streaming units at most; the rest are counted */
    for (id = 10; id < 10 + HS_MAX_UNITS; id++) {
        deliver(SCH_CH_IMU_CONFIG, enc_config(id, DTH_LSB));
        deliver(SCH_CH_IMU_RAW, enc_imu(id, 0));
    }
    for (; id < 10 + HS_MAX_UNITS + 2; id++) {
        deliver(SCH_CH_IMU_CONFIG, enc_config(id, DTH_LSB));
    }
    assert_int_equal(g_units.n, HS_MAX_UNITS);
    assert_int_equal(g_units.too_many_units, 2);
    assert_int_equal(g_units.evicted, 0);
    /* units are kept in unit_id order whatever the arrival order */
    deliver(SCH_CH_IMU_CONFIG, enc_config(3, DTH_LSB));
    assert_int_equal(g_units.n, HS_MAX_UNITS);
    assert_int_equal(g_units.unit[0].unit_id, 10);
}

static void test_refused_config_and_changes(void **state)
{
    (void)state;
    deliver(SCH_CH_IMU_CONFIG, enc_config(5, NAN)); /* well-formed, but absurd */
    deliver(SCH_CH_IMU_CONFIG, enc_config(6, -1e-7));
    deliver(SCH_CH_IMU_CONFIG, enc_config(5, INFINITY));
    assert_int_equal(g_units.bad_config, 3);
    /* a refused configuration takes no slot; it is counted per unit_id */
    assert_int_equal(g_units.n, 0);
    assert_int_equal(g_units.n_refused, 2);
    assert_int_equal(g_units.refused[0].unit_id, 5);
    assert_int_equal(g_units.refused[0].count, 2);
    assert_int_equal(g_units.refused[1].unit_id, 6);
    assert_int_equal(g_units.refused[1].count, 1);
    deliver(SCH_CH_IMU_RAW, enc_imu(5, 0));
    assert_null(unit(5));
    assert_int_equal(g_units.unknown_unit, 1);
    /* a valid configuration later starts the unit */
    deliver(SCH_CH_IMU_CONFIG, enc_config(5, DTH_LSB));
    assert_int_equal(unit(5)->configured, 1);
    /* a different configuration mid-run is ignored and counted */
    deliver(SCH_CH_IMU_CONFIG, enc_config(5, 2 * DTH_LSB));
    deliver(SCH_CH_IMU_CONFIG, enc_config(5, DTH_LSB));
    deliver(SCH_CH_IMU_CONFIG, enc_config(5, NAN));
    assert_int_equal(unit(5)->config_changes, 2);
    assert_true(unit(5)->stream.dtheta_lsb == DTH_LSB);
}

/* Issue 13, class 4: eight refused configurations (NaN LSB) and eight
 * valid ones of foreign unit_ids, all before the real unit's clean stream,
 * and again in the middle of it, cannot keep the real unit from a slot. */
static void test_foreign_configs_cannot_deny_service(void **state)
{
    sc_result_t r;
    int32_t id;
    int round;
    (void)state;
    for (round = 0; round < 3; round++) {
        for (id = 100; id < 100 + HS_MAX_UNITS; id++) {
            deliver(SCH_CH_IMU_CONFIG, enc_config(id, NAN));
        }
        for (id = 200; id < 200 + HS_MAX_UNITS; id++) {
            deliver(SCH_CH_IMU_CONFIG, enc_config(id, DTH_LSB));
        }
    }
    assert_int_equal(g_units.n, HS_MAX_UNITS); /* the valid foreign ones, idle */
    assert_int_equal(g_units.bad_config, 3 * HS_MAX_UNITS);
    assert_int_equal(g_units.n_refused, HS_MAX_UNITS);
    assert_int_equal(g_units.refused[0].count, 3);
    deliver(SCH_CH_IMU_CONFIG, enc_config(1, DTH_LSB));
    assert_non_null(unit(1));
    assert_int_equal(g_units.evicted, 1);
    feed_unit1(0, 1000);
    for (id = 200; id < 200 + 2 * HS_MAX_UNITS; id++) { /* more, mid-stream */
        deliver(SCH_CH_IMU_CONFIG, enc_config(id, id & 1 ? NAN : DTH_LSB));
    }
    feed_unit1(1000, 1000);
    assert_non_null(unit(1)); /* a streaming unit is never evicted */
    assert_int_equal(hs_unit_result(unit(1), &r), SC_OK);
    assert_int_equal(r.counters.samples, 2000);
    assert_int_equal(r.phase, SC_PHASE_RUNNING);
}

/* Issue 13, class 1: a utime with a flipped high bit (+2^62, and others)
 * neither hangs the tick loop nor reaches the library; an absurd jump is
 * counted, and a clock that really stepped is followed after
 * HS_REBASE_RUN samples. */
static void test_absurd_time_jumps(void **state)
{
    sc_result_t r;
    int bit;
    long ticks;
    (void)state;
    deliver(SCH_CH_IMU_CONFIG, enc_config(1, DTH_LSB));
    feed_unit1(0, 1000);
    ticks = g_ticks;
    for (bit = 33; bit < 64; bit++) { /* 33: +2.4 h, 62: +2^62 us, 63: the sign */
        selfcal_imu_raw_t m;
        memset(&m, 0, sizeof m);
        m.unit_id = 1;
        m.seq = 1000;
        m.utime = (int64_t)((uint64_t)1001 * 10000 ^ ((uint64_t)1 << bit));
        m.dv[2] = (int32_t)(G / RATE / DV_LSB + 0.5);
        deliver(SCH_CH_IMU_RAW, selfcal_imu_raw_t_encode(g_buf, 0, (int)sizeof g_buf, &m));
    }
    {
        selfcal_imu_raw_t m; /* INT64_MIN + 10 and INT64_MAX: outside HS_UTIME_LIMIT */
        memset(&m, 0, sizeof m);
        m.unit_id = 1;
        m.seq = 1000;
        m.utime = INT64_MIN + 10;
        deliver(SCH_CH_IMU_RAW, selfcal_imu_raw_t_encode(g_buf, 0, (int)sizeof g_buf, &m));
        m.seq = 1001;
        m.utime = INT64_MAX;
        deliver(SCH_CH_IMU_RAW, selfcal_imu_raw_t_encode(g_buf, 0, (int)sizeof g_buf, &m));
    }
    assert_int_equal(unit(1)->time_jumps, 31 + 2);
    assert_int_equal(g_units.time_jumps, 31 + 2);
    assert_int_equal(g_ticks, ticks); /* no tick from a dropped sample */
    feed_unit1(1000, 1000);
    assert_int_equal(hs_unit_result(unit(1), &r), SC_OK);
    assert_int_equal(r.counters.samples, 2000); /* only the damaged ones lost */
    assert_int_equal(r.counters.time_anomalies, 0);
    assert_true(g_ticks >= ticks + 9 && g_ticks <= ticks + 11); /* 10 s of stream */
    /* a real clock step of 10 days: after HS_REBASE_RUN samples, followed */
    {
        int k;
        for (k = 0; k < 20; k++) {
            selfcal_imu_raw_t m;
            memset(&m, 0, sizeof m);
            m.unit_id = 1;
            m.seq = 2000 + k;
            m.utime = (int64_t)864000 * 1000000 + (int64_t)k * 10000;
            m.dv[2] = (int32_t)(G / RATE / DV_LSB + 0.5);
            deliver(SCH_CH_IMU_RAW, selfcal_imu_raw_t_encode(g_buf, 0, (int)sizeof g_buf, &m));
        }
    }
    assert_int_equal(unit(1)->time_rebases, 1);
    assert_int_equal(unit(1)->time_jumps, 33 + HS_REBASE_RUN - 1);
    assert_int_equal(hs_unit_result(unit(1), &r), SC_OK);
    assert_int_equal(r.counters.samples, 2000 + 20 - (HS_REBASE_RUN - 1));
}

static void test_seq_gaps_and_duplicates(void **state)
{
    sc_result_t r;
    (void)state;
    deliver(SCH_CH_IMU_CONFIG, enc_config(1, DTH_LSB));
    feed_unit1(0, 1500);
    feed_unit1(1503, 500);  /* 3 lost */
    feed_unit1(2010, 500);  /* 7 lost */
    deliver(SCH_CH_IMU_RAW, enc_imu(1, 2509)); /* a duplicate */
    assert_int_equal(unit(1)->seq_lost, 10);
    assert_int_equal(hs_unit_result(unit(1), &r), SC_OK);
    assert_int_equal(r.counters.lost, 10); /* the library counts the same */
    assert_int_equal(r.counters.rej_duplicate, 1);
    assert_int_equal(hs_rejected_samples(&r.counters), 1);
    assert_int_equal(unit(1)->imu_rejected, 1);
}

static void test_end_of_run(void **state)
{
    long ticks;
    (void)state;
    deliver(SCH_CH_IMU_CONFIG, enc_config(1, DTH_LSB));
    deliver(SCH_CH_IMU_CONFIG, enc_config(2, DTH_LSB));
    feed_unit1(0, 100);
    deliver(SCH_CH_CONTROL, enc_control(1, "pause")); /* unknown command */
    assert_int_equal(g_in.st.control_unknown, 1);
    deliver(SCH_CH_CONTROL, enc_control(1, "start"));
    assert_int_equal(g_in.st.control_unknown, 1);
    ticks = g_ticks;
    deliver(SCH_CH_CONTROL, enc_control(1, "end")); /* unit 1 only */
    assert_int_equal(g_ticks, ticks + 1);           /* its final estimate */
    assert_true(unit(1)->ended);
    assert_false(hs_intake_done(&g_in));
    deliver(SCH_CH_IMU_RAW, enc_imu(1, 100));
    assert_int_equal(unit(1)->after_end, 1);
    deliver(SCH_CH_CONTROL, enc_control(-1, "end"));
    assert_true(hs_intake_done(&g_in));
    assert_true(unit(2)->ended);
    deliver(SCH_CH_ESTIMATE, enc_control(-1, "end")); /* not an input channel */
    assert_int_equal(g_in.st.other_channel, 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_good_stream_calibrates, setup, teardown),
        cmocka_unit_test_setup_teardown(test_malformed_messages_counted_and_skipped, setup, teardown),
        cmocka_unit_test_setup_teardown(test_random_bytes_on_every_channel, setup, teardown),
        cmocka_unit_test_setup_teardown(test_unknown_units_and_too_many_units, setup, teardown),
        cmocka_unit_test_setup_teardown(test_refused_config_and_changes, setup, teardown),
        cmocka_unit_test_setup_teardown(test_foreign_configs_cannot_deny_service, setup, teardown),
        cmocka_unit_test_setup_teardown(test_absurd_time_jumps, setup, teardown),
        cmocka_unit_test_setup_teardown(test_seq_gaps_and_duplicates, setup, teardown),
        cmocka_unit_test_setup_teardown(test_end_of_run, setup, teardown),
    };
    return cmocka_run_group_tests_name("host: host_sim intake of bad input", tests, NULL, NULL);
}

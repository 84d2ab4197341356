/* test_host_replay.c - log replay as processes: the generator is
 * deterministic for a seed, host_sim --log is deterministic (same log ->
 * byte-identical JSON and trace), and a log salted with malformed and
 * foreign messages, damaged bytes and unknown units gives exactly the
 * clean log's result, with every bad item counted; a log cut short ends
 * the run cleanly. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <lcm/eventlog.h>
#include "ht_util.h"
#include "sch_logread.h"
#include "sch_channels.h"
#include "selfcal_imu_raw_t.h"
#include "selfcal_temperature_t.h"
#include "selfcal_params_t.h"
#include "selfcal_control_t.h"

#define CLEAN "--duration 300 --seed 9 --units 2"
#define N_SALT 10       /* salted places */
#define GARBAGE 333     /* bytes of garbage in the middle of the file */

static void generate(const char *name, const char *args)
{
    assert_int_equal(ht_sh("%s --log %s %s --quiet", HT_GEN, ht_path(name), args), 0);
}

static void replay(const char *log, const char *json, const char *trace)
{
    assert_int_equal(ht_sh("%s --log %s --out %s --trace %s --quiet 2>/dev/null", HT_HOST_SIM,
                           ht_path(log), ht_path(json), ht_path(trace)),
                     0);
}

/* A damaged log: exit status 3 (issue 13: no silent "ok"), the same result
 * written; 0 with --accept-damage. */
static void replay_damaged(const char *log, const char *json, const char *trace)
{
    assert_int_equal(ht_sh("%s --log %s --out %s --trace %s --quiet 2>/dev/null", HT_HOST_SIM,
                           ht_path(log), ht_path(json), ht_path(trace)),
                     3);
    assert_int_equal(ht_sh("%s --log %s --out %s --trace %s --quiet --accept-damage 2>/dev/null",
                           HT_HOST_SIM, ht_path(log), ht_path(json), ht_path(trace)),
                     0);
}

static void test_generator_deterministic(void **state)
{
    (void)state;
    generate("a.lcmlog", CLEAN);
    generate("b.lcmlog", CLEAN);
    generate("c.lcmlog", "--duration 300 --seed 10 --units 2");
    assert_true(ht_same_file(ht_path("a.lcmlog"), ht_path("b.lcmlog")));
    assert_false(ht_same_file(ht_path("a.lcmlog"), ht_path("c.lcmlog")));
}

static void test_replay_deterministic(void **state)
{
    (void)state;
    generate("a.lcmlog", CLEAN);
    replay("a.lcmlog", "a1.json", "a1.csv");
    replay("a.lcmlog", "a2.json", "a2.csv");
    assert_true(ht_same_file(ht_path("a1.json"), ht_path("a2.json")));
    assert_true(ht_same_file(ht_path("a1.csv"), ht_path("a2.csv")));
}

static void put(lcm_eventlog_t *l, const char *channel, const void *data, int len, int64_t ts)
{
    lcm_eventlog_event_t e;
    memset(&e, 0, sizeof e);
    e.timestamp = ts;
    e.channellen = (int32_t)strlen(channel);
    e.datalen = len;
    e.channel = (char *)channel;
    e.data = (void *)data;
    assert_int_equal(lcm_eventlog_write_event(l, &e), 0);
}

/* The bad items injected at one place, after a sample `good` of unit 1. */
static void salt(lcm_eventlog_t *l, const uint8_t *good, int len, int64_t ts)
{
    uint8_t b[512];
    selfcal_imu_raw_t m;
    selfcal_temperature_t t;
    selfcal_params_t p;
    selfcal_control_t c;
    int n;
    put(l, SCH_CH_IMU_RAW, good, len - 7, ts); /* truncated payload */
    memcpy(b, good, (size_t)len);
    b[0] ^= 0x80;
    put(l, SCH_CH_IMU_RAW, b, len, ts); /* wrong fingerprint */
    memset(&t, 0, sizeof t);
    t.unit_id = 1;
    n = selfcal_temperature_t_encode(b, 0, (int)sizeof b, &t);
    put(l, SCH_CH_IMU_RAW, b, n, ts); /* a foreign type on our channel */
    assert_true(selfcal_imu_raw_t_decode(good, 0, len, &m) == len);
    m.unit_id = 99;
    n = selfcal_imu_raw_t_encode(b, 0, (int)sizeof b, &m);
    put(l, SCH_CH_IMU_RAW, b, n, ts); /* a unit nobody configured */
    memset(&p, 0, sizeof p);
    p.unit_id = 1;
    n = selfcal_params_t_encode(b, 0, (int)sizeof b, &p);
    b[28] = b[29] = b[30] = b[31] = 0xFF; /* n = -1 */
    put(l, SCH_CH_TRUTH, b, n, ts);
    put(l, "SOMEONE_ELSE", good, len, ts); /* another channel */
    memset(&c, 0, sizeof c);
    c.unit_id = -1;
    c.command = (char *)"reboot";
    n = selfcal_control_t_encode(b, 0, (int)sizeof b, &c);
    put(l, SCH_CH_CONTROL, b, n, ts); /* a command host_sim does not know */
}

/* Copies src to dst, salting N_SALT places and writing GARBAGE raw bytes
 * in the middle; with cut > 0, stops (mid-event) after `cut` events. */
static void salted_copy(const char *src, const char *dst, long cut)
{
    sch_logread_t r;
    lcm_eventlog_t *l = lcm_eventlog_create(dst, "w");
    long k = 0, imu = 0;
    assert_non_null(l);
    assert_int_equal(sch_logread_open(&r, src), 0);
    while (sch_logread_next(&r) == 1 && (cut <= 0 || k < cut)) {
        put(l, r.channel, r.data, r.datalen, r.timestamp);
        if (strcmp(r.channel, SCH_CH_IMU_RAW) == 0 && ++imu % 5000 == 0 && imu / 5000 <= N_SALT) {
            salt(l, r.data, r.datalen, r.timestamp);
        }
        if (++k == 20000) {
            char junk[GARBAGE];
            memset(junk, 0xA5, sizeof junk);
            assert_int_equal(fwrite(junk, 1, sizeof junk, l->f), sizeof junk);
        }
    }
    if (cut > 0) { /* half an event at the end */
        assert_int_equal(fwrite("\xED\xA1\xDA\x01\0\0\0\0\0\0", 1, 10, l->f), 10);
    }
    sch_logread_close(&r);
    lcm_eventlog_destroy(l);
}

static void test_salted_log_gives_the_clean_result(void **state)
{
    ht_result_t clean, salted;
    int u, i;
    (void)state;
    generate("a.lcmlog", CLEAN);
    salted_copy(ht_path("a.lcmlog"), ht_path("s.lcmlog"), 0);
    replay("a.lcmlog", "a.json", "a.csv");
    replay_damaged("s.lcmlog", "s.json", "s.csv");
    assert_int_equal(ht_load_result(ht_path("a.json"), &clean), 0);
    assert_int_equal(ht_load_result(ht_path("s.json"), &salted), 0);
    assert_int_equal(salted.n, 2); /* unit 99 never became a unit */
    for (u = 0; u < 2; u++) {
        assert_int_equal(salted.unit[u].samples, clean.unit[u].samples);
        assert_int_equal(salted.unit[u].lost_samples, 0);
        for (i = 0; i < clean.unit[u].n; i++) {
            assert_true(salted.unit[u].p[i].estimate == clean.unit[u].p[i].estimate);
            assert_true(salted.unit[u].p[i].sigma == clean.unit[u].p[i].sigma);
        }
    }
    printf("    salted log: %.0f refused (%.0f truncated, %.0f wrong fingerprint, %.0f bad size), "
           "%.0f unknown unit, %.0f other channel, %.0f unknown command, %.0f bytes skipped\n",
           hj_num(salted.input, "malformed", -1), hj_num(salted.input, "truncated", -1),
           hj_num(salted.input, "wrong_fingerprint", -1), hj_num(salted.input, "bad_size", -1),
           hj_num(salted.input, "unknown_unit", -1), hj_num(salted.input, "log_other_channels", -1),
           hj_num(salted.input, "control_unknown", -1),
           hj_num(salted.input, "log_skipped_bytes", -1));
    assert_int_equal(hj_num(salted.input, "malformed", -1), 4 * N_SALT);
    assert_int_equal(hj_num(salted.input, "truncated", -1), N_SALT);
    assert_int_equal(hj_num(salted.input, "wrong_fingerprint", -1), 2 * N_SALT);
    assert_int_equal(hj_num(salted.input, "bad_size", -1), N_SALT);
    assert_int_equal(hj_num(salted.input, "unknown_unit", -1), N_SALT);
    assert_int_equal(hj_num(salted.input, "log_other_channels", -1), N_SALT);
    assert_int_equal(hj_num(salted.input, "control_unknown", -1), N_SALT);
    assert_int_equal(hj_num(salted.input, "log_resyncs", -1), 1);
    assert_int_equal(hj_num(salted.input, "log_skipped_bytes", -1), GARBAGE);
    assert_int_equal(hj_num(salted.input, "end", -1), 1);
    ht_free_result(&clean);
    ht_free_result(&salted);
}

static void test_log_cut_short_ends_cleanly(void **state)
{
    ht_result_t r;
    (void)state;
    generate("a.lcmlog", CLEAN);
    salted_copy(ht_path("a.lcmlog"), ht_path("cut.lcmlog"), 30000);
    replay_damaged("cut.lcmlog", "cut.json", "cut.csv");
    assert_int_equal(ht_load_result(ht_path("cut.json"), &r), 0);
    assert_int_equal(r.n, 2);
    assert_true(r.unit[0].samples > 10000 && r.unit[0].samples < 30000);
    assert_int_equal(hj_num(r.input, "log_truncated", -1), 1);
    assert_int_equal(hj_num(r.input, "end", -1), 0);
    ht_free_result(&r);
}

static void test_bad_command_lines(void **state)
{
    (void)state;
    assert_int_equal(ht_sh("%s --log 2>/dev/null", HT_HOST_SIM), 2);
    assert_int_equal(ht_sh("%s --log x --lcm 2>/dev/null", HT_HOST_SIM), 2);
    assert_int_equal(ht_sh("%s --log x --grade fog 2>/dev/null", HT_HOST_SIM), 2);
    assert_int_equal(ht_sh("%s --log %s 2>/dev/null", HT_HOST_SIM, ht_path("none.lcmlog")), 1);
    assert_int_equal(ht_sh("%s --help >/dev/null", HT_HOST_SIM), 0);
    assert_int_equal(ht_sh("%s 2>/dev/null", HT_GEN), 2);
    assert_int_equal(ht_sh("%s --log x --profile arctic 2>/dev/null", HT_GEN), 2);
    assert_int_equal(ht_sh("%s --log x --units 9 2>/dev/null", HT_GEN), 2);
    assert_int_equal(ht_sh("%s --log x --duration 20 2>/dev/null", HT_GEN), 2);
    assert_int_equal(ht_sh("%s --log /nonexistent/dir/x 2>/dev/null", HT_GEN), 1);
    assert_int_equal(ht_sh("%s --help >/dev/null", HT_GEN), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_generator_deterministic),
        cmocka_unit_test(test_replay_deterministic),
        cmocka_unit_test(test_salted_log_gives_the_clean_result),
        cmocka_unit_test(test_log_cut_short_ends_cleanly),
        cmocka_unit_test(test_bad_command_lines),
    };
    return cmocka_run_group_tests_name("host: log replay, determinism, damaged logs", tests, NULL,
                                       NULL);
}

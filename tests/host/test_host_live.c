/* test_host_live.c - live LCM: sc_gen and host_sim as separate processes
 * over UDP multicast, inside private network namespaces (unshare -n), so
 * that it works on any machine and disturbs nothing: one namespace over
 * loopback (ttl=0), and two namespaces joined by a veth pair (ttl=1) as a
 * turntable PC and a calibration PC; lcm-logger records the loopback run,
 * host_sim's SELFCAL_ESTIMATE included, and the recording replays to the
 * live result. Where namespaces are unavailable
 * (not root, no unshare) the tests are skipped with a message. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "ht_util.h"
#include "sch_logread.h"
#include "sch_msgs.h"
#include "selfcal_params_t.h"

#define GEN_ARGS "--seed 3 --duration 300 --utime0 0"
#define SPEED "100"

static int namespaces_available(void)
{
    static int known = -1;
    if (known < 0) {
        known = ht_sh("unshare -n true 2>/dev/null && command -v ip >/dev/null && "
                      "command -v nsenter >/dev/null") == 0;
        if (!known) {
            printf("    SKIPPED: private network namespaces are unavailable here (needs root, "
                   "unshare, ip and nsenter)\n");
        }
    }
    return known;
}

/* The same experiment from a log file: what live must reproduce. */
static void reference(ht_result_t *ref)
{
    static int done;
    if (!done) {
        assert_int_equal(ht_sh("%s --log %s " GEN_ARGS " --quiet", HT_GEN, ht_path("ref.lcmlog")), 0);
        assert_int_equal(ht_sh("%s --log %s --out %s --quiet 2>/dev/null", HT_HOST_SIM,
                               ht_path("ref.lcmlog"), ht_path("ref.json")),
                         0);
        done = 1;
    }
    assert_int_equal(ht_load_result(ht_path("ref.json"), ref), 0);
}

/* Live result against the log result: identical when nothing was lost. */
static void check_live(const char *label, const char *json)
{
    ht_result_t live, ref;
    const ht_unit_t *u;
    int i;
    reference(&ref);
    assert_int_equal(ht_load_result(json, &live), 0);
    assert_int_equal(live.n, 1);
    u = &live.unit[0];
    printf("    %s: %ld samples received, %ld lost, ended by \"end\": %s\n", label, u->samples,
           u->lost_samples, hj_num(live.input, "end", 0) ? "yes" : "no");
    assert_true(hj_num(live.input, "end", 0) == 1);
    assert_int_equal(hj_num(live.input, "malformed", -1), 0);
    assert_true(u->samples + u->lost_samples <= ref.unit[0].samples);
    if (u->lost_samples == 0 && u->samples == ref.unit[0].samples) {
        for (i = 0; i < u->n; i++) {
            assert_true(u->p[i].estimate == ref.unit[0].p[i].estimate);
            assert_true(u->p[i].sigma == ref.unit[0].p[i].sigma);
        }
        printf("    %s: bit-identical to the log replay\n", label);
    } else {
        /* the network lost samples (a loaded machine): still a good result */
        ht_print_unit(label, u, 4.0);
        assert_true(u->samples > ref.unit[0].samples * 9 / 10);
        assert_true(ht_worst_z(u, NULL, NULL, NULL) < 4.0);
    }
    ht_free_result(&live);
    ht_free_result(&ref);
}

/* What lcm-logger recorded: host_sim's estimates (1 Hz of stream time and
 * at the end), and a log that host_sim replays to the live result. */
static void check_recording(void)
{
    sch_logread_t lr;
    ht_result_t live, rec;
    long estimates = 0;
    int i;
    char *report = ht_slurp(ht_path("report.txt"), NULL);
    /* host_sim's own count: one per second of stream, one at the end */
    assert_non_null(report);
    assert_non_null(strstr(report, "published 300 estimates on SELFCAL_ESTIMATE (0 failed)"));
    free(report);
    if (sch_logread_open(&lr, ht_path("recorded.lcmlog")) != 0) {
        printf("    (lcm-logger not installed: recording not checked)\n");
        return;
    }
    while (sch_logread_next(&lr) == 1) {
        selfcal_params_t m;
        if (strcmp(lr.channel, "SELFCAL_ESTIMATE") != 0) {
            continue;
        }
        assert_int_equal(sch_msg_check(SCH_T_PARAMS, lr.data, lr.datalen), SCH_WIRE_OK);
        assert_true(selfcal_params_t_decode(lr.data, 0, lr.datalen, &m) == lr.datalen);
        assert_int_equal(m.unit_id, 1);
        assert_int_equal(m.n, 36);
        assert_string_equal(m.names[0], "acc.bias.x");
        assert_true(m.sigmas[0] > 0.0);
        selfcal_params_t_decode_cleanup(&m);
        estimates++;
    }
    sch_logread_close(&lr);
    /* host_sim publishes one per second of stream and one at the end (300);
     * lcm-logger (LCM's default queue of 30) may drop some at this pace */
    printf("    lcm-logger recorded %ld SELFCAL_ESTIMATE messages over 300 s (300 sent)\n",
           estimates);
    assert_true(estimates > 200 && estimates <= 300);
    assert_int_equal(ht_sh("%s --log %s --out %s --quiet 2>/dev/null", HT_HOST_SIM,
                           ht_path("recorded.lcmlog"), ht_path("recorded.json")),
                     0);
    assert_int_equal(ht_load_result(ht_path("live.json"), &live), 0);
    assert_int_equal(ht_load_result(ht_path("recorded.json"), &rec), 0);
    assert_int_equal(rec.n, 1);
    if (rec.unit[0].samples == live.unit[0].samples &&
        rec.unit[0].lost_samples == live.unit[0].lost_samples) {
        for (i = 0; i < rec.unit[0].n; i++) {
            assert_true(rec.unit[0].p[i].estimate == live.unit[0].p[i].estimate);
        }
        printf("    replay of the lcm-logger recording: identical to the live result\n");
    } else {
        printf("    lcm-logger dropped messages (%ld samples vs %ld live): not compared\n",
               rec.unit[0].samples, live.unit[0].samples);
    }
    ht_free_result(&live);
    ht_free_result(&rec);
}

static void test_live_over_loopback(void **state)
{
    (void)state;
    if (!namespaces_available()) {
        skip();
    }
    assert_int_equal(ht_sh_bounded(HT_NETNS_LIMIT_S, "unshare -n bash %s/netns_run.sh loopback %s %s " GEN_ARGS " --speed " SPEED,
                           HOST_TEST_DIR, HOST_BIN_DIR, ht_dir()),
                     0);
    check_live("loopback, ttl=0", ht_path("live.json"));
    check_recording();
}

static void test_live_two_hosts_over_veth(void **state)
{
    (void)state;
    if (!namespaces_available()) {
        skip();
    }
    assert_int_equal(ht_sh_bounded(HT_NETNS_LIMIT_S, "unshare -n bash %s/netns_run.sh veth 1 %s %s " GEN_ARGS " --speed " SPEED,
                           HOST_TEST_DIR, HOST_BIN_DIR, ht_dir()),
                     0);
    check_live("two namespaces over veth, ttl=1", ht_path("live.json"));
}

/* Issue 13: with a fake lcm-logger first on PATH that ignores SIGINT and
 * SIGTERM (LCM's Python package installs such a wrapper), the run still
 * ends within its bound and records with the real lcm-logger. */
static void test_shadowed_lcm_logger_does_not_hang(void **state)
{
    FILE *f;
    (void)state;
    if (!namespaces_available()) {
        skip();
    }
    assert_int_equal(ht_sh("mkdir -p %s", ht_path("fakebin")), 0);
    f = fopen(ht_path("fakebin/lcm-logger"), "w");
    assert_non_null(f);
    fputs("#!/bin/sh\ntrap '' INT TERM\nwhile :; do sleep 1; done\n", f);
    fclose(f);
    assert_int_equal(ht_sh("chmod +x %s", ht_path("fakebin/lcm-logger")), 0);
    assert_int_equal(ht_sh_bounded(120, "PATH=%s:$PATH unshare -n bash %s/netns_run.sh loopback "
                                        "%s %s --duration 60 --utime0 0 --speed 100",
                                   ht_path("fakebin"), HOST_TEST_DIR, HOST_BIN_DIR, ht_dir()),
                     0);
    if (ht_sh("test -s %s", ht_path("recorded.lcmlog")) == 0) {
        printf("    the real lcm-logger recorded the run; the fake on PATH was never started\n");
    }
    /* no fake left running (the bracket keeps pgrep's own shell out) */
    assert_int_equal(ht_sh("pgrep -f '%s/fakebi[n]/lcm-logger' >/dev/null", ht_dir()), 1);
}

/* ttl=0 keeps the datagrams on the sending machine: the other PC hears
 * nothing, and host_sim ends on its timeout with no unit. */
static void test_ttl0_stays_on_the_machine(void **state)
{
    ht_result_t r;
    (void)state;
    if (!namespaces_available()) {
        skip();
    }
    assert_int_equal(ht_sh_bounded(HT_NETNS_LIMIT_S, "HOST_TIMEOUT=1 unshare -n bash %s/netns_run.sh veth 0 %s %s "
                           "--duration 60 --speed 100",
                           HOST_TEST_DIR, HOST_BIN_DIR, ht_dir()),
                     0);
    assert_int_equal(ht_load_result(ht_path("live.json"), &r), 0);
    assert_int_equal(r.n, 0);
    assert_int_equal(hj_num(r.input, "messages", -1), 0);
    ht_free_result(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_live_over_loopback),
        cmocka_unit_test(test_live_two_hosts_over_veth),
        cmocka_unit_test(test_ttl0_stays_on_the_machine),
        cmocka_unit_test(test_shadowed_lcm_logger_does_not_hang),
    };
    return cmocka_run_group_tests_name("host: live LCM in network namespaces", tests, NULL, NULL);
}

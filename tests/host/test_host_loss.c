/* test_host_loss.c - live LCM under loss, sc_gen and host_sim as separate
 * processes over UDP multicast in a private network namespace
 * (netns_run.sh loopback):
 *   - host_sim fed faster than it reads: SIGSTOPped for 2 s in the middle
 *     of a 100x real-time run with a 256 KB receive buffer, so the kernel
 *     drops what does not fit (counted by the kernel as RcvbufErrors);
 *   - random loss of 2% of the datagrams by netem on loopback (skipped with
 *     a message where the kernel has no sch_netem);
 *   - a rate-limited link (tbf just below the offered rate): the queue
 *     drops bursts.
 * In each: host_sim does not crash, ends on "end", reports the lost
 * samples (library and seq gaps agree, and equal what the generator sent
 * minus what host_sim received, up to samples lost at the very start or end,
 * which no seq gap can show), and every parameter stays within 4 sigma of
 * the truth (SELFCAL_TRUTH, re-sent every second of stream: losing some is
 * harmless). Skipped without root/unshare. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "ht_util.h"

/* Samples lost before the first or after the last received one are no seq
 * gap, so no receiver can count them; tbf drops in bursts, and a burst at
 * the stream's end was 12 samples once on a loaded machine (the limit was
 * 10). One second of stream at 100 Hz. */
#define EDGE_TOLERANCE 100

static int namespaces_available(void)
{
    static int known = -1;
    if (known < 0) {
        known = ht_sh("unshare -n true 2>/dev/null && command -v ip >/dev/null && "
                      "command -v nsenter >/dev/null && command -v tc >/dev/null") == 0;
        if (!known) {
            printf("    SKIPPED: private network namespaces or tc are unavailable here (needs "
                   "root, unshare, ip, nsenter and tc from iproute2)\n");
        }
    }
    return known;
}

/* sc_gen's summary: how many messages of each kind it published. */
typedef struct {
    long imu, temperature, config, truth, turntable, control;
    long failed; /* publications the sender's transport refused (ENOBUFS under tbf) */
} gen_sent_t;

static void parse_gen(gen_sent_t *g)
{
    char *t = ht_slurp(ht_path("gen.txt"), NULL);
    const char *p;
    long missing = -1;
    assert_non_null(t);
    p = strstr(t, "simulated in");
    assert_non_null(p);
    p = strchr(p, ':');
    assert_non_null(p);
    assert_int_equal(sscanf(p, ": %ld IMU samples (%ld missing from seq), %ld temperature, %ld "
                               "config, %ld truth, %ld turntable, %ld control; %ld publications "
                               "failed",
                            &g->imu, &missing, &g->temperature, &g->config, &g->truth,
                            &g->turntable, &g->control, &g->failed),
                     8);
    assert_int_equal(missing, 0);
    free(t);
}

/* The kernel's counts (netns_run.sh's net.txt): the root qdisc's drops and
 * UDP RcvbufErrors. */
static void parse_net(long *qdisc_dropped, long *rcvbuf_errors)
{
    char *t = ht_slurp(ht_path("net.txt"), NULL);
    const char *p;
    long v[9];
    *qdisc_dropped = *rcvbuf_errors = -1;
    assert_non_null(t);
    p = strstr(t, "(dropped ");
    if (p != NULL) {
        sscanf(p, "(dropped %ld", qdisc_dropped);
    }
    p = strstr(t, "Udp: ");
    p = p != NULL ? strstr(p + 5, "Udp: ") : NULL; /* the line of numbers */
    if (p != NULL && sscanf(p, "Udp: %ld %ld %ld %ld %ld %ld %ld %ld %ld", &v[0], &v[1], &v[2],
                            &v[3], &v[4], &v[5], &v[6], &v[7], &v[8]) >= 5) {
        *rcvbuf_errors = v[4];
    }
    free(t);
}

/* Runs the experiment with the faults in env; 0, or 77 if unavailable. */
static int run(const char *env, const char *gen_args)
{
    const int rc = ht_sh_bounded(HT_NETNS_LIMIT_S, "%s unshare -n bash %s/netns_run.sh loopback %s %s %s", env,
                         HOST_TEST_DIR, HOST_BIN_DIR, ht_dir(), gen_args);
    if (rc == 77) {
        char *t = ht_slurp(ht_path("tc.txt"), NULL);
        printf("    SKIPPED: the qdisc is unavailable here (%s)\n",
               t != NULL && t[0] != 0 ? strtok(t, "\n") : "tc failed");
        free(t);
        return 77;
    }
    assert_int_equal(rc, 0);
    return 0;
}

/* What every lossy run must show; min_lost_frac/max_lost_frac bound the share of
 * IMU samples lost. */
static void check(const char *label, double min_lost_frac, double max_lost_frac)
{
    gen_sent_t g;
    ht_result_t r;
    const ht_unit_t *u;
    const hj_t *intake;
    long received, before_config, seq_lost, dropped, sent_all, qd, rbe, i;
    int n_truth = 0;
    double worst;
    const char *worst_name = "";
    parse_gen(&g);
    parse_net(&qd, &rbe);
    assert_int_equal(ht_load_result(ht_path("live.json"), &r), 0);
    assert_int_equal(r.n, 1);
    u = &r.unit[0];
    intake = hj_get(u->json, "intake");
    assert_non_null(intake);
    received = (long)hj_num(intake, "imu_messages", -1);
    before_config = (long)hj_num(intake, "before_config", -1);
    seq_lost = (long)hj_num(intake, "seq_lost", -1);
    dropped = g.imu - received - before_config;
    sent_all = g.imu + g.temperature + g.config + g.truth + g.turntable + g.control;
    printf("    %s: sc_gen sent %ld IMU samples, host_sim received %ld (+%ld before its "
           "configuration): %ld dropped; host_sim reports %ld lost (seq gaps %ld), %.2f %%\n",
           label, g.imu, received, before_config, dropped, u->lost_samples, seq_lost,
           100.0 * (double)u->lost_samples / (double)g.imu);
    printf("    %s: all messages: %ld sent, %ld received (%ld missing); the kernel counted "
           "%ld dropped by the qdisc, %ld by full receive buffers (both include host_sim's own "
           "SELFCAL_ESTIMATE)\n",
           label, sent_all, (long)hj_num(r.input, "messages", -1),
           sent_all - (long)hj_num(r.input, "messages", -1), qd, rbe);
    assert_true(hj_num(r.input, "end", 0) == 1);
    assert_int_equal(hj_num(r.input, "malformed", -1), 0);
    assert_int_equal(u->lost_samples, seq_lost);
    assert_int_equal(u->samples, received);
    /* a sample that arrives after a later one (reordered on the way) is
     * received, counted lost when the later one showed the gap, and then
     * rejected as out of order: lost over-counts the network's drops by
     * exactly those */
    {
        const hj_t *cn = hj_get(u->json, "counters");
        const long rej_order = (long)hj_num(cn, "rej_order", -1);
        printf("    %s: %ld publications refused at the sender, %ld samples arrived out of "
               "order\n", label, g.failed, rej_order);
        assert_true(rej_order >= 0);
        assert_true(dropped - (u->lost_samples - rej_order) >= 0);
    }
    assert_true(dropped - u->lost_samples <= EDGE_TOLERANCE);
    assert_true((double)u->lost_samples >= min_lost_frac * (double)g.imu);
    assert_true((double)u->lost_samples <= max_lost_frac * (double)g.imu);
    for (i = 0; i < u->n; i++) {
        n_truth += u->p[i].has_truth;
    }
    assert_int_equal(n_truth, u->n); /* the truth arrived (re-sent every second) */
    worst = ht_worst_z(u, NULL, NULL, &worst_name);
    printf("    %s: worst |error|/sigma %.2f (%s), limit 4\n", label, worst, worst_name);
    ht_print_unit(label, u, 4.0);
    assert_true(worst >= 0.0 && worst < 4.0);
    ht_free_result(&r);
}

static void test_receiver_stopped_buffer_overflows(void **state)
{
    (void)state;
    if (!namespaces_available()) {
        skip();
    }
    run("HOST_STOP_AT=1.5 HOST_STOP_FOR=2 HOST_URL_OPTS='&recv_buf_size=262144'",
        "--seed 4 --duration 600 --utime0 0 --speed 100");
    check("SIGSTOP 2 s at 100x", 0.05, 0.6);
}

/* Power loss of the calibration PC in the middle of a live run: host_sim
 * (--checkpoint every 30 s of stream) SIGKILLed and restarted at once with
 * --resume while the generator goes on. The samples it had received since
 * the last checkpoint and those sent while it was down are lost, and must
 * be reported as such: the restored seq state makes them one seq gap. */
static void test_killed_and_resumed_live(void **state)
{
    char env[1024];
    ht_result_t r;
    const hj_t *ck;
    char *t;
    (void)state;
    if (!namespaces_available()) {
        skip();
    }
    snprintf(env, sizeof env, "HOST_KILL_AT=2 HOST_ARGS='--checkpoint %s --checkpoint-every 30'",
             ht_path("live-ck"));
    run(env, "--seed 10 --duration 600 --utime0 0 --speed 100");
    check("SIGKILL at 2 s, --resume", 0.0001, 0.2);
    assert_int_equal(ht_load_result(ht_path("live.json"), &r), 0);
    ck = hj_get(r.doc, "checkpoint");
    assert_non_null(ck);
    assert_string_equal(hj_str(ck, "resume"), "resumed");
    printf("    SIGKILL at 2 s, --resume: restarted from record %g at %.0f s of stream, %g "
           "records saved after\n",
           hj_num(ck, "resumed_seq", -1), hj_num(ck, "resumed_stream_s", -1),
           hj_num(ck, "saves", -1));
    ht_free_result(&r);
    t = ht_slurp(ht_path("host.txt"), NULL);
    assert_non_null(t);
    assert_non_null(strstr(t, "resuming 1 unit(s)"));
    free(t);
}

static void test_netem_random_loss(void **state)
{
    (void)state;
    if (!namespaces_available()) {
        skip();
    }
    if (run("TC_QDISC='netem loss 2%'", "--seed 8 --duration 300 --utime0 0 --speed 100") ==
        77) {
        skip();
    }
    check("netem loss 2%", 0.01, 0.035);
}

static void test_rate_limited_link(void **state)
{
    (void)state;
    if (!namespaces_available()) {
        skip();
    }
    if (run("TC_QDISC='tbf rate 12mbit burst 16kb limit 32kb'",
            "--seed 9 --duration 300 --utime0 0 --speed 100") == 77) {
        skip();
    }
    check("tbf 12 Mbit/s", 0.0005, 0.4);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_receiver_stopped_buffer_overflows),
        cmocka_unit_test(test_killed_and_resumed_live),
        cmocka_unit_test(test_netem_random_loss),
        cmocka_unit_test(test_rate_limited_link),
    };
    return cmocka_run_group_tests_name("host: live LCM under loss", tests, NULL, NULL);
}

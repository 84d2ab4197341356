/* test_host_hand.c - sc_gen's hand plans (--plan hand --hand ferraris|poses)
 * and hand re-mounts (--remount hand): the logs are deterministic and
 * host_sim reads every sample of them (none lost, rejected or saturated
 * away); every new option refuses values outside its range. The paper's
 * plan with hand re-mounts, calibrated with --motion hand (rests and the
 * table's steady turns measured, the hand's moves only propagated), is
 * consistent for the nav and mems grades, and so are the hand sessions
 * with the mems grade; with the consumer grade they are run and printed,
 * not asserted (some seeds are not consistent: make hand-report). */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "ht_util.h"

/* The IMU sample count sc_gen reports on stderr ("... N IMU samples"). */
static long gen_samples(const char *err_path)
{
    char *txt = ht_slurp(err_path, NULL);
    const char *p;
    long n = -1;
    assert_non_null(txt);
    p = strstr(txt, " IMU samples");
    if (p != NULL) {
        while (p > txt && p[-1] >= '0' && p[-1] <= '9') {
            p--;
        }
        n = strtol(p, NULL, 10);
    }
    free(txt);
    return n;
}

/* sc_gen ARGS --log NAME.lcmlog, host_sim on it; checks that every sample
 * arrived; returns the sample count. */
static long gen_and_read(const char *name, const char *args, const char *grade)
{
    char log[512], out[600], err[600];
    ht_result_t r;
    long n;
    snprintf(log, sizeof log, "%s", ht_path(name));
    snprintf(out, sizeof out, "%s.json", log);
    snprintf(err, sizeof err, "%s.err", log);
    assert_int_equal(ht_sh("%s --log %s --grade %s %s 2>%s", HT_GEN, log, grade, args, err), 0);
    n = gen_samples(err);
    assert_true(n > 0);
    assert_int_equal(ht_sh("%s --log %s --out %s --grade %s --quiet 2>/dev/null", HT_HOST_SIM, log,
                           out, grade),
                     0);
    assert_int_equal(ht_load_result(out, &r), 0);
    assert_int_equal(r.n, 1);
    assert_int_equal(r.unit[0].samples, n);
    assert_int_equal(r.unit[0].lost_samples, 0);
    assert_int_equal(r.unit[0].rejected_samples, 0);
    assert_int_equal(hj_num(r.input, "end", 0), 1);
    assert_int_equal(hj_num(r.input, "malformed", -1), 0);
    printf("    sc_gen %s (%s): %ld samples, %.1f s, none lost; host_sim: phase %s, health %s "
           "(table mode)\n",
           args, grade, n, r.unit[0].duration_s, hj_str(r.unit[0].json, "phase"),
           hj_str(r.unit[0].json, "health"));
    ht_free_result(&r);
    return n;
}

static void test_ferraris_log_read_without_loss(void **state)
{
    long n;
    (void)state;
    n = gen_and_read("ferraris.lcmlog", "--plan hand --hand ferraris --seed 3", "mems");
    /* six faces of 9 s, twelve moves, three 3-turn spins at 900 deg/s */
    assert_true(n > 8000 && n < 12000);
    /* deterministic: the same options give the same bytes, another seed not */
    assert_int_equal(ht_sh("%s --log %s --grade mems --plan hand --hand ferraris --seed 3 --quiet",
                           HT_GEN, ht_path("ferraris2.lcmlog")),
                     0);
    assert_true(ht_same_file(ht_path("ferraris.lcmlog"), ht_path("ferraris2.lcmlog")));
    assert_int_equal(ht_sh("%s --log %s --grade mems --plan hand --hand ferraris --seed 4 --quiet",
                           HT_GEN, ht_path("ferraris3.lcmlog")),
                     0);
    assert_false(ht_same_file(ht_path("ferraris.lcmlog"), ht_path("ferraris3.lcmlog")));
}

static void test_poses_log_read_without_loss(void **state)
{
    long n;
    (void)state;
    n = gen_and_read("poses.lcmlog",
                     "--plan hand --hand poses --poses 30 --hand-rate 200 --hand-acc 8 "
                     "--tremor 0.05 --tremor-mm 0.3",
                     "mems");
    assert_true(n > 30 * 400);
}

static void test_hand_remount_log_read_without_loss(void **state)
{
    (void)state;
    gen_and_read("remount.lcmlog", "--remount hand --duration 900", "nav");
    gen_and_read("remount-custom.lcmlog",
                 "--plan custom --cycles x:60:10,y:60:10,z:60:10 --remount hand --t-remount 20",
                 "mems");
}

/* RMS and worst |error| / sigma over every parameter with a truth. */
static double worst_z(const ht_unit_t *u, double *rms)
{
    double w = 0.0, ss = 0.0;
    int i, n = 0;
    for (i = 0; i < u->n; i++) {
        const double z = fabs(u->p[i].estimate - u->p[i].truth) / u->p[i].sigma;
        assert_true(u->p[i].has_truth);
        w = fmax(w, z);
        ss += z * z;
        n++;
    }
    *rms = sqrt(ss / n);
    return w;
}

/* sc_gen GEN_ARGS, then host_sim --grade GRADE --motion hand HOST_ARGS;
 * prints and returns the worst |error| / sigma (RMS in *rms, health in
 * health). */
static double calibrate(const char *name, const char *gen_args, const char *grade,
                        const char *host_args, double *rms, char *health, size_t n)
{
    char log[512], out[600];
    ht_result_t r;
    double w;
    snprintf(log, sizeof log, "%s", ht_path(name));
    snprintf(out, sizeof out, "%s.json", log);
    assert_int_equal(ht_sh("%s --log %s --grade %s %s --quiet", HT_GEN, log, grade, gen_args), 0);
    assert_int_equal(ht_sh("%s --log %s --out %s --grade %s %s --quiet 2>/dev/null", HT_HOST_SIM,
                           log, out, grade, host_args),
                     0);
    assert_int_equal(ht_load_result(out, &r), 0);
    assert_int_equal(r.n, 1);
    w = worst_z(&r.unit[0], rms);
    snprintf(health, n, "%s", hj_str(r.unit[0].json, "health"));
    printf("    %s --grade %s, host_sim %s: RMS |error|/sigma %.2f, worst %.2f, health %s, "
           "moving %ld of %ld cycles\n", gen_args, grade, host_args, *rms, w, health,
           (long)hj_num(hj_get(r.unit[0].json, "counters"), "moving", -1),
           (long)hj_num(hj_get(r.unit[0].json, "counters"), "cycles", -1));
    ht_free_result(&r);
    return w;
}

static double calibrate_hand(const char *name, const char *gen_args, const char *grade, double *rms,
                             char *health, size_t n)
{
    return calibrate(name, gen_args, grade, "--motion hand", rms, health, n);
}

/* calibrate_hand, then: RMS error/sigma in [0.7, 1.3], worst below 4, health ok. */
static void assert_consistent(const char *name, const char *gen_args, const char *grade)
{
    char health[64];
    double rms;
    const double w = calibrate_hand(name, gen_args, grade, &rms, health, sizeof health);
    assert_true(rms >= 0.7 && rms <= 1.3);
    assert_true(w < 4.0);
    assert_string_equal(health, "ok");
}

static void test_hand_remounts_are_consistent_with_motion_hand(void **state)
{
    (void)state;
    assert_consistent("rm-nav.lcmlog", "--remount hand --seed 3", "nav");
    assert_consistent("rm-mems.lcmlog", "--remount hand --seed 3", "mems");
}

/* The hand sessions with the mems grade (poses of 12 s: its alignment takes
 * 10 s) are consistent and healthy with --motion hand. */
static void test_mems_hand_sessions_are_consistent(void **state)
{
    (void)state;
    assert_consistent("hm-ferraris.lcmlog", "--plan hand --hand ferraris --hand-rest 12 --seed 3", "mems");
    assert_consistent("hm-poses.lcmlog", "--plan hand --hand poses --hand-rest 12 --seed 3", "mems");
}

/* The consumer grade's hand sessions (seeds 3, 4, 5 of both plans): one
 * pass is linearised at errors of a few percent and is printed only (some
 * end inconsistent or diverged); two passes (--passes 2) are healthy and,
 * pooled, consistent (docs/MODEL-NOTES.md "Large initial errors"). */
static void test_consumer_hand_sessions_two_passes(void **state)
{
    static const char *const plans[] = {"ferraris", "poses"};
    char gen[128], name[64], health[64];
    double rms, ss = 0.0;
    int k, seed, n = 0;
    (void)state;
    for (k = 0; k < 2; k++) {
        for (seed = 3; seed <= 5; seed++) {
            snprintf(gen, sizeof gen, "--plan hand --hand %s --seed %d", plans[k], seed);
            snprintf(name, sizeof name, "hc-%s-%d.lcmlog", plans[k], seed);
            (void)calibrate(name, gen, "consumer", "--motion hand", &rms, health, sizeof health);
            assert_true(calibrate(name, gen, "consumer", "--motion hand --passes 2", &rms, health,
                                  sizeof health) < 4.0);
            assert_string_equal(health, "ok");
            ss += rms * rms;
            n++;
        }
    }
    rms = sqrt(ss / n);
    printf("    --passes 2, the six sessions pooled: RMS |error|/sigma %.2f\n", rms);
    assert_true(rms >= 0.7 && rms <= 1.3);
}

/* sc_gen PLAN --seed SEED's consumer unit with its six scale factors 10 %
 * off (nominal LSBs 10 % off): the sc_gen arguments that draw it into gen. */
static void lsb10_unit(const char *plan, int seed, char *gen, size_t n)
{
    char drawn[512], truth[512];
    snprintf(drawn, sizeof drawn, "%s", ht_path("lsb10-drawn.txt"));
    snprintf(truth, sizeof truth, "%s-%d", ht_path("lsb10-truth.txt"), seed);
    assert_int_equal(ht_sh("%s --log %s --grade consumer %s --seed %d --write-truth %s --quiet",
                           HT_GEN, ht_path("lsb10-draw.lcmlog"), plan, seed, drawn),
                     0);
    assert_int_equal(ht_sh("awk '$1 ~ /^(acc.gamma|gyro.theta).(xx|yy|zz)$/ {"
                           "$2 = (++n %% 2 ? 0.1 : -0.1)} {print}' %s > %s && "
                           "test $(grep -cE '^(acc.gamma|gyro.theta).(xx|yy|zz) -?0.1$' %s) = 6",
                           drawn, truth, truth),
                     0);
    snprintf(gen, n, "%s --seed %d --truth %s", plan, seed, truth);
}

/* Nominal LSBs 10 % off (all six scale factors of a consumer unit on the
 * three-cycle table plan): two passes converge and are consistent. */
static void test_lsb_10_percent_two_passes(void **state)
{
    char gen[800], health[64];
    double rms;
    (void)state;
    lsb10_unit("", 3, gen, sizeof gen);
    (void)calibrate("lsb10.lcmlog", gen, "consumer", "", &rms, health, sizeof health);
    assert_true(calibrate("lsb10.lcmlog", gen, "consumer", "--passes 2", &rms, health,
                          sizeof health) < 4.0);
    assert_true(rms >= 0.7 && rms <= 1.3);
    assert_string_equal(health, "ok");
}

/* The same unit in a hand session of 30 poses: seed 3 diverges in one
 * pass and is consistent in two. Seed 4 fails in the first pass (in double
 * it diverges so far that its estimate is no configuration: sc_config_check
 * refuses it as a priori values; in float it ends in a numeric error):
 * the second pass starts from the user's values again and repeats the
 * first, and the result says so (the same health twice) instead of the
 * unit being refused and missing from the result. */
static void test_lsb_10_percent_hand_sessions(void **state)
{
    char gen[800], health[64];
    double rms;
    ht_result_t r;
    (void)state;
    lsb10_unit("--plan hand --hand poses", 3, gen, sizeof gen);
    (void)calibrate("lsb10h3.lcmlog", gen, "consumer", "--motion hand", &rms, health, sizeof health);
    assert_string_not_equal(health, "ok");
    assert_true(calibrate("lsb10h3.lcmlog", gen, "consumer", "--motion hand --passes 2", &rms,
                          health, sizeof health) < 4.0);
    assert_true(rms >= 0.7 && rms <= 1.3);
    assert_string_equal(health, "ok");
    lsb10_unit("--plan hand --hand poses", 4, gen, sizeof gen);
    (void)calibrate("lsb10h4.lcmlog", gen, "consumer", "--motion hand --passes 2", &rms, health,
                    sizeof health);
    assert_string_not_equal(health, "ok");
    assert_int_equal(ht_load_result(ht_path("lsb10h4.lcmlog.json"), &r), 0);
    assert_int_equal(r.n, 1);
    assert_int_equal(ht_sh("grep -q '\"pass_health\": \\[\"%s\", \"%s\"\\]' %s", health, health,
                           ht_path("lsb10h4.lcmlog.json")),
                     0);
    ht_free_result(&r);
}

/* Where one pass is already linear (mems, the paper's table plan), a
 * second pass, started from the first's estimate with three of its sigmas
 * (the gyro biases' the user's) and put back on the user's prior at its
 * end, moves no estimate by more than 1.5 of the first pass's sigmas and
 * grows no sigma by more than 1 %; it stays consistent; and where the
 * first pass deferred the magnitude (its second-order term bounded by the
 * a priori accelerometer covariance) the second uses it: some accelerometer
 * sigmas shrink to under half, their errors with them. */
static void test_second_pass_of_a_linear_first(void **state)
{
    char log[512], o1[600], o2[600];
    ht_result_t a, b;
    double move = 0.0, grow = 0.0, shrink = 1.0, ss1 = 0.0, ss2 = 0.0;
    int i, n = 0;
    (void)state;
    snprintf(log, sizeof log, "%s", ht_path("lin.lcmlog"));
    snprintf(o1, sizeof o1, "%s.1.json", log);
    snprintf(o2, sizeof o2, "%s.2.json", log);
    assert_int_equal(ht_sh("%s --log %s --grade mems --seed 3 --quiet", HT_GEN, log), 0);
    assert_int_equal(ht_sh("%s --log %s --out %s --grade mems --quiet 2>/dev/null", HT_HOST_SIM,
                           log, o1),
                     0);
    assert_int_equal(ht_sh("%s --log %s --out %s --grade mems --passes 2 --quiet 2>/dev/null",
                           HT_HOST_SIM, log, o2),
                     0);
    assert_int_equal(ht_load_result(o1, &a), 0);
    assert_int_equal(ht_load_result(o2, &b), 0);
    assert_int_equal(a.unit[0].n, b.unit[0].n);
    for (i = 0; i < a.unit[0].n; i++) {
        const ht_param_t *p = &a.unit[0].p[i], *q = &b.unit[0].p[i];
        const double d = fabs(q->estimate - p->estimate) / p->sigma, r = q->sigma / p->sigma;
        assert_string_equal(p->name, q->name);
        move = d > move ? d : move;
        grow = r > grow ? r : grow;
        if (r < shrink && strncmp(p->name, "acc.", 4) == 0) {
            shrink = r;
        }
        if (p->has_truth) {
            /* both passes' errors in the first pass's sigmas */
            ss1 += (p->estimate - p->truth) * (p->estimate - p->truth) / (p->sigma * p->sigma);
            ss2 += (q->estimate - q->truth) * (q->estimate - q->truth) / (p->sigma * p->sigma);
            n++;
        }
    }
    printf("    pass 2 vs pass 1: largest move %.2f sigma1, sigma ratio max %.3f, smallest "
           "accelerometer one %.3f; RMS error in sigma1 %.2f -> %.2f over %d\n",
           move, grow, shrink, sqrt(ss1 / n), sqrt(ss2 / n), n);
    assert_true(n >= 30);
    assert_true(move <= 1.5);
    assert_true(grow <= 1.01);
    assert_true(shrink < 0.5);
    assert_true(sqrt(ss2 / n) <= sqrt(ss1 / n));
    {
        /* the second pass consistent in its own sigmas */
        double rms;
        const double w = worst_z(&b.unit[0], &rms);
        printf("    --passes 2: RMS |error|/sigma %.2f, worst %.2f, health %s\n", rms, w,
               hj_str(b.unit[0].json, "health"));
        assert_true(w < 4.0);
        assert_true(rms >= 0.7 && rms <= 1.3);
        assert_string_equal(hj_str(b.unit[0].json, "health"), "ok");
    }
    ht_free_result(&a);
    ht_free_result(&b);
    assert_int_equal(ht_sh("grep -q '\"pass_health\": \\[\"[a-z_]*\", \"ok\"\\]' %s", o2), 0);
}

/* --passes: a whole number in [1, 5], for --log alone. */
static void test_passes_refused(void **state)
{
    static const char *const bad[] = {"--passes 0", "--passes 6", "--passes 1.5", "--passes x",
                                      "--passes 2 --trace t.csv", "--passes 2 --publish",
                                      "--passes 2 --checkpoint ."};
    size_t k;
    (void)state;
    for (k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        assert_int_equal(ht_sh("%s --log /dev/null %s 2>/dev/null", HT_HOST_SIM, bad[k]), 2);
    }
    assert_int_equal(ht_sh("%s --lcm --passes 2 2>/dev/null", HT_HOST_SIM), 2);
}

static void test_hand_options_out_of_range(void **state)
{
    static const char *const bad[] = {
        "--plan hand --hand-acc 21",       "--plan hand --hand-acc -1",
        "--plan hand --hand-rate 5",       "--plan hand --hand-rate 301",
        "--plan hand --spin-rate 901",     "--plan hand --spin-rate 10",
        "--plan hand --spin-turns 0",      "--plan hand --spin-turns 11",
        "--plan hand --hand-rest 1",       "--plan hand --hand-rest 61",
        "--plan hand --poses 5",           "--plan hand --poses 61",
        "--plan hand --tremor 0.6",        "--plan hand --tremor-mm 6",
        "--plan hand --hand sideways",     "--remount juggle",
        "--plan hand --duration 100",      "--remount hand --t-remount 5",
        "--plan handy",                    "--plan multi-axis --hand poses",
    };
    size_t k;
    (void)state;
    for (k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        const int rc = ht_sh("%s --log %s %s 2>%s", HT_GEN, ht_path("bad.lcmlog"), bad[k],
                             ht_path("bad.err"));
        if (rc != 2) {
            printf("    sc_gen %s: exit %d, not 2\n", bad[k], rc);
        }
        assert_int_equal(rc, 2);
    }
    assert_int_equal(ht_sh("%s --help | grep -q -- '--hand-acc MS2'", HT_GEN), 0);
    /* --hand alone selects the hand plan: the same log as with --plan hand */
    assert_int_equal(ht_sh("%s --log %s --hand poses --poses 6 --quiet", HT_GEN, ht_path("h1.lcmlog")),
                     0);
    assert_int_equal(ht_sh("%s --log %s --plan hand --hand poses --poses 6 --quiet", HT_GEN,
                           ht_path("h2.lcmlog")),
                     0);
    assert_true(ht_same_file(ht_path("h1.lcmlog"), ht_path("h2.lcmlog")));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ferraris_log_read_without_loss),
        cmocka_unit_test(test_poses_log_read_without_loss),
        cmocka_unit_test(test_hand_remount_log_read_without_loss),
        cmocka_unit_test(test_hand_remounts_are_consistent_with_motion_hand),
        cmocka_unit_test(test_mems_hand_sessions_are_consistent),
        cmocka_unit_test(test_consumer_hand_sessions_two_passes),
        cmocka_unit_test(test_lsb_10_percent_two_passes),
        cmocka_unit_test(test_lsb_10_percent_hand_sessions),
        cmocka_unit_test(test_second_pass_of_a_linear_first),
        cmocka_unit_test(test_passes_refused),
        cmocka_unit_test(test_hand_options_out_of_range),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

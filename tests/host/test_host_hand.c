/* test_host_hand.c - sc_gen's hand plans (--plan hand --hand ferraris|poses)
 * and hand re-mounts (--remount hand): the logs are deterministic and
 * host_sim reads every sample of them (none lost, rejected or saturated
 * away); every new option refuses values outside its range. Calibration
 * accuracy on hand motion is not asserted (the library's front end for it
 * is issue 14's later work): host_sim's phase and health are printed. */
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
           "(hand motion is later work)\n",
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
        cmocka_unit_test(test_hand_options_out_of_range),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

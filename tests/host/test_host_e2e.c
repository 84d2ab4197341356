/* test_host_e2e.c - end to end through a log file: sc_gen -> LCM log ->
 * host_sim -> result JSON, both grades, default three-cycle plan (37 min at
 * 100 Hz), in both temperature regimes (self-heating record, thermal
 * chamber), several seeds: every parameter within 4 sigma of the truth,
 * the normalised errors consistent with the sigmas, and health ok. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include "ht_util.h"

/* Generates, replays, loads; checks what every run must satisfy. */
static void run(const char *gen_args, const char *hs_args, ht_result_t *r)
{
    assert_int_equal(ht_sh("%s --log %s %s --quiet", HT_GEN, ht_path("e2e.lcmlog"), gen_args), 0);
    assert_int_equal(ht_sh("%s --log %s --out %s %s --quiet 2>/dev/null", HT_HOST_SIM,
                           ht_path("e2e.lcmlog"), ht_path("e2e.json"), hs_args),
                     0);
    assert_int_equal(ht_load_result(ht_path("e2e.json"), r), 0);
    assert_true(r->n >= 1);
    assert_int_equal(hj_num(r->input, "malformed", -1), 0);
    assert_true(hj_num(r->input, "end", 0) == 1);
}

static void regime(const char *grade, const char *profile)
{
    const int seeds[] = {1, 2, 3};
    double ss = 0.0, worst = 0.0;
    int n = 0, k;
    for (k = 0; k < 3; k++) {
        char args[128], label[64];
        ht_result_t r;
        const ht_unit_t *u;
        const char *wname = "";
        double w;
        char hs_args[32];
        snprintf(args, sizeof args, "--grade %s --profile %s --seed %d", grade, profile,
                 seeds[k]);
        snprintf(hs_args, sizeof hs_args, "--grade %s", grade);
        run(args, hs_args, &r);
        u = &r.unit[0];
        assert_int_equal(u->n, 36);
        assert_int_equal(u->samples, 222000);
        assert_int_equal(u->lost_samples, 0);
        assert_int_equal(u->rejected_samples, 0);
        assert_true(fabs(u->t_ref - 25.0) < 1e-12);
        w = ht_worst_z(u, &ss, &n, &wname);
        snprintf(label, sizeof label, "%s %s seed %d", grade, profile, seeds[k]);
        {
            const char *h = hj_str(u->json, "health");
            assert_non_null(h);
            assert_string_equal(h, "ok");
        }
        ht_print_unit(label, u, 3.0);
        worst = fmax(worst, w);
        assert_true(w < 4.0);
        ht_free_result(&r);
    }
    printf("    %s %s, 3 seeds x 36 parameters: RMS |error|/sigma %.2f, worst %.2f\n", grade,
           profile, sqrt(ss / n), worst);
    assert_int_equal(n, 3 * 36);
    assert_true(sqrt(ss / n) > 0.6 && sqrt(ss / n) < 1.5);
}

static void test_nav_self_heating_within_4_sigma(void **state)
{
    (void)state;
    regime("nav", "self-heating");
}

static void test_nav_chamber_within_4_sigma(void **state)
{
    (void)state;
    regime("nav", "chamber");
}

/* Measured: self-heating RMS 0.71 / 0.82 / 1.07 (worst 2.6), chamber 0.87 /
 * 0.85 / 0.81 (worst 2.2) over seeds 1-3. */
static void test_mems_self_heating_within_4_sigma(void **state)
{
    (void)state;
    regime("mems", "self-heating");
}

static void test_mems_chamber_within_4_sigma(void **state)
{
    (void)state;
    regime("mems", "chamber");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_nav_self_heating_within_4_sigma),
        cmocka_unit_test(test_nav_chamber_within_4_sigma),
        cmocka_unit_test(test_mems_self_heating_within_4_sigma),
        cmocka_unit_test(test_mems_chamber_within_4_sigma),
    };
    return cmocka_run_group_tests_name("host: end to end through a log, both grades", tests, NULL,
                                       NULL);
}

/* test_host_golden.c - the golden regression: a small committed log
 * (tests/host/golden/golden.lcmlog, 60 s, nav, seed 7) replayed by
 * host_sim and compared with the committed expected result of this build's
 * real type (expected-double.json, expected-float.json), so that any
 * numerical change is deliberate: `make host-golden` (and SC_REAL=float)
 * rewrites the expected files, and the diff shows in review.
 *
 * Tolerances, in units of the expected sigma: double 1e-6, float 1e-4
 * (the same real type on another compiler or libm may differ in the last
 * bits; float's rounding amplifies that more). Counters must match
 * exactly. The other real type's expected result is compared too, loosely
 * (0.02 sigma; measured 0.001), and the largest difference printed. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "ht_util.h"
#include "sc_types.h"

#define GOLDEN_DIR HOST_TEST_DIR "/golden"
#define GOLDEN_LOG GOLDEN_DIR "/golden.lcmlog"
#if SC_REAL_DOUBLE
#define MINE "double"
#define OTHER "float"
#define TOL 1e-6
#else
#define MINE "float"
#define OTHER "double"
#define TOL 1e-4
#endif
#define CROSS_TOL 0.02

/* Largest |difference| / expected sigma over estimates and sigmas. */
static double compare(const ht_result_t *got, const ht_result_t *exp, int strict,
                      const char **where)
{
    double worst = 0.0;
    int u, i;
    assert_int_equal(got->n, exp->n);
    for (u = 0; u < exp->n; u++) {
        const ht_unit_t *a = &got->unit[u], *b = &exp->unit[u];
        assert_int_equal(a->unit_id, b->unit_id);
        assert_int_equal(a->n, b->n);
        if (strict) {
            assert_int_equal(a->samples, b->samples);
            assert_int_equal(a->lost_samples, b->lost_samples);
            assert_int_equal(a->rejected_samples, b->rejected_samples);
        }
        for (i = 0; i < b->n; i++) {
            const double de = fabs(a->p[i].estimate - b->p[i].estimate) / b->p[i].sigma;
            const double ds = fabs(a->p[i].sigma - b->p[i].sigma) / b->p[i].sigma;
            assert_string_equal(a->p[i].name, b->p[i].name);
            assert_int_equal(a->p[i].has_truth, b->p[i].has_truth);
            if (a->p[i].has_truth) {
                assert_true(a->p[i].truth == b->p[i].truth);
            }
            if (!(de <= worst && ds <= worst)) {
                worst = fmax(de, ds);
                *where = b->p[i].name;
                if (isnan(de) || isnan(ds)) {
                    return NAN;
                }
            }
        }
    }
    return worst;
}

static void replay(ht_result_t *got)
{
    size_t n = 0;
    char *log = ht_slurp(GOLDEN_LOG, &n);
    assert_non_null(log);
    free(log);
    printf("    golden log: %zu bytes\n", n);
    assert_true(n < 1000000);
    assert_int_equal(ht_sh("%s --log %s --out %s --quiet 2>/dev/null", HT_HOST_SIM, GOLDEN_LOG,
                           ht_path("golden.json")),
                     0);
    assert_int_equal(ht_load_result(ht_path("golden.json"), got), 0);
}

static void test_golden_log_reproduces_expected_result(void **state)
{
    ht_result_t got, exp;
    const char *where = "-";
    double d;
    (void)state;
    replay(&got);
    if (ht_load_result(GOLDEN_DIR "/expected-" MINE ".json", &exp) != 0) {
        printf("    no expected result for %s: run `make host-golden SC_REAL=%s`\n", MINE, MINE);
        fail();
    }
    d = compare(&got, &exp, 1, &where);
    printf("    %s build vs expected-%s.json: largest difference %.3g sigma (%s), tolerance %g\n",
           MINE, MINE, d, where, TOL);
    assert_true(d <= TOL);
    ht_free_result(&got);
    ht_free_result(&exp);
}

static void test_golden_float_and_double_agree(void **state)
{
    ht_result_t got, exp;
    const char *where = "-";
    double d;
    (void)state;
    replay(&got);
    if (ht_load_result(GOLDEN_DIR "/expected-" OTHER ".json", &exp) != 0) {
        printf("    no expected result for %s: run `make host-golden SC_REAL=%s`\n", OTHER, OTHER);
        fail();
    }
    d = compare(&got, &exp, 0, &where);
    printf("    %s build vs expected-%s.json: largest difference %.3g sigma (%s), tolerance %g\n",
           MINE, OTHER, d, where, CROSS_TOL);
    assert_true(d <= CROSS_TOL);
    ht_free_result(&got);
    ht_free_result(&exp);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_golden_log_reproduces_expected_result),
        cmocka_unit_test(test_golden_float_and_double_agree),
    };
    return cmocka_run_group_tests_name("host: golden regression", tests, NULL, NULL);
}

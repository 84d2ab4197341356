/* test_host_golden.c - the golden regression: a small log (60 s, nav,
 * seed 7) written by sc_gen, which is deterministic for a seed; its CRC-32
 * and size are committed (tests/host/golden/golden-log.txt), so a change of
 * the generator's output fails here and is deliberate too. The log is
 * replayed by host_sim and compared with the committed expected result of this build's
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
#include "sc_crc.h"

#define GOLDEN_DIR HOST_TEST_DIR "/golden"
#define GOLDEN_FP GOLDEN_DIR "/golden-log.txt"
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
    unsigned long want_crc = 0, want_n = 0;
    char *fp = ht_slurp(GOLDEN_FP, NULL), *log;
    const char *line;
    uint32_t crc;
    assert_non_null(fp);
    line = strchr(fp, '\n'); /* after the comment line */
    assert_non_null(line);
    assert_int_equal(sscanf(line + 1, "%lx %lu", &want_crc, &want_n), 2);
    free(fp);
    assert_int_equal(ht_sh("%s --log %s --grade nav --seed 7 --duration 60 --quiet", HT_GEN,
                           ht_path("golden.lcmlog")),
                     0);
    log = ht_slurp(ht_path("golden.lcmlog"), &n);
    assert_non_null(log);
    crc = ~sc_crc32_update(0xFFFFFFFFu, (const uint8_t *)log, n);
    free(log);
    printf("    golden log: %zu bytes, CRC-32 %08lx (committed: %lu bytes, %08lx)\n", n,
           (unsigned long)crc, want_n, want_crc);
    if ((unsigned long)crc != want_crc || (unsigned long)n != want_n) {
        printf("    sc_gen's output changed: if deliberate, `make host-golden` (both real types)\n");
    }
    assert_true((unsigned long)crc == want_crc && (unsigned long)n == want_n);
    assert_int_equal(ht_sh("%s --log %s --out %s --quiet 2>/dev/null", HT_HOST_SIM,
                           ht_path("golden.lcmlog"), ht_path("golden.json")),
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

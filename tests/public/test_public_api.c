/* test_public_api.c - a firmware's view of selfcal: built against the
 * installed headers only (sc_calib.h, sc_config.h, sc_types.h, sc_store.h,
 * sc_port.h, copied alone into a directory of their own by the Makefile),
 * it runs the calls of the README's example on a unit at rest and checks
 * what an integrator relies on. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <string.h>
#include "sc_calib.h"
#include "sc_store.h"
#include "sc_port.h"

#ifdef SC_INSTANCE_H
#error "the inspection header leaked into the public ones"
#endif

static sc_calib_t cal; /* static, sized at compile time */

/* 20 s at rest, level, at 100 Hz: the filter aligns and runs cycles. */
static void test_the_readme_example_calibrates_a_unit_at_rest(void **state)
{
    sc_config_t cfg;
    sc_result_t r;
    int32_t dth[3] = {0, 0, 0}, dv[3] = {0, 0, 0};
    int32_t k;
    (void)state;
    assert_int_equal(sc_config_default(&cfg, SC_GRADE_MEMS), SC_OK);
    assert_int_equal(sc_config_check(&cfg), SC_OK);
    assert_int_equal(sc_init(&cal, &cfg), SC_OK);
    for (k = 1; k <= 2000; k++) {
        const int16_t temp[6] = {6400, 6400, 6400, 6400, 6400, 6400}; /* 25 C */
        /* gravity up along z, the counts' remainder carried */
        static double carry;
        const double v = 9.8155 * 0.01 / 1e-6 + carry;
        dv[2] = (int32_t)(v + 0.5);
        carry = v - dv[2];
        assert_int_equal(sc_push_imu(&cal, (int64_t)k * 10000, k, dth, dv, 0u), SC_OK);
        if (k % 10 == 0) {
            (void)sc_push_temperature(&cal, (int64_t)k * 10000, temp, 0u);
        }
        if (sc_pending(&cal)) {
            assert_int_equal(sc_step(&cal), SC_OK);
        }
    }
    assert_int_equal(sc_get_result(&cal, &r), SC_OK);
    assert_int_equal(r.phase, SC_PHASE_RUNNING);
    assert_true(r.counters.cycles > 50u);
    assert_int_equal(r.n, SC_N_PARAMS);
    assert_string_equal(r.name[0], "acc.bias.x");
    assert_int_equal(sc_calib_sizeof(), sizeof(sc_calib_t));
}

/* A configuration the filter could not run with is refused. */
static void test_an_invalid_configuration_is_refused(void **state)
{
    sc_config_t cfg;
    (void)state;
    assert_int_equal(sc_config_default(&cfg, SC_GRADE_NAV), SC_OK);
    cfg.filter_period_us = 0;
    assert_int_equal(sc_init(&cal, &cfg), SC_E_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_the_readme_example_calibrates_a_unit_at_rest),
        cmocka_unit_test(test_an_invalid_configuration_is_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* test_host_lever.c - three units on one table, each with its own lever arm
 * from the rotation centre (up to about a metre), calibrated together by a
 * host_sim built on the library with the lever-arm group
 * (SC_WITH_LEVER=1, make host-lever): every parameter, lever arm included,
 * within 4 sigma of the truth, and the lever arms to a few millimetres. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "ht_util.h"

#ifndef HOST_LEVER_BIN_DIR
#error "HOST_LEVER_BIN_DIR: sc_gen and host_sim with the lever-arm group (host_sim/host.mk)"
#endif

static void test_three_units_with_lever_arms(void **state)
{
    ht_result_t r;
    int u, i;
    (void)state;
    assert_int_equal(ht_sh("%s/sc_gen --log %s --units 3 --lever --seed 11 --quiet",
                           HOST_LEVER_BIN_DIR, ht_path("lever.lcmlog")),
                     0);
    assert_int_equal(ht_sh("%s/host_sim --log %s --out %s --quiet 2>/dev/null", HOST_LEVER_BIN_DIR,
                           ht_path("lever.lcmlog"), ht_path("lever.json")),
                     0);
    assert_int_equal(ht_load_result(ht_path("lever.json"), &r), 0);
    assert_int_equal(r.n, 3);
    for (u = 0; u < 3; u++) {
        const ht_unit_t *x = &r.unit[u];
        int levers = 0;
        ht_print_unit("lever arms:", x, 3.0);
        assert_int_equal(x->n, 39);
        for (i = 0; i < x->n; i++) {
            if (strncmp(x->p[i].name, "lever.", 6) == 0) {
                assert_true(x->p[i].has_truth);
                printf("      %s: truth %.1f mm, error %.2f mm, sigma %.2f mm\n", x->p[i].name,
                       1e3 * x->p[i].truth, 1e3 * (x->p[i].estimate - x->p[i].truth),
                       1e3 * x->p[i].sigma);
                assert_true(x->p[i].sigma < 0.002);
                levers++;
            }
        }
        assert_int_equal(levers, 3);
        assert_true(ht_worst_z(x, NULL, NULL, NULL) < 4.0);
    }
    ht_free_result(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_three_units_with_lever_arms),
    };
    return cmocka_run_group_tests_name("host: three units with lever arms", tests, NULL, NULL);
}

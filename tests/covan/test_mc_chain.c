/* test_mc_chain.c - a small Monte Carlo through the real chain, as a smoke
 * test of make montecarlo: 6 seeds of sc_gen --log (nav, chamber, the
 * paper's three-cycles plan) -> host_sim --log --out -> covan_mc against
 * covan's sigmas (tools/covan/montecarlo.sh; about 1 s per run).
 *
 * Six runs cannot test consistency (the 95 % band of one parameter's ratio
 * is [0.45, 1.55]); what this holds is that the chain and the comparison
 * agree on the plan, the units and the parameters:
 *  - host_sim's own final sigma equals covan's within 3 % for every one of
 *    the 36 parameters (the covariance barely depends on the noise and the
 *    truth: a different plan, profile or unit shows here at once);
 *  - the RMS over the 36 parameters of RMS(error)/covan sigma lies in
 *    [0.75, 1.35] (216 errors: a unit or sign slip would be far outside;
 *    consistent sigmas give ~1.0 +- 0.1);
 *  - at least 30 of 36 parameters inside their 6-run band.
 * make montecarlo MC_RUNS=500 is the real test (docs/PAPER.md). Runs from
 * the repository root (as make test does). */
#define _POSIX_C_SOURCE 200809L
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef SC_GEN_PATH
#error SC_GEN_PATH, HOST_SIM_PATH, COVAN_MC_PATH must be defined (covan.mk)
#endif

static void test_chain_small_mc(void **state)
{
    char dir[] = "/tmp/sc_mc_chain_XXXXXX", cmd[2048], line[1024];
    FILE *f;
    int runs = 0, params = 0, inside = 0, found = 0, rc;
    double pooled = -1.0, dev = -1.0;
    (void)state;
    f = fopen("tools/covan/montecarlo.sh", "r");
    if (f == NULL) {
        fail_msg("tools/covan/montecarlo.sh not found: run from the repository root");
    }
    fclose(f);
    assert_non_null(mkdtemp(dir));
    snprintf(cmd, sizeof cmd,
             "bash tools/covan/montecarlo.sh %s %s %s %s 6 chamber 2>/dev/null",
             SC_GEN_PATH, HOST_SIM_PATH, COVAN_MC_PATH, dir);
    rc = system(cmd);
    assert_int_equal(rc, 0);
    snprintf(cmd, sizeof cmd, "%s/mc_host_chamber.md", dir);
    f = fopen(cmd, "r");
    assert_non_null(f);
    while (fgets(line, sizeof line, f) != NULL) {
        char *p = strstr(line, "SUMMARY");
        if (p == line) {
            found = sscanf(line, "SUMMARY runs %d params %d inside %d", &runs, &params, &inside) == 3;
            p = strstr(line, "pooled ");
            if (p != NULL) {
                pooled = atof(p + 7);
            }
            p = strstr(line, "hs_sigma_dev ");
            if (p != NULL) {
                dev = atof(p + 13);
            }
            print_message("# %s", line);
        }
    }
    fclose(f);
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    (void)system(cmd);
    assert_true(found);
    assert_int_equal(runs, 6);
    assert_int_equal(params, 36);
    assert_true(dev >= 0.0 && dev < 0.03);
    assert_true(pooled > 0.75 && pooled < 1.35);
    assert_true(inside >= 30);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_chain_small_mc),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

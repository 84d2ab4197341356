/* test_modelref.c - the library's final sigmas against the model-level
 * reference (tools/covan/covan_ref.h: a dense double-precision covariance
 * analysis of MODEL.md's model, its own F, H, Q, R, along the simulator's
 * true trajectory; issue 15). test_covan.c proves the library's numerics
 * against its own rows; this proves that it keeps the information the
 * model's data hold.
 *
 * On the 38-minute chamber plan of issue 15 and on the plans of
 * docs/PAPER.md (nav grade), every final sigma must be within 10 % of the
 * reference, or be in the exception list below, each entry with its band
 * and the measured reason. Entries of the temperature-rate lag are checked
 * against the reference fed the same lag (they must then be within 10 %). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "covan_ref.h"

#define TOL 0.10

/* Why a sigma may be off the reference: measured with the switches of
 * tools/covan/covan_ref (docs/MODEL-NOTES.md, "The model-level reference"). */
typedef enum {
    /* SC_MAG_SHARED_S: the |f| - g component's R inflated by its shared
     * second-order term while the tilt about the table axis is unresolved
     * (a robustness trade for the MEMS grade, MODEL-NOTES.md). Library
     * larger; with SC_MAG_SHARED_S = 0 the same sigmas are within 5 %. */
    WHY_MAG_SHARED = 1,
    /* the estimated temperature rate lags the true one by about 4 s
     * (sc_thermal's tuning); the regressor differs, not the information:
     * the reference with its dT/dt delayed 4 s is within 10 % (checked). */
    WHY_RATE_LAG = 2
} why_t;

typedef struct {
    const char *plan; /* plan label below */
    const char *param;
    double lo, hi;    /* allowed band of library sigma / reference sigma */
    why_t why;
} exception_t;

/* Every deviation above 5 % on these plans, measured (ratio lib/ref; the
 * second number: the same ratio with the library built with
 * SC_MAG_SHARED_S = 0, or against the reference with its dT/dt delayed
 * 4 s). Bands: the measured ratio +-0.05 on the side away from 1, 1 on the
 * other (a change that closes a gap passes; one that widens it fails). */
static const exception_t k_exc[] = {
    {"chamber 38 min", "acc.bias.z", 1.0, 1.13, WHY_MAG_SHARED}, /* 1.078; SC_MAG_SHARED_S = 0: 1.022 */
    {"chamber 38 min", "acc.gamma.zy", 1.0, 1.17, WHY_MAG_SHARED}, /* 1.120; SC_MAG_SHARED_S = 0: 1.000 */
    {"chamber 38 min", "acc.gamma.zz", 1.0, 1.15, WHY_MAG_SHARED}, /* 1.102; SC_MAG_SHARED_S = 0: 1.004 */
    {"chamber 38 min", "gyro.theta.yz", 1.0, 1.13, WHY_MAG_SHARED}, /* 1.076; SC_MAG_SHARED_S = 0: 1.000 */
    {"chamber 38 min", "acc.bias_tc.y", 1.0, 1.11, WHY_MAG_SHARED}, /* 1.059; SC_MAG_SHARED_S = 0: 1.013 */
    {"chamber 38 min", "acc.bias_tc.z", 1.0, 1.13, WHY_MAG_SHARED}, /* 1.078; SC_MAG_SHARED_S = 0: 1.015 */
    {"chamber 38 min", "acc.scale_tc.y", 1.0, 1.11, WHY_MAG_SHARED}, /* 1.065; SC_MAG_SHARED_S = 0: 1.001 */
    {"chamber 38 min", "acc.scale_tc.z", 1.0, 1.14, WHY_MAG_SHARED}, /* 1.093; SC_MAG_SHARED_S = 0: 1.000 */
    {"three-cycles self-heating", "acc.bias.y", 1.0, 1.22, WHY_MAG_SHARED}, /* 1.174; SC_MAG_SHARED_S = 0: 1.050 */
    {"three-cycles self-heating", "acc.bias.z", 1.0, 1.26, WHY_MAG_SHARED}, /* 1.206; SC_MAG_SHARED_S = 0: 1.047 */
    {"three-cycles self-heating", "acc.gamma.yy", 1.0, 1.26, WHY_MAG_SHARED}, /* 1.208; SC_MAG_SHARED_S = 0: 1.000 */
    {"three-cycles self-heating", "acc.gamma.zy", 1.0, 1.17, WHY_MAG_SHARED}, /* 1.115; SC_MAG_SHARED_S = 0: 1.000 */
    {"three-cycles self-heating", "acc.gamma.zz", 1.0, 1.32, WHY_MAG_SHARED}, /* 1.266; SC_MAG_SHARED_S = 0: 1.004 */
    {"three-cycles self-heating", "gyro.bias.y", 0.85, 1.0, WHY_RATE_LAG}, /* 0.902; lagged reference: 0.998 */
    {"three-cycles self-heating", "gyro.theta.yz", 1.0, 1.12, WHY_MAG_SHARED}, /* 1.073; SC_MAG_SHARED_S = 0: 1.000 */
    {"three-cycles self-heating", "acc.bias_tc.y", 1.0, 1.15, WHY_MAG_SHARED}, /* 1.101; SC_MAG_SHARED_S = 0: 1.026 */
    {"three-cycles self-heating", "acc.bias_tc.z", 1.0, 1.18, WHY_MAG_SHARED}, /* 1.134; SC_MAG_SHARED_S = 0: 1.020 */
    {"three-cycles self-heating", "acc.scale_tc.y", 1.0, 1.18, WHY_MAG_SHARED}, /* 1.126; SC_MAG_SHARED_S = 0: 1.000 */
    {"three-cycles self-heating", "acc.scale_tc.z", 1.0, 1.23, WHY_MAG_SHARED}, /* 1.182; SC_MAG_SHARED_S = 0: 1.004 */
    {"three-cycles self-heating", "gyro.bias_tc.y", 0.85, 1.0, WHY_RATE_LAG}, /* 0.900; lagged reference: 0.998 */
    {"three-cycles self-heating", "gyro.bias_tdot.y", 0.86, 1.0, WHY_RATE_LAG}, /* 0.911; lagged reference: 0.998 */
    {"three-cycles chamber", "acc.bias.y", 1.0, 1.13, WHY_MAG_SHARED}, /* 1.084; SC_MAG_SHARED_S = 0: 1.026 */
    {"three-cycles chamber", "acc.bias.z", 1.0, 1.10, WHY_MAG_SHARED}, /* 1.051; SC_MAG_SHARED_S = 0: 1.011 */
    {"three-cycles chamber", "acc.gamma.yy", 1.0, 1.15, WHY_MAG_SHARED}, /* 1.099; SC_MAG_SHARED_S = 0: 1.000 */
    {"three-cycles chamber", "acc.gamma.zy", 1.0, 1.17, WHY_MAG_SHARED}, /* 1.117; SC_MAG_SHARED_S = 0: 1.000 */
    {"three-cycles chamber", "acc.gamma.zz", 1.0, 1.13, WHY_MAG_SHARED}, /* 1.083; SC_MAG_SHARED_S = 0: 1.003 */
    {"three-cycles chamber", "gyro.theta.yz", 1.0, 1.12, WHY_MAG_SHARED}, /* 1.074; SC_MAG_SHARED_S = 0: 1.000 */
    {"three-cycles chamber", "acc.bias_tc.y", 1.0, 1.14, WHY_MAG_SHARED}, /* 1.088; SC_MAG_SHARED_S = 0: 1.023 */
    {"three-cycles chamber", "acc.bias_tc.z", 1.0, 1.11, WHY_MAG_SHARED}, /* 1.065; SC_MAG_SHARED_S = 0: 1.008 */
    {"three-cycles chamber", "acc.scale_tc.y", 1.0, 1.16, WHY_MAG_SHARED}, /* 1.107; SC_MAG_SHARED_S = 0: 1.000 */
    {"three-cycles chamber", "acc.scale_tc.z", 1.0, 1.15, WHY_MAG_SHARED}, /* 1.096; SC_MAG_SHARED_S = 0: 1.001 */
    {"multi-axis self-heating", "acc.bias.y", 1.0, 1.11, WHY_MAG_SHARED}, /* 1.064; SC_MAG_SHARED_S = 0: 1.006 */
    {"multi-axis self-heating", "acc.bias.z", 1.0, 1.17, WHY_MAG_SHARED}, /* 1.118; SC_MAG_SHARED_S = 0: 1.011 */
    {"multi-axis self-heating", "acc.gamma.yy", 1.0, 1.14, WHY_MAG_SHARED}, /* 1.089; SC_MAG_SHARED_S = 0: 1.000 */
    {"multi-axis self-heating", "acc.gamma.zz", 1.0, 1.24, WHY_MAG_SHARED}, /* 1.188; SC_MAG_SHARED_S = 0: 1.003 */
    {"multi-axis self-heating", "gyro.bias.y", 0.87, 1.0, WHY_RATE_LAG}, /* 0.920; lagged reference: 0.998 */
    {"multi-axis self-heating", "acc.bias_tc.y", 1.0, 1.10, WHY_MAG_SHARED}, /* 1.054; SC_MAG_SHARED_S = 0: 1.005 */
    {"multi-axis self-heating", "acc.bias_tc.z", 1.0, 1.15, WHY_MAG_SHARED}, /* 1.097; SC_MAG_SHARED_S = 0: 1.009 */
    {"multi-axis self-heating", "acc.scale_tc.y", 1.0, 1.12, WHY_MAG_SHARED}, /* 1.075; SC_MAG_SHARED_S = 0: 1.000 */
    {"multi-axis self-heating", "acc.scale_tc.z", 1.0, 1.20, WHY_MAG_SHARED}, /* 1.152; SC_MAG_SHARED_S = 0: 1.003 */
    {"multi-axis self-heating", "gyro.bias_tc.y", 0.87, 1.0, WHY_RATE_LAG}, /* 0.919; lagged reference: 0.998 */
    {"multi-axis self-heating", "gyro.bias_tdot.y", 0.88, 1.0, WHY_RATE_LAG}, /* 0.926; lagged reference: 0.998 */
    {"multi-axis chamber", "acc.gamma.zz", 1.0, 1.10, WHY_MAG_SHARED}, /* 1.053; SC_MAG_SHARED_S = 0: 1.002 */
};
#define N_EXC ((int)(sizeof k_exc / sizeof k_exc[0]))

static const exception_t *find_exc(const char *plan, const char *param)
{
    int i;
    for (i = 0; i < N_EXC; i++) {
        if (strcmp(k_exc[i].plan, plan) == 0 && strcmp(k_exc[i].param, param) == 0) {
            return &k_exc[i];
        }
    }
    return NULL;
}

static int ref_index(const char *name)
{
    int k;
    for (k = 0; k < COVAN_REF_NP; k++) {
        if (strcmp(covan_ref_name(k), name) == 0) {
            return k;
        }
    }
    return -1;
}

static void run_plan(const covan_opts_t *o, const char *label)
{
    covan_out_t lo;
    covan_ref_out_t ro, rl;
    covan_ref_opts_t r;
    int k, n_exc = 0, n_lag = 0, fails = 0;
    double worst = 1.0;
    const char *worst_name = "-";
    covan_ref_opts_default(&r);
    assert_int_equal(covan_run(o, &lo, NULL, NULL), 0);
    assert_int_equal(covan_ref_run(o, &r, &ro), 0);
    r.tdot_delay_s = 4.0;
    memset(&rl, 0, sizeof rl);
    for (k = 0; k < N_EXC; k++) {
        if (strcmp(k_exc[k].plan, label) == 0 && k_exc[k].why == WHY_RATE_LAG) {
            assert_int_equal(covan_ref_run(o, &r, &rl), 0);
            break;
        }
    }
    for (k = 0; k < SC_N_PARAMS; k++) {
        const char *name = sc_state_info(SC_N_NAV + k)->name;
        const int j = ref_index(name);
        const exception_t *ex = find_exc(label, name);
        double q;
        assert_true(j >= 0);
        /* the a priori sigmas are MODEL.md's in both */
        assert_true(fabs(lo.sigma0[k] / ro.sigma0[j] - 1.0) < 1e-6);
        q = lo.sigma[k] / ro.final[j];
        if (ex == NULL) {
            if (fabs(q - 1.0) > fabs(worst - 1.0)) {
                worst = q;
                worst_name = name;
            }
            if (!(fabs(q - 1.0) <= TOL)) {
                printf("    %s: %s sigma %.4g, reference %.4g: ratio %.3f, not within %.0f %%\n",
                       label, name, lo.sigma[k], ro.final[j], q, 100.0 * TOL);
                fails++;
            }
            continue;
        }
        n_exc++;
        if (!(q >= ex->lo && q <= ex->hi)) {
            printf("    %s: %s ratio %.3f outside its exception band [%.2f, %.2f]\n", label, name, q,
                   ex->lo, ex->hi);
            fails++;
        }
        if (ex->why == WHY_RATE_LAG) {
            const double ql = lo.sigma[k] / rl.final[j];
            n_lag++;
            if (!(fabs(ql - 1.0) <= TOL)) {
                printf("    %s: %s ratio %.3f against the reference with the 4 s rate lag\n", label,
                       name, ql);
                fails++;
            }
        }
    }
    printf("    %s: %d parameters within %.0f %% (worst %s, ratio %.3f), %d documented "
           "exceptions (%d checked against the lagged rate); library %.1f s, reference %.1f s\n",
           label, SC_N_PARAMS - n_exc, 100.0 * TOL, worst_name, worst, n_exc, n_lag, lo.wall_s,
           ro.wall_s + rl.wall_s);
    covan_out_free(&lo);
    covan_ref_out_free(&ro);
    covan_ref_out_free(&rl);
    assert_int_equal(fails, 0);
}

/* issue 15's plan: chamber, three one-axis cycles, each 8 turns (288 s at
 * 10 deg/s) one way and back, 60 s pauses, re-mounts between cycles */
static void test_chamber_38_min(void **state)
{
    covan_opts_t o;
    (void)state;
    covan_opts_default(&o);
    o.profile = COVAN_PROF_CHAMBER;
    o.po.t_pause = 60.0;
    assert_int_equal(covan_parse_cycles("x:288:60,y:288:60,z:288:60", &o), 0);
    o.table_axes = 1;
    run_plan(&o, "chamber 38 min");
}

static void test_three_cycles_self_heating(void **state)
{
    covan_opts_t o;
    (void)state;
    covan_opts_default(&o);
    run_plan(&o, "three-cycles self-heating");
}

static void test_three_cycles_chamber(void **state)
{
    covan_opts_t o;
    (void)state;
    covan_opts_default(&o);
    o.profile = COVAN_PROF_CHAMBER;
    run_plan(&o, "three-cycles chamber");
}

static void test_multi_axis_self_heating(void **state)
{
    covan_opts_t o;
    (void)state;
    covan_opts_default(&o);
    o.plan = COVAN_PLAN_MULTI_AXIS;
    run_plan(&o, "multi-axis self-heating");
}

static void test_multi_axis_chamber(void **state)
{
    covan_opts_t o;
    (void)state;
    covan_opts_default(&o);
    o.plan = COVAN_PLAN_MULTI_AXIS;
    o.profile = COVAN_PROF_CHAMBER;
    run_plan(&o, "multi-axis chamber");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_chamber_38_min),
        cmocka_unit_test(test_three_cycles_self_heating),
        cmocka_unit_test(test_three_cycles_chamber),
        cmocka_unit_test(test_multi_axis_self_heating),
        cmocka_unit_test(test_multi_axis_chamber),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

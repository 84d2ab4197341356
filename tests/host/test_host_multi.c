/* test_host_multi.c - end to end through a log file beyond the basic case:
 * three units on one table (each its own truth and calibration), the
 * multi-axis table plan, lost samples (seq gaps) counted alike by host_sim
 * and the library, and the MEMS grade (reported, only sanity checked: it
 * has known consistency problems in the accelerometer channels). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "ht_util.h"
#include "sch_logread.h"
#include "sch_msgs.h"
#include "selfcal_imu_raw_t.h"

static void run(const char *gen_args, const char *hs_args, ht_result_t *r)
{
    assert_int_equal(ht_sh("%s --log %s %s --quiet", HT_GEN, ht_path("m.lcmlog"), gen_args), 0);
    assert_int_equal(ht_sh("%s --log %s --out %s %s --quiet 2>/dev/null", HT_HOST_SIM,
                           ht_path("m.lcmlog"), ht_path("m.json"), hs_args),
                     0);
    assert_int_equal(ht_load_result(ht_path("m.json"), r), 0);
}

static void test_three_units_on_one_table(void **state)
{
    ht_result_t r;
    int i, k;
    (void)state;
    run("--units 3 --seed 11", "", &r);
    assert_int_equal(r.n, 3);
    for (i = 0; i < 3; i++) {
        char label[32];
        const ht_unit_t *u = &r.unit[i];
        assert_int_equal(u->unit_id, i + 1);
        assert_int_equal(u->samples, 222000);
        snprintf(label, sizeof label, "3 units:");
        ht_print_unit(label, u, 3.0);
        assert_true(ht_worst_z(u, NULL, NULL, NULL) < 4.0);
        if (i > 0) { /* each unit has its own truth */
            for (k = 0; k < u->n; k++) {
                assert_true(u->p[k].truth != r.unit[0].p[k].truth);
            }
        }
    }
    ht_free_result(&r);
}

static void test_multi_axis_plan(void **state)
{
    ht_result_t r;
    (void)state;
    run("--plan multi-axis --seed 5", "", &r);
    assert_int_equal(r.n, 1);
    ht_print_unit("multi-axis nav:", &r.unit[0], 3.0);
    assert_true(ht_worst_z(&r.unit[0], NULL, NULL, NULL) < 4.0);
    ht_free_result(&r);
}

/* Samples missing from the stream, counted from the log itself. */
static long gaps_in_log(const char *path)
{
    sch_logread_t lr;
    long gaps = 0;
    int32_t last = 0;
    int have = 0;
    assert_int_equal(sch_logread_open(&lr, path), 0);
    while (sch_logread_next(&lr) == 1) {
        selfcal_imu_raw_t m;
        if (strcmp(lr.channel, "SELFCAL_IMU_RAW") != 0) {
            continue;
        }
        assert_int_equal(sch_msg_check(SCH_T_IMU_RAW, lr.data, lr.datalen), SCH_WIRE_OK);
        assert_true(selfcal_imu_raw_t_decode(lr.data, 0, lr.datalen, &m) > 0);
        if (have) {
            gaps += m.seq - last - 1;
        }
        last = m.seq;
        have = 1;
    }
    sch_logread_close(&lr);
    return gaps;
}

static void test_lost_samples_counted(void **state)
{
    ht_result_t r;
    const hj_t *intake;
    long gaps;
    (void)state;
    run("--duration 600 --drop 0.003 --seed 4", "", &r);
    gaps = gaps_in_log(ht_path("m.lcmlog"));
    intake = hj_get(r.unit[0].json, "intake");
    printf("    --drop 0.003: %ld samples missing from the log; host_sim saw %.0f, the library "
           "%ld\n",
           gaps, hj_num(intake, "seq_lost", -1), r.unit[0].lost_samples);
    assert_true(gaps > 60 && gaps < 300);
    assert_int_equal(r.unit[0].lost_samples, gaps);
    assert_int_equal((long)hj_num(intake, "seq_lost", -1), gaps);
    assert_int_equal(r.unit[0].samples + gaps, 60000);
    ht_free_result(&r);
}

/* MEMS: printed for the record; only sanity is asserted. */
static void test_mems_grade_reported(void **state)
{
    ht_result_t r;
    const hj_t *c;
    (void)state;
    run("--grade mems --seed 1", "--grade mems", &r);
    assert_int_equal(r.n, 1);
    c = hj_get(r.unit[0].json, "counters");
    printf("    MEMS (not asserted: the library knows of consistency problems):\n");
    ht_print_unit("mems self-heating seed 1:", &r.unit[0], 4.0);
    assert_string_equal(hj_str(r.unit[0].json, "grade"), "mems");
    assert_string_equal(hj_str(r.unit[0].json, "phase"), "running");
    assert_int_equal(r.unit[0].samples, 222000);
    assert_int_equal(hj_num(c, "numeric_errors", -1), 0);
    ht_free_result(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_three_units_on_one_table),
        cmocka_unit_test(test_multi_axis_plan),
        cmocka_unit_test(test_lost_samples_counted),
        cmocka_unit_test(test_mems_grade_reported),
    };
    return cmocka_run_group_tests_name("host: several units, multi-axis, losses, MEMS", tests,
                                       NULL, NULL);
}

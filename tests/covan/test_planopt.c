/* test_planopt.c - the custom plan model and the plan optimiser of covan
 * (tools/covan/covan_core.h, covan_opt.h):
 *  - "--cycles x:300:20,y:300:20,z:300:20" on a one-axis table is exactly
 *    the paper's three-cycles plan (same segments, same sigmas);
 *  - every cycle of a custom plan rotates about the instrument axis it
 *    names, on both tables (truth rates of the simulator), repeats included;
 *  - the sc_gen options printed for the generator's families and for free
 *    plans (--plan custom --cycles) give the
 *    generator's plan builder (tools/generator/gen_plan.c) the same segments
 *    as covan's plan;
 *  - a plan found by the optimiser, printed as covan options and parsed back,
 *    meets the target when run again through covan (chamber, temperature
 *    coefficients >= 10x, a one-order search to keep the test short). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "covan_opt.h"
#include "gen_plan.h"

static sc_sim_config_t sa, sb;

static void test_custom_equals_three_cycles(void **state)
{
    covan_opts_t a, b;
    covan_out_t oa, ob;
    sc_config_t c;
    int k;
    (void)state;
    covan_opts_default(&a);
    a.duration = 1300.0; /* through the y cycle: enough, and quick */
    a.every_s = 1e9;
    b = a;
    assert_int_equal(covan_parse_cycles("x:300:20,y:300:20,z:300:20", &b), 0);
    assert_int_equal(b.plan, COVAN_PLAN_CUSTOM);
    assert_int_equal(covan_configure(&a, &sa, &c), 0);
    assert_int_equal(covan_configure(&b, &sb, &c), 0);
    assert_int_equal(sa.n_segs, sb.n_segs);
    assert_int_equal(sa.naxes, sb.naxes);
    assert_int_equal(sa.initial_mount, sb.initial_mount);
    assert_memory_equal(sa.seg, sb.seg, (size_t)sa.n_segs * sizeof sa.seg[0]);
    assert_int_equal(covan_run(&a, &oa, NULL, NULL), 0);
    assert_int_equal(covan_run(&b, &ob, NULL, NULL), 0);
    for (k = 0; k < SC_N_PARAMS; k++) {
        assert_true(oa.sigma[k] == ob.sigma[k]);
    }
    covan_out_free(&oa);
    covan_out_free(&ob);
}

/* Truth rate at the middle of every rotation: the named instrument axis
 * carries the table rate. */
static void check_axes(int table, const char *cycles)
{
    covan_opts_t o;
    sc_config_t c;
    sc_sim_t *sim = malloc(sizeof *sim);
    double t0 = 0.0;
    int i, n_rot = 0;
    assert_non_null(sim);
    covan_opts_default(&o);
    o.table_axes = table;
    assert_int_equal(covan_parse_cycles(cycles, &o), 0);
    assert_int_equal(covan_configure(&o, &sa, &c), 0);
    assert_int_equal(sc_sim_init(sim, &sa), SC_OK);
    for (i = 0; i < sa.n_segs; i++) {
        const sc_sim_segment_t *g = &sa.seg[i];
        if (g->type == SC_SIM_SEG_ROTATE) {
            sc_sim_truth_t tr;
            const int want = o.cyc[n_rot / 2].axis;
            int k, best = 0;
            assert_int_equal(sc_sim_truth_at(sim, 0, t0 + 0.5 * g->duration, &tr), SC_OK);
            for (k = 1; k < 3; k++) {
                if (fabs(tr.w_rel[k]) > fabs(tr.w_rel[best])) {
                    best = k;
                }
            }
            if (best != want) {
                print_error("%s table %d: rotation %d (segment %d) about instrument %c, not %c\n",
                            cycles, table, n_rot, i + 1, "xyz"[best], "xyz"[want]);
            }
            assert_int_equal(best, want);
            assert_true(fabs(tr.w_rel[best]) > 0.9 * 10.0 * SC_SIM_DEG);
            n_rot++;
        }
        t0 += g->duration;
    }
    assert_int_equal(n_rot, 2 * o.n_cycles);
    free(sim);
}

static void test_custom_axes(void **state)
{
    (void)state;
    check_axes(1, "y:20:5,x:20:5,z:20:5,z:20:5,x:20:5:30");
    check_axes(2, "y:20:5,x:20:5,z:20:5,z:20:5,x:20:5:30");
    check_axes(2, "z:20:5,y:20:5,x:20:5,y:20:5");
}

/* sc_gen's flags (covan_sc_gen_args) through the generator's plan builder */
static void gen_from_args(const char *args, gen_plan_t *p)
{
    char buf[1024], *tok, *val;
    gen_plan_default(p);
    snprintf(buf, sizeof buf, "%s", args);
    for (tok = strtok(buf, " "); tok != NULL; tok = strtok(NULL, " ")) {
        val = strtok(NULL, " ");
        assert_non_null(val);
        if (strcmp(tok, "--plan") == 0) {
            p->kind = strcmp(val, "multi-axis") == 0 ? GEN_PLAN_MULTI_AXIS
                      : strcmp(val, "custom") == 0   ? GEN_PLAN_CUSTOM
                                                     : GEN_PLAN_THREE_CYCLES;
        } else if (strcmp(tok, "--table") == 0) {
            p->table_axes = strcmp(val, "two-axis") == 0 ? 2 : 1;
        } else if (strcmp(tok, "--cycles") == 0) {
            p->n_cycles = sc_sim_parse_cycles(val, 20.0, p->cyc, SC_SIM_MAX_CYCLES);
            assert_true(p->n_cycles > 0);
        } else if (strcmp(tok, "--t-reorient") == 0) {
            p->t_reorient = atof(val);
        } else if (strcmp(tok, "--rate") == 0) {
            p->rate_deg_s = atof(val);
        } else if (strcmp(tok, "--t-initial") == 0) {
            p->t_initial = atof(val);
        } else if (strcmp(tok, "--t-pause") == 0) {
            p->t_pause = atof(val);
        } else if (strcmp(tok, "--t-rotate") == 0) {
            p->t_rotate = atof(val);
        } else if (strcmp(tok, "--t-remount") == 0) {
            p->t_remount = atof(val);
        } else if (strcmp(tok, "--blocks") == 0) {
            p->blocks = atoi(val);
        } else {
            fail_msg("sc_gen option %s not known to this test", tok);
        }
    }
}

static void check_gen(const covan_opts_t *o)
{
    char args[1024], err[256];
    gen_plan_t p;
    sc_config_t c;
    int i;
    assert_int_equal(covan_sc_gen_args(o, args, sizeof args), 0);
    gen_from_args(args, &p);
    sc_sim_config_default(&sb);
    assert_int_equal(gen_plan_build(&sb, &p, err, sizeof err), 0);
    assert_int_equal(covan_configure(o, &sa, &c), 0);
    assert_int_equal(sa.n_segs, sb.n_segs);
    assert_int_equal(sa.naxes, sb.naxes);
    for (i = 0; i < sa.n_segs; i++) {
        assert_int_equal(sa.seg[i].type, sb.seg[i].type);
        assert_true(fabs(sa.seg[i].duration - sb.seg[i].duration) < 1e-9);
        assert_true(fabs(sa.seg[i].rate - sb.seg[i].rate) < 1e-12);
        assert_true(fabs(sa.seg[i].angle - sb.seg[i].angle) < 1e-12);
        assert_int_equal(sa.seg[i].mount, sb.seg[i].mount);
    }
}

static void test_sc_gen_args(void **state)
{
    covan_opts_t o;
    char args[1024];
    (void)state;
    covan_opts_default(&o);
    o.po.t_rotate = 123.0;
    o.po.t_pause = 11.0;
    check_gen(&o);
    o.plan = COVAN_PLAN_MULTI_AXIS;
    o.po.t_rotate_multi = 37.0;
    o.po.t_pause_multi = 7.0;
    o.po.n_blocks = 3;
    check_gen(&o);
    /* free plans: sc_gen takes covan's own options (--plan custom --cycles) */
    o.plan = COVAN_PLAN_CUSTOM;
    o.table_axes = 1;
    assert_int_equal(covan_parse_cycles("x:30:5,y:30:10:60,z:40:5,x:30:5", &o), 0);
    check_gen(&o);
    o.table_axes = 2;
    o.po.t_reorient = 7.0;
    assert_int_equal(covan_parse_cycles("z:11:5,x:20:5,y:22:5,z:22:5", &o), 0);
    check_gen(&o);
    /* a multi-axis plan whose axis change is not sc_gen's 5 s has no flags */
    o.plan = COVAN_PLAN_MULTI_AXIS;
    o.po.t_reorient = 7.0;
    assert_int_equal(covan_sc_gen_args(&o, args, sizeof args), -1);
}

static void test_optimised_plan_meets_target(void **state)
{
    covan_opts_t o, back;
    covan_target_t t;
    covan_search_t s;
    covan_best_t gen, fr;
    covan_eval_t e;
    char args[2048], *argv[256], *p;
    int n = 1, i;
    (void)state;
    covan_opts_default(&o);
    o.profile = COVAN_PROF_CHAMBER;
    covan_target_ratio(&t, o.grade, 10.0, 1);
    covan_search_default(&s);
    s.tables = 2;
    s.only_order = "xyz";
    s.max_len = 3;
    s.insert = 0;
    s.descent = 0;
    s.gen_families = 0;
    assert_int_equal(covan_search(&o, &t, &s, &gen, &fr), 0);
    assert_true(fr.found);
    assert_true(fr.e.len < 2220.0); /* shorter than the paper's plan */
    covan_format_plan_args(&fr.o, args, sizeof args);
    print_message("# optimised: %.0f s, margin %.3f: covan %s\n", fr.e.len, fr.e.margin, args);
    covan_opts_default(&back);
    back.profile = COVAN_PROF_CHAMBER;
    argv[0] = "covan";
    for (p = strtok(args, " "); p != NULL && n < 255; p = strtok(NULL, " ")) {
        argv[n++] = p;
    }
    for (i = 1; i < n; i++) {
        assert_int_equal(covan_parse_opt(&back, n, argv, &i), 1);
    }
    assert_int_equal(covan_eval(&back, &t, &e), 0);
    assert_true(e.margin >= 1.0);
    assert_true(fabs(e.len - fr.e.len) < 1e-6);
    assert_true(fabs(e.margin - fr.e.margin) < 1e-9 * fr.e.margin);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_custom_equals_three_cycles),
        cmocka_unit_test(test_custom_axes),
        cmocka_unit_test(test_sc_gen_args),
        cmocka_unit_test(test_optimised_plan_meets_target),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

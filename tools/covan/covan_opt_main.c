/* covan_opt - the plan optimiser (tools/covan/covan_opt.h): the shortest
 * plan that meets a target, against the paper's plan. See --help. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "covan_opt.h"

#define PATH_CHARS 4096.0

static const char usage[] =
    "usage: covan_opt [options]\n"
    "Searches the shortest plan whose final sigmas meet a target, with the\n"
    "covariance run (covan) as the objective; prints it against the paper's plan.\n"
    "Plan and profile options are as for covan (the reference plan is the one they\n"
    "give, the paper's three-cycles plan by default; --t-initial, --t-remount,\n"
    "--t-reorient, --rate, --grade, --profile / --temp-csv are kept in the search).\n"
    "Numbers in [min, max] are the ranges the options accept.";

static int order_of(const char *v, void *dst, char *why, size_t n)
{
    const size_t l = strlen(v);
    if (l < 3 || l > 5 || strspn(v, "xyz") != l) {
        snprintf(why, n, "3 to 5 of the axes x, y, z (e.g. xyzx), not '%s'", v);
        return -1;
    }
    *(const char **)dst = v;
    return 0;
}

static int log_of(const char *v, void *dst, char *why, size_t n)
{
    FILE *f = strcmp(v, "-") == 0 ? stderr : fopen(v, "w");
    if (f == NULL) {
        snprintf(why, n, "cannot write %s", v);
        return -1;
    }
    *(FILE **)dst = f;
    return 0;
}

static void line(const char *tag, const covan_opts_t *o, const covan_eval_t *e, int found)
{
    char args[2048], gen[1024];
    covan_format_plan_args(o, args, sizeof args);
    printf("%-8s %s length %.0f s, margin %.3f (worst need/sigma), limiting %s: sigma0/sigma %.2f, "
           "most correlated with %s (%+.2f)\n",
           tag, found ? "MEETS" : "misses", e->len, e->margin,
           e->limit >= 0 ? sc_state_info(SC_N_NAV + e->limit)->name : "-", e->limit_ratio,
           e->corr_with >= 0 ? sc_state_info(SC_N_NAV + e->corr_with)->name : "-", e->corr);
    printf("         covan %s\n", args);
    if (covan_sc_gen_args(o, gen, sizeof gen) == 0) {
        printf("         sc_gen --log run.lcmlog --grade %s --profile %s %s\n",
               o->grade == SC_GRADE_NAV ? "nav" : "mems", covan_profile_name(o->profile), gen);
    } else {
        printf("         sc_gen: %s\n", gen);
    }
}

static void print_target(const covan_opts_t *o, int is_ratio, const char *target, double x)
{
    const char *grade = o->grade == SC_GRADE_NAV ? "nav" : "mems";
    if (is_ratio) {
        printf("target: every %s sigma0/sigma >= %g; profile %s, grade %s\n",
               target[0] == 't' ? "temperature coefficient" : "parameter", x,
               covan_profile_name(o->profile), grade);
    } else {
        printf("target: the sigmas of %s times %g; profile %s, grade %s\n", target, x,
               covan_profile_name(o->profile), grade);
    }
}

/* The operator form of the free plan and of the best sc_gen plan. */
static void print_plans(const covan_search_t *s, const covan_best_t *gen, const covan_best_t *fr)
{
    printf("\noperator form of the free plan:\n");
    covan_print_plan(stdout, &fr->o);
    if (s->gen_families && gen->e.ok) {
        printf("\noperator form of the best sc_gen plan:\n");
        covan_print_plan(stdout, &gen->o);
    }
}

/* The free plan re-evaluated exactly as printed: its arguments parsed back. */
static int check_printed(const covan_opts_t *o, const covan_best_t *fr, const covan_target_t *t)
{
    covan_opts_t back = *o;
    covan_eval_t e2;
    char args[2048], *argv2[256], *p;
    int n = 1, i;
    covan_format_plan_args(&fr->o, args, sizeof args);
    for (p = strtok(args, " "); p != NULL && n < 255; p = strtok(NULL, " ")) {
        argv2[n++] = p;
    }
    argv2[0] = "covan";
    for (i = 1; i < n; i++) {
        if (covan_parse_opt(&back, n, argv2, &i) <= 0) {
            fprintf(stderr, "covan_opt: the printed plan does not parse back\n");
            return 1;
        }
    }
    if (covan_eval(&back, t, &e2) != 0) {
        fprintf(stderr, "covan_opt: the printed plan does not run\n");
        return 1;
    }
    printf("check    printed free plan re-run: length %.0f s, margin %.3f\n", e2.len, e2.margin);
    return 0;
}

int main(int argc, char **argv)
{
    covan_opts_t o;
    covan_target_t t;
    covan_search_t s;
    covan_best_t gen, fr;
    covan_eval_t ref;
    const char *target = "tc10";
    double ratio = 10.0, factor = 1.0, wall;
    int rc, is_ratio;
    struct timespec w0, w1;
    static const int tables[] = {1, 2, 3};
    sch_opt_t plan[COVAN_N_OPTS];
    const sch_opt_t own[] = {
        {SCH_OPT("--target", SCH_OPT_STRING, 1, PATH_CHARS, &target, "tc10|all10|FILE",
                 "tc10: every temperature coefficient >= RATIO x below\n"
                 "a priori (default); all10: every parameter; FILE: the\n"
                 "sigmas of a covan --write-sigmas file (times --factor)")},
        {SCH_OPT("--ratio", SCH_OPT_REAL, 1e-3, 1e6, &ratio, "R", "the x of tc10/all10 (10)")},
        {SCH_OPT("--factor", SCH_OPT_REAL, 1e-6, 1e6, &factor, "F",
                 "target file sigmas times F (1)")},
        {SCH_OPT("--max-len", SCH_OPT_INT, 3, 5, &s.max_len, "N",
                 "longest cycle order searched exhaustively (4)")},
        {SCH_OPT("--tables", SCH_OPT_CHOICE, 0, 0, &s.tables, "one|two|both",
                 "free plans on a one-axis (re-mount) and/or two-axis table"),
         .choices = "one|two|both", .values = tables},
        {SCH_OPT("--no-insert", SCH_OPT_CLEAR, 0, 0, &s.insert, NULL,
                 "skip the one-more-cycle refinement")},
        {SCH_OPT("--no-descent", SCH_OPT_CLEAR, 0, 0, &s.descent, NULL,
                 "skip the coordinate descent on durations")},
        {SCH_OPT("--no-gen", SCH_OPT_CLEAR, 0, 0, &s.gen_families, NULL,
                 "skip sc_gen's families")},
        {SCH_OPT("--no-blocks", SCH_OPT_CLEAR, 0, 0, &s.block_orders, NULL,
                 "free plans: not the (x, y, z) x 2, x 3 orders")},
        {SCH_OPT("--order", SCH_OPT_CALL, 0, 0, &s.only_order, "AXES",
                 "free plans: only this cycle order (e.g. xyzx; 3 to 5 axes)"), .fn = order_of},
        {SCH_OPT("--top", SCH_OPT_INT, 1, 100, &s.top, "N", "orders refined (2)")},
        {SCH_OPT("--t-rotate-max", SCH_OPT_REAL, 1, 1e5, &s.t_rotate_max, "S",
                 "longest rotation tried (900)")},
        {SCH_OPT("--log", SCH_OPT_CALL, 0, 0, &s.log, "FILE|-", "progress lines"), .fn = log_of},
        {SCH_OPT_END},
    };
    const sch_opt_t *const tabs[] = {own, plan, NULL};
    covan_opts_default(&o);
    covan_search_default(&s);
    covan_opt_rows(&o, plan);
    rc = sch_opts_cli("covan_opt", usage, COVAN_USAGE_COL, tabs, argc, argv, NULL, 0, NULL);
    if (rc != SCH_OPTS_OK) {
        return rc == SCH_OPTS_HELP ? 0 : 2;
    }
    if (s.only_order != NULL && (int)strlen(s.only_order) > s.max_len) {
        s.max_len = (int)strlen(s.only_order); /* --order longer than --max-len */
    }
    is_ratio = strcmp(target, "tc10") == 0 || strcmp(target, "all10") == 0;
    if (is_ratio) {
        covan_target_ratio(&t, o.grade, ratio, target[0] == 't');
    } else if (covan_target_file(&t, target, factor) != 0) {
        fprintf(stderr, "covan_opt: --target: cannot read target sigmas %s\n", target);
        return 2;
    }
    clock_gettime(CLOCK_MONOTONIC, &w0);
    if (covan_eval(&o, &t, &ref) != 0) {
        fprintf(stderr, "covan_opt: the reference plan does not run\n");
        return 1;
    }
    print_target(&o, is_ratio, target, is_ratio ? ratio : factor);
    line("ref", &o, &ref, ref.margin >= 1.0);
    covan_search(&o, &t, &s, &gen, &fr);
    if (s.gen_families) {
        line("gen", &gen.o, &gen.e, gen.found);
    }
    line("free", &fr.o, &fr.e, fr.found);
    if (check_printed(&o, &fr, &t) != 0) {
        return 1;
    }
    print_plans(&s, &gen, &fr);
    clock_gettime(CLOCK_MONOTONIC, &w1);
    {
        const long ne = covan_eval_count(&wall);
        printf("\nsearch: %ld covariance runs, %.1f s in runs, %.1f s wall\n", ne, wall,
               (double)(w1.tv_sec - w0.tv_sec) + 1e-9 * (double)(w1.tv_nsec - w0.tv_nsec));
    }
    return 0;
}

/* covan_opt - the plan optimiser (tools/covan/covan_opt.h): the shortest
 * plan that meets a target, against the paper's plan. See --help. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "covan_opt.h"

static void usage(void)
{
    puts("usage: covan_opt [options]\n"
         "Searches the shortest plan whose final sigmas meet a target, with the\n"
         "covariance run (covan) as the objective; prints it against the paper's plan.\n"
         "  --target tc10|all10|FILE    tc10: every temperature coefficient >= RATIO x below\n"
         "                              a priori (default); all10: every parameter; FILE: the\n"
         "                              sigmas of a covan --write-sigmas file (times --factor)\n"
         "  --ratio R                   the x of tc10/all10 (10)\n"
         "  --factor F                  target file sigmas times F (1)\n"
         "  --max-len N                 longest cycle order searched exhaustively (4; 3..5)\n"
         "  --tables one|two|both       free plans on a one-axis (re-mount) and/or two-axis table\n"
         "  --no-insert --no-descent    skip the refinements; --no-gen: skip sc_gen's families\n"
         "  --no-blocks                 free plans: not the (x, y, z) x 2, x 3 orders\n"
         "  --order AXES                free plans: only this cycle order (e.g. xyzx)\n"
         "  --top N                     orders refined (2)\n"
         "  --t-rotate-max S            longest rotation tried (900)\n"
         "  --log FILE|-                progress lines\n"
         "Plan and profile options as for covan (the reference plan is the one they give,\n"
         "the paper's three-cycles plan by default; --t-initial, --t-remount, --t-reorient,\n"
         "--rate, --grade, --profile / --temp-csv are kept in the search):");
    covan_opts_usage(stdout);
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

int main(int argc, char **argv)
{
    covan_opts_t o;
    covan_target_t t;
    covan_search_t s;
    covan_best_t gen, fr;
    covan_eval_t ref;
    const char *target = "tc10";
    double ratio = 10.0, factor = 1.0, wall;
    int i, rc;
    struct timespec w0, w1;
    covan_opts_default(&o);
    covan_search_default(&s);
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
#define ARG(name) (strcmp(a, name) == 0 && v != NULL && (++i, 1))
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage();
            return 0;
        } else if (strcmp(a, "--no-insert") == 0) {
            s.insert = 0;
        } else if (strcmp(a, "--no-descent") == 0) {
            s.descent = 0;
        } else if (strcmp(a, "--no-blocks") == 0) {
            s.block_orders = 0;
        } else if (strcmp(a, "--no-gen") == 0) {
            s.gen_families = 0;
        } else if ((rc = covan_parse_opt(&o, argc, argv, &i)) != 0) {
            if (rc < 0) {
                return 2;
            }
        } else if (ARG("--target")) {
            target = v;
        } else if (ARG("--ratio")) {
            ratio = atof(v);
        } else if (ARG("--factor")) {
            factor = atof(v);
        } else if (ARG("--max-len")) {
            s.max_len = atoi(v);
        } else if (ARG("--order")) {
            s.only_order = v;
            s.max_len = (int)strlen(v) > s.max_len ? (int)strlen(v) : s.max_len;
        } else if (ARG("--top")) {
            s.top = atoi(v);
        } else if (ARG("--t-rotate-max")) {
            s.t_rotate_max = atof(v);
        } else if (ARG("--tables")) {
            s.tables = strcmp(v, "one") == 0 ? 1 : (strcmp(v, "two") == 0 ? 2 : 3);
        } else if (ARG("--log")) {
            s.log = strcmp(v, "-") == 0 ? stderr : fopen(v, "w");
        } else {
            fprintf(stderr, "covan_opt: unknown or incomplete option %s (--help)\n", a);
            return 2;
        }
#undef ARG
    }
    if (s.max_len < 3 || s.max_len > 5 || !(ratio > 0.0) || !(factor > 0.0)) {
        fprintf(stderr, "covan_opt: --max-len 3..5, --ratio and --factor > 0\n");
        return 2;
    }
    if (strcmp(target, "tc10") == 0 || strcmp(target, "all10") == 0) {
        covan_target_ratio(&t, o.grade, ratio, target[0] == 't');
    } else if (covan_target_file(&t, target, factor) != 0) {
        fprintf(stderr, "covan_opt: cannot read target sigmas %s\n", target);
        return 2;
    }
    clock_gettime(CLOCK_MONOTONIC, &w0);
    if (covan_eval(&o, &t, &ref) != 0) {
        fprintf(stderr, "covan_opt: the reference plan does not run\n");
        return 1;
    }
    if (strcmp(target, "tc10") == 0 || strcmp(target, "all10") == 0) {
        printf("target: every %s sigma0/sigma >= %g; profile %s, grade %s\n",
               target[0] == 't' ? "temperature coefficient" : "parameter", ratio,
               covan_profile_name(o.profile), o.grade == SC_GRADE_NAV ? "nav" : "mems");
    } else {
        printf("target: the sigmas of %s times %g; profile %s, grade %s\n", target, factor,
               covan_profile_name(o.profile), o.grade == SC_GRADE_NAV ? "nav" : "mems");
    }
    line("ref", &o, &ref, ref.margin >= 1.0);
    covan_search(&o, &t, &s, &gen, &fr);
    if (s.gen_families) {
        line("gen", &gen.o, &gen.e, gen.found);
    }
    line("free", &fr.o, &fr.e, fr.found);
    {
        /* re-evaluated exactly as printed: parse the printed arguments back */
        covan_opts_t back;
        covan_eval_t e2;
        char args[2048], *argv2[256], *p;
        int n = 1;
        covan_format_plan_args(&fr.o, args, sizeof args);
        back = o;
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
        if (covan_eval(&back, &t, &e2) != 0) {
            fprintf(stderr, "covan_opt: the printed plan does not run\n");
            return 1;
        }
        printf("check    printed free plan re-run: length %.0f s, margin %.3f\n", e2.len, e2.margin);
    }
    printf("\noperator form of the free plan:\n");
    covan_print_plan(stdout, &fr.o);
    if (s.gen_families && gen.e.ok) {
        printf("\noperator form of the best sc_gen plan:\n");
        covan_print_plan(stdout, &gen.o);
    }
    clock_gettime(CLOCK_MONOTONIC, &w1);
    {
        const long ne = covan_eval_count(&wall);
        printf("\nsearch: %ld covariance runs, %.1f s in runs, %.1f s wall\n", ne, wall,
               (double)(w1.tv_sec - w0.tv_sec) + 1e-9 * (double)(w1.tv_nsec - w0.tv_nsec));
    }
    return 0;
}

/* covan_opt.h - plan optimiser on the covariance run (covan_core.h).
 *
 * Target: a sigma per parameter (engineering units; <= 0: unconstrained),
 * e.g. "sigma0 / 10 for every temperature coefficient" or the final sigmas
 * of a reference plan (covan --write-sigmas). A plan meets it when its
 * margin, min over the constrained parameters of target / final sigma, is
 * >= 1; the limiting parameter is the one where that minimum is reached.
 *
 * Searches (covan_opt.c, tools/covan/covan_opt_main.c):
 *  - the generator's families (what sc_gen can run): three-cycles with
 *    t_rotate x t_pause, multi-axis with t_rotate_multi x t_pause_multi x
 *    blocks; bisection on the rotation length for each grid point;
 *  - free plans (COVAN_PLAN_CUSTOM, one- or two-axis table): every cycle
 *    order of 3..max_len cycles that rotates about all three axes (repeats
 *    allowed), and the multi-axis pattern (x, y, z) x 2 and x 3, uniform
 *    rotation length by bisection; then, from the best
 *    orders, one more cycle inserted anywhere, and coordinate descent on
 *    each cycle's rotation length, pause and an extra static wait before it
 *    (re-bisecting the common rotation scale), until nothing shortens it.
 * The rotation length is assumed to improve the margin monotonically
 * (bisection); every reported plan is re-evaluated as printed. */
#ifndef COVAN_OPT_H
#define COVAN_OPT_H

#include "covan_core.h"

typedef struct {
    double need[SC_N_PARAMS]; /* target sigma, engineering units; <= 0: free */
} covan_target_t;

typedef struct {
    int ok;                   /* run succeeded */
    double len;               /* plan length, s */
    double margin;            /* min over constrained parameters of need / sigma */
    int limit;                /* parameter (0..SC_N_PARAMS-1) of that minimum */
    double limit_ratio;       /* its sigma0 / sigma */
    int corr_with;            /* its most correlated parameter */
    double corr;
} covan_eval_t;

typedef struct {
    int max_len;              /* longest cycle order searched exhaustively (3..5; 4) */
    int insert;               /* try one more cycle in the best orders (1) */
    int descent;              /* coordinate descent on durations, pauses, waits (1) */
    int top;                  /* orders refined further (2) */
    int tables;               /* bit 0 one-axis, bit 1 two-axis (3) */
    double t_rotate_max;      /* longest rotation tried, s (900) */
    int gen_families;         /* search sc_gen's families too (1) */
    const char *only_order;   /* free plans: only this order ("xyz"), or NULL */
    int block_orders;         /* also (x, y, z) x 2 and x 3, short cycles (1) */
    FILE *log;                /* progress lines, or NULL */
} covan_search_t;

typedef struct {
    covan_opts_t o;           /* the plan */
    covan_eval_t e;
    int found;                /* meets the target */
} covan_best_t;

/* need = sigma0 / ratio for the temperature coefficients (tc_only) or all. */
void covan_target_ratio(covan_target_t *t, sc_grade_t g, double ratio, int tc_only);
/* need from a covan --write-sigmas file (times `factor`). 0 on success. */
int covan_target_file(covan_target_t *t, const char *path, double factor);

/* One covariance run of o against t. 0 on success. */
int covan_eval(const covan_opts_t *o, const covan_target_t *t, covan_eval_t *e);
/* Evaluations so far and their wall time, s. */
long covan_eval_count(double *wall_s);

void covan_search_default(covan_search_t *s);
/* Searches from `base` (grade, profile, rate, t_initial, t_remount,
 * t_reorient, sample rate are kept). gen: best of sc_gen's families; free:
 * best custom plan. Returns 0 (even if nothing meets the target: found = 0,
 * the best margin is kept). */
int covan_search(const covan_opts_t *base, const covan_target_t *t, const covan_search_t *s,
                 covan_best_t *gen, covan_best_t *free_plan);

/* The sc_gen options that run plan o (the generator's own flag meanings),
 * or -1 if sc_gen cannot express it (custom plans; t_reorient other than 5 s). */
int covan_sc_gen_args(const covan_opts_t *o, char *buf, size_t n);
/* The plan's segments in operator form (covan --print-plan). 0 on success. */
int covan_print_plan(FILE *f, const covan_opts_t *o);

#endif

/* covan_opt.c - see covan_opt.h. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "covan_opt.h"

#define NP SC_N_PARAMS
#define T_ROT_MIN 5.0 /* both 2 s ramps and a second of plateau */

static long n_eval;
static double eval_wall;

void covan_target_ratio(covan_target_t *t, sc_grade_t g, double ratio, int tc_only)
{
    int k;
    for (k = 0; k < NP; k++) {
        t->need[k] = (!tc_only || covan_is_temp_coeff(k))
                         ? (double)sc_state_sigma0(SC_N_NAV + k, g) / ratio
                         : -1.0;
    }
}

int covan_target_file(covan_target_t *t, const char *path, double factor)
{
    int k;
    if (covan_read_sigmas(path, t->need) != 0) {
        return -1;
    }
    for (k = 0; k < NP; k++) {
        if (t->need[k] > 0.0) {
            t->need[k] *= factor;
        }
    }
    return 0;
}

int covan_eval(const covan_opts_t *o, const covan_target_t *t, covan_eval_t *e)
{
    covan_opts_t oo = *o;
    covan_out_t out;
    int k;
    memset(e, 0, sizeof *e);
    e->limit = -1;
    oo.every_s = 1e9;
    if (covan_run(&oo, &out, NULL, NULL) != 0) {
        covan_out_free(&out);
        return -1;
    }
    n_eval++;
    eval_wall += out.wall_s;
    e->ok = 1;
    e->len = out.plan_s;
    e->margin = HUGE_VAL;
    for (k = 0; k < NP; k++) {
        if (t->need[k] > 0.0) {
            const double m = t->need[k] / out.sigma[k];
            if (m < e->margin) {
                e->margin = m;
                e->limit = k;
            }
        }
    }
    if (e->limit >= 0) {
        e->limit_ratio = out.sigma0[e->limit] / out.sigma[e->limit];
        e->corr_with = out.corr_with[e->limit];
        e->corr = out.corr[e->limit];
    }
    covan_out_free(&out);
    return 0;
}

long covan_eval_count(double *wall_s)
{
    if (wall_s != NULL) {
        *wall_s = eval_wall;
    }
    return n_eval;
}

void covan_search_default(covan_search_t *s)
{
    memset(s, 0, sizeof *s);
    s->max_len = 4;
    s->insert = 1;
    s->descent = 1;
    s->top = 2;
    s->tables = 3;
    s->t_rotate_max = 900.0;
    s->gen_families = 1;
    s->only_order = NULL;
    s->block_orders = 1;
    s->log = NULL;
}

/* ---- a plan with one free "scale" (seconds of rotation) ---------------- */
typedef enum { K_THREE, K_MULTI, K_CUSTOM } kind_t;

typedef struct {
    kind_t kind;
    covan_opts_t o;           /* template */
    double w[COVAN_MAX_CYCLES]; /* custom: rotation of cycle i = w_i * scale */
} fam_t;

static void apply(const fam_t *f, double scale, covan_opts_t *o)
{
    int i;
    *o = f->o;
    scale = floor(scale + 0.5);
    if (f->kind == K_THREE) {
        o->po.t_rotate = fmax(T_ROT_MIN, scale);
    } else if (f->kind == K_MULTI) {
        o->po.t_rotate_multi = fmax(T_ROT_MIN, scale);
    } else {
        for (i = 0; i < o->n_cycles; i++) {
            o->cyc[i].t_rotate = fmax(T_ROT_MIN, floor(f->w[i] * scale + 0.5));
        }
    }
}

static int better(const covan_eval_t *a, const covan_eval_t *b)
{
    /* a better than b: feasible and shorter, or both infeasible and larger margin */
    const int fa = a->ok && a->margin >= 1.0, fb = b->ok && b->margin >= 1.0;
    if (fa != fb) {
        return fa;
    }
    if (fa) {
        return a->len < b->len;
    }
    return a->ok && (!b->ok || a->margin > b->margin);
}

/* Shortest scale in [lo, hi] meeting t (bisection, 1 s or 2 %). Result in
 * *bo / *be: the feasible plan, or (none feasible) the one at hi. */
static void shortest(const fam_t *f, double lo, double hi, const covan_target_t *t,
                     covan_opts_t *bo, covan_eval_t *be)
{
    covan_opts_t o;
    covan_eval_t e;
    double top = hi;
    /* bracket: from 300 s (the paper's rotation) up, doubling, to hi */
    hi = fmin(top, fmax(lo, 300.0));
    for (;;) {
        apply(f, hi, &o);
        if (covan_eval(&o, t, &e) != 0) {
            memset(be, 0, sizeof *be);
            *bo = o;
            return;
        }
        *bo = o;
        *be = e;
        if (e.margin >= 1.0) {
            break;
        }
        if (hi >= top) {
            return;
        }
        lo = hi;
        hi = fmin(top, 2.0 * hi);
    }
    apply(f, lo, &o);
    if (covan_eval(&o, t, &e) == 0 && e.margin >= 1.0) {
        *bo = o;
        *be = e;
        return;
    }
    while (hi - lo > fmax(1.0, 0.02 * hi)) {
        const double mid = floor(0.5 * (lo + hi) + 0.5);
        if (mid <= lo || mid >= hi) {
            break;
        }
        apply(f, mid, &o);
        if (covan_eval(&o, t, &e) == 0 && e.margin >= 1.0) {
            hi = mid;
            *bo = o;
            *be = e;
        } else {
            lo = mid;
        }
    }
}

static void logf_plan(const covan_search_t *s, const char *what, const covan_opts_t *o,
                      const covan_eval_t *e)
{
    char args[2048];
    if (s->log == NULL) {
        return;
    }
    covan_format_plan_args(o, args, sizeof args);
    fprintf(s->log, "%-10s len %7.0f margin %6.3f %-16s %s\n", what, e->len, e->margin,
            e->limit >= 0 ? sc_state_info(SC_N_NAV + e->limit)->name : "-", args);
    fflush(s->log);
}

static void keep(covan_best_t *b, const covan_opts_t *o, const covan_eval_t *e)
{
    if (!b->e.ok || better(e, &b->e)) {
        b->o = *o;
        b->e = *e;
        b->found = e->ok && e->margin >= 1.0;
    }
}

/* ---- sc_gen's families ------------------------------------------------- */
static void search_gen(const covan_opts_t *base, const covan_target_t *t,
                       const covan_search_t *s, covan_best_t *best)
{
    static const double pauses3[] = {5.0, 10.0, 20.0};
    static const double pausesm[] = {5.0, 20.0};
    fam_t f;
    covan_opts_t o;
    covan_eval_t e;
    int i, b;
    for (i = 0; i < 3; i++) {
        f.kind = K_THREE;
        f.o = *base;
        f.o.plan = COVAN_PLAN_THREE_CYCLES;
        f.o.po.t_pause = pauses3[i];
        shortest(&f, T_ROT_MIN, s->t_rotate_max, t, &o, &e);
        logf_plan(s, "gen", &o, &e);
        keep(best, &o, &e);
    }
    for (b = 1; b <= 8; b++) {
        for (i = 0; i < 2; i++) {
            f.kind = K_MULTI;
            f.o = *base;
            f.o.plan = COVAN_PLAN_MULTI_AXIS;
            f.o.fast_axis_change = 1;
            f.o.po.n_blocks = b;
            f.o.po.t_pause_multi = pausesm[i];
            f.o.po.t_reorient = 5.0; /* sc_gen's multi-axis plan has no flag for it */
            shortest(&f, T_ROT_MIN, s->t_rotate_max / b, t, &o, &e);
            logf_plan(s, "gen", &o, &e);
            keep(best, &o, &e);
        }
    }
}

/* ---- free plans --------------------------------------------------------- */
typedef struct {
    covan_opts_t o;
    covan_eval_t e;
} cand_t;

static int cmp_cand(const void *a, const void *b)
{
    const cand_t *x = a, *y = b;
    return better(&x->e, &y->e) ? -1 : (better(&y->e, &x->e) ? 1 : 0);
}

/* common rotation scale of o's cycles re-bisected (weights = o's current
 * rotations relative to the longest) */
static void rescale(const covan_opts_t *o, const covan_target_t *t, const covan_search_t *s,
                    covan_opts_t *ro, covan_eval_t *re)
{
    fam_t f;
    double mx = 0.0;
    int i;
    f.kind = K_CUSTOM;
    f.o = *o;
    for (i = 0; i < o->n_cycles; i++) {
        mx = fmax(mx, o->cyc[i].t_rotate);
    }
    for (i = 0; i < o->n_cycles; i++) {
        f.w[i] = o->cyc[i].t_rotate / mx;
    }
    shortest(&f, T_ROT_MIN, fmin(s->t_rotate_max, 2.0 * mx), t, ro, re);
}

static int covers(const int *ax, int n)
{
    int m = 0, i;
    for (i = 0; i < n; i++) {
        m |= 1 << ax[i];
    }
    return m == 7;
}

static void descend(covan_opts_t *o, covan_eval_t *e, const covan_target_t *t,
                    const covan_search_t *s)
{
    static const double pauses[] = {5.0, 10.0, 20.0};
    static const double waits[] = {60.0, 180.0, 400.0};
    int sweep, improved = 1;
    for (sweep = 0; sweep < 4 && improved; sweep++) {
        int i, j;
        improved = 0;
        /* each cycle's rotation alone, others fixed */
        for (i = 0; i < o->n_cycles; i++) {
            covan_opts_t ro;
            covan_eval_t re;
            {
                double lo = T_ROT_MIN, hi = o->cyc[i].t_rotate;
                covan_opts_t best_o = *o;
                covan_eval_t best_e = *e;
                while (hi - lo > fmax(1.0, 0.03 * hi)) {
                    const double mid = floor(0.5 * (lo + hi) + 0.5);
                    if (mid <= lo || mid >= hi) {
                        break;
                    }
                    ro = *o;
                    ro.cyc[i].t_rotate = mid;
                    if (covan_eval(&ro, t, &re) == 0 && re.margin >= 1.0) {
                        hi = mid;
                        best_o = ro;
                        best_e = re;
                    } else {
                        lo = mid;
                    }
                }
                if (better(&best_e, e)) {
                    *o = best_o;
                    *e = best_e;
                    improved = 1;
                    logf_plan(s, "rotation", o, e);
                }
            }
        }
        /* each cycle's pauses */
        for (i = 0; i < o->n_cycles; i++) {
            for (j = 0; j < 3; j++) {
                covan_opts_t ro = *o;
                covan_eval_t re;
                if (pauses[j] >= o->cyc[i].t_pause) {
                    continue;
                }
                ro.cyc[i].t_pause = pauses[j];
                if (covan_eval(&ro, t, &re) == 0 && better(&re, e)) {
                    *o = ro;
                    *e = re;
                    improved = 1;
                    logf_plan(s, "pause", o, e);
                    break;
                }
            }
        }
        /* a static wait before a cycle, the rotations re-scaled */
        for (i = 0; i < o->n_cycles; i++) {
            for (j = 0; j < 3; j++) {
                covan_opts_t wo = *o, ro;
                covan_eval_t re;
                wo.cyc[i].t_wait = o->cyc[i].t_wait + waits[j];
                rescale(&wo, t, s, &ro, &re);
                if (re.ok && better(&re, e)) {
                    *o = ro;
                    *e = re;
                    improved = 1;
                    logf_plan(s, "wait", o, e);
                }
            }
            if (o->cyc[i].t_wait > 0.0) { /* or less wait */
                covan_opts_t wo = *o, ro;
                covan_eval_t re;
                wo.cyc[i].t_wait = 0.0;
                rescale(&wo, t, s, &ro, &re);
                if (re.ok && better(&re, e)) {
                    *o = ro;
                    *e = re;
                    improved = 1;
                    logf_plan(s, "no wait", o, e);
                }
            }
        }
        /* drop a cycle (all axes still rotated about) */
        for (i = 0; i < o->n_cycles && o->n_cycles > 3; i++) {
            covan_opts_t wo = *o, ro;
            covan_eval_t re;
            int ax[COVAN_MAX_CYCLES], n = 0;
            for (j = 0; j < o->n_cycles; j++) {
                if (j != i) {
                    ax[n] = o->cyc[j].axis;
                    wo.cyc[n++] = o->cyc[j];
                }
            }
            if (!covers(ax, n)) {
                continue;
            }
            wo.n_cycles = n;
            rescale(&wo, t, s, &ro, &re);
            if (re.ok && better(&re, e)) {
                *o = ro;
                *e = re;
                improved = 1;
                logf_plan(s, "drop", o, e);
                break;
            }
        }
    }
}

static void search_free(const covan_opts_t *base, const covan_target_t *t,
                        const covan_search_t *s, covan_best_t *best)
{
    int tab;
    for (tab = 1; tab <= 2; tab++) {
        cand_t *c;
        int nc = 0, cap = 1024, len, code, i, ntop;
        if (!(s->tables & (1 << (tab - 1)))) {
            continue;
        }
        c = malloc((size_t)cap * sizeof *c);
        if (c == NULL) {
            return;
        }
        for (len = 3; len <= s->max_len; len++) {
            int total = 1, ax[COVAN_MAX_CYCLES];
            for (i = 0; i < len; i++) {
                total *= 3;
            }
            for (code = 0; code < total && nc < cap; code++) {
                fam_t f;
                int v = code;
                for (i = 0; i < len; i++) {
                    ax[i] = v % 3;
                    v /= 3;
                }
                if (!covers(ax, len)) {
                    continue;
                }
                if (s->only_order != NULL) {
                    int same = (int)strlen(s->only_order) == len;
                    for (i = 0; same && i < len; i++) {
                        same = s->only_order[i] == "xyz"[ax[i]];
                    }
                    if (!same) {
                        continue;
                    }
                }
                f.kind = K_CUSTOM;
                f.o = *base;
                f.o.plan = COVAN_PLAN_CUSTOM;
                f.o.table_axes = tab;
                f.o.n_cycles = len;
                for (i = 0; i < len; i++) {
                    f.o.cyc[i].axis = ax[i];
                    f.o.cyc[i].t_pause = tab == 1 ? 20.0 : 5.0;
                    f.o.cyc[i].t_wait = 0.0;
                    f.w[i] = 1.0;
                }
                shortest(&f, T_ROT_MIN, s->t_rotate_max, t, &c[nc].o, &c[nc].e);
                if (c[nc].e.ok) {
                    logf_plan(s, "order", &c[nc].o, &c[nc].e);
                    nc++;
                }
            }
        }
        /* the multi-axis pattern: blocks of (x, y, z), short cycles */
        for (len = 2; s->block_orders && s->only_order == NULL && len <= 3 && nc < cap; len++) {
            fam_t f;
            f.kind = K_CUSTOM;
            f.o = *base;
            f.o.plan = COVAN_PLAN_CUSTOM;
            f.o.table_axes = tab;
            f.o.n_cycles = 3 * len;
            for (i = 0; i < 3 * len; i++) {
                f.o.cyc[i].axis = i % 3;
                f.o.cyc[i].t_pause = tab == 1 ? 20.0 : 5.0;
                f.o.cyc[i].t_wait = 0.0;
                f.w[i] = 1.0;
            }
            shortest(&f, T_ROT_MIN, s->t_rotate_max / len, t, &c[nc].o, &c[nc].e);
            if (c[nc].e.ok) {
                logf_plan(s, "blocks", &c[nc].o, &c[nc].e);
                nc++;
            }
        }
        qsort(c, (size_t)nc, sizeof *c, cmp_cand);
        ntop = nc < s->top ? nc : s->top;
        for (i = 0; i < ntop; i++) {
            covan_opts_t o = c[i].o;
            covan_eval_t e = c[i].e;
            if (s->insert && o.n_cycles < COVAN_MAX_CYCLES) {
                int pos, a;
                covan_opts_t bo = o;
                covan_eval_t be = e;
                for (pos = 0; pos <= o.n_cycles; pos++) {
                    for (a = 0; a < 3; a++) {
                        covan_opts_t wo = o, ro;
                        covan_eval_t re;
                        int j;
                        for (j = o.n_cycles; j > pos; j--) {
                            wo.cyc[j] = wo.cyc[j - 1];
                        }
                        wo.cyc[pos] = o.cyc[pos < o.n_cycles ? pos : o.n_cycles - 1];
                        wo.cyc[pos].axis = a;
                        wo.n_cycles = o.n_cycles + 1;
                        rescale(&wo, t, s, &ro, &re);
                        if (re.ok && better(&re, &be)) {
                            bo = ro;
                            be = re;
                        }
                    }
                }
                if (better(&be, &e)) {
                    o = bo;
                    e = be;
                    logf_plan(s, "insert", &o, &e);
                }
            }
            if (s->descent) {
                descend(&o, &e, t, s);
            }
            keep(best, &o, &e);
        }
        free(c);
    }
}

int covan_search(const covan_opts_t *base, const covan_target_t *t, const covan_search_t *s,
                 covan_best_t *gen, covan_best_t *free_plan)
{
    memset(gen, 0, sizeof *gen);
    memset(free_plan, 0, sizeof *free_plan);
    if (s->gen_families) {
        search_gen(base, t, s, gen);
    }
    search_free(base, t, s, free_plan);
    return 0;
}

int covan_sc_gen_args(const covan_opts_t *o, char *buf, size_t n)
{
    const sc_sim_plan_opts_t *p = &o->po;
    if (o->plan == COVAN_PLAN_THREE_CYCLES) {
        snprintf(buf, n, "--plan three-cycles --rate %g --t-initial %g --t-pause %g --t-rotate %g --t-remount %g",
                 p->rate / SC_SIM_DEG, p->t_initial, p->t_pause, p->t_rotate, p->t_remount);
        return 0;
    }
    if (o->plan == COVAN_PLAN_MULTI_AXIS && o->fast_axis_change != 0 && p->t_reorient == 5.0) {
        /* sc_gen: --t-rotate and --t-pause are the multi-axis rotations and pauses */
        snprintf(buf, n, "--plan multi-axis --rate %g --t-initial %g --t-pause %g --t-rotate %g --blocks %d",
                 p->rate / SC_SIM_DEG, p->t_initial, p->t_pause_multi, p->t_rotate_multi,
                 p->n_blocks);
        return 0;
    }
    if (o->plan == COVAN_PLAN_CUSTOM) {
        /* sc_gen takes the free plan with covan's own options (both build
         * it with sc_sim_plan_cycles) */
        covan_format_plan_args(o, buf, n);
        return 0;
    }
    snprintf(buf, n, "(none: a multi-axis plan with an axis change other than 5 s)");
    return -1;
}

int covan_print_plan(FILE *f, const covan_opts_t *o)
{
    static sc_sim_config_t s;
    static const char *mn[] = {"+x", "+y", "+z", "-x", "-y", "-z"};
    sc_config_t c;
    char args[2048];
    double t0 = 0.0;
    int i, cur;
    if (covan_configure(o, &s, &c) != 0) {
        return -1;
    }
    covan_format_plan_args(o, args, sizeof args);
    fprintf(f, "covan %s\n", args);
    fprintf(f, "plan: %d segments, %.0f s; %s table; initial mounting: instrument %s along table axis 0\n",
            s.n_segs, sc_sim_plan_duration(&s), s.naxes == 1 ? "one-axis" : "two-axis",
            (unsigned)s.initial_mount < 6u ? mn[s.initial_mount] + 1 : "?");
    cur = s.initial_mount % 3;
    for (i = 0; i < s.n_segs; i++) {
        const sc_sim_segment_t *g = &s.seg[i];
        fprintf(f, "%3d  t=%7.0f s  %-8s %6.0f s", i + 1, t0, sc_sim_phase_name(g->type),
                g->duration);
        if (g->type == SC_SIM_SEG_ROTATE) {
            fprintf(f, "  axis %d at %+.1f deg/s (instrument %c along it)", g->axis,
                    g->rate / SC_SIM_DEG, "xyz"[cur]);
        } else if (g->type == SC_SIM_SEG_MOVE) {
            cur = (cur + (g->angle < 0.0 ? 1 : 2)) % 3;
            fprintf(f, "  axis %d by %+.1f deg: instrument %c to table axis 0", g->axis,
                    g->angle / SC_SIM_DEG, "xyz"[cur]);
        } else if (g->type == SC_SIM_SEG_REMOUNT || g->type == SC_SIM_SEG_GAP) {
            cur = g->mount % 3;
            fprintf(f, "  re-mount: instrument %s along table axis 0",
                    (unsigned)g->mount < 6u ? mn[g->mount] : "?");
        }
        fprintf(f, "\n");
        t0 += g->duration;
    }
    return 0;
}

/* sch_opts.c - the table-driven command-line parser of the host tools
 * (sch_opts.h). */
#include <limits.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "sch_text.h"
#include "sch_opts.h"

static const sch_opt_t *find(const sch_opt_t *const *tabs, const char *name)
{
    int t, k;
    for (t = 0; tabs[t] != NULL; t++) {
        for (k = 0; tabs[t][k].name != NULL; k++) {
            if (strcmp(tabs[t][k].name, name) == 0) {
                return &tabs[t][k];
            }
        }
    }
    return NULL;
}

static long bound(double x)
{
    if (x <= (double)LONG_MIN) {
        return LONG_MIN;
    }
    return x >= (double)LONG_MAX ? LONG_MAX : (long)x;
}

/* The index of word v among the '|'-separated choices, or -1. */
static int choice(const char *choices, const char *v)
{
    const char *p = choices;
    const size_t lv = strlen(v);
    int k = 0;
    while (p != NULL && *p != '\0') {
        const char *bar = strchr(p, '|');
        const size_t l = bar != NULL ? (size_t)(bar - p) : strlen(p);
        if (l == lv && strncmp(p, v, l) == 0) {
            return k;
        }
        p = bar != NULL ? bar + 1 : NULL;
        k++;
    }
    return -1;
}

static int number(const sch_opt_t *o, const char *v, char *err, size_t n)
{
    double d;
    if (sch_text_real(v, &d) != 0 || !(d >= o->min && d <= o->max)) {
        snprintf(err, n, "%s: a number from %g to %g, not '%s'", o->name, o->min, o->max, v);
        return -1;
    }
    *(double *)o->dst = d * (o->scale != 0.0 ? o->scale : 1.0);
    return 0;
}

static int integer(const sch_opt_t *o, const char *v, char *err, size_t n)
{
    const long lo = bound(o->min), hi = bound(o->max);
    long l;
    if (sch_text_long(v, lo, hi, &l) != 0) {
        snprintf(err, n, "%s: an integer from %ld to %ld, not '%s'", o->name, lo, hi, v);
        return -1;
    }
    if (o->kind == SCH_OPT_INT) {
        *(int *)o->dst = (int)l;
    } else {
        *(int64_t *)o->dst = (int64_t)l;
    }
    return 0;
}

static int string(const sch_opt_t *o, const char *v, char *err, size_t n)
{
    const double l = (double)strlen(v);
    if (!(l >= o->min && l <= o->max)) {
        snprintf(err, n, "%s: %g to %g characters, not %.0f", o->name, o->min, o->max, l);
        return -1;
    }
    *(const char **)o->dst = v;
    return 0;
}

static int word(const sch_opt_t *o, const char *v, char *err, size_t n)
{
    const int k = choice(o->choices, v);
    if (k < 0) {
        snprintf(err, n, "%s: one of %s, not '%s'", o->name, o->choices, v);
        return -1;
    }
    *(int *)o->dst = o->values != NULL ? o->values[k] : k;
    return 0;
}

static int call(const sch_opt_t *o, const char *v, char *err, size_t n)
{
    char why[200] = "not valid";
    if (o->fn(v, o->dst, why, sizeof why) != 0) {
        snprintf(err, n, "%s: %s", o->name, why);
        return -1;
    }
    return 0;
}

/* A value v into o's destination: 0, or -1 (message in err). */
static int store_value(const sch_opt_t *o, const char *v, char *err, size_t n)
{
    switch (o->kind) {
    case SCH_OPT_REAL:
        return number(o, v, err, n);
    case SCH_OPT_INT:
    case SCH_OPT_I64:
        return integer(o, v, err, n);
    case SCH_OPT_STRING:
    case SCH_OPT_OPTSTRING:
        return string(o, v, err, n);
    case SCH_OPT_CHOICE:
        return word(o, v, err, n);
    default:
        return call(o, v, err, n);
    }
}

/* The option o with the next argument v (NULL: there is none): the number
 * of arguments it used (0 or 1), or -1 (message in err). */
static int store(const sch_opt_t *o, const char *v, char *err, size_t n)
{
    if (o->kind == SCH_OPT_SET || o->kind == SCH_OPT_CLEAR) {
        *(int *)o->dst = o->kind == SCH_OPT_SET;
        return 0;
    }
    if (o->kind == SCH_OPT_OPTSTRING && (v == NULL || strncmp(v, "--", 2) == 0)) {
        *(const char **)o->dst = NULL;
        return 0;
    }
    if (v == NULL) {
        snprintf(err, n, "%s: needs a value%s%s", o->name, o->arg != NULL ? ": " : "",
                 o->arg != NULL ? o->arg : "");
        return -1;
    }
    return store_value(o, v, err, n) == 0 ? 1 : -1;
}

int sch_opts_one(const sch_opt_t *const *tabs, int argc, char **argv, int *i, char *err,
                 size_t n)
{
    const sch_opt_t *o = find(tabs, argv[*i]);
    int used;
    if (o == NULL) {
        return 0;
    }
    used = store(o, *i + 1 < argc ? argv[*i + 1] : NULL, err, n);
    if (used < 0) {
        return -1;
    }
    if (o->seen != NULL) {
        *o->seen = 1;
    }
    *i += used;
    return 1;
}

int sch_opts_parse(const sch_opt_t *const *tabs, int argc, char **argv, char **pos, int max_pos,
                   int *n_pos, char *err, size_t n)
{
    int i, rc;
    if (n_pos != NULL) {
        *n_pos = 0;
    }
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            return SCH_OPTS_HELP;
        }
        rc = sch_opts_one(tabs, argc, argv, &i, err, n);
        if (rc < 0) {
            return SCH_OPTS_ERROR;
        }
        if (rc > 0) {
            continue;
        }
        if (strncmp(a, "--", 2) == 0 || pos == NULL || *n_pos >= max_pos) {
            snprintf(err, n, "%s: %s", a,
                     strncmp(a, "--", 2) == 0 ? "unknown option"
                                              : "unexpected argument");
            return SCH_OPTS_ERROR;
        }
        pos[(*n_pos)++] = argv[i];
    }
    return SCH_OPTS_OK;
}

void sch_opts_usage(FILE *f, const sch_opt_t *const *tabs, int col)
{
    int t, k;
    for (t = 0; tabs[t] != NULL; t++) {
        for (k = 0; tabs[t][k].name != NULL; k++) {
            const sch_opt_t *o = &tabs[t][k];
            const char *h = o->help != NULL ? o->help : "";
            char head[96];
            int w = snprintf(head, sizeof head, "  %s%s%s", o->name, o->arg != NULL ? " " : "",
                             o->arg != NULL ? o->arg : "");
            fprintf(f, "%s", head);
            if (w >= col) {
                fprintf(f, "\n%*s", col, "");
            } else {
                fprintf(f, "%*s", col - w, "");
            }
            for (; *h != '\0'; h++) {
                fputc(*h, f);
                if (*h == '\n') {
                    fprintf(f, "%*s", col, "");
                }
            }
            if (o->kind == SCH_OPT_REAL || o->kind == SCH_OPT_INT || o->kind == SCH_OPT_I64) {
                fprintf(f, " [%g, %g]", o->min, o->max);
            }
            fputc('\n', f);
        }
    }
}

int sch_opts_cli(const char *prog, const char *head, int col, const sch_opt_t *const *tabs,
                 int argc, char **argv, char **pos, int max_pos, int *n_pos)
{
    char err[300];
    const int rc = sch_opts_parse(tabs, argc, argv, pos, max_pos, n_pos, err, sizeof err);
    if (rc == SCH_OPTS_HELP) {
        if (head != NULL) {
            puts(head);
        }
        sch_opts_usage(stdout, tabs, col);
    } else if (rc != SCH_OPTS_OK) {
        fprintf(stderr, "%s: %s (--help lists the options)\n", prog, err);
    }
    return rc;
}

void sch_opts_copy(sch_opt_t *t, size_t cap, const sch_opt_t *rows, size_t size)
{
    if (size > cap * sizeof t[0]) {
        abort(); /* the table's array is too small for its rows */
    }
    memcpy(t, rows, size);
}

int sch_opts_grade(const char *v, void *dst, char *why, size_t n)
{
    snprintf(why, n, "nav, mems or consumer, not '%s'", v);
    return sch_text_grade(v, (sc_grade_t *)dst);
}

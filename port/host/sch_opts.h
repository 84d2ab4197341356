/*
 * sch_opts.h - the one command-line parser of the host tools (sc_gen, covan,
 * covan_mc, covan_opt): each tool describes its options in a table, one row
 * an option (name, kind, range, destination, help), and this parser does the
 * rest: the loop over argv, the strict value parsing of sch_text.h, the
 * range checks, the messages ("--opt: reason") and the usage lines.
 *
 * Every option has a range: numbers [min, max] (inclusive), a word its list
 * of choices, a string 1..max bytes (min 0 admits ""), a callback what it
 * checks. A table ends with a row whose name is NULL.
 */
#ifndef SCH_OPTS_H
#define SCH_OPTS_H

#include <stddef.h>
#include <stdio.h>

typedef enum {
    SCH_OPT_SET = 0,   /* no value: *(int *)dst = 1 */
    SCH_OPT_CLEAR,     /* no value: *(int *)dst = 0 */
    SCH_OPT_REAL,      /* finite number in [min, max], times scale (0: 1), *(double *)dst */
    SCH_OPT_INT,       /* decimal integer in [min, max], *(int *)dst */
    SCH_OPT_I64,       /* decimal integer in [min, max], *(int64_t *)dst */
    SCH_OPT_STRING,    /* min..max bytes, *(const char **)dst = the argument itself */
    SCH_OPT_OPTSTRING, /* like STRING, but the value is optional: taken only if the
                          next argument exists and does not start with "--" (else NULL) */
    SCH_OPT_CHOICE,    /* one of the '|'-separated words of choices; *(int *)dst =
                          values[k] (values NULL: k) */
    SCH_OPT_CALL       /* fn(value, dst, why, n): 0 accepted, -1 refused (reason in why) */
} sch_opt_kind_t;

typedef int (*sch_opt_fn)(const char *value, void *dst, char *why, size_t n);

typedef struct {
    const char *name;     /* "--seed"; NULL ends the table */
    sch_opt_kind_t kind;
    double min, max;      /* the range (see the kinds) */
    void *dst;
    const char *arg;      /* the value's name in the usage ("S", "FILE"), NULL: none */
    const char *help;     /* usage text; '\n' starts a continuation line */
    int *seen;            /* if not NULL: set to 1 when the option is given */
    double scale;         /* SCH_OPT_REAL: the stored value is value * scale (0: 1) */
    const char *choices;  /* SCH_OPT_CHOICE: "one-axis|two-axis" */
    const int *values;    /* SCH_OPT_CHOICE: the value of each choice, NULL: its index */
    sch_opt_fn fn;        /* SCH_OPT_CALL */
} sch_opt_t;

/* A row's common fields, as designated initializers (add .seen, .scale,
 * .choices, .values or .fn after it); a table ends with {SCH_OPT_END}. */
#define SCH_OPT(nm, k, lo, hi, d, a, h) \
    .name = (nm), .kind = (k), .min = (lo), .max = (hi), .dst = (d), .arg = (a), .help = (h)
#define SCH_OPT_END .name = NULL

/* Results of sch_opts_parse and sch_opts_one. */
#define SCH_OPTS_OK 0
#define SCH_OPTS_HELP 1    /* --help or -h was given (nothing printed) */
#define SCH_OPTS_ERROR (-1) /* message in err */

/* Option argv[*i] against the tables (a NULL-terminated list of tables):
 * 1 it is one of theirs and was accepted (*i advanced past its value),
 * 0 it is not one of theirs, -1 refused (message "--opt: reason" in err). */
int sch_opts_one(const sch_opt_t *const *tabs, int argc, char **argv, int *i, char *err,
                 size_t n);

/* The whole command line: SCH_OPTS_OK, SCH_OPTS_HELP or SCH_OPTS_ERROR (message
 * in err). Arguments that do not start with "--" go to pos[] (at most
 * max_pos, counted in *n_pos) if pos is not NULL, else they are refused;
 * "-h" counts as --help. */
int sch_opts_parse(const sch_opt_t *const *tabs, int argc, char **argv, char **pos, int max_pos,
                   int *n_pos, char *err, size_t n);

/* sch_opts_parse for a tool's main: on --help prints head (if not NULL),
 * then the usage of the tables (column col) on stdout; on an error prints
 * "prog: message (--help lists the options)" on stderr. Returns
 * SCH_OPTS_OK, SCH_OPTS_HELP or SCH_OPTS_ERROR. */
int sch_opts_cli(const char *prog, const char *head, int col, const sch_opt_t *const *tabs,
                 int argc, char **argv, char **pos, int max_pos, int *n_pos);

/* Copies the rows (size bytes, ending with SCH_OPT_END) into t[0..cap-1];
 * aborts if they do not fit (a table grew past its array). */
void sch_opts_copy(sch_opt_t *t, size_t cap, const sch_opt_t *rows, size_t size);

/* A SCH_OPT_CALL callback: "nav" or "mems" into *(sc_grade_t *)dst. */
int sch_opts_grade(const char *v, void *dst, char *why, size_t n);

/* The usage lines of the tables, aligned at column `col`; numeric ranges are
 * shown as [min, max]. */
void sch_opts_usage(FILE *f, const sch_opt_t *const *tabs, int col);

#endif /* SCH_OPTS_H */

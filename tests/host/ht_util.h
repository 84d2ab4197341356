/*
 * ht_util.h - support of the host tests: a private temporary directory,
 * running the programs (sc_gen, host_sim) through the shell, files, and
 * host_sim's result JSON as C structures.
 */
#ifndef HT_UTIL_H
#define HT_UTIL_H

#include <stddef.h>
#include "ht_json.h"

#ifndef HOST_BIN_DIR
#error "HOST_BIN_DIR: the directory of sc_gen and host_sim (set by host_sim/host.mk)"
#endif
#ifndef HOST_TEST_DIR
#error "HOST_TEST_DIR: tests/host, absolute (set by host_sim/host.mk)"
#endif
#define HT_GEN HOST_BIN_DIR "/sc_gen"
#define HT_HOST_SIM HOST_BIN_DIR "/host_sim"

/* This program's temporary directory (created on first use, removed at
 * exit unless HOST_TEST_KEEP is set). */
const char *ht_dir(void);
/* ht_dir()/name; the result lives until the 8th next call. */
const char *ht_path(const char *name);

/* Runs a command through /bin/sh; its exit status (-1 if it did not exit). */
int ht_sh(const char *fmt, ...);

/* Runs a command through /bin/sh under timeout(1): past `seconds` the
 * command's whole process group gets SIGKILL, a message is printed and
 * the status is 137 (a test that would hang fails instead). */
int ht_sh_bounded(int seconds, const char *fmt, ...);
/* The bound of the network-namespace runs (netns_run.sh), seconds. */
#define HT_NETNS_LIMIT_S 300

/* Whole file, NUL-terminated (free it); NULL if unreadable. */
char *ht_slurp(const char *path, size_t *len);
/* 1 if both files exist and are byte-identical. */
int ht_same_file(const char *a, const char *b);

#define HT_MAX_PARAMS 64
#define HT_MAX_UNITS 8

typedef struct {
    const char *name;
    double estimate, sigma, sigma0, truth;
    int has_truth;
} ht_param_t;

typedef struct {
    int unit_id;
    double t_ref, duration_s;
    long samples, lost_samples, rejected_samples;
    int n;
    ht_param_t p[HT_MAX_PARAMS];
    const hj_t *json;          /* the unit's object (extra keys) */
} ht_unit_t;

typedef struct {
    int n;
    ht_unit_t unit[HT_MAX_UNITS];
    hj_t *doc;
    const hj_t *input;         /* the "input" object */
} ht_result_t;

/* 0, or -1 if the file is missing, not JSON, or lacks a contract key. */
int ht_load_result(const char *path, ht_result_t *r);
void ht_free_result(ht_result_t *r);

/* Largest |estimate - truth| / sigma of a unit (-1 without truth); adds
 * the squares and the count to *ss and *n if not NULL. */
double ht_worst_z(const ht_unit_t *u, double *ss, int *n, const char **worst);

/* Prints the parameters whose |error|/sigma exceeds `above`, and a summary. */
void ht_print_unit(const char *label, const ht_unit_t *u, double above);

#endif /* HT_UTIL_H */

/*
 * hs_opts.h - host_sim's command line (INTERFACES.md "Programs").
 */
#ifndef HS_OPTS_H
#define HS_OPTS_H

#include <stddef.h>
#include <stdio.h>
#include "sc_params.h"
#include "hs_config.h"

typedef struct {
    int live;                 /* --lcm [URL] */
    const char *url;
    const char *log_path;     /* --log FILE */
    sc_grade_t grade;         /* a priori model (default nav) */
    int16_t motion;           /* --motion: SC_MOTION_*, -1 not given */
    const char *out_json;     /* --out FILE.json */
    const char *trace_csv;    /* --trace FILE.csv */
    int publish;              /* --log: also publish SELFCAL_ESTIMATE on LCM */
    const char *publish_url;
    double tick_s;            /* estimate / trace period of stream time (1 s) */
    double timeout_s;         /* live: end after this long without a message (0: never) */
    const char *ready_file;   /* created once subscribed (for scripts) */
    int progress;             /* -1 auto (terminal), 0, 1 */
    int quiet;                /* no report on stdout */
    const char *checkpoint_dir; /* --checkpoint DIR: save the run every checkpoint_every_s */
    double checkpoint_every_s;  /* of stream time (default 60 s) */
    int checkpoint_sync;        /* fdatasync every write (default 1; --checkpoint-no-sync) */
    int resume;                 /* --resume: start from DIR's newest valid checkpoint */
    int grade_given;            /* --grade was given */
    const char *config_path;    /* --config FILE: the a priori model (hs_config.h) */
    hs_config_t config;         /* loaded by hs_opts_parse when config_path is set */
    int accept_damage;          /* --accept-damage: exit 0 for a damaged log */
    int passes;                 /* --passes N: --log read N times (default 1) */
} hs_opts_t;

/* The range of every option (checked by hs_opts_parse; docs/HOST.md). */
#define HS_TICK_MIN_S 0.01
#define HS_TICK_MAX_S 86400.0
#define HS_TIMEOUT_MAX_S 1e6
#define HS_CKPT_EVERY_MIN_S 0.01
#define HS_CKPT_EVERY_MAX_S 1e6
#define HS_PATH_MAX 4095          /* bytes of a file or directory name (1 .. this) */
#define HS_URL_MAX 400            /* bytes of an LCM URL (1 .. this) */

void hs_opts_default(hs_opts_t *o);

/* 0: run; 1: help printed; -1: error (reason in err). */
int hs_opts_parse(int argc, char **argv, hs_opts_t *o, char *err, size_t n);

void hs_opts_usage(FILE *f);

#endif /* HS_OPTS_H */

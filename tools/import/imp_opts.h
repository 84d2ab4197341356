/*
 * imp_opts.h - sc_import's command line: every option range-checked, and
 * the stream description (LSBs, rate, latitude, gravity) it implies.
 */
#ifndef IMP_OPTS_H
#define IMP_OPTS_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include "imp_core.h"

#define IMP_NAME_MAX 256

typedef struct {
    const char *in_path, *out_path;
    int format;            /* -1 auto (a comma in the first line: CSV), 0 blanks, 1 CSV */
    int header;            /* -1 auto (a field that is not a number), 0 none, 1 yes */
    const char *gyro_cols, *acc_cols, *time_col, *temp_cols;
    double time_scale;     /* seconds per unit of the time column */
    double rate_hz;        /* --rate: 0 if not given */
    imp_unit_t gyro_unit, acc_unit;
    double gyro_lsb_si, acc_lsb_si; /* counts: SI per count (0: not given) */
    double gyro_zero, acc_zero;     /* counts */
    const char *acc_lsb_text;       /* --acc-lsb as given (g needs --g) */
    double g0;             /* one g, m/s^2 */
    int passthrough;       /* counts out as they came in */
    double dtheta_lsb, dv_lsb, temp_lsb; /* 0: default */
    int have_dtheta_lsb, have_dv_lsb;
    double temp_rate_hz;
    int32_t unit_id;
    char name[IMP_NAME_MAX];
    double latitude_rad, gravity;
    int have_gravity;
    int64_t utime0;
    int skip_bad;
    double max_gap;        /* nominal periods */
    long max_line;         /* bytes */
    long long max_bytes;   /* of the input */
    int quiet;
} imp_opts_t;

void imp_opts_default(imp_opts_t *o);
void imp_opts_usage(FILE *f);

/* 0, 1 (--help printed), -1 (reason in err). */
int imp_opts_parse(int argc, char **argv, imp_opts_t *o, char *err, size_t n);

/* The default LSB of the angle (or velocity) increment at a nominal rate:
 * 1e-8 rad (1e-7 m/s), times 10 until 2000 deg/s (16 g) over two nominal
 * periods still fits in int32. */
double imp_default_dtheta_lsb(double rate_hz);
double imp_default_dv_lsb(double rate_hz);

#endif /* IMP_OPTS_H */

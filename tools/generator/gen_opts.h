/*
 * gen_opts.h - the generator's command line and the simulator
 * configuration it selects.
 */
#ifndef GEN_OPTS_H
#define GEN_OPTS_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include "sc_sim.h"
#include "gen_plan.h"

typedef struct {
    /* output: exactly one of live / log */
    int live;
    const char *url;          /* live: LCM URL (NULL: LCM's default) */
    const char *log_path;     /* log: file to write */
    double speed;             /* live: real-time multiple; 0 = as fast as possible */
    /* experiment */
    sc_grade_t grade;
    uint64_t seed;
    int units;
    gen_profile_t profile;
    gen_plan_t plan;
    double imu_rate_hz;
    int lever;                /* lever arms from the rotation centre */
    double drop;              /* probability that an IMU sample is lost */
    int have_tilt;
    double tilt_deg;          /* table axis above horizontal (default: the simulator's 0.3) */
    double gyro_bi_degh;      /* Gauss-Markov bias instability, 1 sigma (tau 600 s) */
    double acc_bi_mg;
    int ideal;                /* no noise, (almost) no quantisation */
    int have_utime0;
    int64_t utime0;           /* utime of t = 0 (default: 0 for logs, now when live) */
    int have_plan, have_hand; /* --plan, --hand given */
    double tremor_deg;        /* hand tremor in the hand rests, rotation amplitude */
    double tremor_mm;         /* translation amplitude */
    int quiet;
    const char *truth_path;   /* --truth FILE: the sensor errors instead of drawing them */
    const char *write_truth_path; /* --write-truth FILE: the truth used, text form */
} gen_opts_t;

void gen_opts_default(gen_opts_t *o);

/* 0: run; 1: help printed; -1: error (reason in err). */
int gen_opts_parse(int argc, char **argv, gen_opts_t *o, char *err, size_t n);

void gen_opts_usage(FILE *f);

/* The simulator configuration of the options (with --truth, the file's
 * truth); -1 (reason in err) if invalid. */
int gen_opts_sim_config(const gen_opts_t *o, sc_sim_config_t *cfg, char *err, size_t n);

#endif /* GEN_OPTS_H */

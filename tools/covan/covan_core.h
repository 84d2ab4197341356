/* covan_core.h - covariance analysis with the library's own filter.
 *
 * Runs the truth simulator noise-free (sc_sim_config_ideal, zero truth) over
 * a plan and a temperature profile, through a fresh sc_calib_t: the library's
 * own F, H, Q, R, gating/deferral and U-D code. With noise-free data and a
 * perfect sensor the innovations are ~0 and the covariance recursion depends
 * only on the trajectory (attitude, rates, temperatures): this is the
 * covariance analysis. Sigmas are recorded every `every_s` seconds. */
#ifndef COVAN_CORE_H
#define COVAN_CORE_H

#include "sc_instance.h" /* the inspection header: looks inside sc_calib_t */
#include "sc_sim.h"
#include "sch_opts.h"
#include <stdio.h>

typedef enum { COVAN_PROF_SELF_HEATING = 0, COVAN_PROF_CHAMBER, COVAN_PROF_CONSTANT,
               COVAN_PROF_SINGLE_EXP, COVAN_PROF_RAMP, COVAN_PROF_TABLE } covan_profile_t;
typedef enum { COVAN_PLAN_THREE_CYCLES = 0, COVAN_PLAN_MULTI_AXIS, COVAN_PLAN_CUSTOM } covan_plan_t;

/* A custom plan (COVAN_PLAN_CUSTOM, --plan custom --cycles ...): the
 * simulator's free plan, sc_sim_plan_cycles (tools/sim/sc_sim.h), which
 * sc_gen --cycles builds too. */
#define COVAN_MAX_CYCLES SC_SIM_MAX_CYCLES
typedef sc_sim_cycle_t covan_cycle_t;

typedef struct {
    sc_grade_t grade;
    covan_profile_t profile;
    covan_plan_t plan;
    sc_sim_plan_opts_t po;      /* plan builder options (rate, durations, ...) */
    int table_axes;             /* custom plan: 1 one-axis table (re-mounts), 2 two-axis */
    int n_cycles;               /* custom plan */
    covan_cycle_t cyc[COVAN_MAX_CYCLES];
    int fast_axis_change;       /* multi-axis: -1 default, 1 fast (short rotations,
                                   n_blocks), 0 slow (1 block, long rotations, same length) */
    double duration;            /* > 0: stop at this time, s */
    double ramp_rate;           /* C/s for the ramp profile */
    /* COVAN_PROF_TABLE: n rows of time (s) and six temperatures (C), accel
     * x y z then gyro x y z; must outlive covan_run (covan_read_table) */
    int table_n;
    double *table_t;
    double (*table_T)[SC_SIM_N_TEMP];
    double sample_rate;         /* Hz (default 100) */
    int n_sub;                  /* simulator quadrature sub-intervals (default 1) */
    double every_s;             /* record interval, s (default 10) */
    double temp_noise;          /* temperature sensor noise, C; < 0 (default): 0
                                   except for the constant profile, where the
                                   nominal 0.005 C is used (see covan_configure) */
    /* optional: edits the library's configuration after covan_configure
     * built it (e.g. a priori sigmas, gate; used by covan_ref's cause switches) */
    void (*cfg_hook)(sc_config_t *c, void *user);
    void *cfg_user;
} covan_opts_t;

#define COVAN_NT SC_SIM_N_TEMP
typedef struct {
    double t;
    double T[COVAN_NT], dTdt[COVAN_NT];
    double rate_deg_s[2];       /* table axis 0, 1 */
    double sigma[SC_N_PARAMS];  /* engineering units (sc_params.h eng_unit) */
} covan_rec_t;

typedef struct {
    int n, cap;
    covan_rec_t *rec;
    double sigma0[SC_N_PARAMS]; /* engineering units */
    double sigma[SC_N_PARAMS];  /* final */
    double plan_s;              /* plan length, s */
    double sim_s;               /* simulated time covered, s */
    double wall_s;              /* wall time of the run, s */
    sc_counters_t cnt;
    /* final correlations: for each parameter, the other parameter with the
     * largest |correlation| and that correlation */
    int corr_with[SC_N_PARAMS];
    double corr[SC_N_PARAMS];
} covan_out_t;

/* Hook called before (post = 0) and after (post = 1) every sc_step. */
typedef void (*covan_hook_t)(void *user, const sc_calib_t *cal, int post);

void covan_opts_default(covan_opts_t *o);
/* Builds the simulator and library configurations of o. */
int covan_configure(const covan_opts_t *o, sc_sim_config_t *s, sc_config_t *c);
/* Runs; out->rec is malloc'ed (covan_out_free). Returns 0 on success. */
int covan_run(const covan_opts_t *o, covan_out_t *out, covan_hook_t hook, void *user);
void covan_out_free(covan_out_t *out);

/* The plan and profile options of covan, covan_mc and covan_opt as rows of
 * the host tools' option parser (port/host/sch_opts.h), with o's fields as
 * destinations; the table ends with SCH_OPT_END. */
#define COVAN_N_OPTS 32
#define COVAN_USAGE_COL 30
void covan_opt_rows(covan_opts_t *o, sch_opt_t t[COVAN_N_OPTS]);
/* Command-line option argv[*i] (and its value) into o: 1 consumed (*i
 * advanced past the value), 0 not a plan/profile option, -1 bad value
 * (message on stderr). The options are those of covan_opt_rows. */
int covan_parse_opt(covan_opts_t *o, int argc, char **argv, int *i);
/* The usage lines of the options covan_parse_opt knows. */
void covan_opts_usage(FILE *f);
/* "x:300:20,y:300:20:60,..." (axis:t_rotate[:t_pause[:t_wait]]) into o's
 * custom cycles; a missing t_pause is po.t_pause (20), t_wait 0. 0 on success. */
int covan_parse_cycles(const char *s, covan_opts_t *o);
/* o's custom cycles in that form (buffer of n bytes). */
void covan_format_cycles(const covan_opts_t *o, char *buf, size_t n);
/* Options that reproduce o's plan on the covan command line (buffer of n
 * bytes), e.g. "--plan custom --table two-axis --t-initial 120 ... --cycles ...". */
void covan_format_plan_args(const covan_opts_t *o, char *buf, size_t n);
/* Final sigmas as "name sigma" lines (engineering units); read back into
 * s[SC_N_PARAMS] (parameters not in the file: -1). 0 on success. */
int covan_write_sigmas(const char *path, const covan_out_t *out);
int covan_read_sigmas(const char *path, double s[SC_N_PARAMS]);
int covan_parse_profile(const char *s, covan_profile_t *p);
int covan_parse_plan(const char *s, covan_plan_t *p);
/* Reads a CSV of "time,T_ax,T_ay,T_az,T_gx,T_gy,T_gz" (a header line and
 * lines starting with '#' are skipped) into o (profile = TABLE). 0 on success. */
int covan_read_table(const char *path, covan_opts_t *o);
const char *covan_profile_name(covan_profile_t p);
/* 1 for the temperature coefficients (the paper's ">= 10x" claim) */
int covan_is_temp_coeff(int param);

#endif

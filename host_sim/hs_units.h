/*
 * hs_units.h - the units host_sim calibrates: one sc_calib_t per unit_id
 * heard (up to HS_MAX_UNITS), configured from the unit's own imu_config_t
 * (LSBs, rate, latitude, gravity: never from flags), fed with its samples in
 * order, and the truth when a generator publishes it. Lost samples are
 * detected from seq here as well as counted by the library.
 */
#ifndef HS_UNITS_H
#define HS_UNITS_H

#include <stdint.h>
#include "sc_calib.h"
#include "selfcal_imu_config_t.h"
#include "selfcal_imu_raw_t.h"
#include "selfcal_temperature_t.h"
#include "selfcal_params_t.h"

#ifndef HS_MAX_UNITS
#define HS_MAX_UNITS 8
#endif
#define HS_NAME_MAX 128
/* Refused imu_config_t are counted per unit_id for this many ids (the rest
 * together, as "other"). */
#define HS_REFUSED_IDS 16
/* utime accepted from the wire: |utime| <= 2^62 (about 146,000 years), so
 * that the difference of any two is an int64_t. */
#define HS_UTIME_LIMIT ((int64_t)1 << 62)
/* A sample more than this after or before the unit's last sample is an
 * absurd time jump: counted, not given to the library ... */
#define HS_MAX_JUMP_US ((int64_t)3600 * 1000000)
/* ... unless this many consecutive samples agree on the new time base
 * (the clock really stepped): then the stream goes on from there. */
#define HS_REBASE_RUN 8

typedef struct {
    double sample_rate_hz, dtheta_lsb, dv_lsb, temp_lsb, latitude, gravity;
} hs_stream_cfg_t;

typedef struct {
    int32_t unit_id;
    int configured;                 /* calibrator initialised */
    char name[HS_NAME_MAX];         /* imu_config_t.name */
    hs_stream_cfg_t stream;         /* the imu_config_t it was configured with */
    sc_calib_t *cal;                /* NULL until configured */
    /* truth (SELFCAL_TRUTH), mapped onto the library's parameters by name */
    int have_truth;
    double truth_t_ref;
    double truth[SC_N_PARAMS];
    int has_truth[SC_N_PARAMS];
    int truth_unmatched;            /* truth names the library does not estimate */
    /* intake */
    long imu_msgs, temp_msgs, config_msgs, truth_msgs;
    long config_changes;            /* imu_config_t differing from the first (ignored) */
    long seq_lost, temp_lost;       /* gaps in seq */
    long imu_rejected;              /* sc_push_imu said SC_E_REJECTED */
    long temp_rejected;
    long before_config;             /* data while not configured (its imu_config_t refused) */
    long after_end;                 /* data after the unit's end (ignored) */
    int have_seq, have_tseq;
    int32_t last_seq, last_tseq;
    int64_t first_utime, last_utime;
    int64_t next_tick;
    int ended;
    /* absurd time stamps (HS_UTIME_LIMIT, HS_MAX_JUMP_US) */
    long time_jumps;                /* samples dropped for their utime */
    long time_rebases;              /* new time bases accepted */
    int64_t jump_base;              /* utime of the last dropped sample */
    int jump_run;                   /* consecutive dropped samples agreeing with it */
} hs_unit_t;

typedef struct {
    int32_t unit_id;
    long count;
} hs_refused_t;

/* host_sim --passes: what one unit_id carries from pass to pass. */
#define HS_PASSES_MAX 5
/* a pass after the first starts from the previous estimate, with this many
 * of its sigmas (but for the gyro biases; the user's prior is put back at
 * its end) */
#define HS_PASS_SIGMA_K 3.0
typedef struct {
    int32_t unit_id;
    sc_real_t p0[SC_N_STATES];      /* the next pass's a priori values (cfg.p0, internal
                                       units): the previous pass's estimate */
    sc_real_t sigma0[SC_N_STATES];  /* its a priori sigmas (cfg.sigma0): HS_PASS_SIGMA_K of
                                       the previous pass's (at most the user's); the
                                       frame states' and the gyro biases' the user's */
    sc_real_t p0_user[SC_N_STATES]; /* the user's, from the first pass's configuration */
    sc_real_t sigma0_user[SC_N_STATES];
    int n_done;                     /* passes done */
    sc_health_t health[HS_PASSES_MAX]; /* each pass's final health */
} hs_prior_t;

struct hs_units;
/* Called when a unit's stream time passes a multiple of the tick period
 * (from its first sample) and once when it ends. */
typedef void (*hs_tick_fn)(void *user, struct hs_units *t, hs_unit_t *u, int64_t utime);

typedef struct hs_units {
    hs_unit_t unit[HS_MAX_UNITS];   /* sorted by unit_id */
    int n;
    sc_grade_t grade;               /* a priori model of every unit */
    int16_t motion;                 /* SC_MOTION_* over the a priori model's; -1: keep it */
    const sc_config_t *apriori;     /* NULL: the grade's defaults; else this model
                                       (host_sim --config), stream fields replaced */
    const hs_prior_t *prior;        /* --passes: the previous passes' units (NULL: none) */
    int n_prior;
    int64_t tick_period_us;
    hs_tick_fn tick;
    void *tick_user;
    long too_many_units;            /* imu_config_t of units beyond HS_MAX_UNITS */
    long unknown_unit;              /* data or truth of a unit_id never configured (ignored) */
    long bad_config;                /* imu_config_t the library refused */
    /* refused imu_config_t per unit_id: they never take a slot */
    hs_refused_t refused[HS_REFUSED_IDS];
    int n_refused;
    long refused_other;             /* of ids beyond HS_REFUSED_IDS */
    long evicted;                   /* configured units without any sample, evicted
                                       to make room for another unit */
    long time_jumps;                /* all units: samples and readings dropped for
                                       their utime (see hs_unit_t) */
} hs_units_t;

void hs_units_init(hs_units_t *t, sc_grade_t grade, int64_t tick_period_us, hs_tick_fn tick,
                   void *user);
void hs_units_free(hs_units_t *t);

void hs_units_config(hs_units_t *t, const selfcal_imu_config_t *m);
void hs_units_imu(hs_units_t *t, const selfcal_imu_raw_t *m);
void hs_units_temperature(hs_units_t *t, const selfcal_temperature_t *m);
void hs_units_truth(hs_units_t *t, const selfcal_params_t *m);

/* control_t "end": unit_id -1 ends every unit. Each unit ends once (a final
 * tick); later data of an ended unit is ignored. */
void hs_units_end(hs_units_t *t, int32_t unit_id);
int hs_units_all_ended(const hs_units_t *t);

/* The unit's result (sc_get_result); SC_E_STATE if not configured. */
sc_status_t hs_unit_result(const hs_unit_t *u, sc_result_t *r);

/* The unit's entry in t->prior, or NULL (first pass, or a unit new in it). */
const hs_prior_t *hs_units_prior(const hs_units_t *t, int32_t unit_id);
/* --passes: the largest change of an estimate from the previous pass's
 * (p->p0), in the last pass's sigmas, and its parameter index in *which;
 * 0 with *which -1 if no parameter has a sigma. */
double hs_pass_change(const hs_prior_t *p, const sc_result_t *r, int *which);
/* Samples rejected by the library (status, duplicates, order, range). */
uint32_t hs_rejected_samples(const sc_counters_t *c);

#endif /* HS_UNITS_H */

/*
 * gen_plan.h - the generator's turntable plans and temperature profiles,
 * built with the simulator's own builders (tools/sim) from command-line
 * choices: a plan scaled to a requested duration, a profile by name.
 */
#ifndef GEN_PLAN_H
#define GEN_PLAN_H

#include <stddef.h>
#include "sc_sim.h"

typedef enum {
    GEN_PLAN_THREE_CYCLES = 0,
    GEN_PLAN_MULTI_AXIS = 1,
    GEN_PLAN_CUSTOM = 2,      /* --cycles: the simulator's free plan (sc_sim_plan_cycles) */
    GEN_PLAN_HAND = 3         /* --hand ferraris|poses: no turntable, a hand-held session */
} gen_plan_kind_t;

typedef enum { GEN_HAND_FERRARIS = 0, GEN_HAND_POSES = 1 } gen_hand_session_t;

typedef enum {
    GEN_PROFILE_SELF_HEATING = 0,
    GEN_PROFILE_CHAMBER,
    GEN_PROFILE_CONSTANT,
    GEN_PROFILE_SINGLE_EXP,
    GEN_PROFILE_RAMP
} gen_profile_t;

typedef struct {
    gen_plan_kind_t kind;
    double duration;          /* s; <= 0: the plan's natural length */
    double rate_deg_s;        /* rotation plateau rate */
    int remount_gap;          /* re-mounts: 0 slow tumble, 1 data gaps, 2 by a hand */
    /* explicit segment lengths (s; <= 0: the simulator's default) */
    double t_initial, t_pause, t_rotate, t_remount;
    int blocks;               /* multi-axis: blocks of x, y, z cycles (<= 0: default) */
    double t_reorient;        /* custom, two-axis: axis change, s (<= 0: default) */
    int table_axes;           /* custom: 1 one-axis table (re-mounts), 2 two-axis */
    int n_cycles;             /* custom */
    sc_sim_cycle_t cyc[SC_SIM_MAX_CYCLES];
    /* hand plans and hand re-mounts (sc_sim_plan_hand_*, remount_gap 2) */
    int hand_session;         /* gen_hand_session_t */
    double hand_rate_deg_s;   /* peak rotation rate of a hand move: 300 */
    double hand_acc;          /* peak translation acceleration, m/s^2: 5 */
    double spin_rate_deg_s;   /* Ferraris spins: 900 */
    int spin_turns;           /* Ferraris: 3 */
    double hand_rest;         /* s; <= 0: the session's (Ferraris 9, poses 4) */
    int n_poses;              /* poses: 36 */
    uint64_t seed;            /* the draws of the hand moves (sc_gen: --seed) */
} gen_plan_t;

void gen_plan_default(gen_plan_t *p);

/* Replaces cfg's plan. With a duration, the initial static period is kept
 * (at most 120 s, at least 15 s) and every other segment is scaled to fit;
 * -1 (and a reason in err) if the duration is too short for the plan. */
int gen_plan_build(sc_sim_config_t *cfg, const gen_plan_t *p, char *err, size_t n);

/* Profile by name ("self-heating", "chamber", "constant", "single-exp",
 * "ramp"); -1 if unknown. */
int gen_profile_parse(const char *name, gen_profile_t *out);
const char *gen_profile_name(gen_profile_t p);

/* Replaces cfg's temperature profile. */
void gen_profile_apply(sc_sim_config_t *cfg, gen_profile_t p);

#endif /* GEN_PLAN_H */

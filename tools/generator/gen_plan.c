/* gen_plan.c - plans and temperature profiles of the generator (gen_plan.h). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "gen_plan.h"

/* shortest rotation: both ramps plus one second of plateau */
#define MIN_ROTATE(o) (2.0 * (o)->accel_time + 1.0)

void gen_plan_default(gen_plan_t *p)
{
    memset(p, 0, sizeof *p);
    p->kind = GEN_PLAN_THREE_CYCLES;
    p->rate_deg_s = 10.0;
    p->table_axes = 1;
    p->hand_session = GEN_HAND_FERRARIS;
    p->hand_rate_deg_s = 300.0;
    p->hand_acc = 5.0;
    p->spin_rate_deg_s = 900.0;
    p->spin_turns = 3;
    p->n_poses = 36;
    p->seed = 1;
}

static int build_hand(sc_sim_config_t *cfg, const gen_plan_t *p, char *err, size_t n)
{
    sc_sim_hand_opts_t h;
    sc_status_t st;
    if (p->duration > 0.0) {
        snprintf(err, n, "--duration: a hand plan has its own length");
        return -1;
    }
    sc_sim_hand_opts_default(&h);
    h.rate = p->hand_rate_deg_s * SC_SIM_DEG;
    h.acc = p->hand_acc;
    h.spin_rate = p->spin_rate_deg_s * SC_SIM_DEG;
    h.spin_turns = p->spin_turns;
    h.rest = p->hand_rest;
    h.n_poses = p->n_poses;
    h.seed = p->seed;
    if (p->t_initial > 0.0) {
        h.t_initial = p->t_initial;
    }
    st = p->hand_session == GEN_HAND_POSES ? sc_sim_plan_hand_poses(cfg, &h)
                                           : sc_sim_plan_hand_ferraris(cfg, &h);
    if (st != SC_OK) {
        snprintf(err, n, "the simulator refused the hand plan (%s)", sc_status_str(st));
        return -1;
    }
    return 0;
}

static void apply_explicit(const gen_plan_t *p, sc_sim_plan_opts_t *o)
{
    if (p->t_initial > 0.0) {
        o->t_initial = p->t_initial;
    }
    if (p->t_pause > 0.0) {
        o->t_pause = p->t_pause;
        o->t_pause_multi = p->t_pause;
    }
    if (p->t_rotate > 0.0) {
        o->t_rotate = p->t_rotate;
        o->t_rotate_multi = p->t_rotate;
    }
    if (p->t_remount > 0.0) {
        o->t_remount = p->t_remount;
    }
    if (p->blocks > 0) {
        o->n_blocks = p->blocks;
    }
    if (p->t_reorient > 0.0) {
        o->t_reorient = p->t_reorient;
    }
}

/* Length of everything after the initial static period. */
static double body_length(gen_plan_kind_t kind, const sc_sim_plan_opts_t *o)
{
    if (kind == GEN_PLAN_THREE_CYCLES) {
        return 3.0 * (3.0 * o->t_pause + 2.0 * o->t_rotate) + 2.0 * o->t_remount;
    }
    return o->n_blocks * 3.0 * (2.0 * o->t_rotate_multi + 2.0 * o->t_pause_multi + o->t_reorient);
}

static void scale_body(sc_sim_plan_opts_t *o, double k)
{
    o->t_pause *= k;
    o->t_rotate *= k;
    o->t_remount *= k;
    o->t_rotate_multi *= k;
    o->t_pause_multi *= k;
    o->t_reorient *= k;
}

int gen_plan_build(sc_sim_config_t *cfg, const gen_plan_t *p, char *err, size_t n)
{
    sc_sim_plan_opts_t o;
    sc_status_t st;
    sc_sim_plan_opts_default(&o);
    o.rate = p->rate_deg_s * SC_SIM_DEG;
    o.remount_gap = p->remount_gap;
    o.hand_rate = p->hand_rate_deg_s * SC_SIM_DEG;
    o.hand_acc = p->hand_acc;
    o.hand_seed = p->seed;
    apply_explicit(p, &o);
    if (p->kind == GEN_PLAN_HAND) {
        return build_hand(cfg, p, err, n);
    }
    if (!(fabs(p->rate_deg_s) > 0.0) || fabs(p->rate_deg_s) > 300.0) {
        snprintf(err, n, "rotation rate %g deg/s outside (0, 300]", p->rate_deg_s);
        return -1;
    }
    if (p->kind == GEN_PLAN_CUSTOM) {
        if (p->duration > 0.0) {
            snprintf(err, n, "--duration: a --cycles plan has its own length");
            return -1;
        }
        st = sc_sim_plan_cycles(cfg, &o, p->table_axes, p->cyc, p->n_cycles);
        if (st != SC_OK) {
            snprintf(err, n, "--cycles: the simulator refused the plan (a rotation shorter than "
                             "%.1f s, a pause <= 0, more than %d re-mounts, or a hand "
                             "re-mount that does not fit --t-remount)",
                     MIN_ROTATE(&o), SC_SIM_MAX_REMOUNTS);
            return -1;
        }
        return 0;
    }
    if (p->duration > 0.0) {
        if (p->t_initial <= 0.0) {
            o.t_initial = fmin(120.0, fmax(15.0, 0.1 * p->duration));
        }
        if (p->kind == GEN_PLAN_MULTI_AXIS && p->blocks <= 0) {
            /* about 400 s per block of x, y, z cycles, 1 to 5 blocks */
            const int b = (int)floor((p->duration - o.t_initial) / 400.0 + 0.5);
            o.n_blocks = b < 1 ? 1 : (b > 5 ? 5 : b);
        }
        if (p->duration <= o.t_initial) {
            snprintf(err, n, "duration %g s is not longer than the initial static %g s",
                     p->duration, o.t_initial);
            return -1;
        }
        scale_body(&o, (p->duration - o.t_initial) / body_length(p->kind, &o));
    }
    if ((p->kind == GEN_PLAN_THREE_CYCLES ? o.t_rotate : o.t_rotate_multi) < MIN_ROTATE(&o)) {
        snprintf(err, n, "plan too short: rotations of %.1f s (at least %.1f s needed)",
                 p->kind == GEN_PLAN_THREE_CYCLES ? o.t_rotate : o.t_rotate_multi,
                 MIN_ROTATE(&o));
        return -1;
    }
    st = p->kind == GEN_PLAN_THREE_CYCLES ? sc_sim_plan_three_cycles(cfg, &o)
                                          : sc_sim_plan_multi_axis(cfg, &o);
    if (st != SC_OK) {
        snprintf(err, n, "the simulator refused the plan (%s%s)", sc_status_str(st),
                 p->remount_gap == 2 ? "; a hand re-mount needs --t-remount of about 10 s or more"
                                     : "");
        return -1;
    }
    return 0;
}

static const char *const k_profiles[] = {"self-heating", "chamber", "constant", "single-exp",
                                         "ramp"};

int gen_profile_parse(const char *name, gen_profile_t *out)
{
    int i;
    for (i = 0; i < (int)(sizeof k_profiles / sizeof k_profiles[0]); i++) {
        if (strcmp(name, k_profiles[i]) == 0) {
            *out = (gen_profile_t)i;
            return 0;
        }
    }
    return -1;
}

const char *gen_profile_name(gen_profile_t p)
{
    return (unsigned)p < sizeof k_profiles / sizeof k_profiles[0] ? k_profiles[p] : "?";
}

void gen_profile_apply(sc_sim_config_t *cfg, gen_profile_t p)
{
    switch (p) {
    case GEN_PROFILE_CHAMBER:
        sc_sim_temp_chamber(&cfg->temp);
        break;
    case GEN_PROFILE_CONSTANT:
        sc_sim_temp_constant(&cfg->temp, 25.0);
        break;
    case GEN_PROFILE_SINGLE_EXP:
        sc_sim_temp_single_exp(&cfg->temp);
        break;
    case GEN_PROFILE_RAMP:
        sc_sim_temp_ramp(&cfg->temp, 0.01);
        break;
    case GEN_PROFILE_SELF_HEATING:
    default:
        sc_sim_temp_self_heating(&cfg->temp);
        break;
    }
}

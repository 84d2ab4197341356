/* gen_opts.c - command line of the generator (gen_opts.h). */
#include <stdlib.h>
#include <string.h>
#include "sch_opts.h"
#include "gen_opts.h"
#include "gen_truth.h"

/* Default pace of live output: the default 37-minute plan in about 37 s. */
#define GEN_DEFAULT_SPEED 60.0
/* The ranges of the options (docs/HOST.md) */
#define GEN_SPEED_MAX 1e6
#define GEN_DURATION_MAX_S 1e6          /* 11.6 days */
#define GEN_UTIME0_MAX 4102444800000000.0 /* 2100-01-01 */

void gen_opts_default(gen_opts_t *o)
{
    memset(o, 0, sizeof *o);
    o->speed = GEN_DEFAULT_SPEED;
    o->grade = SC_GRADE_NAV;
    o->seed = 1;
    o->units = 1;
    o->profile = GEN_PROFILE_SELF_HEATING;
    gen_plan_default(&o->plan);
    o->imu_rate_hz = 100.0;
}

static int profile_of(const char *v, void *dst, char *why, size_t n)
{
    snprintf(why, n, "unknown profile '%s'", v);
    return gen_profile_parse(v, (gen_profile_t *)dst);
}

static int plan_of(const char *v, void *dst, char *why, size_t n)
{
    static const gen_plan_kind_t kinds[] = {GEN_PLAN_THREE_CYCLES, GEN_PLAN_MULTI_AXIS,
                                            GEN_PLAN_CUSTOM, GEN_PLAN_HAND};
    static const char *const names[] = {"three-cycles", "multi-axis", "custom", "hand"};
    size_t k;
    for (k = 0; k < sizeof kinds / sizeof kinds[0]; k++) {
        if (strcmp(v, names[k]) == 0) {
            ((gen_plan_t *)dst)->kind = kinds[k];
            return 0;
        }
    }
    snprintf(why, n, "three-cycles, multi-axis, custom or hand, not '%s'", v);
    return -1;
}

static int cycles_of(const char *v, void *dst, char *why, size_t n)
{
    gen_plan_t *p = dst;
    p->n_cycles = sc_sim_parse_cycles(v, p->t_pause > 0.0 ? p->t_pause : 20.0, p->cyc,
                                      SC_SIM_MAX_CYCLES);
    if (p->n_cycles < 1) {
        snprintf(why, n, "A:R[:P[:W]],... with A = x|y|z, at most %d, not '%s'",
                 SC_SIM_MAX_CYCLES, v);
        return -1;
    }
    p->kind = GEN_PLAN_CUSTOM;
    return 0;
}

#define GEN_N_OPTS 48
#define PATH_CHARS 4096.0
#define S_MAX 1e6 /* the longest plan segment, s */

/* sc_gen's options, their ranges and where they go (in o). */
static void table(gen_opts_t *o, sch_opt_t t[GEN_N_OPTS])
{
    static const int axes[] = {1, 2};
    static const int remounts[] = {0, 1, 2};
    const sch_opt_t rows[] = {
        {SCH_OPT("--lcm", SCH_OPT_OPTSTRING, 1, PATH_CHARS, &o->url, "[URL]",
         "live LCM (default URL: $LCM_DEFAULT_URL or LCM's default)"), .seen = &o->live},
        {SCH_OPT("--log", SCH_OPT_STRING, 1, PATH_CHARS, &o->log_path, "FILE",
         "write an LCM log file (lcm-logger format), deterministic")},
        {SCH_OPT("--speed", SCH_OPT_REAL, 0, GEN_SPEED_MAX, &o->speed, "X",
         "live: X times real time (default 60; 0: as fast as possible)")},
        {SCH_OPT("--grade", SCH_OPT_CALL, 0, 0, &o->grade, "nav|mems|consumer",
         "truth drawn from this grade's a priori sigmas (default nav)"), .fn = sch_opts_grade},
        {SCH_OPT("--seed", SCH_OPT_I64, 0, 9.2e18, &o->seed, "N", "random seed (default 1)")},
        {SCH_OPT("--units", SCH_OPT_INT, 1, SC_SIM_MAX_UNITS, &o->units, "N",
         "units on the table, unit_id 1..N (default 1)")},
        {SCH_OPT("--profile", SCH_OPT_CALL, 0, 0, &o->profile, "P",
         "self-heating|chamber|constant|single-exp|ramp"), .fn = profile_of},
        {SCH_OPT("--plan", SCH_OPT_CALL, 0, 0, &o->plan, "P",
         "three-cycles (one-axis table, manual re-mounts) | multi-axis\n"
         "| custom (with --cycles) | hand (no table: --hand SESSION)"), .fn = plan_of,
         .seen = &o->have_plan},
        {SCH_OPT("--hand", SCH_OPT_CHOICE, 0, 0, &o->plan.hand_session, "SESSION",
         "hand plan: ferraris (six faces up/down, flips, then 3 spins\n"
         "per axis held vertical) | poses (random poses, imu_tk-like)"),
         .choices = "ferraris|poses", .seen = &o->have_hand},
        {SCH_OPT("--hand-rate", SCH_OPT_REAL, 10, 300, &o->plan.hand_rate_deg_s, "DEG_S",
         "peak rotation rate of a hand move (bound; default 300)")},
        {SCH_OPT("--hand-acc", SCH_OPT_REAL, 0, 20, &o->plan.hand_acc, "MS2",
         "peak translation acceleration of a hand move, m/s^2 (bound;\n"
         "default 5)")},
        {SCH_OPT("--spin-rate", SCH_OPT_REAL, 30, 900, &o->plan.spin_rate_deg_s, "DEG_S",
         "ferraris: spin rate (plateau = peak; default 900)")},
        {SCH_OPT("--spin-turns", SCH_OPT_INT, 1, 10, &o->plan.spin_turns, "N",
         "ferraris: full turns of each spin (default 3)")},
        {SCH_OPT("--hand-rest", SCH_OPT_REAL, 2, 60, &o->plan.hand_rest, "S",
         "rest per pose (default: ferraris 9; poses 4, each 3..5)")},
        {SCH_OPT("--poses", SCH_OPT_INT, 6, 60, &o->plan.n_poses, "N",
         "poses: random poses (default 36)")},
        {SCH_OPT("--tremor", SCH_OPT_REAL, 0, 0.5, &o->tremor_deg, "DEG",
         "hand tremor in the rests held in the hand (8-11 Hz; default 0)")},
        {SCH_OPT("--tremor-mm", SCH_OPT_REAL, 0, 5, &o->tremor_mm, "MM",
         "translation amplitude of the tremor (default 0)")},
        {SCH_OPT("--remount", SCH_OPT_CHOICE, 0, 0, &o->plan.remount_gap, "HOW",
         "re-mounts of the one-axis plans: tumble (slow, default) | gap\n"
         "(as --gap) | hand (picked up, turned, put down, with\n"
         "translation; --hand-rate, --hand-acc bound it)"),
         .choices = "tumble|gap|hand", .values = remounts},
        {SCH_OPT("--cycles", SCH_OPT_CALL, 0, 0, &o->plan, "A:R[:P[:W]],...",
         "custom plan: cycles in this order (A = x|y|z along the\n"
         "table axis, R each rotation s, P pauses s (default --t-pause\n"
         "or 20), W extra wait s); what covan and covan_opt print"), .fn = cycles_of},
        {SCH_OPT("--table", SCH_OPT_CHOICE, 0, 0, &o->plan.table_axes, "T",
         "custom plan: one-axis (re-mounts) | two-axis (--t-reorient S)"),
         .choices = "one-axis|two-axis", .values = axes},
        {SCH_OPT("--duration", SCH_OPT_REAL, 0, GEN_DURATION_MAX_S, &o->plan.duration, "S",
         "scale the plan to S seconds (0: its natural length)")},
        {SCH_OPT("--rate", SCH_OPT_REAL, 0.01, 1000, &o->plan.rate_deg_s, "DEG_S",
         "rotation rate (default 10 deg/s)")},
        {SCH_OPT("--t-initial", SCH_OPT_REAL, 0, S_MAX, &o->plan.t_initial, "S",
         "initial static period (default: the simulator's)")},
        {SCH_OPT("--t-pause", SCH_OPT_REAL, 0, S_MAX, &o->plan.t_pause, "S", "pauses")},
        {SCH_OPT("--t-rotate", SCH_OPT_REAL, 0, S_MAX, &o->plan.t_rotate, "S", "rotations")},
        {SCH_OPT("--t-remount", SCH_OPT_REAL, 0, S_MAX, &o->plan.t_remount, "S", "re-mounts")},
        {SCH_OPT("--t-reorient", SCH_OPT_REAL, 0, S_MAX, &o->plan.t_reorient, "S",
         "custom two-axis plan: axis changes")},
        {SCH_OPT("--blocks", SCH_OPT_INT, 1, 1000, &o->plan.blocks, "N",
         "multi-axis: blocks of x, y, z cycles")},
        {SCH_OPT("--gap", SCH_OPT_SET, 0, 0, &o->plan.remount_gap, NULL,
         "re-mounts as data gaps instead of a slow tumble")},
        {SCH_OPT("--imu-rate", SCH_OPT_REAL, 10, 10000, &o->imu_rate_hz, "HZ",
         "IMU sample rate (default 100)")},
        {SCH_OPT("--lever", SCH_OPT_SET, 0, 0, &o->lever, NULL,
         "lever arms from the rotation centre (truth: lever.x..z)")},
        {SCH_OPT("--drop", SCH_OPT_REAL, 0, 0.99, &o->drop, "P",
         "probability that an IMU sample is lost (default 0)")},
        {SCH_OPT("--tilt", SCH_OPT_REAL, -30, 30, &o->tilt_deg, "DEG",
         "table axis above horizontal (default 0.3; the method needs a\n"
         "nearly horizontal axis)"), .seen = &o->have_tilt},
        {SCH_OPT("--gyro-bi", SCH_OPT_REAL, 0, 1e4, &o->gyro_bi_degh, "DEG_H",
         "gyro bias instability (Gauss-Markov, 600 s; default 0)")},
        {SCH_OPT("--acc-bi", SCH_OPT_REAL, 0, 1e3, &o->acc_bi_mg, "MG",
         "accelerometer bias instability (Gauss-Markov, 600 s; default 0)")},
        {SCH_OPT("--ideal", SCH_OPT_SET, 0, 0, &o->ideal, NULL, "no noise and (almost) no quantisation")},
        {SCH_OPT("--utime0", SCH_OPT_I64, 0, GEN_UTIME0_MAX, &o->utime0, "US",
         "utime of the start (default 0 for logs, now when live)"), .seen = &o->have_utime0},
        {SCH_OPT("--truth", SCH_OPT_STRING, 1, PATH_CHARS, &o->truth_path, "FILE",
         "sensor errors from FILE instead of drawn by seed: host_sim's\n"
         "--out JSON (truth, else estimate; unit k takes unit_id k) or\n"
         "text 'name value' lines, SI (docs/HOST.md)")},
        {SCH_OPT("--write-truth", SCH_OPT_STRING, 1, PATH_CHARS, &o->write_truth_path, "FILE",
         "write the truth used, as text 'name value' lines")},
        {SCH_OPT("--quiet", SCH_OPT_SET, 0, 0, &o->quiet, NULL, "no summary on stderr")},
        {SCH_OPT_END},
    };
    sch_opts_copy(t, GEN_N_OPTS, rows, sizeof rows);
}

void gen_opts_usage(FILE *f)
{
    gen_opts_t o;
    sch_opt_t t[GEN_N_OPTS];
    const sch_opt_t *const tabs[] = {t, NULL};
    table(&o, t);
    fprintf(f,
        "usage: sc_gen (--lcm [URL] | --log FILE) [options]\n"
        "Simulates IMUs on a rough turntable or held in a hand (tools/sim) and publishes\n"
        "what they send "
        "(INTERFACES.md): imu_config_t at start and every second, imu_raw_t, temperature_t,\n"
        "turntable_t, the truth as params_t on SELFCAL_TRUTH, control_t \"end\" at the end.\n"
        "Numbers in [min, max] are the ranges the options accept.\n");
    sch_opts_usage(f, tabs, 21);
}


int gen_opts_parse(int argc, char **argv, gen_opts_t *o, char *err, size_t n)
{
    sch_opt_t t[GEN_N_OPTS];
    const sch_opt_t *const tabs[] = {t, NULL};
    int rc;
    table(o, t);
    rc = sch_opts_parse(tabs, argc, argv, NULL, 0, NULL, err, n);
    if (rc == SCH_OPTS_HELP) {
        gen_opts_usage(stdout);
        return 1;
    }
    if (rc != SCH_OPTS_OK) {
        return -1;
    }
    if (o->have_hand) {
        if (o->have_plan && o->plan.kind != GEN_PLAN_HAND) {
            snprintf(err, n, "--hand: a session of --plan hand, not of this plan");
            return -1;
        }
        o->plan.kind = GEN_PLAN_HAND; /* --hand alone selects the hand plan */
    }
    if (o->live == (o->log_path != NULL)) {
        snprintf(err, n, "give exactly one of --lcm [URL] and --log FILE");
        return -1;
    }
    return 0;
}

int gen_opts_sim_config(const gen_opts_t *o, sc_sim_config_t *cfg, char *err, size_t n)
{
    sc_sim_config_default(cfg);
    if (o->ideal) {
        sc_sim_config_ideal(cfg);
    }
    cfg->seed = o->seed;
    cfg->n_units = o->units;
    cfg->grade = o->grade;
    cfg->sample_rate = o->imu_rate_hz;
    cfg->with_lever = o->lever;
    cfg->imu_drop_prob = o->drop;
    cfg->utime0 = o->utime0;
    if (o->have_tilt) {
        cfg->axis_tilt = o->tilt_deg * SC_SIM_DEG;
    }
    cfg->gyro_bi_sigma = o->gyro_bi_degh * SC_SIM_DEGH;
    cfg->acc_bi_sigma = o->acc_bi_mg * 1e-3 * SC_SIM_G0;
    cfg->tremor_rot = o->tremor_deg * SC_SIM_DEG;
    cfg->tremor_pos = o->tremor_mm * 1e-3;
    gen_profile_apply(cfg, o->profile);
    if (o->truth_path != NULL) {
        gen_truth_file_t *t = malloc(sizeof *t);
        int rc;
        if (t == NULL) {
            snprintf(err, n, "out of memory");
            return -1;
        }
        rc = gen_truth_read(o->truth_path, t, err, n) != 0 ||
                     gen_truth_apply(t, o->truth_path, cfg, err, n) != 0
                 ? -1
                 : 0;
        free(t);
        if (rc != 0) {
            return -1;
        }
    }
    {
        gen_plan_t p = o->plan;
        p.seed = o->seed;
        return gen_plan_build(cfg, &p, err, n);
    }
}

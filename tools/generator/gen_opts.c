/* gen_opts.c - command line of the generator (gen_opts.h). */
#include <errno.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "sch_text.h"
#include "gen_opts.h"
#include "gen_truth.h"

/* Default pace of live output: the default 37-minute plan in about 37 s. */
#define GEN_DEFAULT_SPEED 60.0
/* The ranges of the options (docs/HOST.md) */
#define GEN_SPEED_MAX 1e6
#define GEN_DURATION_MAX_S 1e6          /* 11.6 days */
#define GEN_SEGMENT_MAX_S 1e5
#define GEN_UTIME0_MAX 4102444800000000.0 /* 2100-01-01 */
#define GEN_NAME_MAX 4095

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

void gen_opts_usage(FILE *f)
{
    fprintf(f,
        "usage: sc_gen (--lcm [URL] | --log FILE) [options]\n"
        "Simulates IMUs on a rough turntable (tools/sim) and publishes what they send\n"
        "(INTERFACES.md): imu_config_t at start and every second, imu_raw_t, temperature_t,\n"
        "turntable_t, the truth as params_t on SELFCAL_TRUTH, control_t \"end\" at the end.\n"
        "  --lcm [URL]        live LCM (default URL: $LCM_DEFAULT_URL or LCM's default)\n"
        "  --log FILE         write an LCM log file (lcm-logger format), deterministic\n"
        "  --speed X          live: X times real time (default %g; 0: as fast as possible)\n"
        "  --grade nav|mems   truth drawn from this grade's a priori sigmas (default nav)\n"
        "  --seed N           random seed (default 1)\n"
        "  --units N          units on the table, unit_id 1..N (default 1, at most %d)\n"
        "  --profile P        self-heating|chamber|constant|single-exp|ramp\n"
        "  --plan P           three-cycles (one-axis table, manual re-mounts) | multi-axis\n"
        "                     | custom (with --cycles)\n"
        "  --cycles A:R[:P[:W]],...  custom plan: cycles in this order (A = x|y|z along the\n"
        "                     table axis, R each rotation s, P pauses s (default --t-pause\n"
        "                     or 20), W extra wait s); what covan and covan_opt print\n"
        "  --table T          custom plan: one-axis (re-mounts) | two-axis (--t-reorient S)\n"
        "  --duration S       scale the plan to S seconds\n"
        "  --rate DEG_S       rotation rate (default 10 deg/s)\n"
        "  --t-initial S, --t-pause S, --t-rotate S, --t-remount S, --blocks N\n"
        "                     plan segment lengths (default: the simulator's)\n"
        "  --gap              re-mounts as data gaps instead of a slow tumble\n"
        "  --imu-rate HZ      IMU sample rate (default 100)\n"
        "  --lever            lever arms from the rotation centre (truth: lever.x..z)\n"
        "  --drop P           probability that an IMU sample is lost (default 0)\n"
        "  --tilt DEG         table axis above horizontal (default 0.3)\n"
        "  --gyro-bi DEG_H, --acc-bi MG   bias instability (Gauss-Markov, 600 s; default 0)\n"
        "  --ideal            no noise and (almost) no quantisation\n"
        "  --utime0 US        utime of the start (default 0 for logs, now when live)\n"
        "  --truth FILE       sensor errors from FILE instead of drawn by seed: host_sim's\n"
        "                     --out JSON (truth, else estimate; unit k takes unit_id k) or\n"
        "                     text 'name value' lines, SI (docs/HOST.md)\n"
        "  --write-truth FILE write the truth used, as text 'name value' lines\n"
        "  --quiet            no summary on stderr\n",
        GEN_DEFAULT_SPEED, SC_SIM_MAX_UNITS);
}

static int integer(const char *s, long long *out)
{
    char *end;
    errno = 0;
    *out = strtoll(s, &end, 10);
    return errno == 0 && end != s && *end == 0 ? 0 : -1;
}

/* Every option has a range (issue 13): a value outside it is refused, so
 * that no product of them (samples = duration x rate, a period in us) can
 * overflow or make a run without end. */
static int check_ranges(const gen_opts_t *o, char *err, size_t n)
{
    const struct {
        const char *opt;
        double v, lo, hi;
        const char *unit;
    } k[] = {
        {"--speed", o->speed, 0.0, GEN_SPEED_MAX, "x real time"},
        {"--duration", o->plan.duration, 0.0, GEN_DURATION_MAX_S, "s (0: the plan's own)"},
        {"--rate", o->plan.rate_deg_s, -300.0, 300.0, "deg/s"},
        {"--t-initial", o->plan.t_initial, 0.0, GEN_SEGMENT_MAX_S, "s"},
        {"--t-pause", o->plan.t_pause, 0.0, GEN_SEGMENT_MAX_S, "s"},
        {"--t-rotate", o->plan.t_rotate, 0.0, GEN_SEGMENT_MAX_S, "s"},
        {"--t-remount", o->plan.t_remount, 0.0, GEN_SEGMENT_MAX_S, "s"},
        {"--t-reorient", o->plan.t_reorient, 0.0, GEN_SEGMENT_MAX_S, "s"},
        {"--blocks", (double)o->plan.blocks, 0.0, 100.0, "(0: the plan's own)"},
        {"--gyro-bi", o->gyro_bi_degh, 0.0, 1000.0, "deg/h"},
        {"--acc-bi", o->acc_bi_mg, 0.0, 1000.0, "mg"},
        {"--utime0", (double)o->utime0, 0.0, GEN_UTIME0_MAX, "us"},
    };
    size_t i;
    const char *names[] = {o->log_path, o->url, o->truth_path, o->write_truth_path};
    for (i = 0; i < sizeof k / sizeof k[0]; i++) {
        if (!(k[i].v >= k[i].lo && k[i].v <= k[i].hi)) {
            snprintf(err, n, "%s: %g to %g %s, not %g", k[i].opt, k[i].lo, k[i].hi, k[i].unit,
                     k[i].v);
            return -1;
        }
    }
    for (i = 0; i < sizeof names / sizeof names[0]; i++) {
        if (names[i] != NULL && (names[i][0] == 0 || strlen(names[i]) > GEN_NAME_MAX)) {
            snprintf(err, n, "a file name or URL of 1 to %d bytes", GEN_NAME_MAX);
            return -1;
        }
    }
    return 0;
}

int gen_opts_parse(int argc, char **argv, gen_opts_t *o, char *err, size_t n)
{
    int i;
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        double d = 0.0;
        long long ll = 0;
        int used = 1; /* consumes v */
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            gen_opts_usage(stdout);
            return 1;
        } else if (strcmp(a, "--lcm") == 0) {
            o->live = 1;
            o->url = v != NULL && strncmp(v, "--", 2) != 0 ? v : NULL;
            used = o->url != NULL;
        } else if (strcmp(a, "--gap") == 0) {
            o->plan.remount_gap = 1;
            used = 0;
        } else if (strcmp(a, "--lever") == 0) {
            o->lever = 1;
            used = 0;
        } else if (strcmp(a, "--ideal") == 0) {
            o->ideal = 1;
            used = 0;
        } else if (strcmp(a, "--quiet") == 0) {
            o->quiet = 1;
            used = 0;
        } else if (v == NULL) {
            snprintf(err, n, "unknown option or missing value: %s", a);
            return -1;
        } else if (strcmp(a, "--log") == 0) {
            o->log_path = v;
        } else if (strcmp(a, "--truth") == 0) {
            o->truth_path = v;
        } else if (strcmp(a, "--write-truth") == 0) {
            o->write_truth_path = v;
        } else if (strcmp(a, "--grade") == 0) {
            if (sch_text_grade(v, &o->grade) != 0) {
                snprintf(err, n, "--grade: nav or mems, not '%s'", v);
                return -1;
            }
        } else if (strcmp(a, "--profile") == 0) {
            if (gen_profile_parse(v, &o->profile) != 0) {
                snprintf(err, n, "--profile: unknown profile '%s'", v);
                return -1;
            }
        } else if (strcmp(a, "--plan") == 0) {
            if (strcmp(v, "three-cycles") == 0) {
                o->plan.kind = GEN_PLAN_THREE_CYCLES;
            } else if (strcmp(v, "multi-axis") == 0) {
                o->plan.kind = GEN_PLAN_MULTI_AXIS;
            } else if (strcmp(v, "custom") == 0) {
                o->plan.kind = GEN_PLAN_CUSTOM;
            } else {
                snprintf(err, n, "--plan: three-cycles, multi-axis or custom, not '%s'", v);
                return -1;
            }
        } else if (strcmp(a, "--table") == 0) {
            if (strcmp(v, "one-axis") == 0) {
                o->plan.table_axes = 1;
            } else if (strcmp(v, "two-axis") == 0) {
                o->plan.table_axes = 2;
            } else {
                snprintf(err, n, "--table: one-axis or two-axis, not '%s'", v);
                return -1;
            }
        } else if (strcmp(a, "--cycles") == 0) {
            o->plan.n_cycles = sc_sim_parse_cycles(v, o->plan.t_pause > 0.0 ? o->plan.t_pause : 20.0,
                                                   o->plan.cyc, SC_SIM_MAX_CYCLES);
            if (o->plan.n_cycles < 1) {
                snprintf(err, n, "--cycles: A:R[:P[:W]],... with A = x|y|z, at most %d, not '%s'",
                         SC_SIM_MAX_CYCLES, v);
                return -1;
            }
            o->plan.kind = GEN_PLAN_CUSTOM;
        } else if (strcmp(a, "--seed") == 0 || strcmp(a, "--units") == 0 ||
                   strcmp(a, "--blocks") == 0 || strcmp(a, "--utime0") == 0) {
            if (integer(v, &ll) != 0 || ll < (strcmp(a, "--units") == 0 ? 1 : 0) ||
                ll > (strcmp(a, "--seed") == 0     ? (long long)INT64_MAX
                      : strcmp(a, "--utime0") == 0 ? (long long)GEN_UTIME0_MAX
                      : strcmp(a, "--units") == 0  ? (long long)SC_SIM_MAX_UNITS
                                                   : 100LL)) {
                snprintf(err, n, "%s: not an integer in its range: '%s'", a, v);
                return -1;
            }
            if (strcmp(a, "--seed") == 0) {
                o->seed = (uint64_t)ll;
            } else if (strcmp(a, "--units") == 0) {
                o->units = (int)ll;
            } else if (strcmp(a, "--blocks") == 0) {
                o->plan.blocks = (int)ll;
            } else {
                o->utime0 = (int64_t)ll;
                o->have_utime0 = 1;
            }
        } else if (sch_text_number(v, &d) != 0) {
            snprintf(err, n, "unknown option, or %s: not a number: '%s'", a, v);
            return -1;
        } else if (strcmp(a, "--speed") == 0) {
            o->speed = d;
        } else if (strcmp(a, "--duration") == 0) {
            o->plan.duration = d;
        } else if (strcmp(a, "--rate") == 0) {
            o->plan.rate_deg_s = d;
        } else if (strcmp(a, "--t-initial") == 0) {
            o->plan.t_initial = d;
        } else if (strcmp(a, "--t-pause") == 0) {
            o->plan.t_pause = d;
        } else if (strcmp(a, "--t-rotate") == 0) {
            o->plan.t_rotate = d;
        } else if (strcmp(a, "--t-remount") == 0) {
            o->plan.t_remount = d;
        } else if (strcmp(a, "--t-reorient") == 0) {
            o->plan.t_reorient = d;
        } else if (strcmp(a, "--imu-rate") == 0) {
            o->imu_rate_hz = d;
        } else if (strcmp(a, "--drop") == 0) {
            o->drop = d;
        } else if (strcmp(a, "--tilt") == 0) {
            o->tilt_deg = d;
            o->have_tilt = 1;
        } else if (strcmp(a, "--gyro-bi") == 0) {
            o->gyro_bi_degh = d;
        } else if (strcmp(a, "--acc-bi") == 0) {
            o->acc_bi_mg = d;
        } else {
            snprintf(err, n, "unknown option: %s", a);
            return -1;
        }
        i += used;
    }
    if (o->live == (o->log_path != NULL)) {
        snprintf(err, n, "give exactly one of --lcm [URL] and --log FILE");
        return -1;
    }
    if (check_ranges(o, err, n) != 0) {
        return -1;
    }
    if (o->units < 1 || o->units > SC_SIM_MAX_UNITS) {
        snprintf(err, n, "--units: 1 to %d", SC_SIM_MAX_UNITS);
        return -1;
    }
    if (!(o->speed >= 0.0)) {
        snprintf(err, n, "--speed: a real-time multiple >= 0");
        return -1;
    }
    if (!(o->imu_rate_hz >= 10.0 && o->imu_rate_hz <= 10000.0)) {
        snprintf(err, n, "--imu-rate: 10 to 10000 Hz");
        return -1;
    }
    if (!(o->drop >= 0.0 && o->drop < 1.0)) {
        snprintf(err, n, "--drop: a probability in [0, 1)");
        return -1;
    }
    if (o->have_tilt && !(o->tilt_deg >= -30.0 && o->tilt_deg <= 30.0)) {
        snprintf(err, n, "--tilt: -30 to 30 deg (the method needs a nearly horizontal axis)");
        return -1;
    }
    if (!(o->gyro_bi_degh >= 0.0) || !(o->acc_bi_mg >= 0.0)) {
        snprintf(err, n, "--gyro-bi, --acc-bi: sigmas >= 0");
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
    return gen_plan_build(cfg, &o->plan, err, n);
}

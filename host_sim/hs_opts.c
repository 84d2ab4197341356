/* hs_opts.c - host_sim's command line (hs_opts.h). */
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include "sch_text.h"
#include "hs_opts.h"
#include "hs_units.h"

void hs_opts_default(hs_opts_t *o)
{
    memset(o, 0, sizeof *o);
    o->grade = SC_GRADE_NAV;
    o->motion = -1;
    o->tick_s = 1.0;
    o->progress = -1;
    o->checkpoint_every_s = 60.0;
    o->checkpoint_sync = 1;
    o->passes = 1;
}

void hs_opts_usage(FILE *f)
{
    fputs("usage: host_sim (--lcm [URL] | --log FILE) [options]\n"
          "Calibrates every unit heard (one selfcal calibration per unit_id), from live LCM\n"
          "until control_t \"end\", or from an LCM log file as fast as possible.\n"
          "  --lcm [URL]        live LCM (default URL: $LCM_DEFAULT_URL or LCM's default)\n"
          "  --log FILE         an LCM log file (lcm-logger format); deterministic\n"
          "  --grade nav|mems|consumer  a priori model (default nav); the sensor LSBs,\n"
          "                     rate, latitude and gravity always come from imu_config_t\n"
          "  --motion table|hand  how the unit moves (default table, or the --config file's):\n"
          "                     hand = moved (and translated) by a hand: measured only at rest\n"
          "                     and in a turntable's steady turns\n"
          "  --out FILE.json    the result (INTERFACES.md)\n"
          "  --trace FILE.csv   estimate and sigma of every parameter, every tick\n"
          "  --publish [URL]    with --log: publish SELFCAL_ESTIMATE on LCM too\n"
          "  --tick S           estimate/trace period in stream time (default 1 s)\n"
          "  --timeout S        live: give up after S s without any message (default: wait)\n"
          "  --ready-file PATH  create PATH once listening (for scripts)\n"
          "  --progress, --no-progress   progress line on stderr (default: if a terminal)\n"
          "  --quiet            no report on stdout\n"
          "  --config FILE      a priori model from FILE: grade, sigma0 per parameter or\n"
          "                     group, noise densities, t_ref, estimated groups (docs/HOST.md)\n"
          "  --checkpoint DIR   save the run (all units) to DIR/host_sim.ckpt, a two-slot\n"
          "                     record store, every --checkpoint-every S s of stream time\n"
          "                     (default 60); --checkpoint-no-sync: no fdatasync per write\n"
          "  --accept-damage    exit 0 for a damaged log too (default: exit 3; the result\n"
          "                     and the report say where the damage was)\n"
          "  --resume           with --checkpoint: start from its newest valid record (a\n"
          "                     log is skipped up to it); none or damaged: from scratch\n"
          "  --passes N         with --log: read it N times [1, 5] (default 1); each pass\n"
          "                     starts from the last one's estimate, the a priori values\n"
          "                     stay the user's (for large initial errors; docs/HOST.md)\n",
          f);
}

/* The optional URL after --lcm / --publish. */
static const char *optional_value(int argc, char **argv, int *i)
{
    if (*i + 1 < argc && strncmp(argv[*i + 1], "--", 2) != 0) {
        return argv[++*i];
    }
    return NULL;
}

/* A number option in [lo, hi]; 0, or -1 with the message. */
static int ranged(const char *opt, const char *v, double lo, double hi, double *out, char *err,
                  size_t n)
{
    double d;
    if (sch_text_number(v, &d) != 0 || !(d >= lo && d <= hi)) {
        snprintf(err, n, "%s: seconds from %g to %g, not '%s'", opt, lo, hi, v);
        return -1;
    }
    *out = d;
    return 0;
}

/* A name (path or URL) of 1 .. max bytes; 0, or -1 with the message. */
static int name_ok(const char *opt, const char *v, size_t max, char *err, size_t n)
{
    const size_t len = v != NULL ? strlen(v) : 0;
    if (v != NULL && (len == 0 || len > max)) {
        snprintf(err, n, "%s: a name of 1 to %zu bytes (%zu given)", opt, max, len);
        return -1;
    }
    return 0;
}

int hs_opts_parse(int argc, char **argv, hs_opts_t *o, char *err, size_t n)
{
    int i;
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            hs_opts_usage(stdout);
            return 1;
        } else if (strcmp(a, "--lcm") == 0) {
            o->live = 1;
            o->url = optional_value(argc, argv, &i);
        } else if (strcmp(a, "--publish") == 0) {
            o->publish = 1;
            o->publish_url = optional_value(argc, argv, &i);
        } else if (strcmp(a, "--progress") == 0) {
            o->progress = 1;
        } else if (strcmp(a, "--no-progress") == 0) {
            o->progress = 0;
        } else if (strcmp(a, "--quiet") == 0) {
            o->quiet = 1;
        } else if (strcmp(a, "--resume") == 0) {
            o->resume = 1;
        } else if (strcmp(a, "--checkpoint-no-sync") == 0) {
            o->checkpoint_sync = 0;
        } else if (strcmp(a, "--accept-damage") == 0) {
            o->accept_damage = 1;
        } else if (v == NULL) {
            snprintf(err, n, "unknown option or missing value: %s", a);
            return -1;
        } else {
            i++;
            if (name_ok(a, v, strcmp(a, "--grade") == 0 || strcmp(a, "--motion") == 0 ? 16 : HS_PATH_MAX,
                        err, n) != 0) {
                return -1;
            }
            if (strcmp(a, "--log") == 0) {
                o->log_path = v;
            } else if (strcmp(a, "--out") == 0) {
                o->out_json = v;
            } else if (strcmp(a, "--trace") == 0) {
                o->trace_csv = v;
            } else if (strcmp(a, "--ready-file") == 0) {
                o->ready_file = v;
            } else if (strcmp(a, "--config") == 0) {
                o->config_path = v;
            } else if (strcmp(a, "--checkpoint") == 0) {
                o->checkpoint_dir = v;
            } else if (strcmp(a, "--checkpoint-every") == 0) {
                if (ranged(a, v, HS_CKPT_EVERY_MIN_S, HS_CKPT_EVERY_MAX_S, &o->checkpoint_every_s,
                           err, n) != 0) {
                    return -1;
                }
            } else if (strcmp(a, "--grade") == 0) {
                o->grade_given = 1;
                if (sch_text_grade(v, &o->grade) != 0) {
                    snprintf(err, n, "--grade: nav, mems or consumer, not '%s'", v);
                    return -1;
                }
            } else if (strcmp(a, "--motion") == 0) {
                if (sch_text_motion(v, &o->motion) != 0) {
                    snprintf(err, n, "--motion: table or hand, not '%s'", v);
                    return -1;
                }
            } else if (strcmp(a, "--tick") == 0) {
                if (ranged(a, v, HS_TICK_MIN_S, HS_TICK_MAX_S, &o->tick_s, err, n) != 0) {
                    return -1;
                }
            } else if (strcmp(a, "--passes") == 0) {
                double d;
                if (sch_text_number(v, &d) != 0 || !(d >= 1.0 && d <= (double)HS_PASSES_MAX) ||
                    d != (double)(int)d) {
                    snprintf(err, n, "--passes: a whole number from 1 to %d, not '%s'",
                             HS_PASSES_MAX, v);
                    return -1;
                }
                o->passes = (int)d;
            } else if (strcmp(a, "--timeout") == 0) {
                if (ranged(a, v, 0.0, HS_TIMEOUT_MAX_S, &o->timeout_s, err, n) != 0) {
                    return -1;
                }
            } else {
                snprintf(err, n, "unknown option: %s", a);
                return -1;
            }
        }
    }
    if (name_ok("--lcm", o->url, HS_URL_MAX, err, n) != 0 ||
        name_ok("--publish", o->publish_url, HS_URL_MAX, err, n) != 0) {
        return -1;
    }
    if (o->live == (o->log_path != NULL)) {
        snprintf(err, n, "give exactly one of --lcm [URL] and --log FILE");
        return -1;
    }
    if (o->config_path != NULL) {
        if (hs_config_load(o->config_path, o->grade, o->grade_given, &o->config, err, n) != 0) {
            return -1;
        }
        o->grade = o->config.cfg.grade;
    }
    if (o->resume && o->checkpoint_dir == NULL) {
        snprintf(err, n, "--resume needs --checkpoint DIR");
        return -1;
    }
    if (o->passes > 1 && (o->live || o->checkpoint_dir != NULL || o->publish ||
                          o->trace_csv != NULL)) {
        snprintf(err, n, "--passes N > 1 is for --log alone (not with --lcm, --checkpoint, "
                         "--publish or --trace)");
        return -1;
    }
    if (o->publish && o->live) {
        snprintf(err, n, "--publish is for --log (live runs publish on their own LCM)");
        return -1;
    }
    return 0;
}

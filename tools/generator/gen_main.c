/*
 * gen_main.c - sc_gen, the generator: a truth simulator (tools/sim) that
 * publishes exactly what IMUs on a rough turntable would send, live over
 * LCM or into an LCM log file. `sc_gen --help` lists the options.
 */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "sch_text.h"
#include "gen_opts.h"
#include "gen_stream.h"
#include "gen_truth.h"

static volatile sig_atomic_t g_stop;

static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

static int64_t wall_utime(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

static void summary(const gen_stream_stats_t *st, const gen_emit_t *emit, int units, double wall)
{
    fprintf(stderr,
            "sc_gen: %d unit(s), %.1f s simulated in %.2f s (%.0fx real time): %ld IMU "
            "samples (%ld missing from seq), %ld temperature, %ld config, %ld truth, "
            "%ld turntable, %ld control; %ld publications failed\n",
            units, st->sim_s, wall, wall > 0.0 ? st->sim_s / wall : 0.0, st->imu, st->seq_gaps,
            st->temperature, emit->sent[SCH_T_IMU_CONFIG], emit->sent[SCH_T_PARAMS],
            emit->sent[SCH_T_TURNTABLE], emit->sent[SCH_T_CONTROL], emit->failed);
}

/* The whole run; returns the exit status. */
static int generate(int argc, char **argv, sc_sim_config_t *cfg, sc_sim_t *sim, gen_emit_t *emit)
{
    gen_opts_t o;
    gen_stream_t g;
    gen_stream_stats_t st;
    gen_pace_t pace;
    char err[512], label[128];
    double wall0;
    sc_status_t s;
    int rc;
    gen_opts_default(&o);
    rc = gen_opts_parse(argc, argv, &o, err, sizeof err);
    if (rc != 0) {
        if (rc < 0) {
            fprintf(stderr, "sc_gen: %s (--help lists the options)\n", err);
        }
        return rc < 0 ? 2 : 0;
    }
    if (o.live && !o.have_utime0) {
        o.utime0 = wall_utime();
    }
    if (gen_opts_sim_config(&o, cfg, err, sizeof err) != 0) {
        fprintf(stderr, "sc_gen: %s\n", err);
        return 2;
    }
    s = sc_sim_init(sim, cfg);
    if (s != SC_OK) {
        fprintf(stderr, "sc_gen: the simulator refused the configuration (%s)\n",
                sc_status_str(s));
        return 2;
    }
    snprintf(label, sizeof label, "sc_gen %s seed %llu %s",
             sch_text_grade_name(o.grade), (unsigned long long)o.seed,
             gen_profile_name(o.profile));
    if (o.write_truth_path != NULL) {
        char comment[1200];
        snprintf(comment, sizeof comment, "%s%s%s", label,
                 o.truth_path != NULL ? ", truth from " : "",
                 o.truth_path != NULL ? o.truth_path : "");
        if (gen_truth_write(o.write_truth_path, sim, comment, err, sizeof err) != 0) {
            fprintf(stderr, "sc_gen: %s\n", err);
            return 1;
        }
    }
    emit->t = o.live ? sch_open_live(o.url, 0, err, sizeof err)
                     : sch_open_log(o.log_path, 1, err, sizeof err);
    if (emit->t == NULL) {
        fprintf(stderr, "sc_gen: %s\n", err);
        return 1;
    }
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);
    memset(&g, 0, sizeof g);
    g.sim = sim;
    g.emit = emit;
    g.label = label;
    g.stop = &g_stop;
    if (o.live) {
        gen_pace_start(&pace, o.speed, o.utime0);
        g.pace = &pace;
        g.end_repeats = 3; /* UDP: the end must not be lost */
    }
    wall0 = gen_pace_now();
    rc = gen_stream_run(&g, &st);
    if (!o.quiet) {
        summary(&st, emit, cfg->n_units, gen_pace_now() - wall0);
    }
    if (rc != 0) {
        fprintf(stderr, "sc_gen: %s\n",
                st.sim_error ? "the simulator failed" : "writing the log failed");
    }
    sch_close(emit->t);
    emit->t = NULL;
    return rc != 0 ? 1 : 0;
}

int main(int argc, char **argv)
{
    sc_sim_config_t *cfg = malloc(sizeof *cfg);
    sc_sim_t *sim = malloc(sizeof *sim);
    gen_emit_t *emit = calloc(1, sizeof *emit);
    int rc = 1;
    if (cfg == NULL || sim == NULL || emit == NULL) {
        fprintf(stderr, "sc_gen: out of memory\n");
    } else {
        rc = generate(argc, argv, cfg, sim, emit);
    }
    free(emit);
    free(sim);
    free(cfg);
    return rc;
}

/*
 * hs_main.c - host_sim: live LCM or an LCM log -> one selfcal calibration
 * per unit -> SELFCAL_ESTIMATE, --out JSON, --trace CSV, a report on stdout.
 * Live and log runs share everything after the transport (sch_transport.h).
 */
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "hs_opts.h"
#include "hs_units.h"
#include "hs_intake.h"
#include "hs_estimate.h"
#include "hs_trace.h"
#include "hs_json.h"
#include "hs_report.h"
#include "hs_progress.h"
#include "hs_checkpoint.h"
#include "sch_channels.h"
#include "sch_transport.h"
#include "sch_time.h"
#include "sc_instance.h"

/* Messages LCM may queue for us (its default, 30, drops samples at IMU rates). */
#define HS_QUEUE_CAPACITY 100000
#define HS_POLL_MS 100
/* Kernel receive buffer asked for (udpm): about a second of a 100 Hz unit's
 * traffic at the demo's 60x pace, where LCM's default holds ~20 ms. */
#define HS_RECV_BUF_BYTES (4 * 1024 * 1024)

typedef struct {
    sch_transport_t *in;
    sch_transport_t *publisher;   /* NULL: estimates are not published */
    hs_trace_t trace;
    long published, publish_failed;
    hs_intake_t *intake;
    hs_ckpt_t *ck;                /* NULL: no --checkpoint */
} hs_run_t;

static volatile sig_atomic_t g_stop;

static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

static void on_tick(void *user, hs_units_t *t, hs_unit_t *u, int64_t utime)
{
    hs_run_t *run = user;
    sc_result_t r;
    (void)t;
    if (hs_unit_result(u, &r) != SC_OK) {
        return;
    }
    if (run->publisher != NULL) {
        if (hs_estimate_publish(run->publisher, u, &r, utime) == 0) {
            run->published++;
        } else {
            run->publish_failed++;
        }
    }
    hs_trace_row(&run->trace, u, &r, utime);
}

static int touch(const char *path)
{
    FILE *f = fopen(path, "w");
    return f != NULL && fclose(f) == 0 ? 0 : -1;
}

static double stream_seconds(const hs_units_t *t)
{
    double s = 0.0;
    int i;
    for (i = 0; i < t->n; i++) {
        const double d = sch_time_seconds(t->unit[i].last_utime, t->unit[i].first_utime);
        s = d > s ? d : s;
    }
    return s;
}

/* The transport's receiver: a resumed log's first part is dropped (the
 * checkpoint holds it), everything else goes to the intake. */
static void on_message(void *user, const char *channel, const uint8_t *data, int len)
{
    hs_run_t *run = user;
    if (run->ck != NULL && hs_ckpt_message(run->ck, channel, data, len)) {
        return;
    }
    hs_intake_message(run->intake, channel, data, len);
}

/* Reads until the end; 0, or -1 on a transport error. */
static int run_loop(hs_run_t *run, hs_intake_t *in, const hs_opts_t *o, hs_progress_t *pr)
{
    const int live = sch_mode(run->in) == SCH_LIVE;
    double idle_since = hs_wall_now();
    long n = 0;
    while (!g_stop && !hs_intake_done(in)) {
        const int rc = sch_poll(run->in, live ? HS_POLL_MS : 0);
        if (rc == -1) {
            return 0; /* end of the log */
        }
        if (rc == -2) {
            return -1;
        }
        if (rc == 1) {
            idle_since = live ? hs_wall_now() : idle_since;
            if (run->ck != NULL && run->ck->skip == 0 && !hs_intake_done(in)) {
                hs_ckpt_after_message(run->ck, in->units, in);
            }
        } else if (o->timeout_s > 0.0 && hs_wall_now() - idle_since > o->timeout_s) {
            fprintf(stderr, "host_sim: no message for %g s, ending\n", o->timeout_s);
            return 0;
        }
        if ((++n & 1023) == 0 || rc == 0) {
            hs_progress_update(pr, in->units, sch_progress(run->in));
        }
    }
    return 0;
}

static int open_inputs(hs_run_t *run, const hs_opts_t *o, hs_intake_t *in)
{
    char err[1024];
    run->in = o->live ? sch_open_live(o->url, HS_RECV_BUF_BYTES, err, sizeof err)
                      : sch_open_log(o->log_path, 0, err, sizeof err);
    if (run->in == NULL) {
        fprintf(stderr, "host_sim: %s\n", err);
        return -1;
    }
    run->intake = in;
    if (sch_subscribe(run->in, SCH_CH_CALIBRATOR_INPUT, HS_QUEUE_CAPACITY, on_message, run) !=
        0) {
        fprintf(stderr, "host_sim: cannot subscribe to the input channels\n");
        return -1;
    }
    if (o->live) {
        run->publisher = run->in;
    } else if (o->publish) {
        run->publisher = sch_open_live(o->publish_url, 0, err, sizeof err);
        if (run->publisher == NULL) {
            fprintf(stderr, "host_sim: --publish: %s\n", err);
            return -1;
        }
    }
    if (o->trace_csv != NULL && hs_trace_open(&run->trace, o->trace_csv) != 0) {
        fprintf(stderr, "host_sim: cannot create the trace file '%s'\n", o->trace_csv);
        return -1;
    }
    if (o->ready_file != NULL && touch(o->ready_file) != 0) {
        fprintf(stderr, "host_sim: cannot create the ready file '%s'\n", o->ready_file);
        return -1;
    }
    return 0;
}

/* Writes the result file and the report; 0, or -1 if a file failed. */
static int finish(hs_run_t *run, const hs_opts_t *o, hs_units_t *units, hs_intake_t *in)
{
    sch_transport_stats_t ts;
    int rc = 0;
    sch_stats(run->in, &ts);
    if (hs_trace_close(&run->trace) != 0) {
        fprintf(stderr, "host_sim: writing the trace '%s' failed\n", o->trace_csv);
        rc = -1;
    }
    if (o->out_json != NULL && hs_json_write(o->out_json, units, &in->st, &ts) != 0) {
        fprintf(stderr, "host_sim: writing the result '%s' failed\n", o->out_json);
        rc = -1;
    } else if (o->out_json != NULL && run->ck != NULL &&
               hs_ckpt_json_append(run->ck, o->out_json) != 0) {
        fprintf(stderr, "host_sim: adding the checkpoint to '%s' failed\n", o->out_json);
        rc = -1;
    }
    if (!o->quiet) {
        hs_report_print(stdout, units, &in->st, &ts);
        if (run->publisher != NULL) {
            printf("published %ld estimates on %s (%ld failed)\n", run->published,
                   SCH_CH_ESTIMATE, run->publish_failed);
        }
        if (run->ck != NULL) {
            hs_ckpt_report(run->ck, stdout);
        }
    }
    return rc;
}

/* The states whose sigmas a pass takes from the previous one: every
 * calibration state but the gyro biases. The filter bounds its second-order
 * terms (the magnitude's deferral and noise, the scale products' release)
 * with its own covariance, which should follow the linearisation point; the
 * gyro biases keep the user's sigma0 in every pass, because it also scales
 * the Earth-rate magnitude's gate, which a tighter one would close. */
static int carried_state(int k)
{
    return k >= SC_N_NAV && !(k >= SC_X_GYRO_BIAS && k < SC_X_GYRO_BIAS + 3);
}

/* --passes: after pass pass_no (not the last), each configured unit's
 * estimate becomes its next pass's a priori values, its sigmas (but the
 * gyro biases': carried_state) HS_PASS_SIGMA_K of the pass's (the user's
 * prior is put back at the next pass's end: recentre) and the pass's
 * health is recorded. A unit whose pass failed (a numeric error, never
 * aligned, nothing measured), whose estimate is not finite or would not be
 * accepted as a priori values (sc_config_check) starts again from the
 * user's values: the same run again, its result that pass's. */
static void carry(const hs_units_t *units, hs_prior_t *tab, int *n_tab, int pass_no, int passes)
{
    int i, k;
    for (i = 0; i < units->n; i++) {
        const hs_unit_t *u = &units->unit[i];
        hs_prior_t *p = NULL;
        sc_coeffs_t co;
        sc_result_t r;
        sc_real_t sig[SC_N_STATES];
        int usable = 1;
        for (k = 0; k < *n_tab; k++) {
            p = tab[k].unit_id == u->unit_id ? &tab[k] : p;
        }
        if (!u->configured || hs_unit_result(u, &r) != SC_OK ||
            sc_coeffs_from_calib(u->cal, &co) != SC_OK) {
            continue;
        }
        if (p == NULL) {
            if (*n_tab >= HS_MAX_UNITS) {
                continue;
            }
            p = &tab[(*n_tab)++];
            memset(p, 0, sizeof *p);
            p->unit_id = u->unit_id;
            memcpy(p->p0_user, sc_inspect(u->cal)->cfg.p0, sizeof p->p0_user);
            memcpy(p->sigma0_user, sc_inspect(u->cal)->cfg.sigma0, sizeof p->sigma0_user);
        }
        if (p->n_done < HS_PASSES_MAX) {
            p->health[p->n_done++] = r.health;
        }
        for (k = 0; k < SC_N_STATES; k++) {
            usable = usable && isfinite((double)co.p[k]);
        }
        usable = usable && r.health != SC_HEALTH_NUMERIC_ERROR &&
                 r.health != SC_HEALTH_NOT_STARTED && r.health != SC_HEALTH_NO_MEASUREMENT;
        usable = usable && sc_instance_sigmas(sc_inspect(u->cal), sig) == SC_OK;
        for (k = 0; k < SC_N_STATES; k++) {
            const double s = HS_PASS_SIGMA_K * (double)sig[k];
            p->p0[k] = k < SC_N_NAV ? 0 : (usable ? co.p[k] : p->p0_user[k]);
            p->sigma0[k] = usable && carried_state(k) && sc_estimated(sc_inspect(u->cal), k) &&
                                   s > 0 && s < (double)p->sigma0_user[k]
                               ? (sc_real_t)s
                               : p->sigma0_user[k];
        }
        if (usable) {
            /* an estimate the library would refuse as a priori values (a
             * diverged pass: scale errors near -100 %, values out of range,
             * sigmas below the minimum) is no starting point either */
            sc_config_t next = sc_inspect(u->cal)->cfg;
            memcpy(next.p0, p->p0, sizeof next.p0);
            memcpy(next.sigma0, p->sigma0, sizeof next.sigma0);
            if (sc_config_check(&next) != SC_OK) {
                usable = 0;
                memcpy(p->p0, p->p0_user, sizeof p->p0);
                memcpy(p->sigma0, p->sigma0_user, sizeof p->sigma0);
            }
        }
        fprintf(stderr, "host_sim: pass %d of %d: unit %d %s%s\n", pass_no, passes,
                (int)u->unit_id, sc_health_str(r.health),
                usable ? "" : " (the next pass starts from the a priori values again)");
    }
}

/* --passes: after a pass started from a previous estimate, each unit's
 * posterior as if it had started from the user's a priori values
 * (sc_recentre_prior, docs/MODEL-NOTES.md "Large initial errors"). */
static void recentre(hs_units_t *units)
{
    int i;
    for (i = 0; i < units->n; i++) {
        hs_unit_t *u = &units->unit[i];
        const hs_prior_t *p = hs_units_prior(units, u->unit_id);
        if (u->configured && p != NULL && sc_recentre_prior(u->cal, p->p0_user, p->sigma0_user) != SC_OK) {
            fprintf(stderr, "host_sim: unit %d: the a priori values could not be restored\n",
                    (int)u->unit_id);
        }
    }
}

int main(int argc, char **argv)
{
    hs_opts_t o;
    hs_run_t run;
    hs_units_t *units = malloc(sizeof *units);
    hs_prior_t *prior = calloc(HS_MAX_UNITS, sizeof *prior); /* --passes */
    int n_prior = 0, pass_no = 1;
    hs_intake_t in;
    hs_progress_t pr;
    hs_ckpt_t ck;
    char err[4200];
    double wall0;
    int rc;
    if (units == NULL || prior == NULL) {
        fprintf(stderr, "host_sim: out of memory\n");
        free(units);
        free(prior);
        return 1;
    }
    hs_opts_default(&o);
    rc = hs_opts_parse(argc, argv, &o, err, sizeof err);
    if (rc != 0) {
        if (rc < 0) {
            fprintf(stderr, "host_sim: %s (--help lists the options)\n", err);
        }
        free(units);
        free(prior);
        return rc < 0 ? 2 : 0;
    }
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);
    wall0 = hs_wall_now();
pass: /* --passes N: the log again, from here */
    memset(&run, 0, sizeof run);
    hs_units_init(units, o.grade, (int64_t)(o.tick_s * 1e6 + 0.5), on_tick, &run);
    hs_intake_init(&in, units);
    hs_progress_init(&pr, o.progress);
    memset(&ck, 0, sizeof ck);
    if (o.checkpoint_dir != NULL) {
        if (hs_ckpt_open(&ck, o.checkpoint_dir, o.checkpoint_every_s, o.checkpoint_sync, err,
                         sizeof err) != 0) {
            fprintf(stderr, "host_sim: %s\n", err);
            hs_units_free(units);
            free(units);
            free(prior);
            return 1;
        }
        ck.live = o.live;
        run.ck = &ck;
        if (o.resume) {
            (void)hs_ckpt_resume(&ck, units, &in, o.live ? NULL : o.log_path);
        }
    }
    units->apriori = o.config_path != NULL ? &o.config.cfg : NULL; /* after any resume */
    units->motion = o.motion;
    units->prior = prior;
    units->n_prior = n_prior;
    rc = open_inputs(&run, &o, &in);
    if (rc == 0) {
        rc = run_loop(&run, &in, &o, &pr);
        if (rc != 0) {
            fprintf(stderr, "host_sim: reading from LCM failed\n");
        }
        if (g_stop && run.ck != NULL && ck.skip == 0 && !hs_intake_done(&in)) {
            (void)hs_ckpt_save(&ck, units, &in); /* stopped: resumable from here */
        }
        hs_units_end(units, -1); /* final estimates of units still open */
        hs_progress_done(&pr);
        if (n_prior > 0) {
            recentre(units);
        }
        if (rc == 0 && !g_stop && pass_no < o.passes) {
            carry(units, prior, &n_prior, pass_no++, o.passes);
            sch_close(run.in);
            hs_units_free(units);
            goto pass;
        }
        if (finish(&run, &o, units, &in) != 0) {
            rc = -1;
        }
        if (!o.live) {
            sch_transport_stats_t ts;
            sch_stats(run.in, &ts);
            if ((ts.resyncs > 0 || ts.truncated) && rc == 0) {
                fprintf(stderr,
                        "host_sim: the log is damaged: %ld regions, %lld bytes skipped, the "
                        "first at byte offset %lld%s; %s\n",
                        ts.resyncs, ts.skipped_bytes,
                        ts.n_damage > 0 ? ts.damage[0].offset : -1LL,
                        ts.truncated ? ", the last event truncated" : "",
                        o.accept_damage ? "accepted (--accept-damage)"
                                        : "exit status 3 (--accept-damage to accept it)");
                rc = o.accept_damage ? 0 : 3;
            }
        }
        {
            const double wall = hs_wall_now() - wall0, sim = stream_seconds(units);
            fprintf(stderr, "host_sim: %ld messages, %.1f s of stream in %.2f s (%.0fx real time)\n",
                    in.st.messages, sim, wall, wall > 0.0 ? sim / wall : 0.0);
        }
    }
    if (run.publisher != NULL && run.publisher != run.in) {
        sch_close(run.publisher);
    }
    sch_close(run.in);
    if (run.ck != NULL) {
        hs_ckpt_close(&ck);
    }
    hs_units_free(units);
    free(units);
    free(prior);
    return rc == 0 ? 0 : (rc == 3 ? 3 : 1);
}

/* hs_report.c - the report in engineering units (hs_report.h). */
#include <math.h>
#include <string.h>
#include "sch_text.h"
#include "hs_report.h"

/* Group of a parameter name: everything before the last '.'. */
static size_t group_len(const char *name)
{
    const char *dot = strrchr(name, '.');
    return dot != NULL ? (size_t)(dot - name) : strlen(name);
}

static void parameter_table(FILE *f, const hs_unit_t *u, const sc_result_t *r)
{
    int i;
    fprintf(f, "  %-19s %-12s %12s %11s %11s", "parameter", "unit", "estimate", "sigma",
            "sigma0");
    if (u->have_truth) {
        fprintf(f, " %12s %11s %8s", "truth", "error", "err/sig");
    }
    fputc('\n', f);
    for (i = 0; i < r->n; i++) {
        const sc_state_info_t *inf = sc_state_info(SC_N_NAV + i);
        const double k = 1.0 / (double)inf->unit->si_per_unit;
        fprintf(f, "  %-19s %-12s %12.6g %11.4g %11.4g", r->name[i], inf->unit->eng_unit,
                (double)r->value[i] * k, (double)r->sigma[i] * k, (double)r->sigma0[i] * k);
        if (u->has_truth[i]) {
            const double e = (double)r->value[i] - u->truth[i];
            fprintf(f, " %12.6g %11.4g %8.2f", u->truth[i] * k, e * k, e / (double)r->sigma[i]);
        }
        fputc('\n', f);
    }
}

/* One row per parameter group (consecutive names with the same prefix). */
static void group_table(FILE *f, const hs_unit_t *u, const sc_result_t *r)
{
    int i = 0, all_n = 0, all_t = 0;
    double all_ss = 0.0, all_max = 0.0;
    fprintf(f, "  %-19s %3s %12s %13s   %s\n", "group", "n", "rms err/sig", "max |err/sig|",
            "sigma/sigma0 (min .. max)");
    while (i < r->n) {
        const size_t gl = group_len(r->name[i]);
        double ss = 0.0, mx = 0.0, rmin = INFINITY, rmax = 0.0;
        int n = 0, nt = 0, j = i;
        while (j < r->n && group_len(r->name[j]) == gl &&
               strncmp(r->name[j], r->name[i], gl) == 0) {
            const double ratio = (double)r->sigma[j] / (double)r->sigma0[j];
            rmin = fmin(rmin, ratio);
            rmax = fmax(rmax, ratio);
            if (u->has_truth[j]) {
                const double z = ((double)r->value[j] - u->truth[j]) / (double)r->sigma[j];
                ss += z * z;
                mx = fmax(mx, fabs(z));
                nt++;
            }
            n++;
            j++;
        }
        fprintf(f, "  %-19.*s %3d", (int)gl, r->name[i], n);
        if (nt > 0) {
            fprintf(f, " %12.2f %13.2f", sqrt(ss / nt), mx);
        } else {
            fprintf(f, " %12s %13s", "-", "-");
        }
        fprintf(f, "   %.3g .. %.3g\n", rmin, rmax);
        all_ss += ss;
        all_max = fmax(all_max, mx);
        all_n += n;
        all_t += nt;
        i = j;
    }
    if (all_t > 0) {
        fprintf(f, "  %-19s %3d %12.2f %13.2f\n", "all", all_n, sqrt(all_ss / all_t), all_max);
    }
}

static void unit_report(FILE *f, const hs_units_t *t, const hs_unit_t *u)
{
    sc_result_t r;
    const sc_counters_t *c = &r.counters;
    char name[HS_NAME_MAX];
    (void)sch_utf8_copy(name, sizeof name, u->name); /* as restored from a checkpoint too */
    if (hs_unit_result(u, &r) != SC_OK) {
        fprintf(f, "unit %d: not calibrated (no valid imu_config_t heard)\n", (int)u->unit_id);
        return;
    }
    fprintf(f, "unit %d \"%s\": %s, %s grade a priori, %.1f s, t_ref %.2f C\n", (int)u->unit_id,
            name, r.phase == SC_PHASE_RUNNING ? "calibrating" : "still waiting to align",
            sch_text_grade_name(t->grade), (double)r.duration_s,
            (double)r.t_ref_c);
    fprintf(f, "  samples %u (used %u), lost %u (seq gaps seen by host_sim: %ld), rejected %u, "
               "bridged %u; temperature readings %ld (lost %ld)\n",
            c->samples, c->used, c->lost, u->seq_lost, hs_rejected_samples(c), c->bridged,
            u->temp_msgs, u->temp_lost);
    fprintf(f, "  filter cycles %u (late %u), measurements used %u, rejected by the gate %u, "
               "numeric errors %u, re-alignments %u\n",
            c->cycles, c->late_cycles, c->meas_used, c->meas_rejected, c->numeric_errors,
            c->realignments);
    if (c->moving > 0u) {
        fprintf(f, "  moved by a hand (motion hand): %u of %u cycles not wholly at rest, "
                   "propagated only\n", c->moving, c->cycles);
    }
    fprintf(f, "  filter health: %s%s (covariance re-inflations %u, biased-innovation episodes "
               "%u, mean nu^2/s %.2f)\n",
            sc_health_str(r.health),
            r.health == SC_HEALTH_DIVERGED       ? ": do not use this result"
            : r.health == SC_HEALTH_INCONSISTENT ? ": estimates may be off by more than their sigmas"
            : r.health == SC_HEALTH_RECOVERING   ? ": re-inflated recently"
            : r.health == SC_HEALTH_NOT_STARTED  ? ": never aligned, nothing learned"
            : r.health == SC_HEALTH_NO_MEASUREMENT ? ": no measurement used, nothing learned"
            : r.health == SC_HEALTH_NUMERIC_ERROR ? ": a filter operation failed, do not use"
                                                 : "",
            c->reinflations, c->innov_biased, (double)r.nis);
    {
        const hs_prior_t *pr = hs_units_prior(t, u->unit_id);
        if (pr != NULL) {
            int k;
            fprintf(f, "  passes %d (--passes): each from the last one's estimate, the a priori "
                       "values the user's; health", pr->n_done + 1);
            for (k = 0; k < pr->n_done; k++) {
                fprintf(f, " %s,", sc_health_str(pr->health[k]));
            }
            fprintf(f, " %s\n", sc_health_str(r.health));
            {
                int w;
                const double z = hs_pass_change(pr, &r, &w);
                if (w >= 0) {
                    fprintf(f, "  the last pass moved %s most: %.2f sigma from the pass before%s\n",
                            r.name[w], z, z > 1.0 ? " (over 1 sigma: one pass fewer was not enough; "
                                                    "one more shows whether this is)"
                                                  : "");
                }
            }
        }
    }
    if (r.groups_unobserved != 0u) {
        fprintf(f, "  NOT ESTIMATED: the temperature groups (bias_tc, scale_tc, bias_tdot): "
                   "no temperature reading in %u of %u cycles; held at their a priori\n",
                c->no_temperature, c->cycles);
    }
    if (u->config_changes > 0) {
        fprintf(f, "  WARNING: %ld imu_config_t differed from the first one (ignored)\n",
                u->config_changes);
    }
    if (u->have_truth && fabs(u->truth_t_ref - (double)r.t_ref_c) > 1e-9) {
        fprintf(f, "  WARNING: the truth refers to t_ref %.2f C, the estimates to %.2f C\n",
                u->truth_t_ref, (double)r.t_ref_c);
    }
    parameter_table(f, u, &r);
    group_table(f, u, &r);
}

static void input_report(FILE *f, const hs_units_t *t, const hs_intake_stats_t *in,
                         const sch_transport_stats_t *ts)
{
    int k;
    fprintf(f, "input: %ld messages;", in->messages);
    for (k = 0; k < SCH_T_COUNT; k++) {
        fprintf(f, " %s %ld", sch_msg_name((sch_type_t)k), in->used[k]);
    }
    fprintf(f, "\n  refused %ld (truncated %ld, wrong fingerprint %ld, bad size %ld, "
               "bad string %ld, trailing bytes %ld); other channels %ld\n",
            hs_intake_malformed(in), in->reason[-SCH_WIRE_TRUNCATED],
            in->reason[-SCH_WIRE_FINGERPRINT], in->reason[-SCH_WIRE_BAD_SIZE],
            in->reason[-SCH_WIRE_BAD_STRING], in->reason[-SCH_WIRE_TRAILING],
            in->other_channel + ts->other_channels);
    fprintf(f, "  data of unknown units %ld, units beyond %d %ld, refused imu_config_t %ld, "
               "unknown commands %ld, turntable_t lost %ld\n",
            t->unknown_unit, HS_MAX_UNITS, t->too_many_units, t->bad_config,
            in->control_unknown, in->turntable_lost);
    if (ts->resyncs > 0 || ts->truncated) {
        int i;
        fprintf(f, "  LOG DAMAGE: %ld damaged regions (events skipped), %lld bytes skipped%s\n"
                   "    at byte offset (length):",
                ts->resyncs, ts->skipped_bytes,
                ts->truncated ? ", the last event is truncated" : "");
        for (i = 0; i < ts->n_damage; i++) {
            fprintf(f, " %lld (%lld)", ts->damage[i].offset, ts->damage[i].bytes);
        }
        fprintf(f, "%s\n", ts->resyncs > ts->n_damage ? " ..." : "");
    }
    if (t->n_refused > 0) {
        int i;
        fprintf(f, "  refused imu_config_t by unit_id:");
        for (i = 0; i < t->n_refused; i++) {
            fprintf(f, " %d (%ld)", (int)t->refused[i].unit_id, t->refused[i].count);
        }
        fprintf(f, "%s\n", t->refused_other > 0 ? " and others" : "");
    }
    if (t->evicted > 0 || t->time_jumps > 0) {
        fprintf(f, "  units evicted (configured, no data) %ld; samples dropped for an absurd "
                   "utime %ld\n",
                t->evicted, t->time_jumps);
    }
    fprintf(f, "  %s\n", in->end_all ? "ended by control_t \"end\""
                                     : "ended without control_t \"end\" (end of log, signal, timeout)");
}

void hs_report_print(FILE *f, const hs_units_t *units, const hs_intake_stats_t *in,
                     const sch_transport_stats_t *ts)
{
    int i;
    fprintf(f, "host_sim (library real type %s): %d unit(s)\n", SC_REAL_NAME, units->n);
    for (i = 0; i < units->n; i++) {
        unit_report(f, units, &units->unit[i]);
    }
    input_report(f, units, in, ts);
}

/* hs_json.c - the result JSON (hs_json.h). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "sch_text.h"
#include "hs_json.h"

/* sc_real_t round-trips with 9 (float) or 17 (double) significant digits */
#define REAL_DIGITS (sizeof(sc_real_t) == sizeof(float) ? 9 : 17)

static void num(FILE *f, double v, int digits)
{
    if (isfinite(v)) {
        fprintf(f, "%.*g", digits, v);
    } else {
        fputs("null", f); /* JSON has no NaN or infinity */
    }
}

void hs_json_str(FILE *f, const char *s)
{
    /* RFC 8259 with valid UTF-8 only: a byte that does not start a
     * well-formed character is written as U+FFFD */
    const unsigned char *p = (const unsigned char *)s;
    size_t n = strlen(s);
    fputc('"', f);
    while (n > 0) {
        const unsigned char c = *p;
        const int len = sch_utf8_char(p, n);
        if (c == '"' || c == '\\') {
            fprintf(f, "\\%c", c);
        } else if (c < 0x20 || c == 0x7F) {
            fprintf(f, "\\u%04x", c);
        } else if (len == 0) {
            fputs("\\ufffd", f);
        } else {
            fwrite(p, 1, (size_t)len, f);
        }
        p += len > 0 ? len : 1;
        n -= len > 0 ? (size_t)len : 1;
    }
    fputc('"', f);
}

static void parameters(FILE *f, const hs_unit_t *u, const sc_result_t *r)
{
    int i;
    fputs("     \"parameters\": [\n", f);
    for (i = 0; i < r->n; i++) {
        fputs("      {\"name\": ", f);
        hs_json_str(f, r->name[i]);
        fputs(", \"unit\": ", f);
        hs_json_str(f, r->unit[i]);
        fputs(", \"estimate\": ", f);
        num(f, (double)r->value[i], REAL_DIGITS);
        fputs(", \"sigma\": ", f);
        num(f, (double)r->sigma[i], REAL_DIGITS);
        fputs(", \"sigma0\": ", f);
        num(f, (double)r->sigma0[i], REAL_DIGITS);
        if (u->have_truth && u->has_truth[i]) {
            fputs(", \"truth\": ", f);
            num(f, u->truth[i], 17);
        }
        fprintf(f, "}%s\n", i + 1 < r->n ? "," : "");
    }
    fputs("     ],\n", f);
}

/* The parameter groups a unit's result does not estimate, and why. */
static void not_estimated(FILE *f, const sc_result_t *r)
{
    static const struct {
        uint32_t bit;
        const char *name;
    } k_groups[] = {
        {SC_GROUP_ACC_BIAS, "acc.bias"}, {SC_GROUP_ACC_GAMMA, "acc.gamma"},
        {SC_GROUP_GYRO_BIAS, "gyro.bias"}, {SC_GROUP_GYRO_THETA, "gyro.theta"},
        {SC_GROUP_ACC_BIAS_TC, "acc.bias_tc"}, {SC_GROUP_ACC_SCALE_TC, "acc.scale_tc"},
        {SC_GROUP_GYRO_BIAS_TC, "gyro.bias_tc"}, {SC_GROUP_GYRO_SCALE_TC, "gyro.scale_tc"},
        {SC_GROUP_GYRO_BIAS_TDOT, "gyro.bias_tdot"},
#if SC_WITH_LEVER
        {SC_GROUP_LEVER, "lever"},
#endif
#if SC_WITH_GSENS
        {SC_GROUP_GYRO_GSENS, "gyro.gsens"},
#endif
    };
    size_t i;
    int first = 1;
    fputs("     \"not_estimated\": [", f);
    for (i = 0; i < sizeof k_groups / sizeof k_groups[0]; i++) {
        const char *why = (r->groups_fixed & k_groups[i].bit) != 0u ? "fixed by the configuration"
                          : (r->groups_unobserved & k_groups[i].bit) != 0u ? "no temperature reading"
                                                                            : NULL;
        if (why != NULL) {
            fprintf(f, "%s{\"group\": \"%s\", \"reason\": \"%s\"}", first ? "" : ", ",
                    k_groups[i].name, why);
            first = 0;
        }
    }
    fputs("],\n", f);
}

static void counters(FILE *f, const sc_counters_t *c)
{
    fprintf(f,
            "     \"counters\": {\"samples\": %u, \"used\": %u, \"lost\": %u, \"bridged\": %u, "
            "\"rej_status\": %u, \"rej_duplicate\": %u, \"rej_order\": %u, \"rej_range\": %u, "
            "\"time_anomalies\": %u, \"realignments\": %u, \"cycles\": %u, "
            "\"late_cycles\": %u, \"meas_used\": %u, \"meas_rejected\": %u, "
            "\"numeric_errors\": %u, \"temp_substituted\": %u, \"no_temperature\": %u, "
            "\"reinflations\": %u, \"innov_biased\": %u, \"moving\": %u},\n",
            c->samples, c->used, c->lost, c->bridged, c->rej_status, c->rej_duplicate,
            c->rej_order, c->rej_range, c->time_anomalies, c->realignments, c->cycles,
            c->late_cycles, c->meas_used, c->meas_rejected, c->numeric_errors,
            c->temp_substituted, c->no_temperature, c->reinflations, c->innov_biased, c->moving);
}

static void unit(FILE *f, const hs_units_t *t, const hs_unit_t *u, const sc_result_t *r)
{
    const sc_counters_t *c = &r->counters;
    fprintf(f, "    {\"unit_id\": %d, \"t_ref\": ", (int)u->unit_id);
    num(f, (double)r->t_ref_c, REAL_DIGITS);
    fprintf(f, ", \"samples\": %u, \"lost_samples\": %u, \"rejected_samples\": %u, "
               "\"duration_s\": ",
            c->samples, c->lost, hs_rejected_samples(c));
    num(f, (double)r->duration_s, REAL_DIGITS);
    fputs(",\n", f);
    parameters(f, u, r);
    fputs("     \"name\": ", f);
    hs_json_str(f, u->name);
    fprintf(f, ", \"grade\": \"%s\", \"phase\": \"%s\", \"health\": \"%s\",\n",
            sch_text_grade_name(t->grade),
            r->phase == SC_PHASE_RUNNING ? "running" : "wait_static",
            sc_health_str(r->health));
    {
        /* --passes: each pass's health, the last one's above */
        const hs_prior_t *pr = hs_units_prior(t, u->unit_id);
        if (pr != NULL) {
            int k;
            fputs("     \"pass_health\": [", f);
            for (k = 0; k < pr->n_done; k++) {
                fprintf(f, "\"%s\", ", sc_health_str(pr->health[k]));
            }
            fprintf(f, "\"%s\"],\n", sc_health_str(r->health));
            {
                int w;
                const double z = hs_pass_change(pr, r, &w);
                if (w >= 0) {
                    fprintf(f, "     \"pass_change\": {\"parameter\": \"%s\", \"sigmas\": ", r->name[w]);
                    num(f, z, REAL_DIGITS);
                    fputs("},\n", f);
                }
            }
        }
    }
    /* the imu_config_t the unit was configured with, as received */
    {
        const struct {
            const char *key;
            double v;
        } st[] = {{"sample_rate_hz", u->stream.sample_rate_hz}, {"dtheta_lsb", u->stream.dtheta_lsb},
                  {"dv_lsb", u->stream.dv_lsb}, {"temp_lsb", u->stream.temp_lsb},
                  {"latitude", u->stream.latitude}, {"gravity", u->stream.gravity}};
        size_t i;
        fputs("     \"stream\": {", f);
        for (i = 0; i < sizeof st / sizeof st[0]; i++) {
            fprintf(f, "%s\"%s\": ", i > 0 ? ", " : "", st[i].key);
            num(f, st[i].v, 17);
        }
        fputs("},\n", f);
    }
    not_estimated(f, r);
    counters(f, c);
    fprintf(f,
            "     \"intake\": {\"imu_messages\": %ld, \"seq_lost\": %ld, \"imu_rejected\": %ld, "
            "\"temperature_messages\": %ld, \"temperature_lost\": %ld, "
            "\"config_messages\": %ld, \"config_changes\": %ld, \"truth_messages\": %ld, "
            "\"truth_unmatched\": %d, \"before_config\": %ld, \"after_end\": %ld, "
            "\"time_jumps\": %ld, \"time_rebases\": %ld}}",
            u->imu_msgs, u->seq_lost, u->imu_rejected, u->temp_msgs, u->temp_lost,
            u->config_msgs, u->config_changes, u->truth_msgs, u->truth_unmatched,
            u->before_config, u->after_end, u->time_jumps, u->time_rebases);
}

/* The rest of "input": damage of the log, refused configurations per
 * unit_id, time stamps dropped (issue 13). */
static void damage(FILE *f, const hs_units_t *t, const sch_transport_stats_t *ts)
{
    int i;
    fprintf(f, "\"log_damaged\": %s, \"log_skipped_events\": %ld, \"log_damage\": [",
            ts->resyncs > 0 || ts->truncated ? "true" : "false", ts->resyncs);
    for (i = 0; i < ts->n_damage; i++) {
        fprintf(f, "%s{\"offset\": %lld, \"bytes\": %lld}", i > 0 ? ", " : "",
                ts->damage[i].offset, ts->damage[i].bytes);
    }
    fprintf(f, "],\n    \"refused_config\": [");
    for (i = 0; i < t->n_refused; i++) {
        fprintf(f, "%s{\"unit_id\": %d, \"count\": %ld}", i > 0 ? ", " : "",
                (int)t->refused[i].unit_id, t->refused[i].count);
    }
    fprintf(f, "], \"refused_config_other\": %ld, \"units_evicted\": %ld, "
               "\"time_jumps\": %ld},\n",
            t->refused_other, t->evicted, t->time_jumps);
}

static void input(FILE *f, const hs_units_t *t, const hs_intake_stats_t *in,
                  const sch_transport_stats_t *ts)
{
    fprintf(f,
            "  \"input\": {\"messages\": %ld, \"malformed\": %ld, \"truncated\": %ld, "
            "\"wrong_fingerprint\": %ld, \"bad_size\": %ld, \"bad_string\": %ld, "
            "\"trailing_bytes\": %ld, \"other_channel\": %ld, \"unknown_unit\": %ld, "
            "\"too_many_units\": %ld, \"bad_config\": %ld, \"control_unknown\": %ld, "
            "\"turntable_lost\": %ld, \"log_events\": %ld, \"log_other_channels\": %ld, "
            "\"log_resyncs\": %ld, \"log_skipped_bytes\": %lld, \"log_truncated\": %d, "
            "\"end\": %d, ",
            in->messages, hs_intake_malformed(in), in->reason[-SCH_WIRE_TRUNCATED],
            in->reason[-SCH_WIRE_FINGERPRINT], in->reason[-SCH_WIRE_BAD_SIZE],
            in->reason[-SCH_WIRE_BAD_STRING], in->reason[-SCH_WIRE_TRAILING],
            in->other_channel, t->unknown_unit, t->too_many_units, t->bad_config,
            in->control_unknown, in->turntable_lost, ts->events, ts->other_channels,
            ts->resyncs, ts->skipped_bytes, ts->truncated, in->end_all);
    damage(f, t, ts);
}

int hs_json_write(const char *path, const hs_units_t *units, const hs_intake_stats_t *in,
                  const sch_transport_stats_t *ts)
{
    FILE *f = fopen(path, "w");
    int i, first = 1;
    if (f == NULL) {
        return -1;
    }
    fputs("{\n  \"units\": [\n", f);
    for (i = 0; i < units->n; i++) {
        sc_result_t r;
        if (hs_unit_result(&units->unit[i], &r) != SC_OK) {
            continue; /* never configured: listed under "input" only */
        }
        fputs(first ? "" : ",\n", f);
        unit(f, units, &units->unit[i], &r);
        first = 0;
    }
    fputs(first ? "  ],\n" : "\n  ],\n", f);
    input(f, units, in, ts);
    fprintf(f, "  \"real\": \"%s\"\n}\n", SC_REAL_NAME);
    return fclose(f) == 0 ? 0 : -1;
}

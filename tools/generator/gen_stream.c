/* gen_stream.c - the generator's message schedule (gen_stream.h). */
#include <stdio.h>
#include <string.h>
#include "gen_stream.h"
#include "sch_time.h"

#define TABLE_PERIOD_US 100000  /* turntable_t at 10 Hz */
#define CONFIG_PERIOD_US 1000000 /* imu_config_t and truth at 1 Hz */

typedef struct {
    const gen_stream_t *g;
    int64_t next_config;
    int64_t next_table;
    int32_t table_seq;
    int32_t last_seq[SC_SIM_MAX_UNITS];
    int have_seq[SC_SIM_MAX_UNITS];
    int failed_log;
} run_t;

static void check(run_t *r, int rc)
{
    if (rc != 0 && sch_mode(r->g->emit->t) == SCH_LOG_WRITE) {
        r->failed_log = 1;
    }
}

static void emit_config_and_truth(run_t *r, int64_t utime)
{
    const sc_sim_t *s = r->g->sim;
    int u;
    for (u = 0; u < s->cfg.n_units; u++) {
        char name[160];
        snprintf(name, sizeof name, "%s unit %d", r->g->label, (int)s->unit[u].unit_id);
        check(r, gen_emit_config(r->g->emit, &s->cfg, s->unit[u].unit_id, utime, name));
        check(r, gen_emit_truth(r->g->emit, s, u, utime));
    }
}

static void emit_table(run_t *r, int64_t utime)
{
    sc_sim_table_t tt;
    const double t = sch_time_seconds(utime, r->g->sim->cfg.utime0);
    if (sc_sim_table_at(r->g->sim, t, &tt) == SC_OK) {
        check(r, gen_emit_turntable(r->g->emit, &tt, r->table_seq++, utime));
    }
}

/* Everything periodic that is due at or before utime. */
static void emit_periodic(run_t *r, int64_t utime)
{
    while (r->next_config <= utime) {
        emit_config_and_truth(r, r->next_config);
        r->next_config += CONFIG_PERIOD_US;
    }
    while (r->next_table <= utime) {
        emit_table(r, r->next_table);
        r->next_table += TABLE_PERIOD_US;
    }
}

static void count_gap(run_t *r, gen_stream_stats_t *st, int unit, int32_t seq)
{
    if (r->have_seq[unit] && seq > r->last_seq[unit] + 1) {
        st->seq_gaps += (long)(seq - r->last_seq[unit] - 1);
    }
    r->last_seq[unit] = seq;
    r->have_seq[unit] = 1;
}

int gen_stream_run(const gen_stream_t *g, gen_stream_stats_t *st)
{
    sc_sim_event_t ev;
    run_t r;
    int64_t last = g->sim->cfg.utime0;
    int k, rc = 0;
    memset(&r, 0, sizeof r);
    memset(st, 0, sizeof *st);
    r.g = g;
    r.next_config = g->sim->cfg.utime0;
    r.next_table = g->sim->cfg.utime0;
    check(&r, gen_emit_control(g->emit, -1, "start", last));
    while (!r.failed_log && (g->stop == NULL || !*g->stop)) {
        int64_t u;
        rc = sc_sim_next(g->sim, &ev);
        if (rc != 1) {
            break;
        }
        u = ev.type == SC_SIM_EV_IMU ? ev.imu.utime : ev.temp.utime;
        emit_periodic(&r, u);
        if (g->pace != NULL) {
            gen_pace_wait(g->pace, u);
        }
        if (ev.type == SC_SIM_EV_IMU) {
            count_gap(&r, st, ev.unit, ev.imu.seq);
            check(&r, gen_emit_imu(g->emit, &ev.imu));
            st->imu++;
        } else {
            check(&r, gen_emit_temperature(g->emit, &ev.temp));
            st->temperature++;
        }
        last = u;
    }
    /* the final truth, then the end of the run */
    for (k = 0; k < g->sim->cfg.n_units; k++) {
        check(&r, gen_emit_truth(g->emit, g->sim, k, last));
    }
    for (k = 0; k < (g->end_repeats > 0 ? g->end_repeats : 1); k++) {
        if (k > 0) {
            gen_pace_sleep(0.02);
        }
        check(&r, gen_emit_control(g->emit, -1, "end", last));
    }
    st->sim_s = sch_time_seconds(last, g->sim->cfg.utime0);
    st->sim_error = rc < 0;
    return r.failed_log || rc < 0 ? -1 : 0;
}

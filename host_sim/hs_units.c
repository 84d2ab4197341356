/* hs_units.c - one calibration per unit (hs_units.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "hs_units.h"
#include "sch_text.h"
#include "sch_time.h"

void hs_units_init(hs_units_t *t, sc_grade_t grade, int64_t tick_period_us, hs_tick_fn tick,
                   void *user)
{
    memset(t, 0, sizeof *t);
    t->grade = grade;
    t->motion = -1;
    t->tick_period_us = tick_period_us;
    t->tick = tick;
    t->tick_user = user;
}

const hs_prior_t *hs_units_prior(const hs_units_t *t, int32_t unit_id)
{
    int i;
    for (i = 0; i < t->n_prior; i++) {
        if (t->prior[i].unit_id == unit_id) {
            return &t->prior[i];
        }
    }
    return NULL;
}

double hs_pass_change(const hs_prior_t *p, const sc_result_t *r, int *which)
{
    double w = 0.0;
    int i;
    *which = -1;
    for (i = 0; i < r->n && i < SC_N_PARAMS; i++) {
        const int k = SC_N_NAV + i;
        const double prev = (double)p->p0[k] * (double)sc_state_info(k)->unit->si_per_unit;
        const double z = fabs((double)r->value[i] - prev) / (double)r->sigma[i];
        if (r->sigma[i] > 0 && isfinite(z) && (*which < 0 || z > w)) {
            w = z;
            *which = i;
        }
    }
    return w;
}

void hs_units_free(hs_units_t *t)
{
    int i;
    for (i = 0; i < t->n; i++) {
        free(t->unit[i].cal);
    }
    memset(t, 0, sizeof *t);
}

/* The unit with this id, created (in unit_id order) if there is room. */
static hs_unit_t *unit_of(hs_units_t *t, int32_t id, int create)
{
    int i = 0;
    while (i < t->n && t->unit[i].unit_id < id) {
        i++;
    }
    if (i < t->n && t->unit[i].unit_id == id) {
        return &t->unit[i];
    }
    if (!create) {
        return NULL;
    }
    if (t->n >= HS_MAX_UNITS) {
        t->too_many_units++;
        return NULL;
    }
    memmove(&t->unit[i + 1], &t->unit[i], (size_t)(t->n - i) * sizeof t->unit[0]);
    memset(&t->unit[i], 0, sizeof t->unit[i]);
    t->unit[i].unit_id = id;
    t->n++;
    return &t->unit[i];
}

static void stream_of(const selfcal_imu_config_t *m, hs_stream_cfg_t *s)
{
    s->sample_rate_hz = m->sample_rate_hz;
    s->dtheta_lsb = m->dtheta_lsb;
    s->dv_lsb = m->dv_lsb;
    s->temp_lsb = m->temp_lsb;
    s->latitude = m->latitude;
    s->gravity = m->gravity;
}

static int finite_positive(double v)
{
    return isfinite(v) && v > 0.0;
}

/* A calibrator for this stream (malloc'ed), or NULL if the stream's
 * description or the library refuses it. */
static sc_calib_t *start_calibration(const hs_units_t *t, const hs_stream_cfg_t *s,
                                     int32_t unit_id)
{
    const hs_prior_t *pr = hs_units_prior(t, unit_id);
    sc_config_t c;
    sc_calib_t *cal;
    /* the library checks its configuration too; NaN and infinities are
     * refused here, before the conversion to sc_real_t */
    if (!finite_positive(s->sample_rate_hz) || !finite_positive(s->dtheta_lsb) ||
        !finite_positive(s->dv_lsb) || !finite_positive(s->temp_lsb) ||
        !isfinite(s->latitude) || !isfinite(s->gravity)) {
        return NULL;
    }
    if (t->apriori != NULL) {
        c = *t->apriori; /* host_sim --config: checked by sc_init when it was read */
    } else if (sc_config_default(&c, t->grade) != SC_OK) {
        return NULL;
    }
    /* the stream's own description (INTERFACES.md: never from flags) */
    c.sample_rate_hz = (sc_real_t)s->sample_rate_hz;
    c.dtheta_lsb = (sc_real_t)s->dtheta_lsb;
    c.dtheta_lsb_lo = (sc_real_t)(s->dtheta_lsb - (double)c.dtheta_lsb);
    c.dv_lsb = (sc_real_t)s->dv_lsb;
    c.temp_lsb_c = (sc_real_t)s->temp_lsb;
    c.latitude_rad = (sc_real_t)s->latitude;
    c.gravity = (sc_real_t)s->gravity;
    if (t->motion >= 0) {
        c.motion = t->motion;
    }
    if (pr != NULL) {
        /* --passes: linearised at the last pass's result */
        memcpy(c.p0, pr->p0, sizeof c.p0);
        memcpy(c.sigma0, pr->sigma0, sizeof c.sigma0);
    }
    cal = malloc(sizeof *cal);
    if (cal == NULL || sc_init(cal, &c) != SC_OK) {
        free(cal);
        return NULL;
    }
    return cal;
}

static void count_refused(hs_units_t *t, int32_t id)
{
    int i;
    t->bad_config++;
    for (i = 0; i < t->n_refused; i++) {
        if (t->refused[i].unit_id == id) {
            t->refused[i].count++;
            return;
        }
    }
    if (t->n_refused < HS_REFUSED_IDS) {
        t->refused[t->n_refused].unit_id = id;
        t->refused[t->n_refused].count = 1;
        t->n_refused++;
    } else {
        t->refused_other++;
    }
}

/* The first configured unit that never had a sample (a configuration
 * alone, as a foreign sender's, cannot hold a slot against a unit that
 * streams), or -1 if every unit has data. */
static int idle_unit(const hs_units_t *t)
{
    int i;
    for (i = 0; i < t->n; i++) {
        const hs_unit_t *u = &t->unit[i];
        if (u->imu_msgs == 0 && u->temp_msgs == 0 && !u->ended) {
            return i;
        }
    }
    return -1;
}

static void evict(hs_units_t *t, int i)
{
    free(t->unit[i].cal);
    memmove(&t->unit[i], &t->unit[i + 1], (size_t)(t->n - i - 1) * sizeof t->unit[0]);
    t->n--;
    t->evicted++;
}

/* A slot is taken only by a configuration that was accepted: a refused
 * one (NaN LSB, the library's refusal) is counted per unit_id and dropped. */
void hs_units_config(hs_units_t *t, const selfcal_imu_config_t *m)
{
    hs_unit_t *u = unit_of(t, m->unit_id, 0);
    hs_stream_cfg_t s;
    sc_calib_t *cal;
    stream_of(m, &s);
    if (u != NULL && u->configured) {
        u->config_msgs++;
        if (memcmp(&s, &u->stream, sizeof s) != 0) {
            u->config_changes++;
        }
        return;
    }
    if (u == NULL && t->n >= HS_MAX_UNITS && idle_unit(t) < 0) {
        t->too_many_units++; /* every slot streams: no sc_init spent on it */
        return;
    }
    cal = start_calibration(t, &s, m->unit_id);
    if (cal == NULL) {
        count_refused(t, m->unit_id);
        return;
    }
    if (u == NULL && t->n >= HS_MAX_UNITS) {
        evict(t, idle_unit(t));
    }
    u = u != NULL ? u : unit_of(t, m->unit_id, 1);
    if (u == NULL) {
        free(cal);
        return;
    }
    u->config_msgs++;
    u->cal = cal;
    u->configured = 1;
    u->stream = s;
    (void)sch_utf8_copy(u->name, sizeof u->name, m->name != NULL ? m->name : "");
}

/* Counts the samples missing between two seq numbers. */
static void seq_gap(int *have, int32_t *last, int32_t seq, long *lost)
{
    /* modular difference, as the library's sc_push_imu: no overflow, wraps */
    const int32_t d = (int32_t)((uint32_t)seq - (uint32_t)*last);
    if (*have && d > 1) {
        *lost += (long)d - 1;
    }
    if (!*have || d > 0) {
        *last = seq;
    }
    *have = 1;
}

/* A configured, running unit for a data message, or NULL (counted). Data
 * never creates a unit: a flood of foreign unit_ids cannot take the slots. */
static hs_unit_t *data_unit(hs_units_t *t, int32_t id)
{
    hs_unit_t *u = unit_of(t, id, 0);
    if (u == NULL) {
        t->unknown_unit++;
        return NULL;
    }
    if (u->ended) {
        u->after_end++;
        return NULL;
    }
    if (!u->configured) {
        u->before_config++;
        return NULL;
    }
    return u;
}

/* 1 (2: on a new time base) if a sample stamped utime may go on to the library: within
 * HS_UTIME_LIMIT and within HS_MAX_JUMP_US of the unit's last sample, or
 * the HS_REBASE_RUN-th of consecutive samples agreeing on a new time base.
 * A sample refused is a time anomaly, counted. */
static int time_plausible(hs_units_t *t, hs_unit_t *u, int64_t utime, int64_t last, int have)
{
    int64_t d;
    if (utime > HS_UTIME_LIMIT || utime < -HS_UTIME_LIMIT) {
        u->time_jumps++;
        t->time_jumps++;
        return 0;
    }
    d = sch_time_diff(utime, last);
    if (!have || (d <= HS_MAX_JUMP_US && d >= -HS_MAX_JUMP_US)) {
        u->jump_run = 0;
        return 1;
    }
    d = sch_time_diff(utime, u->jump_base);
    u->jump_run = u->jump_run > 0 && d >= 0 && d <= HS_MAX_JUMP_US ? u->jump_run + 1 : 1;
    u->jump_base = utime;
    if (u->jump_run >= HS_REBASE_RUN) {
        u->jump_run = 0;
        u->time_rebases++;
        return 2;
    }
    u->time_jumps++;
    t->time_jumps++;
    return 0;
}

void hs_units_imu(hs_units_t *t, const selfcal_imu_raw_t *m)
{
    hs_unit_t *u = data_unit(t, m->unit_id);
    const int plausible = u != NULL ? time_plausible(t, u, m->utime, u->last_utime,
                                                     u->imu_msgs > 0)
                                    : 0;
    if (plausible == 0) {
        return;
    }
    if (u->imu_msgs == 0) {
        u->first_utime = m->utime;
    }
    if (u->imu_msgs == 0 || plausible == 2) {
        u->next_tick = sch_time_add(m->utime, t->tick_period_us);
    }
    u->imu_msgs++;
    u->last_utime = m->utime;
    seq_gap(&u->have_seq, &u->last_seq, m->seq, &u->seq_lost);
    if (sc_push_imu(u->cal, m->utime, m->seq, m->dtheta, m->dv, (uint32_t)m->status) ==
        SC_E_REJECTED) {
        u->imu_rejected++;
    }
    if (sc_pending(u->cal)) {
        (void)sc_step(u->cal);
    }
    if (m->utime >= u->next_tick) {
        /* one tick per period of stream time, whatever the gaps: the next
         * tick computed, not stepped to (a jump cannot make this loop) */
        u->next_tick = sch_time_next_after(u->next_tick, m->utime, t->tick_period_us);
        if (t->tick != NULL) {
            t->tick(t->tick_user, t, u, m->utime);
        }
    }
}

void hs_units_temperature(hs_units_t *t, const selfcal_temperature_t *m)
{
    hs_unit_t *u = data_unit(t, m->unit_id);
    int16_t counts[6];
    int i;
    if (u == NULL) {
        return;
    }
    if (m->utime > HS_UTIME_LIMIT || m->utime < -HS_UTIME_LIMIT) {
        u->time_jumps++;
        t->time_jumps++;
        return;
    }
    u->temp_msgs++;
    seq_gap(&u->have_tseq, &u->last_tseq, m->seq, &u->temp_lost);
    for (i = 0; i < 3; i++) {
        counts[i] = m->accel[i];
        counts[3 + i] = m->gyro[i];
    }
    if (sc_push_temperature(u->cal, m->utime, counts, (uint32_t)m->status) == SC_E_REJECTED) {
        u->temp_rejected++;
    }
}

void hs_units_truth(hs_units_t *t, const selfcal_params_t *m)
{
    hs_unit_t *u = unit_of(t, m->unit_id, 0); /* repeated every second: wait for the config */
    int i;
    if (u == NULL) {
        t->unknown_unit++;
        return;
    }
    u->truth_msgs++;
    u->have_truth = 1;
    u->truth_t_ref = m->t_ref;
    u->truth_unmatched = 0;
    for (i = 0; i < m->n; i++) {
        const int k = sc_state_index(m->names[i]) - SC_N_NAV;
        if (k >= 0 && k < SC_N_PARAMS) {
            u->truth[k] = m->values[i];
            u->has_truth[k] = 1;
        } else {
            u->truth_unmatched++;
        }
    }
}

static void end_unit(hs_units_t *t, hs_unit_t *u)
{
    if (u->ended) {
        return;
    }
    u->ended = 1;
    if (t->tick != NULL && u->configured) {
        t->tick(t->tick_user, t, u, u->last_utime);
    }
}

void hs_units_end(hs_units_t *t, int32_t unit_id)
{
    int i;
    for (i = 0; i < t->n; i++) {
        if (unit_id == -1 || t->unit[i].unit_id == unit_id) {
            end_unit(t, &t->unit[i]);
        }
    }
}

int hs_units_all_ended(const hs_units_t *t)
{
    int i;
    for (i = 0; i < t->n; i++) {
        if (!t->unit[i].ended) {
            return 0;
        }
    }
    return t->n > 0;
}

sc_status_t hs_unit_result(const hs_unit_t *u, sc_result_t *r)
{
    if (!u->configured || u->cal == NULL) {
        return SC_E_STATE;
    }
    return sc_get_result(u->cal, r);
}

uint32_t hs_rejected_samples(const sc_counters_t *c)
{
    return c->rej_status + c->rej_duplicate + c->rej_order + c->rej_range;
}

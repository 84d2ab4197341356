/* sc_intake.c - sample checks and rest detection (see sc_intake.h). */
#include <string.h>
#include "sc_intake.h"
#include "sc_params.h"
#include "sc_math.h"
#include "sc_attr.h"

/* Counts per sample of a physical limit, clamped below the int32 range. */
SC_COLD static int32_t count_limit(sc_real_t per_sample, sc_real_t lsb)
{
    const sc_real_t n = per_sample / lsb;
    return n < SC_COUNT_LIMIT_MAX ? (int32_t)n : INT32_MAX;
}

SC_COLD void sc_intake_init(sc_intake_t *in, const sc_config_t *cfg)
{
    const sc_real_t dt = SC_R(1.0) / cfg->sample_rate_hz;
    (void)memset(in, 0, sizeof *in);
    in->nominal_dt_us = (int32_t)(SC_R(1e6) * dt + SC_R(0.5));
    in->max_dth_counts = count_limit(cfg->max_rate * dt, cfg->dtheta_lsb);
    in->max_dv_counts = count_limit(cfg->max_accel * dt, cfg->dv_lsb);
}

static int absurd(const sc_intake_t *in, const int32_t dth[3], const int32_t dv[3])
{
    int i;
    for (i = 0; i < 3; i++) {
        if (dth[i] > in->max_dth_counts || dth[i] < -in->max_dth_counts
            || dv[i] > in->max_dv_counts || dv[i] < -in->max_dv_counts) {
            return 1;
        }
    }
    return 0;
}

/* The increments a bridged gap is filled with: the mean of its neighbours;
 * and the largest rate change across it, for the attitude inflation. */
SC_COLD static void bridge_increments(const sc_intake_t *in, const int32_t dth[3],
                                      const int32_t dv[3], sc_real_t dtheta_lsb,
                                      sc_intake_verdict_t *v)
{
    sc_real_t q;
    int i;
    v->bridge_dmax = SC_R(0.0);
    for (i = 0; i < 3; i++) {
        v->bth[i] = (int32_t)(((int64_t)in->last_dth[i] + dth[i]) / 2);
        v->bv[i] = (int32_t)(((int64_t)in->last_dv[i] + dv[i]) / 2);
        q = sc_fabs((sc_real_t)dth[i] - (sc_real_t)in->last_dth[i]) * dtheta_lsb;
        if (q > v->bridge_dmax) {
            v->bridge_dmax = q;
        }
    }
}

/* Samples between last_seq and seq never arrived or were rejected: the
 * ones that never arrived are counted lost; the gap is bridged if short,
 * else the attitude is lost. */
SC_COLD static void gap(const sc_intake_t *in, const sc_config_t *cfg, sc_counters_t *cnt,
                        const int32_t dth[3], const int32_t dv[3], int64_t step, int32_t dseq,
                        sc_intake_verdict_t *v)
{
    const int32_t missing = dseq - 1;
    cnt->lost += (uint32_t)(missing > in->rej_since_good ? missing - in->rej_since_good : 0);
    if (missing <= cfg->max_bridge && step <= ((int64_t)dseq + 1) * in->nominal_dt_us) {
        v->bridge_n = missing;
        bridge_increments(in, dth, dv, cfg->dtheta_lsb, v);
    } else {
        v->restart = 1;
    }
}

/* The period of an accepted sample: its utime step less the missing
 * samples' nominal periods, unless that disagrees with the nominal rate
 * (stalled or jumping clock). */
static int32_t sample_period(const sc_intake_t *in, sc_counters_t *cnt, int64_t step, int32_t dseq)
{
    const int64_t expect = (int64_t)in->nominal_dt_us;
    int64_t d = step;
    if (dseq > 1) {
        d = step - ((int64_t)dseq - 1) * expect; /* step > 0, dseq < 2^31: no overflow */
    }
    if (d < expect / 2 || d > expect + expect / 2) {
        cnt->time_anomalies++;
        d = expect;
    }
    return (int32_t)d;
}

/* A time stamp that disagrees with the sequence number by more than
 * SC_TIME_JUMP_US (either way) is a jump: the sample is accepted on the
 * sequence's time (the last good time plus its nominal periods), counted as
 * a time anomaly, and remembered; SC_TIME_REBASE_SAMPLES consecutive jumps
 * consistent with each other are a new time base, which is then taken. */
SC_COLD static int64_t jump(sc_intake_t *in, sc_counters_t *cnt, int64_t utime_us, int32_t dseq)
{
    const int64_t expect = (int64_t)dseq * in->nominal_dt_us;
    const int64_t from_prev = sc_time_diff_us(utime_us, in->jump_utime_us);
    cnt->time_anomalies++;
    if (in->jump_run > 0u && from_prev >= expect - in->nominal_dt_us / 2
        && from_prev <= expect + in->nominal_dt_us / 2) {
        in->jump_run++;
    } else {
        in->jump_run = 1u;
    }
    in->jump_utime_us = utime_us;
    if (in->jump_run >= (uint8_t)SC_TIME_REBASE_SAMPLES) {
        in->jump_run = 0u;
        return utime_us; /* a new time base */
    }
    return in->last_utime_us + expect; /* the sequence's time */
}

SC_COLD static sc_intake_kind_t check_general(sc_intake_t *in, const sc_config_t *cfg,
                                         sc_counters_t *cnt, int64_t utime_us, int32_t seq,
                                         const int32_t dth[3], const int32_t dv[3],
                                         uint32_t status, sc_intake_verdict_t *v)
{
    int64_t step = 0, t_us = utime_us;
    int32_t dseq = 1;
    int jumped = 0;
    sc_intake_kind_t kind = SC_INTAKE_PLAIN;
    v->dt_us = 0;
    if (in->have_last) {
        dseq = (int32_t)((uint32_t)seq - (uint32_t)in->last_seq);
        if (dseq == 0) {
            cnt->rej_duplicate++;
            return SC_INTAKE_REJECTED;
        }
        step = sc_time_diff_us(utime_us, in->last_utime_us);
        jumped = dseq > 0 && (step < -SC_TIME_JUMP_US
                              || step > (int64_t)dseq * in->nominal_dt_us + SC_TIME_JUMP_US);
        if (dseq < 0 || (step <= 0 && !jumped)) {
            cnt->rej_order++;
            if (dseq > 0) {
                in->rej_since_good++; /* its slot is rejected, not lost */
            }
            return SC_INTAKE_REJECTED;
        }
    }
    if ((status & (SC_IMU_GYRO_SAT | SC_IMU_ACC_SAT | SC_IMU_FAULT)) != 0u) {
        cnt->rej_status++;
        in->rej_since_good++;
        return SC_INTAKE_REJECTED; /* counted; the next good sample bridges it */
    }
    if (absurd(in, dth, dv) != 0) {
        cnt->rej_range++;
        in->rej_since_good++;
        return SC_INTAKE_REJECTED;
    }
    v->prev_utime_us = in->last_utime_us;
    v->bridge_n = 0;
    v->restart = 0;
    if (!in->have_last) {
        in->have_last = true;
        kind = SC_INTAKE_FIRST; /* its period is unknown: it only starts the clock */
    } else {
        if (jumped) {
            t_us = jump(in, cnt, utime_us, dseq);
            step = (int64_t)dseq * in->nominal_dt_us;
        } else {
            in->jump_run = 0u;
        }
        if (dseq > 1) {
            gap(in, cfg, cnt, dth, dv, step, dseq, v);
            kind = SC_INTAKE_GAP;
        }
        v->dt_us = sample_period(in, cnt, step, dseq);
    }
    in->last_utime_us = t_us;
    return kind;
}

/* The accepted sample's state: it becomes the last good one. */
static void take(sc_intake_t *in, sc_counters_t *cnt, int32_t seq, const int32_t dth[3],
                 const int32_t dv[3])
{
    int i;
    in->last_seq = seq;
    in->rej_since_good = 0;
    for (i = 0; i < 3; i++) {
        in->last_dth[i] = dth[i];
        in->last_dv[i] = dv[i];
    }
    cnt->used++;
}

sc_intake_kind_t sc_intake_check(sc_intake_t *in, const sc_config_t *cfg, sc_counters_t *cnt,
                                 int64_t utime_us, int32_t seq, const int32_t dth[3],
                                 const int32_t dv[3], uint32_t status, sc_intake_verdict_t *v)
{
    const int32_t expect = in->nominal_dt_us;
    const int64_t step = sc_time_diff_us(utime_us, in->last_utime_us);
    sc_intake_kind_t kind;
    cnt->samples++;
    if (in->have_last && (uint32_t)seq - (uint32_t)in->last_seq == 1u
        && step >= (int64_t)(expect / 2) && step <= (int64_t)(expect + expect / 2)
        && status == 0u && absurd(in, dth, dv) == 0) {
        v->dt_us = (int32_t)step;
        in->last_utime_us = utime_us;
        in->jump_run = 0u;
        take(in, cnt, seq, dth, dv);
        return SC_INTAKE_PLAIN;
    }
    kind = check_general(in, cfg, cnt, utime_us, seq, dth, dv, status, v);
    if (kind != SC_INTAKE_REJECTED) {
        take(in, cnt, seq, dth, dv);
    }
    return kind;
}

/* ------------------------------------------------------ rest detection */

/* What a group of n states from k can add to the rate or |f| at rest, SI:
 * the norm of its a priori values (a unit started from a previous result
 * has them large and its sigmas small) plus SC_REST_SIGMAS of its largest
 * sigma. For acc.gamma all six, the misalignments with the scale errors:
 * that only widens the bound. */
SC_COLD static sc_real_t rest_bound(const sc_config_t *cfg, int k, int n)
{
    sc_real_t p2 = SC_R(0.0), s = SC_R(0.0);
    int i;
    for (i = k; i < k + n; i++) {
        p2 += cfg->p0[i] * cfg->p0[i];
        s = cfg->sigma0[i] > s ? cfg->sigma0[i] : s;
    }
    return (sc_sqrt(p2) + SC_REST_SIGMAS * s) * sc_state_info(k)->unit->si_per_unit;
}

SC_COLD void sc_rest_cfg_from(const sc_config_t *cfg, sc_rest_cfg_t *rc)
{
    rc->block_len = (int32_t)(cfg->sample_rate_hz / SC_REST_BLOCKS_PER_S + SC_R(0.5));
    if (rc->block_len < 1) {
        rc->block_len = 1;
    }
    rc->blocks_needed = (int32_t)((sc_real_t)cfg->align_s * cfg->sample_rate_hz
                                  / (sc_real_t)rc->block_len + SC_R(0.5));
    {
        /* what the a priori model allows a unit at rest to show: its gyro
         * biases on the rate, its accelerometer biases and scale errors on
         * |f|, each the a priori value plus SC_REST_SIGMAS sigmas (a unit
         * started from a previous result has p0 large and sigma0 small) */
        const sc_real_t sb = rest_bound(cfg, SC_X_GYRO_BIAS, 3);
        const sc_real_t sa = rest_bound(cfg, SC_X_ACC_BIAS, 3);
        const sc_real_t ss = rest_bound(cfg, SC_X_ACC_GAMMA, 6);
        rc->rate_thr = SC_REST_RATE_RAD_S + sb;
        rc->g_tol = SC_REST_G_TOL * cfg->gravity + sa + ss * cfg->gravity;
    }
    rc->jitter_thr = SC_REST_JITTER * cfg->gravity;
}

SC_COLD sc_status_t sc_rest_init(sc_rest_t *a, const sc_rest_cfg_t *cfg)
{
    if (a == NULL || cfg == NULL) {
        return SC_E_ARG;
    }
    if (cfg->block_len < 1 || cfg->blocks_needed < 1 || !(cfg->rate_thr > SC_R(0.0))) {
        return SC_E_ARG;
    }
    (void)memset(a, 0, sizeof *a);
    a->cfg = *cfg;
    return SC_OK;
}

SC_COLD void sc_rest_restart(sc_rest_t *a)
{
    sc_rest_cfg_t cfg = a->cfg;
    (void)memset(a, 0, sizeof *a);
    a->cfg = cfg;
}

/* The mean rate w and specific force f of the block in blk_* (n samples);
 * returns whether it is at rest: both within the thresholds and, inside a
 * run, f within jitter_thr of the run's first block. *steady is set when it
 * turns steadily instead: a rate above the threshold and below
 * SC_STEADY_MAX_RAD_S, within SC_STEADY_TOL of the previous block's (and
 * SC_REST_RATE_RAD_S), |f| within g_tol. */
SC_COLD static bool block_still(const sc_rest_t *a, const sc_config_t *cfg, int32_t n,
                                sc_real_t w[3], sc_real_t f[3], bool *steady)
{
    const sc_real_t T = (sc_real_t)n / cfg->sample_rate_hz;
    sc_real_t d[3], e[3], wn;
    bool g_ok;
    int i;
    for (i = 0; i < 3; i++) {
        w[i] = (sc_real_t)a->blk_dth[i] * cfg->dtheta_lsb / T;
        f[i] = (sc_real_t)a->blk_dv[i] * cfg->dv_lsb / T;
        d[i] = f[i] - a->ref_f[i];
        e[i] = w[i] - a->w_prev[i];
    }
    wn = sc_vec3_norm(w);
    g_ok = sc_fabs(sc_vec3_norm(f) - cfg->gravity) < a->cfg.g_tol;
    *steady = g_ok && !(wn < a->cfg.rate_thr) && wn < SC_STEADY_MAX_RAD_S
              && sc_vec3_norm(e) < SC_STEADY_TOL * wn + SC_REST_RATE_RAD_S;
    return wn < a->cfg.rate_thr && g_ok && (a->run_blocks == 0 || sc_vec3_norm(d) < a->cfg.jitter_thr);
}

SC_COLD int sc_rest_measurable(const sc_rest_t *a, const sc_config_t *cfg, int32_t n)
{
    sc_real_t w[3], f[3];
    bool steady = true, still = true; /* no samples since the last whole block */
    if (a->blk_n > 0) {
        still = block_still(a, cfg, a->blk_n, w, f, &steady);
    }
    if (still && a->run_blocks > 0 && a->run_samples >= n + a->cfg.block_len) {
        return 1;
    }
    return steady && (sc_real_t)a->steady_samples >= (sc_real_t)n + SC_STEADY_MIN_S * cfg->sample_rate_hz
               ? 2
               : 0;
}

SC_COLD sc_status_t sc_rest_push(sc_rest_t *a, const sc_config_t *cfg, const int32_t dtheta[3],
                                 const int32_t dv[3], int *ready)
{
    int i;
    if (a == NULL || cfg == NULL || dtheta == NULL || dv == NULL || ready == NULL) {
        return SC_E_ARG;
    }
    *ready = 0;
    for (i = 0; i < 3; i++) {
        a->blk_dth[i] += dtheta[i];
        a->blk_dv[i] += dv[i];
    }
    a->blk_n++;
    if (a->blk_n < a->cfg.block_len) {
        return SC_OK;
    }
    {
        sc_real_t w[3], f[3];
        bool steady;
        const bool still = block_still(a, cfg, a->blk_n, w, f, &steady);
        if (still) {
            for (i = 0; i < 3; i++) {
                a->run_dth[i] += a->blk_dth[i];
                a->run_dv[i] += a->blk_dv[i];
            }
            a->run_samples += a->blk_n;
            a->run_blocks++;
        } else {
            /* a new run starts at this block: its specific force is the
             * reference every later block of the run must stay close to */
            (void)memset(a->run_dth, 0, sizeof a->run_dth);
            (void)memset(a->run_dv, 0, sizeof a->run_dv);
            a->run_samples = 0;
            a->run_blocks = 0;
            for (i = 0; i < 3; i++) {
                a->ref_f[i] = f[i];
            }
        }
        a->steady_samples = steady ? a->steady_samples + a->blk_n : 0;
        for (i = 0; i < 3; i++) {
            a->w_prev[i] = w[i];
        }
        (void)memset(a->blk_dth, 0, sizeof a->blk_dth);
        (void)memset(a->blk_dv, 0, sizeof a->blk_dv);
        a->blk_n = 0;
        *ready = a->run_blocks >= a->cfg.blocks_needed;
    }
    return SC_OK;
}

SC_COLD sc_status_t sc_rest_means(const sc_rest_t *a, const sc_config_t *cfg, sc_real_t w_mean[3],
                                  sc_real_t f_mean[3])
{
    sc_real_t T;
    int i;
    if (a == NULL || cfg == NULL || w_mean == NULL || f_mean == NULL) {
        return SC_E_ARG;
    }
    if (a->run_samples <= 0) {
        return SC_E_STATE;
    }
    T = (sc_real_t)a->run_samples / cfg->sample_rate_hz;
    for (i = 0; i < 3; i++) {
        w_mean[i] = (sc_real_t)a->run_dth[i] * cfg->dtheta_lsb / T;
        f_mean[i] = (sc_real_t)a->run_dv[i] * cfg->dv_lsb / T;
    }
    return SC_OK;
}

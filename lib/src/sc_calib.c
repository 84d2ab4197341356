/*
 * sc_calib.c - the orchestrator behind the public API (sc_calib.h):
 * intake checks -> alignment -> compensation + strapdown + model sums ->
 * latched interval -> filter cycle -> feedback at the next interval
 * boundary.
 *
 * Feedback timing (why the filter's mean is not simply zeroed): an
 * interval is compensated with the estimates in force when it started, and
 * its filter cycle may run at any time during the next interval. So the
 * estimates are applied to the integrator and the compensation only at an
 * interval boundary, the amount applied (delta) is remembered with the
 * interval being latched, and the cycle that processes that interval
 * predicts and updates the mean relative to the old estimates and only then
 * subtracts delta. The mean stays small (it is the not-yet-applied part),
 * the bookkeeping is exact whatever the caller's timing.
 */
#include <stddef.h>
#include <string.h>
#include "sc_calib.h"
#include "sc_crc.h"
#include "sc_math.h"
#include "sc_attr.h"

#define NS SC_N_STATES
#define MRAD SC_R(1e-3)
#define DEGH SC_R(4.84813681109536e-6)
/* How long the second-order term of the |f| - g component stays the same
 * bias: the error along the table axis is resolved only when the axis
 * changes, so a cycle (about 660 s in the default plan). */
#define SC_MAG_SHARED_S SC_R(600.0)

/* ---------------------------------------------------------------- config */

SC_COLD sc_status_t sc_config_default(sc_config_t *cfg, sc_grade_t grade)
{
    sc_grade_noise_t nz;
    int i;
    if (cfg == NULL || sc_grade_noise(grade, &nz) != SC_OK) {
        return SC_E_ARG;
    }
    (void)memset(cfg, 0, sizeof *cfg);
    cfg->grade = grade;
    cfg->sample_rate_hz = SC_R(100.0);
    cfg->dtheta_lsb = (sc_real_t)1e-7;
    cfg->dtheta_lsb_lo = (sc_real_t)(1e-7 - (double)(sc_real_t)1e-7);
    cfg->dv_lsb = (sc_real_t)1e-6;
    cfg->temp_lsb_c = SC_R(1.0) / SC_R(256.0);
    cfg->latitude_rad = SC_R(0.97302106); /* 55.75 deg */
    cfg->gravity = SC_R(9.8155);
    cfg->t_ref_c = SC_R(25.0);
    cfg->filter_period_us = 100000;
    cfg->groups = SC_GROUP_ALL;
    for (i = 0; i < NS; i++) {
        cfg->sigma0[i] = sc_state_info(i)->sigma0[grade];
        cfg->p0[i] = SC_R(0.0);
    }
    /* Levelling leaves a tilt of about bias / g: a priori well above it. */
    cfg->sigma0[SC_X_ATT + 0] = cfg->sigma0[SC_X_ATT + 1] =
        grade == SC_GRADE_NAV ? SC_R(5.0) : SC_R(30.0);
    cfg->sigma0[SC_X_ATT + 2] = SC_R(0.01); /* azimuth: defines the frame */
    cfg->gyro_arw = nz.gyro_arw;
    cfg->acc_vrw = nz.acc_vrw;
    cfg->gate_chi2 = SC_R(25.0);
    cfg->gyrocompass = grade == SC_GRADE_NAV;
    cfg->align_s = 10;
    cfg->max_bridge = 5;
    cfg->max_rate = SC_R(20.0);
    cfg->max_accel = SC_R(200.0);
    return sc_thermal_config_default(&cfg->thermal);
}

size_t sc_calib_sizeof(void)
{
    return sizeof(sc_calib_t);
}

/* Which group a parameter state belongs to (bit of SC_GROUP_*). */
static uint32_t group_of(int k)
{
    if (k < SC_X_ACC_GAMMA) { return SC_GROUP_ACC_BIAS; }
    if (k < SC_X_GYRO_BIAS) { return SC_GROUP_ACC_GAMMA; }
    if (k < SC_X_GYRO_THETA) { return SC_GROUP_GYRO_BIAS; }
    if (k < SC_X_ACC_BIAS_TC) { return SC_GROUP_GYRO_THETA; }
    if (k < SC_X_ACC_SCALE_TC) { return SC_GROUP_ACC_BIAS_TC; }
    if (k < SC_X_GYRO_BIAS_TC) { return SC_GROUP_ACC_SCALE_TC; }
    if (k < SC_X_GYRO_SCALE_TC) { return SC_GROUP_GYRO_BIAS_TC; }
    if (k < SC_X_GYRO_BIAS_TDOT) { return SC_GROUP_GYRO_SCALE_TC; }
    if (k < SC_X_END_BASE) { return SC_GROUP_GYRO_BIAS_TDOT; }
    if (k < SC_X_AFTER_LEVER) { return SC_GROUP_LEVER; }
    return SC_GROUP_GYRO_GSENS;
}

static int estimated(const sc_calib_t *c, int k)
{
    return k < SC_N_NAV || (c->cfg.groups & group_of(k)) != 0u;
}

/* ------------------------------------------------------------------ init */

SC_COLD sc_status_t sc_init(sc_calib_t *c, const sc_config_t *cfg)
{
    sc_align_cfg_t ac;
    sc_real_t var[NS];
    sc_real_t dt;
    sc_status_t st;
    int i;
    if (c == NULL || cfg == NULL) {
        return SC_E_ARG;
    }
    if (!(cfg->sample_rate_hz >= SC_R(1.0)) || !(cfg->sample_rate_hz <= SC_R(100000.0))
        || !(cfg->dtheta_lsb > SC_R(0.0)) || !(cfg->dv_lsb > SC_R(0.0))
        || !(cfg->gravity > SC_R(1.0)) || !(cfg->gravity < SC_R(20.0))
        || !(sc_fabs(cfg->latitude_rad) <= SC_R(1.5707964))
        || cfg->filter_period_us < 1000 || cfg->align_s < 1 || cfg->align_s > 3600
        || !(cfg->max_rate > SC_R(0.0)) || !(cfg->max_rate < SC_R(1e4))
        || !(cfg->max_accel > SC_R(0.0)) || !(cfg->max_accel < SC_R(1e5)) || cfg->max_bridge < 0
        || cfg->max_bridge > SC_MAX_BRIDGE || !sc_isfinite(cfg->dtheta_lsb)
        || !sc_isfinite(cfg->dv_lsb) || !sc_isfinite(cfg->temp_lsb_c)
        || !(cfg->gate_chi2 >= SC_R(0.0)) || !sc_isfinite(cfg->t_ref_c)
        || !(cfg->temp_lsb_c > SC_R(0.0))) {
        return SC_E_ARG;
    }
    for (i = 0; i < NS; i++) {
        if (!(cfg->sigma0[i] > SC_R(0.0)) || !sc_isfinite(cfg->sigma0[i])
            || !sc_isfinite(cfg->p0[i])) {
            return SC_E_ARG;
        }
    }
    (void)memset(c, 0, sizeof *c);
    c->cfg = *cfg;
    c->nis = SC_R(1.0);
    dt = SC_R(1.0) / cfg->sample_rate_hz;
    c->nominal_dt_us = (int32_t)(SC_R(1e6) * dt + SC_R(0.5));
    {
        /* plausibility limits in counts per sample, clamped to int32 */
        const sc_real_t th = cfg->max_rate * dt / cfg->dtheta_lsb;
        const sc_real_t v = cfg->max_accel * dt / cfg->dv_lsb;
        c->max_dth_counts = th < SC_R(2.1e9) ? (int32_t)th : INT32_MAX;
        c->max_dv_counts = v < SC_R(2.1e9) ? (int32_t)v : INT32_MAX;
    }
    ac.block_len = (int32_t)(cfg->sample_rate_hz / SC_R(10.0) + SC_R(0.5));
    if (ac.block_len < 1) {
        ac.block_len = 1;
    }
    ac.blocks_needed = (int32_t)((sc_real_t)cfg->align_s * cfg->sample_rate_hz
                                 / (sc_real_t)ac.block_len + SC_R(0.5));
    ac.rate_thr = SC_R(0.0087266); /* 0.5 deg/s */
    ac.g_tol = SC_R(0.05) * cfg->gravity;
    ac.jitter_thr = SC_R(0.01) * cfg->gravity;
    ac.gravity = cfg->gravity;
    ac.dtheta_lsb = cfg->dtheta_lsb;
    ac.dv_lsb = cfg->dv_lsb;
    ac.dt_s = dt;
    st = sc_align_init(&c->align, &ac);
    if (st != SC_OK) {
        return st;
    }
    {
        /* the stream's temperature LSB (imu_config_t) is the one that counts */
        sc_thermal_config_t tc = cfg->thermal;
        tc.lsb_c = cfg->temp_lsb_c;
        st = sc_thermal_init(&c->thermal, &tc);
    }
    if (st != SC_OK) {
        return st;
    }
    for (i = 0; i < NS; i++) {
        /* a group held fixed keeps a negligible variance and no columns */
        const sc_real_t s = estimated(c, i) ? cfg->sigma0[i] : cfg->sigma0[i] * SC_R(1e-6);
        var[i] = s * s;
        c->p[i] = i < SC_N_NAV ? SC_R(0.0) : cfg->p0[i];
    }
    st = sc_ud_init_diag(&c->ud, NS, var);
    if (st != SC_OK) {
        return st;
    }
    c->phase = SC_PHASE_WAIT_STATIC;
    return SC_OK;
}

/* -------------------------------------------------------------- helpers */

/* The interval sums' split: half the filter period. */
static sc_real_t acc_split(const sc_calib_t *c)
{
    return (sc_real_t)c->cfg.filter_period_us * SC_R(0.5e-6);
}

static void query_temps(sc_calib_t *c, int64_t t_us, sc_model_temps_t *t)
{
    sc_thermal_out_t o;
    int i;
    if (sc_thermal_query(&c->thermal, t_us, &o) != SC_OK) {
        /* no valid temperature yet: the reference temperature, counted */
        for (i = 0; i < 3; i++) {
            t->dT_a[i] = SC_R(0.0);
            t->dT_g[i] = SC_R(0.0);
            t->Tdot_g[i] = SC_R(0.0);
        }
        c->temps_missing = true;
        c->temps_substituted = false;
        return;
    }
    for (i = 0; i < 3; i++) {
        t->dT_a[i] = o.temp_c[i] - c->cfg.t_ref_c;
        t->dT_g[i] = o.temp_c[3 + i] - c->cfg.t_ref_c;
        t->Tdot_g[i] = o.rate_c_s[3 + i];
    }
    c->temps_missing = false;
    c->temps_substituted = o.substituted != 0u;
}

/* Compensation for the interval starting at t_us (temperatures predicted
 * to the middle of the interval). */
static sc_status_t start_interval(sc_calib_t *c, int64_t t_us)
{
    sc_status_t st;
    query_temps(c, t_us + c->cfg.filter_period_us / 2, &c->temps);
    st = sc_model_comp(c->p, &c->temps, &c->comp);
    if (st != SC_OK) {
        c->cnt.numeric_errors++;
        return st;
    }
#if SC_WITH_LEVER
    {
        /* the previous sample's rate under the new compensation */
        sc_real_t raw[3];
        int i;
        for (i = 0; i < 3; i++) {
            raw[i] = (sc_real_t)c->last_dth[i] * c->cfg.dtheta_lsb;
        }
        sc_model_comp_rate(&c->comp, raw, (sc_real_t)c->nominal_dt_us * SC_R(1e-6), c->w_prev);
        for (i = 0; i < 3; i++) {
            c->acc.w_prev[i] = c->w_prev[i];
        }
    }
#endif
    sc_model_acc_reset(&c->acc, acc_split(c));
    c->interval_start_us = t_us;
    return SC_OK;
}

/* The frame states (attitude, Earth rate) get fresh, uncorrelated a priori
 * variances; the parameters keep theirs. */
SC_COLD static sc_status_t reset_frame_states(sc_calib_t *c)
{
    sc_real_t var[SC_N_NAV];
    int i;
    for (i = 0; i < SC_N_NAV; i++) {
        var[i] = c->cfg.sigma0[i] * c->cfg.sigma0[i];
        c->x[i] = SC_R(0.0);
    }
    return sc_ud_reset_leading(&c->ud, SC_N_NAV, var);
}

SC_COLD static sc_status_t do_align(sc_calib_t *c, int64_t t_us)
{
    sc_strapdown_config_t sc;
    sc_real_t w[3], f[3], wc[3], fc[3], q[4], e[3];
    sc_comp_t comp;
    sc_model_temps_t t;
    sc_status_t st;
    int i;
    st = sc_align_means(&c->align, w, f);
    if (st != SC_OK) {
        return st;
    }
    /* compensate the means with the a priori estimates */
    query_temps(c, t_us, &t);
    st = sc_model_comp(c->p, &t, &comp);
    if (st != SC_OK) {
        return st;
    }
    for (i = 0; i < 3; i++) {
        e[i] = f[i] - comp.ba[i];
    }
    sc_mat3_mul_vec(comp.Ma, e, fc);
    for (i = 0; i < 3; i++) {
        e[i] = w[i] - comp.bg[i];
    }
    sc_mat3_mul_vec(comp.Mg, e, wc);
    st = sc_align_level(fc, wc, c->cfg.gyrocompass, q);
    if (st == SC_E_STATE && c->cfg.gyrocompass) {
        st = sc_align_level(fc, wc, 0, q); /* rate too vertical: any azimuth */
    }
    if (st != SC_OK) {
        return st;
    }
    sc.dtheta_lsb_hi = c->cfg.dtheta_lsb;
    sc.dtheta_lsb_lo = c->cfg.dtheta_lsb_lo;
    sc.dv_lsb_hi = c->cfg.dv_lsb;
    sc.dv_lsb_lo = SC_R(0.0);
    sc.latitude_rad = c->cfg.latitude_rad;
    st = sc_strapdown_init(&c->sd, &sc, q, t_us);
    if (st != SC_OK) {
        return st;
    }
    /* Earth rate the integrator applies: vertical known, horizontal from
     * the gyrocompassed azimuth (nav) or unknown (zero, mems) */
    c->u_sd[0] = SC_R(0.0);
    c->u_sd[1] = SC_EARTH_RATE_RAD_S * sc_cos(c->cfg.latitude_rad);
    c->u_sd[2] = SC_EARTH_RATE_RAD_S * sc_sin(c->cfg.latitude_rad);
    c->u_hat[0] = SC_R(0.0);
    c->u_hat[1] = c->cfg.gyrocompass ? c->u_sd[1] : SC_R(0.0);
    c->u_hat[2] = c->u_sd[2];
    st = reset_frame_states(c);
    if (st != SC_OK) {
        return st;
    }
    (void)memset(c->C_prev, 0, sizeof c->C_prev);
    sc_quat_to_dcm(q, c->C_prev);
    if (c->pending != 0) {
        /* the latched interval is dropped: what was applied at its latch
         * (the whole mean) must not be applied again */
        (void)memset(c->x, 0, sizeof c->x);
        c->cnt.late_cycles++;
    }
    c->phase = SC_PHASE_RUNNING;
    c->pending = 0;
    return start_interval(c, t_us);
}

SC_COLD static void realign(sc_calib_t *c)
{
    c->cnt.realignments++;
    c->phase = SC_PHASE_WAIT_STATIC;
    sc_align_restart(&c->align);
    sc_model_acc_reset(&c->acc, acc_split(c));
}

/* Feedback of the filter's mean at an interval boundary (see top). The
 * amount applied is the mean itself, which nothing changes until the latched
 * interval's sc_step subtracts it (no copy is kept); only a refused
 * attitude correction is remembered. */
static void apply_feedback(sc_calib_t *c)
{
    sc_real_t xr[3];
    int i;
    for (i = 0; i < 3; i++) {
        xr[i] = c->x[SC_X_ATT + i] * MRAD;
    }
    c->att_applied = 1;
    if (sc_strapdown_correct_attitude(&c->sd, xr) != SC_OK) {
        c->cnt.numeric_errors++;
        c->att_applied = 0;
    }
    c->u_hat[0] += c->x[SC_X_EARTH + 0] * DEGH;
    c->u_hat[1] += c->x[SC_X_EARTH + 1] * DEGH;
    for (i = SC_N_NAV; i < NS; i++) {
        c->p[i] += c->x[i];
    }
}

/* One sample into the running filter: compensation, strapdown, sums. */
static sc_status_t integrate(sc_calib_t *c, const int32_t dth[3], const int32_t dv[3],
                             int32_t dt_us)
{
    const sc_real_t dt = (sc_real_t)dt_us * SC_R(1e-6);
    const sc_real_t *const P = c->C_prev;
    sc_real_t raw_th[3], raw_v[3], cth[3], cv[3], du[3], v[3], v_m[3];
    sc_status_t st;
    int i;
    for (i = 0; i < 3; i++) {
        raw_th[i] = (sc_real_t)dth[i] * c->cfg.dtheta_lsb;
        raw_v[i] = (sc_real_t)dv[i] * c->cfg.dv_lsb;
        du[i] = c->u_hat[i] - c->u_sd[i];
    }
#if SC_WITH_LEVER
    sc_model_correction(&c->comp, raw_th, raw_v, dt, c->w_prev, cth, cv);
#else
    sc_model_correction(&c->comp, raw_th, raw_v, dt, NULL, cth, cv);
#endif
    /* The integrator removes u_sd; the filter's Earth rate is u_hat: the
     * difference enters as a body rate -C'^T du, C' predicted to this
     * sample's middle as C_prev (I + [dtheta x]):
     * -(I - [dtheta x]) C_prev^T du. */
    for (i = 0; i < 3; i++) {
        v[i] = P[i] * du[0] + P[3 + i] * du[1] + P[6 + i] * du[2];
    }
    cth[0] -= (v[0] - (raw_th[1] * v[2] - raw_th[2] * v[1])) * dt;
    cth[1] -= (v[1] - (raw_th[2] * v[0] - raw_th[0] * v[2])) * dt;
    cth[2] -= (v[2] - (raw_th[0] * v[1] - raw_th[1] * v[0])) * dt;
    /* C' of this sample's middle replaces C_prev; the corrected increments
     * the integrator used are left in sd.dtheta_prev and sd.dv_prev */
    st = sc_strapdown_step(&c->sd, dth, cth, dv, cv, dt_us, c->C_prev);
    if (st != SC_OK) {
        c->cnt.numeric_errors++;
        return st;
    }
    /* The scale and misalignment columns of H multiply the specific force
     * of each sample. The measured increment carries the sample's noise,
     * and that same noise is in the interval's measurement z: the filter
     * would regress z on its own noise and pull the scale factors towards
     * -1 (MEMS grade, at rest: 65 ppm/s on acc.gamma.xx, 5 % by the end of
     * the first cycle). The columns are built on the noise-free specific
     * force the computed frame implies, g C'^T e3 (what the increment is
     * without noise to within the unresolved tilt; docs/MODEL-NOTES.md). */
    for (i = 0; i < 3; i++) {
        v_m[i] = c->cfg.gravity * dt * P[6 + i];
    }
    sc_model_acc_sample(&c->acc, P, c->sd.dtheta_prev, v_m, dt);
    c->duration_s += dt;
    return SC_OK;
}

/* Closes the interval if it is long enough and the latch is free. */
static void maybe_close_interval(sc_calib_t *c, int64_t t_us)
{
    sc_strapdown_interval_t iv;
    if (t_us - c->interval_start_us < (int64_t)c->cfg.filter_period_us) {
        return;
    }
    if (c->pending != 0) {
        c->cnt.late_cycles++;
        return; /* the interval grows; nothing is lost */
    }
    if (c->acc.n >= SC_STRAPDOWN_MAX_SAMPLES - 1) {
        /* sc_step was late for a whole strapdown interval's capacity: the
         * interval is still used, the lateness is counted as a health event */
        c->cnt.numeric_errors++;
    }
    if (sc_strapdown_end_interval(&c->sd, &iv) != SC_OK) {
        c->cnt.numeric_errors++;
        realign(c);
        return;
    }
    c->acc_latched = c->acc;
    (void)sc_model_acc_finish(&c->acc_latched); /* if empty, sc_step refuses it */
    c->comp_latched = c->comp;
    c->temps_latched = c->temps;
    c->dv_ref_latched[0] = iv.dv_ref[0];
    c->dv_ref_latched[1] = iv.dv_ref[1];
    c->dv_ref_latched[2] = iv.dv_ref[2];
    c->u_hat_latched[0] = c->u_hat[0];
    c->u_hat_latched[1] = c->u_hat[1];
    c->u_hat_latched[2] = c->u_hat[2];
    c->temps_missing_latched = c->temps_missing;
    if (c->temps_missing) {
        c->cnt.no_temperature++;
    } else if (c->temps_substituted) {
        c->cnt.temp_substituted++;
    } else {
        /* every temperature measured: nothing to count */
    }
    /* apply what the filter knows now; the latched interval remembers it */
    apply_feedback(c);
    c->pending = 1;
    if (start_interval(c, t_us) != SC_OK) {
        realign(c); /* counted there (numeric_errors): the sums are not to be trusted */
    }
}

/* ---------------------------------------------------------------- intake */

static int absurd(const sc_calib_t *c, const int32_t dth[3], const int32_t dv[3])
{
    int i;
    for (i = 0; i < 3; i++) {
        if (dth[i] > c->max_dth_counts || dth[i] < -c->max_dth_counts
            || dv[i] > c->max_dv_counts || dv[i] < -c->max_dv_counts) {
            return 1;
        }
    }
    return 0;
}

/* Bridges n missing samples with the mean of the neighbours' increments
 * and inflates the attitude variance by what that may miss. */
SC_COLD static void bridge(sc_calib_t *c, int32_t n, const int32_t dth[3], const int32_t dv[3])
{
    int32_t bth[3], bv[3], k;
    sc_real_t dmax = SC_R(0.0), q;
    int i;
    for (i = 0; i < 3; i++) {
        bth[i] = (int32_t)(((int64_t)c->last_dth[i] + dth[i]) / 2);
        bv[i] = (int32_t)(((int64_t)c->last_dv[i] + dv[i]) / 2);
        q = sc_fabs((sc_real_t)dth[i] - (sc_real_t)c->last_dth[i]) * c->cfg.dtheta_lsb;
        if (q > dmax) {
            dmax = q;
        }
    }
    for (k = 0; k < n; k++) {
        if (c->phase == SC_PHASE_RUNNING) {
            if (integrate(c, bth, bv, c->nominal_dt_us) != SC_OK) {
                return;
            }
            c->last_utime_us += c->nominal_dt_us;
            maybe_close_interval(c, c->last_utime_us);
        } else {
            int ready;
            (void)sc_align_push(&c->align, bth, bv, &ready); /* SC_E_ARG only: args valid */
        }
        c->cnt.bridged++;
    }
    if (c->phase == SC_PHASE_RUNNING) {
        /* a rate change shared over the gap: error up to n * |d dtheta| / 2 */
        q = ((sc_real_t)n * (dmax + c->cfg.dtheta_lsb)) / MRAD;
        for (i = 0; i < 3; i++) {
            if (sc_ud_add_diag(&c->ud, SC_X_ATT + i, q * q) != SC_OK) {
                c->cnt.numeric_errors++;
            }
        }
    }
}

sc_status_t sc_push_imu(sc_calib_t *c, int64_t utime_us, int32_t seq,
                        const int32_t dtheta_counts[3], const int32_t dv_counts[3],
                        uint32_t status)
{
    int32_t dseq = 1, dt_us;
    int i;
    if (c == NULL || dtheta_counts == NULL || dv_counts == NULL) {
        return SC_E_ARG;
    }
    c->cnt.samples++;
    if (c->have_last) {
        dseq = (int32_t)((uint32_t)seq - (uint32_t)c->last_seq);
        if (dseq == 0) {
            c->cnt.rej_duplicate++;
            return SC_E_REJECTED;
        }
        if (dseq < 0 || utime_us <= c->last_utime_us) {
            c->cnt.rej_order++;
            if (dseq > 0) {
                c->rej_since_good++; /* its slot is rejected, not lost */
            }
            return SC_E_REJECTED;
        }
    }
    if ((status & (SC_IMU_GYRO_SAT | SC_IMU_ACC_SAT | SC_IMU_FAULT)) != 0u) {
        c->cnt.rej_status++;
        c->rej_since_good++;
        return SC_E_REJECTED; /* counted; the next good sample bridges it */
    }
    if (absurd(c, dtheta_counts, dv_counts) != 0) {
        c->cnt.rej_range++;
        c->rej_since_good++;
        return SC_E_REJECTED;
    }
    if (!c->have_last) {
        c->have_last = true;
        c->last_seq = seq;
        c->last_utime_us = utime_us;
        c->t0_us = utime_us;
        for (i = 0; i < 3; i++) {
            c->last_dth[i] = dtheta_counts[i];
            c->last_dv[i] = dv_counts[i];
        }
        /* the first sample only starts the clock: its period is unknown */
        c->cnt.used++;
        return SC_OK;
    }
    /* samples between last_seq and seq never arrived or were rejected */
    if (dseq > 1) {
        const int32_t missing = dseq - 1;
        const int64_t since = utime_us - c->last_utime_us;
        /* lost: never arrived; the rejected ones are counted as such */
        c->cnt.lost += (uint32_t)(missing > c->rej_since_good ? missing - c->rej_since_good : 0);
        if (missing <= c->cfg.max_bridge
            && since <= ((int64_t)dseq + 1) * c->nominal_dt_us) {
            bridge(c, missing, dtheta_counts, dv_counts);
        } else if (c->phase == SC_PHASE_RUNNING) {
            realign(c);
        } else {
            sc_align_restart(&c->align);
        }
    }
    /* the period of this sample: its utime step, unless that disagrees
     * with the nominal rate (stalled or jumping clock) */
    {
        const int64_t step = utime_us - c->last_utime_us;
        const int64_t expect = (int64_t)c->nominal_dt_us;
        int64_t d = step;
        if (dseq > 1) {
            d = step - ((int64_t)dseq - 1) * c->nominal_dt_us;
        }
        if (d < expect / 2 || d > expect + expect / 2) {
            c->cnt.time_anomalies++;
            d = expect;
        }
        dt_us = (int32_t)d;
    }
    c->last_seq = seq;
    c->last_utime_us = utime_us;
    c->rej_since_good = 0;
    for (i = 0; i < 3; i++) {
        c->last_dth[i] = dtheta_counts[i];
        c->last_dv[i] = dv_counts[i];
    }
    c->cnt.used++;
    if (c->phase == SC_PHASE_WAIT_STATIC) {
        int ready = 0;
        (void)sc_align_push(&c->align, dtheta_counts, dv_counts, &ready); /* SC_E_ARG only */
        if (ready != 0) {
            if (do_align(c, utime_us) != SC_OK) {
                c->cnt.numeric_errors++;
                sc_align_restart(&c->align);
            }
        }
        return SC_OK;
    }
    if (integrate(c, dtheta_counts, dv_counts, dt_us) != SC_OK) {
        realign(c);
        return SC_OK;
    }
    maybe_close_interval(c, utime_us);
    return SC_OK;
}

sc_status_t sc_push_temperature(sc_calib_t *c, int64_t utime_us, const int16_t counts[6],
                                uint32_t invalid_mask)
{
    if (c == NULL || counts == NULL) {
        return SC_E_ARG;
    }
    return sc_thermal_update(&c->thermal, utime_us, counts, invalid_mask);
}

int sc_pending(const sc_calib_t *c)
{
    return c != NULL && c->pending;
}

/* ----------------------------------------------------------- filter cycle */

static void check_health(sc_calib_t *c);

/* The latch turned the computed frame about its vertical by the azimuth
 * it applied, psi. The tilt states are the tilt as that frame sees it (H
 * has z = x x f_ref), so they turn with it: x_h <- R(-psi) x_h, in the mean
 * and in P. Without this the filter takes the known combination
 * g x_h + C' b_a as changed by psi e3 x C' b_a and learns about the tilt
 * and the horizontal accelerometer errors separately from nothing
 * (docs/MODEL-NOTES.md: with the two other MEMS changes, RMS error/sigma
 * over seeds 1-3 1.07 without, 0.88 with it). Once per cycle, about 1,300
 * instructions on the Cortex-M4F with its sincos. */
static void turn_tilt(sc_calib_t *c, sc_real_t psi)
{
    const sc_real_t cs = sc_cos(psi), sn = sc_sin(psi);
    const sc_real_t T[4] = {cs, sn, -sn, cs};
    const sc_real_t a0 = c->x[SC_X_ATT + 0], a1 = c->x[SC_X_ATT + 1];
    if (sc_ud_transform_leading(&c->ud, 2, T) == SC_OK) {
        c->x[SC_X_ATT + 0] = cs * a0 + sn * a1;
        c->x[SC_X_ATT + 1] = -sn * a0 + cs * a1;
    } else {
        c->cnt.numeric_errors++;
    }
}

/* The |f| - g component's row is the accelerometer rows projected on the
 * measured up direction, which is off the true one by df_perp / g; against
 * it the measurement carries -|df_perp|^2 / 2g, and while the tilt is
 * unresolved df_perp holds the e of release_scale_products (below; the
 * axial error of a cycle: 14 ug for the nav grade's 1.7 mg, seed 5). A constant |f| offset
 * during a rotation is, to the model, a common scale of the axes across
 * e and nothing else, so those scales take up -|e|^2 / 2g^2. When e is
 * revealed (e^, accumulated in e_rev while it is being revealed) that is
 * given back, in the mean: Gamma_ii += (|a|^2 - a_i^2) / 2g^2 for the
 * accumulated a, incrementally. During a cycle a lies along one instrument
 * axis; the formula's off-diagonal terms come only from e^ being mapped to
 * the axes as they turn at a re-mount, and are left out (with them MEMS
 * seeds 5 and 12 reach 3.2 and 3.4 sigma in acc.gamma.zy). The sum restarts
 * once what is left unrevealed is below 1 % of it. Measured, noise-free
 * nav, seeds 1-12, worst error without its a priori part: 0.88 -> 0.24
 * sigma (seed 5 acc.gamma.zz 0.88 -> 0.18; docs/MODEL-NOTES.md). */
static void release_magnitude_product(sc_calib_t *c, const sc_real_t eh[3], const sc_real_t v[3])
{
    const sc_real_t k = SC_R(1.0) / (SC_R(2.0) * c->cfg.gravity * c->cfg.gravity
                                     * sc_state_info(SC_X_ACC_GAMMA)->si_per_unit);
    sc_real_t o2 = SC_R(0.0), n2 = SC_R(0.0), left = SC_R(0.0), an[3];
    int i, m;
    for (i = 0; i < 3; i++) {
        an[i] = c->e_rev[i] + eh[i];
        o2 += c->e_rev[i] * c->e_rev[i];
        n2 += an[i] * an[i];
        left += v[i];
    }
    for (m = 0; m < 6; m++) {
        i = sc_acc_gamma_row[m];
        if (i == sc_acc_gamma_col[m] && estimated(c, SC_X_ACC_GAMMA + m) != 0) {
            c->x[SC_X_ACC_GAMMA + m] += ((n2 - an[i] * an[i]) - (o2 - c->e_rev[i] * c->e_rev[i])) * k;
        }
    }
    for (i = 0; i < 3; i++) {
        c->e_rev[i] = left < SC_R(0.01) * n2 ? SC_R(0.0) : an[i];
    }
}

/* The scale columns are built on the specific force the computed frame
 * implies, g C'^T e3 (integrate), which is off by its tilt error:
 * e = g C'^T (x x e3), instrument axes. The model leaves out the residual
 * scale error times e, dGamma e. While the tilt is unresolved (across the
 * table axis during a cycle, where it is known only together with the axial
 * accelerometer bias) e is constant in the instrument axes and so is
 * dGamma e: the accelerometer bias states take it up, B = b + dGamma e. When
 * the tilt gets resolved, here by the tilt change dx of this cycle's
 * updates, the e that was there is revealed, e^ = g C'^T (dx x e3), and
 * b = B - dGamma e^ is a known linear change of the bias states
 * (sc_ud_shear, exact: the bias estimates then follow the scale estimates as
 * those improve). What is left, dGamma (e - e^), is released as a one-time
 * random walk of the variance the bias states took up, sum_j var(dGamma_ij)
 * times the drop in E[e_j^2]: the term is a product of two errors, and e^
 * is mapped to the instrument axes as they are when it is revealed, during a
 * re-mount not as they were while it was taken up (docs/MODEL-NOTES.md:
 * MEMS, 12 seeds, worst error 7.6 -> 2.95 sigma; the shear alone 2.99, the
 * variance alone 4.1). The nav grade's terms are smaller but so are its
 * bias sigmas (golden seed 5: acc.bias.z error 1.63 -> 0.81 ug, sigma 1.09
 * -> 1.14 ug). Cost, with release_magnitude_product (called from here, on
 * the same revealed e): 4,100 instructions per filter cycle on the
 * Cortex-M4F (make target-bench: 76,553 -> 80,602). Not inlined: its frame
 * would sit on sc_step's deepest path (to the Bierman update). */
static SC_NOINLINE void release_scale_products(sc_calib_t *c, const sc_real_t dx[2])
{
    const sc_model_acc_t *const a = &c->acc_latched;
    const sc_real_t gm = c->cfg.gravity * MRAD; /* m/s^2 per mrad of tilt */
    const sc_real_t kg = sc_state_info(SC_X_ACC_GAMMA)->si_per_unit
                         / sc_state_info(SC_X_ACC_BIAS)->si_per_unit;
    const sc_real_t x0 = c->x[SC_X_ATT], x1 = c->x[SC_X_ATT + 1];
    sc_real_t Pt[4], v[3], eh[3], q[3] = {SC_R(0.0), SC_R(0.0), SC_R(0.0)};
    int i, m;
    if (!(a->T > SC_R(0.0)) || sc_ud_cov_leading(&c->ud, 2, Pt) != SC_OK) {
        return;
    }
    for (i = 0; i < 3; i++) {
        /* column i of the interval's mean C', horizontal rows */
        const sc_real_t c0 = a->G0[i] / a->T, c1 = a->G0[3 + i] / a->T;
        eh[i] = gm * (c0 * dx[1] - c1 * dx[0]);
        /* E[e_i^2] left after the feedback (x: the part not yet applied) */
        v[i] = gm * gm * (c0 * c0 * (Pt[3] + x1 * x1) - SC_R(2.0) * c0 * c1 * (Pt[1] + x0 * x1)
                          + c1 * c1 * (Pt[0] + x0 * x0));
    }
    for (m = 0; m < 6; m++) {
        const int r = SC_X_ACC_BIAS + sc_acc_gamma_row[m], k = SC_X_ACC_GAMMA + m, j = sc_acc_gamma_col[m];
        const sc_real_t drop = c->e_unres[j] - v[j];
        sc_real_t pg;
        if (!estimated(c, r) || !estimated(c, k)) {
            continue;
        }
        if (sc_ud_shear(&c->ud, c->x, r, k, -eh[j] * kg) != SC_OK) {
            c->cnt.numeric_errors++;
        }
        if (drop > SC_R(0.0) && sc_ud_variance(&c->ud, k, &pg) == SC_OK) {
            q[sc_acc_gamma_row[m]] += (pg + c->x[k] * c->x[k]) * kg * kg * drop;
        }
    }
    release_magnitude_product(c, eh, v);
    for (i = 0; i < 3; i++) {
        c->e_unres[i] = v[i];
        /* below a quarter of the precision of the state's D, d + q == d:
         * nothing to do (most cycles once the tilt is resolved) */
        if (q[i] > SC_R(0.25) * SC_REAL_EPS * c->ud.d[SC_X_ACC_BIAS + i]
            && sc_ud_add_diag(&c->ud, SC_X_ACC_BIAS + i, q[i]) != SC_OK) {
            c->cnt.numeric_errors++;
        }
    }
}

/* The horizontal Earth rate's magnitude is known, U = Omega cos(phi); only
 * its direction (the azimuth) is not. The two Earth-rate states keep the
 * error model linear whatever the azimuth (docs/MODEL-NOTES.md), but alone
 * they drop that fact, and with it the gyro bias along the horizontal Earth
 * rate whenever a cycle's table axis leaves it unmodulated (issue 15: on the
 * nav chamber plan of three 8-turn cycles the gyro.bias sigmas were 1.20-
 * 1.39x those of MODEL.md's model with the azimuth linearised;
 * tools/covan/covan_ref). So the magnitude is used as a scalar measurement
 * of the Earth-rate states along the direction n of u^ (the applied
 * estimate; the part not yet applied, x_e, is one cycle's update):
 * |u^ + du| = U linearised at u^: z = U - |u^|, h = n on (earth.e, earth.n)
 * (innovation z - n.x_e). Its error is the second-order term q = du_p^2 / 2U
 * of the error across n, p; its variance is taken as E[q^2] = 3 var_p^2 / 4U^2
 * plus a floor (1e-3 deg/h)^2. It is used only when
 *  - E[q] = var_p / 2U < 1e-3 of the a priori gyro.bias.x sigma (1e-3 deg/h
 *    nav): a biased constraint would shift the correlated gyro biases for
 *    good, whatever later uses do to du (MODEL.md's heading trap; with only
 *    a relative test the first use came right after gyrocompassing, var_p
 *    ~ (1 deg/h)^2, and test_calib's heading seeds went from 2.5 to 6.7
 *    sigma), and
 *  - var_n > 4 r: it then cuts the variance along n at least 4x; r is
 *    reduced to r var_n / (var_n - r), so that the posterior variance along n
 *    is r, not less (a later, sharper use relinearises and does not count
 *    the same constraint twice).
 * Measured: used 1-2 times in nav runs (first after the first re-mount), 3-5
 * in MEMS runs, innovations within 1.3 sigma; a frame reset restarts it with
 * the Earth-rate states. Cost:
 * the 2 x 2 block of the Earth-rate states from the factors (3 (n - 5)
 * multiply-adds) every cycle, a Bierman update when used; stack: sc_step's
 * deepest path (to the Bierman update) grows by this frame only (no n-vector:
 * h lives in the time update's workspace). */
#define SC_EARTH_MAG_GAIN SC_R(4.0)
#define SC_EARTH_MAG_FLOOR SC_R(1e-3) /* deg/h */
#define SC_EARTH_MAG_BIAS SC_R(1e-3)  /* E[q] / a priori gyro.bias.x sigma */
static SC_NOINLINE void use_earth_magnitude(sc_calib_t *c)
{
    const int e = SC_X_EARTH;
    const sc_real_t si = sc_state_info(SC_X_EARTH)->si_per_unit;
    const sc_real_t U = c->u_sd[1] / si; /* Omega cos(phi), deg/h */
    const sc_real_t v0 = c->u_hat[0] / si, v1 = c->u_hat[1] / si;
    const sc_real_t vn = sc_sqrt(v0 * v0 + v1 * v1);
    /* h: the time update's scratch (garbage after it, unused until the next
     * cycle's), so that no n-vector sits on sc_step's deepest stack path */
    sc_real_t *const h = c->ws.top;
    sc_real_t pee, pen, pnn, n0, n1, var_n, var_p, r, nu = SC_R(0.0), s = SC_R(1.0);
    int j;
    if (!(vn > SC_R(0.5) * U) || !estimated(c, SC_X_GYRO_BIAS)) {
        return;
    }
    /* P of states e, e + 1 from P = U D U^T */
    pee = c->ud.d[e] + c->ud.u[SC_UD_IDX(e, e + 1)] * c->ud.u[SC_UD_IDX(e, e + 1)] * c->ud.d[e + 1];
    pen = c->ud.u[SC_UD_IDX(e, e + 1)] * c->ud.d[e + 1];
    pnn = c->ud.d[e + 1];
    for (j = e + 2; j < NS; j++) {
        const sc_real_t a = c->ud.u[SC_UD_IDX(e, j)], b = c->ud.u[SC_UD_IDX(e + 1, j)];
        pee += a * a * c->ud.d[j];
        pen += a * b * c->ud.d[j];
        pnn += b * b * c->ud.d[j];
    }
    n0 = v0 / vn;
    n1 = v1 / vn;
    var_n = n0 * n0 * pee + SC_R(2.0) * n0 * n1 * pen + n1 * n1 * pnn;
    var_p = n1 * n1 * pee - SC_R(2.0) * n0 * n1 * pen + n0 * n0 * pnn;
    r = SC_R(0.75) * var_p * var_p / (U * U) + SC_EARTH_MAG_FLOOR * SC_EARTH_MAG_FLOOR;
    /* E[q] = var_p / 2U must be negligible in absolute terms: a biased
     * constraint shifts the correlated gyro biases for good, whatever
     * later, sharper uses do to du itself */
    if (!(var_p < SC_R(2.0) * U * SC_EARTH_MAG_BIAS * c->cfg.sigma0[SC_X_GYRO_BIAS])
        || !(var_n > SC_EARTH_MAG_GAIN * r)) {
        return;
    }
    /* only the information not yet there: the posterior variance along n is
     * r itself, not (1/var_n + 1/r)^-1 (a re-application must not count
     * the same constraint twice) */
    r = r * var_n / (var_n - r);
    for (j = 0; j < NS; j++) {
        h[j] = SC_R(0.0);
    }
    h[e] = n0;
    h[e + 1] = n1;
    if (sc_ud_bierman_update(&c->ud, c->x, h, U - vn, r,
                             c->cfg.gate_chi2, &nu, &s) == SC_E_REJECTED) {
        c->cnt.meas_rejected++; /* the estimate contradicts a known constant */
    }
}

sc_status_t sc_step(sc_calib_t *c)
{
    sc_model_env_t env;
    sc_model_rows_t *o;
    sc_real_t xa[3], x_applied[NS], dx[2];
    sc_real_t r_mag = SC_R(0.0);
    sc_status_t st;
    int i, k, nmeas;
    if (c == NULL) {
        return SC_E_ARG;
    }
    if (!c->pending) {
        return SC_OK;
    }
    c->pending = 0;
    for (i = 0; i < NS; i++) {
        x_applied[i] = c->x[i]; /* applied when the interval was latched */
    }
    o = &c->rows;
    env.gravity = c->cfg.gravity;
    env.u_hat[0] = c->u_hat_latched[0];
    env.u_hat[1] = c->u_hat_latched[1];
    env.u_hat[2] = c->u_hat_latched[2];
    env.gyro_arw = c->cfg.gyro_arw;
    env.acc_vrw = c->cfg.acc_vrw;
    env.dv_lsb = c->cfg.dv_lsb;
    st = sc_model_build(&c->acc_latched, &c->comp_latched, &c->temps_latched, &env,
                        c->dv_ref_latched, o);
    if (st != SC_OK) {
        c->cnt.numeric_errors++;
        return st;
    }
    /* groups held fixed have no columns */
    for (k = c->cfg.groups == SC_GROUP_ALL ? NS : SC_N_NAV; k < NS; k++) {
        if (!estimated(c, k)) {
            for (i = 0; i < 3; i++) {
                o->phi_top[i * NS + k] = SC_R(0.0);
                o->H[i * NS + k] = SC_R(0.0);
            }
        }
    }
    /* mean: x_att <- A x_att + B x_rest (relative to the latched estimates) */
    for (i = 0; i < 3; i++) {
        sc_real_t s = SC_R(0.0);
        for (k = 0; k < NS; k++) {
            s += o->phi_top[i * NS + k] * c->x[k];
        }
        xa[i] = s;
    }
    for (i = 0; i < 3; i++) {
        c->x[i] = xa[i];
    }
    {
        const sc_real_t q[3] = {o->q_att_mrad2, o->q_att_mrad2, o->q_att_mrad2};
        const sc_real_t Ga[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
        st = sc_ud_time_update_structured(&c->ud, 3, o->phi_top, 3, Ga, q, &c->ws);
        if (st != SC_OK) {
            c->cnt.numeric_errors++;
            return st;
        }
    }
    /* The third component, |f| - g, has a second-order term |df_perp|^2 / 2g
     * in the accelerometer error across gravity. While the tilt is known
     * only together with the horizontal accelerometer errors (at rest, or
     * about the table axis during a cycle), that error is as uncertain as
     * g times the tilt, and the term reaches 0.1 mg for the MEMS grade: a
     * bias shared by every measurement, which no noise inflation can
     * represent. So the component is deferred while its expected size,
     * g tr(P_tilt) / 2, exceeds 0.3 of the noise; the same information
     * comes back whenever the axes are vertical again. */
    {
        sc_real_t Pt[4];
        const sc_real_t k2 = SC_R(0.5) * c->cfg.gravity * MRAD * MRAD
                             / sc_state_info(SC_X_ACC_BIAS)->si_per_unit;
        nmeas = 3;
        r_mag = o->r_mg2;
        if (sc_ud_cov_leading(&c->ud, 2, Pt) == SC_OK) {
            const sc_real_t x0 = c->x[0], x1 = c->x[1];
            const sc_real_t e2 = k2 * (x0 * x0 + x1 * x1 + Pt[0] + Pt[3]);
            /* When used, the same term is still a bias shared by the
             * measurements of a whole cycle (the error along the table
             * axis stays unresolved until the axis changes): its spread,
             * var(q) = k2^2 (2 tr(Pt^2) + 4 x^T Pt x) for q = g |x_h|^2 / 2,
             * enters R as if spread over SC_MAG_SHARED_S of measurements,
             * so that no cycle can learn more from the magnitude than
             * that bias allows (docs/MODEL-NOTES.md). */
            const sc_real_t vq = k2 * k2
                * (SC_R(2.0) * (Pt[0] * Pt[0] + SC_R(2.0) * Pt[1] * Pt[1] + Pt[3] * Pt[3])
                   + SC_R(4.0) * (x0 * (Pt[0] * x0 + Pt[1] * x1) + x1 * (Pt[2] * x0 + Pt[3] * x1)));
            r_mag = o->r_mg2 + SC_MAG_SHARED_S / c->acc_latched.T * vq;
            o->r3_mg2 = r_mag;
            if (e2 * e2 > SC_R(0.09) * o->r_mg2) {
                nmeas = 2;
                c->cnt.meas_deferred++;
            }
        }
    }
    if (c->temps_missing_latched) {
        /* without a valid temperature and rate the temperature terms cannot
         * be modelled: the interval only propagates (counted at the latch as
         * no_temperature), so no estimate is taken from it */
        nmeas = 0;
    }
    dx[0] = c->x[SC_X_ATT];
    dx[1] = c->x[SC_X_ATT + 1];
    for (i = 0; i < nmeas; i++) {
        sc_real_t nu = SC_R(0.0), s = SC_R(1.0);
        st = sc_ud_bierman_update(&c->ud, c->x, &o->H[i * NS], o->z[i],
                                  i == 2 ? r_mag : o->r_mg2, c->cfg.gate_chi2, &nu, &s);
        if (st == SC_OK) {
            c->cnt.meas_used++;
        } else if (st == SC_E_REJECTED) {
            c->cnt.meas_rejected++;
        } else {
            c->cnt.numeric_errors++;
            continue;
        }
        {
            sc_real_t q = nu * nu / s;
            if (!(q < (sc_real_t)SC_HEALTH_NIS_CLIP)) {
                q = (sc_real_t)SC_HEALTH_NIS_CLIP;
            }
            c->nis += (q - c->nis) * (SC_R(1.0) / (sc_real_t)SC_HEALTH_NIS_WINDOW);
            if (i < 2) {
                sc_real_t e = nu / sc_sqrt(s);
                e = e > SC_R(10.0) ? SC_R(10.0) : (e < SC_R(-10.0) ? SC_R(-10.0) : e);
                c->nu_mean[i] += (e - c->nu_mean[i]) * (SC_R(1.0) / (sc_real_t)SC_HEALTH_MEAN_WINDOW);
            }
        }
    }
    dx[0] = c->x[SC_X_ATT] - dx[0]; /* what this cycle's updates moved the tilt */
    dx[1] = c->x[SC_X_ATT + 1] - dx[1];
    /* now relative to what was applied at the latch */
    for (i = 0; i < NS; i++) {
        if (i >= 3 || c->att_applied) {
            c->x[i] -= x_applied[i];
        }
    }
    if (nmeas > 0) {
        release_scale_products(c, dx);
    }
    if (c->att_applied != 0 && x_applied[SC_X_ATT + 2] != SC_R(0.0)) {
        turn_tilt(c, x_applied[SC_X_ATT + 2] * MRAD);
    }
    if (nmeas > 0) {
        use_earth_magnitude(c);
    }
    check_health(c);
    c->cnt.cycles++;
    return SC_OK;
}

/* Divergence detection and recovery, after every cycle's updates.
 * - A D element not finite and > 0 (cannot happen through the U-D
 *   operations; a safety net against corrupted memory): it restarts from
 *   its a priori variance.
 * - Innovations too large for the covariance (mean nu^2/s above
 *   SC_HEALTH_NIS_MAX over its window; a filter that gates itself out
 *   shows here too, every gated term adding at least gate / window):
 *   P <- k P, k that mean (at least 2, at most 100): all D scaled, exact in
 *   U-D form, correlations kept. The statistic restarts at 1, so the next
 *   re-inflation needs a window of new evidence.
 * - Innovations biased (the running means of the normalised horizontal
 *   innovations longer than SC_HEALTH_MEAN_MAX: the estimates lag
 *   something the model does not have, e.g. a bias jump, or a
 *   linearisation that no longer holds): counted in innov_biased and
 *   reported as SC_HEALTH_INCONSISTENT; the means restart at 0.
 * - An attitude error estimate beyond SC_HEALTH_ATT_MAX_MRAD: the frame
 *   states restart from their a priori variances (the parameters keep
 *   theirs), as after a re-mount.
 * Each is counted in reinflations; sc_get_result reports the health. */
SC_COLD static void check_health(sc_calib_t *c)
{
    const uint32_t nmeas = c->cnt.meas_used + c->cnt.meas_rejected;
    int i, bad = 0;
    for (i = 0; i < NS; i++) {
        if (!(c->ud.d[i] > SC_R(0.0)) || !sc_isfinite(c->ud.d[i])) {
            c->ud.d[i] = c->cfg.sigma0[i] * c->cfg.sigma0[i];
            bad = 1;
        }
    }
    if (bad != 0) {
        c->cnt.numeric_errors++;
        c->cnt.reinflations++;
        c->meas_at_reinflation = nmeas;
    }
    {
        const sc_real_t m2 = c->nu_mean[0] * c->nu_mean[0] + c->nu_mean[1] * c->nu_mean[1];
        const sc_real_t mmax = (sc_real_t)SC_HEALTH_MEAN_MAX;
        sc_real_t k = SC_R(0.0);
        if (c->nis > (sc_real_t)SC_HEALTH_NIS_MAX) {
            k = c->nis;
        }
        if (m2 > mmax * mmax) {
            /* biased innovations: the estimates lag something the model
             * does not have. Reported, not acted on: re-inflating then
             * helped some cases (a gyro bias jump) and made others worse
             * (an imperfect lever-arm model during a re-mount: 2.6 -> 6.3
             * sigma), docs/RELIABILITY.md 4a */
            c->cnt.innov_biased++;
            c->nu_mean[0] = SC_R(0.0);
            c->nu_mean[1] = SC_R(0.0);
        }
        if (k > SC_R(0.0)) {
            k = k < SC_R(2.0) ? SC_R(2.0) : (k > SC_R(100.0) ? SC_R(100.0) : k);
            for (i = 0; i < NS; i++) {
                c->ud.d[i] *= k;
            }
            c->nis = SC_R(1.0);
            c->nu_mean[0] = SC_R(0.0);
            c->nu_mean[1] = SC_R(0.0);
            c->cnt.reinflations++;
            c->meas_at_reinflation = nmeas;
        }
    }
    {
        const sc_real_t a2 = c->x[SC_X_ATT] * c->x[SC_X_ATT] + c->x[SC_X_ATT + 1] * c->x[SC_X_ATT + 1]
                             + c->x[SC_X_ATT + 2] * c->x[SC_X_ATT + 2];
        if (!(a2 < (sc_real_t)SC_HEALTH_ATT_MAX_MRAD * (sc_real_t)SC_HEALTH_ATT_MAX_MRAD)) {
            if (reset_frame_states(c) != SC_OK) {
                c->cnt.numeric_errors++;
            }
            c->cnt.reinflations++;
            c->meas_at_reinflation = nmeas;
        }
    }
}

/* --------------------------------------------------------------- results */

SC_COLD sc_status_t sc_get_result(const sc_calib_t *c, sc_result_t *r)
{
    sc_real_t var[NS];
    sc_status_t st;
    int i;
    if (c == NULL || r == NULL) {
        return SC_E_ARG;
    }
    (void)memset(r, 0, sizeof *r);
    st = sc_ud_variances(&c->ud, var);
    if (st != SC_OK) {
        return st;
    }
    r->phase = c->phase;
    r->n = SC_N_PARAMS;
    for (i = 0; i < SC_N_PARAMS; i++) {
        const int k = SC_N_NAV + i;
        const sc_state_info_t *inf = sc_state_info(k);
        r->value[i] = (c->p[k] + c->x[k]) * inf->si_per_unit;
        r->sigma[i] = sc_sqrt(var[k]) * inf->si_per_unit;
        r->sigma0[i] = c->cfg.sigma0[k] * inf->si_per_unit;
        r->name[i] = inf->name;
        r->unit[i] = inf->si_unit;
    }
    for (i = 0; i < 3; i++) {
        r->att_sigma_rad[i] = sc_sqrt(var[SC_X_ATT + i]) * MRAD;
    }
    for (i = 0; i < 2; i++) {
        r->earth_h[i] = c->u_hat[i] + c->x[SC_X_EARTH + i] * DEGH;
        r->earth_sigma[i] = sc_sqrt(var[SC_X_EARTH + i]) * DEGH;
    }
    r->t_ref_c = c->cfg.t_ref_c;
    r->duration_s = c->duration_s;
    r->counters = c->cnt;
    r->nis = c->nis;
    if (c->cnt.reinflations > (uint32_t)SC_HEALTH_MAX_REINFLATIONS) {
        r->health = SC_HEALTH_DIVERGED;
    } else if (c->cnt.innov_biased > 0u) {
        r->health = SC_HEALTH_INCONSISTENT;
    } else if (c->cnt.reinflations > 0u
               && c->cnt.meas_used + c->cnt.meas_rejected - c->meas_at_reinflation
                      < (uint32_t)SC_HEALTH_NIS_WINDOW) {
        r->health = SC_HEALTH_RECOVERING;
    } else {
        r->health = SC_HEALTH_OK;
    }
    return sc_thermal_get_stats(&c->thermal, &r->thermal);
}

SC_COLD const char *sc_health_str(sc_health_t h)
{
    switch (h) {
    case SC_HEALTH_OK:
        return "ok";
    case SC_HEALTH_RECOVERING:
        return "recovering";
    case SC_HEALTH_DIVERGED:
        return "diverged";
    case SC_HEALTH_INCONSISTENT:
        return "inconsistent";
    default:
        return "unknown";
    }
}

SC_COLD sc_status_t sc_coeffs_from_calib(const sc_calib_t *c, sc_coeffs_t *out)
{
    int i;
    if (c == NULL || out == NULL) {
        return SC_E_ARG;
    }
    for (i = 0; i < NS; i++) {
        out->p[i] = i < SC_N_NAV ? SC_R(0.0) : c->p[i] + c->x[i];
    }
    out->t_ref_c = c->cfg.t_ref_c;
    return SC_OK;
}

sc_status_t sc_compensate(const sc_coeffs_t *k, const sc_real_t dtheta_lsb,
                          const sc_real_t dv_lsb, const int32_t dtheta_counts[3],
                          const int32_t dv_counts[3], sc_real_t dt_s,
                          const sc_real_t temp_c[6], const sc_real_t temp_rate_c_s[6],
                          sc_real_t dtheta_out[3], sc_real_t dv_out[3])
{
    sc_model_temps_t t;
    sc_comp_t comp;
    sc_real_t rth[3], rv[3], cth[3], cv[3];
    sc_status_t st;
    int i;
    if (k == NULL || dtheta_counts == NULL || dv_counts == NULL || temp_c == NULL
        || temp_rate_c_s == NULL || dtheta_out == NULL || dv_out == NULL) {
        return SC_E_ARG;
    }
    if (!(dt_s > SC_R(0.0)) || !sc_isfinite(dt_s)) {
        return SC_E_ARG;
    }
    for (i = 0; i < 3; i++) {
        t.dT_a[i] = temp_c[i] - k->t_ref_c;
        t.dT_g[i] = temp_c[3 + i] - k->t_ref_c;
        t.Tdot_g[i] = temp_rate_c_s[3 + i];
        rth[i] = (sc_real_t)dtheta_counts[i] * dtheta_lsb;
        rv[i] = (sc_real_t)dv_counts[i] * dv_lsb;
    }
    st = sc_model_comp(k->p, &t, &comp);
    if (st != SC_OK) {
        return st;
    }
    sc_model_correction(&comp, rth, rv, dt_s, NULL, cth, cv);
    for (i = 0; i < 3; i++) {
        dtheta_out[i] = rth[i] + cth[i];
        dv_out[i] = rv[i] + cv[i];
    }
    return SC_OK;
}

/* ------------------------------------------------------------ checkpoint */

typedef struct {
    uint32_t magic, version, size, build, crc;
} ck_header_t;

#define CK_BUILD ((uint32_t)(SC_REAL_DOUBLE) | ((uint32_t)SC_N_STATES << 8))

/* A checkpoint whose CRC is right must still describe a healthy filter:
 * right dimension, known phase and flags, D positive and finite, estimates
 * finite (a record written by a broken or foreign build is refused). The
 * buffer may be unaligned for sc_calib_t: fields are read with memcpy. */
SC_COLD static int checkpoint_sane(const sc_calib_t *p)
{
    const uint8_t *b = (const uint8_t *)(const void *)p;
    sc_real_t v;
    int32_t i32;
    int n, i;
    (void)memcpy(&n, b + offsetof(sc_calib_t, ud) + offsetof(sc_ud_t, n), sizeof n);
    if (n != SC_N_STATES) {
        return 0;
    }
    (void)memcpy(&i32, b + offsetof(sc_calib_t, pending), sizeof i32);
    if (i32 != 0 && i32 != 1) {
        return 0;
    }
    {
        sc_phase_t ph;
        (void)memcpy(&ph, b + offsetof(sc_calib_t, phase), sizeof ph);
        if (ph != SC_PHASE_WAIT_STATIC && ph != SC_PHASE_RUNNING) {
            return 0;
        }
    }
    for (i = 0; i < SC_N_STATES; i++) {
        (void)memcpy(&v, b + offsetof(sc_calib_t, ud) + offsetof(sc_ud_t, d) + (size_t)i * sizeof v,
               sizeof v);
        if (!sc_isfinite(v) || !(v > SC_R(0.0))) {
            return 0;
        }
        (void)memcpy(&v, b + offsetof(sc_calib_t, p) + (size_t)i * sizeof v, sizeof v);
        if (!sc_isfinite(v)) {
            return 0;
        }
        (void)memcpy(&v, b + offsetof(sc_calib_t, x) + (size_t)i * sizeof v, sizeof v);
        if (!sc_isfinite(v)) {
            return 0;
        }
    }
    (void)memcpy(&v, b + offsetof(sc_calib_t, nis), sizeof v);
    if (!sc_isfinite(v) || !(v >= SC_R(0.0))) {
        return 0;
    }
    for (i = 0; i < 2; i++) {
        (void)memcpy(&v, b + offsetof(sc_calib_t, nu_mean) + (size_t)i * sizeof v, sizeof v);
        if (!sc_isfinite(v)) {
            return 0;
        }
    }
    return 1;
}

size_t sc_checkpoint_size(void)
{
    return sizeof(ck_header_t) + sizeof(sc_calib_t);
}

SC_COLD sc_status_t sc_checkpoint_save(const sc_calib_t *c, uint8_t *buf, size_t cap, size_t *len)
{
    ck_header_t h;
    if (c == NULL || buf == NULL || cap < sc_checkpoint_size()) {
        return SC_E_ARG;
    }
    h.magic = SC_CHECKPOINT_MAGIC;
    h.version = SC_CHECKPOINT_VERSION;
    h.size = (uint32_t)sizeof(sc_calib_t);
    h.build = CK_BUILD;
    h.crc = 0u;
    h.crc = ~sc_crc32_update(sc_crc32_update(0xFFFFFFFFu, (const uint8_t *)&h, sizeof h),
                          (const uint8_t *)c, sizeof *c);
    (void)memcpy(buf, &h, sizeof h);
    (void)memcpy(buf + sizeof h, c, sizeof *c);
    if (len != NULL) {
        *len = sc_checkpoint_size();
    }
    return SC_OK;
}

SC_COLD sc_status_t sc_checkpoint_load(sc_calib_t *c, const uint8_t *buf, size_t len)
{
    ck_header_t h;
    uint32_t crc, want;
    if (c == NULL || buf == NULL) {
        return SC_E_ARG;
    }
    if (len != sc_checkpoint_size()) {
        return SC_E_FORMAT;
    }
    (void)memcpy(&h, buf, sizeof h);
    if (h.magic != SC_CHECKPOINT_MAGIC || h.version != SC_CHECKPOINT_VERSION
        || h.size != (uint32_t)sizeof(sc_calib_t) || h.build != CK_BUILD) {
        return SC_E_FORMAT;
    }
    want = h.crc;
    h.crc = 0u;
    crc = ~sc_crc32_update(sc_crc32_update(0xFFFFFFFFu, (const uint8_t *)&h, sizeof h),
                        buf + sizeof h, sizeof(sc_calib_t));
    if (crc != want) {
        return SC_E_CRC;
    }
    if (!checkpoint_sane((const sc_calib_t *)(const void *)(buf + sizeof h))) {
        return SC_E_FORMAT; /* intact but not a state this library could be in */
    }
    (void)memcpy(c, buf + sizeof h, sizeof *c);
    return SC_OK;
}

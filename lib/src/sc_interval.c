/* sc_interval.c - alignment and the strapdown interval (sc_interval.h). */
#include <string.h>
#include "sc_interval.h"
#include "sc_align.h"
#include "sc_cycle.h"
#include "sc_math.h"
#include "sc_attr.h"

/* The interval sums' split: half the filter period. */
static sc_real_t acc_split(const sc_instance_t *c)
{
    return (sc_real_t)c->cfg.filter_period_us * SC_R(0.5e-6);
}

SC_SMALL static void query_temps(sc_instance_t *c, int64_t t_us, sc_model_temps_t *t)
{
    sc_thermal_out_t o;
    int i;
    if (sc_thermal_query(&c->thermal, t_us, &o) != SC_OK) {
        /* no valid temperature: the reference temperature, counted. With no
         * sensor at all (no channel ever valid, or every channel stuck: a
         * unit without one sends a constant) the temperature terms' columns
         * vanish at dT = 0, dT/dt = 0, so those groups keep their a priori
         * and everything else is measured; a sensor that was there and is
         * lost leaves terms that cannot be modelled: propagate only. */
        for (i = 0; i < 3; i++) {
            t->dT_a[i] = SC_R(0.0);
            t->dT_g[i] = SC_R(0.0);
            t->Tdot_g[i] = SC_R(0.0);
        }
        c->temps_absent = o.ever == 0u || o.stuck == (uint8_t)SC_THERMAL_ALL_MASK;
        c->temps_missing = !c->temps_absent;
        c->temps_substituted = false;
        return;
    }
    c->temps_absent = false;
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
SC_SMALL static sc_status_t start_interval(sc_instance_t *c, int64_t t_us)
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
            raw[i] = (sc_real_t)c->in.last_dth[i] * c->cfg.dtheta_lsb;
        }
        sc_model_comp_rate(&c->comp, raw, (sc_real_t)c->in.nominal_dt_us * SC_R(1e-6), c->w_prev);
        for (i = 0; i < 3; i++) {
            c->acc.w_prev[i] = c->w_prev[i];
        }
    }
#endif
    sc_model_acc_reset(&c->acc, acc_split(c));
    c->interval_start_us = t_us;
    return SC_OK;
}

SC_COLD sc_status_t sc_interval_align(sc_instance_t *c, int64_t t_us)
{
    sc_strapdown_config_t sc;
    sc_real_t w[3], f[3], wc[3], fc[3], q[4], e[3];
    sc_comp_t comp;
    sc_model_temps_t t;
    sc_status_t st;
    int i;
    st = sc_rest_means(&c->rest, &c->cfg, w, f);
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
    st = sc_cycle_reset_frame(c);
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

SC_COLD void sc_interval_realign(sc_instance_t *c)
{
    c->cnt.realignments++;
    c->phase = SC_PHASE_WAIT_STATIC;
    sc_rest_restart(&c->rest);
    sc_model_acc_reset(&c->acc, acc_split(c));
}

/* Feedback of the filter's mean at an interval boundary (see top). The
 * amount applied is the mean itself, which nothing changes until the latched
 * interval's sc_step subtracts it (no copy is kept); only a refused
 * attitude correction is remembered. */
SC_SMALL static void apply_feedback(sc_instance_t *c)
{
    sc_real_t xr[3];
    int i;
    for (i = 0; i < 3; i++) {
        xr[i] = c->x[SC_X_ATT + i] * SC_MRAD;
    }
    c->att_applied = 1;
    if (sc_strapdown_correct_attitude(&c->sd, xr) != SC_OK) {
        c->cnt.numeric_errors++;
        c->att_applied = 0;
    }
    c->u_hat[0] += c->x[SC_X_EARTH + 0] * SC_DEGH;
    c->u_hat[1] += c->x[SC_X_EARTH + 1] * SC_DEGH;
    for (i = SC_N_NAV; i < SC_N_STATES; i++) {
        c->p[i] += c->x[i];
    }
}

/* One sample into the running filter: compensation, strapdown, sums. */
SC_SMALL sc_status_t sc_interval_integrate(sc_instance_t *c, const int32_t dth[3], const int32_t dv[3],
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
     * -1. The columns are built on the noise-free specific
     * force the computed frame implies, g C'^T e3 (what the increment is
     * without noise to within the unresolved tilt; docs/MODEL-NOTES.md). */
    for (i = 0; i < 3; i++) {
        v_m[i] = c->cfg.gravity * dt * P[6 + i];
    }
    sc_model_acc_sample(&c->acc, P, c->sd.dtheta_prev, v_m, dt);
    c->duration_s += dt;
    if (c->cfg.motion == SC_MOTION_HAND) {
        int ready;
        (void)sc_rest_push(&c->rest, &c->cfg, dth, dv, &ready); /* SC_E_ARG only: args valid */
    }
    return SC_OK;
}

SC_SMALL void sc_interval_close(sc_instance_t *c, int64_t t_us)
{
    sc_strapdown_interval_t iv;
    if (c->pending != 0) {
        c->cnt.late_cycles++;
        return; /* the interval grows; nothing is lost */
    }
    if (c->acc.n >= SC_STRAPDOWN_MAX_SAMPLES - 1) {
        /* sc_step was late for a whole strapdown interval's capacity: the
         * interval is still used, the lateness counted */
        c->cnt.late_cycles++;
    }
    if (sc_strapdown_end_interval(&c->sd, &iv) != SC_OK) {
        c->cnt.numeric_errors++;
        sc_interval_realign(c);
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
    /* moved by a hand: measured only where the model holds (at rest, or
     * turning steadily on a table) */
    c->moving_latched = c->cfg.motion == SC_MOTION_HAND
                        && sc_rest_measurable(&c->rest, &c->cfg, c->acc_latched.n) == 0;
    if (c->moving_latched != 0u) {
        c->cnt.moving++;
    }
    if (c->temps_missing || c->temps_absent) {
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
        sc_interval_realign(c); /* counted there (numeric_errors): the sums are not to be trusted */
    }
}

/* A rate change shared over the gap is missed by up to n |d dtheta| / 2
 * per axis; that (plus one LSB) is added to the attitude variance. */
SC_COLD void sc_interval_bridge(sc_instance_t *c, const sc_intake_verdict_t *v)
{
    int64_t t_us = v->prev_utime_us;
    sc_real_t q;
    int32_t k;
    int i;
    for (k = 0; k < v->bridge_n; k++) {
        if (c->phase == SC_PHASE_RUNNING) {
            if (sc_interval_integrate(c, v->bth, v->bv, c->in.nominal_dt_us) != SC_OK) {
                return;
            }
            t_us += c->in.nominal_dt_us;
            sc_interval_maybe_close(c, t_us);
        } else {
            int ready;
            (void)sc_rest_push(&c->rest, &c->cfg, v->bth, v->bv, &ready); /* SC_E_ARG only: args valid */
        }
        c->cnt.bridged++;
    }
    if (c->phase == SC_PHASE_RUNNING) {
        q = ((sc_real_t)v->bridge_n * (v->bridge_dmax + c->cfg.dtheta_lsb)) / SC_MRAD;
        for (i = 0; i < 3; i++) {
            if (sc_ud_add_diag(&c->ud, SC_X_ATT + i, q * q) != SC_OK) {
                c->cnt.numeric_errors++;
            }
        }
    }
}

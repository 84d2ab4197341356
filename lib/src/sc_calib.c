/*
 * sc_calib.c - the orchestrator behind the public API (sc_calib.h). It
 * owns no computation; it passes every sample down the data flow and acts
 * on what each stage returns:
 *
 *   sc_push_imu:  intake (sc_intake.c: checks, verdict)
 *                 -> rest detection and alignment, or the strapdown
 *                    interval (sc_interval.c: compensation, integration,
 *                    sums; latch and feedback at an interval boundary)
 *   sc_step:      the latched interval's filter cycle (sc_cycle.c: model
 *                 rows, U-D time and measurement updates, releases, health)
 *   sc_get_result and the navigation-mode compensation: sc_result.c;
 *   the checkpoint format: sc_checkpoint.c; configuration: sc_config.c.
 */
#include <string.h>
#include "sc_instance.h"
#include "sc_interval.h"
#include "sc_cycle.h"
#include "sc_attr.h"

/* The opaque sc_calib_t must hold the instance, aligned for it (a negative
 * array size stops the build otherwise). */
typedef char sc_calib_fits[(sizeof(sc_instance_t) <= sizeof(sc_calib_t)) ? 1 : -1];
typedef char sc_calib_aligned[(sizeof(sc_calib_t) % sizeof(double) == 0) ? 1 : -1];

size_t sc_calib_sizeof(void)
{
    return sizeof(sc_calib_t);
}

SC_COLD sc_status_t sc_init(sc_calib_t *cal, const sc_config_t *cfg)
{
    sc_instance_t *const c = sc_inspect_mut(cal);
    sc_rest_cfg_t rc;
    sc_thermal_config_t tc;
    sc_real_t var[SC_N_STATES];
    sc_status_t st;
    int i;
    if (cal == NULL || sc_config_check(cfg) != SC_OK) {
        return SC_E_ARG;
    }
    (void)memset(cal, 0, sizeof *cal);
    c->cfg = *cfg;
    c->nis = SC_R(1.0);
    sc_intake_init(&c->in, cfg);
    sc_rest_cfg_from(cfg, &rc);
    st = sc_rest_init(&c->rest, &rc);
    if (st != SC_OK) {
        return st;
    }
    /* the stream's temperature LSB (imu_config_t) is the one that counts */
    tc = cfg->thermal;
    tc.lsb_c = cfg->temp_lsb_c;
    st = sc_thermal_init(&c->thermal, &tc);
    if (st != SC_OK) {
        return st;
    }
    for (i = 0; i < SC_N_STATES; i++) {
        /* a group held fixed keeps a negligible variance and no columns */
        const sc_real_t s = sc_estimated(c, i) ? cfg->sigma0[i] : cfg->sigma0[i] * SC_FIXED_SIGMA_SCALE;
        var[i] = s * s;
        c->p[i] = i < SC_N_NAV ? SC_R(0.0) : cfg->p0[i];
    }
    st = sc_ud_init_diag(&c->ud, SC_N_STATES, var);
    if (st != SC_OK) {
        return st;
    }
    c->phase = SC_PHASE_WAIT_STATIC;
    return SC_OK;
}

/* Waiting for rest: the sample goes to the detector; once the unit has
 * been at rest long enough, the alignment starts the filter. */
SC_COLD static void wait_static(sc_instance_t *c, const int32_t dth[3], const int32_t dv[3],
                                int64_t utime_us)
{
    int ready = 0;
    (void)sc_rest_push(&c->rest, &c->cfg, dth, dv, &ready); /* SC_E_ARG only: args valid */
    if (ready != 0) {
        if (sc_interval_align(c, utime_us) != SC_OK) {
            c->cnt.numeric_errors++;
            sc_rest_restart(&c->rest);
        } else if (c->cfg.motion == SC_MOTION_HAND) {
            /* a hand's first poses are short: a vertical gyro bias of a few
             * deg/s would become tens of degrees of azimuth, then of tilt,
             * before a turn observed it (on a table the turns do, as in the
             * paper's method); after the alignment's own frame is gone */
            sc_cycle_rest_rate(c);
        }
    }
}

/* Samples are missing before this one: bridged if the gap is short, else
 * the attitude is lost. */
SC_COLD static void gap(sc_instance_t *c, const sc_intake_verdict_t *v)
{
    if (v->restart == 0) {
        sc_interval_bridge(c, v);
    } else if (c->phase == SC_PHASE_RUNNING) {
        sc_interval_realign(c);
    } else {
        sc_rest_restart(&c->rest);
    }
}

SC_SMALL sc_status_t sc_push_imu(sc_calib_t *cal, int64_t utime_us, int32_t seq,
                        const int32_t dtheta_counts[3], const int32_t dv_counts[3],
                        uint32_t status)
{
    sc_instance_t *const c = sc_inspect_mut(cal);
    sc_intake_verdict_t v;
    sc_intake_kind_t k;
    if (cal == NULL || dtheta_counts == NULL || dv_counts == NULL) {
        return SC_E_ARG;
    }
    k = sc_intake_check(&c->in, &c->cfg, &c->cnt, utime_us, seq, dtheta_counts, dv_counts, status, &v);
    if (k != SC_INTAKE_PLAIN) {
        if (k == SC_INTAKE_REJECTED) {
            return SC_E_REJECTED;
        }
        if (k == SC_INTAKE_FIRST) {
            return SC_OK;
        }
        gap(c, &v);
    }
    /* from here on the sample's time is the intake's (the sequence's time
     * if the time stamp jumped) */
    if (c->phase == SC_PHASE_WAIT_STATIC) {
        wait_static(c, dtheta_counts, dv_counts, c->in.last_utime_us);
        return SC_OK;
    }
    if (sc_interval_integrate(c, dtheta_counts, dv_counts, v.dt_us) != SC_OK) {
        sc_interval_realign(c);
        return SC_OK;
    }
    sc_interval_maybe_close(c, c->in.last_utime_us);
    return SC_OK;
}

sc_status_t sc_push_temperature(sc_calib_t *cal, int64_t utime_us, const int16_t counts[6],
                                uint32_t invalid_mask)
{
    if (cal == NULL || counts == NULL) {
        return SC_E_ARG;
    }
    return sc_thermal_update(&sc_inspect_mut(cal)->thermal, utime_us, counts, invalid_mask);
}

int sc_pending(const sc_calib_t *cal)
{
    return cal != NULL && sc_inspect(cal)->pending;
}

sc_status_t sc_step(sc_calib_t *cal)
{
    sc_instance_t *const c = sc_inspect_mut(cal);
    if (cal == NULL) {
        return SC_E_ARG;
    }
    if (!c->pending) {
        return SC_OK;
    }
    c->pending = 0;
    return sc_cycle_run(c);
}

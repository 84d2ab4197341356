/*
 * e2e_plan.h - the simulated experiment behind the target's e2e input
 * (host only: the truth simulator is double precision). gen_e2e.c records
 * it; bench_target.c on the host replays it in-process, so the host and
 * the target bench see the same records.
 */
#ifndef E2E_PLAN_H
#define E2E_PLAN_H

#include <string.h>
#include "sc_sim.h"
#include "e2e_format.h"

/* 15 s static (alignment), then the three-cycle plan with 20 s rotations
 * at 10 deg/s, 3 s pauses and 10 s tumbling re-mounts; self-heating, nav
 * grade, noise on: 172 s at 100 Hz. */
static inline sc_status_t e2e_sim_config(sc_sim_config_t *s, uint64_t seed)
{
    sc_sim_plan_opts_t o;
    sc_sim_config_default(s);
    s->seed = seed;
    s->grade = SC_GRADE_NAV;
    sc_sim_plan_opts_default(&o);
    o.t_initial = 15.0;
    o.t_pause = 3.0;
    o.t_rotate = 20.0;
    o.t_remount = 10.0;
    return sc_sim_plan_three_cycles(s, &o);
}

static inline void e2e_header_from_sim(const sc_sim_config_t *s, e2e_header_t *h)
{
    memset(h, 0, sizeof *h);
    h->magic = E2E_MAGIC;
    h->version = E2E_VERSION;
    h->rec_size = (uint32_t)sizeof(e2e_rec_t);
    h->grade = (uint32_t)s->grade;
    h->seed = (uint32_t)s->seed;
    h->sample_rate_hz = (float)s->sample_rate;
    h->dtheta_lsb = (float)s->dtheta_lsb;
    h->dtheta_lsb_lo = (float)(s->dtheta_lsb - (double)h->dtheta_lsb);
    h->dv_lsb = (float)s->dv_lsb;
    h->temp_lsb_c = (float)s->temp_lsb;
    h->latitude_rad = (float)s->latitude;
    h->gravity = (float)s->gravity;
    h->t_ref_c = (float)s->t_ref;
}

/* The record of a simulator event of unit 0 (returns 0 for other units). */
static inline int e2e_rec_from_event(const sc_sim_event_t *ev, e2e_rec_t *r)
{
    int i;
    if (ev->unit != 0) {
        return 0;
    }
    memset(r, 0, sizeof *r);
    if (ev->type == SC_SIM_EV_IMU) {
        r->type = E2E_IMU;
        r->seq = ev->imu.seq;
        r->utime = ev->imu.utime;
        for (i = 0; i < 3; i++) {
            r->a[i] = ev->imu.dtheta[i];
            r->b[i] = ev->imu.dv[i];
        }
        r->status = (uint32_t)ev->imu.status;
    } else {
        r->type = E2E_TEMP;
        r->seq = ev->temp.seq;
        r->utime = ev->temp.utime;
        for (i = 0; i < 3; i++) {
            r->a[i] = ev->temp.accel[i];
            r->b[i] = ev->temp.gyro[i];
        }
        r->status = (uint32_t)ev->temp.status;
    }
    return 1;
}

#endif /* E2E_PLAN_H */

/*
 * sc_interval.h - the second stage: alignment and the strapdown interval.
 *
 * Once the intake has seen the unit at rest long enough, sc_interval_align
 * levels it (and gyrocompasses, nav grade) and starts the integrator. Then
 * every accepted sample is compensated with the estimates in force,
 * integrated, and added to the model's interval sums; every
 * filter_period_us the interval is latched for the filter cycle and the
 * filter's mean is fed back (docs/MODEL.md "Feedback timing": the estimates
 * are applied at an interval boundary, and the cycle that processes the
 * latched interval subtracts what was applied).
 *
 * These functions work on the instance (sc_instance.h) and call only the
 * parts below them (strapdown, thermal, model, U-D); the orchestrator
 * decides when. Cost: a sample is O(1); closing an interval O(n).
 */
#ifndef SC_INTERVAL_H
#define SC_INTERVAL_H

#include "sc_instance.h"
#include "sc_math.h"

/* Coarse alignment from the intake's run at rest, at time t_us: levelling
 * (and gyrocompassing) with the a priori estimates, integrator and frame
 * states restarted, the first interval started. Errors of the parts. */
sc_status_t sc_interval_align(sc_instance_t *c, int64_t t_us);

/* The attitude is lost (a long gap, a numeric error): counted, back to
 * waiting for rest. */
void sc_interval_realign(sc_instance_t *c);

/* One sample into the running interval: compensation, strapdown, sums. */
sc_status_t sc_interval_integrate(sc_instance_t *c, const int32_t dtheta_counts[3],
                                  const int32_t dv_counts[3], int32_t dt_us);

/* Closes the interval at t_us (it is filter_period_us long): latches it if
 * the latch is empty (else it grows, counted), applies the feedback, starts
 * the next. */
void sc_interval_close(sc_instance_t *c, int64_t t_us);

/* sc_interval_close once the interval is long enough (every sample). */
static inline void sc_interval_maybe_close(sc_instance_t *c, int64_t t_us)
{
    if (sc_time_diff_us(t_us, c->interval_start_us) >= (int64_t)c->cfg.filter_period_us) {
        sc_interval_close(c, t_us);
    }
}

/* Fills a short gap the intake found (v->bridge_n samples of v->bth, v->bv
 * from v->prev_utime_us) and inflates the attitude variance by what the
 * interpolation may miss. */
void sc_interval_bridge(sc_instance_t *c, const sc_intake_verdict_t *v);

#endif /* SC_INTERVAL_H */

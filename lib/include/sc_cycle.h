/*
 * sc_cycle.h - the third stage: one filter cycle on the latched interval.
 *
 * sc_cycle_run builds the interval's rows (sc_model_build), clears the
 * columns of groups held fixed, propagates the mean and the U-D factors
 * (structured Thornton update: only the attitude rows of Phi differ from
 * I), takes the three scalar measurements through the gated Bierman update
 * (the |f| - g component deferred or inflated as sc_model_magnitude says),
 * makes the mean relative to what the latch applied, gives back the
 * second-order terms the tilt revealed (docs/MODEL-NOTES.md "Scale
 * products", "The magnitude's second-order term", "Turning the tilt with
 * the azimuth") and checks the filter's health (docs/RELIABILITY.md
 * "Filter health").
 *
 * Cost: O(n^2) for n = SC_N_STATES (the time update and three Bierman
 * updates); the releases and health checks are O(n).
 */
#ifndef SC_CYCLE_H
#define SC_CYCLE_H

#include "sc_instance.h"

/* Runs the latched cycle (c->pending must have been set; it is cleared by
 * the caller). Errors of the model or the time update; measurement
 * rejections and numeric refusals are counted, not returned. */
sc_status_t sc_cycle_run(sc_instance_t *c);

/* The frame states (attitude, Earth rate) get fresh, uncorrelated a priori
 * variances and a zero mean; the parameters keep theirs (after alignment,
 * or when the attitude estimate left the small-angle model). */
sc_status_t sc_cycle_reset_frame(sc_instance_t *c);

/* Right after an alignment (SC_MOTION_HAND): the rest's mean rate,
 * compensated with the first interval's compensation, in the computed frame
 * minus the filter's Earth rate, measures the vertical part of the gyro
 * biases and of their temperature terms (docs/MODEL-NOTES.md "Hand
 * motion"), which no rest shows as tilt. Gated and counted as a
 * measurement. */
void sc_cycle_rest_rate(sc_instance_t *c);

#endif /* SC_CYCLE_H */

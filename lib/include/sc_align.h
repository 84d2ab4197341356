/*
 * sc_align.h - coarse initial alignment (levelling; azimuth by
 * gyrocompassing or arbitrary) from the mean rate and specific force of a
 * period at rest (found by sc_intake.h's rest detection).
 *
 * The coarse alignment is only the filter's linearisation point: the filter
 * itself completes levelling and gyrocompassing over the rest of the static
 * period, with the correct correlations to the sensor biases. Cost: about
 * 100 flops, once.
 */
#ifndef SC_ALIGN_H
#define SC_ALIGN_H

#include "sc_types.h"

/* Coarse attitude (instrument -> computed level frame) from a compensated
 * mean specific force and rate. With gyrocompass != 0 the computed frame's
 * north is where the horizontal rate points (nav grade); otherwise the
 * azimuth is arbitrary (the instrument y axis projected to the horizontal,
 * or x if y is near vertical). SC_E_STATE when the specific force is too
 * small or the rate too nearly vertical to gyrocompass. */
sc_status_t sc_align_level(const sc_real_t f_mean[3], const sc_real_t w_mean[3],
                           int gyrocompass, sc_real_t q_out[4]);

#endif /* SC_ALIGN_H */

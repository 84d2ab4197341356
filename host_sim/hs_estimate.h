/*
 * hs_estimate.h - the calibrator's estimates as params_t on SELFCAL_ESTIMATE
 * (INTERFACES.md: SI values, 1-sigma, at least once a second and at the end).
 */
#ifndef HS_ESTIMATE_H
#define HS_ESTIMATE_H

#include <stdint.h>
#include "sch_transport.h"
#include "hs_units.h"

/* 0, or -1 if it could not be encoded or published. */
int hs_estimate_publish(sch_transport_t *t, const hs_unit_t *u, const sc_result_t *r,
                        int64_t utime);

#endif /* HS_ESTIMATE_H */

/*
 * hs_report.h - host_sim's human-readable report (stdout): per unit, every
 * parameter in engineering units (mg, ppm, deg/h, ug/C, ppm/C, deg/h/C,
 * deg/h/(C/s): sc_params.h eng_unit) with sigma, a priori sigma and, when
 * the truth is known, truth, error and error/sigma; then a table per
 * parameter group (RMS and largest |error|/sigma, range of sigma/sigma0);
 * then what the input contained that could not be used.
 */
#ifndef HS_REPORT_H
#define HS_REPORT_H

#include <stdio.h>
#include "hs_units.h"
#include "hs_intake.h"
#include "sch_transport.h"

void hs_report_print(FILE *f, const hs_units_t *units, const hs_intake_stats_t *in,
                     const sch_transport_stats_t *ts);

#endif /* HS_REPORT_H */

/*
 * hs_json.h - the result file of host_sim (--out FILE.json), exactly the
 * shape of INTERFACES.md ("units", and per unit unit_id, t_ref, samples,
 * lost_samples, rejected_samples, duration_s, parameters with name, unit,
 * estimate, sigma, sigma0 and, when a truth was heard, truth; SI values),
 * extended with further keys (name, grade, counters, intake per unit;
 * "input" and "real" at the top). Deterministic: the same input gives the
 * same bytes.
 */
#ifndef HS_JSON_H
#define HS_JSON_H

#include <stdio.h>
#include "hs_units.h"
#include "hs_intake.h"
#include "sch_transport.h"

/* 0, or -1 if the file cannot be written. */
int hs_json_write(const char *path, const hs_units_t *units, const hs_intake_stats_t *in,
                  const sch_transport_stats_t *ts);

/* Writes s as a JSON string (quotes, escapes for '"', '\\' and control
 * characters). */
void hs_json_str(FILE *f, const char *s);

#endif /* HS_JSON_H */

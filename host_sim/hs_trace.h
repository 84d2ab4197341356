/*
 * hs_trace.h - the trace file (--trace FILE.csv): one row per unit and tick
 * (1 Hz of stream time, and at the end) with the estimate and sigma of
 * every parameter, SI units. Columns: unit_id, utime, t_s (since the
 * unit's first sample), phase, then "<name>" and "<name>.sigma" for each
 * parameter in the library's order. Plot it with gnuplot's column names
 * (host_sim/plot_tc_sigmas.gp does).
 */
#ifndef HS_TRACE_H
#define HS_TRACE_H

#include <stdint.h>
#include <stdio.h>
#include "hs_units.h"

typedef struct {
    FILE *f;
    long rows;
} hs_trace_t;

/* Creates the file and writes the header; 0 or -1. */
int hs_trace_open(hs_trace_t *tr, const char *path);
void hs_trace_row(hs_trace_t *tr, const hs_unit_t *u, const sc_result_t *r, int64_t utime);
/* 0, or -1 if anything could not be written. */
int hs_trace_close(hs_trace_t *tr);

#endif /* HS_TRACE_H */

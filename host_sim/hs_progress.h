/*
 * hs_progress.h - one self-overwriting progress line on stderr, only when
 * stderr is a terminal: stream time, share of the log read, and the worst
 * parameter (largest sigma/sigma0; with the truth, largest |error|/sigma).
 */
#ifndef HS_PROGRESS_H
#define HS_PROGRESS_H

#include "hs_units.h"

typedef struct {
    int on;
    double last_wall;
} hs_progress_t;

/* mode: 1 on, 0 off, -1 when stderr is a terminal. */
void hs_progress_init(hs_progress_t *p, int mode);

/* At most a few times a second; share < 0: live (unknown). */
void hs_progress_update(hs_progress_t *p, const hs_units_t *units, double share);

/* Ends the line. */
void hs_progress_done(hs_progress_t *p);

/* Monotonic wall clock, s. */
double hs_wall_now(void);

#endif /* HS_PROGRESS_H */

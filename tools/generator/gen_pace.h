/*
 * gen_pace.h - pacing live output at a multiple of real time: a message
 * stamped utime leaves at wall0 + (utime - utime0) / speed.
 */
#ifndef GEN_PACE_H
#define GEN_PACE_H

#include <stdint.h>

typedef struct {
    double speed;     /* real-time multiple; <= 0: no pacing */
    double wall0;     /* s, CLOCK_MONOTONIC */
    int64_t utime0;
} gen_pace_t;

/* Monotonic wall clock, s. */
double gen_pace_now(void);

void gen_pace_start(gen_pace_t *p, double speed, int64_t utime0);

/* Sleeps until the departure time of a message stamped utime (returns at
 * once if it is already late). */
void gen_pace_wait(const gen_pace_t *p, int64_t utime);

/* Sleeps s seconds. */
void gen_pace_sleep(double s);

#endif /* GEN_PACE_H */

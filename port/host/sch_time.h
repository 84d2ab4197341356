/*
 * sch_time.h - time arithmetic of the host tools on int64_t microseconds,
 * in one place and without signed overflow: utime values come from the
 * wire and from files, so any two of them may be INT64_MIN and INT64_MAX.
 */
#ifndef SCH_TIME_H
#define SCH_TIME_H

#include <stdint.h>
#include "sc_math.h"

/* a - b, saturated to [INT64_MIN, INT64_MAX]: the library's own. */
static inline int64_t sch_time_diff(int64_t a, int64_t b)
{
    return sc_time_diff_us(a, b);
}

/* a + b, saturated. */
static inline int64_t sch_time_add(int64_t a, int64_t b)
{
    if (b > 0 && a > INT64_MAX - b) {
        return INT64_MAX;
    }
    if (b < 0 && a < INT64_MIN - b) {
        return INT64_MIN;
    }
    return a + b;
}

/* (a - b) in seconds, from the saturated difference. */
static inline double sch_time_seconds(int64_t a, int64_t b)
{
    return 1e-6 * (double)sch_time_diff(a, b);
}

/* The first next + k * period (k >= 0) that is > now, in O(1) (no loop
 * over the periods, however far now is); saturates at INT64_MAX. period
 * must be > 0. */
static inline int64_t sch_time_next_after(int64_t next, int64_t now, int64_t period)
{
    int64_t d, k;
    if (next > now) {
        return next;
    }
    d = sch_time_diff(now, next); /* >= 0 */
    k = d / period + 1;
    if (k > INT64_MAX / period) {
        return INT64_MAX;
    }
    return sch_time_add(next, k * period);
}

#endif /* SCH_TIME_H */

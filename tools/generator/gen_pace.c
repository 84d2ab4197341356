/* gen_pace.c - real-time pacing of live output (gen_pace.h). */
#include <time.h>
#include "gen_pace.h"
#include "sch_time.h"

double gen_pace_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void gen_pace_start(gen_pace_t *p, double speed, int64_t utime0)
{
    p->speed = speed;
    p->wall0 = gen_pace_now();
    p->utime0 = utime0;
}

void gen_pace_sleep(double s)
{
    struct timespec ts;
    if (!(s > 0.0)) {
        return;
    }
    ts.tv_sec = (time_t)s;
    ts.tv_nsec = (long)((s - (double)ts.tv_sec) * 1e9);
    nanosleep(&ts, NULL);
}

void gen_pace_wait(const gen_pace_t *p, int64_t utime)
{
    double ahead;
    if (!(p->speed > 0.0)) {
        return;
    }
    ahead = p->wall0 + sch_time_seconds(utime, p->utime0) / p->speed - gen_pace_now();
    /* sleep in steps of at least a millisecond: fewer, longer sleeps */
    if (ahead > 1e-3) {
        gen_pace_sleep(ahead);
    }
}

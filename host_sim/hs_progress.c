/* hs_progress.c - progress line on a terminal (hs_progress.h). */
#include <math.h>
#include <stdio.h>
#include <time.h>
#include <unistd.h>
#include "hs_progress.h"
#include "sch_time.h"

#define PERIOD_S 0.25

double hs_wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void hs_progress_init(hs_progress_t *p, int mode)
{
    p->on = mode < 0 ? isatty(STDERR_FILENO) : mode;
    p->last_wall = 0.0;
}

void hs_progress_update(hs_progress_t *p, const hs_units_t *units, double share)
{
    const double now = hs_wall_now();
    double t = 0.0, worst_s = 0.0, worst_z = -1.0;
    const char *name_s = "-";
    int i, k;
    if (!p->on || now - p->last_wall < PERIOD_S) {
        return;
    }
    p->last_wall = now;
    for (i = 0; i < units->n; i++) {
        const hs_unit_t *u = &units->unit[i];
        sc_result_t r;
        if (hs_unit_result(u, &r) != SC_OK) {
            continue;
        }
        t = fmax(t, sch_time_seconds(u->last_utime, u->first_utime));
        for (k = 0; k < r.n; k++) {
            const double s = (double)r.sigma[k] / (double)r.sigma0[k];
            if (s > worst_s) {
                worst_s = s;
                name_s = r.name[k];
            }
            if (u->has_truth[k]) {
                worst_z = fmax(worst_z, fabs((double)r.value[k] - u->truth[k]) /
                                            (double)r.sigma[k]);
            }
        }
    }
    fprintf(stderr, "\r  t %7.1f s", t);
    if (share >= 0.0) {
        fprintf(stderr, "  %5.1f %%", 100.0 * share);
    }
    fprintf(stderr, "  worst sigma/sigma0 %.3f (%s)", worst_s, name_s);
    if (worst_z >= 0.0) {
        fprintf(stderr, "  worst |err|/sigma %.2f", worst_z);
    }
    fputs("   ", stderr);
    fflush(stderr);
}

void hs_progress_done(hs_progress_t *p)
{
    if (p->on && p->last_wall > 0.0) {
        fputc('\n', stderr);
    }
}

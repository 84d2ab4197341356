/* hs_trace.c - the CSV trace of estimates and sigmas (hs_trace.h). */
#include "hs_trace.h"
#include "sch_time.h"

int hs_trace_open(hs_trace_t *tr, const char *path)
{
    int i;
    tr->rows = 0;
    tr->f = fopen(path, "w");
    if (tr->f == NULL) {
        return -1;
    }
    fputs("unit_id,utime,t_s,phase", tr->f);
    for (i = 0; i < SC_N_PARAMS; i++) {
        const char *name = sc_state_info(SC_N_NAV + i)->name;
        fprintf(tr->f, ",%s,%s.sigma", name, name);
    }
    fputc('\n', tr->f);
    return 0;
}

void hs_trace_row(hs_trace_t *tr, const hs_unit_t *u, const sc_result_t *r, int64_t utime)
{
    int i;
    if (tr->f == NULL) {
        return;
    }
    fprintf(tr->f, "%d,%lld,%.3f,%s", (int)u->unit_id, (long long)utime,
            sch_time_seconds(utime, u->first_utime),
            r->phase == SC_PHASE_RUNNING ? "running" : "wait_static");
    for (i = 0; i < r->n; i++) {
        fprintf(tr->f, ",%.9g,%.9g", (double)r->value[i], (double)r->sigma[i]);
    }
    fputc('\n', tr->f);
    tr->rows++;
}

int hs_trace_close(hs_trace_t *tr)
{
    int rc = 0;
    if (tr->f != NULL) {
        rc = ferror(tr->f) ? -1 : 0;
        if (fclose(tr->f) != 0) {
            rc = -1;
        }
        tr->f = NULL;
    }
    return rc;
}

/* hs_estimate.c - publishing estimates (hs_estimate.h). */
#include <stdlib.h>
#include <string.h>
#include "hs_estimate.h"
#include "sch_channels.h"

int hs_estimate_publish(sch_transport_t *t, const hs_unit_t *u, const sc_result_t *r,
                        int64_t utime)
{
    char *names[SC_N_PARAMS];
    double values[SC_N_PARAMS], sigmas[SC_N_PARAMS];
    selfcal_params_t m;
    void *buf;
    int i, len, rc;
    for (i = 0; i < r->n; i++) {
        names[i] = (char *)r->name[i];
        values[i] = (double)r->value[i];
        sigmas[i] = (double)r->sigma[i];
    }
    memset(&m, 0, sizeof m);
    m.utime = utime;
    m.unit_id = u->unit_id;
    m.t_ref = (double)r->t_ref_c;
    m.n = r->n;
    m.names = names;
    m.values = values;
    m.sigmas = sigmas;
    len = selfcal_params_t_encoded_size(&m);
    buf = malloc((size_t)len);
    if (buf == NULL) {
        return -1;
    }
    rc = selfcal_params_t_encode(buf, 0, len, &m) == len &&
                 sch_publish(t, SCH_CH_ESTIMATE, buf, len, utime) == 0
             ? 0
             : -1;
    free(buf);
    return rc;
}

/*
 * sc_calib_ref.c - a calibration's posterior as if its a priori values had
 * been others: what a repeated pass over the same recording needs (host_sim
 * --passes). Built into the host library and the test images, never into
 * the firmware's libselfcal.a.
 *
 * A pass started from cfg.p0 = m (a previous pass's estimate, so that every
 * linearisation is made close to the truth) has the prior N(m, P0) where
 * the user's is N(p0, P0). In the linear-Gaussian model the posterior
 * covariance P does not depend on the prior mean and the posterior mean
 * moves by P P0^-1 (p0 - m): the data's information is counted once, the
 * prior at the user's p0 (docs/MODEL-NOTES.md "Large initial errors").
 */
#include <string.h>
#include "sc_instance.h"
#include "sc_attr.h"
#include "sc_math.h"

SC_COLD sc_status_t sc_recentre_prior(sc_calib_t *cal, const sc_real_t p0[SC_N_STATES])
{
    static sc_real_t P[SC_N_STATES * SC_N_STATES];
    sc_instance_t *c;
    sc_real_t w[SC_N_STATES], dx[SC_N_STATES];
    sc_status_t st;
    int i, k;
    if (cal == NULL || p0 == NULL) {
        return SC_E_ARG;
    }
    c = sc_inspect_mut(cal);
    st = sc_ud_to_cov(&c->ud, P);
    if (st != SC_OK) {
        return st;
    }
    for (k = 0; k < SC_N_STATES; k++) {
        /* P0 as sc_init set it: a held group's variance is scaled down */
        const sc_real_t s = sc_estimated(c, k) ? c->cfg.sigma0[k]
                                               : c->cfg.sigma0[k] * SC_FIXED_SIGMA_SCALE;
        w[k] = k < SC_N_NAV ? SC_R(0.0) : (p0[k] - c->cfg.p0[k]) / (s * s);
        if (!sc_isfinite(w[k]) || !sc_isfinite(p0[k])) {
            return SC_E_NAN;
        }
    }
    for (i = 0; i < SC_N_STATES; i++) {
        sc_real_t a = SC_R(0.0);
        for (k = 0; k < SC_N_STATES; k++) {
            a += P[i * SC_N_STATES + k] * w[k];
        }
        if (!sc_isfinite(a)) {
            return SC_E_NAN;
        }
        dx[i] = a;
    }
    for (i = 0; i < SC_N_STATES; i++) {
        c->x[i] += dx[i];
    }
    (void)memcpy(c->cfg.p0, p0, sizeof c->cfg.p0);
    return SC_OK;
}

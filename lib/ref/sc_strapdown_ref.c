/*
 * sc_strapdown_ref.c - read-outs of the strapdown state that only
 * verification uses (the tests compare the integrated attitude and the
 * Earth rotation with the truth simulator's): built into the host library
 * and the target test images, not into the firmware's libselfcal.a.
 */
#include "sc_strapdown_priv.h"
#include "sc_math.h"
#include "sc_attr.h"

SC_COLD sc_status_t sc_strapdown_attitude(const sc_strapdown_t *sd, sc_real_t q_ref[4])
{
    sc_real_t E[4], qi[4], qr[4], t[4], r[3];
    int i;
    if (sd == NULL || q_ref == NULL) {
        return SC_E_ARG;
    }
    if (sd->magic != SC_STRAPDOWN_MAGIC) {
        return SC_E_STATE;
    }
    sc_strapdown_earth_quat(sd, sd->t_us - sd->t0_us, E);
    for (i = 0; i < 4; i++) {
        qi[i] = sd->q_in[i].hi;
    }
    for (i = 0; i < 3; i++) {
        r[i] = sd->alpha[i] + sd->beta[i];
    }
    sc_quat_from_rotvec(r, qr);
    sc_quat_mul(qi, qr, t);
    sc_quat_mul(E, t, q_ref);
    return sc_quat_normalize(q_ref);
}

SC_COLD sc_status_t sc_strapdown_earth_rotation(const sc_strapdown_t *sd, int64_t t_us, sc_real_t E[4])
{
    if (sd == NULL || E == NULL) {
        return SC_E_ARG;
    }
    if (sd->magic != SC_STRAPDOWN_MAGIC) {
        return SC_E_STATE;
    }
    sc_strapdown_earth_quat(sd, t_us - sd->t0_us, E);
    return SC_OK;
}

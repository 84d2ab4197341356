/* sc_strapdown_priv.h - private to the strapdown code (lib/src/sc_strapdown.c
 * and the read-outs of lib/ref/sc_strapdown_ref.c). */
#ifndef SC_STRAPDOWN_PRIV_H
#define SC_STRAPDOWN_PRIV_H

#include "sc_strapdown.h"

/* E = R(-u dt), the Earth's rotation over dt_us since the integrator's
 * start, as a quaternion (float-float angle, any dt). */
void sc_strapdown_earth_quat(const sc_strapdown_t *sd, int64_t dt_us, sc_real_t E[4]);

#endif /* SC_STRAPDOWN_PRIV_H */

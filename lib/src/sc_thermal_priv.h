/* sc_thermal_priv.h - private to the temperature pipeline (lib/src/sc_thermal.c
 * and the design formulas of lib/ref/sc_thermal_ref.c). */
#ifndef SC_THERMAL_PRIV_H
#define SC_THERMAL_PRIV_H

#include "sc_thermal.h"
#include "sc_math.h"

#define SQRT2 SC_R(1.41421356237309505)
#define US_TO_S SC_R(1e-6)

/* lsb and noise finite and in range */
static inline int noise_ok(sc_real_t lsb_c, sc_real_t noise_c)
{
    return sc_isfinite(lsb_c) && sc_isfinite(noise_c) && lsb_c > SC_R(0.0) &&
           lsb_c <= SC_R(1.0) && noise_c >= SC_R(0.0) && noise_c <= SC_R(10.0);
}

/* measurement variance: noise plus uniform quantisation */
static inline sc_real_t meas_var(sc_real_t lsb_c, sc_real_t noise_c)
{
    return noise_c * noise_c + lsb_c * lsb_c / SC_R(12.0);
}

#endif /* SC_THERMAL_PRIV_H */

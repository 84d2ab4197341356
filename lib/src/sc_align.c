/* sc_align.c - coarse levelling and gyrocompassing (see sc_align.h). */
#include <stdbool.h>
#include <string.h>
#include "sc_align.h"
#include "sc_math.h"
#include "sc_attr.h"

SC_COLD static int normalize3(sc_real_t v[3], sc_real_t min_norm)
{
    const sc_real_t n = sc_vec3_norm(v);
    if (!(n > min_norm) || !sc_isfinite(n)) {
        return 0;
    }
    v[0] /= n;
    v[1] /= n;
    v[2] /= n;
    return 1;
}

SC_COLD sc_status_t sc_align_level(const sc_real_t f_mean[3], const sc_real_t w_mean[3],
                           int gyrocompass, sc_real_t q_out[4])
{
    sc_real_t up[3], east[3], north[3], C[9];
    int i;
    if (f_mean == NULL || w_mean == NULL || q_out == NULL) {
        return SC_E_ARG;
    }
    for (i = 0; i < 3; i++) {
        up[i] = f_mean[i];
    }
    if (!normalize3(up, SC_R(1.0))) {
        return SC_E_STATE;
    }
    if (gyrocompass != 0) {
        /* w = Omega (cos phi N + sin phi U): w x U = Omega cos phi E */
        sc_vec3_cross(w_mean, up, east);
        if (!normalize3(east, SC_R(1e-6))) {
            return SC_E_STATE;
        }
        sc_vec3_cross(up, east, north);
    } else {
        /* arbitrary azimuth: y (or x) projected to the horizontal */
        const sc_real_t ey[3] = {0, 1, 0}, ex[3] = {1, 0, 0};
        const sc_real_t *ref = sc_fabs(up[1]) < SC_R(0.9) ? ey : ex;
        const sc_real_t d = sc_vec3_dot(ref, up);
        for (i = 0; i < 3; i++) {
            north[i] = ref[i] - d * up[i];
        }
        if (!normalize3(north, SC_R(1e-3))) {
            return SC_E_STATE;
        }
        sc_vec3_cross(north, up, east);
    }
    /* rows of C (b -> c) are the computed axes expressed in b */
    for (i = 0; i < 3; i++) {
        C[i] = east[i];
        C[3 + i] = north[i];
        C[6 + i] = up[i];
    }
    return sc_quat_from_dcm(C, q_out);
}

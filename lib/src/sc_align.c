/* sc_align.c - static detection and coarse levelling (see sc_align.h). */
#include <stdbool.h>
#include <string.h>
#include "sc_align.h"
#include "sc_math.h"
#include "sc_attr.h"

SC_COLD sc_status_t sc_align_init(sc_align_t *a, const sc_align_cfg_t *cfg)
{
    if (a == NULL || cfg == NULL) {
        return SC_E_ARG;
    }
    if (cfg->block_len < 1 || cfg->blocks_needed < 1 || !(cfg->dt_s > SC_R(0.0))
        || !(cfg->dtheta_lsb > SC_R(0.0)) || !(cfg->dv_lsb > SC_R(0.0))
        || !(cfg->gravity > SC_R(0.0)) || !(cfg->rate_thr > SC_R(0.0))) {
        return SC_E_ARG;
    }
    (void)memset(a, 0, sizeof *a);
    a->cfg = *cfg;
    return SC_OK;
}

void sc_align_restart(sc_align_t *a)
{
    sc_align_cfg_t cfg = a->cfg;
    (void)memset(a, 0, sizeof *a);
    a->cfg = cfg;
}

sc_status_t sc_align_push(sc_align_t *a, const int32_t dtheta[3], const int32_t dv[3],
                          int *ready)
{
    int i;
    if (a == NULL || dtheta == NULL || dv == NULL || ready == NULL) {
        return SC_E_ARG;
    }
    *ready = 0;
    for (i = 0; i < 3; i++) {
        a->blk_dth[i] += dtheta[i];
        a->blk_dv[i] += dv[i];
    }
    a->blk_n++;
    if (a->blk_n < a->cfg.block_len) {
        return SC_OK;
    }
    {
        const sc_real_t T = a->cfg.dt_s * (sc_real_t)a->blk_n;
        sc_real_t w[3], f[3], d[3], fn;
        bool stat;
        for (i = 0; i < 3; i++) {
            w[i] = (sc_real_t)a->blk_dth[i] * a->cfg.dtheta_lsb / T;
            f[i] = (sc_real_t)a->blk_dv[i] * a->cfg.dv_lsb / T;
            d[i] = f[i] - a->prev_f[i];
        }
        fn = sc_vec3_norm(f);
        stat = sc_vec3_norm(w) < a->cfg.rate_thr
               && sc_fabs(fn - a->cfg.gravity) < a->cfg.g_tol
               && (!a->has_prev || sc_vec3_norm(d) < a->cfg.jitter_thr);
        if (stat) {
            for (i = 0; i < 3; i++) {
                a->run_dth[i] += a->blk_dth[i];
                a->run_dv[i] += a->blk_dv[i];
            }
            a->run_samples += a->blk_n;
            a->run_blocks++;
        } else {
            (void)memset(a->run_dth, 0, sizeof a->run_dth);
            (void)memset(a->run_dv, 0, sizeof a->run_dv);
            a->run_samples = 0;
            a->run_blocks = 0;
        }
        for (i = 0; i < 3; i++) {
            a->prev_f[i] = f[i];
        }
        a->has_prev = 1;
        (void)memset(a->blk_dth, 0, sizeof a->blk_dth);
        (void)memset(a->blk_dv, 0, sizeof a->blk_dv);
        a->blk_n = 0;
        *ready = a->run_blocks >= a->cfg.blocks_needed;
    }
    return SC_OK;
}

SC_COLD sc_status_t sc_align_means(const sc_align_t *a, sc_real_t w_mean[3], sc_real_t f_mean[3])
{
    sc_real_t T;
    int i;
    if (a == NULL || w_mean == NULL || f_mean == NULL) {
        return SC_E_ARG;
    }
    if (a->run_samples <= 0) {
        return SC_E_STATE;
    }
    T = a->cfg.dt_s * (sc_real_t)a->run_samples;
    for (i = 0; i < 3; i++) {
        w_mean[i] = (sc_real_t)a->run_dth[i] * a->cfg.dtheta_lsb / T;
        f_mean[i] = (sc_real_t)a->run_dv[i] * a->cfg.dv_lsb / T;
    }
    return SC_OK;
}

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

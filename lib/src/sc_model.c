/*
 * sc_model.c - compensation, per-sample sums and the F/H rows of one filter
 * cycle. The equations are in sc_model.h and docs/MODEL-NOTES.md; this file
 * says how the sums turn into columns.
 */
#include <stdbool.h>
#include <string.h>
#include "sc_model.h"
#include "sc_math.h"
#include "sc_attr.h"

#define ONE_THIRD (SC_R(1.0) / SC_R(3.0))


#define NS SC_N_STATES

static sc_real_t si(int state)
{
    return sc_state_info(state)->unit->si_per_unit;
}

/* out = (I + A)^-1 by the adjugate; SC_E_NAN if singular or not finite. */
SC_COLD static sc_status_t inv_i_plus(const sc_real_t A[9], sc_real_t out[9])
{
    sc_real_t m[9], det;
    int i;
    for (i = 0; i < 9; i++) {
        m[i] = A[i];
    }
    m[0] += SC_R(1.0);
    m[4] += SC_R(1.0);
    m[8] += SC_R(1.0);
    out[0] = m[4] * m[8] - m[5] * m[7];
    out[1] = m[2] * m[7] - m[1] * m[8];
    out[2] = m[1] * m[5] - m[2] * m[4];
    out[3] = m[5] * m[6] - m[3] * m[8];
    out[4] = m[0] * m[8] - m[2] * m[6];
    out[5] = m[2] * m[3] - m[0] * m[5];
    out[6] = m[3] * m[7] - m[4] * m[6];
    out[7] = m[1] * m[6] - m[0] * m[7];
    out[8] = m[0] * m[4] - m[1] * m[3];
    det = m[0] * out[0] + m[1] * out[3] + m[2] * out[6];
    if (!sc_isfinite(det) || sc_fabs(det) < SC_R(0.5)) {
        return SC_E_NAN; /* scale errors near -100 %: not a sensor */
    }
    for (i = 0; i < 9; i++) {
        out[i] /= det;
    }
    return SC_OK;
}

SC_COLD sc_status_t sc_model_comp(const sc_real_t p[SC_N_STATES], const sc_model_temps_t *t,
                          sc_comp_t *out)
{
    sc_real_t Ag[9], Aa[9];
    sc_status_t st;
    int i;
    if (p == NULL || t == NULL || out == NULL) {
        return SC_E_ARG;
    }
    for (i = 0; i < SC_N_STATES; i++) {
        if (!sc_isfinite(p[i])) {
            return SC_E_NAN;
        }
    }
    for (i = 0; i < 9; i++) {
        Ag[i] = p[SC_X_GYRO_THETA + i] * si(SC_X_GYRO_THETA + i);
        Aa[i] = SC_R(0.0);
    }
    for (i = 0; i < 6; i++) {
        Aa[3 * sc_acc_gamma_row[i] + sc_acc_gamma_col[i]] = p[SC_X_ACC_GAMMA + i] * si(SC_X_ACC_GAMMA + i);
    }
    for (i = 0; i < 3; i++) {
        Ag[4 * i] += p[SC_X_GYRO_SCALE_TC + i] * si(SC_X_GYRO_SCALE_TC + i) * t->dT_g[i];
        Aa[4 * i] += p[SC_X_ACC_SCALE_TC + i] * si(SC_X_ACC_SCALE_TC + i) * t->dT_a[i];
        out->bg[i] = p[SC_X_GYRO_BIAS + i] * si(SC_X_GYRO_BIAS + i)
                   + p[SC_X_GYRO_BIAS_TC + i] * si(SC_X_GYRO_BIAS_TC + i) * t->dT_g[i]
                   + p[SC_X_GYRO_BIAS_TDOT + i] * si(SC_X_GYRO_BIAS_TDOT + i) * t->Tdot_g[i];
        out->ba[i] = p[SC_X_ACC_BIAS + i] * si(SC_X_ACC_BIAS + i)
                   + p[SC_X_ACC_BIAS_TC + i] * si(SC_X_ACC_BIAS_TC + i) * t->dT_a[i];
    }
    st = inv_i_plus(Ag, out->Mg);
    if (st != SC_OK) {
        return st;
    }
    st = inv_i_plus(Aa, out->Ma);
    if (st != SC_OK) {
        return st;
    }
    /* E = M - I = -A M, formed directly so that float keeps its digits */
    sc_mat3_mul(Ag, out->Mg, out->Eg);
    sc_mat3_mul(Aa, out->Ma, out->Ea);
    sc_mat3_mul_vec(out->Mg, out->bg, out->mbg);
    sc_mat3_mul_vec(out->Ma, out->ba, out->mba);
    for (i = 0; i < 9; i++) {
        out->Eg[i] = -out->Eg[i];
        out->Ea[i] = -out->Ea[i];
    }
#if SC_WITH_GSENS
    for (i = 0; i < 9; i++) {
        out->Gs[i] = p[SC_X_GYRO_GSENS + i] * si(SC_X_GYRO_GSENS + i);
    }
#endif
#if SC_WITH_LEVER
    for (i = 0; i < 3; i++) {
        out->lever[i] = p[SC_X_LEVER + i] * si(SC_X_LEVER + i);
    }
#endif
    for (i = 0; i < 3; i++) {
        if (!sc_isfinite(out->bg[i]) || !sc_isfinite(out->ba[i])) {
            return SC_E_NAN;
        }
    }
    return SC_OK;
}

#if SC_WITH_LEVER
/* out = ([dw x] + [w x]^2 dt) r: the lever effect of one sample */
static void lever_effect(const sc_real_t w[3], const sc_real_t dw[3], sc_real_t dt,
                         const sc_real_t r[3], sc_real_t out[3])
{
    sc_real_t a[3], b[3];
    int i;
    sc_vec3_cross(w, r, a);
    sc_vec3_cross(w, a, b);
    sc_vec3_cross(dw, r, a);
    for (i = 0; i < 3; i++) {
        out[i] = a[i] + b[i] * dt;
    }
}
#endif

#if SC_WITH_LEVER
void sc_model_comp_rate(const sc_comp_t *c, const sc_real_t dtheta_raw[3], sc_real_t dt_s,
                        sc_real_t w[3])
{
    sc_real_t e[3];
    int i;
    sc_mat3_mul_vec(c->Eg, dtheta_raw, e);
    for (i = 0; i < 3; i++) {
        w[i] = (dtheta_raw[i] + e[i]) / dt_s - c->mbg[i];
    }
}
#endif

void sc_model_correction(const sc_comp_t *c, const sc_real_t dtheta_raw[3],
                         const sc_real_t dv_raw[3], sc_real_t dt_s, sc_real_t w_prev[3],
                         sc_real_t corr_dtheta[3], sc_real_t corr_dv[3])
{
    const sc_real_t *const A = c->Ea, *const G = c->Eg;
    int i;
    /* dv^ = Ma (dv' - ba dt) = dv' + Ea dv' - (Ma ba) dt (lever effect below) */
    for (i = 0; i < 3; i++) {
        corr_dv[i] = (A[3 * i] * dv_raw[0] + A[3 * i + 1] * dv_raw[1] + A[3 * i + 2] * dv_raw[2])
                     - c->mba[i] * dt_s;
    }
    /* dtheta^ = Mg (dtheta' - bg dt - Gs dv^) = dtheta' + Eg dtheta' - (Mg bg) dt - Mg Gs dv^ */
    for (i = 0; i < 3; i++) {
        corr_dtheta[i] = (G[3 * i] * dtheta_raw[0] + G[3 * i + 1] * dtheta_raw[1]
                          + G[3 * i + 2] * dtheta_raw[2])
                         - c->mbg[i] * dt_s;
    }
#if SC_WITH_GSENS
    {
        sc_real_t dvc[3], g[3], m[3];
        for (i = 0; i < 3; i++) {
            dvc[i] = dv_raw[i] + corr_dv[i];
        }
        sc_mat3_mul_vec(c->Gs, dvc, g);
        sc_mat3_mul_vec(c->Mg, g, m);
        for (i = 0; i < 3; i++) {
            corr_dtheta[i] -= m[i];
        }
    }
#endif
#if SC_WITH_LEVER
    /* the estimated lever effect, with the compensated rate (g-sensitivity
     * aside), in the same discrete form as the sums of sc_model_acc_sample.
     * Neglected: the effect's own dependence on the gyro errors through the
     * rate, 2 |w| |r| per unit rate error (34 ng per deg/h at 1 m, 10 deg/s). */
    if (w_prev != NULL) {
        sc_real_t w[3], dw[3], le[3];
        sc_model_comp_rate(c, dtheta_raw, dt_s, w);
        for (i = 0; i < 3; i++) {
            dw[i] = w[i] - w_prev[i];
            w_prev[i] = w[i];
        }
        lever_effect(w, dw, dt_s, c->lever, le);
        for (i = 0; i < 3; i++) {
            corr_dv[i] -= le[i];
        }
    }
#else
    (void)w_prev;
#endif
}

void sc_model_acc_reset(sc_model_acc_t *a, sc_real_t split_s)
{
#if SC_WITH_LEVER
    sc_real_t w[3];
    int i;
    for (i = 0; i < 3; i++) {
        w[i] = a->w_prev[i];
    }
    (void)memset(a, 0, sizeof *a);
    for (i = 0; i < 3; i++) {
        a->w_prev[i] = w[i];
    }
#else
    (void)memset(a, 0, sizeof *a);
#endif
    a->split = split_s;
}

SC_COLD sc_real_t sc_model_acc_turn(const sc_model_acc_t *a)
{
    const sc_real_t *const g = a->G1; /* G1[3 (3 l + j) + r]: the l = j terms */
    const sc_real_t r[3] = {g[0] + g[12] + g[24], g[1] + g[13] + g[25], g[2] + g[14] + g[26]};
    return sc_vec3_norm(r);
}

SC_SMALL void sc_model_acc_sample(sc_model_acc_t *a, const sc_real_t C[9],
                         const sc_real_t dtheta[3], const sc_real_t dv[3], sc_real_t dt_s)
{
    /* Everything read once into locals: the sums are stores into *a, which
     * the compiler must otherwise assume may alias C, dtheta and dv. The
     * half is chosen by the sample's midpoint. */
    const bool first = a->T + SC_R(0.5) * dt_s < a->split;
    sc_real_t *const g0 = first ? a->G0 : a->G0t;
    sc_real_t *const g1 = first ? a->G1 : a->G1t;
#if SC_WITH_GSENS
    sc_real_t *const a1 = first ? a->A1 : a->A1t;
#else
    sc_real_t *const a1 = a->A1;
#endif
    sc_real_t c[9], w[3], f[3];
    int l, j, r;
    for (r = 0; r < 9; r++) {
        c[r] = C[r];
    }
    for (j = 0; j < 3; j++) {
        w[j] = dtheta[j];
        f[j] = dv[j];
    }
    for (r = 0; r < 9; r++) {
        g0[r] += c[r] * dt_s;
    }
    for (l = 0; l < 3; l++) {
        const sc_real_t c0 = c[l], c1 = c[3 + l], c2 = c[6 + l]; /* column l of C' */
        for (j = 0; j < 3; j++) {
            sc_real_t *const p1 = &g1[3 * (3 * l + j)];
            sc_real_t *const q1 = &a1[3 * (3 * l + j)];
            p1[0] += c0 * w[j];
            p1[1] += c1 * w[j];
            p1[2] += c2 * w[j];
            q1[0] += c0 * f[j];
            q1[1] += c1 * f[j];
            q1[2] += c2 * f[j];
        }
    }
#if SC_WITH_LEVER
    {
        /* L += C' ([dw x] + [w x]^2 dt), column by column: C' applied to
         * the lever effect of each unit lever e_j */
        sc_real_t wr[3], dw[3], e[3], le[3], ce[3];
        int jj;
        for (r = 0; r < 3; r++) {
            wr[r] = w[r] / dt_s;
            dw[r] = wr[r] - a->w_prev[r];
            a->w_prev[r] = wr[r];
        }
        for (jj = 0; jj < 3; jj++) {
            e[0] = e[1] = e[2] = SC_R(0.0);
            e[jj] = SC_R(1.0);
            lever_effect(wr, dw, dt_s, e, le);
            sc_mat3_mul_vec(C, le, ce);
            for (r = 0; r < 3; r++) {
                a->L[3 * r + jj] += ce[r];
            }
        }
    }
#endif
    if (first) {
        a->T1 += dt_s;
    }
    a->T += dt_s;
    a->n++;
}

/* S1, S2 (the halves' sums) -> total and first moment int t X dt, with X
 * linear over the interval: exact for that, within (1/4N^2) of the
 * moment's slope part for N samples, and at 10 deg/s the curvature of C'
 * over one 0.1 s interval is 1.5e-4 of it. */
SC_SMALL static void halves_to_moment(sc_real_t *S1, sc_real_t *S2, int len, sc_real_t w1,
                             sc_real_t w2)
{
    int k;
    for (k = 0; k < len; k++) {
        const sc_real_t a = S1[k], b = S2[k];
        S1[k] = a + b;
        S2[k] = w1 * a + w2 * b;
    }
}

SC_SMALL sc_status_t sc_model_acc_finish(sc_model_acc_t *a)
{
    sc_real_t w1, w2;
    const sc_real_t T = a->T, T1 = a->T1, T2 = a->T - a->T1;
    if (a->finished || a->n <= 0 || !(T > SC_R(0.0))) {
        return SC_E_STATE;
    }
    if (T1 > SC_R(1e-3) * T && T2 > SC_R(1e-3) * T) {
        /* X = p + q t fitted to S1 = int_0^T1 X, S2 = int_T1^T X, then
         * int t X = p T^2/2 + q T^3/3 = w1 S1 + w2 S2 (halves of T/2:
         * T/6 and 5T/6) */
        const sc_real_t D = SC_R(0.5) * T1 * T2 * T;
        w1 = ((SC_R(0.25) * (T * T - T1 * T1) - T2 * T * ONE_THIRD) * T * T) / D;
        w2 = ((T1 * T * ONE_THIRD - SC_R(0.25) * T1 * T1) * T * T) / D;
    } else {
        w1 = SC_R(0.5) * T; /* one half empty: X taken as constant */
        w2 = w1;
    }
    halves_to_moment(a->G0, a->G0t, 9, w1, w2);
    halves_to_moment(a->G1, a->G1t, 27, w1, w2);
#if SC_WITH_GSENS
    halves_to_moment(a->A1, a->A1t, 27, w1, w2);
#endif
    a->finished = 1;
    return SC_OK;
}

/* col[r] = sum_l S[3*(3l+j)+r] M[l][i] : the column of a (l, j) sum
 * pushed through the compensation matrix M for sensor axis i. */
SC_SMALL static void through_m(const sc_real_t S[27], const sc_real_t M[9], int i, int j,
                      sc_real_t col[3])
{
    int l, r;
    for (r = 0; r < 3; r++) {
        col[r] = SC_R(0.0);
    }
    for (l = 0; l < 3; l++) {
        const sc_real_t m = M[3 * l + i];
        for (r = 0; r < 3; r++) {
            col[r] += S[3 * (3 * l + j) + r] * m;
        }
    }
}

/* col[r] = sum_l G0[r][l] M[l][i] */
SC_SMALL static void g0_through_m(const sc_real_t G0[9], const sc_real_t M[9], int i, sc_real_t col[3])
{
    int r;
    for (r = 0; r < 3; r++) {
        col[r] = G0[3 * r + 0] * M[i] + G0[3 * r + 1] * M[3 + i] + G0[3 * r + 2] * M[6 + i];
    }
}

/* Sets the gyro-driven column of state k: attitude rows of F (b, rad per SI
 * unit) and the half-interval correction of H (bt = tau-weighted sum). */
SC_SMALL static void put_gyro(sc_model_rows_t *o, int k, const sc_real_t b[3], const sc_real_t bt[3],
                     sc_real_t T, sc_real_t g_mg_per_rad)
{
    const sc_real_t s = si(k);
    const sc_real_t to_mrad = s / SC_R(1e-3);
    sc_real_t bh[3];
    int r;
    for (r = 0; r < 3; r++) {
        o->phi_top[r * NS + k] = b[r] * to_mrad;
        bh[r] = (b[r] - bt[r] / T) * s; /* rad per internal unit */
    }
    /* z += -(Bh dp) x f_ref: E row gets -g bh_N, N row gets +g bh_E */
    o->H[0 * NS + k] += -g_mg_per_rad * bh[1];
    o->H[1 * NS + k] += g_mg_per_rad * bh[0];
}

/* A = I - [u^ x] T and the attitude columns of H: z = xbar x f_ref ->
 * E: +g xbar_N, N: -g xbar_E, with xbar = (I + [u^ x] T / 2) x(t1): the
 * Earth-rate drift of x within the interval, seen at its mean time. */
SC_SMALL static void frame_rows(sc_model_rows_t *o, const sc_real_t u_hat[3], sc_real_t T,
                                sc_real_t g_mg_per_rad)
{
    sc_real_t S[9]; /* [u^ x] */
    int r, j;
    sc_mat3_skew(u_hat, S);
    for (r = 0; r < 3; r++) {
        for (j = 0; j < 3; j++) {
            o->phi_top[r * NS + j] = (r == j ? SC_R(1.0) : SC_R(0.0)) - S[3 * r + j] * T;
        }
    }
    for (j = 0; j < 3; j++) {
        const sc_real_t m_nj = (j == 1 ? SC_R(1.0) : SC_R(0.0)) + SC_R(0.5) * T * S[3 + j];
        const sc_real_t m_ej = (j == 0 ? SC_R(1.0) : SC_R(0.0)) + SC_R(0.5) * T * S[j];
        o->H[0 * NS + SC_X_ATT + j] = g_mg_per_rad * si(SC_X_ATT + j) * m_nj;
        o->H[1 * NS + SC_X_ATT + j] = -g_mg_per_rad * si(SC_X_ATT + j) * m_ej;
    }
}

/* The gyro groups' (and the horizontal Earth-rate error's) columns of
 * F's attitude rows, through put_gyro. */
SC_SMALL static void gyro_columns(sc_model_rows_t *o, const sc_model_acc_t *a, const sc_comp_t *c,
                                  const sc_model_temps_t *t, sc_real_t T, sc_real_t g_mg_per_rad)
{
    sc_real_t col[3], colt[3], bcol[3][3], bcolt[3][3];
    int i, j, r;
    /* horizontal Earth-rate error: dx/dt += du (rad/s per rad/s) */
    for (i = 0; i < 2; i++) {
        sc_real_t b[3] = {0, 0, 0}, bt[3] = {0, 0, 0};
        b[i] = T;
        bt[i] = SC_R(0.5) * T * T;
        put_gyro(o, SC_X_EARTH + i, b, bt, T, g_mg_per_rad);
    }
    for (i = 0; i < 3; i++) {
        g0_through_m(a->G0, c->Mg, i, bcol[i]);
        g0_through_m(a->G0t, c->Mg, i, bcolt[i]);
        put_gyro(o, SC_X_GYRO_BIAS + i, bcol[i], bcolt[i], T, g_mg_per_rad);
        for (r = 0; r < 3; r++) {
            col[r] = bcol[i][r] * t->dT_g[i];
            colt[r] = bcolt[i][r] * t->dT_g[i];
        }
        put_gyro(o, SC_X_GYRO_BIAS_TC + i, col, colt, T, g_mg_per_rad);
        for (r = 0; r < 3; r++) {
            col[r] = bcol[i][r] * t->Tdot_g[i];
            colt[r] = bcolt[i][r] * t->Tdot_g[i];
        }
        put_gyro(o, SC_X_GYRO_BIAS_TDOT + i, col, colt, T, g_mg_per_rad);
        for (j = 0; j < 3; j++) {
            through_m(a->G1, c->Mg, i, j, col);
            through_m(a->G1t, c->Mg, i, j, colt);
            put_gyro(o, SC_X_GYRO_THETA + 3 * i + j, col, colt, T, g_mg_per_rad);
            if (i == j) {
                for (r = 0; r < 3; r++) {
                    col[r] *= t->dT_g[i];
                    colt[r] *= t->dT_g[i];
                }
                put_gyro(o, SC_X_GYRO_SCALE_TC + i, col, colt, T, g_mg_per_rad);
            }
#if SC_WITH_GSENS
            through_m(a->A1, c->Mg, i, j, col);
            through_m(a->A1t, c->Mg, i, j, colt);
            put_gyro(o, SC_X_GYRO_GSENS + 3 * i + j, col, colt, T, g_mg_per_rad);
#endif
        }
    }
}

/* The accelerometer groups' columns of H = (1/T) sum C' Ma J, in mg per
 * internal unit (and the lever arm's). */
SC_SMALL static void acc_columns(sc_model_rows_t *o, const sc_model_acc_t *a, const sc_comp_t *c,
                                 const sc_model_temps_t *t, sc_real_t T)
{
    const sc_real_t mg = si(SC_X_ACC_BIAS);
    sc_real_t acol[3];
    int i, r;
    for (i = 0; i < 3; i++) {
        g0_through_m(a->G0, c->Ma, i, acol);
        for (r = 0; r < 3; r++) {
            o->H[r * NS + SC_X_ACC_BIAS + i] = acol[r] / T * si(SC_X_ACC_BIAS + i) / mg;
            o->H[r * NS + SC_X_ACC_BIAS_TC + i] =
                acol[r] / T * t->dT_a[i] * si(SC_X_ACC_BIAS_TC + i) / mg;
        }
    }
    for (i = 0; i < 6; i++) {
        const int ri = sc_acc_gamma_row[i], cj = sc_acc_gamma_col[i];
        through_m(a->A1, c->Ma, ri, cj, acol);
        for (r = 0; r < 3; r++) {
            o->H[r * NS + SC_X_ACC_GAMMA + i] = acol[r] / T * si(SC_X_ACC_GAMMA + i) / mg;
            if (ri == cj) {
                o->H[r * NS + SC_X_ACC_SCALE_TC + ri] =
                    acol[r] / T * t->dT_a[ri] * si(SC_X_ACC_SCALE_TC + ri) / mg;
            }
        }
    }
#if SC_WITH_LEVER
    for (i = 0; i < 3; i++) {
        for (r = 0; r < 3; r++) {
            o->H[r * NS + SC_X_LEVER + i] = a->L[3 * r + i] / T * si(SC_X_LEVER + i) / mg;
        }
    }
#endif
}

/* The measurement. The horizontal components carry the attitude. The third
 * is the magnitude of the mean specific force, not its vertical component:
 * in a pure rotation |C' f^| = |f_ref + C df| whatever the attitude, so the
 * vertical channel is free of the -g |x_h|^2 / 2 term that the linear model
 * misses (a tilt about the table axis can stay unresolved at several mrad
 * for a whole cycle). Its row is the accelerometer rows projected on the
 * measured up direction. SC_E_NAN for a zero or non-finite mean force. */
SC_SMALL static sc_status_t measurement(sc_model_rows_t *o, const sc_real_t dv_ref[3], sc_real_t T,
                                        sc_real_t gravity)
{
    const sc_real_t mg = si(SC_X_ACC_BIAS);
    sc_real_t f[3], up[3], fn;
    int i, r;
    for (r = 0; r < 3; r++) {
        f[r] = dv_ref[r] / T;
    }
    fn = sc_vec3_norm(f);
    if (!(fn > SC_R(0.0)) || !sc_isfinite(fn)) {
        return SC_E_NAN;
    }
    for (r = 0; r < 3; r++) {
        up[r] = f[r] / fn;
    }
    o->z[0] = f[0] / mg;
    o->z[1] = f[1] / mg;
    o->z[2] = (fn - gravity) / mg;
    for (i = 0; i < NS; i++) {
        bool acc = (i >= SC_X_ACC_BIAS && i < SC_X_GYRO_BIAS)
                   || (i >= SC_X_ACC_BIAS_TC && i < SC_X_GYRO_BIAS_TC);
#if SC_WITH_LEVER
        acc = acc || (i >= SC_X_LEVER && i < SC_X_LEVER + 3);
#endif
        o->H[2 * NS + i] = acc ? up[0] * o->H[i] + up[1] * o->H[NS + i] + up[2] * o->H[2 * NS + i]
                               : SC_R(0.0);
    }
    return SC_OK;
}

/* SC_OK if every element of z, phi_top and H is finite. */
SC_SMALL static sc_status_t all_finite(const sc_model_rows_t *o)
{
    int i;
    for (i = 0; i < 3; i++) {
        if (!sc_isfinite(o->z[i])) {
            return SC_E_NAN;
        }
    }
    for (i = 0; i < 3 * NS; i++) {
        if (!sc_isfinite(o->phi_top[i])) {
            return SC_E_NAN;
        }
    }
    for (i = 0; i < 3 * NS; i++) {
        if (!sc_isfinite(o->H[i])) {
            return SC_E_NAN;
        }
    }
    return SC_OK;
}

SC_SMALL sc_status_t sc_model_build(const sc_model_acc_t *a, const sc_comp_t *c,
                                    const sc_model_temps_t *t, const sc_model_env_t *env,
                                    const sc_real_t dv_ref[3], sc_model_rows_t *o)
{
    const sc_real_t mg = si(SC_X_ACC_BIAS);
    sc_real_t T, g_mg_per_rad;
    sc_status_t st;
    if (a == NULL || c == NULL || t == NULL || env == NULL || dv_ref == NULL || o == NULL) {
        return SC_E_ARG;
    }
    if (a->n <= 0 || !(a->T > SC_R(0.0)) || !a->finished) {
        return SC_E_STATE;
    }
    T = a->T;
    g_mg_per_rad = env->gravity / mg;
    (void)memset(o, 0, sizeof *o);
    frame_rows(o, env->u_hat, T, g_mg_per_rad);
    gyro_columns(o, a, c, t, T, g_mg_per_rad);
    acc_columns(o, a, c, t, T);
    st = measurement(o, dv_ref, T, env->gravity);
    if (st != SC_OK) {
        return st;
    }
    o->r_mg2 = (env->acc_vrw * env->acc_vrw / T
                + env->dv_lsb * env->dv_lsb / (SC_R(6.0) * T * T)) / (mg * mg);
    o->q_att_mrad2 = env->gyro_arw * env->gyro_arw * T / (si(SC_X_ATT) * si(SC_X_ATT));
    o->r3_mg2 = o->r_mg2;
    return all_finite(o);
}

SC_COLD int sc_model_magnitude(const sc_real_t Pt[4], const sc_real_t x_tilt[2], sc_real_t gravity,
                       sc_real_t T, sc_model_rows_t *o)
{
    /* the term g |x_h|^2 / 2 in mg for x_h in mrad */
    const sc_real_t k2 = SC_R(0.5) * gravity * SC_MRAD * SC_MRAD / si(SC_X_ACC_BIAS);
    const sc_real_t x0 = x_tilt[0], x1 = x_tilt[1];
    /* its expected size: E|x_h|^2 = |x|^2 + tr(Pt) */
    const sc_real_t e2 = k2 * (x0 * x0 + x1 * x1 + Pt[0] + Pt[3]);
    /* its spread: var(q) = k2^2 (2 tr(Pt^2) + 4 x^T Pt x) */
    const sc_real_t vq = k2 * k2
        * (SC_R(2.0) * (Pt[0] * Pt[0] + SC_R(2.0) * Pt[1] * Pt[1] + Pt[3] * Pt[3])
           + SC_R(4.0) * (x0 * (Pt[0] * x0 + Pt[1] * x1) + x1 * (Pt[2] * x0 + Pt[3] * x1)));
    o->r3_mg2 = o->r_mg2 + SC_MAG_SHARED_S / T * vq;
    return e2 * e2 > SC_MAG_DEFER_RATIO * o->r_mg2;
}

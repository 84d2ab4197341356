/* sc_cycle.c - one filter cycle on the latched interval (sc_cycle.h). */
#include <string.h>
#include "sc_cycle.h"
#include "sc_math.h"
#include "sc_attr.h"

#define NS SC_N_STATES

SC_COLD sc_status_t sc_cycle_reset_frame(sc_instance_t *c)
{
    sc_real_t var[SC_N_NAV];
    int i;
    for (i = 0; i < SC_N_NAV; i++) {
        var[i] = c->cfg.sigma0[i] * c->cfg.sigma0[i];
        c->x[i] = SC_R(0.0);
    }
    return sc_ud_reset_leading(&c->ud, SC_N_NAV, var);
}

/* The latch turned the computed frame about its vertical by the azimuth
 * it applied, psi. The tilt states are the tilt as that frame sees it (H
 * has z = x x f_ref), so they turn with it: x_h <- R(-psi) x_h, in the mean
 * and in P (docs/MODEL-NOTES.md "Turning the tilt with the azimuth"). */
SC_COLD static void turn_tilt(sc_instance_t *c, sc_real_t psi)
{
    const sc_real_t cs = sc_cos(psi), sn = sc_sin(psi);
    const sc_real_t T[4] = {cs, sn, -sn, cs};
    const sc_real_t a0 = c->x[SC_X_ATT + 0], a1 = c->x[SC_X_ATT + 1];
    if (sc_ud_transform_leading(&c->ud, 2, T) == SC_OK) {
        c->x[SC_X_ATT + 0] = cs * a0 + sn * a1;
        c->x[SC_X_ATT + 1] = -sn * a0 + cs * a1;
    } else {
        c->cnt.numeric_errors++;
    }
}

/* The magnitude's second-order term given back once the tilt error e that
 * caused it is revealed (docs/MODEL-NOTES.md "The magnitude's second-order
 * term"): the common scale across e took up -|e|^2 / 2g^2, so for the
 * revealed e accumulated in e_rev, Gamma_ii += (|a|^2 - a_i^2) / 2g^2,
 * applied incrementally; the sum restarts once what is still unrevealed
 * (v) is below SC_RELEASE_RESTART of it. */
SC_COLD static void release_magnitude_product(sc_instance_t *c, const sc_real_t eh[3], const sc_real_t v[3])
{
    const sc_real_t k = SC_R(1.0) / (SC_R(2.0) * c->cfg.gravity * c->cfg.gravity
                                     * sc_state_info(SC_X_ACC_GAMMA)->unit->si_per_unit);
    sc_real_t o2 = SC_R(0.0), n2 = SC_R(0.0), left = SC_R(0.0), an[3];
    int i, m;
    for (i = 0; i < 3; i++) {
        an[i] = c->e_rev[i] + eh[i];
        o2 += c->e_rev[i] * c->e_rev[i];
        n2 += an[i] * an[i];
        left += v[i];
    }
    for (m = 0; m < 6; m++) {
        i = sc_acc_gamma_row[m];
        if (i == sc_acc_gamma_col[m] && sc_estimated(c, SC_X_ACC_GAMMA + m) != 0) {
            c->x[SC_X_ACC_GAMMA + m] += ((n2 - an[i] * an[i]) - (o2 - c->e_rev[i] * c->e_rev[i])) * k;
        }
    }
    for (i = 0; i < 3; i++) {
        c->e_rev[i] = left < SC_RELEASE_RESTART * n2 ? SC_R(0.0) : an[i];
    }
}

/* The scale columns are built on g C'^T e3, which is off by the tilt error
 * e = g C'^T (x x e3); the bias states take up dGamma e while the tilt is
 * unresolved. When this cycle's updates move the tilt by dx, the revealed
 * e^ = g C'^T (dx x e3) gives b = B - dGamma e^, a known linear change of
 * the bias states (sc_ud_shear); what is left, dGamma (e - e^), is released
 * as a one-time random walk of the bias variance (docs/MODEL-NOTES.md
 * "Scale products"). O(1) U-D work per acc.gamma state. Not inlined: its
 * frame would sit on sc_cycle_run's deepest path (to the Bierman update). */
SC_COLD static SC_NOINLINE void release_scale_products(sc_instance_t *c, const sc_real_t dx[2])
{
    const sc_model_acc_t *const a = &c->acc_latched;
    const sc_real_t gm = c->cfg.gravity * SC_MRAD; /* m/s^2 per mrad of tilt */
    const sc_real_t kg = sc_state_info(SC_X_ACC_GAMMA)->unit->si_per_unit
                         / sc_state_info(SC_X_ACC_BIAS)->unit->si_per_unit;
    const sc_real_t x0 = c->x[SC_X_ATT], x1 = c->x[SC_X_ATT + 1];
    sc_real_t Pt[4], v[3], eh[3], q[3] = {SC_R(0.0), SC_R(0.0), SC_R(0.0)};
    int i, m;
    if (!(a->T > SC_R(0.0)) || sc_ud_cov_leading(&c->ud, 2, Pt) != SC_OK) {
        return;
    }
    for (i = 0; i < 3; i++) {
        /* column i of the interval's mean C', horizontal rows */
        const sc_real_t c0 = a->G0[i] / a->T, c1 = a->G0[3 + i] / a->T;
        eh[i] = gm * (c0 * dx[1] - c1 * dx[0]);
        /* E[e_i^2] left after the feedback (x: the part not yet applied) */
        v[i] = gm * gm * (c0 * c0 * (Pt[3] + x1 * x1) - SC_R(2.0) * c0 * c1 * (Pt[1] + x0 * x1)
                          + c1 * c1 * (Pt[0] + x0 * x0));
    }
    for (m = 0; m < 6; m++) {
        const int r = SC_X_ACC_BIAS + sc_acc_gamma_row[m], k = SC_X_ACC_GAMMA + m, j = sc_acc_gamma_col[m];
        const sc_real_t drop = c->e_unres[j] - v[j];
        sc_real_t pg;
        if (!sc_estimated(c, r) || !sc_estimated(c, k)) {
            continue;
        }
        if (sc_ud_shear(&c->ud, c->x, r, k, -eh[j] * kg) != SC_OK) {
            c->cnt.numeric_errors++;
        }
        if (drop > SC_R(0.0) && sc_ud_variance(&c->ud, k, &pg) == SC_OK) {
            q[sc_acc_gamma_row[m]] += (pg + c->x[k] * c->x[k]) * kg * kg * drop;
        }
    }
    release_magnitude_product(c, eh, v);
    for (i = 0; i < 3; i++) {
        c->e_unres[i] = v[i];
        /* below a fraction of the precision of the state's D, d + q == d */
        if (q[i] > SC_RELEASE_MIN_EPS * SC_REAL_EPS * c->ud.d[SC_X_ACC_BIAS + i]
            && sc_ud_add_diag(&c->ud, SC_X_ACC_BIAS + i, q[i]) != SC_OK) {
            c->cnt.numeric_errors++;
        }
    }
}

/* The horizontal Earth rate's magnitude is known, U = Omega cos phi; only
 * its direction (the azimuth) is not. The two Earth-rate states keep the
 * error model linear whatever the azimuth, but alone they drop that fact,
 * and with it the gyro bias along the horizontal Earth rate whenever a
 * cycle's table axis leaves it unmodulated (docs/MODEL-NOTES.md "Earth-rate
 * magnitude"). So |u^ + du| = U is used as a scalar measurement of the
 * Earth-rate states along n = u^/|u^|: z = U - |u^|, h = n. Its error is
 * the second-order term du_p^2 / 2U of the error across n, of mean square
 * 3 var_p^2 / 4U^2 (plus a floor, SC_EARTH_MAG_FLOOR_DEGH^2). It is used only
 * while E[q] = var_p / 2U is below SC_EARTH_MAG_BIAS of the a priori gyro
 * bias sigma (a biased constraint would shift the correlated gyro biases
 * for good: the heading trap of docs/MODEL.md) and var_n exceeds
 * SC_EARTH_MAG_GAIN r; r is then raised so that the posterior variance
 * along n is r, and a later, sharper use does not count the constraint
 * twice. O(n): the 2 x 2 block from the factors and, when used, one Bierman
 * update (h in the time update's workspace: no n-vector on the stack). */
SC_COLD static SC_NOINLINE void use_earth_magnitude(sc_instance_t *c)
{
    const int e = SC_X_EARTH;
    const sc_real_t si = sc_state_info(SC_X_EARTH)->unit->si_per_unit;
    const sc_real_t U = c->u_sd[1] / si; /* Omega cos(phi), deg/h */
    const sc_real_t v0 = c->u_hat[0] / si, v1 = c->u_hat[1] / si;
    const sc_real_t vn = sc_sqrt(v0 * v0 + v1 * v1);
    const sc_real_t floor2 = SC_EARTH_MAG_FLOOR_DEGH * SC_EARTH_MAG_FLOOR_DEGH;
    sc_real_t *const h = c->ws.top;
    sc_real_t P[3], n0, n1, var_n, var_p, r, nu = SC_R(0.0), s = SC_R(1.0);
    int j;
    if (!(vn > SC_R(0.5) * U) || !sc_estimated(c, SC_X_GYRO_BIAS)
        || sc_ud_cov_pair(&c->ud, e, P) != SC_OK) {
        return;
    }
    n0 = v0 / vn;
    n1 = v1 / vn;
    var_n = n0 * n0 * P[0] + SC_R(2.0) * n0 * n1 * P[1] + n1 * n1 * P[2];
    var_p = n1 * n1 * P[0] - SC_R(2.0) * n0 * n1 * P[1] + n0 * n0 * P[2];
    r = SC_R(0.75) * var_p * var_p / (U * U) + floor2;
    if (!(var_p < SC_R(2.0) * U * SC_EARTH_MAG_BIAS * c->cfg.sigma0[SC_X_GYRO_BIAS])
        || !(var_n > SC_EARTH_MAG_GAIN * r)) {
        return;
    }
    r = r * var_n / (var_n - r);
    for (j = 0; j < NS; j++) {
        h[j] = SC_R(0.0);
    }
    h[e] = n0;
    h[e + 1] = n1;
    if (sc_ud_bierman_update(&c->ud, c->x, h, U - vn, r, c->cfg.gate_chi2, &nu, &s)
        == SC_E_REJECTED) {
        c->cnt.meas_rejected++; /* the estimate contradicts a known constant */
    }
}

/* Clears the columns of the groups held fixed in three rows of n. */
SC_SMALL static void clear_fixed(const sc_instance_t *c, sc_real_t *rows)
{
    int i, k;
    for (k = c->cfg.groups == SC_GROUP_ALL ? NS : SC_N_NAV; k < NS; k++) {
        if (!sc_estimated(c, k)) {
            for (i = 0; i < 3; i++) {
                rows[i * NS + k] = SC_R(0.0);
            }
        }
    }
}

/* The interval's rows; the columns of groups held fixed cleared. */
SC_SMALL static sc_status_t build_rows(sc_instance_t *c)
{
    sc_model_env_t env;
    sc_model_rows_t *const o = &c->rows;
    sc_status_t st;
    env.gravity = c->cfg.gravity;
    env.u_hat[0] = c->u_hat_latched[0];
    env.u_hat[1] = c->u_hat_latched[1];
    env.u_hat[2] = c->u_hat_latched[2];
    env.gyro_arw = c->cfg.gyro_arw;
    env.acc_vrw = c->cfg.acc_vrw;
    env.dv_lsb = c->cfg.dv_lsb;
    st = sc_model_build(&c->acc_latched, &c->comp_latched, &c->temps_latched, &env,
                        c->dv_ref_latched, o);
    if (st != SC_OK) {
        return st;
    }
    clear_fixed(c, o->phi_top);
    clear_fixed(c, o->H);
    return SC_OK;
}

/* Bias instability: the biases' random walk over the interval, on each
 * estimated bias state's variance (exact in U-D form, O(k^2) for state k). */
SC_COLD static SC_NOINLINE void bias_walk(sc_instance_t *c)
{
    int i;
    for (i = 0; i < 6; i++) {
        const int k = i < 3 ? SC_X_ACC_BIAS + i : SC_X_GYRO_BIAS + i - 3;
        const sc_real_t s = i < 3 ? c->cfg.acc_bias_rw / SC_MG : c->cfg.gyro_bias_rw / SC_DEGH;
        if (s > SC_R(0.0) && sc_estimated(c, k)
            && sc_ud_add_diag(&c->ud, k, s * s * c->acc_latched.T) != SC_OK) {
            c->cnt.numeric_errors++;
        }
    }
}

/* Mean and factors over the interval: x_att <- A x_att + B x_rest. An
 * interval a hand moved the unit in adds attitude noise in proportion to the
 * angle turned (docs/MODEL-NOTES.md "Hand motion"). */
SC_SMALL static sc_status_t propagate(sc_instance_t *c)
{
    const sc_model_rows_t *const o = &c->rows;
    static const sc_real_t Ga[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    sc_real_t q[3] = {o->q_att_mrad2, o->q_att_mrad2, o->q_att_mrad2};
    sc_real_t xa[3];
    int i, k;
    if (c->moving_latched != 0u) {
        const sc_real_t a = sc_model_acc_turn(&c->acc_latched) / SC_MRAD
                            * (c->cfg.grade == SC_GRADE_CONSUMER ? SC_MOTION_ATT_NOISE_CONSUMER
                                                                 : SC_MOTION_ATT_NOISE);
        for (i = 0; i < 3; i++) {
            q[i] += a * a;
        }
    }
    for (i = 0; i < 3; i++) {
        sc_real_t s = SC_R(0.0);
        for (k = 0; k < NS; k++) {
            s += o->phi_top[i * NS + k] * c->x[k];
        }
        xa[i] = s;
    }
    for (i = 0; i < 3; i++) {
        c->x[i] = xa[i];
    }
    {
        const sc_status_t st = sc_ud_time_update_structured(&c->ud, 3, o->phi_top, 3, Ga, q, &c->ws);
        if (st == SC_OK) {
            bias_walk(c);
        }
        return st;
    }
}

/* How many of the three components to use: 0 without temperatures (the
 * temperature terms cannot be modelled: the interval only propagates,
 * counted at the latch as no_temperature) or while a hand moves the unit
 * (counted there as moving), 2 while the magnitude is
 * deferred, else 3 (with rows.r3_mg2 set by sc_model_magnitude). */
SC_SMALL static int components(sc_instance_t *c)
{
    sc_real_t Pt[4];
    int n = 3;
    if (sc_ud_cov_leading(&c->ud, 2, Pt) == SC_OK) {
        const sc_real_t xt[2] = {c->x[0], c->x[1]};
        if (sc_model_magnitude(Pt, xt, c->cfg.gravity, c->acc_latched.T, &c->rows) != 0) {
            n = 2;
            c->cnt.meas_deferred++;
        }
    }
    return c->temps_missing_latched || c->moving_latched != 0u ? 0 : n;
}

/* The innovation statistics of the health checks. */
SC_SMALL static void health_stats(sc_instance_t *c, int i, sc_real_t nu, sc_real_t s)
{
    const sc_real_t clip = (sc_real_t)SC_HEALTH_MEAN_CLIP;
    sc_real_t q = nu * nu / s;
    if (!(q < (sc_real_t)SC_HEALTH_NIS_CLIP)) {
        q = (sc_real_t)SC_HEALTH_NIS_CLIP;
    }
    c->nis += (q - c->nis) * (SC_R(1.0) / (sc_real_t)SC_HEALTH_NIS_WINDOW);
    if (i < 2) {
        sc_real_t e = nu / sc_sqrt(s);
        e = e > clip ? clip : (e < -clip ? -clip : e);
        c->nu_mean[i] += (e - c->nu_mean[i]) * (SC_R(1.0) / (sc_real_t)SC_HEALTH_MEAN_WINDOW);
    }
}

/* The gated scalar updates. */
SC_SMALL static SC_NOINLINE void measure(sc_instance_t *c, int nmeas)
{
    const sc_model_rows_t *const o = &c->rows;
    int i;
    for (i = 0; i < nmeas; i++) {
        sc_real_t nu = SC_R(0.0), s = SC_R(1.0);
        const sc_status_t st = sc_ud_bierman_update(&c->ud, c->x, &o->H[i * NS], o->z[i],
                                                    i == 2 ? o->r3_mg2 : o->r_mg2,
                                                    c->cfg.gate_chi2, &nu, &s);
        if (st == SC_OK) {
            c->cnt.meas_used++;
        } else if (st == SC_E_REJECTED) {
            c->cnt.meas_rejected++;
        } else {
            c->cnt.numeric_errors++;
            continue;
        }
        health_stats(c, i, nu, s);
    }
}

SC_COLD void sc_cycle_rest_rate(sc_instance_t *c)
{
    sc_model_rows_t *const o = &c->rows; /* free: no cycle runs before the next latch */
    const sc_comp_t *const comp = &c->comp; /* the first interval's, from this rest's temperatures */
    const sc_real_t T = (sc_real_t)c->rest.run_samples / c->cfg.sample_rate_hz;
    const sc_real_t se = c->cfg.sigma0[SC_X_GYRO_THETA] * SC_R(1e-6) * SC_EARTH_RATE_RAD_S;
    const sc_real_t *const up = &c->C_prev[6]; /* the computed frame's vertical, body axes */
    sc_real_t w[3], f[3], e[3], wc[3], z = -c->u_hat[2];
    int k;
    if (sc_rest_means(&c->rest, &c->cfg, w, f) != SC_OK) {
        return;
    }
    for (k = 0; k < 3; k++) {
        e[k] = w[k] - comp->bg[k];
    }
    sc_mat3_mul_vec(comp->Mg, e, wc);
    (void)memset(o->H, 0, sizeof o->H);
    for (k = 0; k < 3; k++) {
        /* (C' Mg)[U][k]: a bias error's vertical part */
        const sc_real_t m = up[0] * comp->Mg[k] + up[1] * comp->Mg[3 + k] + up[2] * comp->Mg[6 + k];
        z += up[k] * wc[k];
        o->H[SC_X_GYRO_BIAS + k] = m;
        o->H[SC_X_GYRO_BIAS_TC + k] = m * c->temps.dT_g[k];
        o->H[SC_X_GYRO_BIAS_TDOT + k] = m * c->temps.Tdot_g[k];
    }
    o->z[0] = z / SC_DEGH;
    clear_fixed(c, o->H);
    o->r_mg2 = (c->cfg.gyro_arw * c->cfg.gyro_arw / T + se * se) / (SC_DEGH * SC_DEGH);
    measure(c, 1);
}

/* Divergence detection and recovery, after every cycle's updates
 * (docs/RELIABILITY.md "Filter health"):
 * - a D element not finite and > 0 (a safety net against corrupted
 *   memory: the U-D operations cannot produce one) restarts from its a
 *   priori variance;
 * - innovations too large for the covariance (NIS mean above
 *   SC_HEALTH_NIS_MAX) re-inflate: all D scaled by that mean, within
 *   [SC_HEALTH_INFLATE_MIN, SC_HEALTH_INFLATE_MAX] (exact in U-D form,
 *   correlations kept); the statistic restarts at 1;
 * - biased innovations (the running means of the normalised horizontal
 *   innovations longer than SC_HEALTH_MEAN_MAX) are counted in
 *   innov_biased and reported, not acted on (re-inflating on them helps a
 *   bias jump and hurts an imperfect lever-arm model);
 * - an attitude estimate beyond SC_HEALTH_ATT_MAX_MRAD resets the frame
 *   states, as after a re-mount.
 * Each is counted in reinflations; sc_get_result reports the health. */
SC_COLD static void check_health(sc_instance_t *c)
{
    const uint32_t nmeas = c->cnt.meas_used + c->cnt.meas_rejected;
    int i, bad = 0;
    for (i = 0; i < NS; i++) {
        if (!(c->ud.d[i] > SC_R(0.0)) || !sc_isfinite(c->ud.d[i])) {
            c->ud.d[i] = c->cfg.sigma0[i] * c->cfg.sigma0[i];
            bad = 1;
        }
    }
    if (bad != 0) {
        c->cnt.numeric_errors++;
        c->cnt.reinflations++;
        c->meas_at_reinflation = nmeas;
    }
    {
        const sc_real_t m2 = c->nu_mean[0] * c->nu_mean[0] + c->nu_mean[1] * c->nu_mean[1];
        const sc_real_t mmax = (sc_real_t)SC_HEALTH_MEAN_MAX;
        sc_real_t k = SC_R(0.0);
        if (c->nis > (sc_real_t)SC_HEALTH_NIS_MAX) {
            k = c->nis;
        }
        if (m2 > mmax * mmax) {
            c->cnt.innov_biased++;
            c->nu_mean[0] = SC_R(0.0);
            c->nu_mean[1] = SC_R(0.0);
        }
        if (k > SC_R(0.0)) {
            const sc_real_t kmin = (sc_real_t)SC_HEALTH_INFLATE_MIN;
            const sc_real_t kmax = (sc_real_t)SC_HEALTH_INFLATE_MAX;
            k = k < kmin ? kmin : (k > kmax ? kmax : k);
            for (i = 0; i < NS; i++) {
                c->ud.d[i] *= k;
            }
            c->nis = SC_R(1.0);
            c->nu_mean[0] = SC_R(0.0);
            c->nu_mean[1] = SC_R(0.0);
            c->cnt.reinflations++;
            c->meas_at_reinflation = nmeas;
        }
    }
    {
        const sc_real_t a2 = c->x[SC_X_ATT] * c->x[SC_X_ATT] + c->x[SC_X_ATT + 1] * c->x[SC_X_ATT + 1]
                             + c->x[SC_X_ATT + 2] * c->x[SC_X_ATT + 2];
        if (!(a2 < (sc_real_t)SC_HEALTH_ATT_MAX_MRAD * (sc_real_t)SC_HEALTH_ATT_MAX_MRAD)) {
            if (sc_cycle_reset_frame(c) != SC_OK) {
                c->cnt.numeric_errors++;
            }
            c->cnt.reinflations++;
            c->meas_at_reinflation = nmeas;
        }
    }
}

SC_SMALL sc_status_t sc_cycle_run(sc_instance_t *c)
{
    sc_real_t x_applied[NS], dx[2];
    sc_status_t st;
    int i, nmeas;
    for (i = 0; i < NS; i++) {
        x_applied[i] = c->x[i]; /* applied when the interval was latched */
    }
    st = build_rows(c);
    if (st == SC_OK) {
        st = propagate(c);
    }
    if (st != SC_OK) {
        c->cnt.numeric_errors++;
        return st;
    }
    nmeas = components(c);
    dx[0] = c->x[SC_X_ATT];
    dx[1] = c->x[SC_X_ATT + 1];
    measure(c, nmeas);
    dx[0] = c->x[SC_X_ATT] - dx[0]; /* what this cycle's updates moved the tilt */
    dx[1] = c->x[SC_X_ATT + 1] - dx[1];
    /* now relative to what was applied at the latch */
    for (i = 0; i < NS; i++) {
        if (i >= 3 || c->att_applied) {
            c->x[i] -= x_applied[i];
        }
    }
    if (nmeas > 0) {
        release_scale_products(c, dx);
    }
    if (c->att_applied != 0 && x_applied[SC_X_ATT + 2] != SC_R(0.0)) {
        turn_tilt(c, x_applied[SC_X_ATT + 2] * SC_MRAD);
    }
    if (nmeas > 0) {
        use_earth_magnitude(c);
    }
    check_health(c);
    c->cnt.cycles++;
    return SC_OK;
}

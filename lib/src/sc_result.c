/* sc_result.c - what a calibration has learned, read out (sc_get_result,
 * the store's result record) and applied (navigation mode). */
#include <string.h>
#include "sc_instance.h"
#include "sc_model.h"
#include "sc_math.h"
#include "sc_attr.h"

#define NS SC_N_STATES

SC_COLD sc_status_t sc_instance_sigmas(const sc_instance_t *c, sc_real_t sigma[SC_N_STATES])
{
    sc_real_t var[NS];
    sc_status_t st;
    int i;
    st = sc_ud_variances(&c->ud, var);
    if (st != SC_OK) {
        return st;
    }
    for (i = 0; i < NS; i++) {
        sigma[i] = var[i] > SC_R(0.0) ? sc_sqrt(var[i]) : SC_R(0.0);
    }
    return SC_OK;
}


/* The first that applies: the filter never ran a cycle; it ran but used no
 * measurement; a numeric error occurred; it re-inflated too often; its
 * innovations were biased; it re-inflated recently; else ok. */
SC_COLD static sc_health_t health_of(const sc_instance_t *c)
{
    const sc_counters_t *const k = &c->cnt;
    if (k->cycles == 0u) {
        return SC_HEALTH_NOT_STARTED;
    }
    if (k->meas_used == 0u) {
        return SC_HEALTH_NO_MEASUREMENT;
    }
    if (k->numeric_errors > 0u) {
        return SC_HEALTH_NUMERIC_ERROR;
    }
    if (k->reinflations > (uint32_t)SC_HEALTH_MAX_REINFLATIONS) {
        return SC_HEALTH_DIVERGED;
    }
    if (k->innov_biased > 0u) {
        return SC_HEALTH_INCONSISTENT;
    }
    if (k->reinflations > 0u
        && k->meas_used + k->meas_rejected - c->meas_at_reinflation < (uint32_t)SC_HEALTH_NIS_WINDOW) {
        return SC_HEALTH_RECOVERING;
    }
    return SC_HEALTH_OK;
}

SC_COLD sc_status_t sc_get_result(const sc_calib_t *cal, sc_result_t *r)
{
    const sc_instance_t *const c = sc_inspect(cal);
    sc_real_t sig[NS];
    sc_status_t st;
    int i;
    if (cal == NULL || r == NULL) {
        return SC_E_ARG;
    }
    (void)memset(r, 0, sizeof *r);
    st = sc_instance_sigmas(c, sig);
    if (st != SC_OK) {
        return st;
    }
    r->phase = c->phase;
    r->n = SC_N_PARAMS;
    for (i = 0; i < SC_N_PARAMS; i++) {
        const int k = SC_N_NAV + i;
        const sc_state_info_t *inf = sc_state_info(k);
        r->value[i] = (c->p[k] + c->x[k]) * inf->unit->si_per_unit;
        r->sigma[i] = sig[k] * inf->unit->si_per_unit;
        r->sigma0[i] = c->cfg.sigma0[k] * inf->unit->si_per_unit;
        r->name[i] = inf->name;
        r->unit[i] = inf->unit->si_unit;
    }
    for (i = 0; i < 3; i++) {
        r->att_sigma_rad[i] = sig[SC_X_ATT + i] * SC_MRAD;
    }
    for (i = 0; i < 2; i++) {
        r->earth_h[i] = c->u_hat[i] + c->x[SC_X_EARTH + i] * SC_DEGH;
        r->earth_sigma[i] = sig[SC_X_EARTH + i] * SC_DEGH;
    }
    r->t_ref_c = c->cfg.t_ref_c;
    r->duration_s = c->duration_s;
    r->counters = c->cnt;
    r->nis = c->nis;
    r->health = health_of(c);
    r->groups_fixed = ~c->cfg.groups & SC_GROUP_ALL;
    if (c->cnt.cycles > 0u && c->cnt.no_temperature == c->cnt.cycles && c->temps_absent) {
        r->groups_unobserved = c->cfg.groups & SC_GROUP_TEMPERATURE;
    }
    return sc_thermal_get_stats(&c->thermal, &r->thermal);
}

SC_COLD const char *sc_health_str(sc_health_t h)
{
    static const char *const k_words[] = {"ok", "recovering", "diverged", "inconsistent",
                                          "not_started", "no_measurement", "numeric_error"};
    const unsigned i = (unsigned)h;
    return i < sizeof k_words / sizeof k_words[0] ? k_words[i] : "unknown";
}

SC_COLD sc_status_t sc_coeffs_from_calib(const sc_calib_t *cal, sc_coeffs_t *out)
{
    const sc_instance_t *const c = sc_inspect(cal);
    int i;
    if (cal == NULL || out == NULL) {
        return SC_E_ARG;
    }
    for (i = 0; i < NS; i++) {
        out->p[i] = i < SC_N_NAV ? SC_R(0.0) : c->p[i] + c->x[i];
    }
    out->t_ref_c = c->cfg.t_ref_c;
    return SC_OK;
}

sc_status_t sc_compensate(const sc_coeffs_t *k, const sc_real_t dtheta_lsb,
                          const sc_real_t dv_lsb, const int32_t dtheta_counts[3],
                          const int32_t dv_counts[3], sc_real_t dt_s,
                          const sc_real_t temp_c[6], const sc_real_t temp_rate_c_s[6],
                          sc_real_t dtheta_out[3], sc_real_t dv_out[3])
{
    sc_model_temps_t t;
    sc_comp_t comp;
    sc_real_t rth[3], rv[3], cth[3], cv[3];
    sc_status_t st;
    int i;
    if (k == NULL || dtheta_counts == NULL || dv_counts == NULL || temp_c == NULL
        || temp_rate_c_s == NULL || dtheta_out == NULL || dv_out == NULL) {
        return SC_E_ARG;
    }
    if (!(dt_s > SC_R(0.0)) || !sc_isfinite(dt_s) || !(dtheta_lsb > SC_R(0.0))
        || !sc_isfinite(dtheta_lsb) || !(dv_lsb > SC_R(0.0)) || !sc_isfinite(dv_lsb)) {
        return SC_E_ARG;
    }
    for (i = 0; i < 3; i++) {
        t.dT_a[i] = temp_c[i] - k->t_ref_c;
        t.dT_g[i] = temp_c[3 + i] - k->t_ref_c;
        t.Tdot_g[i] = temp_rate_c_s[3 + i];
        rth[i] = (sc_real_t)dtheta_counts[i] * dtheta_lsb;
        rv[i] = (sc_real_t)dv_counts[i] * dv_lsb;
    }
    st = sc_model_comp(k->p, &t, &comp);
    if (st != SC_OK) {
        return st;
    }
    sc_model_correction(&comp, rth, rv, dt_s, NULL, cth, cv);
    for (i = 0; i < 3; i++) {
        dtheta_out[i] = rth[i] + cth[i];
        dv_out[i] = rv[i] + cv[i];
    }
    return SC_OK;
}


/*
 * sc_thermal_ref.c - the temperature estimator's predicted steady-state
 * behaviour (sc_thermal.h, ESTIMATOR): what the tests measure the
 * estimator against and tools print; no filter path needs it, so it is
 * built into the host library and the test images only.
 */
#include "sc_thermal_priv.h"
#include "sc_attr.h"

SC_COLD sc_status_t sc_thermal_expected(const sc_thermal_config_t *cfg, int32_t period_us,
                                sc_thermal_expect_t *out)
{
    sc_real_t r, w0;
    if (cfg == NULL || out == NULL || !noise_ok(cfg->lsb_c, cfg->noise_c) ||
        !sc_isfinite(cfg->rate_psd) || !(cfg->rate_psd > SC_R(0.0)) || period_us <= 0 ||
        period_us > 10000000) {
        return SC_E_ARG;
    }
    r = meas_var(cfg->lsb_c, cfg->noise_c) * (sc_real_t)period_us * US_TO_S;
    w0 = sc_sqrt(sc_sqrt(cfg->rate_psd / r));
    out->bandwidth_rad_s = w0;
    out->lag_s = SQRT2 / w0;
    out->rate_noise_c_s = sc_sqrt(r * w0 * w0 * w0 / (SC_R(2.0) * SQRT2));
    out->temp_noise_c = sc_sqrt(r * SC_R(3.0) * w0 / (SC_R(2.0) * SQRT2));
    return SC_OK;
}

SC_COLD sc_status_t sc_thermal_tune_for_lag(sc_thermal_config_t *cfg, sc_real_t lag_s,
                                    int32_t period_us)
{
    sc_real_t w0, w2, dt;
    if (cfg == NULL || !noise_ok(cfg->lsb_c, cfg->noise_c) || !sc_isfinite(lag_s) ||
        !(lag_s > SC_R(0.0)) || lag_s > SC_R(1000.0) || period_us <= 0 ||
        period_us > 10000000) {
        return SC_E_ARG;
    }
    dt = (sc_real_t)period_us * US_TO_S;
    w0 = SQRT2 / lag_s;
    w2 = w0 * w0;
    cfg->rate_psd = w2 * w2 * meas_var(cfg->lsb_c, cfg->noise_c) * dt;
    return SC_OK;
}

/* sc_config.c - the grades' default configuration and the one validation
 * of a configuration (sc_init, sc_checkpoint_load). */
#include <stddef.h>
#include <string.h>
#include "sc_instance.h"
#include "sc_math.h"
#include "sc_attr.h"

SC_COLD sc_status_t sc_config_default(sc_config_t *cfg, sc_grade_t grade)
{
    sc_grade_noise_t nz;
    int i;
    if (cfg == NULL || sc_grade_noise(grade, &nz) != SC_OK) {
        return SC_E_ARG;
    }
    (void)memset(cfg, 0, sizeof *cfg);
    cfg->grade = grade;
    cfg->sample_rate_hz = SC_R(100.0);
    cfg->dtheta_lsb = (sc_real_t)1e-7;
    cfg->dtheta_lsb_lo = (sc_real_t)(1e-7 - (double)(sc_real_t)1e-7);
    cfg->dv_lsb = (sc_real_t)1e-6;
    cfg->temp_lsb_c = SC_R(1.0) / SC_R(256.0);
    cfg->latitude_rad = SC_R(0.97302106); /* 55.75 deg */
    cfg->gravity = SC_R(9.8155);
    cfg->t_ref_c = SC_R(25.0);
    cfg->filter_period_us = 100000;
    cfg->groups = SC_GROUP_ALL;
    for (i = 0; i < SC_N_STATES; i++) {
        cfg->sigma0[i] = sc_state_sigma0(i, grade);
        cfg->p0[i] = SC_R(0.0);
    }
    cfg->sigma0[SC_X_ATT + 2] = SC_AZIMUTH_SIGMA0_MRAD;
    cfg->gyro_arw = nz.gyro_arw;
    cfg->acc_vrw = nz.acc_vrw;
    cfg->gyro_bias_rw = nz.gyro_bias_rw;
    cfg->acc_bias_rw = nz.acc_bias_rw;
    cfg->gate_chi2 = SC_R(25.0);
    cfg->gyrocompass = grade == SC_GRADE_NAV ? 1 : 0;
    cfg->motion = SC_MOTION_TABLE;
    /* a hand-held session's poses last a few seconds */
    cfg->align_s = grade == SC_GRADE_CONSUMER ? 5 : 10;
    cfg->max_bridge = 5;
    cfg->max_rate = SC_R(20.0);
    cfg->max_accel = SC_R(200.0);
    return sc_thermal_config_default(&cfg->thermal);
}

/* The real-valued settings and their ranges; OPEN_LO / OPEN_HI exclude the
 * bound itself. NaN and infinities fail every range. */
#define OPEN_LO 1u
#define OPEN_HI 2u
typedef struct {
    uint16_t offset;
    uint16_t open;
    sc_real_t lo, hi;
} real_range_t;

#define RANGE(field, open, lo, hi) {(uint16_t)offsetof(sc_config_t, field), (open), SC_R(lo), SC_R(hi)}
static const real_range_t k_ranges[] = {
    RANGE(sample_rate_hz, 0u, 1.0, 100000.0),
    RANGE(dtheta_lsb, OPEN_LO, 0.0, 1.0),
    RANGE(dv_lsb, OPEN_LO, 0.0, 10.0),
    RANGE(temp_lsb_c, OPEN_LO, 0.0, 10.0),
    RANGE(gravity, OPEN_LO | OPEN_HI, 1.0, 20.0),
    RANGE(latitude_rad, 0u, -1.5707964, 1.5707964),
    RANGE(t_ref_c, 0u, -100.0, 200.0),
    RANGE(gyro_arw, 0u, 0.0, 1.0),
    RANGE(acc_vrw, 0u, 0.0, 10.0),
    RANGE(gyro_bias_rw, 0u, 0.0, 1e-2),
    RANGE(acc_bias_rw, 0u, 0.0, 1.0),
    RANGE(gate_chi2, 0u, 0.0, 1e6),
    RANGE(max_rate, OPEN_LO | OPEN_HI, 0.0, 1e4),
    RANGE(max_accel, OPEN_LO | OPEN_HI, 0.0, 1e5),
};

SC_COLD static int in_range(sc_real_t x, unsigned open, sc_real_t lo, sc_real_t hi)
{
    const int lo_ok = (open & OPEN_LO) != 0u ? x > lo : x >= lo;
    const int hi_ok = (open & OPEN_HI) != 0u ? x < hi : x <= hi;
    return sc_isfinite(x) && lo_ok && hi_ok;
}

SC_COLD static int int_in(int32_t v, int32_t lo, int32_t hi)
{
    return v >= lo && v <= hi;
}

/* The a priori scale and misalignment values give an invertible
 * compensation: det(I + Gamma) (lower triangular) and det(I + Theta) at
 * least SC_SCALE_DET_MIN (no real sensor is off by a factor of 4). */
SC_COLD static int scales_usable(const sc_real_t p0[SC_N_STATES])
{
    const sc_real_t ppm = sc_state_info(SC_X_ACC_GAMMA)->unit->si_per_unit;
    const sc_real_t *const a = &p0[SC_X_ACC_GAMMA], *const g = &p0[SC_X_GYRO_THETA];
    sc_real_t m[9], det_a, det_g;
    int i;
    det_a = (SC_R(1.0) + a[0] * ppm) * (SC_R(1.0) + a[2] * ppm) * (SC_R(1.0) + a[5] * ppm);
    for (i = 0; i < 9; i++) {
        m[i] = g[i] * ppm + ((i % 4) == 0 ? SC_R(1.0) : SC_R(0.0));
    }
    det_g = m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6])
            + m[2] * (m[3] * m[7] - m[4] * m[6]);
    return sc_fabs(det_a) >= SC_SCALE_DET_MIN && sc_fabs(det_g) >= SC_SCALE_DET_MIN;
}

SC_COLD sc_status_t sc_config_check(const sc_config_t *cfg)
{
    sc_thermal_config_t tc;
    size_t k;
    int i;
    if (cfg == NULL) {
        return SC_E_ARG;
    }
    for (k = 0; k < sizeof k_ranges / sizeof k_ranges[0]; k++) {
        const real_range_t *const r = &k_ranges[k];
        sc_real_t x;
        (void)memcpy(&x, (const uint8_t *)(const void *)cfg + r->offset, sizeof x);
        if (!in_range(x, r->open, r->lo, r->hi)) {
            return SC_E_ARG;
        }
    }
    if ((unsigned)cfg->grade >= (unsigned)SC_GRADE_COUNT
        || !in_range(cfg->dtheta_lsb_lo, 0u, -cfg->dtheta_lsb, cfg->dtheta_lsb)
        || !int_in(cfg->filter_period_us, SC_FILTER_PERIOD_MIN_US, SC_FILTER_PERIOD_MAX_US)
        || (cfg->groups & ~SC_GROUP_ALL) != 0u || !int_in(cfg->gyrocompass, 0, 1)
        || !int_in(cfg->motion, SC_MOTION_TABLE, SC_MOTION_HAND)
        || !int_in(cfg->align_s, 1, 3600) || !int_in(cfg->max_bridge, 0, SC_MAX_BRIDGE)) {
        return SC_E_ARG;
    }
    for (i = 0; i < SC_N_STATES; i++) {
        if (!in_range(cfg->sigma0[i], 0u, SC_SIGMA0_MIN, SC_SIGMA0_MAX)
            || !in_range(cfg->p0[i], 0u, -SC_P0_MAX, SC_P0_MAX)) {
            return SC_E_ARG;
        }
    }
    if (!scales_usable(cfg->p0)) {
        return SC_E_ARG;
    }
    /* the stream's temperature LSB (imu_config_t) is the one that counts */
    tc = cfg->thermal;
    tc.lsb_c = cfg->temp_lsb_c;
    {
        sc_thermal_consts_t tk; /* the whole derivation sc_init will do */
        return sc_thermal_consts(&tc, &tk);
    }
}

/* Which group a parameter state belongs to (bit of SC_GROUP_*). */
SC_COLD static uint32_t group_of(int k)
{
    if (k < SC_X_ACC_GAMMA) { return SC_GROUP_ACC_BIAS; }
    if (k < SC_X_GYRO_BIAS) { return SC_GROUP_ACC_GAMMA; }
    if (k < SC_X_GYRO_THETA) { return SC_GROUP_GYRO_BIAS; }
    if (k < SC_X_ACC_BIAS_TC) { return SC_GROUP_GYRO_THETA; }
    if (k < SC_X_ACC_SCALE_TC) { return SC_GROUP_ACC_BIAS_TC; }
    if (k < SC_X_GYRO_BIAS_TC) { return SC_GROUP_ACC_SCALE_TC; }
    if (k < SC_X_GYRO_SCALE_TC) { return SC_GROUP_GYRO_BIAS_TC; }
    if (k < SC_X_GYRO_BIAS_TDOT) { return SC_GROUP_GYRO_SCALE_TC; }
    if (k < SC_X_END_BASE) { return SC_GROUP_GYRO_BIAS_TDOT; }
    if (k < SC_X_AFTER_LEVER) { return SC_GROUP_LEVER; }
    return SC_GROUP_GYRO_GSENS;
}

SC_SMALL int sc_estimated(const sc_instance_t *c, int k)
{
    return k < SC_N_NAV || (c->cfg.groups & group_of(k)) != 0u;
}

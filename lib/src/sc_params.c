/*
 * sc_params.c - the table of states: names (docs/INTERFACES.md), units,
 * scaling and the nominal grades' a priori sigmas (docs/MODEL.md).
 */
#include <string.h>
#include "sc_params.h"
#include "sc_attr.h"

/* SI value of one internal unit (the others: sc_params.h) */
#define MRAD SC_MRAD
#define MG SC_MG
#define UG SC_UG
#define DEGH SC_DEGH
#define PPM SC_R(1e-6)
#define MM SC_R(1e-3)

#define ROW3(grp, s, e, f) {grp ".x", (s), (e), (f)}, {grp ".y", (s), (e), (f)}, {grp ".z", (s), (e), (f)}

const uint8_t sc_acc_gamma_row[6] = {0, 1, 1, 2, 2, 2};
const uint8_t sc_acc_gamma_col[6] = {0, 0, 1, 0, 1, 2};

static const sc_state_info_t k_states[SC_N_STATES] = {
    ROW3("att", "rad", "mrad", MRAD),
    {"earth.e", "rad/s", "deg/h", DEGH},
    {"earth.n", "rad/s", "deg/h", DEGH},
    ROW3("acc.bias", "m/s^2", "mg", MG),
    {"acc.gamma.xx", "1", "ppm", PPM},
    {"acc.gamma.yx", "1", "ppm", PPM},
    {"acc.gamma.yy", "1", "ppm", PPM},
    {"acc.gamma.zx", "1", "ppm", PPM},
    {"acc.gamma.zy", "1", "ppm", PPM},
    {"acc.gamma.zz", "1", "ppm", PPM},
    ROW3("gyro.bias", "rad/s", "deg/h", DEGH),
    {"gyro.theta.xx", "1", "ppm", PPM},
    {"gyro.theta.xy", "1", "ppm", PPM},
    {"gyro.theta.xz", "1", "ppm", PPM},
    {"gyro.theta.yx", "1", "ppm", PPM},
    {"gyro.theta.yy", "1", "ppm", PPM},
    {"gyro.theta.yz", "1", "ppm", PPM},
    {"gyro.theta.zx", "1", "ppm", PPM},
    {"gyro.theta.zy", "1", "ppm", PPM},
    {"gyro.theta.zz", "1", "ppm", PPM},
    ROW3("acc.bias_tc", "m/s^2/C", "ug/C", UG),
    ROW3("acc.scale_tc", "1/C", "ppm/C", PPM),
    ROW3("gyro.bias_tc", "rad/s/C", "deg/h/C", DEGH),
    ROW3("gyro.scale_tc", "1/C", "ppm/C", PPM),
    ROW3("gyro.bias_tdot", "rad/s/(C/s)", "deg/h/(C/s)", DEGH),
#if SC_WITH_LEVER
    ROW3("lever", "m", "mm", MM),
#endif
#if SC_WITH_GSENS
    {"gyro.gsens.xx", "rad/s/(m/s^2)", "deg/h/g", DEGH / SC_R(9.80665)},
    {"gyro.gsens.xy", "rad/s/(m/s^2)", "deg/h/g", DEGH / SC_R(9.80665)},
    {"gyro.gsens.xz", "rad/s/(m/s^2)", "deg/h/g", DEGH / SC_R(9.80665)},
    {"gyro.gsens.yx", "rad/s/(m/s^2)", "deg/h/g", DEGH / SC_R(9.80665)},
    {"gyro.gsens.yy", "rad/s/(m/s^2)", "deg/h/g", DEGH / SC_R(9.80665)},
    {"gyro.gsens.yz", "rad/s/(m/s^2)", "deg/h/g", DEGH / SC_R(9.80665)},
    {"gyro.gsens.zx", "rad/s/(m/s^2)", "deg/h/g", DEGH / SC_R(9.80665)},
    {"gyro.gsens.zy", "rad/s/(m/s^2)", "deg/h/g", DEGH / SC_R(9.80665)},
    {"gyro.gsens.zz", "rad/s/(m/s^2)", "deg/h/g", DEGH / SC_R(9.80665)},
#endif
};

/* The grades' a priori sigmas (docs/MODEL.md "Nominal grades"), internal
 * units, one row per group of states: a group runs from its first state to
 * the next group's. */
static const uint8_t k_group_first[] = {
    SC_X_ATT, SC_X_EARTH, SC_X_ACC_BIAS, SC_X_ACC_GAMMA, SC_X_GYRO_BIAS, SC_X_GYRO_THETA,
    SC_X_ACC_BIAS_TC, SC_X_ACC_SCALE_TC, SC_X_GYRO_BIAS_TC, SC_X_GYRO_SCALE_TC,
    SC_X_GYRO_BIAS_TDOT,
#if SC_WITH_LEVER
    SC_X_LEVER,
#endif
#if SC_WITH_GSENS
    SC_X_GYRO_GSENS,
#endif
};
static const sc_real_t k_group_sigma0[][SC_GRADE_COUNT] = {
    /* nav         mems          consumer */
    {SC_R(5.0), SC_R(30.0), SC_R(100.0)},       /* att, mrad: the tilt levelling leaves, about
                                                   bias / g (sc_config_default sets the
                                                   azimuth's, SC_AZIMUTH_SIGMA0_MRAD) */
    {SC_R(6.0), SC_R(6.0), SC_R(6.0)},          /* earth: the whole horizontal rate */
    {SC_R(1.0), SC_R(10.0), SC_R(50.0)},        /* acc.bias, mg */
    {SC_R(300.0), SC_R(3000.0), SC_R(30000.0)}, /* acc.gamma, ppm */
    {SC_R(1.0), SC_R(50.0), SC_R(7200.0)},      /* gyro.bias, deg/h */
    {SC_R(300.0), SC_R(3000.0), SC_R(30000.0)}, /* gyro.theta, ppm */
    {SC_R(20.0), SC_R(100.0), SC_R(500.0)},     /* acc.bias_tc, ug/C */
    {SC_R(20.0), SC_R(100.0), SC_R(300.0)},     /* acc.scale_tc, ppm/C */
    {SC_R(0.1), SC_R(1.0), SC_R(100.0)},        /* gyro.bias_tc, deg/h/C */
    {SC_R(10.0), SC_R(100.0), SC_R(300.0)},     /* gyro.scale_tc, ppm/C */
    {SC_R(30.0), SC_R(30.0), SC_R(300.0)},      /* gyro.bias_tdot, deg/h/(C/s) */
#if SC_WITH_LEVER
    {SC_R(500.0), SC_R(500.0), SC_R(500.0)},    /* lever, mm: position not known */
#endif
#if SC_WITH_GSENS
    {SC_R(1.0), SC_R(10.0), SC_R(100.0)},       /* gyro.gsens, deg/h/g */
#endif
};

SC_COLD sc_real_t sc_state_sigma0(int i, sc_grade_t grade)
{
    int k = (int)(sizeof k_group_first / sizeof k_group_first[0]);
    if (i < 0 || i >= SC_N_STATES || (unsigned)grade >= (unsigned)SC_GRADE_COUNT) {
        return SC_R(0.0);
    }
    while (i < (int)k_group_first[--k]) {
    }
    return k_group_sigma0[k][grade];
}

SC_COLD const sc_state_info_t *sc_state_info(int i)
{
    if (i < 0 || i >= SC_N_STATES) {
        return NULL;
    }
    return &k_states[i];
}

SC_COLD int sc_state_index(const char *name)
{
    int i;
    if (name == NULL) {
        return -1;
    }
    for (i = 0; i < SC_N_STATES; i++) {
        if (strcmp(k_states[i].name, name) == 0) {
            return i;
        }
    }
    return -1;
}

/* deg/sqrt(h) -> rad/sqrt(s): pi/180/60; deg/h -> rad/s: SC_DEGH */
#define DEGRTH SC_R(2.908882086657216e-4)

/* The grades' noise densities and bias random walks, SI (docs/MODEL.md
 * "Nominal grades"): gyro ARW, accelerometer VRW, gyro and accelerometer
 * bias random walk (a low-cost part's bias wanders by about 5 deg/h and
 * 50 ug with a 100 s correlation time: s sqrt(2 / tau) as a random walk). */
static const sc_real_t k_grade_noise[SC_GRADE_COUNT][4] = {
    {SC_R(0.005) * DEGRTH, SC_R(20.0) * UG, SC_R(0.0), SC_R(0.0)},
    {SC_R(0.15) * DEGRTH, SC_R(60.0) * UG, SC_R(0.0), SC_R(0.0)},
    {SC_R(0.5) * DEGRTH, SC_R(200.0) * UG, SC_R(0.7) * DEGH, SC_R(7.0) * UG},
};

SC_COLD sc_status_t sc_grade_noise(sc_grade_t grade, sc_grade_noise_t *out)
{
    if (out == NULL || (unsigned)grade >= (unsigned)SC_GRADE_COUNT) {
        return SC_E_ARG;
    }
    out->gyro_arw = k_grade_noise[grade][0];
    out->acc_vrw = k_grade_noise[grade][1];
    out->gyro_bias_rw = k_grade_noise[grade][2];
    out->acc_bias_rw = k_grade_noise[grade][3];
    return SC_OK;
}

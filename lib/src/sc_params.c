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

#define ROW3(grp, u) {grp ".x", (u)}, {grp ".y", (u)}, {grp ".z", (u)}

const uint8_t sc_acc_gamma_row[6] = {0, 1, 1, 2, 2, 2};
const uint8_t sc_acc_gamma_col[6] = {0, 0, 1, 0, 1, 2};

static const sc_unit_t U_MRAD = {"rad", "mrad", MRAD};
static const sc_unit_t U_DEGH = {"rad/s", "deg/h", DEGH};
static const sc_unit_t U_MG = {"m/s^2", "mg", MG};
static const sc_unit_t U_PPM = {"1", "ppm", PPM};
static const sc_unit_t U_UG_C = {"m/s^2/C", "ug/C", UG};
static const sc_unit_t U_PPM_C = {"1/C", "ppm/C", PPM};
static const sc_unit_t U_DEGH_C = {"rad/s/C", "deg/h/C", DEGH};
static const sc_unit_t U_DEGH_CS = {"rad/s/(C/s)", "deg/h/(C/s)", DEGH};
#if SC_WITH_LEVER
static const sc_unit_t U_MM = {"m", "mm", MM};
#endif
#if SC_WITH_GSENS
static const sc_unit_t U_DEGH_G = {"rad/s/(m/s^2)", "deg/h/g", DEGH / SC_R(9.80665)};
#endif

static const sc_state_info_t k_states[SC_N_STATES] = {
    ROW3("att", &U_MRAD),
    {"earth.e", &U_DEGH},
    {"earth.n", &U_DEGH},
    ROW3("acc.bias", &U_MG),
    {"acc.gamma.xx", &U_PPM},
    {"acc.gamma.yx", &U_PPM},
    {"acc.gamma.yy", &U_PPM},
    {"acc.gamma.zx", &U_PPM},
    {"acc.gamma.zy", &U_PPM},
    {"acc.gamma.zz", &U_PPM},
    ROW3("gyro.bias", &U_DEGH),
    {"gyro.theta.xx", &U_PPM},
    {"gyro.theta.xy", &U_PPM},
    {"gyro.theta.xz", &U_PPM},
    {"gyro.theta.yx", &U_PPM},
    {"gyro.theta.yy", &U_PPM},
    {"gyro.theta.yz", &U_PPM},
    {"gyro.theta.zx", &U_PPM},
    {"gyro.theta.zy", &U_PPM},
    {"gyro.theta.zz", &U_PPM},
    ROW3("acc.bias_tc", &U_UG_C),
    ROW3("acc.scale_tc", &U_PPM_C),
    ROW3("gyro.bias_tc", &U_DEGH_C),
    ROW3("gyro.scale_tc", &U_PPM_C),
    ROW3("gyro.bias_tdot", &U_DEGH_CS),
#if SC_WITH_LEVER
    ROW3("lever", &U_MM),
#endif
#if SC_WITH_GSENS
    {"gyro.gsens.xx", &U_DEGH_G}, {"gyro.gsens.xy", &U_DEGH_G}, {"gyro.gsens.xz", &U_DEGH_G},
    {"gyro.gsens.yx", &U_DEGH_G}, {"gyro.gsens.yy", &U_DEGH_G}, {"gyro.gsens.yz", &U_DEGH_G},
    {"gyro.gsens.zx", &U_DEGH_G}, {"gyro.gsens.zy", &U_DEGH_G}, {"gyro.gsens.zz", &U_DEGH_G},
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

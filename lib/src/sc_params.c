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

#define ROW3(grp, s, e, f, n, m, k) \
    {grp ".x", (s), (e), (f), {(n), (m), (k)}}, {grp ".y", (s), (e), (f), {(n), (m), (k)}}, \
    {grp ".z", (s), (e), (f), {(n), (m), (k)}}

/* Attitude sigmas are placeholders: alignment sets the real ones. */
const uint8_t sc_acc_gamma_row[6] = {0, 1, 1, 2, 2, 2};
const uint8_t sc_acc_gamma_col[6] = {0, 0, 1, 0, 1, 2};

static const sc_state_info_t k_states[SC_N_STATES] = {
    ROW3("att", "rad", "mrad", MRAD, SC_R(1.0), SC_R(10.0), SC_R(10.0)),
    /* horizontal Earth rate in the computed frame: a priori the whole
     * horizontal rate (azimuth unknown); alignment sets the real values */
    {"earth.e", "rad/s", "deg/h", DEGH, {SC_R(6.0), SC_R(6.0), SC_R(6.0)}},
    {"earth.n", "rad/s", "deg/h", DEGH, {SC_R(6.0), SC_R(6.0), SC_R(6.0)}},
    ROW3("acc.bias", "m/s^2", "mg", MG, SC_R(1.0), SC_R(10.0), SC_R(50.0)),
    {"acc.gamma.xx", "1", "ppm", PPM, {SC_R(300.0), SC_R(3000.0), SC_R(30000.0)}},
    {"acc.gamma.yx", "1", "ppm", PPM, {SC_R(300.0), SC_R(3000.0), SC_R(30000.0)}},
    {"acc.gamma.yy", "1", "ppm", PPM, {SC_R(300.0), SC_R(3000.0), SC_R(30000.0)}},
    {"acc.gamma.zx", "1", "ppm", PPM, {SC_R(300.0), SC_R(3000.0), SC_R(30000.0)}},
    {"acc.gamma.zy", "1", "ppm", PPM, {SC_R(300.0), SC_R(3000.0), SC_R(30000.0)}},
    {"acc.gamma.zz", "1", "ppm", PPM, {SC_R(300.0), SC_R(3000.0), SC_R(30000.0)}},
    ROW3("gyro.bias", "rad/s", "deg/h", DEGH, SC_R(1.0), SC_R(50.0), SC_R(7200.0)),
    {"gyro.theta.xx", "1", "ppm", PPM, {SC_R(300.0), SC_R(3000.0), SC_R(30000.0)}},
    {"gyro.theta.xy", "1", "ppm", PPM, {SC_R(300.0), SC_R(3000.0), SC_R(30000.0)}},
    {"gyro.theta.xz", "1", "ppm", PPM, {SC_R(300.0), SC_R(3000.0), SC_R(30000.0)}},
    {"gyro.theta.yx", "1", "ppm", PPM, {SC_R(300.0), SC_R(3000.0), SC_R(30000.0)}},
    {"gyro.theta.yy", "1", "ppm", PPM, {SC_R(300.0), SC_R(3000.0), SC_R(30000.0)}},
    {"gyro.theta.yz", "1", "ppm", PPM, {SC_R(300.0), SC_R(3000.0), SC_R(30000.0)}},
    {"gyro.theta.zx", "1", "ppm", PPM, {SC_R(300.0), SC_R(3000.0), SC_R(30000.0)}},
    {"gyro.theta.zy", "1", "ppm", PPM, {SC_R(300.0), SC_R(3000.0), SC_R(30000.0)}},
    {"gyro.theta.zz", "1", "ppm", PPM, {SC_R(300.0), SC_R(3000.0), SC_R(30000.0)}},
    ROW3("acc.bias_tc", "m/s^2/C", "ug/C", UG, SC_R(20.0), SC_R(100.0), SC_R(500.0)),
    ROW3("acc.scale_tc", "1/C", "ppm/C", PPM, SC_R(20.0), SC_R(100.0), SC_R(300.0)),
    ROW3("gyro.bias_tc", "rad/s/C", "deg/h/C", DEGH, SC_R(0.1), SC_R(1.0), SC_R(100.0)),
    ROW3("gyro.scale_tc", "1/C", "ppm/C", PPM, SC_R(10.0), SC_R(100.0), SC_R(300.0)),
    ROW3("gyro.bias_tdot", "rad/s/(C/s)", "deg/h/(C/s)", DEGH, SC_R(30.0), SC_R(30.0), SC_R(300.0)),
#if SC_WITH_LEVER
    /* lever arm: a priori 0.5 m, the unit's position is not known */
    ROW3("lever", "m", "mm", MM, SC_R(500.0), SC_R(500.0), SC_R(500.0)),
#endif
#if SC_WITH_GSENS
    /* g-sensitive drift: 1 (nav) and 10 (mems) deg/h per g */
    {"gyro.gsens.xx", "rad/s/(m/s^2)", "deg/h/g", DEGH / SC_R(9.80665), {SC_R(1.0), SC_R(10.0), SC_R(100.0)}},
    {"gyro.gsens.xy", "rad/s/(m/s^2)", "deg/h/g", DEGH / SC_R(9.80665), {SC_R(1.0), SC_R(10.0), SC_R(100.0)}},
    {"gyro.gsens.xz", "rad/s/(m/s^2)", "deg/h/g", DEGH / SC_R(9.80665), {SC_R(1.0), SC_R(10.0), SC_R(100.0)}},
    {"gyro.gsens.yx", "rad/s/(m/s^2)", "deg/h/g", DEGH / SC_R(9.80665), {SC_R(1.0), SC_R(10.0), SC_R(100.0)}},
    {"gyro.gsens.yy", "rad/s/(m/s^2)", "deg/h/g", DEGH / SC_R(9.80665), {SC_R(1.0), SC_R(10.0), SC_R(100.0)}},
    {"gyro.gsens.yz", "rad/s/(m/s^2)", "deg/h/g", DEGH / SC_R(9.80665), {SC_R(1.0), SC_R(10.0), SC_R(100.0)}},
    {"gyro.gsens.zx", "rad/s/(m/s^2)", "deg/h/g", DEGH / SC_R(9.80665), {SC_R(1.0), SC_R(10.0), SC_R(100.0)}},
    {"gyro.gsens.zy", "rad/s/(m/s^2)", "deg/h/g", DEGH / SC_R(9.80665), {SC_R(1.0), SC_R(10.0), SC_R(100.0)}},
    {"gyro.gsens.zz", "rad/s/(m/s^2)", "deg/h/g", DEGH / SC_R(9.80665), {SC_R(1.0), SC_R(10.0), SC_R(100.0)}},
#endif
};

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

SC_COLD sc_status_t sc_grade_noise(sc_grade_t grade, sc_grade_noise_t *out)
{
    /* deg/sqrt(h) -> rad/sqrt(s): pi/180/60; ug/sqrt(Hz) -> (m/s^2)/sqrt(Hz) */
    const sc_real_t degrth = SC_R(2.908882086657216e-4);
    if (out == NULL) {
        return SC_E_ARG;
    }
    switch (grade) {
    case SC_GRADE_NAV:
        out->gyro_arw = SC_R(0.005) * degrth;
        out->acc_vrw = SC_R(20.0) * UG;
        return SC_OK;
    case SC_GRADE_MEMS:
        out->gyro_arw = SC_R(0.15) * degrth;
        out->acc_vrw = SC_R(60.0) * UG;
        return SC_OK;
    case SC_GRADE_CONSUMER:
        out->gyro_arw = SC_R(0.5) * degrth;
        out->acc_vrw = SC_R(200.0) * UG;
        return SC_OK;
    default:
        return SC_E_ARG;
    }
}

/*
 * sc_params.h - the calibration parameters: state layout, names, units and
 * the nominal grades' a priori sigmas (MODEL.md, INTERFACES.md).
 *
 * The filter state is x (attitude error, 3) followed by the sensor error
 * parameters. Inside the filter every state is kept in a scaled engineering
 * unit (mrad, mg, ppm, deg/h, ...) so that the U-D factors of a float32
 * build span a sensible range; `si_per_unit` converts to SI.
 */
#ifndef SC_PARAMS_H
#define SC_PARAMS_H

#include "sc_types.h"

/* State indices (first element of each group). */
enum {
    SC_X_ATT = 0,           /* attitude error, reference axes, 3 */
    SC_X_ACC_BIAS = 3,      /* 3 */
    SC_X_ACC_GAMMA = 6,     /* xx, yx, yy, zx, zy, zz (lower triangle), 6 */
    SC_X_GYRO_BIAS = 12,    /* 3 */
    SC_X_GYRO_THETA = 15,   /* row-major, row = sensor, 9 */
    SC_X_ACC_BIAS_TC = 24,  /* 3 */
    SC_X_ACC_SCALE_TC = 27, /* 3 */
    SC_X_GYRO_BIAS_TC = 30, /* 3 */
    SC_X_GYRO_SCALE_TC = 33,/* 3 */
    SC_X_GYRO_BIAS_TDOT = 36,/* 3 */
    SC_X_END_BASE = 39
};
#if SC_WITH_LEVER
#define SC_X_LEVER SC_X_END_BASE
#define SC_X_AFTER_LEVER (SC_X_END_BASE + 3)
#else
#define SC_X_AFTER_LEVER SC_X_END_BASE
#endif
#if SC_WITH_GSENS
#define SC_X_GYRO_GSENS SC_X_AFTER_LEVER /* row-major, row = gyro, 9 */
#endif

/* Number of calibration parameters (states after the attitude error). */
#define SC_N_PARAMS (SC_N_STATES - 3)

/* Nominal grades of MODEL.md. */
typedef enum { SC_GRADE_NAV = 0, SC_GRADE_MEMS = 1, SC_GRADE_COUNT = 2 } sc_grade_t;

typedef struct {
    const char *name;       /* "acc.bias.x" (INTERFACES.md) */
    const char *si_unit;    /* "m/s^2" */
    const char *eng_unit;   /* unit of the internal state and of reports: "mg" */
    sc_real_t si_per_unit;  /* SI value of one internal unit */
    sc_real_t sigma0[SC_GRADE_COUNT]; /* a priori sigma, internal units */
} sc_state_info_t;

/* Description of state i, 0 <= i < SC_N_STATES (NULL otherwise). */
const sc_state_info_t *sc_state_info(int i);

/* Index of the state named `name` (e.g. "gyro.bias.z"), or -1. */
int sc_state_index(const char *name);

/* Noise densities of a grade (SI). */
typedef struct {
    sc_real_t gyro_arw;     /* angle random walk, rad/sqrt(s) */
    sc_real_t acc_vrw;      /* velocity random walk, (m/s)/sqrt(s) */
} sc_grade_noise_t;

sc_status_t sc_grade_noise(sc_grade_t grade, sc_grade_noise_t *out);

#endif /* SC_PARAMS_H */

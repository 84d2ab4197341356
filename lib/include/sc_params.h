/*
 * sc_params.h - the calibration parameters: state layout, names, units and
 * the nominal grades' a priori sigmas (MODEL.md, INTERFACES.md).
 *
 * The filter state is the computed frame's errors (attitude, horizontal
 * Earth rate) followed by the sensor error parameters (the paper's 36 plus
 * the optional groups). Inside the filter every state is kept in a scaled engineering
 * unit (mrad, mg, ppm, deg/h, ...) so that the U-D factors of a float32
 * build span a sensible range; `si_per_unit` converts to SI.
 */
#ifndef SC_PARAMS_H
#define SC_PARAMS_H

#include "sc_types.h"

/* State indices (first element of each group).
 *
 * The first SC_N_NAV states describe the computed frame, the rest are the
 * sensor error parameters of MODEL.md:
 *   att    attitude error x of the computed level frame (C' = (I + [x x]) C)
 *   earth  error of the horizontal Earth rate as seen in the computed frame
 *          (east, north). The computed frame's azimuth is never linearised:
 *          instead of an azimuth angle, the filter estimates where the
 *          horizontal Earth rate points (see docs/MODEL-NOTES.md), which keeps
 *          the model exactly linear however large the initial azimuth error.
 */
enum {
    SC_X_ATT = 0,            /* attitude error, computed-frame axes E, N, U, 3 */
    SC_X_EARTH = 3,          /* horizontal Earth rate error E, N, 2 */
    SC_N_NAV = 5,            /* states describing the frame, reset on re-alignment */
    SC_X_ACC_BIAS = 5,       /* 3 */
    SC_X_ACC_GAMMA = 8,      /* xx, yx, yy, zx, zy, zz (lower triangle), 6 */
    SC_X_GYRO_BIAS = 14,     /* 3 */
    SC_X_GYRO_THETA = 17,    /* row-major, row = sensor, 9 */
    SC_X_ACC_BIAS_TC = 26,   /* 3 */
    SC_X_ACC_SCALE_TC = 29,  /* 3 */
    SC_X_GYRO_BIAS_TC = 32,  /* 3 */
    SC_X_GYRO_SCALE_TC = 35, /* 3 */
    SC_X_GYRO_BIAS_TDOT = 38,/* 3 */
    SC_X_END_BASE = 41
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

/* Sensor (row) and axis (column) of acc.gamma state SC_X_ACC_GAMMA + m,
 * m = 0..5: the order of the enum above. */
extern const int sc_acc_gamma_row[6];
extern const int sc_acc_gamma_col[6];

/* Number of calibration parameters (states after the attitude error). */
#define SC_N_PARAMS (SC_N_STATES - SC_N_NAV)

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

/*
 * sc_params.h - the calibration parameters: state layout, names, units and
 * the nominal grades' a priori sigmas (docs/MODEL.md, docs/INTERFACES.md).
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

/* The internal units in SI (sc_state_info_t.si_per_unit uses them). */
#define SC_MRAD SC_R(1e-3)                /* rad */
#define SC_MG SC_R(9.80665e-3)            /* m/s^2 */
#define SC_UG SC_R(9.80665e-6)            /* m/s^2 */
#define SC_DEGH SC_R(4.84813681109536e-6) /* rad/s: one deg/h */

/* State indices (first element of each group).
 *
 * The first SC_N_NAV states describe the computed frame, the rest are the
 * sensor error parameters of docs/MODEL.md:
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
extern const uint8_t sc_acc_gamma_row[6];
extern const uint8_t sc_acc_gamma_col[6];

/* sc_grade_t, sc_state_info_t, sc_state_info, sc_state_index: sc_types.h */

/* Noise densities of a grade (SI). */
typedef struct {
    sc_real_t gyro_arw;     /* angle random walk, rad/sqrt(s) */
    sc_real_t acc_vrw;      /* velocity random walk, (m/s)/sqrt(s) */
    sc_real_t gyro_bias_rw; /* bias random walk, rad/s/sqrt(s) */
    sc_real_t acc_bias_rw;  /* bias random walk, (m/s^2)/sqrt(s) */
} sc_grade_noise_t;

sc_status_t sc_grade_noise(sc_grade_t grade, sc_grade_noise_t *out);

#endif /* SC_PARAMS_H */

/* covan_ref.h - the model-level reference: a dense double-precision
 * covariance analysis of the paper's model (../shared/spec/MODEL.md), with
 * its own F, H, Q and R written from that page and NOT from
 * lib/src/sc_model.c, along the truth simulator's trajectory (true
 * attitude, true rates and specific force, true temperatures and their
 * true time derivatives).
 *
 * covan (covan_core.h) runs the library and tests/covan/test_covan.c holds
 * its U-D run against a dense recursion of the library's OWN rows: that
 * proves the numerics. This file answers the other question, whether the
 * library keeps the information the model's data hold: it is what an
 * independent analyst would write from MODEL.md alone.
 *
 * The model (MODEL.md, "Error dynamics and measurement"), linearised about
 * the true trajectory, SI internally scaled to engineering units:
 *   states: x (attitude error, reference axes E N U, mrad), the 36
 *           parameters of the paper in MODEL.md's order and units, and xbar
 *           (3, mrad): the mean of x over the current measurement interval
 *           (an auxiliary state, reset at each interval start; it makes the
 *           interval measurement exact in the presence of gyro noise);
 *           optionally (earth_states = 1) two horizontal Earth-rate error
 *           states du_E, du_N (deg/h) between x and the parameters;
 *   dx/dt = -u x x + C dw (+ du),  dw = (Theta + diag(s_tc dT_g)) w
 *           + b + b_tc dT_g + b_tdot dT_g/dt,   C, w, dT, dT/dt true;
 *   per measurement interval T (0.1 s):
 *   z = (1/T) int (C f' - f_ref) dt = xbar x f_ref + (1/T) int C df dt + v,
 *       df = (Gamma + diag(a_stc dT_a)) f + a_b + a_btc dT_a,
 *       cov(v) = (vrw^2 / T + lsb_dv^2 / (6 T^2)) I (white, per component);
 *   Q: the gyro angle random walk, arw^2 dt per axis on x (and, through
 *       the integral, on xbar), integrated at the 100 Hz sample step;
 *   updates: scalar, Joseph form (I - K h) P (I - K h)^T + K r K^T;
 *   no gating, no deferral, no inflation.
 *
 * Azimuth: by default (earth_states = 0) it is LINEARISED, as MODEL.md
 * writes the model: u is the true Earth rate, known, and the azimuth error
 * x_U (prior sigma_az_mrad, 0.1 rad: MODEL.md's gyrocompassing figure) is a
 * state like the tilts. That is the model the paper's covariance analysis
 * is about, and the information it holds: the horizontal Earth rate's
 * magnitude Omega cos(phi) is known, only its direction (the azimuth) is
 * not. As a covariance analysis about the true trajectory it is exact to
 * first order whatever the azimuth prior; the nonlinearity it neglects
 * (MODEL.md's heading trap) is a property of an estimator, not of the
 * information. earth_states = 1 gives the library's formulation (two free
 * horizontal Earth-rate states, azimuth fixed by definition) for the
 * comparison of that candidate. */
#ifndef COVAN_REF_H
#define COVAN_REF_H

#include "covan_core.h"

#define COVAN_REF_NP 36 /* the paper's parameters (MODEL.md's 39 minus x) */

typedef struct {
    int earth_states;        /* 0: azimuth linearised (default); 1: du_E, du_N states */
    double sigma_tilt_mrad;  /* a priori tilt (<= 0: 5 nav, 30 mems, as the library) */
    double sigma_az_mrad;    /* a priori azimuth, linearised (<= 0: 100 nav, 1000 mems) */
    double sigma_earth_degh; /* a priori du, earth_states = 1 (<= 0: 6) */
    double sigma_az_earth_mrad; /* a priori azimuth with earth_states = 1 (<= 0: 0.01) */
    double t_start;          /* s, first sample used (< 0: 10, the library's alignment) */
    double period_s;         /* measurement interval (<= 0: 0.1) */
    int n_meas;              /* components used: 3 (default), 2 (horizontal only) */
    int xbar;                /* 1 (default): z sees the interval's mean attitude;
                                0: the attitude at the interval's end */
    double r_scale;          /* R multiplier (<= 0: 1) */
    double tdot_delay_s;     /* regressor dT/dt delayed by this, s (0): a
                                candidate-cause switch (the library's estimated
                                rate lags the true one) */
    double earth_mag_t;      /* earth_states = 1: at the first interval end at or
                                after this time (> 0), the known magnitude
                                |u_h| = Omega cos(phi) as one exact scalar
                                constraint, du_N = 0 (0: never) */
} covan_ref_opts_t;

typedef struct {
    int n;                       /* records */
    int cap;
    double *t;                   /* [n] */
    double *sigma;               /* [n * COVAN_REF_NP], engineering units */
    double sigma0[COVAN_REF_NP]; /* engineering units */
    double final[COVAN_REF_NP];
    double wall_s;
    long n_updates;
} covan_ref_out_t;

void covan_ref_opts_default(covan_ref_opts_t *r);
/* Runs the reference along the trajectory of o (plan, profile, grade;
 * covan_configure's simulator configuration, noise-free truth). Records every
 * o->every_s. 0 on success. */
int covan_ref_run(const covan_opts_t *o, const covan_ref_opts_t *r, covan_ref_out_t *out);
void covan_ref_out_free(covan_ref_out_t *out);
/* Name, engineering unit and a priori sigma (MODEL.md's table) of the
 * reference's parameter k (0..35). */
const char *covan_ref_name(int k);
const char *covan_ref_unit(int k);
double covan_ref_sigma0(int k, sc_grade_t g);

#endif

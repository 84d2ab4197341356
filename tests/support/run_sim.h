/* run_sim.h - drive the library with the truth simulator (tests, benches). */
#ifndef RUN_SIM_H
#define RUN_SIM_H
#include "sc_instance.h" /* the inspection header: looks inside sc_calib_t */
#include "sc_sim.h"

typedef struct {
    double err[SC_N_PARAMS];     /* estimate - truth, SI */
    double sigma[SC_N_PARAMS];   /* SI */
    double sigma0[SC_N_PARAMS];  /* SI */
    double truth[SC_N_PARAMS];
    double err_prior[SC_N_PARAMS];   /* part of err the a priori values explain:
                                        -P P0^-1 (truth - p0), SI (noise-free, linear) */
    double prior_spread[SC_N_PARAMS]; /* its spread over truths drawn from the prior,
                                         sqrt(diag(P P0^-1 P)), SI */
    sc_result_t res;
    long imu_events, temp_events;
    long checkpoint_at;          /* in: checkpoint and restore after this IMU sample (0: no) */
    double step_at_s;            /* in: from this time after the first sample (0: never) ... */
    double gyro_step[3];         /* ... the gyro biases jump by this much, rad/s (truth too) */
    sc_status_t checkpoint_status;
} run_sim_out_t;

/* Runs unit 0 of the simulator through a fresh calibration with cfg
 * (the stream's LSBs, rate, latitude and gravity are taken from scfg, as
 * imu_config_t would carry them). out->checkpoint_at is an input.
 * Returns 0 on success. */
int run_sim(const sc_sim_config_t *scfg, const sc_config_t *ccfg, run_sim_out_t *out);

/* Sim parameter index of library state k (by name), or -1. */
int run_sim_index(int k);

/* Prints a table of the result (name, truth, error, sigma, sigma0, err/sigma). */
void run_sim_print(const run_sim_out_t *o);
#endif

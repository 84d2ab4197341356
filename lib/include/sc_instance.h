/*
 * sc_instance.h - the inside of an sc_calib_t: the one inspection header.
 *
 * A firmware never includes this (it is not installed): sc_calib.h gives it
 * an opaque sc_calib_t of the right size and alignment. The library's
 * stages (sc_intake.c, sc_interval.c, sc_cycle.c, sc_checkpoint.c,
 * sc_result.c, sc_calib.c) share this type, which lives below all of them,
 * and verification code that must look inside (covan, the covariance and
 * reliability tests, the benches) reads it through sc_inspect() and nothing
 * else. Writing through sc_inspect_mut() is for tests that inject faults.
 *
 * Data flow, one field group per stage:
 *   intake (in, rest) -> alignment / strapdown interval (sd, thermal, comp,
 *   temps, acc, u_hat, u_sd, C_prev) -> latch (the *_latched fields) ->
 *   filter cycle (rows, ud, x, p, ws, e_unres, e_rev) -> health (nis,
 *   nu_mean) -> result (cnt and the above).
 */
#ifndef SC_INSTANCE_H
#define SC_INSTANCE_H

#include <stdbool.h>
#include "sc_calib.h"
#include "sc_params.h"
#include "sc_ud.h"
#include "sc_model.h"
#include "sc_thermal.h"
#include "sc_strapdown.h"
#include "sc_intake.h"

typedef struct {
    sc_config_t cfg;                /* validated (sc_config_check) */
    sc_phase_t phase;
    /* intake */
    sc_intake_t in;
    sc_rest_t rest;
    /* the strapdown interval being integrated */
    sc_strapdown_t sd;
    sc_thermal_t thermal;
    sc_real_t u_hat[3];             /* the filter's Earth rate, computed frame, rad/s */
    sc_real_t u_sd[3];              /* the Earth rate the integrator removes itself */
    sc_real_t C_prev[9];            /* C' of the previous sample */
#if SC_WITH_LEVER
    sc_real_t w_prev[3];            /* previous raw rate (lever-arm compensation) */
#endif
    sc_comp_t comp;
    sc_model_temps_t temps;
    bool temps_substituted;
    bool temps_missing;             /* no valid temperature: propagate only */
    bool temps_missing_latched;
    bool temps_absent;              /* no temperature sensor (none ever valid,
                                       or all stuck): measured at t_ref, the
                                       temperature groups unobserved */
    sc_model_acc_t acc;
    int64_t interval_start_us;
    sc_real_t duration_s;           /* time covered by integrated samples */
    /* the latched interval, waiting for sc_step */
    int16_t pending;
    uint8_t att_applied;            /* the latch's attitude feedback was taken */
    uint8_t moving_latched;         /* SC_MOTION_HAND: not wholly at rest, propagate only */
    sc_model_acc_t acc_latched;
    sc_real_t dv_ref_latched[3];
    sc_model_temps_t temps_latched;
    sc_comp_t comp_latched;
    sc_real_t u_hat_latched[3];
    /* the filter */
    sc_ud_t ud;
    sc_real_t p[SC_N_STATES];       /* estimates applied, internal units (att/earth: 0) */
    sc_real_t x[SC_N_STATES];       /* filter mean: not yet applied part */
    sc_ud_struct_ws_t ws;
    sc_model_rows_t rows;           /* the last cycle's rows */
    sc_real_t e_unres[3];           /* variance of the scale columns' specific
                                       force error, instrument axes, (m/s^2)^2,
                                       at the previous cycle */
    sc_real_t e_rev[3];             /* that error as revealed so far, m/s^2 */
    /* health */
    sc_real_t nis;                  /* running mean of nu^2/s */
    sc_real_t nu_mean[2];           /* running means of nu/sqrt(s), E and N components */
    uint32_t meas_at_reinflation;   /* meas_used + meas_rejected then */
    sc_counters_t cnt;
} sc_instance_t;

/* The instance inside an sc_calib_t (sc_calib.c checks at compile time
 * that it fits and that the alignment is enough). */
static inline const sc_instance_t *sc_inspect(const sc_calib_t *c)
{
    return (const sc_instance_t *)(const void *)c;
}

static inline sc_instance_t *sc_inspect_mut(sc_calib_t *c)
{
    return (sc_instance_t *)(void *)c;
}

/* Whether state k is estimated (its group is in cfg.groups; the frame
 * states always are). */
int sc_estimated(const sc_instance_t *c, int k);

/* 1-sigma of every state in internal units, from the factors (0 where a
 * variance is not positive): the one extraction behind sc_get_result and
 * the store's result record. Errors of sc_ud_variances. */
sc_status_t sc_instance_sigmas(const sc_instance_t *c, sc_real_t sigma[SC_N_STATES]);

/* [lib/ref: verification builds only, not in the firmware library]
 * The posterior as if the prior had been N(p0, sigma0^2) (internal units)
 * instead of N(cfg.p0, cfg.sigma0^2), the frame states' kept; then cfg.p0 =
 * p0, cfg.sigma0 = sigma0. With sigma0 = cfg.sigma0: x += P P0^-1 (p0 -
 * cfg.p0), the variances unchanged. For a pass over a recording started
 * from a previous pass's estimate and sigmas (lib/ref/sc_calib_ref.c).
 * Errors: SC_E_ARG, those of sc_ud_to_cov and sc_ud_factor; SC_E_NAN if an
 * input or a result is not finite or the swap is singular (nothing changed). */
sc_status_t sc_recentre_prior(sc_calib_t *cal, const sc_real_t p0[SC_N_STATES],
                              const sc_real_t sigma0[SC_N_STATES]);

#endif /* SC_INSTANCE_H */

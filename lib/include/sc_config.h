/*
 * sc_config.h - compile-time options of selfcal (the lwIP opt.h pattern).
 *
 * A project that links selfcal may define SC_USER_CONFIG_FILE (for example
 * -DSC_USER_CONFIG_FILE='"my_sc_config.h"') to a header of its own that sets
 * any of the options below; every option not set there gets the default
 * given here. Every size in sc_calib_t follows from these options, so the
 * memory footprint is fixed at compile time.
 */
#ifndef SC_CONFIG_H
#define SC_CONFIG_H

#ifdef SC_USER_CONFIG_FILE
#include SC_USER_CONFIG_FILE
#endif

/* Real type of the library: 0 = float (single-precision FPU, the firmware
 * default), 1 = double (host verification builds). */
#ifndef SC_REAL_DOUBLE
#define SC_REAL_DOUBLE 0
#endif

/* Optional parameter groups (MODEL.md): lever arm of the unit from the
 * rotation centre (3 states) and g-sensitive gyro drift (9 states). */
#ifndef SC_WITH_LEVER
#define SC_WITH_LEVER 0
#endif
#ifndef SC_WITH_GSENS
#define SC_WITH_GSENS 0
#endif

/* Number of filter states: the paper's 39, two horizontal Earth-rate
 * states that replace a linearised azimuth (MODEL-NOTES), and the optional
 * groups. */
#define SC_N_BASE_STATES 41
#define SC_N_STATES \
    (SC_N_BASE_STATES + 3 * (SC_WITH_LEVER) + 9 * (SC_WITH_GSENS))

/* Filter health (sc_step, docs/RELIABILITY.md "Filter health"). Two
 * statistics of the innovations, both expected small when the model fits:
 * the running mean of nu^2/s over about SC_HEALTH_NIS_WINDOW scalar
 * measurements (expected 1; each term clipped at SC_HEALTH_NIS_CLIP so that
 * one outlier cannot trip it), above SC_HEALTH_NIS_MAX; and the running means
 * of the normalised horizontal innovations nu/sqrt(s) over about
 * SC_HEALTH_MEAN_WINDOW cycles (expected 0 with a standard deviation of
 * 1/sqrt(2 window), 0.07 for 100: each term clipped at +-10), whose length
 * above SC_HEALTH_MEAN_MAX says the estimates lag a change the model does
 * not have (a bias jump, a linearisation that broke down). Either
 * re-inflates the covariance; after SC_HEALTH_MAX_REINFLATIONS the result
 * reports SC_HEALTH_DIVERGED. An attitude error estimate beyond
 * SC_HEALTH_ATT_MAX_MRAD (the small-angle model is then off by more than
 * 0.7 %) re-initialises the frame states. */
#ifndef SC_HEALTH_NIS_WINDOW
#define SC_HEALTH_NIS_WINDOW 300
#endif
#ifndef SC_HEALTH_NIS_CLIP
#define SC_HEALTH_NIS_CLIP 100
#endif
#ifndef SC_HEALTH_NIS_MAX
#define SC_HEALTH_NIS_MAX 4
#endif
#ifndef SC_HEALTH_MEAN_WINDOW
#define SC_HEALTH_MEAN_WINDOW 100
#endif
#ifndef SC_HEALTH_MEAN_MAX
#define SC_HEALTH_MEAN_MAX 0.5
#endif
#ifndef SC_HEALTH_MAX_REINFLATIONS
#define SC_HEALTH_MAX_REINFLATIONS 3
#endif
#ifndef SC_HEALTH_ATT_MAX_MRAD
#define SC_HEALTH_ATT_MAX_MRAD 200
#endif

/* Largest state dimension the U-D routines accept (storage is sized by it). */
#ifndef SC_UD_NMAX
#define SC_UD_NMAX SC_N_STATES
#endif

/* Largest number of process-noise inputs of a time update (columns of G). */
#ifndef SC_UD_RMAX
#define SC_UD_RMAX 6
#endif

/* Number of rows of the transition matrix that differ from the identity
 * in the structured time update (the attitude rows). */
#ifndef SC_UD_MMAX
#define SC_UD_MMAX 3
#endif

#endif /* SC_CONFIG_H */

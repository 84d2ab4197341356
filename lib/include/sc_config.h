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

/* Optional parameter groups (docs/MODEL.md): lever arm of the unit from the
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
/* The first SC_N_NAV states describe the computed frame (attitude error 3,
 * horizontal Earth rate 2) and are reset at a re-alignment; the other
 * SC_N_PARAMS are the sensor error parameters. */
#define SC_N_NAV 5
#define SC_N_PARAMS (SC_N_STATES - SC_N_NAV)

/* Ranges sc_config_check enforces besides those of its table (sc_config.c,
 * one line per setting): filter period 1 ms .. 10 s; a priori sigmas and
 * values up to 1e7 internal units (sc_state_info: 1e7 ppm is 10, 1e7
 * deg/h is 2,778 deg/s, 1e7 mg 98 km/s^2), so that their squares and
 * products stay far inside float32. */
#define SC_FILTER_PERIOD_MIN_US 1000
#define SC_FILTER_PERIOD_MAX_US 10000000
#define SC_SIGMA0_MAX SC_R(1e7)
/* ... and a priori sigmas of at least this (internal units): a group held
 * fixed keeps SC_FIXED_SIGMA_SCALE of it, whose square must stay a normal
 * float32 */
#define SC_SIGMA0_MIN SC_R(1e-6)
#define SC_P0_MAX SC_R(1e7)
/* ... and a priori scale and misalignment values whose I + Gamma and
 * I + Theta have a determinant of at least this (invertible, and no
 * sensor off by more than a factor of about 4). */
#define SC_SCALE_DET_MIN SC_R(0.25)

/* Default a priori sigma of the azimuth state (sc_config_default), mrad:
 * small because the computed frame defines it (the Earth-rate states carry
 * the heading, docs/MODEL.md); the tilt's is the grade's (sc_state_sigma0). */
#define SC_AZIMUTH_SIGMA0_MRAD SC_R(0.01)

/* Largest sc_config_t.max_bridge: bridging is done inside one sc_push_imu,
 * so it bounds that call's work (each bridged sample costs one sample). */
#ifndef SC_MAX_BRIDGE
#define SC_MAX_BRIDGE 50
#endif

/* Time jumps (sc_intake.h): a time stamp more than SC_TIME_JUMP_US off the
 * sequence's time is not trusted; SC_TIME_REBASE_SAMPLES consistent ones
 * in a row are a new time base. */
#ifndef SC_TIME_JUMP_US
#define SC_TIME_JUMP_US INT64_C(1000000)
#endif
#ifndef SC_TIME_REBASE_SAMPLES
#define SC_TIME_REBASE_SAMPLES 8
#endif

/* Plausibility limits in counts per sample (sc_intake.c) are clamped below
 * this, which is below INT32_MAX with room for the real type's rounding. */
#define SC_COUNT_LIMIT_MAX SC_R(2.1e9)

/* Rest detection (sc_intake.h): blocks of 1/SC_REST_BLOCKS_PER_S s; a block
 * is at rest when its mean rate is below SC_REST_RATE_RAD_S (0.5 deg/s)
 * plus what the a priori gyro biases allow (the norm of their p0 plus
 * SC_REST_SIGMAS sigma0), its |f| within SC_REST_G_TOL g of gravity plus
 * the same bound of the accelerometer biases and scale errors, and its
 * mean f within SC_REST_JITTER g of the run's first block. */
#ifndef SC_REST_BLOCKS_PER_S
#define SC_REST_BLOCKS_PER_S SC_R(10.0)
#endif
#ifndef SC_REST_RATE_RAD_S
#define SC_REST_RATE_RAD_S SC_R(0.0087266)
#endif
#ifndef SC_REST_G_TOL
#define SC_REST_G_TOL SC_R(0.05)
#endif
#ifndef SC_REST_SIGMAS
#define SC_REST_SIGMAS SC_R(4.0)
#endif
/* SC_MOTION_HAND: attitude noise of an interval the unit was moved in, per
 * radian turned (1 sigma, each axis): what a hand's fast turns leave
 * unmodelled (rate point samples integrated as increments, gyro scale
 * nonlinearity, g-sensitivity), for the nav and mems grades and (larger:
 * a consumer part's rate nonlinearity) the consumer grade.
 * docs/MODEL-NOTES.md "Hand motion". */
#ifndef SC_MOTION_ATT_NOISE
#define SC_MOTION_ATT_NOISE SC_R(1e-3)
#endif
#ifndef SC_MOTION_ATT_NOISE_CONSUMER
#define SC_MOTION_ATT_NOISE_CONSUMER SC_R(3e-3)
#endif
/* SC_MOTION_HAND also measures a steady turn, a turntable's: every block's
 * rate within SC_STEADY_TOL of the previous block's (plus SC_REST_RATE_RAD_S)
 * and below SC_STEADY_MAX_RAD_S (30 deg/s: the centripetal force of 1 cm off
 * the axis stays below 0.3 mg) for SC_STEADY_MIN_S before the interval; a
 * hand does not hold a rate that long. */
#ifndef SC_STEADY_MAX_RAD_S
#define SC_STEADY_MAX_RAD_S SC_R(0.5235988)
#endif
#ifndef SC_STEADY_TOL
#define SC_STEADY_TOL SC_R(0.05)
#endif
#ifndef SC_STEADY_MIN_S
#define SC_STEADY_MIN_S SC_R(1.0)
#endif
#ifndef SC_REST_JITTER
#define SC_REST_JITTER SC_R(0.01)
#endif

/* The |f| - g component of the measurement (sc_model_magnitude,
 * docs/MODEL-NOTES.md "The magnitude's second-order term"): deferred while
 * the square of its expected second-order term exceeds SC_MAG_DEFER_RATIO
 * of the noise variance (0.09: the term above 0.3 of the noise sigma);
 * when used, the term's spread enters R as if shared by SC_MAG_SHARED_S
 * seconds of measurements (the error along the table axis stays the same
 * until the axis changes: about a cycle, 660 s in the default plan). */
#ifndef SC_MAG_DEFER_RATIO
#define SC_MAG_DEFER_RATIO SC_R(0.09)
#endif
#ifndef SC_MAG_SHARED_S
#define SC_MAG_SHARED_S SC_R(600.0)
#endif

/* The second-order releases (sc_cycle.c, docs/MODEL-NOTES.md "Scale
 * products"): a variance release below SC_RELEASE_MIN_EPS times the
 * precision of the state's D changes nothing and is skipped; the revealed
 * tilt error accumulated for the magnitude's release restarts once what is
 * still unrevealed is below SC_RELEASE_RESTART of it. */
#define SC_RELEASE_MIN_EPS SC_R(0.25)
#define SC_RELEASE_RESTART SC_R(0.01)

/* The known horizontal Earth-rate magnitude (sc_cycle.c,
 * docs/MODEL-NOTES.md "Earth-rate magnitude"): used while its second-order
 * error's mean is below SC_EARTH_MAG_BIAS of the a priori gyro bias sigma
 * and it cuts the variance along the Earth rate at least SC_EARTH_MAG_GAIN
 * times; its variance has a floor of SC_EARTH_MAG_FLOOR_DEGH^2 (deg/h)^2. */
#ifndef SC_EARTH_MAG_GAIN
#define SC_EARTH_MAG_GAIN SC_R(4.0)
#endif
#ifndef SC_EARTH_MAG_FLOOR_DEGH
#define SC_EARTH_MAG_FLOOR_DEGH SC_R(1e-3)
#endif
#ifndef SC_EARTH_MAG_BIAS
#define SC_EARTH_MAG_BIAS SC_R(1e-3)
#endif

/* A parameter group held fixed keeps its a priori variance times
 * SC_FIXED_SIGMA_SCALE^2 (negligible, but a valid positive D). */
#define SC_FIXED_SIGMA_SCALE SC_R(1e-6)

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
/* Each normalised innovation enters its running mean clipped at
 * +-SC_HEALTH_MEAN_CLIP; a re-inflation scales P by the NIS mean, kept
 * within [SC_HEALTH_INFLATE_MIN, SC_HEALTH_INFLATE_MAX]. */
#define SC_HEALTH_MEAN_CLIP 10
#define SC_HEALTH_INFLATE_MIN 2
#define SC_HEALTH_INFLATE_MAX 100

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

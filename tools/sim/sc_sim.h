/*
 * sc_sim.h - the truth simulator of selfcal (host only, double precision).
 *
 * It simulates one or more IMUs on a rough turntable with a (nearly)
 * horizontal axis, fixed to the Earth, while their temperatures change, and
 * produces exactly what the sensors would output: integer angle and velocity
 * increments at the IMU rate, integer temperature readings at their own rate,
 * and, for tests and for the generator, every truth quantity (attitude,
 * specific force, rates, temperatures and their derivatives, turntable state,
 * sensor error parameters).
 *
 * The sensor model is MODEL.md's, applied to the true motion:
 *   f' = (I + Gamma + diag(acc.scale_tc .* dT_a)) f + acc.bias + acc.bias_tc .* dT_a
 *        + noise
 *   w' = (I + Theta + diag(gyro.scale_tc .* dT_g)) w + gyro.bias
 *        + gyro.bias_tc .* dT_g + gyro.bias_tdot .* dT_g/dt (+ Gs f) + noise
 * with Gamma lower triangular, Theta full, row = sensor, dT = T_i - t_ref per
 * sensor (Gs f: g-sensitive drift with the true f, when enabled). f is the
 * specific force of the unit's point: C^T (0,0,g) + w_rel' x r + w_rel x
 * (w_rel x r) with the lever arm r (instrument axes, enabled by with_lever),
 * w the absolute rate C^T (u + w_rel_enu). dv = int f' dt and dtheta =
 * int w' dt are integrated over each sample interval by composite 3-point
 * Gauss-Legendre quadrature (n_sub sub-intervals) of the analytic motion,
 * split at plan segment boundaries; inside one sample the temperature is
 * taken as T(mid) + dT/dt(mid) (t - mid) (exact for ramps; the error of a
 * curved profile is ~ d2T/dt2 dt^2, negligible). Then white noise (ARW,
 * VRW: N(0,1) density sqrt(dt) per sample), optional Gauss-Markov bias
 * instability, range saturation, and quantisation to integer counts with
 * the remainder carried to the next sample.
 *
 * Frames and conventions (those of sc_math.h):
 *   reference = local level East-North-Up, Earth-fixed, latitude phi;
 *   Earth rate u = Omega (0, cos phi, sin phi); gravity along -Up, so the
 *   specific force at rest is (0, 0, +g) in ENU;
 *   C (flat row-major double[9]) maps instrument -> ENU: v_enu = C v_ins;
 *   quaternions are scalar-first Hamilton, q instrument -> ENU.
 *
 * Kinematics: C(t) = Wob(t) R0(phi0) R1(phi1) Q(t) M, where R0 is the
 * horizontal table axis (axis 0), R1 an optional second table axis (axis 1,
 * the multi-axis table), Q the manual remount tumble (identity outside a
 * remount) and M the unit's mounting on the innermost plate (nominal mount
 * with installation errors drawn by seed). Wob is a small bearing wobble
 * about a horizontal axis perpendicular to axis 0, synchronous with phi0.
 * Plans with hand motion (HAND segments, hand rests) insert the hand
 * rotation G: C(t) = Wob R0 R1 G(t) M, and add a translation p(t) (ENU);
 * then f = C^T (p'' + (0, 0, g)) (+ the lever-arm terms; no Coriolis).
 *
 * Usage (streaming):
 *   static sc_sim_t sim;              (large: static or malloc, not stack)
 *   sc_sim_config_t cfg;
 *   sc_sim_config_default(&cfg);      default plan, self-heating, nav grade
 *   cfg.seed = 7; ...                 change what you need
 *   sc_sim_init(&sim, &cfg);
 *   while (sc_sim_next(&sim, &ev) == 1) { ev.type: SC_SIM_EV_IMU / _TEMP }
 *
 * Determinism: the simulator uses its own xoshiro256** generator (seeded by
 * splitmix64) with separate streams per unit and purpose (truth, mounting,
 * noise, ...), so the same seed gives the same streams on any platform
 * (up to last-ulp differences of the platform's libm log/exp/sin/cos), and
 * e.g. changing the plan or the noise does not change the drawn truth.
 * No allocation: sc_sim_t holds everything; the only external memory is the
 * user temperature table, which must outlive the simulator.
 */
#ifndef SC_SIM_H
#define SC_SIM_H

#include <stdint.h>
#include "sc_types.h"
#include "sc_params.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SC_SIM_PI 3.14159265358979323846
#define SC_SIM_DEG (SC_SIM_PI / 180.0)
#define SC_SIM_DEGH 4.84813681109536e-6  /* 1 deg/h in rad/s */
#define SC_SIM_G0 9.80665                /* 1 g (mg, ug units) in m/s^2 */

#define SC_SIM_MAX_UNITS 8
#define SC_SIM_MAX_SEGS 128
#define SC_SIM_MAX_REMOUNTS 16   /* REMOUNT segments with a tumble */
#define SC_SIM_N_TEMP 6          /* accel x, y, z, gyro x, y, z */
#define SC_SIM_N_EXP 4           /* exponentials of the self-heating profile */

/* ---- parameter vector (truth), SI units -------------------------------- */
/* The simulator's own fixed order, independent of the library's compile
 * options and state layout: 0..2 attitude (always 0 in the truth), then the
 * paper's 36 sensor parameters in MODEL.md's order, then the lever arm and
 * the g-sensitive drift. Names are those of INTERFACES.md / sc_params.h, so
 * map to library states by name (sc_sim_params_from_states/_to_states). */
enum {
    SC_SIM_P_ATT = 0,
    SC_SIM_P_ACC_BIAS = 3,
    SC_SIM_P_ACC_GAMMA = 6,      /* xx, yx, yy, zx, zy, zz */
    SC_SIM_P_GYRO_BIAS = 12,
    SC_SIM_P_GYRO_THETA = 15,    /* row-major, row = sensor */
    SC_SIM_P_ACC_BIAS_TC = 24,
    SC_SIM_P_ACC_SCALE_TC = 27,
    SC_SIM_P_GYRO_BIAS_TC = 30,
    SC_SIM_P_GYRO_SCALE_TC = 33,
    SC_SIM_P_GYRO_BIAS_TDOT = 36,
    SC_SIM_P_LEVER = 39,         /* m, instrument axes */
    SC_SIM_P_GYRO_GSENS = 42,    /* rad/s per m/s^2, row = gyro */
    SC_SIM_NP = 51
};

/* Name of parameter i of the sim vector ("acc.bias.x", ..., "lever.x",
 * "gyro.gsens.zz"; "att.x".. for 0..2), NULL out of range. */
const char *sc_sim_param_name(int i);
/* Index of a sim parameter by name, or -1. */
int sc_sim_param_index(const char *name);
/* A priori sigma (SI) of parameter i for a grade: the sc_params.h sigma0
 * times si_per_unit (lever: 0.5 m; gsens: 1 / 10 deg/h/g, when the library
 * is built without them), 0 for att. */
double sc_sim_param_sigma(int i, sc_grade_t grade);
/* Library state vector (SC_N_STATES, SI, order of sc_params.h) -> sim vector,
 * by name; sim parameters the library lacks are 0, library states the sim
 * lacks (frame states) are ignored. */
void sc_sim_params_from_states(const double x[SC_N_STATES], double p[SC_SIM_NP]);
/* Sim vector -> library state vector by name (frame states 0). */
void sc_sim_params_to_states(const double p[SC_SIM_NP], double x[SC_N_STATES]);

/* ---- random numbers ----------------------------------------------------- */
typedef struct {
    uint64_t s[4];
    double spare;
    int has_spare;
} sc_sim_rng_t;

void sc_sim_rng_seed(sc_sim_rng_t *r, uint64_t seed);
uint64_t sc_sim_rng_u64(sc_sim_rng_t *r);
double sc_sim_rng_uniform(sc_sim_rng_t *r);   /* in (0, 1) */
double sc_sim_rng_gauss(sc_sim_rng_t *r);     /* N(0, 1), polar method */

/* ---- plan ---------------------------------------------------------------- */
typedef enum {
    SC_SIM_SEG_STATIC = 0,  /* table at rest */
    SC_SIM_SEG_ROTATE = 1,  /* axis `axis` at plateau `rate` (rad/s, signed)
                               with raised-cosine rate ramps of `accel_time`
                               at both ends; angle = rate (duration - accel_time) */
    SC_SIM_SEG_MOVE = 2,    /* axis `axis` turns by `angle` (rad) along a
                               cycloidal profile (zero rate and acceleration at
                               both ends): the multi-axis table's axis change */
    SC_SIM_SEG_REMOUNT = 3, /* manual re-mount: slow random smooth tumble of
                               the unit, ending in mounting `mount` */
    SC_SIM_SEG_GAP = 4,     /* manual re-mount as a data gap: no samples (seq
                               and utime jump), mounting `mount` afterwards */
    SC_SIM_SEG_HAND = 5     /* hand motion (hand_kind): the unit off the table,
                               moved and turned by a hand, ending at rest */
} sc_sim_seg_type_t;

/* What a HAND segment does (the table stays at rest during it). With
 * x = tau / duration, mj(x) = 10x^3 - 15x^4 + 6x^5 (minimum jerk) and
 * b4(x) = sin^4(pi x):
 *   POSE:  G(t) = Rot(e, theta mj(x)) Rot(swing, b4(x)) G0, ending with the
 *          nominal instrument frame at attitude Rot(pose) (instrument -> ENU);
 *          (e, theta) the shortest rotation there;
 *   MOUNT: the same, ending exactly in table mounting `mount` (a hand
 *          re-mount: per unit, installation errors included);
 *   SPIN:  G(t) = Rot(G0 Mn e_axis, a(t)) G0 about the nominal instrument
 *          axis `axis`, a(t) ROTATE's profile (plateau `rate`, ramps
 *          `accel_time`), angle = rate (duration - accel_time).
 * Translation in all three (ENU, from the start point):
 *   p(t) = p0 + (pos - p0) mj(x) + bump b4(x) + shake sin(2 pi x) b4(x). */
typedef enum {
    SC_SIM_HAND_POSE = 0,
    SC_SIM_HAND_MOUNT = 1,
    SC_SIM_HAND_SPIN = 2
} sc_sim_hand_kind_t;

typedef struct {
    sc_sim_seg_type_t type;
    double duration;     /* s */
    double rate;         /* ROTATE: plateau rate, rad/s */
    double angle;        /* MOVE: rad */
    double accel_time;   /* ROTATE: ramp time, s; <= 0: cfg.accel_time */
    int axis;            /* ROTATE / MOVE: table axis 0 or 1 */
    int mount;           /* REMOUNT / GAP / HAND MOUNT: new mounting, SC_SIM_MOUNT_* */
    /* hand plans (sc_sim_plan_hand_*, remount_hand) */
    int hand;            /* STATIC: rest in the hand (tremor when cfg enables it) */
    sc_sim_hand_kind_t hand_kind; /* HAND */
    double pose[3];      /* HAND POSE: target attitude, rotation vector, rad */
    double pos[3];       /* HAND: target position, ENU, m (from the start point) */
    double bump[3];      /* HAND: lift, m (times b4) */
    double shake[3];     /* HAND: back and forth, m (times sin(2 pi x) b4) */
    double swing[3];     /* HAND POSE / MOUNT: swing rotation vector, rad (times b4) */
} sc_sim_segment_t;

/* Mountings: which instrument axis lies (roughly) along table axis 0. */
enum {
    SC_SIM_MOUNT_X = 0, SC_SIM_MOUNT_Y = 1, SC_SIM_MOUNT_Z = 2,
    SC_SIM_MOUNT_NX = 3, SC_SIM_MOUNT_NY = 4, SC_SIM_MOUNT_NZ = 5,
    SC_SIM_N_MOUNTS = 6
};

/* Options of the plan builders (sc_sim_plan_*). */
typedef struct {
    double t_initial;    /* initial static period (alignment), s: 120 */
    double t_pause;      /* static pauses inside a cycle, s: 20 */
    double t_rotate;     /* each rotation (one direction, with ramps), s: 300 */
    double rate;         /* rotation rate, rad/s: 10 deg/s */
    double accel_time;   /* ramp time, s: 2 */
    double t_remount;    /* manual re-mount between cycles, s: 60 */
    int remount_gap;     /* 0: tumble (REMOUNT), 1: data gap (GAP) */
    /* multi-axis plan */
    double t_rotate_multi; /* each rotation, s: 60 */
    double t_pause_multi;  /* s: 5 */
    double t_reorient;     /* axis change about axis 1, s: 5 */
    int n_blocks;          /* blocks of (x, y, z) cycles: 5 */
    /* remount_gap 2: re-mounts done by a hand (sc_sim_plan_three_cycles,
     * sc_sim_plan_cycles with naxes 1): on the table for a third of
     * t_remount, a hand move (translation included) to a random pose in
     * the air, a held rest, a hand move onto the new mounting, the rest on
     * the table; hand_* below set the bounds, seed the draws. */
    double hand_rate;      /* peak rotation rate of a hand move, rad/s: 300 deg/s */
    double hand_acc;       /* peak translation acceleration, m/s^2: 5 */
    uint64_t hand_seed;    /* draws of the hand plans and hand re-mounts: 1 */
} sc_sim_plan_opts_t;

/* Options of the hand plans (sc_sim_plan_hand_ferraris / _poses). */
typedef struct {
    double rate;         /* peak rotation rate of a hand move, rad/s (bound) */
    double acc;          /* peak translation acceleration of a move, m/s^2 (bound) */
    double spin_rate;    /* Ferraris: plateau (= peak) rate of the spins, rad/s: 900 deg/s */
    int spin_turns;      /* Ferraris: full turns of each spin: 3 */
    double rest;         /* rest per pose, s: Ferraris 9; poses: uniform in [rest-1, rest+1] */
    int n_poses;         /* poses: random poses after the first: 36 */
    double t_initial;    /* first rest, s: 10 */
    double max_offset;   /* hand positions stay within this of the start, m: 0.3 */
    uint64_t seed;       /* 1 */
} sc_sim_hand_opts_t;

/* ---- temperature ------------------------------------------------------- */
typedef enum {
    SC_SIM_TEMP_CONSTANT = 0,    /* T_i = t0 + offset_i */
    SC_SIM_TEMP_SELF_HEATING = 1,/* sum_j amp_j (1 - e^-t/tau_j), per sensor
                                    gain, first-order lag and delay */
    SC_SIM_TEMP_CHAMBER = 2,     /* air: triangle/sawtooth t0 -> hi -> lo ..,
                                    sensors follow through first-order lags */
    SC_SIM_TEMP_SINGLE_EXP = 3,  /* T = t0 + A (1 - e^-t/tau), identical on all
                                    sensors (degenerate: dT/dt affine in T) */
    SC_SIM_TEMP_RAMP = 4,        /* T = t0 + rate t, identical (degenerate) */
    SC_SIM_TEMP_TABLE = 5        /* user table, monotone cubic (PCHIP) */
} sc_sim_temp_kind_t;

typedef struct {
    sc_sim_temp_kind_t kind;
    double t0;                       /* C, start temperature */
    double offset[SC_SIM_N_TEMP];    /* C, per-sensor constant offsets */
    /* self-heating */
    int n_exp;
    double amp[SC_SIM_N_EXP];        /* C */
    double tau[SC_SIM_N_EXP];        /* s */
    double gain[SC_SIM_N_TEMP];      /* per-sensor amplitude factor */
    double lag[SC_SIM_N_TEMP];       /* s, first-order lag per sensor */
    double delay[SC_SIM_N_TEMP];     /* s, pure delay per sensor */
    /* chamber (air starts at t0, first towards air_hi) */
    double air_lo, air_hi;           /* C */
    double up_rate, down_rate;       /* C/s, both > 0 */
    double chamber_lag[SC_SIM_N_TEMP]; /* s */
    /* single exponential */
    double exp_amp, exp_tau;         /* C, s */
    /* ramp */
    double ramp_rate;                /* C/s */
    /* table: n rows of (time s, six temperatures C); held constant outside */
    int table_n;
    const double *table_t;           /* [table_n], increasing */
    const double (*table_T)[SC_SIM_N_TEMP]; /* [table_n][6] */
} sc_sim_temp_cfg_t;

/* Cursor of the piecewise profiles (internal). */
typedef struct {
    int k;              /* chamber: current piece; table: current interval */
    double tk, ak, bk;  /* chamber: piece start, air at start, air slope */
    double yk[SC_SIM_N_TEMP];
} sc_sim_temp_cursor_t;

/* ---- events ------------------------------------------------------------ */
/* IMU status bits (INTERFACES.md imu_raw_t.status). */
#define SC_SIM_ST_GYRO_SAT 0x1
#define SC_SIM_ST_ACC_SAT 0x2
#define SC_SIM_ST_FAULT 0x4

typedef struct {
    /* imu_raw_t fields */
    int64_t utime;        /* end of the sample interval, us */
    int32_t unit_id;
    int32_t seq;
    int32_t dtheta[3];    /* counts */
    int32_t dv[3];        /* counts */
    int32_t status;
    /* truth and diagnostics (not published) */
    int64_t index;        /* sample index k: interval [t_{k-1}, t_k] */
    double t;             /* end of interval, s since start */
    double dt;            /* interval, s */
    double dtheta_si[3];  /* output increment before quantisation, rad */
    double dv_si[3];      /* m/s */
    double dtheta_true[3];/* increment of the true absolute rate (no errors) */
    double dv_true[3];    /* increment of the true specific force */
    double C[9];          /* true attitude instrument -> ENU at t */
} sc_sim_imu_t;

typedef struct {
    /* temperature_t fields */
    int64_t utime;
    int32_t unit_id;
    int32_t seq;
    int16_t accel[3];     /* counts */
    int16_t gyro[3];
    int32_t status;       /* bit i: channel i invalid (0-2 accel, 3-5 gyro) */
    /* truth */
    int64_t index;
    double t;
    double T[SC_SIM_N_TEMP];     /* true temperatures, C */
    double dTdt[SC_SIM_N_TEMP];  /* C/s */
} sc_sim_temp_t;

typedef enum { SC_SIM_EV_IMU = 1, SC_SIM_EV_TEMP = 2 } sc_sim_ev_type_t;

typedef struct {
    sc_sim_ev_type_t type;
    int unit;             /* index 0..n_units-1 */
    sc_sim_imu_t imu;     /* valid when type == SC_SIM_EV_IMU */
    sc_sim_temp_t temp;   /* valid when type == SC_SIM_EV_TEMP */
} sc_sim_event_t;

/* Fault injection: called for every event before it is emitted; it may edit
 * the event (status bits, counts, invalid mask, ...) and decide its fate. A
 * dropped IMU sample still consumes its seq (the gap shows as lost). */
typedef enum {
    SC_SIM_FAULT_PASS = 0,
    SC_SIM_FAULT_DROP = 1,
    SC_SIM_FAULT_DUPLICATE = 2   /* emitted twice */
} sc_sim_fault_action_t;
typedef sc_sim_fault_action_t (*sc_sim_fault_fn)(void *user, sc_sim_event_t *ev);

/* ---- configuration ----------------------------------------------------- */
typedef enum {
    SC_SIM_TRUTH_DRAW = 0,   /* N(0, sigma0 of the grade) per unit, by seed */
    SC_SIM_TRUTH_ZERO = 1,   /* a perfect sensor */
    SC_SIM_TRUTH_GIVEN = 2   /* cfg.truth[unit][] (sim order; from library state
                                order: sc_sim_params_from_states) */
} sc_sim_truth_mode_t;

typedef struct {
    uint64_t seed;
    int n_units;                      /* 1..SC_SIM_MAX_UNITS */
    int32_t unit_id[SC_SIM_MAX_UNITS];/* default 1, 2, ... */
    int64_t utime0;                   /* utime of t = 0, us */

    /* IMU output */
    double sample_rate;               /* Hz: 100 */
    double dtheta_lsb;                /* rad: 1e-7 */
    double dv_lsb;                    /* m/s: 1e-6 */
    int quant_carry;                  /* carry the remainder: 1 */
    int n_sub;                        /* GL sub-intervals (3 nodes each): 2 */
    double gyro_range;                /* rad/s, saturation: 400 deg/s */
    double acc_range;                 /* m/s^2: 30 g */

    /* environment */
    double latitude;                  /* rad: 55.75 deg */
    double gravity;                   /* m/s^2: 9.8155 */
    double earth_rate;                /* rad/s: 7.292115e-5 */
    double t_ref;                     /* C: 25 */

    /* turntable */
    double axis_azimuth;              /* axis 0 from North towards East: 30 deg */
    double axis_tilt;                 /* axis 0 above horizontal: 0.3 deg */
    double axis1_dir[3];              /* axis 1 in the table basis (t1 = axis 0,
                                         t2 = horizontal, t3 ~ up): (1,1,1)/sqrt3,
                                         the diagonal of the x mounting, so
                                         -120 deg brings the next axis along axis 0 */
    int naxes;                        /* 1, or 2 for the multi-axis table */
    double accel_time;                /* default ramp time, s: 2 */
    double rate_ripple;               /* relative rate ripple: 0.005 */
    double ripple_freq;               /* Hz: 0.37 */
    double wobble;                    /* bearing wobble, rad: 5 arcsec */

    /* plan */
    int n_segs;
    sc_sim_segment_t seg[SC_SIM_MAX_SEGS];
    int initial_mount;                /* SC_SIM_MOUNT_X */

    /* unit: truth, mounting, lever arm */
    sc_grade_t grade;                 /* SC_GRADE_NAV */
    sc_sim_truth_mode_t truth_mode;   /* DRAW */
    double truth[SC_SIM_MAX_UNITS][SC_SIM_NP]; /* GIVEN: SI, sim order */
    int with_lever;                   /* lever arm enabled: 0 */
    int with_gsens;                   /* g-sensitive gyro drift enabled: 0 */
    double lever_sigma;               /* m, when drawn: 0.5 */
    double mount_sigma;               /* installation error per axis, rad: 1 deg */
    int mount_given;                  /* use mount_err below instead of drawing */
    double mount_err[SC_SIM_MAX_UNITS][SC_SIM_N_MOUNTS][3]; /* rotation vectors */
    double tumble_amp;                /* wobble amplitude of a tumble, rad: 20 deg */
    double lift;                      /* translation during a tumble, m: 0 */
    /* hand tremor during the hand rests (STATIC segments with .hand set):
     * three sinusoids (8.3, 9.7, 11.1 Hz) per rotation / translation axis,
     * flat-top window with 0.2 s min-jerk ramps; 0: none */
    double tremor_rot;                /* rad amplitude: 0 */
    double tremor_pos;                /* m amplitude: 0 */

    /* noise */
    int noise_free;                   /* no noise at all (IMU and temperature): 0 */
    double gyro_arw;                  /* rad/sqrt(s); < 0: from the grade */
    double acc_vrw;                   /* (m/s)/sqrt(s); < 0: from the grade */
    double gyro_bi_sigma, gyro_bi_tau;/* Gauss-Markov bias instability: 0, 600 s */
    double acc_bi_sigma, acc_bi_tau;  /* 0, 600 s */

    /* temperature */
    sc_sim_temp_cfg_t temp;           /* self-heating */
    double temp_rate;                 /* Hz: 10 */
    double temp_lsb;                  /* C: 1/256 */
    double temp_noise;                /* C: 0.005 */
    /* units >= 1 follow the profile approximately (unit 0 exactly):
     * T_u(t) = t0 + off + gain (T(t - delay) - t0), gain = 1 - |N| sigma */
    double unit_temp_offset_sigma;    /* C: 0.2 */
    double unit_temp_gain_sigma;      /* 0.02 */
    double unit_temp_delay_sigma;     /* s: 10 */

    /* faults */
    sc_sim_fault_fn fault_cb;         /* NULL */
    void *fault_user;
    double imu_drop_prob;             /* random IMU sample loss: 0 */
    uint32_t temp_dead_mask;          /* channels dead ... */
    double temp_dead_from;            /* ... from this time, s */
} sc_sim_config_t;

/* Defaults above, the default plan and the self-heating profile. */
void sc_sim_config_default(sc_sim_config_t *cfg);
/* Noise-free and (practically) quantisation-free: no noise (IMU and
 * temperature; temperature counts keep temp_lsb), dtheta LSB 1e-9 rad, dv
 * LSB 1e-10 m/s. Counts are int32: |increment| must stay below 2^31 LSB per
 * sample or the sample saturates (status bit, clamped): 2.1 rad and 0.21 m/s
 * at these LSBs, so an LSB of 1e-12 would saturate dv. The *_si fields of a
 * sample are the unquantised increments in any case. Keeps the truth mode:
 * set truth_mode = SC_SIM_TRUTH_ZERO as well for a perfect sensor. */
void sc_sim_config_ideal(sc_sim_config_t *cfg);

/* Plan builders; each replaces cfg's plan. opts NULL: defaults. */
void sc_sim_plan_opts_default(sc_sim_plan_opts_t *o);
/* Initial static, then for x, y, z along axis 0: pause, rotate +, pause,
 * rotate -, pause; re-mounts (tumble or gap) between the cycles. naxes = 1. */
sc_status_t sc_sim_plan_three_cycles(sc_sim_config_t *cfg, const sc_sim_plan_opts_t *o);
/* Multi-axis table: initial static, then n_blocks x (for x, y, z: rotate +,
 * pause, rotate -, pause, reorient -120 deg about axis 1). naxes = 2. */
sc_status_t sc_sim_plan_multi_axis(sc_sim_config_t *cfg, const sc_sim_plan_opts_t *o);
/* A free plan (sc_sim_plan_cycles): the initial static period o->t_initial,
 * then cycles in any order (an axis may repeat). Cycle i: if its axis
 * differs from the one along table axis 0, an axis change (naxes 1: a
 * manual re-mount of o->t_remount, tumble or gap as o->remount_gap, as in
 * the three-cycles plan; naxes 2: a move of the unit by -+120 deg about
 * table axis 1 in o->t_reorient, as in the multi-axis plan); then a static
 * wait of t_wait + t_pause, rotation + for t_rotate, pause t_pause,
 * rotation - for t_rotate, pause t_pause, at o->rate. The three-cycles plan
 * is exactly "x:300:20,y:300:20,z:300:20" with naxes 1. */
#define SC_SIM_MAX_CYCLES 16
typedef struct {
    int axis;           /* instrument axis along table axis 0: 0 x, 1 y, 2 z */
    double t_rotate;    /* each rotation (one direction, with ramps), s */
    double t_pause;     /* static pauses inside the cycle, s */
    double t_wait;      /* extra static before the cycle (after the axis change), s */
} sc_sim_cycle_t;
/* "A:R[:P[:W]],..." (A = x|y|z; R, P, W seconds; P defaults to
 * default_pause, W to 0) into cyc[0..max-1]; the count, or -1 if malformed
 * or more than max. */
int sc_sim_parse_cycles(const char *s, double default_pause, sc_sim_cycle_t *cyc, int max);
/* SC_E_ARG for naxes not 1 or 2, no cycles, a rotation shorter than its two
 * ramps plus 1 s, a pause <= 0, a wait < 0 or too many re-mounts. */
sc_status_t sc_sim_plan_cycles(sc_sim_config_t *cfg, const sc_sim_plan_opts_t *o, int naxes,
                               const sc_sim_cycle_t *cyc, int n);
/* Hand plans (no turntable; the table stays at rest, the unit is held).
 * Ferraris-like: six faces (z up, z down, x up, x down, y up, y down), each
 * at rest for o->rest, hand flips between them; then for x, y, z: the axis
 * held up, rest, a spin of spin_turns turns at spin_rate, rest. Poses
 * (imu_tk-like): n_poses random attitudes (uniform on SO(3)), rest 3-5 s
 * each, random hand moves between. Every move: duration from the rate
 * bound, (1.875 theta + 4.08 |swing|) / rate, at least 0.4 s; translation
 * split randomly between a displacement to a random point within
 * max_offset, a lift and a shake, scaled so that the bound
 * (5.7735 |dp| + 39.48 |bump| + c |shake|) / D^2 is a random 0.6..1 of acc.
 * Both set naxes 1, rate_ripple 0 and gyro_range >= 2000 deg/s. SC_E_ARG on
 * bad options or too many segments. */
void sc_sim_hand_opts_default(sc_sim_hand_opts_t *o);
sc_status_t sc_sim_plan_hand_ferraris(sc_sim_config_t *cfg, const sc_sim_hand_opts_t *o);
sc_status_t sc_sim_plan_hand_poses(sc_sim_config_t *cfg, const sc_sim_hand_opts_t *o);
/* Nominal attitude (instrument -> ENU, no installation error, table at
 * zero) of mounting `mount` for cfg's table axis. */
void sc_sim_nominal_attitude(const sc_sim_config_t *cfg, int mount, double C[9]);
void sc_sim_plan_clear(sc_sim_config_t *cfg);
sc_status_t sc_sim_plan_add(sc_sim_config_t *cfg, const sc_sim_segment_t *seg);
/* Convenience adders */
sc_status_t sc_sim_plan_static(sc_sim_config_t *cfg, double duration);
sc_status_t sc_sim_plan_rotate(sc_sim_config_t *cfg, int axis, double rate, double duration);
sc_status_t sc_sim_plan_move(sc_sim_config_t *cfg, int axis, double angle, double duration);
sc_status_t sc_sim_plan_remount(sc_sim_config_t *cfg, int mount, double duration, int gap);
/* Total duration of cfg's plan, s. */
double sc_sim_plan_duration(const sc_sim_config_t *cfg);

/* Default temperature profiles (replace cfg->temp, keep the rest). */
void sc_sim_temp_constant(sc_sim_temp_cfg_t *t, double t0);
void sc_sim_temp_self_heating(sc_sim_temp_cfg_t *t);
void sc_sim_temp_chamber(sc_sim_temp_cfg_t *t);
void sc_sim_temp_single_exp(sc_sim_temp_cfg_t *t);
void sc_sim_temp_ramp(sc_sim_temp_cfg_t *t, double rate);
/* rows: n >= 2, t increasing; the arrays must outlive the simulator */
sc_status_t sc_sim_temp_table(sc_sim_temp_cfg_t *t, int n, const double *time,
                              const double (*temps)[SC_SIM_N_TEMP]);
/* Temperatures and exact derivatives of a profile at time t (s). `cur` is a
 * cache for the piecewise profiles, zero-initialised by the caller, or NULL. */
void sc_sim_temp_eval(const sc_sim_temp_cfg_t *t, sc_sim_temp_cursor_t *cur, double time,
                      double T[SC_SIM_N_TEMP], double dTdt[SC_SIM_N_TEMP]);

/* ---- simulator state ----------------------------------------------------- */
typedef struct {              /* random tumble of one re-mount (internal) */
    double e1[3], e2[3];      /* wobble axes */
    double a1, a2;            /* wobble amplitudes, rad */
    double n1, n2, p1, p2;    /* wobble cycles and phases */
    double e[3], theta;       /* main rotation: M_new M_old^T = Rot(e, theta) */
    double lift_dir[3];
} sc_sim_tumble_t;

typedef struct {              /* hand state of a unit at a segment start (internal) */
    double G0[9];             /* hand rotation: C = P G M[mount0] */
    double e[3], theta;       /* POSE / MOUNT: G_end G0^T = Rot(e, theta) */
    double spin[3];           /* SPIN: axis (table frame) */
} sc_sim_hand_t;

typedef struct {              /* one unit (internal) */
    int32_t unit_id;
    double p[SC_SIM_NP];      /* truth, SI */
    double M[SC_SIM_N_MOUNTS][9]; /* mountings (instrument -> table basis in ENU) */
    double lever[3];
    sc_sim_tumble_t tumble[SC_SIM_MAX_REMOUNTS];
    sc_sim_hand_t hand[SC_SIM_MAX_SEGS + 1]; /* [n_segs]: after the end */
    double temp_off, temp_gain, temp_delay;
    sc_sim_temp_cursor_t tcur;
    sc_sim_rng_t rng_imu, rng_temp, rng_fault;
    double rem_th[3], rem_dv[3]; /* quantisation remainders, rad, m/s */
    double gm_g[3], gm_a[3];     /* Gauss-Markov states */
    int32_t temp_seq;
} sc_sim_unit_t;

typedef struct {              /* precomputed plan segment (internal) */
    double t0, t1;            /* start, end, s */
    double phi0[2];           /* table angles at the start */
    int mount0;               /* mounting at the start */
    int remount;              /* ordinal among REMOUNT segments, or -1 */
    double pos0[3];           /* hand translation at the start, ENU, m */
} sc_sim_segx_t;

typedef struct {
    sc_sim_config_t cfg;
    double dt;                 /* 1 / sample_rate */
    double total;              /* plan duration, s */
    double u[3];               /* Earth rate, ENU */
    double a0[3], tb[9];       /* axis 0; table basis columns t1 t2 t3 (ENU) */
    double a1[3];              /* axis 1 (ENU at phi0 = 0) */
    double wob_axis[3];
    double arw, vrw;           /* noise densities in use */
    sc_sim_segx_t segx[SC_SIM_MAX_SEGS];
    double pos_end[3];         /* hand translation after the end */
    int hand_plan;             /* the plan has HAND segments or hand rests */
    int cur_seg;               /* cursor */
    sc_sim_unit_t unit[SC_SIM_MAX_UNITS];
    /* streaming */
    int64_t k_next;            /* next IMU sample (its end index) */
    int64_t m_next;            /* next temperature reading */
    int64_t n_imu, n_temp;     /* last indices within the plan */
    sc_sim_event_t queue[2 * SC_SIM_MAX_UNITS];
    int q_head, q_len;
    int initialised;
} sc_sim_t;

/* Validates cfg, draws truths and mountings, precomputes the plan. */
sc_status_t sc_sim_init(sc_sim_t *s, const sc_sim_config_t *cfg);

/* Next event in time order (IMU before temperature at equal times, units in
 * order). Returns 1 with *ev filled, 0 at the end of the plan, <0 on error. */
int sc_sim_next(sc_sim_t *s, sc_sim_event_t *ev);

/* Plan duration, s; number of IMU sample intervals of the plan (incl. the
 * ones lost in gaps): seq runs 0 .. n-1, utime = utime0 + (seq + 1) / rate. */
double sc_sim_duration(const sc_sim_t *s);
int64_t sc_sim_n_imu(const sc_sim_t *s);

/* ---- truth queries ----------------------------------------------------- */
typedef struct {
    double t;
    int naxes;
    double angle[2];          /* rad, unwrapped; axis 0 = horizontal axis */
    double rate[2];           /* rad/s */
    double accel[2];          /* rad/s^2 */
    const char *phase;        /* "static", "rotate", "reorient", "remount", "end" */
    int seg;                  /* plan segment index, -1 after the end */
    sc_sim_seg_type_t seg_type;
    int mount;                /* mounting in force (target during a re-mount) */
    int in_gap;               /* inside a data gap */
} sc_sim_table_t;

typedef struct {
    double t;
    double C[9];              /* instrument -> ENU */
    double q[4];              /* same, quaternion */
    double f[3];              /* true specific force at the unit, instrument, m/s^2 */
    double w[3];              /* true absolute rate, instrument, rad/s */
    double w_rel[3];          /* rate relative to the Earth, instrument */
    double wdot_rel[3];       /* its derivative, instrument, rad/s^2 */
    double pos[3];            /* translation of the unit (hand, lift), ENU, m from t = 0 */
    double vel[3];            /* its rate, ENU, m/s */
    double acc[3];            /* its second derivative, ENU, m/s^2: f = C^T (acc + (0,0,g)) */
    double T[SC_SIM_N_TEMP];  /* C */
    double dTdt[SC_SIM_N_TEMP];
    sc_sim_table_t table;
} sc_sim_truth_t;

sc_status_t sc_sim_table_at(sc_sim_t *s, double t, sc_sim_table_t *tt);
sc_status_t sc_sim_truth_at(sc_sim_t *s, int unit, double t, sc_sim_truth_t *tr);
/* Truth vector of a unit (SC_SIM_NP, SI, sim order), NULL if out of range. */
const double *sc_sim_truth_params(const sc_sim_t *s, int unit);
/* Parameter i (sim order, SI) of a unit as it is now: the truth vector plus,
 * for the biases, the Gauss-Markov wander (gyro_bi_sigma, acc_bi_sigma). */
double sc_sim_param_now(const sc_sim_t *s, int unit, int i);
/* Truth now (sc_sim_param_now) as (name, value) pairs of the enabled groups,
 * no attitude: 36 (+3 lever) (+9 gsens). Returns the count, or <0 if max is
 * too small. */
int sc_sim_truth_list(const sc_sim_t *s, int unit, const char **names, double *values,
                      int max);
/* Lever arm of a unit (instrument axes, m; zero when disabled). */
sc_status_t sc_sim_lever(const sc_sim_t *s, int unit, double r[3]);

/* The sensor model alone (MODEL.md) for parameter vector p (SI, sim order):
 * f, w true (instrument); dT[6] = T - t_ref; dTdt[6]. Outputs f', w'. */
void sc_sim_sensor_model(const double p[SC_SIM_NP], const double f[3], const double w[3],
                         const double dT[SC_SIM_N_TEMP], const double dTdt[SC_SIM_N_TEMP],
                         double f_out[3], double w_out[3]);

/* Phase string of a segment type. */
const char *sc_sim_phase_name(sc_sim_seg_type_t type);

/* Small double helpers tests may use (flat row-major 3x3, Hamilton q). */
void sc_sim_dcm_to_quat(const double C[9], double q[4]);
void sc_sim_quat_to_dcm(const double q[4], double C[9]);
void sc_sim_rotvec_to_dcm(const double phi[3], double C[9]);
/* rotation vector of C (|phi| <= pi) */
void sc_sim_dcm_to_rotvec(const double C[9], double phi[3]);

#ifdef __cplusplus
}
#endif

#endif /* SC_SIM_H */

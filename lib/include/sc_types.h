/*
 * sc_types.h - the value types shared by the public API (sc_calib.h) and
 * the library's parts: the real type and its literals, status codes, the
 * nominal grades, the parameter descriptions and the temperature
 * pipeline's configuration and counters. Every public function returns an
 * sc_status_t.
 */
#ifndef SC_TYPES_H
#define SC_TYPES_H

#include <stdint.h>
#include <stddef.h>
#include "sc_config.h"

#if SC_REAL_DOUBLE
typedef double sc_real_t;
/* Literal of the real type: SC_R(0.5) is 0.5 or 0.5f. */
#define SC_R(x) (x)
#define SC_REAL_EPS 2.220446049250313e-16
#define SC_REAL_NAME "double"
#else
typedef float sc_real_t;
#define SC_R(x) (x##f)
#define SC_REAL_EPS 1.1920929e-07f
#define SC_REAL_NAME "float"
#endif

/* Status codes: SC_OK is zero, every error is negative. */
typedef enum {
    SC_OK = 0,
    SC_E_ARG = -1,          /* NULL pointer or argument out of range */
    SC_E_DIM = -2,          /* dimension outside 1..SC_UD_NMAX (or m, r limits) */
    SC_E_NOT_POSDEF = -3,   /* a D element came out <= 0 (or P not SPD) */
    SC_E_NAN = -4,          /* a non-finite input or result */
    SC_E_STATE = -5,        /* call not valid in the current state */
    SC_E_REJECTED = -6,     /* sample or measurement rejected (and counted) */
    SC_E_FORMAT = -7,       /* serialised data malformed, wrong version or size */
    SC_E_CRC = -8,          /* integrity check failed */
    SC_E_IO = -9            /* the port's storage failed */
} sc_status_t;

/* Short, constant name of a status code ("SC_OK", "SC_E_DIM", ...). */
const char *sc_status_str(sc_status_t s);

/* Nominal grades (docs/MODEL.md "Nominal grades"). */
typedef enum {
    SC_GRADE_NAV = 0,
    SC_GRADE_MEMS = 1,
    SC_GRADE_CONSUMER = 2, /* low-cost 16-bit MEMS: tens of mg, a few %, a few deg/s */
    SC_GRADE_COUNT = 3
} sc_grade_t;

/* One filter state: its parameter name and units.
 * Inside the filter every state is kept in a scaled engineering unit (mrad,
 * mg, ppm, deg/h, ...) so that the U-D factors of a float32 build span a
 * sensible range; si_per_unit converts to SI. */
typedef struct {
    const char *si_unit;    /* "m/s^2" */
    const char *eng_unit;   /* unit of the internal state and of reports: "mg" */
    sc_real_t si_per_unit;  /* SI value of one internal unit */
} sc_unit_t;

typedef struct {
    const char *name;       /* "acc.bias.x" (docs/INTERFACES.md) */
    const sc_unit_t *unit;  /* its group's units (shared) */
} sc_state_info_t;

/* Description of state i, 0 <= i < SC_N_STATES (NULL otherwise). */
const sc_state_info_t *sc_state_info(int i);

/* A priori sigma of state i for a grade (docs/MODEL.md "Nominal grades"),
 * internal units; 0 for an i or grade out of range. */
sc_real_t sc_state_sigma0(int i, sc_grade_t grade);

/* Index of the state named `name` (e.g. "gyro.bias.z"), or -1. */
int sc_state_index(const char *name);

/* The temperature pipeline (sc_thermal.h): configuration ... */
typedef struct {
    sc_real_t lsb_c;            /* C per count (default 1/256) */
    sc_real_t noise_c;          /* sensor noise sigma, C (default 0.005) */
    sc_real_t rate_psd;         /* q, PSD of the rate's random walk, C^2/s^3
                                   (default: tau_lag 4 s at 10 Hz) */
    sc_real_t rate_sigma_valid_c_s; /* own estimate valid below this rate
                                   sigma, C/s (default 1e-3) */
    sc_real_t min_c, max_c;     /* plausible range, C (default -60, +130) */
    int32_t gap_us;             /* message gap / channel outage that restarts
                                   the estimate, us (default 2 s, <= 60 s) */
    int32_t stuck_us;           /* unchanged count for this long = stuck, us
                                   (default 10 s) */
} sc_thermal_config_t;

/* ... and what it rejected, and why. */
typedef struct {
    uint32_t messages;          /* messages with an increasing utime */
    uint32_t accepted;          /* channel samples used by the estimator */
    uint32_t rej_flagged;       /* channel samples with the invalid bit */
    uint32_t rej_time;          /* messages with a non-increasing utime */
    uint32_t rej_absurd;        /* channel samples out of range / full scale */
    uint32_t rej_stuck;         /* channel samples while the channel is stuck */
    uint32_t stuck_events;      /* channels declared stuck */
    uint32_t gaps;              /* message gaps > gap_us */
    uint32_t reinits;           /* restarts of a channel that had an estimate */
} sc_thermal_stats_t;

#endif /* SC_TYPES_H */

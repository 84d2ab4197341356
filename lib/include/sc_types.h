/*
 * sc_types.h - the real type, literals and status codes shared by all of
 * selfcal. Every public function returns an sc_status_t.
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

#endif /* SC_TYPES_H */

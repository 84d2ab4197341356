/*
 * sc_math.h - libm wrappers of the real type and the few fixed-size
 * vector, 3x3 matrix and quaternion helpers the filter and integrator need.
 *
 * The wrappers exist so that a float build never calls a double libm
 * function (which would pull soft-double routines into a Cortex-M4F image).
 * Matrices are row-major flat sc_real_t[9] (A[3*i+j]; flat so that const
 * and non-const arrays mix without casts in ISO C99); quaternions are scalar-first
 * (w, x, y, z) and Hamilton (q1 * q2 applies q2 first when used as
 * v' = q v q*).
 */
#ifndef SC_MATH_H
#define SC_MATH_H

#include <math.h>
#include "sc_types.h"

#if SC_REAL_DOUBLE
#define sc_sqrt(x) sqrt(x)
#define sc_fabs(x) fabs(x)
#define sc_sin(x) sin(x)
#define sc_cos(x) cos(x)
#define sc_floor(x) floor(x)
#else
#define sc_sqrt(x) sqrtf(x)
#define sc_fabs(x) fabsf(x)
#define sc_sin(x) sinf(x)
#define sc_cos(x) cosf(x)
#define sc_floor(x) floorf(x)
#endif

/* True when x is neither NaN nor infinite (no libm call, no promotion). */
/* a - b for time stamps in us, saturated to the int64 range: every time
 * difference in the library is taken with this. */
static inline int64_t sc_time_diff_us(int64_t a, int64_t b)
{
    if (b < 0 && a > INT64_MAX + b) {
        return INT64_MAX;
    }
    if (b > 0 && a < INT64_MIN + b) {
        return INT64_MIN;
    }
    return a - b;
}

static inline int sc_isfinite(sc_real_t x)
{
    return (x == x) && (x - x == x - x);
}

void sc_vec3_cross(const sc_real_t a[3], const sc_real_t b[3], sc_real_t out[3]);
sc_real_t sc_vec3_dot(const sc_real_t a[3], const sc_real_t b[3]);
sc_real_t sc_vec3_norm(const sc_real_t a[3]);

/* out = A x (out may not alias x) */
void sc_mat3_mul_vec(const sc_real_t A[9], const sc_real_t x[3], sc_real_t out[3]);
/* out = A^T x (out may not alias x) */
/* [lib/ref: verification builds only] */
void sc_mat3_tmul_vec(const sc_real_t A[9], const sc_real_t x[3], sc_real_t out[3]);
/* out = A B (out may not alias A or B) */
void sc_mat3_mul(const sc_real_t A[9], const sc_real_t B[9], sc_real_t out[9]);
/* out = [a x], the skew matrix with [a x] b = a x b */
void sc_mat3_skew(const sc_real_t a[3], sc_real_t out[9]);

/* out = p * q (out may not alias p or q) */
void sc_quat_mul(const sc_real_t p[4], const sc_real_t q[4], sc_real_t out[4]);
/* Normalises q in place; SC_E_NAN if its norm is zero or not finite. */
sc_status_t sc_quat_normalize(sc_real_t q[4]);
/* Direction cosine matrix C with v_ref = C v_body for q body -> reference. */
void sc_quat_to_dcm(const sc_real_t q[4], sc_real_t C[9]);
/* Quaternion of a rotation vector phi (rad); exact, any magnitude. */
void sc_quat_from_rotvec(const sc_real_t phi[3], sc_real_t q[4]);
/* Quaternion of a rotation matrix C (b -> ref), Shepperd's method; the
 * result is normalised with q[0] >= 0. SC_E_NAN if C is not finite. */
sc_status_t sc_quat_from_dcm(const sc_real_t C[9], sc_real_t q[4]);
/* v_ref = q v_body q* (out may not alias v) */
void sc_quat_rotate(const sc_real_t q[4], const sc_real_t v[3], sc_real_t out[3]);

#endif /* SC_MATH_H */

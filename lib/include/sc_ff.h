/*
 * sc_ff.h - float-float ("double-single") arithmetic on sc_real_t.
 *
 * A value is the unevaluated sum hi + lo with |lo| <= ulp(hi)/2, which
 * carries about twice the significand of sc_real_t (48 bits in the float
 * build, 106 in the double build). The strapdown integrator keeps its
 * long-running attitude in this form so that hours of float32 round-off
 * do not add up to a visible drift (sc_strapdown.h explains the budget).
 *
 * The algorithms are Dekker's and Knuth's error-free transformations
 * (two-sum, fast two-sum, Veltkamp/Dekker splitting, two-product). They are
 * written without fmaf(), so they work on any IEEE binary32/binary64
 * arithmetic that rounds to nearest and evaluates in the declared type:
 *  - FLT_EVAL_METHOD must be 0 (SSE on x86-64, the Cortex-M4F FPU; not x87),
 *    checked below;
 *  - the compiler must not re-associate (no -ffast-math, checked below);
 *  - the compiler must not contract a*b+c into an FMA (-ffp-contract=off):
 *    in the Veltkamp split t = s*a; hi = t - (t - a), fusing s*a into the
 *    subtractions changes hi and breaks the exactness of the two-product.
 *    GCC in an ISO mode (-std=c99, as the Makefile builds) does not
 *    contract; -std=gnu99 does by default on FMA targets (Cortex-M4F), so
 *    such a build needs -ffp-contract=off. No macro reveals contraction;
 *    the attitude tests of tests/test_strapdown.c catch it (built with
 *    -mfma -ffp-contract=fast on x86-64, the float build's 3-hour error
 *    was 19 arcsec instead of 0.07).
 *
 * Error bounds (u = 2^-24 in the float build, 2^-53 in the double build):
 * sc_ff_add is the "sloppy" add, with an ABSOLUTE error below about
 * 2 u^2 (|a| + |b|); sc_ff_mul has a relative error below about 4 u^2.
 * The integrator only needs absolute accuracy on unit quaternions and
 * rotation vectors, which these bounds give.
 *
 * These are static inline helpers (like sc_isfinite in sc_math.h), not
 * API functions: they never fail and return values, not a status.
 */
#ifndef SC_FF_H
#define SC_FF_H

#include <float.h>
#include <stdint.h>
#include "sc_types.h"

#if defined(__FAST_MATH__)
#error "sc_ff.h: float-float arithmetic does not survive -ffast-math"
#endif
#if defined(FLT_EVAL_METHOD) && (FLT_EVAL_METHOD != 0)
#error "sc_ff.h: needs FLT_EVAL_METHOD == 0 (no excess precision, e.g. not x87)"
#endif

typedef struct {
    sc_real_t hi;
    sc_real_t lo;
} sc_ff_t;

#if SC_REAL_DOUBLE
#define SC_FF_SPLITTER SC_R(134217729.0) /* 2^27 + 1 */
#else
#define SC_FF_SPLITTER SC_R(4097.0)      /* 2^12 + 1 */
#endif

static inline sc_ff_t sc_ff_make(sc_real_t hi, sc_real_t lo)
{
    sc_ff_t r;
    r.hi = hi;
    r.lo = lo;
    return r;
}

/* Exact: hi + lo == a + b, for any a, b (Knuth, 6 operations). */
static inline sc_ff_t sc_ff_two_sum(sc_real_t a, sc_real_t b)
{
    sc_ff_t r;
    sc_real_t bb;
    r.hi = a + b;
    bb = r.hi - a;
    r.lo = (a - (r.hi - bb)) + (b - bb);
    return r;
}

/* Exact when |a| >= |b| or a == 0 (Dekker, 3 operations). */
static inline sc_ff_t sc_ff_fast_two_sum(sc_real_t a, sc_real_t b)
{
    sc_ff_t r;
    r.hi = a + b;
    r.lo = b - (r.hi - a);
    return r;
}

/* Veltkamp/Dekker splitting: a == hi + lo, each with half the bits. */
static inline void sc_ff_split(sc_real_t a, sc_real_t *hi, sc_real_t *lo)
{
    sc_real_t t = SC_FF_SPLITTER * a;
    *hi = t - (t - a);
    *lo = a - *hi;
}

/* Exact: hi + lo == a * b (no overflow or underflow assumed). */
static inline sc_ff_t sc_ff_two_prod(sc_real_t a, sc_real_t b)
{
    sc_ff_t r;
    sc_real_t ah, al, bh, bl;
    r.hi = a * b;
    sc_ff_split(a, &ah, &al);
    sc_ff_split(b, &bh, &bl);
    r.lo = ((ah * bh - r.hi) + ah * bl + al * bh) + al * bl;
    return r;
}

static inline sc_ff_t sc_ff_neg(sc_ff_t a)
{
    return sc_ff_make(-a.hi, -a.lo);
}

/* a * 2^k for a power of two s (exact). */
static inline sc_ff_t sc_ff_scale(sc_ff_t a, sc_real_t pow2)
{
    return sc_ff_make(a.hi * pow2, a.lo * pow2);
}

static inline sc_ff_t sc_ff_add(sc_ff_t a, sc_ff_t b)
{
    sc_ff_t s = sc_ff_two_sum(a.hi, b.hi);
    s.lo += a.lo + b.lo;
    return sc_ff_fast_two_sum(s.hi, s.lo);
}

static inline sc_ff_t sc_ff_sub(sc_ff_t a, sc_ff_t b)
{
    return sc_ff_add(a, sc_ff_neg(b));
}

/* a + b for a plain real b. */
static inline sc_ff_t sc_ff_add_r(sc_ff_t a, sc_real_t b)
{
    sc_ff_t s = sc_ff_two_sum(a.hi, b);
    s.lo += a.lo;
    return sc_ff_fast_two_sum(s.hi, s.lo);
}

static inline sc_ff_t sc_ff_mul(sc_ff_t a, sc_ff_t b)
{
    sc_ff_t p = sc_ff_two_prod(a.hi, b.hi);
    p.lo += a.hi * b.lo + a.lo * b.hi;
    return sc_ff_fast_two_sum(p.hi, p.lo);
}

static inline sc_ff_t sc_ff_sqr(sc_ff_t a)
{
    sc_ff_t p = sc_ff_two_prod(a.hi, a.hi);
    p.lo += SC_R(2.0) * a.hi * a.lo;
    return sc_ff_fast_two_sum(p.hi, p.lo);
}

/* a * b for a plain real b. */
static inline sc_ff_t sc_ff_mul_r(sc_ff_t a, sc_real_t b)
{
    sc_ff_t p = sc_ff_two_prod(a.hi, b);
    p.lo += a.lo * b;
    return sc_ff_fast_two_sum(p.hi, p.lo);
}

/* a / b for a plain real b != 0 (one correction step). */
static inline sc_ff_t sc_ff_div_r(sc_ff_t a, sc_real_t b)
{
    sc_real_t q1 = a.hi / b;
    sc_ff_t p = sc_ff_two_prod(q1, b);
    sc_real_t r = ((a.hi - p.hi) - p.lo) + a.lo;
    return sc_ff_fast_two_sum(q1, r / b);
}

/* Exact conversion of an integer with |n| < 2^48 (float build) or < 2^62
 * (double build); integer arithmetic only besides the two conversions. */
static inline sc_ff_t sc_ff_from_i64(int64_t n)
{
#if SC_REAL_DOUBLE
    sc_real_t hi = (sc_real_t)n;
    return sc_ff_make(hi, (sc_real_t)(n - (int64_t)hi));
#else
    /* No float <-> int64 conversion: on a single-precision FPU libgcc does
     * (int64_t)float (__aeabi_f2lz) in soft double. n = nh 2^24 + nl with
     * 0 <= nl < 2^24 and |nh| < 2^24: both convert exactly, |nh 2^24| >= nl
     * (or nh = 0), and the fast two-sum gives hi = the nearest float to n
     * and lo = n - hi exactly, as the conversion did. */
    const int64_t nl = n & 0xFFFFFF;
    const int32_t nh = (int32_t)((n - nl) / 16777216);
    return sc_ff_fast_two_sum((sc_real_t)nh * SC_R(16777216.0), (sc_real_t)(int32_t)nl);
#endif
}

#endif /* SC_FF_H */

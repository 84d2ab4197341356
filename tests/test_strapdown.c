/*
 * test_strapdown.c - the strapdown integrator against analytic motions.
 *
 * Truth and sensor counts are generated here in double: the increments of
 * the motion over each sample (closed form for the large rotation, 3-point
 * Gauss-Legendre for the small Earth-rate and specific-force parts, error
 * below 1e-18 per sample), a sensor error model (misalignment/scale 1e-3,
 * gyro bias 1 deg/h, accelerometer bias 1 mg) that the caller's corrections
 * undo exactly, and quantisation to integer counts with the remainder
 * carried, as a real sensor does. The corrections are rounded to sc_real_t,
 * as a float caller would compute them.
 *
 * Run time: about 2 s at -O2 and 4.5 s under ASan/UBSan for the whole
 * suite (five 3-hour runs of 1.08 million samples), so no run is shortened.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "sc_strapdown.h"
#include "sc_math.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define LONG_RUN_S 10800.0 /* 3 h */

#define ARCSEC (M_PI / (180.0 * 3600.0)) /* 4.848e-6 rad */
#define OMEGA_E 7.292115e-5
#define G_LOCAL 9.80665
#define DEG (M_PI / 180.0)
#define UG (1e-6 * 9.80665)              /* one micro-g, m/s^2 */
#define DTHETA_LSB 1e-7
#define DV_LSB 1e-6
#define LATITUDE (55.75 * DEG)

/* ------------------------------------------------------------------ */
/* double-precision quaternion helpers (scalar first, Hamilton)        */

static void dq_mul(const double p[4], const double q[4], double o[4])
{
    o[0] = p[0] * q[0] - p[1] * q[1] - p[2] * q[2] - p[3] * q[3];
    o[1] = p[0] * q[1] + p[1] * q[0] + p[2] * q[3] - p[3] * q[2];
    o[2] = p[0] * q[2] - p[1] * q[3] + p[2] * q[0] + p[3] * q[1];
    o[3] = p[0] * q[3] + p[1] * q[2] - p[2] * q[1] + p[3] * q[0];
}

static void dq_axis_angle(const double n[3], double a, double q[4])
{
    double s = sin(0.5 * a);
    q[0] = cos(0.5 * a);
    q[1] = s * n[0];
    q[2] = s * n[1];
    q[3] = s * n[2];
}

static void dq_rotvec(const double r[3], double q[4])
{
    double a = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    double n[3] = {1, 0, 0};
    if (a > 0) {
        n[0] = r[0] / a;
        n[1] = r[1] / a;
        n[2] = r[2] / a;
    }
    dq_axis_angle(n, a, q);
}

static void dq_to_dcm(const double q[4], double C[9])
{
    const double w = q[0], x = q[1], y = q[2], z = q[3];
    C[0] = w * w + x * x - y * y - z * z;
    C[1] = 2 * (x * y - w * z);
    C[2] = 2 * (x * z + w * y);
    C[3] = 2 * (x * y + w * z);
    C[4] = w * w - x * x + y * y - z * z;
    C[5] = 2 * (y * z - w * x);
    C[6] = 2 * (x * z - w * y);
    C[7] = 2 * (y * z + w * x);
    C[8] = w * w - x * x - y * y + z * z;
}

/* v_body = C^T v_ref */
static void dcm_tmul(const double C[9], const double v[3], double o[3])
{
    int i;
    for (i = 0; i < 3; i++) {
        o[i] = C[i] * v[0] + C[3 + i] * v[1] + C[6 + i] * v[2];
    }
}

/* Rotation angle between two attitudes given as quaternions (rad). */
static double dq_angle(const double a[4], const double b[4])
{
    double ac[4] = {a[0], -a[1], -a[2], -a[3]}, d[4], v;
    dq_mul(ac, b, d);
    v = sqrt(d[1] * d[1] + d[2] * d[2] + d[3] * d[3]);
    return 2.0 * atan2(v, fabs(d[0]));
}

/* Rotation angle between a computed C (sc_real_t) and a true C (double). */
static double dcm_angle(const sc_real_t Ce[9], const double Ct[9])
{
    double E[9], e[3];
    int i, j;
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            E[3 * i + j] = (double)Ce[3 * i + 0] * Ct[3 * j + 0] + (double)Ce[3 * i + 1] * Ct[3 * j + 1] +
                           (double)Ce[3 * i + 2] * Ct[3 * j + 2];
        }
    }
    e[0] = 0.5 * (E[7] - E[5]);
    e[1] = 0.5 * (E[2] - E[6]);
    e[2] = 0.5 * (E[3] - E[1]);
    return sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
}

/* Exact Earth rotation of the reference frame since t0: R(-u t). */
static void earth_quat_true(double t, double E[4])
{
    double n[3] = {0, -cos(LATITUDE), -sin(LATITUDE)};
    dq_axis_angle(n, OMEGA_E * t, E);
}

static void earth_rate_ref(double u[3])
{
    u[0] = 0;
    u[1] = OMEGA_E * cos(LATITUDE);
    u[2] = OMEGA_E * sin(LATITUDE);
}

static void to_real4(const double q[4], sc_real_t o[4])
{
    int i;
    for (i = 0; i < 4; i++) {
        o[i] = (sc_real_t)q[i];
    }
}

static void from_real4(const sc_real_t q[4], double o[4])
{
    int i;
    for (i = 0; i < 4; i++) {
        o[i] = (double)q[i];
    }
}

/* The library's float-float inertial quaternion, in double. */
static void q_in_double(const sc_strapdown_t *sd, double q[4])
{
    int i;
    for (i = 0; i < 4; i++) {
        q[i] = (double)sd->q_in[i].hi + (double)sd->q_in[i].lo;
    }
}

static void make_config(sc_strapdown_config_t *cfg, int lsb_lo_zero)
{
    cfg->dtheta_lsb_hi = (sc_real_t)DTHETA_LSB;
    cfg->dtheta_lsb_lo = lsb_lo_zero ? (sc_real_t)0 : (sc_real_t)(DTHETA_LSB - (double)cfg->dtheta_lsb_hi);
    cfg->dv_lsb_hi = (sc_real_t)DV_LSB;
    cfg->dv_lsb_lo = (sc_real_t)(DV_LSB - (double)cfg->dv_lsb_hi);
    cfg->latitude_rad = (sc_real_t)LATITUDE;
    if (lsb_lo_zero) {
        /* a float LSB alone: the float-rounded value, whatever the build */
        cfg->dtheta_lsb_hi = (sc_real_t)(float)DTHETA_LSB;
    }
}

/* ------------------------------------------------------------------ */
/* motions: truth attitude (instrument -> reference) and exact increments */

enum { MOTION_SPIN, MOTION_CONE };

typedef struct {
    int kind;
    double q0[4];       /* attitude at t = 0 */
    /* spin: rotation at `rate` about the reference-fixed horizontal axis n */
    double n[3];
    double rate;
    /* cone: q_ref = q0 R_z(wc t) R_x(beta) R_z(-wc t), fixed to the Earth */
    double wc, beta;
} motion_t;

static void truth(const motion_t *m, double t, double q[4])
{
    if (m->kind == MOTION_SPIN) {
        double r[4];
        dq_axis_angle(m->n, m->rate * t, r);
        dq_mul(r, m->q0, q);
    } else {
        const double ez[3] = {0, 0, 1}, ex[3] = {1, 0, 0};
        double a[4], b[4], c[4], t1[4], t2[4];
        dq_axis_angle(ez, m->wc * t, a);
        dq_axis_angle(ex, m->beta, b);
        dq_axis_angle(ez, -m->wc * t, c);
        dq_mul(a, b, t1);
        dq_mul(t1, c, t2);
        dq_mul(m->q0, t2, q);
    }
}

/* Rotation relative to the Earth, integrated over [ta, tb], instrument
 * axes: closed form. */
static void rel_rotation_increment(const motion_t *m, double ta, double tb, double o[3])
{
    if (m->kind == MOTION_SPIN) {
        double C0[9], nb[3];
        dq_to_dcm(m->q0, C0);
        dcm_tmul(C0, m->n, nb); /* the axis is fixed in body axes too */
        o[0] = nb[0] * m->rate * (tb - ta);
        o[1] = nb[1] * m->rate * (tb - ta);
        o[2] = nb[2] * m->rate * (tb - ta);
    } else {
        /* w = wc (-sin(beta) sin(wc t), sin(beta) cos(wc t), cos(beta) - 1) */
        double sb = sin(m->beta), cb = cos(m->beta);
        o[0] = sb * (cos(m->wc * tb) - cos(m->wc * ta));
        o[1] = sb * (sin(m->wc * tb) - sin(m->wc * ta));
        o[2] = m->wc * (cb - 1.0) * (tb - ta);
    }
}

/* Gyro (absolute) and accelerometer (specific force at rest, (0,0,g) in
 * reference axes) increments over [ta, tb]. */
static void increments(const motion_t *m, double ta, double tb, double dth[3], double dv[3])
{
    static const double xg[3] = {-0.7745966692414834, 0.0, 0.7745966692414834};
    static const double wg[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
    double u[3], f[3] = {0, 0, G_LOCAL}, h = tb - ta;
    int k, i;
    earth_rate_ref(u);
    rel_rotation_increment(m, ta, tb, dth);
    for (i = 0; i < 3; i++) {
        dv[i] = 0;
    }
    for (k = 0; k < 3; k++) {
        double t = 0.5 * (ta + tb) + 0.5 * h * xg[k], q[4], C[9], ub[3], fb[3];
        truth(m, t, q);
        dq_to_dcm(q, C);
        dcm_tmul(C, u, ub);
        dcm_tmul(C, f, fb);
        for (i = 0; i < 3; i++) {
            dth[i] += 0.5 * h * wg[k] * ub[i];
            dv[i] += 0.5 * h * wg[k] * fb[i];
        }
    }
}

/* ------------------------------------------------------------------ */
/* sensor: error model, quantisation with remainder, caller's correction */

typedef struct {
    double theta[9], theta_inv[9];  /* gyro (I + Theta) and its inverse */
    double gamma[9], gamma_inv[9];  /* accelerometer (I + Gamma) */
    double gyro_bias[3], acc_bias[3];
    double rem_g[3], rem_a[3];      /* quantisation remainders, counts */
} sensor_t;

static void inv3(const double A[9], double X[9])
{
    double det = A[0] * (A[4] * A[8] - A[5] * A[7]) - A[1] * (A[3] * A[8] - A[5] * A[6]) +
                 A[2] * (A[3] * A[7] - A[4] * A[6]);
    X[0] = (A[4] * A[8] - A[5] * A[7]) / det;
    X[1] = (A[2] * A[7] - A[1] * A[8]) / det;
    X[2] = (A[1] * A[5] - A[2] * A[4]) / det;
    X[3] = (A[5] * A[6] - A[3] * A[8]) / det;
    X[4] = (A[0] * A[8] - A[2] * A[6]) / det;
    X[5] = (A[2] * A[3] - A[0] * A[5]) / det;
    X[6] = (A[3] * A[7] - A[4] * A[6]) / det;
    X[7] = (A[1] * A[6] - A[0] * A[7]) / det;
    X[8] = (A[0] * A[4] - A[1] * A[3]) / det;
}

static void sensor_init(sensor_t *s, int with_errors)
{
    static const double th[9] = {1.0e-3, 2.0e-4, -3.0e-4, -1.5e-4, -8.0e-4, 2.5e-4, 3.0e-4, -2.0e-4, 6.0e-4};
    static const double ga[9] = {-7.0e-4, 0, 0, 1.2e-4, 9.0e-4, 0, -2.2e-4, 1.7e-4, 4.0e-4};
    int i;
    memset(s, 0, sizeof *s);
    for (i = 0; i < 9; i++) {
        s->theta[i] = (i % 4 == 0 ? 1.0 : 0.0) + (with_errors ? th[i] : 0.0);
        s->gamma[i] = (i % 4 == 0 ? 1.0 : 0.0) + (with_errors ? ga[i] : 0.0);
    }
    inv3(s->theta, s->theta_inv);
    inv3(s->gamma, s->gamma_inv);
    if (with_errors) {
        s->gyro_bias[0] = 1.0 * 4.8481368e-6;  /* 1 deg/h */
        s->gyro_bias[1] = -0.7 * 4.8481368e-6;
        s->gyro_bias[2] = 0.4 * 4.8481368e-6;
        s->acc_bias[0] = 1e-3 * G_LOCAL;       /* 1 mg */
        s->acc_bias[1] = -0.6e-3 * G_LOCAL;
        s->acc_bias[2] = 0.8e-3 * G_LOCAL;
    }
}

static void quantise(const double M[9], const double bias[3], double h, const double inc[3],
                     double lsb, double rem[3], int32_t counts[3])
{
    int i;
    for (i = 0; i < 3; i++) {
        double meas = M[3 * i] * inc[0] + M[3 * i + 1] * inc[1] + M[3 * i + 2] * inc[2] + bias[i] * h;
        double c;
        rem[i] += meas / lsb;
        c = floor(rem[i] + 0.5);
        rem[i] -= c;
        counts[i] = (int32_t)c;
    }
}

/* corr = (I + M)^-1 (counts lsb - bias h) - counts lsb, rounded to sc_real_t */
static void correction(const double Minv[9], const double bias[3], double h, const int32_t counts[3],
                       double lsb, sc_real_t corr[3])
{
    double raw[3], x;
    int i;
    for (i = 0; i < 3; i++) {
        raw[i] = counts[i] * lsb - bias[i] * h;
    }
    for (i = 0; i < 3; i++) {
        x = Minv[3 * i] * raw[0] + Minv[3 * i + 1] * raw[1] + Minv[3 * i + 2] * raw[2];
        corr[i] = (sc_real_t)(x - counts[i] * lsb);
    }
}

typedef struct {
    int32_t gc[3], ac[3];
    sc_real_t gcorr[3], acorr[3];
    int32_t dt_us;
} sample_t;

/* The sample ending at t_us (period dt_us). */
static void make_sample(const motion_t *m, sensor_t *s, int64_t t_us, int32_t dt_us, sample_t *o)
{
    double ta = (double)(t_us - dt_us) * 1e-6, tb = (double)t_us * 1e-6, h = tb - ta;
    double dth[3], dv[3];
    increments(m, ta, tb, dth, dv);
    quantise(s->theta, s->gyro_bias, h, dth, DTHETA_LSB, s->rem_g, o->gc);
    quantise(s->gamma, s->acc_bias, h, dv, DV_LSB, s->rem_a, o->ac);
    correction(s->theta_inv, s->gyro_bias, h, o->gc, DTHETA_LSB, o->gcorr);
    correction(s->gamma_inv, s->acc_bias, h, o->ac, DV_LSB, o->acorr);
    o->dt_us = dt_us;
}

/* ------------------------------------------------------------------ */
/* the runner                                                          */

typedef struct {
    double duration_s;
    int samples_per_interval;   /* > 0 fixed; 0 variable (0..37, with empties) */
    int jitter;                 /* dt = 10000 +- a few us */
    int lsb_lo_zero;
    int check_cmid;             /* compare C_mid with the truth every sample */
    int plain_float;            /* also run a plain float32 quaternion integrator */
    int alpha_only;             /* also run double integrators without the coning
                                 * term, and with it but without its 1/6 part */
} run_opts_t;

typedef struct {
    double max_err;             /* sc_strapdown_attitude vs truth, interval ends */
    double max_err_ff;          /* float-float inertial q + exact Earth rotation */
    double max_err_no_earth;    /* inertial q taken as the reference attitude */
    double max_err_cmid;        /* C_mid vs truth at the sample mid time */
    double err_cmid_first;      /* the same for the first sample after init */
    double max_err_plain;       /* plain float32 integrator */
    double max_err_alpha_only;  /* double integrator without the coning term */
    double max_err_no_sixth;    /* double integrator, coning without 1/6 term */
    double final_err;
    long n_samples, n_intervals;
} run_result_t;

/* plain float32 strapdown: q <- q q(dtheta) every sample, normalised */
static void plain_float_step(float q[4], const float th[3])
{
    float a2 = th[0] * th[0] + th[1] * th[1] + th[2] * th[2];
    float dq[4], o[4], n;
    dq[0] = 1.0f - a2 / 8.0f + a2 * a2 / 384.0f;
    dq[1] = (0.5f - a2 / 48.0f) * th[0];
    dq[2] = (0.5f - a2 / 48.0f) * th[1];
    dq[3] = (0.5f - a2 / 48.0f) * th[2];
    o[0] = q[0] * dq[0] - q[1] * dq[1] - q[2] * dq[2] - q[3] * dq[3];
    o[1] = q[0] * dq[1] + q[1] * dq[0] + q[2] * dq[3] - q[3] * dq[2];
    o[2] = q[0] * dq[2] - q[1] * dq[3] + q[2] * dq[0] + q[3] * dq[1];
    o[3] = q[0] * dq[3] + q[1] * dq[2] - q[2] * dq[1] + q[3] * dq[0];
    n = 1.0f / sqrtf(o[0] * o[0] + o[1] * o[1] + o[2] * o[2] + o[3] * o[3]);
    q[0] = o[0] * n;
    q[1] = o[1] * n;
    q[2] = o[2] * n;
    q[3] = o[3] * n;
}

static unsigned lcg_next(unsigned *s)
{
    *s = *s * 1103515245u + 12345u;
    return (*s >> 16) & 0x7fffu;
}

static void run(const motion_t *m, const run_opts_t *o, run_result_t *r)
{
    sc_strapdown_t sd;
    sc_strapdown_config_t cfg;
    sensor_t sens;
    sample_t smp;
    sc_real_t q0r[4], C[9];
    float qf[4];
    double qa[4], qb[4], alpha_d[3] = {0, 0, 0}, beta_d[3] = {0, 0, 0};
    int64_t t_us = 0, t_end_us = (int64_t)(o->duration_s * 1e6);
    unsigned seed = 12345u;
    int in_interval = 0, target = o->samples_per_interval > 0 ? o->samples_per_interval : 10;
    int i;

    memset(r, 0, sizeof *r);
    make_config(&cfg, o->lsb_lo_zero);
    sensor_init(&sens, 1);
    truth(m, 0.0, qa);
    to_real4(qa, q0r);
    assert_int_equal(sc_strapdown_init(&sd, &cfg, q0r, 0), SC_OK);
    for (i = 0; i < 4; i++) {
        qf[i] = (float)qa[i];
        qb[i] = qa[i];
    }

    while (t_us < t_end_us) {
        int32_t dt = 10000;
        if (o->jitter) {
            dt += (int32_t)(lcg_next(&seed) % 41u) - 20;
        }
        t_us += dt;
        make_sample(m, &sens, t_us, dt, &smp);
        assert_int_equal(sc_strapdown_step(&sd, smp.gc, smp.gcorr, smp.ac, smp.acorr, dt,
                                           o->check_cmid ? C : NULL), SC_OK);
        r->n_samples++;
        in_interval++;
        if (o->check_cmid) {
            double q[4], Ct[9], e;
            truth(m, ((double)t_us - 0.5 * dt) * 1e-6, q);
            dq_to_dcm(q, Ct);
            e = dcm_angle(C, Ct);
            if (r->n_samples == 1) {
                /* no previous sample yet: the rate's slope is unknown */
                r->err_cmid_first = e;
            } else if (e > r->max_err_cmid) {
                r->max_err_cmid = e;
            }
        }
        if (o->plain_float) {
            float th[3];
            for (i = 0; i < 3; i++) {
                th[i] = (float)smp.gc[i] * (float)DTHETA_LSB + (float)smp.gcorr[i];
            }
            plain_float_step(qf, th);
        }
        if (o->alpha_only) {
            double th[3], c[3];
            for (i = 0; i < 3; i++) {
                th[i] = smp.gc[i] * DTHETA_LSB + (double)smp.gcorr[i];
            }
            /* coning 1/2 alpha x dtheta without Savage's 1/6 dtheta_prev */
            c[0] = alpha_d[1] * th[2] - alpha_d[2] * th[1];
            c[1] = alpha_d[2] * th[0] - alpha_d[0] * th[2];
            c[2] = alpha_d[0] * th[1] - alpha_d[1] * th[0];
            for (i = 0; i < 3; i++) {
                beta_d[i] += 0.5 * c[i];
                alpha_d[i] += th[i];
            }
        }
        if (in_interval >= target) {
            double qt[4], qe[4], qi[4], Et[4], qr[4], e;
            sc_real_t qo[4];
            sc_strapdown_interval_t iv;
            assert_int_equal(sc_strapdown_end_interval(&sd, &iv), SC_OK);
            assert_int_equal(iv.n_samples, in_interval);
            r->n_intervals++;
            in_interval = 0;
            if (o->samples_per_interval <= 0) {
                target = (int)(lcg_next(&seed) % 38u);
                while (target == 0) { /* empty intervals are harmless */
                    assert_int_equal(sc_strapdown_end_interval(&sd, &iv), SC_OK);
                    assert_int_equal(iv.n_samples, 0);
                    target = (int)(lcg_next(&seed) % 38u);
                }
            }
            truth(m, (double)t_us * 1e-6, qt);
            assert_int_equal(sc_strapdown_attitude(&sd, qo), SC_OK);
            from_real4(qo, qe);
            e = dq_angle(qe, qt);
            if (e > r->max_err) {
                r->max_err = e;
            }
            r->final_err = e;
            q_in_double(&sd, qi);
            earth_quat_true((double)t_us * 1e-6, Et);
            dq_mul(Et, qi, qr);
            e = dq_angle(qr, qt);
            if (e > r->max_err_ff) {
                r->max_err_ff = e;
            }
            e = dq_angle(qi, qt);
            if (e > r->max_err_no_earth) {
                r->max_err_no_earth = e;
            }
            if (o->plain_float) {
                double qfd[4] = {qf[0], qf[1], qf[2], qf[3]};
                dq_mul(Et, qfd, qr);
                e = dq_angle(qr, qt);
                if (e > r->max_err_plain) {
                    r->max_err_plain = e;
                }
            }
            if (o->alpha_only) {
                double dq[4], t4[4];
                dq_rotvec(alpha_d, dq);
                dq_mul(qa, dq, t4);
                memcpy(qa, t4, sizeof qa);
                dq_mul(Et, qa, qr);
                e = dq_angle(qr, qt);
                if (e > r->max_err_alpha_only) {
                    r->max_err_alpha_only = e;
                }
                for (i = 0; i < 3; i++) {
                    alpha_d[i] += beta_d[i];
                }
                dq_rotvec(alpha_d, dq);
                dq_mul(qb, dq, t4);
                memcpy(qb, t4, sizeof qb);
                dq_mul(Et, qb, qr);
                e = dq_angle(qr, qt);
                if (e > r->max_err_no_sixth) {
                    r->max_err_no_sixth = e;
                }
                for (i = 0; i < 3; i++) {
                    alpha_d[i] = beta_d[i] = 0;
                }
            }
        }
    }
}

static void spin_motion(motion_t *m)
{
    const double r0[3] = {0.4, -0.3, 1.1};
    memset(m, 0, sizeof *m);
    m->kind = MOTION_SPIN;
    dq_rotvec(r0, m->q0);
    m->n[0] = cos(30 * DEG); /* horizontal: East-North plane */
    m->n[1] = sin(30 * DEG);
    m->n[2] = 0;
    m->rate = 10 * DEG;
}

static void cone_motion(motion_t *m)
{
    const double r0[3] = {-0.2, 0.9, 0.35};
    memset(m, 0, sizeof *m);
    m->kind = MOTION_CONE;
    dq_rotvec(r0, m->q0);
    m->wc = 2 * M_PI * 0.5; /* 0.5 Hz */
    m->beta = 1.0 * DEG;    /* cone half-angle */
}

/* ------------------------------------------------------------------ */
/* tests                                                               */

/* (a) */
static void test_constant_rotation_3h_error_below_1_arcsec(void **state)
{
    motion_t m;
    run_opts_t o = {LONG_RUN_S, 10, 0, 0, 1, 0, 0};
    run_result_t r;
    (void)state;
    spin_motion(&m);
    run(&m, &o, &r);
    printf("  [%s] 10 deg/s about a horizontal axis, %.1f h, %ld samples, %ld intervals:\n"
           "    max error %.4f arcsec (attitude output), %.4f arcsec (float-float state),\n"
           "    %.4f arcsec (per-sample C_mid; first sample %.4f), final %.4f arcsec\n",
           SC_REAL_NAME, o.duration_s / 3600, r.n_samples, r.n_intervals, r.max_err / ARCSEC,
           r.max_err_ff / ARCSEC, r.max_err_cmid / ARCSEC, r.err_cmid_first / ARCSEC,
           r.final_err / ARCSEC);
    assert_true(r.max_err < ARCSEC);
    assert_true(r.max_err_ff < ARCSEC);
    assert_true(r.max_err_cmid < ARCSEC);
}

/* (b) */
static void test_coning_motion_3h_error_below_1_arcsec(void **state)
{
    motion_t m;
    run_opts_t o = {LONG_RUN_S, 10, 0, 0, 1, 0, 1};
    run_result_t r;
    (void)state;
    cone_motion(&m);
    run(&m, &o, &r);
    printf("  [%s] coning 1 deg half-angle at 0.5 Hz, Earth-fixed cone, %.1f h:\n"
           "    max error %.4f arcsec (attitude output), %.4f arcsec (float-float state),\n"
           "    %.4f arcsec (per-sample C_mid; first sample %.4f), final %.4f arcsec\n"
           "    same counts, double integrator: without the coning term %.1f arcsec,\n"
           "    with 1/2 alpha x dtheta but without Savage's 1/6 dtheta_prev term %.1f arcsec\n",
           SC_REAL_NAME, o.duration_s / 3600, r.max_err / ARCSEC, r.max_err_ff / ARCSEC,
           r.max_err_cmid / ARCSEC, r.err_cmid_first / ARCSEC, r.final_err / ARCSEC,
           r.max_err_alpha_only / ARCSEC, r.max_err_no_sixth / ARCSEC);
    assert_true(r.max_err < ARCSEC);
    assert_true(r.max_err_ff < ARCSEC);
    assert_true(r.max_err_cmid < ARCSEC);
    /* the motion really exercises the coning compensation */
    assert_true(r.max_err_alpha_only > 10 * ARCSEC);
    assert_true(r.max_err_no_sixth > 10 * ARCSEC);
}

/* The caller chooses the interval length freely, including empty ones. */
static void test_interval_length_is_free_and_empty_intervals_are_harmless(void **state)
{
    motion_t m;
    run_opts_t o = {1800.0, 0, 1, 0, 0, 0, 0};
    run_result_t r;
    (void)state;
    spin_motion(&m);
    run(&m, &o, &r);
    printf("  [%s] variable intervals (0..37 samples), jittered dt, %.1f h, %ld intervals: "
           "max error %.4f arcsec\n",
           SC_REAL_NAME, o.duration_s / 3600, r.n_intervals, r.max_err / ARCSEC);
    assert_true(r.max_err < ARCSEC);
    cone_motion(&m);
    run(&m, &o, &r);
    printf("  [%s] same with the coning motion: max error %.4f arcsec\n", SC_REAL_NAME,
           r.max_err / ARCSEC);
    assert_true(r.max_err < ARCSEC);
    /* long filter intervals (1 s, a half coning period): the integrator
     * folds every SC_STRAPDOWN_FOLD_SAMPLES samples anyway; a single
     * second-order rotation vector over 1 s would be 69 arcsec off here */
    o.duration_s = LONG_RUN_S;
    o.samples_per_interval = 100;
    o.jitter = 0;
    run(&m, &o, &r);
    printf("  [%s] coning motion with 100-sample intervals, %.1f h: max error %.4f arcsec\n",
           SC_REAL_NAME, o.duration_s / 3600, r.max_err / ARCSEC);
    assert_true(r.max_err < ARCSEC);
}

/* Fast rotation: 0.07 rad per sample, so the integrator folds every 4
 * samples on the SC_STRAPDOWN_FOLD_ANGLE_RAD limit instead of every 10
 * (10-sample folds of 0.7 rad would leave 5.6 arcsec after 10 min). */
static void test_fast_rotation_folds_by_angle_and_stays_below_1_arcsec(void **state)
{
    motion_t m;
    run_opts_t o = {600.0, 10, 0, 0, 1, 0, 0};
    run_result_t r;
    (void)state;
    spin_motion(&m);
    m.rate = 400 * DEG;
    run(&m, &o, &r);
    printf("  [%s] 400 deg/s, 10 min (667 turns): max error %.4f arcsec (attitude output), "
           "%.4f arcsec (per-sample C_mid)\n", SC_REAL_NAME, r.max_err / ARCSEC,
           r.max_err_cmid / ARCSEC);
    assert_true(r.max_err < ARCSEC);
    assert_true(r.max_err_cmid < ARCSEC);
}

/* (c) */
static void test_velocity_increment_at_rest_gives_gravity_in_reference_axes(void **state)
{
    motion_t m;
    sc_strapdown_t sd;
    sc_strapdown_config_t cfg;
    sensor_t sens;
    sample_t smp;
    sc_real_t q0r[4];
    int64_t t_us = 0;
    double max_err = 0, sum[3] = {0, 0, 0}, dur = 0;
    long n_iv = 0;
    int k, i;
    (void)state;
    spin_motion(&m);
    make_config(&cfg, 0);
    sensor_init(&sens, 1);
    to_real4(m.q0, q0r);
    assert_int_equal(sc_strapdown_init(&sd, &cfg, q0r, 0), SC_OK);
    for (k = 1; k <= 60000; k++) { /* 10 minutes, 10-sample intervals */
        t_us += 10000;
        make_sample(&m, &sens, t_us, 10000, &smp);
        assert_int_equal(sc_strapdown_step(&sd, smp.gc, smp.gcorr, smp.ac, smp.acorr, 10000, NULL),
                         SC_OK);
        if (k % 10 == 0) {
            sc_strapdown_interval_t iv;
            double f[3], e;
            assert_int_equal(sc_strapdown_end_interval(&sd, &iv), SC_OK);
            assert_int_equal(iv.duration_us, 100000);
            for (i = 0; i < 3; i++) {
                f[i] = (double)iv.dv_ref[i] / (iv.duration_us * 1e-6);
                sum[i] += (double)iv.dv_ref[i];
            }
            dur += iv.duration_us * 1e-6;
            f[2] -= G_LOCAL;
            e = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
            if (e > max_err) {
                max_err = e;
            }
            n_iv++;
        }
    }
    for (i = 0; i < 3; i++) {
        sum[i] /= dur;
    }
    sum[2] -= G_LOCAL;
    printf("  [%s] rotating at 10 deg/s at rest, %ld intervals of 0.1 s: max |f_avg - (0,0,g)| "
           "%.3f ug per interval; over 10 min (%.4f, %.4f, %.4f) ug\n",
           SC_REAL_NAME, n_iv, max_err / UG, sum[0] / UG, sum[1] / UG, sum[2] / UG);
    /* per interval: dv quantisation (1e-6 m/s over 0.1 s is 1 ug) dominates */
    assert_true(max_err < 4 * UG);
    /* over the run quantisation averages out; what is left is the projection:
     * without the second-order terms it would be 0.12 ug (1/24 |dtheta|^2 g) */
    assert_true(fabs(sum[0]) < 0.05 * UG && fabs(sum[1]) < 0.05 * UG && fabs(sum[2]) < 0.05 * UG);
}

/* (d) */
static void test_attitude_correction_is_an_exact_rotation_and_round_trips(void **state)
{
    motion_t m;
    sc_strapdown_t sd;
    sc_strapdown_config_t cfg;
    sensor_t sens;
    sample_t smp;
    sc_real_t q0r[4], qa[4], qb[4], qc[4];
    double qi0[4], qi1[4], qad[4], qbd[4], qx[4], qexp[4], d, n2;
    const double x[3] = {2e-3, -1e-3, 3e-3}, xl[3] = {1.2, -0.8, 0.4};
    double mx[3];
    sc_real_t xr[3], mxr[3];
    int64_t t_us = 0;
    int k, i;
    (void)state;
    /* at rest for an hour (1-s samples) so that the Earth has turned 0.26 rad */
    spin_motion(&m);
    m.rate = 0;
    make_config(&cfg, 0);
    sensor_init(&sens, 1);
    to_real4(m.q0, q0r);
    assert_int_equal(sc_strapdown_init(&sd, &cfg, q0r, 0), SC_OK);
    for (k = 1; k <= 3600; k++) {
        t_us += 1000000;
        make_sample(&m, &sens, t_us, 1000000, &smp);
        assert_int_equal(sc_strapdown_step(&sd, smp.gc, smp.gcorr, smp.ac, smp.acorr, 1000000, NULL),
                         SC_OK);
        if (k % 100 == 0) {
            assert_int_equal(sc_strapdown_end_interval(&sd, NULL), SC_OK);
        }
    }
    assert_int_equal(sc_strapdown_attitude(&sd, qa), SC_OK);
    q_in_double(&sd, qi0);
    for (i = 0; i < 3; i++) {
        xr[i] = (sc_real_t)x[i];
        mxr[i] = (sc_real_t)-x[i];
        mx[i] = -x[i];
    }
    /* C' <- R(-x) C' in reference axes */
    assert_int_equal(sc_strapdown_correct_attitude(&sd, xr), SC_OK);
    assert_int_equal(sc_strapdown_attitude(&sd, qb), SC_OK);
    from_real4(qa, qad);
    from_real4(qb, qbd);
    dq_rotvec(mx, qx);
    dq_mul(qx, qad, qexp);
    d = dq_angle(qbd, qexp);
    q_in_double(&sd, qi1);
    n2 = qi1[0] * qi1[0] + qi1[1] * qi1[1] + qi1[2] * qi1[2] + qi1[3] * qi1[3];
    printf("  [%s] correction by |x| = 3.7 mrad after 1 h: deviation from R(-x) C' %.2e rad, "
           "| |q_in| - 1 | = %.1e\n", SC_REAL_NAME, d, fabs(sqrt(n2) - 1));
    assert_true(d < 2e-7);
    assert_true(fabs(sqrt(n2) - 1) < 1e-12);
    /* and back: the float-float inertial attitude returns to 1e-12 */
    assert_int_equal(sc_strapdown_correct_attitude(&sd, mxr), SC_OK);
    q_in_double(&sd, qi1);
    d = dq_angle(qi0, qi1);
    printf("  [%s] x then -x: float-float attitude returns within %.2e rad\n", SC_REAL_NAME, d);
    assert_true(d < 1e-12);
    /* a large correction is a rotation, not (I - [x x]) */
    for (i = 0; i < 3; i++) {
        xr[i] = (sc_real_t)xl[i];
        mx[i] = -xl[i];
    }
    assert_int_equal(sc_strapdown_attitude(&sd, qa), SC_OK);
    assert_int_equal(sc_strapdown_correct_attitude(&sd, xr), SC_OK);
    assert_int_equal(sc_strapdown_attitude(&sd, qc), SC_OK);
    from_real4(qa, qad);
    from_real4(qc, qbd);
    dq_rotvec(mx, qx);
    dq_mul(qx, qad, qexp);
    d = dq_angle(qbd, qexp);
    printf("  [%s] correction by |x| = 1.5 rad: deviation from R(-x) C' %.2e rad\n",
           SC_REAL_NAME, d);
    assert_true(d < 5e-7);
}

/* A correction within an interval also applies to the rest of it. */
static void test_attitude_correction_within_an_interval(void **state)
{
    motion_t m;
    sc_strapdown_t sd;
    sc_strapdown_config_t cfg;
    sensor_t sens;
    sample_t smp;
    sc_real_t q0r[4], qa[4], xr[3] = {(sc_real_t)1e-3, (sc_real_t)2e-3, (sc_real_t)-1e-3};
    double qad[4], qbd[4], qt1[4], qx[4], mx[3] = {-1e-3, -2e-3, 1e-3};
    double d;
    int64_t t_us = 0;
    int k;
    (void)state;
    spin_motion(&m);
    make_config(&cfg, 0);
    sensor_init(&sens, 1);
    to_real4(m.q0, q0r);
    assert_int_equal(sc_strapdown_init(&sd, &cfg, q0r, 0), SC_OK);
    for (k = 1; k <= 25; k++) {
        t_us += 10000;
        make_sample(&m, &sens, t_us, 10000, &smp);
        assert_int_equal(sc_strapdown_step(&sd, smp.gc, smp.gcorr, smp.ac, smp.acorr, 10000, NULL), SC_OK);
        if (k == 10 || k == 20) {
            assert_int_equal(sc_strapdown_end_interval(&sd, NULL), SC_OK);
        }
        if (k == 15) {
            assert_int_equal(sc_strapdown_correct_attitude(&sd, xr), SC_OK);
        }
    }
    /* expected: the correction is a reference-axes rotation that stays on
     * the left while the instrument keeps turning: R(-x) q_t(0.25 s)
     * (the Earth turns x by 7e-6 rad in the 0.1 s after it: 3e-8 rad). */
    truth(&m, (double)t_us * 1e-6, qt1);
    dq_rotvec(mx, qx);
    dq_mul(qx, qt1, qad);
    assert_int_equal(sc_strapdown_attitude(&sd, qa), SC_OK);
    from_real4(qa, qbd);
    d = dq_angle(qbd, qad);
    printf("  [%s] correction mid-interval: deviation %.2e rad\n", SC_REAL_NAME, d);
    assert_true(d < 5e-7);
}

/* (e) a plain float32 quaternion integrator fails the bound of (a) */
static void test_plain_float32_quaternion_integration_exceeds_1_arcsec(void **state)
{
    motion_t m;
    run_opts_t o = {LONG_RUN_S, 10, 0, 0, 0, 1, 0};
    run_result_t r;
    (void)state;
    spin_motion(&m);
    run(&m, &o, &r);
    printf("  plain float32 q <- q q(dtheta), same counts, %.1f h: max error %.1f arcsec "
           "(library: %.4f arcsec)\n", o.duration_s / 3600, r.max_err_plain / ARCSEC,
           r.max_err / ARCSEC);
    assert_true(r.max_err_plain > 3 * ARCSEC);
    assert_true(r.max_err < ARCSEC);
}

/* (e) ignoring the Earth rotation (taking the inertial attitude as the
 * reference attitude) fails the bound within seconds */
static void test_integration_without_earth_rotation_exceeds_1_arcsec(void **state)
{
    motion_t m;
    run_opts_t o = {60.0, 10, 0, 0, 0, 0, 0};
    run_result_t r;
    (void)state;
    spin_motion(&m);
    run(&m, &o, &r);
    printf("  [%s] without the Earth rotation, 60 s: max error %.1f arcsec (with: %.4f)\n",
           SC_REAL_NAME, r.max_err_no_earth / ARCSEC, r.max_err / ARCSEC);
    assert_true(r.max_err_no_earth > 10 * ARCSEC);
    assert_true(r.max_err < ARCSEC);
}

/* (e) the LSB's float rounding alone (no low part) fails over 3 h */
static void test_float_lsb_without_low_part_exceeds_1_arcsec(void **state)
{
    motion_t m;
    run_opts_t o = {LONG_RUN_S, 10, 0, 1, 0, 0, 0};
    run_result_t r;
    (void)state;
    spin_motion(&m);
    run(&m, &o, &r);
    printf("  [%s] dtheta LSB = (float)1e-7 (1.2e-8 relative error), lo = 0, %.1f h: "
           "max error %.2f arcsec\n", SC_REAL_NAME, o.duration_s / 3600, r.max_err / ARCSEC);
    assert_true(r.max_err > ARCSEC);
}

/* (f) */
static void test_bad_inputs_return_status_and_leave_state_untouched(void **state)
{
    sc_strapdown_t sd, copy, blank;
    sc_strapdown_config_t cfg, bad;
    const sc_real_t q0[4] = {1, 0, 0, 0}, qz[4] = {0, 0, 0, 0};
    const int32_t gc[3] = {100, -50, 7}, ac[3] = {0, 0, 98066};
    sc_real_t zc[3] = {0, 0, 0}, nanc[3] = {0, 0, 0}, C[9], q[4];
    sc_strapdown_interval_t iv;
    int k;
    (void)state;
    make_config(&cfg, 0);
    nanc[1] = (sc_real_t)NAN;

    /* init */
    memset(&blank, 0xA5, sizeof blank);
    sd = blank;
    assert_int_equal(sc_strapdown_init(NULL, &cfg, q0, 0), SC_E_ARG);
    assert_int_equal(sc_strapdown_init(&sd, NULL, q0, 0), SC_E_ARG);
    assert_int_equal(sc_strapdown_init(&sd, &cfg, NULL, 0), SC_E_ARG);
    assert_int_equal(sc_strapdown_init(&sd, &cfg, qz, 0), SC_E_NAN);
    bad = cfg;
    bad.dtheta_lsb_hi = 0;
    assert_int_equal(sc_strapdown_init(&sd, &bad, q0, 0), SC_E_ARG);
    bad = cfg;
    bad.dv_lsb_hi = (sc_real_t)NAN;
    assert_int_equal(sc_strapdown_init(&sd, &bad, q0, 0), SC_E_ARG);
    bad = cfg;
    bad.latitude_rad = 2;
    assert_int_equal(sc_strapdown_init(&sd, &bad, q0, 0), SC_E_ARG);
    assert_memory_equal(&sd, &blank, sizeof sd);

    /* not initialised */
    assert_int_equal(sc_strapdown_step(&sd, gc, zc, ac, zc, 10000, C), SC_E_STATE);
    assert_int_equal(sc_strapdown_end_interval(&sd, &iv), SC_E_STATE);
    assert_int_equal(sc_strapdown_correct_attitude(&sd, zc), SC_E_STATE);
    assert_int_equal(sc_strapdown_attitude(&sd, q), SC_E_STATE);

    assert_int_equal(sc_strapdown_init(&sd, &cfg, q0, 1000), SC_OK);
    assert_int_equal(sc_strapdown_step(&sd, gc, zc, ac, zc, 10000, C), SC_OK);
    copy = sd;

    /* step */
    assert_int_equal(sc_strapdown_step(NULL, gc, zc, ac, zc, 10000, C), SC_E_ARG);
    assert_int_equal(sc_strapdown_step(&sd, NULL, zc, ac, zc, 10000, C), SC_E_ARG);
    assert_int_equal(sc_strapdown_step(&sd, gc, NULL, ac, zc, 10000, C), SC_E_ARG);
    assert_int_equal(sc_strapdown_step(&sd, gc, zc, NULL, zc, 10000, C), SC_E_ARG);
    assert_int_equal(sc_strapdown_step(&sd, gc, zc, ac, NULL, 10000, C), SC_E_ARG);
    assert_int_equal(sc_strapdown_step(&sd, gc, zc, ac, zc, 0, C), SC_E_ARG);
    assert_int_equal(sc_strapdown_step(&sd, gc, zc, ac, zc, -10000, C), SC_E_ARG);
    assert_int_equal(sc_strapdown_step(&sd, gc, zc, ac, zc, SC_STRAPDOWN_MAX_DT_US + 1, C), SC_E_ARG);
    assert_int_equal(sc_strapdown_step(&sd, gc, nanc, ac, zc, 10000, C), SC_E_NAN);
    assert_int_equal(sc_strapdown_step(&sd, gc, zc, ac, nanc, 10000, C), SC_E_NAN);
    nanc[1] = (sc_real_t)INFINITY;
    assert_int_equal(sc_strapdown_step(&sd, gc, nanc, ac, zc, 10000, C), SC_E_NAN);
    assert_memory_equal(&sd, &copy, sizeof sd);

    /* correction */
    assert_int_equal(sc_strapdown_correct_attitude(NULL, zc), SC_E_ARG);
    assert_int_equal(sc_strapdown_correct_attitude(&sd, NULL), SC_E_ARG);
    assert_int_equal(sc_strapdown_correct_attitude(&sd, nanc), SC_E_NAN);
    assert_memory_equal(&sd, &copy, sizeof sd);

    /* the others */
    assert_int_equal(sc_strapdown_end_interval(NULL, &iv), SC_E_ARG);
    assert_int_equal(sc_strapdown_attitude(NULL, q), SC_E_ARG);
    assert_int_equal(sc_strapdown_attitude(&sd, NULL), SC_E_ARG);
    assert_int_equal(sc_strapdown_earth_rotation(&sd, 0, NULL), SC_E_ARG);
    assert_memory_equal(&sd, &copy, sizeof sd);

    /* a full interval refuses more samples until it is ended */
    assert_int_equal(sc_strapdown_end_interval(&sd, NULL), SC_OK);
    for (k = 0; k < SC_STRAPDOWN_MAX_SAMPLES; k++) {
        assert_int_equal(sc_strapdown_step(&sd, gc, zc, ac, zc, 10000, NULL), SC_OK);
    }
    copy = sd;
    assert_int_equal(sc_strapdown_step(&sd, gc, zc, ac, zc, 10000, NULL), SC_E_STATE);
    assert_memory_equal(&sd, &copy, sizeof sd);
    assert_int_equal(sc_strapdown_end_interval(&sd, &iv), SC_OK);
    assert_int_equal(iv.n_samples, SC_STRAPDOWN_MAX_SAMPLES);
    assert_int_equal(sc_strapdown_step(&sd, gc, zc, ac, zc, 10000, NULL), SC_OK);

    /* an empty interval changes nothing */
    assert_int_equal(sc_strapdown_end_interval(&sd, NULL), SC_OK);
    copy = sd;
    assert_int_equal(sc_strapdown_end_interval(&sd, &iv), SC_OK);
    assert_int_equal(iv.n_samples, 0);
    assert_int_equal(iv.duration_us, 0);
    assert_memory_equal(&sd, &copy, sizeof sd);
}

/* The state is a plain struct: memcpy it away and back, and the run goes
 * on bit for bit as if nothing had happened. */
static void test_checkpoint_by_memcpy_resumes_bit_identically(void **state)
{
    motion_t m;
    sc_strapdown_t a, b;
    unsigned char saved[sizeof(sc_strapdown_t)];
    sc_strapdown_config_t cfg;
    sensor_t sens;
    sample_t smp;
    sc_real_t q0r[4], Ca[9], Cb[9];
    int64_t t_us = 0;
    int k;
    (void)state;
    cone_motion(&m);
    make_config(&cfg, 0);
    sensor_init(&sens, 1);
    to_real4(m.q0, q0r);
    assert_int_equal(sc_strapdown_init(&a, &cfg, q0r, 0), SC_OK);
    for (k = 1; k <= 2000; k++) {
        t_us += 10000;
        make_sample(&m, &sens, t_us, 10000, &smp);
        if (k == 1234) {
            memcpy(saved, &a, sizeof a);
            memset(&b, 0, sizeof b);
            memcpy(&b, saved, sizeof b);
        }
        assert_int_equal(sc_strapdown_step(&a, smp.gc, smp.gcorr, smp.ac, smp.acorr, 10000, Ca), SC_OK);
        if (k >= 1234) {
            assert_int_equal(sc_strapdown_step(&b, smp.gc, smp.gcorr, smp.ac, smp.acorr, 10000, Cb), SC_OK);
            assert_memory_equal(Ca, Cb, sizeof Ca);
        }
        if (k % 10 == 0) {
            assert_int_equal(sc_strapdown_end_interval(&a, NULL), SC_OK);
            if (k >= 1234) {
                assert_int_equal(sc_strapdown_end_interval(&b, NULL), SC_OK);
            }
        }
    }
    assert_memory_equal(&a, &b, sizeof a);
    printf("  [%s] sizeof(sc_strapdown_t) = %zu bytes\n", SC_REAL_NAME, sizeof(sc_strapdown_t));
    assert_true(sizeof(sc_strapdown_t) < 400);
}

/* The float-float primitives are error-free where they claim to be. */
static void test_float_float_primitives_are_exact(void **state)
{
    unsigned seed = 7u;
    int k;
    (void)state;
    for (k = 0; k < 10000; k++) {
        double xa = ((double)lcg_next(&seed) / 32768.0 - 0.5) * pow(2.0, (int)(lcg_next(&seed) % 40u) - 20);
        double xb = ((double)lcg_next(&seed) / 32768.0 - 0.5) * pow(2.0, (int)(lcg_next(&seed) % 40u) - 20);
        sc_real_t a = (sc_real_t)(xa + xa * 1e-3 * ((double)lcg_next(&seed) / 32768.0));
        sc_real_t b = (sc_real_t)xb;
        sc_ff_t s = sc_ff_two_sum(a, b), p = sc_ff_two_prod(a, b);
#if SC_REAL_DOUBLE
        /* check against long double: the error terms must be the exact
         * rounding errors, to the precision long double can show */
        long double ls = (long double)a + (long double)b, lp = (long double)a * (long double)b;
        assert_true(fabsl(((long double)s.hi + (long double)s.lo) - ls) <= fabsl(ls) * 3e-19L);
        assert_true(fabsl(((long double)p.hi + (long double)p.lo) - lp) <= fabsl(lp) * 3e-19L);
#else
        /* float: the exact sum and product fit in double */
        assert_true((double)s.hi + (double)s.lo == (double)a + (double)b);
        assert_true((double)p.hi + (double)p.lo == (double)a * (double)b);
#endif
    }
    {
        const int64_t n = ((int64_t)1 << 40) + 12345;
        sc_ff_t f = sc_ff_from_i64(n);
        assert_true((int64_t)f.hi + (int64_t)f.lo == n);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_constant_rotation_3h_error_below_1_arcsec),
        cmocka_unit_test(test_coning_motion_3h_error_below_1_arcsec),
        cmocka_unit_test(test_interval_length_is_free_and_empty_intervals_are_harmless),
        cmocka_unit_test(test_fast_rotation_folds_by_angle_and_stays_below_1_arcsec),
        cmocka_unit_test(test_velocity_increment_at_rest_gives_gravity_in_reference_axes),
        cmocka_unit_test(test_attitude_correction_is_an_exact_rotation_and_round_trips),
        cmocka_unit_test(test_attitude_correction_within_an_interval),
        cmocka_unit_test(test_plain_float32_quaternion_integration_exceeds_1_arcsec),
        cmocka_unit_test(test_integration_without_earth_rotation_exceeds_1_arcsec),
        cmocka_unit_test(test_float_lsb_without_low_part_exceeds_1_arcsec),
        cmocka_unit_test(test_bad_inputs_return_status_and_leave_state_untouched),
        cmocka_unit_test(test_checkpoint_by_memcpy_resumes_bit_identically),
        cmocka_unit_test(test_float_float_primitives_are_exact),
    };
    return cmocka_run_group_tests_name("strapdown", tests, NULL, NULL);
}

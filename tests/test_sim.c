/* test_sim.c - the truth simulator (tools/sim): determinism, kinematics,
 * increments against the true motion, quantisation carry, the sensor model,
 * temperature profiles, the plan, gaps, multi-unit and fault hooks. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "sc_params.h"
#include "sc_sim.h"

#define DEG SC_SIM_DEG
#define OMEGA 7.292115e-5
#define LAT (55.75 * DEG)
#define GRAV 9.8155

/* the simulator state is large: keep it off the stack */
static sc_sim_t g_sim, g_sim2;

/* ------------------------------------------------------------ helpers */

static void mat_tvec(const double A[9], const double x[3], double y[3])
{
    int i;
    for (i = 0; i < 3; i++) {
        y[i] = A[i] * x[0] + A[3 + i] * x[1] + A[6 + i] * x[2];
    }
}

static void mat_vec(const double A[9], const double x[3], double y[3])
{
    int i;
    for (i = 0; i < 3; i++) {
        y[i] = A[3 * i] * x[0] + A[3 * i + 1] * x[1] + A[3 * i + 2] * x[2];
    }
}

static void mat_mul(const double A[9], const double B[9], double C[9])
{
    int i, j;
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            C[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
        }
    }
}

static void mat_tmul(const double A[9], const double B[9], double C[9])
{
    double At[9];
    int i, j;
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            At[3 * i + j] = A[3 * j + i];
        }
    }
    mat_mul(At, B, C);
}

static void cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

static double norm3(const double a[3])
{
    return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

/* angle of A^T B */
static double dcm_err(const double A[9], const double B[9])
{
    double D[9], phi[3];
    mat_tmul(A, B, D);
    sc_sim_dcm_to_rotvec(D, phi);
    return norm3(phi);
}

static void earth_rate(double u[3])
{
    u[0] = 0.0;
    u[1] = OMEGA * cos(LAT);
    u[2] = OMEGA * sin(LAT);
}

static void table_axis(double a0[3])
{
    a0[0] = cos(0.3 * DEG) * sin(30.0 * DEG);
    a0[1] = cos(0.3 * DEG) * cos(30.0 * DEG);
    a0[2] = sin(0.3 * DEG);
}

/* noise-free, quantisation-free, perfect sensor */
static void ideal_config(sc_sim_config_t *cfg)
{
    sc_sim_config_default(cfg);
    sc_sim_config_ideal(cfg);
    cfg->truth_mode = SC_SIM_TRUTH_ZERO;
}

/* a short three-cycle plan with tumble (or gap) re-mounts */
static void short_plan(sc_sim_config_t *cfg, int gap)
{
    sc_sim_plan_opts_t o;
    sc_sim_plan_opts_default(&o);
    o.t_initial = 10.0;
    o.t_pause = 3.0;
    o.t_rotate = 38.0;
    o.t_remount = 20.0;
    o.remount_gap = gap;
    assert_int_equal(sc_sim_plan_three_cycles(cfg, &o), SC_OK);
}

/* ------------------------------------------------------------ tests */

static void test_names_and_sigmas_match_params(void **state)
{
    double x[SC_N_STATES], x2[SC_N_STATES], p[SC_SIM_NP];
    int i, nfound = 0;
    (void)state;
    /* every library sensor parameter has a sim parameter of that name and sigma */
    for (i = 0; i < SC_N_STATES; i++) {
        const sc_state_info_t *info = sc_state_info(i);
        const int j = sc_sim_param_index(info->name);
        assert_non_null(info);
        if (j >= SC_SIM_P_ACC_BIAS) {
            assert_string_equal(sc_sim_param_name(j), info->name);
            assert_true(fabs(sc_sim_param_sigma(j, SC_GRADE_NAV) -
                             (double)sc_state_sigma0(i, SC_GRADE_NAV) * (double)info->unit->si_per_unit) <=
                        1e-6 * sc_sim_param_sigma(j, SC_GRADE_NAV));
            nfound++;
        }
        x[i] = 1.0 + i;
    }
    assert_int_equal(nfound, SC_N_PARAMS);
    /* the 36 paper parameters always exist in the library */
    for (i = SC_SIM_P_ACC_BIAS; i < SC_SIM_P_LEVER; i++) {
        assert_true(sc_state_index(sc_sim_param_name(i)) >= 0);
    }
    for (i = SC_SIM_P_LEVER; i < SC_SIM_NP; i++) {
        assert_true(sc_sim_param_sigma(i, SC_GRADE_NAV) > 0.0);
    }
    /* state-order round trip by name (frame states come back 0) */
    sc_sim_params_from_states(x, p);
    sc_sim_params_to_states(p, x2);
    for (i = 0; i < SC_N_STATES; i++) {
        if (sc_sim_param_index(sc_state_info(i)->name) >= SC_SIM_P_ACC_BIAS) {
            assert_true(x2[i] == x[i]);
        } else {
            assert_true(x2[i] == 0.0);
        }
    }
    assert_true(p[SC_SIM_P_GYRO_BIAS + 2] == x[sc_state_index("gyro.bias.z")]);
    assert_true(fabs(sc_sim_param_sigma(SC_SIM_P_GYRO_BIAS, SC_GRADE_NAV) - SC_SIM_DEGH) < 1e-6 * SC_SIM_DEGH);
    assert_true(fabs(sc_sim_param_sigma(SC_SIM_P_ACC_BIAS, SC_GRADE_MEMS) - 10e-3 * SC_SIM_G0) < 1e-8);
    assert_null(sc_sim_param_name(SC_SIM_NP));
    assert_int_equal(sc_sim_param_index("gyro.gsens.zz"), SC_SIM_NP - 1);
}

static void short_noisy_config(sc_sim_config_t *cfg, uint64_t seed)
{
    sc_sim_config_default(cfg);
    cfg->seed = seed;
    sc_sim_plan_clear(cfg);
    sc_sim_plan_static(cfg, 2.0);
    sc_sim_plan_rotate(cfg, 0, 10.0 * DEG, 6.0);
    sc_sim_plan_remount(cfg, SC_SIM_MOUNT_Y, 4.0, 0);
    cfg->gyro_bi_sigma = 0.01 * SC_SIM_DEGH;
    cfg->acc_bi_sigma = 10e-6 * SC_SIM_G0;
}

static void test_determinism(void **state)
{
    sc_sim_config_t cfg;
    sc_sim_event_t a, b;
    int ra, rb, n = 0, ndiff = 0;
    (void)state;
    short_noisy_config(&cfg, 42);
    cfg.n_units = 2;
    assert_int_equal(sc_sim_init(&g_sim, &cfg), SC_OK);
    assert_int_equal(sc_sim_init(&g_sim2, &cfg), SC_OK);
    for (;;) {
        ra = sc_sim_next(&g_sim, &a);
        rb = sc_sim_next(&g_sim2, &b);
        assert_int_equal(ra, rb);
        if (ra != 1) {
            break;
        }
        assert_memory_equal(&a, &b, sizeof a);
        n++;
    }
    assert_int_equal(ra, 0);
    /* 12 s: 1200 IMU + 121 temperature readings per unit */
    assert_int_equal(n, 2 * (1200 + 121));
    assert_memory_equal(sc_sim_truth_params(&g_sim, 0), sc_sim_truth_params(&g_sim2, 0),
                        SC_SIM_NP * sizeof(double));

    /* another seed: other truth and other samples */
    short_noisy_config(&cfg, 43);
    cfg.n_units = 2;
    assert_int_equal(sc_sim_init(&g_sim2, &cfg), SC_OK);
    {
        const double *p1 = sc_sim_truth_params(&g_sim, 0), *p2 = sc_sim_truth_params(&g_sim2, 0);
        int i;
        for (i = SC_SIM_P_ACC_BIAS; i < SC_SIM_P_LEVER; i++) {
            assert_true(p1[i] != p2[i]);
        }
    }
    short_noisy_config(&cfg, 42);
    cfg.n_units = 2;
    assert_int_equal(sc_sim_init(&g_sim, &cfg), SC_OK);
    while (sc_sim_next(&g_sim, &a) == 1 && sc_sim_next(&g_sim2, &b) == 1) {
        if (a.type == SC_SIM_EV_IMU && memcmp(a.imu.dtheta, b.imu.dtheta, sizeof a.imu.dtheta)) {
            ndiff++;
        }
    }
    assert_true(ndiff > 1000);

    /* the truth does not depend on the plan or the noise options */
    short_noisy_config(&cfg, 42);
    cfg.n_units = 2;
    sc_sim_plan_three_cycles(&cfg, NULL);
    cfg.noise_free = 1;
    assert_int_equal(sc_sim_init(&g_sim2, &cfg), SC_OK);
    assert_memory_equal(sc_sim_truth_params(&g_sim, 1), sc_sim_truth_params(&g_sim2, 1),
                        SC_SIM_NP * sizeof(double));
    /* units differ */
    assert_true(sc_sim_truth_params(&g_sim, 0)[SC_SIM_P_GYRO_BIAS] !=
                sc_sim_truth_params(&g_sim, 1)[SC_SIM_P_GYRO_BIAS]);
}

/* The xoshiro256** / splitmix64 stream is the reference one: a fixed seed
 * gives fixed numbers on every platform (integer arithmetic). */
static void test_rng_reference_and_moments(void **state)
{
    sc_sim_rng_t r;
    double s1 = 0.0, s2 = 0.0;
    uint64_t first;
    int i;
    const int n = 200000;
    (void)state;
    /* reference values of xoshiro256** seeded by splitmix64 (computed with
     * an independent implementation) */
    sc_sim_rng_seed(&r, 0);
    first = sc_sim_rng_u64(&r);
    assert_true(first == UINT64_C(0x99ec5f36cb75f2b4));
    assert_true(sc_sim_rng_u64(&r) == UINT64_C(0xbf6e1f784956452a));
    assert_true(sc_sim_rng_u64(&r) == UINT64_C(0x1a5f849d4933e6e0));
    sc_sim_rng_seed(&r, 12345);
    assert_true(sc_sim_rng_u64(&r) == UINT64_C(0xbe6a36374160d49b));
    assert_true(sc_sim_rng_u64(&r) == UINT64_C(0x214aaa0637a688c6));
    sc_sim_rng_seed(&r, 0);
    assert_true(sc_sim_rng_u64(&r) == first);
    for (i = 0; i < n; i++) {
        const double g = sc_sim_rng_gauss(&r);
        s1 += g;
        s2 += g * g;
    }
    assert_true(fabs(s1 / n) < 5.0 / sqrt((double)n));
    assert_true(fabs(s2 / n - 1.0) < 0.02);
}

/* Static, perfect sensor, no noise: the mean output is C^T g and C^T u,
 * and the gyro sees the Earth rate pointing North-Up. */
static void test_static_increments_are_gravity_and_earth_rate(void **state)
{
    sc_sim_config_t cfg;
    sc_sim_event_t ev;
    sc_sim_truth_t tr;
    double sth[3] = {0}, sdv[3] = {0}, cth[3] = {0}, cdv[3] = {0}, T = 0.0;
    double fexp[3], wexp[3], u[3], g[3] = {0.0, 0.0, GRAV}, wn[3];
    int i;
    (void)state;
    ideal_config(&cfg);
    sc_sim_plan_clear(&cfg);
    sc_sim_plan_static(&cfg, 30.0);
    assert_int_equal(sc_sim_init(&g_sim, &cfg), SC_OK);
    while (sc_sim_next(&g_sim, &ev) == 1) {
        if (ev.type != SC_SIM_EV_IMU) {
            continue;
        }
        for (i = 0; i < 3; i++) {
            sth[i] += ev.imu.dtheta_si[i];
            sdv[i] += ev.imu.dv_si[i];
            cth[i] += ev.imu.dtheta[i] * cfg.dtheta_lsb;
            cdv[i] += ev.imu.dv[i] * cfg.dv_lsb;
        }
        T += ev.imu.dt;
    }
    assert_true(fabs(T - 30.0) < 1e-9);
    assert_int_equal(sc_sim_truth_at(&g_sim, 0, 15.0, &tr), SC_OK);
    earth_rate(u);
    mat_tvec(tr.C, g, fexp);
    mat_tvec(tr.C, u, wexp);
    for (i = 0; i < 3; i++) {
        assert_true(fabs(sdv[i] / T - fexp[i]) < 1e-12);
        assert_true(fabs(sth[i] / T - wexp[i]) < 1e-16);
        assert_true(fabs(cdv[i] - sdv[i]) <= cfg.dv_lsb);
        assert_true(fabs(cth[i] - sth[i]) <= cfg.dtheta_lsb);
    }
    /* the x mounting has z up: the accelerometer z reads about +g */
    assert_true(sdv[2] / T > 0.999 * GRAV && sdv[2] / T < GRAV);
    /* gyrocompass: the measured rate, in ENU, is (0, +Omega cos phi, +Omega sin phi) */
    for (i = 0; i < 3; i++) {
        sth[i] /= T;
    }
    mat_vec(tr.C, sth, wn);
    assert_true(fabs(wn[0]) < 1e-15);
    assert_true(fabs(wn[1] - OMEGA * cos(LAT)) < 1e-15);
    assert_true(fabs(wn[2] - OMEGA * sin(LAT)) < 1e-15);
    /* the installation error is about a degree or two */
    {
        double a0[3], ab[3];
        table_axis(a0);
        mat_tvec(tr.C, a0, ab);
        assert_true(ab[0] > cos(5.0 * DEG) && ab[0] < cos(0.01 * DEG));
    }
}

/* One full table turn: the angle increments sum to 2 pi about the table
 * axis (instrument axes) plus the integral of the Earth rate. */
static void test_full_turn_is_two_pi_plus_earth_rate(void **state)
{
    sc_sim_config_t cfg;
    sc_sim_event_t ev;
    sc_sim_truth_t tr, tr0, tr1;
    const double rate = 10.0 * DEG, ta = 2.0;
    const double t_a = 2.0, t_b = 2.0 + 36.0 + ta;
    double s[3] = {0}, sc[3] = {0}, ie[3] = {0}, u[3], a0[3], ab[3];
    int i, j;
    const int nq = 40000;
    (void)state;
    ideal_config(&cfg);
    cfg.wobble = 0.0;
    cfg.accel_time = ta;
    sc_sim_plan_clear(&cfg);
    sc_sim_plan_static(&cfg, t_a);
    sc_sim_plan_rotate(&cfg, 0, rate, t_b - t_a);
    sc_sim_plan_static(&cfg, 2.0);
    assert_int_equal(sc_sim_init(&g_sim, &cfg), SC_OK);
    while (sc_sim_next(&g_sim, &ev) == 1) {
        if (ev.type == SC_SIM_EV_IMU && ev.imu.t > t_a + 1e-9 && ev.imu.t < t_b + 1e-9) {
            for (i = 0; i < 3; i++) {
                s[i] += ev.imu.dtheta_si[i];
                sc[i] += ev.imu.dtheta[i] * cfg.dtheta_lsb;
            }
        }
    }
    /* Earth-rate integral by Simpson on the true attitude */
    earth_rate(u);
    for (j = 0; j <= nq; j++) {
        const double t = t_a + (t_b - t_a) * j / nq;
        const double wgt = (j == 0 || j == nq) ? 1.0 : ((j % 2) ? 4.0 : 2.0);
        double ub[3];
        sc_sim_truth_at(&g_sim, 0, t, &tr);
        mat_tvec(tr.C, u, ub);
        for (i = 0; i < 3; i++) {
            ie[i] += wgt * ub[i] * (t_b - t_a) / (3.0 * nq);
        }
    }
    table_axis(a0);
    sc_sim_truth_at(&g_sim, 0, 1.0, &tr0);
    mat_tvec(tr0.C, a0, ab);
    for (i = 0; i < 3; i++) {
        const double expect = 2.0 * SC_SIM_PI * ab[i] + ie[i];
        assert_true(fabs(s[i] - expect) < 1e-10);
        assert_true(fabs(sc[i] - expect) < 2e-9);
    }
    /* the Earth-rate part is visible: leaving it out (or flipping its sign)
     * is 1e-3 rad off, far outside the tolerance */
    assert_true(norm3(ie) > 1e-3);
    /* after a full turn the attitude is back */
    sc_sim_truth_at(&g_sim, 0, t_b + 1.0, &tr1);
    assert_true(dcm_err(tr0.C, tr1.C) < 1e-12);
    assert_true(fabs(tr1.table.angle[0] - 2.0 * SC_SIM_PI) < 1e-12);
}

/* Strapdown integration of the (quantised) increments with the Earth rate
 * removed must track the true attitude through rotations, tumbles and
 * axis changes; velocity must stay near zero. Returns the max attitude
 * error (rad) and the final speed. */
static void strapdown_errors(const sc_sim_config_t *cfg, double *att_err, double *vel_err)
{
    sc_sim_event_t ev;
    sc_sim_truth_t tr;
    double C[9], u[3], thp[3] = {0, 0, 0}, v[3] = {0, 0, 0}, Ru[9], mu[3];
    double emax = 0.0;
    int i, n = 0;
    assert_int_equal(sc_sim_init(&g_sim, cfg), SC_OK);
    sc_sim_truth_at(&g_sim, 0, 0.0, &tr);
    memcpy(C, tr.C, sizeof C);
    earth_rate(u);
    for (i = 0; i < 3; i++) {
        mu[i] = -u[i] / cfg->sample_rate;
    }
    sc_sim_rotvec_to_dcm(mu, Ru);
    while (sc_sim_next(&g_sim, &ev) == 1) {
        double th[3], dv[3], phi[3], c1[3], R[9], T1[9], T2[9], dvn[3], half[3];
        if (ev.type != SC_SIM_EV_IMU) {
            continue;
        }
        for (i = 0; i < 3; i++) {
            th[i] = ev.imu.dtheta[i] * cfg->dtheta_lsb;
            dv[i] = ev.imu.dv[i] * cfg->dv_lsb;
        }
        /* velocity with rotation compensation to third order (exact for
         * a constant rate: dv_nav = C_{k-1} (I + th x / 2 + (th x)^2 / 12) dv,
         * th the rotation relative to the Earth-fixed frame) */
        {
            /* the rotation relative to the Earth-fixed ENU frame */
            double a1[3], a2[3], ub[3], tr3[3];
            mat_tvec(C, u, ub);
            for (i = 0; i < 3; i++) {
                tr3[i] = th[i] - ub[i] * ev.imu.dt;
            }
            cross(tr3, dv, a1);
            cross(tr3, a1, a2);
            for (i = 0; i < 3; i++) {
                half[i] = dv[i] + 0.5 * a1[i] + a2[i] / 12.0;
            }
        }
        mat_vec(C, half, dvn);
        for (i = 0; i < 3; i++) {
            v[i] += dvn[i];
        }
        v[2] -= GRAV * ev.imu.dt;
        /* attitude: coning-corrected rotation vector */
        cross(thp, th, c1);
        for (i = 0; i < 3; i++) {
            phi[i] = th[i] + c1[i] / 12.0;
            thp[i] = th[i];
        }
        sc_sim_rotvec_to_dcm(phi, R);
        mat_mul(C, R, T1);
        mat_mul(Ru, T1, T2);
        memcpy(C, T2, sizeof C);
        if (++n % 50 == 0) {
            const double e = dcm_err(C, ev.imu.C);
            if (e > emax) {
                emax = e;
            }
        }
    }
    *att_err = emax;
    *vel_err = norm3(v);
}

static void test_strapdown_tracks_true_attitude(void **state)
{
    sc_sim_config_t cfg;
    double ea, ev, eb, vb;
    (void)state;
    ideal_config(&cfg);
    short_plan(&cfg, 0);
    /* the multi-axis part: quick axis changes about axis 1 */
    cfg.naxes = 2;
    sc_sim_plan_move(&cfg, 1, -2.0 * SC_SIM_PI / 3.0, 4.0);
    sc_sim_plan_rotate(&cfg, 0, 10.0 * DEG, 20.0);
    sc_sim_plan_move(&cfg, 1, -2.0 * SC_SIM_PI / 3.0, 4.0);
    sc_sim_plan_rotate(&cfg, 0, -10.0 * DEG, 20.0);
    strapdown_errors(&cfg, &ea, &ev);
    print_message("strapdown: max attitude error %.3g rad, final speed %.3g m/s over %.0f s\n", ea,
                  ev, sc_sim_plan_duration(&cfg));
    assert_true(ea < 2e-7);
    assert_true(ev < 1e-5);

    /* A broken simulator (Earth rate with the wrong sign) fails the same
     * check by orders of magnitude. */
    cfg.earth_rate = -OMEGA;
    strapdown_errors(&cfg, &eb, &vb);
    print_message("strapdown with a wrong-sign Earth rate: %.3g rad, %.3g m/s\n", eb, vb);
    assert_true(eb > 1000.0 * 2e-7);
    assert_true(vb > 1.0);
}

/* Sum of counts * LSB follows the exact integral within one LSB at every
 * sample (the remainder is carried); without the carry it does not. */
static double quant_max_drift(int carry)
{
    sc_sim_config_t cfg;
    sc_sim_event_t ev;
    double sx[3] = {0}, sq[3] = {0}, sv[3] = {0}, svq[3] = {0}, worst = 0.0;
    int i;
    sc_sim_config_default(&cfg);
    cfg.quant_carry = carry;
    sc_sim_plan_clear(&cfg);
    sc_sim_plan_static(&cfg, 1.0);
    sc_sim_plan_rotate(&cfg, 0, 10.0 * DEG, 20.0);
    assert_int_equal(sc_sim_init(&g_sim, &cfg), SC_OK);
    while (sc_sim_next(&g_sim, &ev) == 1) {
        if (ev.type != SC_SIM_EV_IMU) {
            continue;
        }
        for (i = 0; i < 3; i++) {
            sx[i] += ev.imu.dtheta_si[i];
            sq[i] += ev.imu.dtheta[i] * cfg.dtheta_lsb;
            sv[i] += ev.imu.dv_si[i];
            svq[i] += ev.imu.dv[i] * cfg.dv_lsb;
            if (fabs(sq[i] - sx[i]) / cfg.dtheta_lsb > worst) {
                worst = fabs(sq[i] - sx[i]) / cfg.dtheta_lsb;
            }
            if (fabs(svq[i] - sv[i]) / cfg.dv_lsb > worst) {
                worst = fabs(svq[i] - sv[i]) / cfg.dv_lsb;
            }
        }
    }
    return worst;
}

static void test_quantisation_remainder_is_carried(void **state)
{
    double with, without;
    (void)state;
    with = quant_max_drift(1);
    without = quant_max_drift(0);
    print_message("cumulative quantisation error: %.3f LSB with carry, %.1f LSB without\n", with,
                  without);
    assert_true(with <= 0.5 + 1e-6);
    assert_true(without > 2.0);
}

/* Independent implementation of MODEL.md's error model (for the checks). */
static void model_ref(const double *p, const double f[3], const double w[3], const double T[6],
                      const double Td[6], double tref, double fo[3], double wo[3])
{
    double Gm[9] = {0}, Th[9];
    int i, j;
    Gm[0] = p[SC_SIM_P_ACC_GAMMA + 0];
    Gm[3] = p[SC_SIM_P_ACC_GAMMA + 1];
    Gm[4] = p[SC_SIM_P_ACC_GAMMA + 2];
    Gm[6] = p[SC_SIM_P_ACC_GAMMA + 3];
    Gm[7] = p[SC_SIM_P_ACC_GAMMA + 4];
    Gm[8] = p[SC_SIM_P_ACC_GAMMA + 5];
    for (i = 0; i < 9; i++) {
        Th[i] = p[SC_SIM_P_GYRO_THETA + i];
    }
    for (i = 0; i < 3; i++) {
        const double dTa = T[i] - tref, dTg = T[3 + i] - tref;
        fo[i] = f[i] * (1.0 + p[SC_SIM_P_ACC_SCALE_TC + i] * dTa) + p[SC_SIM_P_ACC_BIAS + i] +
                p[SC_SIM_P_ACC_BIAS_TC + i] * dTa;
        wo[i] = w[i] * (1.0 + p[SC_SIM_P_GYRO_SCALE_TC + i] * dTg) + p[SC_SIM_P_GYRO_BIAS + i] +
                p[SC_SIM_P_GYRO_BIAS_TC + i] * dTg + p[SC_SIM_P_GYRO_BIAS_TDOT + i] * Td[3 + i];
        for (j = 0; j < 3; j++) {
            fo[i] += Gm[3 * i + j] * f[j];
            wo[i] += Th[3 * i + j] * w[j] + p[SC_SIM_P_GYRO_GSENS + 3 * i + j] * f[j];
        }
    }
}

/* Known truth (mems-size errors in every parameter), static on a
 * temperature ramp: the mean outputs are MODEL.md's formula at the mean
 * temperature (the model is affine in T, the motion is constant). */
static void test_sensor_model_matches_formula_static(void **state)
{
    sc_sim_config_t cfg;
    sc_sim_event_t ev;
    sc_sim_truth_t tr;
    double p[SC_SIM_NP], sth[3] = {0}, sdv[3] = {0}, fo[3], wo[3], T = 0.0;
    const double ta = 10.0, tb = 30.0;
    int i;
    (void)state;
    sc_sim_config_default(&cfg);
    sc_sim_config_ideal(&cfg);
    cfg.with_gsens = 1;
    cfg.truth_mode = SC_SIM_TRUTH_GIVEN;
    for (i = 0; i < SC_SIM_NP; i++) {
        p[i] = 3.0 * sc_sim_param_sigma(i, SC_GRADE_MEMS) * ((i % 3) - 1.0 + 0.37 * (i % 5));
    }
    p[SC_SIM_P_LEVER] = p[SC_SIM_P_LEVER + 1] = p[SC_SIM_P_LEVER + 2] = 0.0;
    p[0] = p[1] = p[2] = 0.0;
    memcpy(cfg.truth[0], p, sizeof p);
    sc_sim_temp_ramp(&cfg.temp, 0.015);
    sc_sim_plan_clear(&cfg);
    sc_sim_plan_static(&cfg, 40.0);
    assert_int_equal(sc_sim_init(&g_sim, &cfg), SC_OK);
    assert_memory_equal(sc_sim_truth_params(&g_sim, 0), p, sizeof p);
    while (sc_sim_next(&g_sim, &ev) == 1) {
        if (ev.type == SC_SIM_EV_IMU && ev.imu.t > ta + 1e-9 && ev.imu.t < tb + 1e-9) {
            for (i = 0; i < 3; i++) {
                sth[i] += ev.imu.dtheta_si[i];
                sdv[i] += ev.imu.dv_si[i];
            }
            T += ev.imu.dt;
        }
    }
    sc_sim_truth_at(&g_sim, 0, 0.5 * (ta + tb), &tr);
    model_ref(p, tr.f, tr.w, tr.T, tr.dTdt, cfg.t_ref, fo, wo);
    for (i = 0; i < 3; i++) {
        assert_true(fabs(sdv[i] / T - fo[i]) < 1e-11);
        assert_true(fabs(sth[i] / T - wo[i]) < 1e-15);
    }
    /* and the error terms are large enough to matter: vs the error-free output */
    assert_true(fabs(sdv[0] / T - tr.f[0]) > 1e-2);
    assert_true(fabs(sth[2] / T - tr.w[2]) > 1e-5);
}

/* While rotating, every sample's output increment equals the model applied
 * to the true increments (temperature constant: the model is linear). */
static void test_sensor_model_matches_formula_rotating(void **state)
{
    sc_sim_config_t cfg;
    sc_sim_event_t ev;
    double p[SC_SIM_NP], T6[6], Td[6] = {0}, fo[3], wo[3];
    int i, n = 0;
    (void)state;
    ideal_config(&cfg);
    cfg.truth_mode = SC_SIM_TRUTH_DRAW;
    cfg.grade = SC_GRADE_MEMS;
    cfg.with_lever = 1;
    cfg.with_gsens = 1;
    cfg.seed = 5;
    sc_sim_temp_constant(&cfg.temp, 33.0);
    sc_sim_plan_clear(&cfg);
    sc_sim_plan_rotate(&cfg, 0, 10.0 * DEG, 10.0);
    sc_sim_plan_remount(&cfg, SC_SIM_MOUNT_Z, 5.0, 0);
    assert_int_equal(sc_sim_init(&g_sim, &cfg), SC_OK);
    memcpy(p, sc_sim_truth_params(&g_sim, 0), sizeof p);
    for (i = 0; i < 6; i++) {
        T6[i] = 33.0;
    }
    while (sc_sim_next(&g_sim, &ev) == 1) {
        double f[3], w[3];
        if (ev.type != SC_SIM_EV_IMU) {
            continue;
        }
        /* linear model on increments: dt * model(increment / dt) */
        for (i = 0; i < 3; i++) {
            f[i] = ev.imu.dv_true[i] / ev.imu.dt;
            w[i] = ev.imu.dtheta_true[i] / ev.imu.dt;
        }
        model_ref(p, f, w, T6, Td, cfg.t_ref, fo, wo);
        for (i = 0; i < 3; i++) {
            assert_true(fabs(ev.imu.dv_si[i] - fo[i] * ev.imu.dt) < 1e-14);
            assert_true(fabs(ev.imu.dtheta_si[i] - wo[i] * ev.imu.dt) < 1e-16);
        }
        n++;
    }
    assert_int_equal(n, 1500);
}

static double max_abs(const double *x, int n)
{
    double m = 0.0;
    int i;
    for (i = 0; i < n; i++) {
        if (fabs(x[i]) > m) {
            m = fabs(x[i]);
        }
    }
    return m;
}

/* dT/dt within +-0.02 C/s for the nominal profiles, equal to a central
 * difference of T; shape facts of each profile. */
static void check_profile(const sc_sim_temp_cfg_t *tc, double tend, double *maxrate,
                          double *minrate, double *maxrise)
{
    sc_sim_temp_cursor_t cur;
    double t, T[6], dT[6], Tp[6], dTp[6], Tm[6], dTm[6], T0[6], d0[6];
    const double h = 0.01;
    int i;
    memset(&cur, 0, sizeof cur);
    *maxrate = -1e9;
    *minrate = 1e9;
    *maxrise = 0.0;
    sc_sim_temp_eval(tc, NULL, 0.0, T0, d0);
    for (t = 0.5; t < tend; t += 1.0) {
        sc_sim_temp_eval(tc, &cur, t, T, dT);
        sc_sim_temp_eval(tc, &cur, t + h, Tp, dTp);
        sc_sim_temp_eval(tc, &cur, t - h, Tm, dTm);
        for (i = 0; i < 6; i++) {
            const double fd = (Tp[i] - Tm[i]) / (2.0 * h);
            assert_true(fabs(fd - dT[i]) < 1e-6);
            if (dT[i] > *maxrate) {
                *maxrate = dT[i];
            }
            if (dT[i] < *minrate) {
                *minrate = dT[i];
            }
            if (fabs(T[i] - T0[i]) > *maxrise) {
                *maxrise = fabs(T[i] - T0[i]);
            }
        }
    }
    /* the cursor cache gives the same values as a fresh evaluation */
    sc_sim_temp_eval(tc, NULL, 0.37 * tend, Tp, dTp);
    sc_sim_temp_eval(tc, &cur, 0.37 * tend, T, dT);
    for (i = 0; i < 6; i++) {
        assert_true(fabs(T[i] - Tp[i]) < 1e-9 && fabs(dT[i] - dTp[i]) < 1e-12);
    }
}

static void test_temperature_profiles(void **state)
{
    sc_sim_temp_cfg_t tc;
    double hi, lo, rise, T[6], dT[6], Ta[6], dTa[6];
    static double tt[61];
    static double TT[61][6];
    int i, k;
    (void)state;

    sc_sim_temp_self_heating(&tc);
    check_profile(&tc, 3600.0, &hi, &lo, &rise);
    print_message("self-heating: dT/dt in [%.4f, %.4f] C/s, rise %.1f C in 1 h\n", lo, hi, rise);
    assert_true(hi <= 0.02 && hi > 0.01 && lo >= 0.0 && rise > 8.0);
    /* several time constants: still rising after 1 h, sensors differ */
    sc_sim_temp_eval(&tc, NULL, 3600.0, T, dT);
    assert_true(dT[0] > 5e-4);
    assert_true(fabs(dT[3] - dT[4]) > 1e-5 && fabs(T[0] - T[5]) > 0.05);
    /* the lag makes dT/dt start from 0 (no step in the Shupe term) */
    sc_sim_temp_eval(&tc, NULL, 0.1, T, dT);
    assert_true(max_abs(dT, 6) < 1e-3);

    sc_sim_temp_chamber(&tc);
    check_profile(&tc, 4000.0, &hi, &lo, &rise);
    print_message("chamber: dT/dt in [%.4f, %.4f] C/s, excursion %.1f C\n", lo, hi, rise);
    assert_true(hi <= 0.02 && hi > 0.015 && lo >= -0.02 && lo < -0.015);

    sc_sim_temp_single_exp(&tc);
    check_profile(&tc, 3600.0, &hi, &lo, &rise);
    assert_true(hi <= 0.02 && lo >= 0.0);
    /* degenerate: dT/dt affine in T, identical on all sensors */
    for (k = 0; k < 5; k++) {
        sc_sim_temp_eval(&tc, NULL, 300.0 * k, T, dT);
        for (i = 0; i < 6; i++) {
            assert_true(fabs(dT[i] - (tc.t0 + tc.exp_amp - T[i]) / tc.exp_tau) < 1e-12);
            assert_true(T[i] == T[0] && dT[i] == dT[0]);
        }
    }

    sc_sim_temp_ramp(&tc, 0.005);
    check_profile(&tc, 3600.0, &hi, &lo, &rise);
    assert_true(fabs(hi - 0.005) < 1e-15 && fabs(lo - 0.005) < 1e-15);

    sc_sim_temp_constant(&tc, 25.0);
    check_profile(&tc, 100.0, &hi, &lo, &rise);
    assert_true(hi == 0.0 && lo == 0.0 && rise == 0.0);

    /* user table: a self-heating record every 60 s, PCHIP through the rows */
    sc_sim_temp_self_heating(&tc);
    for (k = 0; k < 61; k++) {
        tt[k] = 60.0 * k;
        sc_sim_temp_eval(&tc, NULL, tt[k], TT[k], dT);
    }
    assert_int_equal(sc_sim_temp_table(&tc, 61, tt, (const double (*)[6])TT), SC_OK);
    check_profile(&tc, 3600.0, &hi, &lo, &rise);
    assert_true(hi <= 0.02);
    for (k = 1; k < 60; k++) {
        sc_sim_temp_eval(&tc, NULL, tt[k], T, dT);
        sc_sim_temp_eval(&tc, NULL, tt[k] - 1e-7, Ta, dTa);
        for (i = 0; i < 6; i++) {
            assert_true(fabs(T[i] - TT[k][i]) < 1e-12);
            assert_true(fabs(dT[i] - dTa[i]) < 1e-8); /* C1 at the rows */
        }
    }
    {
        sc_sim_temp_cfg_t sh;
        double Ts[6], dTs[6];
        sc_sim_temp_self_heating(&sh);
        sc_sim_temp_eval(&sh, NULL, 1234.5, Ts, dTs);
        sc_sim_temp_eval(&tc, NULL, 1234.5, T, dT);
        for (i = 0; i < 6; i++) {
            assert_true(fabs(T[i] - Ts[i]) < 0.01 && fabs(dT[i] - dTs[i]) < 2e-4);
        }
    }
    assert_int_equal(sc_sim_temp_table(&tc, 1, tt, (const double (*)[6])TT), SC_E_ARG);
}

/* The streamed temperature readings: 10 Hz, 1/256 C counts around the truth
 * with ~0.005 C noise, in time order with the IMU samples. */
static void test_temperature_stream(void **state)
{
    sc_sim_config_t cfg;
    sc_sim_event_t ev;
    double s = 0.0, s2 = 0.0, tlast = -1.0;
    int n = 0, nimu = 0, last_seq = -1, i;
    (void)state;
    sc_sim_config_default(&cfg);
    sc_sim_plan_clear(&cfg);
    sc_sim_plan_static(&cfg, 100.0);
    cfg.utime0 = 1000000;
    assert_int_equal(sc_sim_init(&g_sim, &cfg), SC_OK);
    while (sc_sim_next(&g_sim, &ev) == 1) {
        const double t = ev.type == SC_SIM_EV_IMU ? ev.imu.t : ev.temp.t;
        assert_true(t >= tlast);
        tlast = t;
        if (ev.type == SC_SIM_EV_IMU) {
            nimu++;
            assert_true(ev.imu.utime == cfg.utime0 + (int64_t)llround(ev.imu.t * 1e6));
            continue;
        }
        assert_int_equal(ev.temp.seq, last_seq + 1);
        last_seq = ev.temp.seq;
        assert_int_equal(ev.temp.status, 0);
        assert_true(ev.temp.utime == cfg.utime0 + 100000 * (int64_t)ev.temp.seq);
        for (i = 0; i < 6; i++) {
            const int16_t c = i < 3 ? ev.temp.accel[i % 3] : ev.temp.gyro[i % 3];
            const double e = c / 256.0 - ev.temp.T[i];
            s += e;
            s2 += e * e;
            n++;
        }
    }
    assert_int_equal(nimu, 10000);
    assert_int_equal(n, 6 * 1001);
    /* rms = sqrt(0.005^2 + lsb^2/12) = 0.0050 + */
    assert_true(fabs(s / n) < 5e-4);
    assert_true(sqrt(s2 / n) > 0.0045 && sqrt(s2 / n) < 0.0058);
}

/* The plan rotates about every instrument axis in both directions, with
 * that axis within a few degrees of the table axis. */
static void plan_axes_visited(const sc_sim_config_t *cfg, double *t_all_three)
{
    int seen[3][2] = {{0}}, k, i, first_seen[3] = {0};
    double a0[3], t0 = 0.0, tcov = -1.0;
    table_axis(a0);
    assert_int_equal(sc_sim_init(&g_sim, cfg), SC_OK);
    for (k = 0; k < cfg->n_segs; k++) {
        const sc_sim_segment_t *g = &cfg->seg[k];
        if (g->type == SC_SIM_SEG_ROTATE && g->axis == 0) {
            sc_sim_truth_t tr;
            double ab[3];
            int best = 0;
            sc_sim_truth_at(&g_sim, 0, t0 + 0.5 * g->duration, &tr);
            assert_string_equal(tr.table.phase, "rotate");
            mat_tvec(tr.C, a0, ab);
            for (i = 1; i < 3; i++) {
                if (fabs(ab[i]) > fabs(ab[best])) {
                    best = i;
                }
            }
            assert_true(fabs(ab[best]) > cos(4.0 * DEG));
            seen[best][g->rate > 0.0]++;
            if (!first_seen[best]) {
                first_seen[best] = 1;
                if (first_seen[0] && first_seen[1] && first_seen[2] && tcov < 0.0) {
                    tcov = t0 + g->duration;
                }
            }
        }
        t0 += g->duration;
    }
    for (i = 0; i < 3; i++) {
        assert_true(seen[i][0] > 0 && seen[i][1] > 0);
    }
    *t_all_three = tcov;
}

static void test_plan_visits_every_axis_both_ways(void **state)
{
    sc_sim_config_t cfg;
    double T, tcov;
    (void)state;
    sc_sim_config_default(&cfg);
    T = sc_sim_plan_duration(&cfg);
    print_message("default plan: %d segments, %.0f s (%.1f min)\n", cfg.n_segs, T, T / 60.0);
    assert_true(T >= 1800.0 && T <= 3600.0);
    plan_axes_visited(&cfg, &tcov);
    assert_true(fabs(sc_sim_duration(&g_sim) - T) < 1e-9);

    sc_sim_plan_multi_axis(&cfg, NULL);
    T = sc_sim_plan_duration(&cfg);
    plan_axes_visited(&cfg, &tcov);
    print_message("multi-axis plan: %.0f s, all three axes rotated about by %.0f s\n", T, tcov);
    assert_true(tcov > 0.0 && tcov <= 600.0);
    assert_true(T >= 1800.0 && T <= 3600.0);
    {
        sc_sim_table_t tt;
        sc_sim_table_at(&g_sim, T - 1.0, &tt);
        assert_int_equal(tt.naxes, 2);
        sc_sim_table_at(&g_sim, T + 1.0, &tt);
        assert_string_equal(tt.phase, "end");
    }
}

/* A data-gap re-mount: no samples, seq and utime jump by the gap, and the
 * unit comes back in the new mounting. */
static void test_gap_remount_jumps(void **state)
{
    sc_sim_config_t cfg;
    sc_sim_event_t ev;
    int64_t last_ut = -1, jump_ut = 0;
    int last_seq = -1, jumps = 0, jump_seq = 0, n = 0, ntemp_in_gap = 0;
    double a0[3], ab[3];
    sc_sim_truth_t tr;
    (void)state;
    ideal_config(&cfg);
    sc_sim_plan_clear(&cfg);
    sc_sim_plan_static(&cfg, 5.0);
    sc_sim_plan_remount(&cfg, SC_SIM_MOUNT_Y, 30.0, 1);
    sc_sim_plan_static(&cfg, 5.0);
    assert_int_equal(sc_sim_init(&g_sim, &cfg), SC_OK);
    while (sc_sim_next(&g_sim, &ev) == 1) {
        if (ev.type == SC_SIM_EV_TEMP) {
            if (ev.temp.t > 5.0 && ev.temp.t < 35.0) {
                ntemp_in_gap++;
            }
            continue;
        }
        if (last_seq >= 0 && ev.imu.seq != last_seq + 1) {
            jumps++;
            jump_seq = ev.imu.seq - last_seq;
            jump_ut = ev.imu.utime - last_ut;
        }
        last_seq = ev.imu.seq;
        last_ut = ev.imu.utime;
        n++;
    }
    assert_int_equal(jumps, 1);
    assert_int_equal(jump_seq, 3001);
    assert_true(jump_ut == 30010000);
    assert_int_equal(n, 1000);
    assert_int_equal(ntemp_in_gap, 0);
    table_axis(a0);
    sc_sim_truth_at(&g_sim, 0, 37.0, &tr);
    mat_tvec(tr.C, a0, ab);
    assert_true(fabs(ab[1]) > cos(4.0 * DEG));
    assert_string_equal(tr.table.phase, "static");
    sc_sim_truth_at(&g_sim, 0, 20.0, &tr);
    assert_string_equal(tr.table.phase, "remount");
    assert_true(tr.table.in_gap);
}

/* The analytic rates agree with finite differences of the attitude, and
 * the specific force of a point off the centre is C^T g + w' x r +
 * w x (w x r), through rotations, tumbles and axis changes. */
static void test_kinematics_against_finite_differences(void **state)
{
    sc_sim_config_t cfg;
    double r[3], T;
    const double h = 1e-4;
    int k, i;
    (void)state;
    ideal_config(&cfg);
    cfg.with_lever = 1;
    cfg.truth_mode = SC_SIM_TRUTH_DRAW; /* draws a lever arm too */
    cfg.grade = SC_GRADE_MEMS;
    cfg.wobble = 1e-3;
    cfg.rate_ripple = 0.05;
    short_plan(&cfg, 0);
    cfg.naxes = 2;
    sc_sim_plan_move(&cfg, 1, -2.0 * SC_SIM_PI / 3.0, 4.0);
    assert_int_equal(sc_sim_init(&g_sim, &cfg), SC_OK);
    sc_sim_lever(&g_sim, 0, r);
    assert_true(norm3(r) > 0.01);
    T = sc_sim_duration(&g_sim);
    for (k = 0; k < 400; k++) {
        const double t = 0.01 + (T - 0.02) * (k + 0.5) / 400.0;
        sc_sim_truth_t a, m, p;
        double D[9], wfd[3], wdfd[3], g[3] = {0, 0, GRAV}, f[3], c1[3], c2[3], c3[3];
        sc_sim_truth_at(&g_sim, 0, t - h, &m);
        sc_sim_truth_at(&g_sim, 0, t, &a);
        sc_sim_truth_at(&g_sim, 0, t + h, &p);
        /* [w x] = C^T dC/dt, central difference */
        mat_tmul(m.C, p.C, D);
        wfd[0] = (D[7] - D[5]) / (4.0 * h);
        wfd[1] = (D[2] - D[6]) / (4.0 * h);
        wfd[2] = (D[3] - D[1]) / (4.0 * h);
        for (i = 0; i < 3; i++) {
            wdfd[i] = (p.w_rel[i] - m.w_rel[i]) / (2.0 * h);
            assert_true(fabs(wfd[i] - a.w_rel[i]) < 1e-7 + 1e-6 * norm3(a.w_rel));
            assert_true(fabs(wdfd[i] - a.wdot_rel[i]) < 1e-6);
        }
        mat_tvec(a.C, g, f);
        cross(a.wdot_rel, r, c1);
        cross(a.w_rel, r, c2);
        cross(a.w_rel, c2, c3);
        for (i = 0; i < 3; i++) {
            double uu[3], ub[3];
            earth_rate(uu);
            mat_tvec(a.C, uu, ub);
            assert_true(fabs(a.f[i] - (f[i] + c1[i] + c3[i])) < 1e-12);
            assert_true(fabs(a.w[i] - (a.w_rel[i] + ub[i])) < 1e-15);
        }
    }
}

static int g_drop_every = 0, g_dup_at = -1, g_cb_calls = 0;

static sc_sim_fault_action_t fault_cb(void *user, sc_sim_event_t *ev)
{
    (void)user;
    g_cb_calls++;
    if (ev->type != SC_SIM_EV_IMU) {
        return SC_SIM_FAULT_PASS;
    }
    if (ev->imu.seq == 123) {
        ev->imu.status |= SC_SIM_ST_FAULT;
    }
    if (ev->imu.seq == g_dup_at) {
        return SC_SIM_FAULT_DUPLICATE;
    }
    if (g_drop_every > 0 && ev->imu.seq % g_drop_every == g_drop_every - 1) {
        return SC_SIM_FAULT_DROP;
    }
    return SC_SIM_FAULT_PASS;
}

static void test_fault_hooks(void **state)
{
    sc_sim_config_t cfg;
    sc_sim_event_t ev;
    int nimu = 0, nfault = 0, ndup = 0, last = -1, ndead = 0, ntemp = 0;
    (void)state;
    sc_sim_config_default(&cfg);
    sc_sim_plan_clear(&cfg);
    sc_sim_plan_static(&cfg, 10.0);
    cfg.fault_cb = fault_cb;
    cfg.temp_dead_mask = 1u << 4; /* gyro y temperature dies ... */
    cfg.temp_dead_from = 5.0;     /* ... after 5 s */
    g_drop_every = 10;
    g_dup_at = 500;
    g_cb_calls = 0;
    assert_int_equal(sc_sim_init(&g_sim, &cfg), SC_OK);
    while (sc_sim_next(&g_sim, &ev) == 1) {
        if (ev.type == SC_SIM_EV_TEMP) {
            ntemp++;
            if (ev.temp.status == (1 << 4)) {
                assert_true(ev.temp.t >= 5.0);
                assert_int_equal(ev.temp.gyro[1], 0);
                ndead++;
            } else {
                assert_int_equal(ev.temp.status, 0);
            }
            continue;
        }
        nimu++;
        if (ev.imu.status & SC_SIM_ST_FAULT) {
            nfault++;
        }
        if (ev.imu.seq == last) {
            ndup++;
        }
        assert_true(ev.imu.seq % 10 != 9);
        last = ev.imu.seq;
    }
    assert_int_equal(g_cb_calls, 1000 + 101);
    assert_int_equal(nimu, 900 + 1);
    assert_int_equal(nfault, 1);
    assert_int_equal(ndup, 1);
    assert_int_equal(ndead, 51);
    assert_int_equal(ntemp, 101);

    /* random loss: the stream shows gaps in seq */
    sc_sim_config_default(&cfg);
    sc_sim_plan_clear(&cfg);
    sc_sim_plan_static(&cfg, 10.0);
    cfg.imu_drop_prob = 0.1;
    assert_int_equal(sc_sim_init(&g_sim, &cfg), SC_OK);
    nimu = 0;
    while (sc_sim_next(&g_sim, &ev) == 1) {
        nimu += ev.type == SC_SIM_EV_IMU;
    }
    assert_true(nimu > 850 && nimu < 950);
}

/* Several units on one table: own truth, ids, mountings and lever arms,
 * the same table motion, nearly the same temperatures. */
static void test_multi_unit(void **state)
{
    sc_sim_config_t cfg;
    sc_sim_event_t ev;
    sc_sim_truth_t a, b;
    const char *names[64];
    double vals[64];
    int u, n, count[3] = {0}, expect_unit = 0;
    (void)state;
    sc_sim_config_default(&cfg);
    cfg.n_units = 3;
    cfg.unit_id[0] = 11;
    cfg.unit_id[1] = 12;
    cfg.unit_id[2] = 13;
    cfg.with_lever = 1;
    sc_sim_plan_clear(&cfg);
    sc_sim_plan_static(&cfg, 1.0);
    sc_sim_plan_rotate(&cfg, 0, 10.0 * DEG, 3.0);
    assert_int_equal(sc_sim_init(&g_sim, &cfg), SC_OK);
    while (sc_sim_next(&g_sim, &ev) == 1) {
        if (ev.type == SC_SIM_EV_IMU) {
            assert_int_equal(ev.unit, expect_unit);
            assert_int_equal(ev.imu.unit_id, 11 + ev.unit);
            expect_unit = (expect_unit + 1) % 3;
            count[ev.unit]++;
        } else {
            assert_int_equal(ev.temp.unit_id, 11 + ev.unit);
        }
    }
    assert_int_equal(count[0], 400);
    assert_int_equal(count[2], 400);
    for (u = 1; u < 3; u++) {
        double r0[3], r1[3];
        sc_sim_truth_at(&g_sim, 0, 2.0, &a);
        sc_sim_truth_at(&g_sim, u, 2.0, &b);
        assert_true(a.table.angle[0] == b.table.angle[0]);
        assert_true(dcm_err(a.C, b.C) > 1e-3);            /* own mounting error */
        assert_true(fabs(a.T[0] - b.T[0]) < 1.5);         /* nearly the same profile */
        assert_true(a.T[0] != b.T[0]);
        sc_sim_lever(&g_sim, 0, r0);
        sc_sim_lever(&g_sim, u, r1);
        assert_true(r0[0] != r1[0]);
        assert_true(sc_sim_truth_params(&g_sim, 0)[SC_SIM_P_ACC_BIAS] !=
                    sc_sim_truth_params(&g_sim, u)[SC_SIM_P_ACC_BIAS]);
    }
    /* every unit's temperatures stay within the nominal rate range */
    {
        int k, i;
        for (u = 0; u < 3; u++) {
            for (k = 0; k < 360; k++) {
                sc_sim_truth_at(&g_sim, u, 10.0 * k, &a);
                for (i = 0; i < 6; i++) {
                    assert_true(fabs(a.dTdt[i]) <= 0.02);
                }
            }
        }
    }
    n = sc_sim_truth_list(&g_sim, 1, names, vals, 64);
    assert_int_equal(n, 39);
    assert_string_equal(names[0], "acc.bias.x");
    assert_string_equal(names[36], "lever.x");
    assert_true(vals[36] == sc_sim_truth_params(&g_sim, 1)[SC_SIM_P_LEVER]);
    assert_int_equal(sc_sim_truth_list(&g_sim, 1, names, vals, 10), SC_E_DIM);
}

static void test_config_rejects_bad_input(void **state)
{
    sc_sim_config_t cfg;
    (void)state;
    sc_sim_config_default(&cfg);
    cfg.n_units = 0;
    assert_int_equal(sc_sim_init(&g_sim, &cfg), SC_E_ARG);
    sc_sim_config_default(&cfg);
    sc_sim_plan_clear(&cfg);
    assert_int_equal(sc_sim_init(&g_sim, &cfg), SC_E_ARG);
    sc_sim_config_default(&cfg);
    sc_sim_plan_move(&cfg, 1, 1.0, 1.0); /* axis 1 on a single-axis table */
    assert_int_equal(sc_sim_init(&g_sim, &cfg), SC_E_ARG);
    sc_sim_config_default(&cfg);
    cfg.temp.kind = SC_SIM_TEMP_TABLE;   /* no table */
    assert_int_equal(sc_sim_init(&g_sim, &cfg), SC_E_ARG);
    assert_int_equal(sc_sim_init(NULL, &cfg), SC_E_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_names_and_sigmas_match_params),
        cmocka_unit_test(test_determinism),
        cmocka_unit_test(test_rng_reference_and_moments),
        cmocka_unit_test(test_static_increments_are_gravity_and_earth_rate),
        cmocka_unit_test(test_full_turn_is_two_pi_plus_earth_rate),
        cmocka_unit_test(test_strapdown_tracks_true_attitude),
        cmocka_unit_test(test_quantisation_remainder_is_carried),
        cmocka_unit_test(test_sensor_model_matches_formula_static),
        cmocka_unit_test(test_sensor_model_matches_formula_rotating),
        cmocka_unit_test(test_temperature_profiles),
        cmocka_unit_test(test_temperature_stream),
        cmocka_unit_test(test_plan_visits_every_axis_both_ways),
        cmocka_unit_test(test_gap_remount_jumps),
        cmocka_unit_test(test_kinematics_against_finite_differences),
        cmocka_unit_test(test_fault_hooks),
        cmocka_unit_test(test_multi_unit),
        cmocka_unit_test(test_config_rejects_bad_input),
    };
    return cmocka_run_group_tests_name("sim", tests, NULL, NULL);
}

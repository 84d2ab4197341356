/*
 * tt_unit.c - library unit checks that make sense on the target: the FPU
 * and the float32 build, math helpers, the U-D core (analytic cases, the
 * structured time update against the dense Thornton one, error paths that
 * leave the factor untouched), the strapdown integrator against the Earth
 * rotation and a known turn, the temperature pipeline, and the public
 * API's argument checks and checkpoint. The host CMocka suites go much
 * further; these show the same code computes the same things here.
 */
#include "tt.h"
#include "sc_instance.h" /* the inspection header: looks inside sc_calib_t */
#include "sc_math.h"

#define NB 39 /* the bench and the filter size */

static uint32_t lcg = 12345u;
static float frand(void) /* uniform in [-0.5, 0.5) */
{
    lcg = lcg * 1664525u + 1013904223u;
    return (float)(lcg >> 8) * (1.0f / 16777216.0f) - 0.5f;
}

static void test_fpu_and_build(void)
{
    volatile float a = 1.0f, b = 3.0f;
    const uint32_t cpacr = *(volatile uint32_t *)0xE000ED88u;
    TT_EQ((cpacr >> 20) & 0xFu, 0xFu); /* CP10, CP11 full access */
    TT_NEAR(a / b * b, 1.0f, 1e-7f);
    TT_NEAR(sc_sqrt(b * b), 3.0f, 0.0f);
    TT_EQ(SC_REAL_DOUBLE, 0);
    TT_EQ(sizeof(sc_real_t), 4);
    TT_EQ(sc_calib_sizeof(), sizeof(sc_calib_t));
    TT_CHECK(strcmp(sc_status_str(SC_E_CRC), "SC_E_CRC") == 0);
    sc_m4_printf("    sizeof sc_calib_t %u, sc_ud_t %u, sc_config_t %u, sc_result_t %u, "
                 "checkpoint %u bytes\n",
                 (unsigned)sizeof(sc_calib_t), (unsigned)sizeof(sc_ud_t),
                 (unsigned)sizeof(sc_config_t), (unsigned)sizeof(sc_result_t),
                 (unsigned)sc_checkpoint_size());
}

static void test_math(void)
{
    const float half_pi = 1.5707963f;
    const sc_real_t rv[3] = {0.0f, 0.0f, half_pi}, x[3] = {1.0f, 0.0f, 0.0f};
    sc_real_t q[4], C[9], y[3], q2[4], z[4] = {0, 0, 0, 0};
    sc_quat_from_rotvec(rv, q);
    sc_quat_to_dcm(q, C);
    sc_mat3_mul_vec(C, x, y); /* 90 deg about z: x -> y */
    TT_NEAR(y[0], 0.0f, 1e-6f);
    TT_NEAR(y[1], 1.0f, 1e-6f);
    TT_NEAR(y[2], 0.0f, 1e-6f);
    TT_EQ(sc_quat_from_dcm(C, q2), SC_OK);
    TT_NEAR(q2[0], q[0], 1e-6f);
    TT_NEAR(q2[3], q[3], 1e-6f);
    TT_EQ(sc_quat_normalize(z), SC_E_NAN);
    sc_vec3_cross(x, y, q2);
    TT_NEAR(q2[2], 1.0f, 1e-6f);
}

static void test_ud_analytic(void)
{
    static sc_ud_t ud, keep;
    sc_real_t var[3] = {4.0f, 1.0f, 9.0f}, x[3] = {0, 0, 0}, h[3] = {1, 0, 0}, out[3];
    sc_real_t P[9], nu = 0, s = 0;
    TT_EQ(sc_ud_init_diag(&ud, 3, var), SC_OK);
    TT_EQ(sc_ud_variances(&ud, out), SC_OK);
    TT_NEAR(out[2], 9.0f, 0.0f);
    /* P = 4, r = 1, z = 2: K = 0.8, x = 1.6, P' = 0.8 */
    TT_EQ(sc_ud_bierman_update(&ud, x, h, 2.0f, 1.0f, 0.0f, &nu, &s), SC_OK);
    TT_NEAR(x[0], 1.6f, 1e-6f);
    TT_NEAR(nu, 2.0f, 0.0f);
    TT_NEAR(s, 5.0f, 1e-6f);
    TT_EQ(sc_ud_to_cov(&ud, P), SC_OK);
    TT_NEAR(P[0], 0.8f, 1e-6f);
    TT_NEAR(P[4], 1.0f, 0.0f);
    /* a 5-sigma gate rejects a 10-sigma innovation and changes nothing */
    keep = ud;
    TT_EQ(sc_ud_bierman_update(&ud, x, h, 1000.0f, 1.0f, 25.0f, &nu, &s), SC_E_REJECTED);
    TT_CHECK(memcmp(&keep, &ud, sizeof ud) == 0);
    TT_NEAR(x[0], 1.6f, 1e-6f);
    /* errors leave the factor as it was */
    h[1] = __builtin_nanf(""); /* NaN */
    TT_EQ(sc_ud_bierman_update(&ud, x, h, 1.0f, 1.0f, 0.0f, NULL, NULL), SC_E_NAN);
    TT_EQ(sc_ud_bierman_update(&ud, x, NULL, 1.0f, 1.0f, 0.0f, NULL, NULL), SC_E_ARG);
    TT_EQ(sc_ud_bierman_update(&ud, x, h, 1.0f, -1.0f, 0.0f, NULL, NULL), SC_E_ARG);
    TT_CHECK(memcmp(&keep, &ud, sizeof ud) == 0);
    TT_EQ(sc_ud_init_diag(&ud, 0, var), SC_E_DIM);
    TT_EQ(sc_ud_init_diag(&ud, SC_UD_NMAX + 1, var), SC_E_DIM);
    var[1] = -1.0f;
    TT_EQ(sc_ud_init_diag(&ud, 3, var), SC_E_NOT_POSDEF);
    TT_CHECK(memcmp(&keep, &ud, sizeof ud) == 0);
    /* factor -> cov round trip */
    {
        static const sc_real_t A[9] = {4, 2, 0.4f, 2, 5, 1, 0.4f, 1, 3};
        sc_real_t B[9];
        int i;
        TT_EQ(sc_ud_factor(&ud, 3, A), SC_OK);
        TT_EQ(sc_ud_to_cov(&ud, B), SC_OK);
        for (i = 0; i < 9; i++) {
            TT_NEAR(B[i], A[i], 1e-5f);
        }
    }
}

/* The structured time update equals the dense Thornton update for a Phi
 * whose rows below m are the identity (n = 39, m = 3, r = 3). */
static void test_ud_structured_equals_dense(void)
{
    static sc_ud_t u0, ua, ub;
    static sc_real_t phi[NB * NB], top[3 * NB], G[NB * 3], Ga[9], q[3];
    static sc_real_t Pa[NB * NB], Pb[NB * NB];
    static sc_ud_dense_ws_t dws;
    static sc_ud_struct_ws_t sws;
    float pmax = 0.0f, dmax = 0.0f;
    int i, j;
    memset(&u0, 0, sizeof u0);
    u0.n = NB;
    for (j = 0; j < NB; j++) {
        for (i = 0; i < j; i++) {
            u0.u[SC_UD_IDX(i, j)] = frand();
        }
        u0.d[j] = 1.0f + frand();
    }
    memset(G, 0, sizeof G);
    for (i = 0; i < 3; i++) {
        for (j = 0; j < NB; j++) {
            top[i * NB + j] = (j == i ? 1.0f : 0.0f) + (j < 3 ? 0.002f : 0.02f) * frand();
        }
        for (j = 0; j < 3; j++) {
            Ga[i * 3 + j] = 0.02f * frand();
            G[i * 3 + j] = Ga[i * 3 + j];
        }
        q[i] = 1.0f + frand();
    }
    for (i = 0; i < NB; i++) {
        for (j = 0; j < NB; j++) {
            phi[i * NB + j] = i < 3 ? top[i * NB + j] : (i == j ? 1.0f : 0.0f);
        }
    }
    ua = u0;
    ub = u0;
    TT_EQ(sc_ud_thornton(&ua, phi, 3, G, q, &dws), SC_OK);
    TT_EQ(sc_ud_time_update_structured(&ub, 3, top, 3, Ga, q, &sws), SC_OK);
    TT_EQ(sc_ud_to_cov(&ua, Pa), SC_OK);
    TT_EQ(sc_ud_to_cov(&ub, Pb), SC_OK);
    for (i = 0; i < NB * NB; i++) {
        const float d = sc_fabs(Pa[i] - Pb[i]), a = sc_fabs(Pa[i]);
        pmax = a > pmax ? a : pmax;
        dmax = d > dmax ? d : dmax;
    }
    sc_m4_printf("    n = 39: max |P_dense - P_structured| = %s (max |P| %s)\n", tt_f(dmax),
                 tt_f(pmax));
    TT_CHECK(dmax <= 2e-5f * pmax);
    /* the structured update leaves Ub, Db bit for bit */
    TT_CHECK(memcmp(&ub.d[3], &u0.d[3], sizeof(sc_real_t) * (NB - 3)) == 0);
    /* a NaN in phi: refused, factor unchanged */
    ua = ub;
    top[5] = __builtin_nanf("");
    TT_EQ(sc_ud_time_update_structured(&ub, 3, top, 3, Ga, q, &sws), SC_E_NAN);
    TT_CHECK(memcmp(&ua, &ub, sizeof ua) == 0);
    TT_EQ(sc_ud_time_update_structured(&ub, 4, top, 3, Ga, q, &sws),
          SC_UD_MMAX < 4 ? SC_E_DIM : SC_E_NAN);
}

/* A unit fixed in inertial space (zero gyro counts) turns with -Earth rate
 * in the Earth-fixed reference frame; a 90 deg turn about z then lands
 * where it must. */
static void test_strapdown(void)
{
    static sc_strapdown_t sd;
    sc_strapdown_config_t cfg;
    const sc_real_t q0[4] = {1, 0, 0, 0}, zero3[3] = {0, 0, 0};
    const int32_t z[3] = {0, 0, 0};
    int32_t dth[3] = {0, 0, 0};
    sc_real_t q[4], E[4], C[9];
    sc_strapdown_interval_t iv;
    int k;
    cfg.dtheta_lsb_hi = 1e-7f;
    cfg.dtheta_lsb_lo = 0.0f;
    cfg.dv_lsb_hi = 1e-6f;
    cfg.dv_lsb_lo = 0.0f;
    cfg.latitude_rad = 0.97302106f;
    TT_EQ(sc_strapdown_init(&sd, &cfg, q0, 0), SC_OK);
    for (k = 0; k < 1000; k++) {
        TT_EQ(sc_strapdown_step(&sd, z, zero3, z, zero3, 10000, C), SC_OK);
        if (k % 10 == 9) {
            TT_EQ(sc_strapdown_end_interval(&sd, &iv), SC_OK);
        }
    }
    TT_EQ(sc_strapdown_attitude(&sd, q), SC_OK);
    TT_EQ(sc_strapdown_earth_rotation(&sd, 10000000, E), SC_OK);
    for (k = 0; k < 4; k++) {
        TT_NEAR(q[k], E[k], 1e-6f); /* q = E * q0, q0 = identity */
    }
    /* 90 deg about z in 1 s: 100 samples of pi/200 rad = 15707963.27 counts
     * of 1e-7 rad (the rounding is 2.7e-8 rad per sample) */
    TT_EQ(sc_strapdown_init(&sd, &cfg, q0, 0), SC_OK);
    dth[2] = 157080;
    for (k = 0; k < 100; k++) {
        TT_EQ(sc_strapdown_step(&sd, dth, zero3, z, zero3, 10000, C), SC_OK);
    }
    TT_EQ(sc_strapdown_end_interval(&sd, &iv), SC_OK);
    TT_EQ(iv.n_samples, 100);
    TT_EQ(sc_strapdown_attitude(&sd, q), SC_OK);
    sc_quat_to_dcm(q, C);
    /* body x now points along reference y (to the Earth rate's 1 s turn, 7e-5 rad) */
    TT_NEAR(C[3], 1.0f, 1e-6f);
    TT_NEAR(C[0], 0.0f, 1e-4f);
    /* bad input is refused without change */
    TT_EQ(sc_strapdown_step(&sd, dth, zero3, z, zero3, 0, C), SC_E_ARG);
    TT_EQ(sc_strapdown_step(NULL, dth, zero3, z, zero3, 10000, C), SC_E_ARG);
}

static void test_thermal(void)
{
    static sc_thermal_t th;
    sc_thermal_out_t o;
    int16_t c[6];
    int k, i;
    TT_EQ(sc_thermal_init(&th, NULL), SC_OK);
    TT_EQ(sc_thermal_query(&th, 0, &o), SC_E_STATE);
    /* 30 C rising 0.01 C/s, 10 Hz, 1/256 C per count, for 60 s */
    for (k = 0; k < 600; k++) {
        const float T = 30.0f + 0.01f * (float)k * 0.1f;
        for (i = 0; i < 6; i++) {
            c[i] = (int16_t)(T * 256.0f + 0.5f);
        }
        (void)sc_thermal_update(&th, (int64_t)k * 100000, c, 0u);
    }
    TT_EQ(sc_thermal_query(&th, (int64_t)599 * 100000, &o), SC_OK);
    for (i = 0; i < 6; i++) {
        TT_NEAR(o.temp_c[i], 30.599f, 0.02f);
        TT_NEAR(o.rate_c_s[i], 0.01f, 0.003f);
    }
    /* time going backward is refused */
    TT_EQ(sc_thermal_update(&th, 0, c, 0u), SC_E_REJECTED);
}

static void test_calib_api(void)
{
    static sc_calib_t c, d;
    static uint8_t ck[sizeof(sc_calib_t) + 64];
    sc_config_t cfg;
    sc_result_t r;
    const int32_t th[3] = {0, 0, 0}, dv[3] = {0, 0, 98155};
    size_t len = 0;
    TT_EQ(sc_config_default(&cfg, SC_GRADE_NAV), SC_OK);
    TT_EQ(sc_init(NULL, &cfg), SC_E_ARG);
    cfg.sample_rate_hz = 0.0f;
    TT_EQ(sc_init(&c, &cfg), SC_E_ARG);
    TT_EQ(sc_config_default(&cfg, SC_GRADE_NAV), SC_OK);
    TT_EQ(sc_init(&c, &cfg), SC_OK);
    TT_EQ(sc_pending(&c), 0);
    TT_EQ(sc_step(&c), SC_OK);
    TT_EQ(sc_push_imu(&c, 10000, 1, NULL, dv, 0u), SC_E_ARG);
    TT_EQ(sc_push_imu(&c, 10000, 1, th, dv, 0u), SC_OK);
    TT_EQ(sc_push_imu(&c, 20000, 1, th, dv, 0u), SC_E_REJECTED);   /* duplicate */
    TT_EQ(sc_push_imu(&c, 20000, 2, th, dv, SC_IMU_FAULT), SC_E_REJECTED);
    TT_EQ(sc_push_imu(&c, 30000, 3, th, dv, 0u), SC_OK);
    TT_EQ(sc_get_result(&c, &r), SC_OK);
    TT_EQ(r.counters.rej_duplicate, 1);
    TT_EQ(r.counters.rej_status, 1);
    TT_EQ(r.n, SC_N_PARAMS);
    TT_EQ(r.phase, SC_PHASE_WAIT_STATIC);
    /* checkpoint: bit for bit, and a flipped bit is caught */
    TT_EQ(sc_checkpoint_save(&c, ck, sizeof ck, &len), SC_OK);
    TT_EQ(len, sc_checkpoint_size());
    memset(&d, 0x5A, sizeof d);
    TT_EQ(sc_checkpoint_load(&d, ck, len), SC_OK);
    TT_CHECK(memcmp(&c, &d, sizeof c) == 0);
    ck[100] ^= 1u;
    TT_EQ(sc_checkpoint_load(&d, ck, len), SC_E_CRC);
    TT_EQ(sc_checkpoint_load(&d, ck, len - 1), SC_E_FORMAT);
}

void tt_unit_tests(void)
{
    tt_run("fpu_and_float32_build", test_fpu_and_build);
    tt_run("math_quaternion_dcm", test_math);
    tt_run("ud_analytic_and_errors", test_ud_analytic);
    tt_run("ud_structured_equals_dense_n39", test_ud_structured_equals_dense);
    tt_run("strapdown_earth_rotation_and_turn", test_strapdown);
    tt_run("thermal_ramp", test_thermal);
    tt_run("calib_api_and_checkpoint", test_calib_api);
}

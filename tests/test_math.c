/* test_math.c - the vector, matrix and quaternion helpers of sc_math. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include "sc_math.h"
#include "sc_crc.h"

#if SC_REAL_DOUBLE
#define TOL 1e-12
#else
#define TOL 2e-6
#endif

static void test_cross_is_right_handed(void **state)
{
    const sc_real_t ex[3] = {1, 0, 0}, ey[3] = {0, 1, 0};
    sc_real_t ez[3];
    (void)state;
    sc_vec3_cross(ex, ey, ez);
    assert_float_equal(ez[0], 0.0, TOL);
    assert_float_equal(ez[1], 0.0, TOL);
    assert_float_equal(ez[2], 1.0, TOL);
}

static void test_skew_matches_cross(void **state)
{
    const sc_real_t a[3] = {0.3, -1.2, 2.0}, b[3] = {-0.7, 0.4, 1.1};
    sc_real_t S[9], c1[3], c2[3];
    int i;
    (void)state;
    sc_mat3_skew(a, S);
    sc_mat3_mul_vec(S, b, c1);
    sc_vec3_cross(a, b, c2);
    for (i = 0; i < 3; i++) {
        assert_float_equal(c1[i], c2[i], TOL);
    }
}

/* A rotation of 90 deg about z maps x to y (active rotation, body -> ref). */
static void test_quat_rotvec_dcm_agree(void **state)
{
    const sc_real_t phi[3] = {0, 0, (sc_real_t)(3.14159265358979323846 / 2)};
    const sc_real_t ex[3] = {1, 0, 0};
    sc_real_t q[4], v[3];
    (void)state;
    sc_quat_from_rotvec(phi, q);
    sc_quat_rotate(q, ex, v);
    assert_float_equal(v[0], 0.0, TOL);
    assert_float_equal(v[1], 1.0, TOL);
    assert_float_equal(v[2], 0.0, TOL);
}

/* q(a) * q(b) about one axis equals q(a + b), and small angles use the
 * series branch without a jump at its threshold. */
static void test_quat_composition_about_one_axis(void **state)
{
    const double angles[] = {1e-7, 9.99e-4, 1.001e-3, 0.3, 2.5};
    size_t k;
    (void)state;
    for (k = 0; k < sizeof angles / sizeof angles[0]; k++) {
        sc_real_t pa[3] = {0, (sc_real_t)angles[k], 0};
        sc_real_t p2[3] = {0, (sc_real_t)(2.0 * angles[k]), 0};
        sc_real_t qa[4], q2[4], qq[4];
        int i;
        sc_quat_from_rotvec(pa, qa);
        sc_quat_from_rotvec(p2, q2);
        sc_quat_mul(qa, qa, qq);
        for (i = 0; i < 4; i++) {
            assert_float_equal(qq[i], q2[i], 4 * TOL);
        }
        assert_float_equal(qa[0], cos(angles[k] / 2), TOL);
    }
}

static void test_normalize_rejects_zero_and_nan(void **state)
{
    sc_real_t z[4] = {0, 0, 0, 0};
    sc_real_t n[4] = {1, 0, 0, 0};
    sc_real_t q[4] = {2, 0, 0, 0};
    (void)state;
    n[2] = (sc_real_t)NAN;
    assert_int_equal(sc_quat_normalize(z), SC_E_NAN);
    assert_int_equal(sc_quat_normalize(n), SC_E_NAN);
    assert_int_equal(sc_quat_normalize(q), SC_OK);
    assert_float_equal(q[0], 1.0, TOL);
}

static void test_isfinite(void **state)
{
    (void)state;
    assert_true(sc_isfinite(SC_R(1.0)));
    assert_false(sc_isfinite((sc_real_t)NAN));
    assert_false(sc_isfinite((sc_real_t)INFINITY));
    assert_false(sc_isfinite((sc_real_t)-INFINITY));
}

/* The CRC-32 of checkpoints and stored records is the zlib one, chainable. */
static void test_crc32_known_answer_and_chaining(void **state)
{
    const uint8_t s[] = "123456789";
    (void)state;
    assert_int_equal(~sc_crc32_update(0xFFFFFFFFu, s, 9), 0xCBF43926u);
    assert_int_equal(~sc_crc32_update(sc_crc32_update(0xFFFFFFFFu, s, 4), s + 4, 5), 0xCBF43926u);
    assert_int_equal(~sc_crc32_update(0xFFFFFFFFu, s, 0), 0u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cross_is_right_handed),
        cmocka_unit_test(test_skew_matches_cross),
        cmocka_unit_test(test_quat_rotvec_dcm_agree),
        cmocka_unit_test(test_quat_composition_about_one_axis),
        cmocka_unit_test(test_normalize_rejects_zero_and_nan),
        cmocka_unit_test(test_isfinite),
        cmocka_unit_test(test_crc32_known_answer_and_chaining),
    };
    return cmocka_run_group_tests_name("math", tests, NULL, NULL);
}

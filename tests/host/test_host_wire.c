/* test_host_wire.c - the LCM types of INTERFACES.md: encode/decode round
 * trips of every message, and the wire check (port/host/sch_msgs.h) that
 * refuses truncated, foreign, oversized and unterminated data before the
 * generated decoders see it. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "sch_channels.h"
#include "sch_msgs.h"
#include "selfcal_imu_config_t.h"
#include "selfcal_imu_raw_t.h"
#include "selfcal_temperature_t.h"
#include "selfcal_turntable_t.h"
#include "selfcal_params_t.h"
#include "selfcal_control_t.h"

#define BUF 65536
static uint8_t g_buf[BUF];

/* xorshift64*: reproducible random contents */
static uint64_t g_rng = 0x9E3779B97F4A7C15ull;
static uint64_t rnd(void)
{
    g_rng ^= g_rng >> 12;
    g_rng ^= g_rng << 25;
    g_rng ^= g_rng >> 27;
    return g_rng * 2685821657736338717ull;
}
static int32_t rnd_i32(void)
{
    return (int32_t)(uint32_t)rnd();
}
static double rnd_double(void)
{
    return ((double)(rnd() >> 11) / 9007199254740992.0 - 0.5) * pow(10.0, (double)(rnd() % 40) - 20.0);
}
static void rnd_string(char *s, int maxlen)
{
    const int n = (int)(rnd() % (uint64_t)maxlen);
    int i;
    for (i = 0; i < n; i++) {
        s[i] = (char)(32 + rnd() % 95);
    }
    s[n] = 0;
}
static int same_double(double a, double b)
{
    return memcmp(&a, &b, sizeof a) == 0; /* bit-exact, NaN included */
}

/* Every encoding passes the wire check, and no shorter prefix does. */
static void check_encoding(sch_type_t t, int len)
{
    int k;
    assert_true(len >= 8);
    assert_int_equal(sch_msg_check(t, g_buf, len), SCH_WIRE_OK);
    for (k = 0; k < len; k++) {
        assert_int_equal(sch_msg_check(t, g_buf, k), SCH_WIRE_TRUNCATED);
    }
}

static void test_imu_raw_round_trip(void **state)
{
    int it, i;
    (void)state;
    for (it = 0; it < 200; it++) {
        selfcal_imu_raw_t a, b;
        int len;
        a.utime = (int64_t)rnd();
        a.unit_id = it == 0 ? INT32_MIN : rnd_i32();
        a.seq = it == 0 ? INT32_MAX : rnd_i32();
        for (i = 0; i < 3; i++) {
            a.dtheta[i] = rnd_i32();
            a.dv[i] = rnd_i32();
        }
        a.status = rnd_i32();
        len = selfcal_imu_raw_t_encode(g_buf, 0, BUF, &a);
        assert_int_equal(len, selfcal_imu_raw_t_encoded_size(&a));
        check_encoding(SCH_T_IMU_RAW, len);
        assert_int_equal(selfcal_imu_raw_t_decode(g_buf, 0, len, &b), len);
        assert_true(a.utime == b.utime);
        assert_int_equal(a.unit_id, b.unit_id);
        assert_int_equal(a.seq, b.seq);
        assert_memory_equal(a.dtheta, b.dtheta, sizeof a.dtheta);
        assert_memory_equal(a.dv, b.dv, sizeof a.dv);
        assert_int_equal(a.status, b.status);
        /* the generated decoder of a fixed-size type refuses truncations too */
        assert_true(selfcal_imu_raw_t_decode(g_buf, 0, len - 1, &b) < 0);
    }
}

static void test_temperature_round_trip(void **state)
{
    int it, i;
    (void)state;
    for (it = 0; it < 200; it++) {
        selfcal_temperature_t a, b;
        int len;
        a.utime = (int64_t)rnd();
        a.unit_id = rnd_i32();
        a.seq = rnd_i32();
        for (i = 0; i < 3; i++) {
            a.accel[i] = (int16_t)rnd();
            a.gyro[i] = (int16_t)(it == 0 ? INT16_MIN : (int16_t)rnd());
        }
        a.status = rnd_i32() & 0x3f;
        len = selfcal_temperature_t_encode(g_buf, 0, BUF, &a);
        check_encoding(SCH_T_TEMPERATURE, len);
        assert_int_equal(selfcal_temperature_t_decode(g_buf, 0, len, &b), len);
        assert_true(a.utime == b.utime);
        assert_int_equal(a.unit_id, b.unit_id);
        assert_int_equal(a.seq, b.seq);
        assert_memory_equal(a.accel, b.accel, sizeof a.accel);
        assert_memory_equal(a.gyro, b.gyro, sizeof a.gyro);
        assert_int_equal(a.status, b.status);
        assert_true(selfcal_temperature_t_decode(g_buf, 0, len - 1, &b) < 0);
    }
}

static void test_imu_config_round_trip(void **state)
{
    static char name[200];
    int it;
    (void)state;
    for (it = 0; it < 200; it++) {
        selfcal_imu_config_t a, b;
        int len;
        a.utime = (int64_t)rnd();
        a.unit_id = rnd_i32();
        a.sample_rate_hz = rnd_double();
        a.dtheta_lsb = it == 0 ? NAN : rnd_double();
        a.dv_lsb = it == 0 ? INFINITY : rnd_double();
        a.temp_lsb = rnd_double();
        a.latitude = rnd_double();
        a.gravity = rnd_double();
        rnd_string(name, (int)sizeof name);
        a.name = name;
        len = selfcal_imu_config_t_encode(g_buf, 0, BUF, &a);
        check_encoding(SCH_T_IMU_CONFIG, len);
        assert_int_equal(selfcal_imu_config_t_decode(g_buf, 0, len, &b), len);
        assert_true(a.utime == b.utime);
        assert_int_equal(a.unit_id, b.unit_id);
        assert_true(same_double(a.sample_rate_hz, b.sample_rate_hz));
        assert_true(same_double(a.dtheta_lsb, b.dtheta_lsb));
        assert_true(same_double(a.dv_lsb, b.dv_lsb));
        assert_true(same_double(a.temp_lsb, b.temp_lsb));
        assert_true(same_double(a.latitude, b.latitude));
        assert_true(same_double(a.gravity, b.gravity));
        assert_string_equal(a.name, b.name);
        selfcal_imu_config_t_decode_cleanup(&b);
    }
}

static void test_turntable_round_trip(void **state)
{
    int it, i;
    (void)state;
    for (it = 0; it < 200; it++) {
        selfcal_turntable_t a, b;
        double angle[SCH_MAX_AXES], rate[SCH_MAX_AXES];
        char phase[40];
        int len;
        a.utime = (int64_t)rnd();
        a.seq = rnd_i32();
        a.naxes = (int8_t)(it % (SCH_MAX_AXES + 1));
        for (i = 0; i < a.naxes; i++) {
            angle[i] = rnd_double();
            rate[i] = rnd_double();
        }
        a.angle = angle;
        a.rate = rate;
        rnd_string(phase, (int)sizeof phase);
        a.phase = phase;
        len = selfcal_turntable_t_encode(g_buf, 0, BUF, &a);
        check_encoding(SCH_T_TURNTABLE, len);
        assert_int_equal(selfcal_turntable_t_decode(g_buf, 0, len, &b), len);
        assert_true(a.utime == b.utime);
        assert_int_equal(a.seq, b.seq);
        assert_int_equal(a.naxes, b.naxes);
        for (i = 0; i < a.naxes; i++) {
            assert_true(same_double(a.angle[i], b.angle[i]));
            assert_true(same_double(a.rate[i], b.rate[i]));
        }
        assert_string_equal(a.phase, b.phase);
        selfcal_turntable_t_decode_cleanup(&b);
    }
}

static void test_params_round_trip(void **state)
{
    static char names[SCH_MAX_PARAMS][32];
    static char *np[SCH_MAX_PARAMS];
    static double v[SCH_MAX_PARAMS], s[SCH_MAX_PARAMS];
    int it, i;
    (void)state;
    for (it = 0; it < 100; it++) {
        selfcal_params_t a, b;
        int len;
        a.utime = (int64_t)rnd();
        a.unit_id = rnd_i32();
        a.t_ref = rnd_double();
        a.n = it == 0 ? 0 : (it == 1 ? SCH_MAX_PARAMS : (int32_t)(rnd() % 60));
        for (i = 0; i < a.n; i++) {
            rnd_string(names[i], (int)sizeof names[i]);
            np[i] = names[i];
            v[i] = rnd_double();
            s[i] = fabs(rnd_double());
        }
        a.names = np;
        a.values = v;
        a.sigmas = s;
        len = selfcal_params_t_encode(g_buf, 0, BUF, &a);
        check_encoding(SCH_T_PARAMS, len);
        assert_int_equal(selfcal_params_t_decode(g_buf, 0, len, &b), len);
        assert_true(a.utime == b.utime);
        assert_int_equal(a.unit_id, b.unit_id);
        assert_true(same_double(a.t_ref, b.t_ref));
        assert_int_equal(a.n, b.n);
        for (i = 0; i < a.n; i++) {
            assert_string_equal(a.names[i], b.names[i]);
            assert_true(same_double(a.values[i], b.values[i]));
            assert_true(same_double(a.sigmas[i], b.sigmas[i]));
        }
        selfcal_params_t_decode_cleanup(&b);
    }
}

static void test_control_round_trip(void **state)
{
    static const char *const cmds[] = {"start", "end", "", "something else"};
    int it;
    (void)state;
    for (it = 0; it < 4; it++) {
        selfcal_control_t a, b;
        int len;
        a.utime = (int64_t)rnd();
        a.unit_id = it == 0 ? -1 : rnd_i32();
        a.command = (char *)cmds[it];
        len = selfcal_control_t_encode(g_buf, 0, BUF, &a);
        check_encoding(SCH_T_CONTROL, len);
        assert_int_equal(selfcal_control_t_decode(g_buf, 0, len, &b), len);
        assert_true(a.utime == b.utime);
        assert_int_equal(a.unit_id, b.unit_id);
        assert_string_equal(a.command, b.command);
        selfcal_control_t_decode_cleanup(&b);
    }
}

/* Each type's fingerprint is its own: a message of one type on another
 * type's channel (a foreign message), or with a damaged fingerprint, is
 * refused. */
static void test_fingerprints_tell_types_apart(void **state)
{
    selfcal_imu_raw_t m;
    int a, b, len, k;
    (void)state;
    for (a = 0; a < SCH_T_COUNT; a++) {
        assert_true(sch_msg_fingerprint((sch_type_t)a) != 0);
        assert_true(sch_msg_layout((sch_type_t)a)->n_fields <= 16);
        for (b = 0; b < a; b++) {
            assert_true(sch_msg_fingerprint((sch_type_t)a) != sch_msg_fingerprint((sch_type_t)b));
        }
    }
    memset(&m, 0, sizeof m);
    len = selfcal_imu_raw_t_encode(g_buf, 0, BUF, &m);
    for (b = 0; b < SCH_T_COUNT; b++) {
        if (b != SCH_T_IMU_RAW) {
            assert_int_equal(sch_msg_check((sch_type_t)b, g_buf, len), SCH_WIRE_FINGERPRINT);
        }
    }
    for (k = 0; k < 8; k++) {
        g_buf[k] ^= 0x10;
        assert_int_equal(sch_msg_check(SCH_T_IMU_RAW, g_buf, len), SCH_WIRE_FINGERPRINT);
        assert_true(selfcal_imu_raw_t_decode(g_buf, 0, len, &m) < 0);
        g_buf[k] ^= 0x10;
    }
    assert_int_equal(sch_msg_check(SCH_T_IMU_RAW, g_buf, len), SCH_WIRE_OK);
    g_buf[len] = 0;
    assert_int_equal(sch_msg_check(SCH_T_IMU_RAW, g_buf, len + 1), SCH_WIRE_TRAILING);
}

static void put_be32(uint8_t *p, int32_t v)
{
    const uint32_t u = (uint32_t)v;
    p[0] = (uint8_t)(u >> 24);
    p[1] = (uint8_t)(u >> 16);
    p[2] = (uint8_t)(u >> 8);
    p[3] = (uint8_t)u;
}

/* Sizes the generated decoders would pass to malloc unchecked. */
static void test_bad_sizes_refused(void **state)
{
    static const int32_t bad_n[] = {-1, SCH_MAX_PARAMS + 1, INT32_MAX, INT32_MIN};
    char *names[1] = {(char *)"acc.bias.x"};
    double v = 1.0, s = 0.0, ang = 0.0, rate = 0.0;
    selfcal_params_t p;
    selfcal_turntable_t tt;
    int len, k;
    (void)state;
    memset(&p, 0, sizeof p);
    p.n = 1;
    p.names = names;
    p.values = &v;
    p.sigmas = &s;
    len = selfcal_params_t_encode(g_buf, 0, BUF, &p);
    assert_int_equal(sch_msg_check(SCH_T_PARAMS, g_buf, len), SCH_WIRE_OK);
    for (k = 0; k < 4; k++) {
        put_be32(g_buf + 28, bad_n[k]); /* n: after fingerprint, utime, unit_id, t_ref */
        assert_int_equal(sch_msg_check(SCH_T_PARAMS, g_buf, len), SCH_WIRE_BAD_SIZE);
    }
    put_be32(g_buf + 28, 2); /* plausible: the 2nd name's length is then a double's bytes */
    assert_int_equal(sch_msg_check(SCH_T_PARAMS, g_buf, len), SCH_WIRE_BAD_STRING);
    memset(&tt, 0, sizeof tt);
    tt.naxes = 1;
    tt.angle = &ang;
    tt.rate = &rate;
    tt.phase = (char *)"static";
    len = selfcal_turntable_t_encode(g_buf, 0, BUF, &tt);
    assert_int_equal(sch_msg_check(SCH_T_TURNTABLE, g_buf, len), SCH_WIRE_OK);
    g_buf[20] = 0xFF; /* naxes = -1 */
    assert_int_equal(sch_msg_check(SCH_T_TURNTABLE, g_buf, len), SCH_WIRE_BAD_SIZE);
    g_buf[20] = SCH_MAX_AXES + 1;
    assert_int_equal(sch_msg_check(SCH_T_TURNTABLE, g_buf, len), SCH_WIRE_BAD_SIZE);
}

/* Strings the generated decoders would leave unterminated. */
static void test_bad_strings_refused(void **state)
{
    selfcal_control_t c;
    int len;
    (void)state;
    memset(&c, 0, sizeof c);
    c.command = (char *)"end";
    len = selfcal_control_t_encode(g_buf, 0, BUF, &c); /* 8 + 8 + 4 + (4 + 4) */
    assert_int_equal(len, 28);
    assert_int_equal(sch_msg_check(SCH_T_CONTROL, g_buf, len), SCH_WIRE_OK);
    g_buf[27] = 'x'; /* no NUL */
    assert_int_equal(sch_msg_check(SCH_T_CONTROL, g_buf, len), SCH_WIRE_BAD_STRING);
    g_buf[27] = 0;
    put_be32(g_buf + 20, 0); /* length 0: not even the NUL */
    assert_int_equal(sch_msg_check(SCH_T_CONTROL, g_buf, 24), SCH_WIRE_BAD_STRING);
    put_be32(g_buf + 20, -4);
    assert_int_equal(sch_msg_check(SCH_T_CONTROL, g_buf, len), SCH_WIRE_BAD_STRING);
    put_be32(g_buf + 20, SCH_MAX_STRING + 1);
    assert_int_equal(sch_msg_check(SCH_T_CONTROL, g_buf, len), SCH_WIRE_BAD_STRING);
    put_be32(g_buf + 20, 100); /* longer than the data */
    assert_int_equal(sch_msg_check(SCH_T_CONTROL, g_buf, len), SCH_WIRE_TRUNCATED);
    assert_string_equal(sch_wire_status_str(SCH_WIRE_BAD_STRING), "bad string");
}

/* Random bytes never pass as a message (fingerprint), and never crash. */
static void test_random_bytes_refused(void **state)
{
    int it, t, k;
    (void)state;
    for (it = 0; it < 2000; it++) {
        const int len = (int)(rnd() % 200);
        for (k = 0; k < len; k++) {
            g_buf[k] = (uint8_t)rnd();
        }
        for (t = 0; t < SCH_T_COUNT; t++) {
            assert_int_not_equal(sch_msg_check((sch_type_t)t, g_buf, len), SCH_WIRE_OK);
        }
    }
}

static void test_channel_names_of_the_contract(void **state)
{
    (void)state;
    assert_string_equal(SCH_CH_IMU_CONFIG, "SELFCAL_IMU_CONFIG");
    assert_string_equal(SCH_CH_IMU_RAW, "SELFCAL_IMU_RAW");
    assert_string_equal(SCH_CH_TEMPERATURE, "SELFCAL_TEMPERATURE");
    assert_string_equal(SCH_CH_TURNTABLE, "SELFCAL_TURNTABLE");
    assert_string_equal(SCH_CH_TRUTH, "SELFCAL_TRUTH");
    assert_string_equal(SCH_CH_ESTIMATE, "SELFCAL_ESTIMATE");
    assert_string_equal(SCH_CH_CONTROL, "SELFCAL_CONTROL");
    assert_string_equal(sch_msg_name(SCH_T_PARAMS), "params_t");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_imu_raw_round_trip),
        cmocka_unit_test(test_temperature_round_trip),
        cmocka_unit_test(test_imu_config_round_trip),
        cmocka_unit_test(test_turntable_round_trip),
        cmocka_unit_test(test_params_round_trip),
        cmocka_unit_test(test_control_round_trip),
        cmocka_unit_test(test_fingerprints_tell_types_apart),
        cmocka_unit_test(test_bad_sizes_refused),
        cmocka_unit_test(test_bad_strings_refused),
        cmocka_unit_test(test_random_bytes_refused),
        cmocka_unit_test(test_channel_names_of_the_contract),
    };
    return cmocka_run_group_tests_name("host: LCM messages and wire check", tests, NULL, NULL);
}

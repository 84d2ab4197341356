/* test_host_import.c - sc_import (tools/import): a user's recording -> an
 * LCM log that host_sim --log reads.
 *
 * - its pieces directly (imp_core, imp_opts): units and LSBs with units,
 *   the quantiser's carried remainder (no drift over 1e6 samples, where
 *   plain rounding drifts by hundreds of LSBs), its clamp, splitting lines,
 *   columns by name and by index, every option's range check;
 * - the program: what it writes, decoded back from the log (counts times
 *   LSB = rate times time, the imu_config_t fields, seq, utime, temperature
 *   counts, raw counts requantised or passed through), the same log from
 *   names or indices, from CSV or blank-separated text, from time stamps in
 *   s or ms; each bad input as a file:line error (no log left behind) and,
 *   with --skip-bad, counted, skipped and seen by host_sim as lost samples;
 *   /dev/zero and over-long input end at once;
 * - host_sim --log on its output (samples, no loss, the stream's LSBs in
 *   the JSON), and the Ferraris recording of tests/fixtures (10,376 samples
 *   at 102.4 Hz) through host_sim --grade mems to its end. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <math.h>
#include <string.h>
#include <time.h>
#include "ht_util.h"
#include "imp_core.h"
#include "imp_opts.h"
#include "sch_channels.h"
#include "sch_logread.h"
#include "selfcal_control_t.h"
#include "selfcal_imu_config_t.h"
#include "selfcal_imu_raw_t.h"
#include "selfcal_temperature_t.h"

#ifndef IMP_FIXTURE_DIR
#error "IMP_FIXTURE_DIR: tests/fixtures/imucal-ferraris, absolute (set by tools/import/import.mk)"
#endif
#define HT_IMPORT HOST_BIN_DIR "/sc_import"
#ifndef IMP_TOOLS_DIR
#error "IMP_TOOLS_DIR: tools/import, absolute (set by tools/import/import.mk)"
#endif
#define FERRARIS IMP_FIXTURE_DIR "/example_ferraris_session.csv"

/* ---- pieces ----------------------------------------------------------------- */

static void test_units_and_lsbs(void **state)
{
    imp_unit_t u;
    double v;
    (void)state;
    assert_int_equal(imp_unit_parse("deg/s", IMP_GYRO, 0, &u), 0);
    assert_int_equal(u, IMP_U_DEGS);
    assert_int_equal(imp_unit_parse("rad/s", IMP_GYRO, 0, &u), 0);
    assert_int_equal(u, IMP_U_RADS);
    assert_int_equal(imp_unit_parse("m/s^2", IMP_ACC, 0, &u), 0);
    assert_int_equal(u, IMP_U_MS2);
    assert_int_equal(imp_unit_parse("g", IMP_ACC, 0, &u), 0);
    assert_int_equal(u, IMP_U_G);
    assert_int_equal(imp_unit_parse("counts", IMP_ACC, 1, &u), 0);
    assert_int_equal(u, IMP_U_COUNTS);
    /* a unit of the other sensor, counts where they are not allowed, junk */
    assert_int_equal(imp_unit_parse("g", IMP_GYRO, 1, &u), -1);
    assert_int_equal(imp_unit_parse("deg/s", IMP_ACC, 1, &u), -1);
    assert_int_equal(imp_unit_parse("counts", IMP_GYRO, 0, &u), -1);
    assert_int_equal(imp_unit_parse("DEG/S", IMP_GYRO, 1, &u), -1);
    assert_int_equal(imp_unit_parse("", IMP_GYRO, 1, &u), -1);
    assert_float_equal(imp_unit_si(IMP_U_DEGS, 9.81), IMP_PI / 180.0, 1e-18);
    assert_float_equal(imp_unit_si(IMP_U_RADS, 9.81), 1.0, 0.0);
    assert_float_equal(imp_unit_si(IMP_U_G, 9.80665), 9.80665, 0.0);
    assert_float_equal(imp_unit_si(IMP_U_MS2, 9.81), 1.0, 0.0);
    /* LSBs with their unit glued on */
    assert_int_equal(imp_lsb_parse("0.06103515625deg/s", IMP_GYRO, 9.81, &v), 0);
    assert_float_equal(v, 0.06103515625 * IMP_PI / 180.0, 1e-18);
    assert_int_equal(imp_lsb_parse("1e-3rad/s", IMP_GYRO, 9.81, &v), 0);
    assert_float_equal(v, 1e-3, 1e-18);
    assert_int_equal(imp_lsb_parse("4.8828125e-4g", IMP_ACC, 9.80665, &v), 0);
    assert_float_equal(v, 4.8828125e-4 * 9.80665, 1e-18);
    assert_int_equal(imp_lsb_parse("0.0048m/s^2", IMP_ACC, 9.81, &v), 0);
    assert_float_equal(v, 0.0048, 1e-18);
    assert_int_equal(imp_lsb_parse("0.06", IMP_GYRO, 9.81, &v), -1);          /* no unit */
    assert_int_equal(imp_lsb_parse("0.06 deg/s", IMP_GYRO, 9.81, &v), -1);    /* a blank */
    assert_int_equal(imp_lsb_parse("0.06m/s^2", IMP_GYRO, 9.81, &v), -1);     /* wrong sensor */
    assert_int_equal(imp_lsb_parse("-0.06deg/s", IMP_GYRO, 9.81, &v), -1);    /* not > 0 */
    assert_int_equal(imp_lsb_parse("0deg/s", IMP_GYRO, 9.81, &v), -1);
    assert_int_equal(imp_lsb_parse("nandeg/s", IMP_GYRO, 9.81, &v), -1);
    assert_int_equal(imp_lsb_parse("infg", IMP_ACC, 9.81, &v), -1);
    assert_int_equal(imp_lsb_parse("deg/s", IMP_GYRO, 9.81, &v), -1);
    /* counts: (value - zero) * lsb */
    {
        const imp_conv_t c = {IMP_U_COUNTS, 0.5, 10.0};
        assert_float_equal(imp_to_si(&c, 16.0), 3.0, 0.0);
    }
    /* numbers: finite only */
    assert_int_equal(imp_number("1.5e3", &v), 0);
    assert_float_equal(v, 1500.0, 0.0);
    assert_int_equal(imp_number(" 1", &v), 0); /* strtod skips leading blanks */
    assert_int_equal(imp_number("1 ", &v), -1);
    assert_int_equal(imp_number("", &v), -1);
    assert_int_equal(imp_number("x", &v), -1);
    assert_int_equal(imp_number("1,5", &v), -1);
    assert_int_equal(imp_number("nan", &v), -2);
    assert_int_equal(imp_number("-inf", &v), -2);
    assert_int_equal(imp_number("1e999", &v), -2);
    /* normal gravity: 9.7803 at the equator, 9.8322 at the poles */
    assert_float_equal(imp_normal_gravity(0.0), 9.7803253359, 1e-9);
    assert_float_equal(imp_normal_gravity(IMP_PI / 2), 9.8321849378, 1e-7);
}

/* Sum of counts times LSB against the integral, over 1e6 samples of a rate
 * that varies (and is never a whole number of LSBs per sample). */
static void test_quantiser_carries_remainder_no_drift(void **state)
{
    const long N = 1000000;
    const double lsb = 1e-8, dt = 1.0 / 102.4;
    imp_quant_t q = {lsb, 0.0};
    long double integral = 0.0L;
    long long counts = 0, naive = 0;
    double worst = 0.0;
    long k;
    int sat = 0;
    (void)state;
    for (k = 0; k < N; k++) {
        const double w = 0.0123456789 + 0.3 * sin(1e-3 * (double)k) + 1e-9 * (double)(k % 7);
        const double x = w * dt;
        integral += (long double)x;
        counts += imp_quant(&q, x, &sat);
        naive += (long long)floor(x / lsb + 0.5);
        if ((k & 1023) == 0 || k == N - 1) {
            const double e = fabs((double)((long double)counts * lsb - integral)) / lsb;
            worst = fmax(worst, e);
        }
        assert_true(fabs(q.rem) <= 0.5 + 1e-9);
    }
    assert_int_equal(sat, 0);
    printf("    1e6 samples: |sum(counts) * lsb - integral| at most %.3f LSB (plain rounding: "
           "%.0f LSB at the end)\n",
           worst, fabs((double)((long double)naive * lsb - integral)) / lsb);
    assert_true(worst <= 1.0);
    /* plain rounding random-walks here (the rate is not a whole number of LSBs) */
    assert_true(fabs((double)((long double)naive * lsb - integral)) / lsb > 10.0);
    /* and at a constant rate drifts linearly: 0.3 LSB per sample */
    {
        imp_quant_t c = {lsb, 0.0};
        const double x = 1.2345678e-4 * (1.0 + 0.3e-8 / 1.2345678e-4); /* 12345.978 LSB */
        long long cc = 0, cn = 0;
        for (k = 0; k < N; k++) {
            cc += imp_quant(&c, x, &sat);
            cn += (long long)floor(x / lsb + 0.5);
        }
        printf("    constant rate, 1e6 samples: carried %.3f LSB, plain rounding %.0f LSB\n",
               fabs((double)cc - (double)N * (x / lsb)), fabs((double)cn - (double)N * (x / lsb)));
        assert_true(fabs((double)cc - (double)N * (x / lsb)) <= 1.0);
        assert_true(fabs((double)cn - (double)N * (x / lsb)) > 1e4);
    }
    /* a negative rate the same */
    {
        imp_quant_t r = {1e-7, 0.0};
        long double in = 0.0L;
        long long c = 0;
        for (k = 0; k < 100000; k++) {
            const double x = -1.23456789e-5 * (1.0 + 0.1 * cos(0.01 * (double)k));
            in += (long double)x;
            c += imp_quant(&r, x, &sat);
        }
        assert_true(fabs((double)((long double)c * 1e-7 - in)) <= 1e-7);
    }
}

static void test_quantiser_clamps_beyond_int32(void **state)
{
    imp_quant_t q = {1e-8, 0.3};
    int sat = 0;
    (void)state;
    assert_int_equal(imp_quant(&q, 30.0, &sat), INT32_MAX); /* 3e9 counts */
    assert_int_equal(sat, 1);
    assert_true(q.rem == 0.0);
    sat = 0;
    assert_int_equal(imp_quant(&q, -30.0, &sat), -INT32_MAX);
    assert_int_equal(sat, 1);
    sat = 0;
    assert_int_equal(imp_quant(&q, NAN, &sat), -INT32_MAX);
    assert_int_equal(sat, 1);
    /* the defaults fit 2000 deg/s and 16 g over two periods at any rate */
    {
        const double rates[] = {1.0, 1.5, 10.0, 102.4, 1000.0, 100000.0};
        size_t i;
        for (i = 0; i < sizeof rates / sizeof rates[0]; i++) {
            const double r = rates[i];
            assert_true(2000.0 * IMP_DEG * 2.0 / r / imp_default_dtheta_lsb(r) < 2147483647.0);
            assert_true(16.0 * IMP_G0 * 2.0 / r / imp_default_dv_lsb(r) < 2147483647.0);
        }
        assert_float_equal(imp_default_dtheta_lsb(102.4), 1e-8, 0.0);
        assert_float_equal(imp_default_dv_lsb(102.4), 1e-7, 0.0);
        assert_float_equal(imp_default_dtheta_lsb(1.0), 1e-7, 1e-20);
    }
}

static void test_split_and_columns(void **state)
{
    char line[256], *f[8];
    char *names[8];
    int n;
    (void)state;
    strcpy(line, " t , \"gyr x\",gyr_y ,,acc\r");
    n = imp_split(line, 1, f, 8);
    assert_int_equal(n, 5);
    assert_string_equal(f[0], "t");
    assert_string_equal(f[1], "gyr x");
    assert_string_equal(f[2], "gyr_y");
    assert_string_equal(f[3], "");
    assert_string_equal(f[4], "acc");
    strcpy(line, "  1.0\t2  3 \t 4\r");
    n = imp_split(line, 0, f, 8);
    assert_int_equal(n, 4);
    assert_string_equal(f[0], "1.0");
    assert_string_equal(f[3], "4");
    strcpy(line, "1,2,3,4,5,6,7,8,9");
    assert_int_equal(imp_split(line, 1, f, 8), 9); /* more than max */
    strcpy(line, "   ");
    assert_int_equal(imp_split(line, 0, f, 8), 0);
    /* columns: a name, a 1-based index, missing, out of range, no header */
    names[0] = "n_samples";
    names[1] = "gyr_x";
    names[2] = "12";
    assert_int_equal(imp_column("gyr_x", names, 3, 1024), 1);
    assert_int_equal(imp_column("1", names, 3, 1024), 0);
    assert_int_equal(imp_column("7", names, 3, 1024), 6); /* checked against the rows */
    assert_int_equal(imp_column("acc_x", names, 3, 1024), -1);
    assert_int_equal(imp_column("0", names, 3, 1024), -2);
    assert_int_equal(imp_column("1025", names, 3, 1024), -2);
    assert_int_equal(imp_column("99999999999999999999", names, 3, 1024), -2);
    assert_int_equal(imp_column("gyr_x", NULL, 0, 1024), -2);
    assert_int_equal(imp_column("", names, 3, 1024), -1);
    {
        char buf[64], *it[3];
        assert_int_equal(imp_list("a,b,c", buf, sizeof buf, it, 3), 0);
        assert_string_equal(it[2], "c");
        assert_int_equal(imp_list("a,b", buf, sizeof buf, it, 3), -1);
        assert_int_equal(imp_list("a,b,c,d", buf, sizeof buf, it, 3), -1);
        assert_int_equal(imp_list("a,,c", buf, sizeof buf, it, 3), -1);
    }
}

/* imp_opts_parse on a command line given as one string. */
static int parse(const char *cmd, imp_opts_t *o, char *err, size_t n)
{
    static char buf[1024];
    char *argv[64];
    int argc = 0;
    char *s;
    snprintf(buf, sizeof buf, "sc_import in.csv out.lcmlog --gyro 1,2,3 --acc 4,5,6 %s", cmd);
    for (s = strtok(buf, " "); s != NULL && argc < 63; s = strtok(NULL, " ")) {
        argv[argc++] = s;
    }
    argv[argc] = NULL;
    imp_opts_default(o);
    err[0] = 0;
    return imp_opts_parse(argc, argv, o, err, n);
}

static void test_options_range_checked(void **state)
{
    /* each refused with a message naming the option */
    static const struct {
        const char *cmd, *word;
    } bad[] = {
        {"", "--rate"}, /* neither --rate nor --time */
        {"--rate 0.5", "--rate"},
        {"--rate 100001", "--rate"},
        {"--rate nan", "--rate"},
        {"--rate 100Hz", "--rate"},
        {"--rate 100 --gyro-unit rpm", "--gyro-unit"},
        {"--rate 100 --acc-unit deg/s", "--acc-unit"},
        {"--rate 100 --gyro-unit counts", "--gyro-lsb"},
        {"--rate 100 --gyro-lsb 0.06deg/s", "--gyro-lsb"},
        {"--rate 100 --gyro-unit counts --gyro-lsb 2rad/s", "--gyro-lsb"},
        {"--rate 100 --acc-unit counts --acc-lsb 0.001", "--acc-lsb"},
        {"--rate 100 --acc-unit counts --acc-lsb 11m/s^2", "--acc-lsb"},
        {"--rate 100 --gyro-zero 5", "zero"},
        {"--rate 100 --acc-unit counts --acc-lsb 1e-3g --acc-zero 2e9", "--acc-zero"},
        {"--rate 100 --g 10.5", "--g"},
        {"--rate 100 --dtheta-lsb 0", "--dtheta-lsb"},
        {"--rate 100 --dtheta-lsb 0.1", "--dtheta-lsb"},
        {"--rate 100 --dv-lsb 1e-13", "--dv-lsb"},
        {"--rate 100 --temp-lsb 2", "--temp-lsb"},
        {"--rate 100 --temp-rate 0", "--temp-rate"},
        {"--rate 100 --unit-id -1", "--unit-id"},
        {"--rate 100 --unit-id 2147483648", "--unit-id"},
        {"--rate 100 --unit-id 1.5", "--unit-id"},
        {"--rate 100 --latitude 91", "--latitude"},
        {"--rate 100 --gravity 9.5", "--gravity"},
        {"--rate 100 --gravity 1e400", "--gravity"},
        {"--rate 100 --utime0 -1", "--utime0"},
        {"--rate 100 --utime0 1.5", "--utime0"},
        {"--rate 100 --max-gap 1", "--max-gap"},
        {"--rate 100 --max-line 10", "--max-line"},
        {"--rate 100 --max-line 2000000", "--max-line"},
        {"--rate 100 --max-bytes 0", "--max-bytes"},
        {"--rate 100 --format tsv", "--format"},
        {"--rate 100 --header maybe", "--header"},
        {"--rate 100 --time-unit min", "--time-unit"},
        {"--rate 100 --passthrough", "--passthrough"},
        {"--time 7 --passthrough --gyro-unit counts --gyro-lsb 1e-3rad/s --acc-unit counts "
         "--acc-lsb 1e-3g",
         "--passthrough"},
        {"--rate 100 --passthrough --gyro-unit counts --gyro-lsb 1e-3rad/s --acc-unit counts "
         "--acc-lsb 1e-3g --dv-lsb 1e-6",
         "--passthrough"},
        {"--rate 100 --bogus 1", "--bogus"},
        {"--rate 100 extra.txt", "one input"},
        {"--rate", "--rate"},
    };
    imp_opts_t o;
    char err[512];
    size_t i;
    (void)state;
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        const int rc = parse(bad[i].cmd, &o, err, sizeof err);
        if (rc != -1 || strstr(err, bad[i].word) == NULL) {
            printf("    '%s': rc %d, '%s'\n", bad[i].cmd, rc, err);
        }
        assert_int_equal(rc, -1);
        assert_non_null(strstr(err, bad[i].word));
    }
    /* good ones, and what they mean */
    assert_int_equal(parse("--rate 102.4 --gyro-unit deg/s --acc-unit g --latitude 49.6 "
                           "--unit-id 7 --name x --utime0 1000",
                           &o, err, sizeof err),
                     0);
    assert_float_equal(o.rate_hz, 102.4, 0.0);
    assert_int_equal(o.gyro_unit, IMP_U_DEGS);
    assert_int_equal(o.acc_unit, IMP_U_G);
    assert_float_equal(o.latitude_rad, 49.6 * IMP_DEG, 1e-15);
    assert_float_equal(o.gravity, imp_normal_gravity(49.6 * IMP_DEG), 0.0);
    assert_int_equal(o.unit_id, 7);
    assert_string_equal(o.name, "x");
    assert_int_equal(o.utime0, 1000);
    assert_int_equal(parse("--rate 100 --acc-unit counts --acc-lsb 1e-3g --g 9.81 --acc-zero -3",
                           &o, err, sizeof err),
                     0);
    assert_float_equal(o.acc_lsb_si, 1e-3 * 9.81, 1e-18); /* --g after --acc-lsb still counts */
    assert_float_equal(o.acc_zero, -3.0, 0.0);
    assert_int_equal(parse("--time 7 --time-unit ms", &o, err, sizeof err), 0);
    assert_float_equal(o.time_scale, 1e-3, 0.0);
    assert_string_equal(o.name, "sc_import in.csv");
    assert_int_equal(ht_sh("%s --help >/dev/null", HT_IMPORT), 0);
    assert_int_equal(ht_sh("%s --rate 0 >/dev/null 2>&1", HT_IMPORT), 2);
}

/* ---- the program -------------------------------------------------------------- */

/* What a log holds, decoded. */
typedef struct {
    long events, cfg, raw, temp, end, other, undecodable;
    int first_is_config, last_is_end;
    selfcal_imu_config_t c;      /* the first imu_config_t (name copied) */
    char name[256];
    long long sum_th[3], sum_dv[3];
    int32_t first_th[3], first_dv[3];
    int32_t first_seq, last_seq;
    long seq_gaps;               /* samples missing from seq */
    int64_t first_utime, last_utime, end_utime;
    long status_g, status_a;
    selfcal_temperature_t t;     /* the last temperature_t */
    int32_t first_tseq, last_tseq;
} logsum_t;

static void read_log(const char *path, logsum_t *s)
{
    sch_logread_t r;
    const char *last = "";
    memset(s, 0, sizeof *s);
    assert_int_equal(sch_logread_open(&r, path), 0);
    while (sch_logread_next(&r) == 1) {
        s->events++;
        if (strcmp(r.channel, SCH_CH_IMU_CONFIG) == 0) {
            selfcal_imu_config_t c;
            assert_true(selfcal_imu_config_t_decode(r.data, 0, r.datalen, &c) > 0);
            if (s->cfg == 0) {
                s->c = c;
                snprintf(s->name, sizeof s->name, "%s", c.name);
                s->c.name = s->name;
                s->first_is_config = s->events == 1;
            }
            s->cfg++;
            selfcal_imu_config_t_decode_cleanup(&c);
        } else if (strcmp(r.channel, SCH_CH_IMU_RAW) == 0) {
            selfcal_imu_raw_t m;
            int i;
            assert_true(selfcal_imu_raw_t_decode(r.data, 0, r.datalen, &m) > 0);
            if (s->raw == 0) {
                s->first_seq = m.seq;
                s->first_utime = m.utime;
                memcpy(s->first_th, m.dtheta, sizeof s->first_th);
                memcpy(s->first_dv, m.dv, sizeof s->first_dv);
            } else {
                assert_true(m.seq > s->last_seq);
                assert_true(m.utime > s->last_utime);
                s->seq_gaps += m.seq - s->last_seq - 1;
            }
            s->last_seq = m.seq;
            s->last_utime = m.utime;
            for (i = 0; i < 3; i++) {
                s->sum_th[i] += m.dtheta[i];
                s->sum_dv[i] += m.dv[i];
            }
            s->status_g += (m.status & 1) != 0;
            s->status_a += (m.status & 2) != 0;
            s->raw++;
        } else if (strcmp(r.channel, SCH_CH_TEMPERATURE) == 0) {
            assert_true(selfcal_temperature_t_decode(r.data, 0, r.datalen, &s->t) > 0);
            if (s->temp == 0) {
                s->first_tseq = s->t.seq;
            }
            s->last_tseq = s->t.seq;
            s->temp++;
        } else if (strcmp(r.channel, SCH_CH_CONTROL) == 0) {
            selfcal_control_t c;
            assert_true(selfcal_control_t_decode(r.data, 0, r.datalen, &c) > 0);
            assert_string_equal(c.command, "end");
            assert_int_equal(c.unit_id, -1);
            s->end_utime = c.utime;
            selfcal_control_t_decode_cleanup(&c);
            s->end++;
        } else {
            s->other++;
        }
        last = r.channel;
        s->last_is_end = strcmp(last, SCH_CH_CONTROL) == 0;
    }
    assert_int_equal(r.resyncs, 0);
    assert_int_equal(r.truncated, 0);
    sch_logread_close(&r);
}

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
}

/* ht_path(name) copied into buf (ht_path's own buffers are reused). */
static const char *keep(char *buf, size_t n, const char *name)
{
    snprintf(buf, n, "%s", ht_path(name));
    return buf;
}
#define KEEP(var, name) \
    char var##_buf[400]; \
    const char *var = keep(var##_buf, sizeof var##_buf, name)

/* sc_import IN OUT ARGS, stderr into imp.err; its exit status. */
static int import(const char *in, const char *out, const char *args)
{
    return ht_sh("%s %s %s %s 2>%s", HT_IMPORT, in, out, args, ht_path("imp.err"));
}

static int err_has(const char *needle)
{
    char *e = ht_slurp(ht_path("imp.err"), NULL);
    const int yes = e != NULL && strstr(e, needle) != NULL;
    if (!yes) {
        printf("    stderr lacks '%s':\n%s", needle, e != NULL ? e : "(none)\n");
    }
    free(e);
    return yes;
}

static int exists(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (f != NULL) {
        fclose(f);
    }
    return f != NULL;
}

/* N rows of constant rates at rate_hz: t,gx,gy,gz,ax,ay,az,temp in the
 * given units; returns the text (static). */
static const char *constant_csv(int n, double rate_hz, const double w[3], const double f[3],
                                double temp)
{
    static char buf[1 << 20];
    size_t len = 0;
    int k;
    len += (size_t)snprintf(buf + len, sizeof buf - len, "# a comment line\ntime,gx,gy,gz,ax,ay,az,temp\n");
    for (k = 0; k < n; k++) {
        len += (size_t)snprintf(buf + len, sizeof buf - len, "%.9f,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.3f\n",
                                (double)(k + 1) / rate_hz, w[0], w[1], w[2], f[0], f[1], f[2],
                                temp + 0.001 * k);
        assert_true(len < sizeof buf - 200);
    }
    return buf;
}

static void test_conversion_written_to_the_log(void **state)
{
    /* 10 s at 100 Hz of 10, -20, 30 deg/s and 0.1, -0.2, 1.0 g */
    const double w[3] = {10.0, -20.0, 30.0}, f[3] = {0.1, -0.2, 1.0};
    KEEP(in, "const.csv");
    KEEP(out, "const.lcmlog");
    logsum_t s;
    int i;
    (void)state;
    write_file(in, constant_csv(1000, 100.0, w, f, 25.0));
    assert_int_equal(import(in, out,
                            "--rate 100 --gyro gx,gy,gz --gyro-unit deg/s --acc ax,ay,az "
                            "--acc-unit g --g 9.80665 --temp temp --unit-id 5 --name bench "
                            "--latitude 49.6 --utime0 1000000"),
                     0);
    read_log(out, &s);
    assert_int_equal(s.raw, 1000);
    assert_int_equal(s.cfg, 11); /* the start, then every second of data: 1..10 s */
    assert_int_equal(s.end, 1);
    assert_true(s.first_is_config);
    assert_true(s.last_is_end);
    assert_int_equal(s.other, 0);
    /* imu_config_t */
    assert_int_equal(s.c.unit_id, 5);
    assert_string_equal(s.name, "bench");
    assert_float_equal(s.c.sample_rate_hz, 100.0, 0.0);
    assert_float_equal(s.c.dtheta_lsb, 1e-8, 0.0);
    assert_float_equal(s.c.dv_lsb, 1e-7, 0.0);
    assert_float_equal(s.c.temp_lsb, 1.0 / 256.0, 0.0);
    assert_float_equal(s.c.latitude, 49.6 * IMP_PI / 180.0, 1e-15);
    assert_float_equal(s.c.gravity, imp_normal_gravity(49.6 * IMP_PI / 180.0), 0.0);
    assert_int_equal(s.c.utime, 1000000);
    /* seq from 0, +1 per row; utime at the end of each interval */
    assert_int_equal(s.first_seq, 0);
    assert_int_equal(s.last_seq, 999);
    assert_int_equal(s.seq_gaps, 0);
    assert_int_equal(s.first_utime, 1010000);
    assert_int_equal(s.last_utime, 11000000);
    assert_int_equal(s.end_utime, 11000000);
    /* counts times LSB = rate times 10 s, within one LSB; one sample's too */
    for (i = 0; i < 3; i++) {
        assert_true(fabs((double)s.sum_th[i] * 1e-8 - w[i] * IMP_PI / 180.0 * 10.0) <= 1e-8);
        assert_true(fabs((double)s.sum_dv[i] * 1e-7 - f[i] * 9.80665 * 10.0) <= 1e-7);
        assert_true(fabs((double)s.first_th[i] * 1e-8 - w[i] * IMP_PI / 180.0 * 0.01) <= 0.5e-8);
        assert_true(fabs((double)s.first_dv[i] * 1e-7 - f[i] * 9.80665 * 0.01) <= 0.5e-7);
    }
    assert_int_equal(s.status_g + s.status_a, 0);
    /* temperature_t at 10 Hz (the first with the first sample, one at the
     * end), the mean of the rows, every channel from the one column */
    assert_int_equal(s.temp, 101);
    assert_int_equal(s.first_tseq, 0);
    assert_int_equal(s.last_tseq, 100);
    for (i = 0; i < 3; i++) {
        /* the last: the mean of rows 991..1000, 25.9945 C */
        assert_int_equal(s.t.accel[i], (int)floor(25.9945 * 256.0 + 0.5));
        assert_int_equal(s.t.gyro[i], s.t.accel[0]);
    }
    assert_int_equal(s.t.status, 0);
    /* host_sim reads it: every sample, none lost, the stream in the JSON */
    {
        ht_result_t r;
        const hj_t *st, *in_;
        assert_int_equal(ht_sh("%s --log %s --out %s --grade mems --quiet 2>/dev/null",
                               HT_HOST_SIM, out, ht_path("const.json")),
                         0);
        assert_int_equal(ht_load_result(ht_path("const.json"), &r), 0);
        assert_int_equal(r.n, 1);
        assert_int_equal(r.unit[0].unit_id, 5);
        assert_int_equal(r.unit[0].samples, 1000);
        assert_int_equal(r.unit[0].lost_samples, 0);
        assert_int_equal(r.unit[0].rejected_samples, 0);
        assert_string_equal(hj_str(r.unit[0].json, "name"), "bench");
        st = hj_get(r.unit[0].json, "stream");
        assert_non_null(st);
        assert_float_equal(hj_num(st, "sample_rate_hz", 0), 100.0, 0.0);
        assert_float_equal(hj_num(st, "dtheta_lsb", 0), 1e-8, 0.0);
        assert_float_equal(hj_num(st, "dv_lsb", 0), 1e-7, 0.0);
        assert_float_equal(hj_num(st, "temp_lsb", 0), 1.0 / 256.0, 0.0);
        assert_float_equal(hj_num(st, "latitude", 0), 49.6 * IMP_PI / 180.0, 1e-15);
        assert_float_equal(hj_num(st, "gravity", 0), imp_normal_gravity(49.6 * IMP_PI / 180.0),
                           1e-15);
        in_ = hj_get(r.unit[0].json, "intake");
        assert_int_equal(hj_num(in_, "imu_messages", -1), 1000);
        assert_int_equal(hj_num(in_, "seq_lost", -1), 0);
        assert_int_equal(hj_num(in_, "temperature_messages", -1), 101);
        assert_int_equal(hj_num(in_, "temperature_lost", -1), 0);
        assert_int_equal(hj_num(in_, "config_messages", -1), 11);
        assert_int_equal(hj_num(in_, "config_changes", -1), 0);
        assert_int_equal(hj_num(r.input, "malformed", -1), 0);
        assert_int_equal(hj_num(r.input, "end", 0), 1);
        ht_free_result(&r);
    }
}

/* Six temperature columns, one per sensor; a value beyond int16 flagged. */
static void test_six_temperature_columns(void **state)
{
    KEEP(in, "t6.txt");
    KEEP(out, "t6.lcmlog");
    logsum_t s;
    (void)state;
    write_file(in, "0 0 0 0 0 9.8 20 21 22 23 24 25\n"
                   "0 0 0 0 0 9.8 20 21 22 23 24 25\n"
                   "0 0 0 0 0 9.8 20 21 22 23 24 200\n");
    assert_int_equal(import(in, out, "--rate 10 --gyro 1,2,3 --acc 4,5,6 --temp 7,8,9,10,11,12 "
                                     "--temp-rate 100"),
                     0);
    read_log(out, &s);
    assert_int_equal(s.raw, 3);
    assert_int_equal(s.temp, 3); /* --temp-rate above the rate: one per sample */
    assert_int_equal(s.t.accel[0], 20 * 256);
    assert_int_equal(s.t.accel[2], 22 * 256);
    assert_int_equal(s.t.gyro[1], 24 * 256);
    assert_int_equal(s.t.status, 1 << 5); /* gyro z 200 C: beyond int16 at 1/256 */
    assert_int_equal(s.t.gyro[2], 0);
    assert_true(err_has("temperatures out of range 1"));
    /* five columns is neither one nor six */
    assert_int_equal(import(in, out, "--rate 10 --gyro 1,2,3 --acc 4,5,6 --temp 7,8,9,10,11"), 1);
    assert_true(err_has("--temp"));
}

/* Names or indices, CSV or blanks, s or ms: the same log, byte for byte
 * (the same --name: the default is the input's file name). */
static void test_same_log_by_name_index_format_unit(void **state)
{
    KEEP(a, "a.lcmlog");
    KEEP(b, "b.lcmlog");
    KEEP(csv, "n.csv");
    KEEP(ws, "n.txt");
    KEEP(ms, "ms.csv");
    FILE *fc, *fw, *fm;
    int k;
    (void)state;
    fc = fopen(csv, "w");
    fw = fopen(ws, "w");
    fm = fopen(ms, "w");
    assert_non_null(fc);
    assert_non_null(fw);
    assert_non_null(fm);
    fputs("time,extra,gx,gy,gz,ax,ay,az\n", fc);
    fputs("time extra gx gy gz ax ay az\n", fw);
    fputs("time_ms,extra,gx,gy,gz,ax,ay,az\n", fm);
    for (k = 0; k < 500; k++) {
        /* jittered stamps: 10 ms +- 1 ms */
        const long t_us = 10000L * (k + 1) + (long)((k * 7919) % 2001) - 1000;
        const double g = 0.1 * sin(0.05 * k), acc = 9.8 + 0.01 * cos(0.1 * k);
        fprintf(fc, "%.6f,x,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f\n", t_us * 1e-6, g, -g, 2 * g, 0.1, 0.2, acc);
        fprintf(fw, "%.6f x %.9f %.9f %.9f %.9f %.9f %.9f\n", t_us * 1e-6, g, -g, 2 * g, 0.1, 0.2, acc);
        fprintf(fm, "%.3f,x,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f\n", t_us * 1e-3, g, -g, 2 * g, 0.1, 0.2, acc);
    }
    fclose(fc);
    fclose(fw);
    fclose(fm);
    assert_int_equal(import(csv, a, "--time time --gyro gx,gy,gz --acc ax,ay,az --rate 100 --name n"), 0);
    assert_int_equal(import(csv, b, "--time 1 --gyro 3,4,5 --acc 6,7,8 --rate 100 --name n"), 0);
    assert_true(ht_same_file(a, b));
    assert_int_equal(import(ws, b, "--time time --gyro gx,gy,gz --acc ax,ay,az --rate 100 --name n"), 0);
    assert_true(ht_same_file(a, b));
    assert_int_equal(import(ws, b, "--format ws --header yes --time 1 --gyro 3,4,5 --acc 6,7,8 "
                                   "--rate 100 --name n"),
                     0);
    assert_true(ht_same_file(a, b));
    assert_int_equal(import(ms, b, "--time time_ms --time-unit ms --gyro gx,gy,gz --acc ax,ay,az "
                                   "--rate 100 --name n"),
                     0);
    assert_true(ht_same_file(a, b));
    /* without --rate: the median of the first 100 intervals (10 ms +- jitter) */
    assert_int_equal(import(csv, b, "--time time --gyro gx,gy,gz --acc ax,ay,az"), 0);
    {
        logsum_t s;
        read_log(b, &s);
        assert_int_equal(s.raw, 500);
        printf("    nominal rate from jittered stamps: %.3f Hz\n", s.c.sample_rate_hz);
        assert_true(fabs(s.c.sample_rate_hz - 100.0) < 2.0);
    }
    /* the increments use each sample's own period from the stamps */
    {
        logsum_t s;
        read_log(a, &s);
        assert_int_equal(s.raw, 500);
        assert_float_equal(s.c.sample_rate_hz, 100.0, 1e-9);
        assert_int_equal(s.first_utime, 10000); /* the first: one nominal period */
        assert_int_equal(s.last_utime, 10000L * 500 + (long)((499 * 7919) % 2001) - 1000 -
                                           (10000 + ((0 * 7919) % 2001) - 1000) + 10000);
        /* acc z: 9.8 m/s^2 (+- 0.01) over the stamped span, which differs
         * from 500 nominal periods by the jitter */
        {
            const double span = (double)(s.last_utime - s.first_utime) * 1e-6 + 0.01;
            assert_true(fabs((double)s.sum_dv[0] * 1e-7 - 0.1 * span) < 2e-6);
            assert_true(fabs((double)s.sum_dv[1] * 1e-7 - 0.2 * span) < 2e-6);
        }
    }
    /* a name missing from the header, an index without a header */
    assert_int_equal(import(csv, b, "--time time --gyro gx,gy,gq --acc ax,ay,az --rate 100 --name n"), 1);
    assert_true(err_has("'gq' is not in the header"));
    assert_false(exists(b));
    /* a UTF-8 byte order mark before the header, CRLF line ends */
    write_file(ht_path("bom.csv"), "\xef\xbb\xbfgx,gy,gz,ax,ay,az\r\n1,2,3,4,5,6\r\n");
    assert_int_equal(import(ht_path("bom.csv"), b, "--rate 10 --gyro gx,gy,gz --acc ax,ay,az"), 0);
    write_file(ht_path("nohdr.txt"), "1 2 3 4 5 6\n");
    assert_int_equal(import(ht_path("nohdr.txt"), b, "--rate 100 --gyro gx,gy,gz --acc 4,5,6"), 1);
    assert_true(err_has("no header"));
}

/* The whole program over a long file: 1e6 rows at 1 kHz with jittered
 * integer ns stamps since 1970 (their digits survive: long double) and a
 * rate that changes every row; the sum of the counts times the LSB equals
 * the integral of the rates over the stamped periods within one LSB. */
static void test_long_file_no_drift(void **state)
{
    const long N = 1000000;
    const long long t0_ns = 1734500000000000000LL;
    KEEP(in, "long1e6.txt");
    KEEP(out, "long1e6.lcmlog");
    FILE *f = fopen(in, "w");
    long double integral = 0.0L, span;
    long long t_ns = t0_ns, t_prev = 0, t_first = 0;
    logsum_t s;
    long k;
    struct timespec a, b;
    double e_th, e_dv;
    (void)state;
    assert_non_null(f);
    for (k = 0; k < N; k++) {
        char w[32];
        double wv;
        t_ns += 1000000 + (k * 7919) % 201 - 100; /* 1 ms +- 100 ns */
        snprintf(w, sizeof w, "%.7f", 0.1234567 + 1e-3 * (double)(k % 1000 - 500));
        wv = strtod(w, NULL);
        /* the first row integrates one nominal period (1 ms), the others
         * their own stamp step */
        if (k == 0) {
            t_first = t_ns;
        }
        integral += (long double)wv * (k == 0 ? 1e-3L : (long double)(t_ns - t_prev) * 1e-9L);
        t_prev = t_ns;
        fprintf(f, "%lld %s 0 0 0 0 9.8\n", t_ns, w);
    }
    assert_int_equal(fclose(f), 0);
    span = (long double)(t_ns - t_first) * 1e-9L + 1e-3L;
    clock_gettime(CLOCK_MONOTONIC, &a);
    assert_int_equal(import(in, out, "--time 1 --time-unit ns --rate 1000 --gyro 2,3,4 --acc 5,6,7"),
                     0);
    clock_gettime(CLOCK_MONOTONIC, &b);
    read_log(out, &s);
    assert_int_equal(s.raw, N);
    assert_int_equal(s.seq_gaps, 0);
    assert_int_equal(s.last_utime, (int64_t)llroundl(span * 1e6L));
    e_th = fabs((double)((long double)s.sum_th[0] * 1e-8L - integral)) / 1e-8;
    e_dv = fabs((double)((long double)s.sum_dv[2] * 1e-7L - 9.8L * span)) / 1e-7;
    printf("    1e6 rows (1000 s at 1 kHz, ns stamps): sc_import %.2f s; |sum(counts) * lsb - "
           "integral|: gyro x %.3f LSB, acc z %.3f LSB\n",
           (double)(b.tv_sec - a.tv_sec) + 1e-9 * (double)(b.tv_nsec - a.tv_nsec), e_th, e_dv);
    assert_true(e_th <= 1.0);
    assert_true(e_dv <= 1.0);
    remove(in);
    remove(out);
}

/* Raw counts: requantised to the stream's LSBs, or passed through. */
static void test_counts_requantised_or_passed_through(void **state)
{
    KEEP(in, "counts.txt");
    KEEP(out, "counts.lcmlog");
    logsum_t s;
    int i;
    (void)state;
    /* 16-bit parts: 2000 deg/s and 16 g full scale; zero offsets 3 and -5 */
    write_file(in, "# gx gy gz ax ay az\n"
                   "103 -97 3 -5 2043 -2053\n"
                   "103 -97 3 -5 2043 -2053\n");
    assert_int_equal(import(in, out, "--rate 100 --gyro 1,2,3 --gyro-unit counts "
                                     "--gyro-lsb 0.06103515625deg/s --gyro-zero 3 --acc 4,5,6 "
                                     "--acc-unit counts --acc-lsb 4.8828125e-4g --acc-zero -5"),
                     0);
    read_log(out, &s);
    assert_int_equal(s.raw, 2);
    {
        const double wl = 0.06103515625 * IMP_PI / 180.0, al = 4.8828125e-4 * 9.80665;
        const double w[3] = {100 * wl, -100 * wl, 0.0}, f[3] = {0.0, 2048 * al, -2048 * al};
        for (i = 0; i < 3; i++) {
            assert_true(fabs((double)s.sum_th[i] * 1e-8 - 2 * w[i] * 0.01) <= 1e-8);
            assert_true(fabs((double)s.sum_dv[i] * 1e-7 - 2 * f[i] * 0.01) <= 1e-7);
        }
    }
    assert_int_equal(import(in, out, "--rate 100 --passthrough --gyro 1,2,3 --gyro-unit counts "
                                     "--gyro-lsb 0.06103515625deg/s --gyro-zero 3 --acc 4,5,6 "
                                     "--acc-unit counts --acc-lsb 4.8828125e-4g --acc-zero -5"),
                     0);
    read_log(out, &s);
    assert_int_equal(s.first_th[0], 100);
    assert_int_equal(s.first_th[1], -100);
    assert_int_equal(s.first_th[2], 0);
    assert_int_equal(s.first_dv[0], 0);
    assert_int_equal(s.first_dv[1], 2048);
    assert_int_equal(s.first_dv[2], -2048);
    assert_float_equal(s.c.dtheta_lsb, 0.06103515625 * IMP_PI / 180.0 / 100.0, 1e-20);
    assert_float_equal(s.c.dv_lsb, 4.8828125e-4 * 9.80665 / 100.0, 1e-20);
    /* passthrough counts must be integers */
    write_file(in, "1.5 0 0 0 0 2048\n");
    assert_int_equal(import(in, out, "--rate 100 --passthrough --gyro 1,2,3 --gyro-unit counts "
                                     "--gyro-lsb 0.06103515625deg/s --acc 4,5,6 --acc-unit counts "
                                     "--acc-lsb 4.8828125e-4g"),
                     1);
    assert_true(err_has(":1: gyro x: --passthrough needs integer counts"));
}

/* A rate beyond int32 counts per sample: clamped, flagged saturated. */
static void test_saturation_flagged(void **state)
{
    KEEP(in, "sat.txt");
    KEEP(out, "sat.lcmlog");
    logsum_t s;
    (void)state;
    write_file(in, "0 0 0 0 0 9.8\n5000 0 0 0 0 9.8\n0 0 0 0 0 3000\n");
    assert_int_equal(import(in, out, "--rate 1 --gyro 1,2,3 --acc 4,5,6 --dtheta-lsb 1e-9 "
                                     "--dv-lsb 1e-6"),
                     0);
    read_log(out, &s);
    assert_int_equal(s.status_g, 1);
    assert_int_equal(s.status_a, 1);
    assert_true(err_has("saturated samples: gyro 1, acc 1"));
}

/* Each bad input: a file:line error and no log; with --skip-bad the row is
 * counted and skipped, and host_sim sees it as a lost sample. */
static void test_bad_input_both_modes(void **state)
{
    static const struct {
        const char *row;     /* replaces data row 3 (line 4) */
        const char *message; /* in the error */
        const char *counted; /* in the --skip-bad summary */
    } cases[] = {
        {"0.030,0.1,0.2\n", "in.csv:4: short row: 3 field(s), column 7 is needed", "short 1"},
        {"0.030,0.1,abc,0.3,0,0,9.8\n", "in.csv:4: gyro y (column 3): not a number: 'abc'",
         "not a number 1"},
        {"0.030,0.1,,0.3,0,0,9.8\n", "in.csv:4: gyro y (column 3): not a number: ''",
         "not a number 1"},
        {"0.030,0.1,0.2,0.3,0,NaN,9.8\n", "in.csv:4: acc y (column 6): not finite: 'NaN'",
         "NaN/inf 1"},
        {"0.030,0.1,0.2,0.3,0,0,-inf\n", "in.csv:4: acc z (column 7): not finite: '-inf'",
         "NaN/inf 1"},
        {"0.030,0.1,0.2,0.3,0,0,1e999\n", "in.csv:4: acc z (column 7): not finite", "NaN/inf 1"},
        {"0.015,0.1,0.2,0.3,0,0,9.8\n", "in.csv:4: time goes backwards: 0.015 after 0.020 (line 3)",
         "time backwards 1"},
        {"0.020,0.1,0.2,0.3,0,0,9.8\n", "in.csv:4: duplicate time 0.020 (line 3)", "duplicate time 1"},
        {"nan,0.1,0.2,0.3,0,0,9.8\n", "in.csv:4: time (column 1): not finite", "NaN/inf 1"},
        {"0.03s,0.1,0.2,0.3,0,0,9.8\n", "in.csv:4: time (column 1): not a number", "not a number 1"},
    };
    KEEP(in, "in.csv");
    KEEP(out, "bad.lcmlog");
    size_t c;
    (void)state;
    for (c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        char text[8192];
        size_t len = 0;
        int k;
        ht_result_t r;
        len += (size_t)snprintf(text, sizeof text, "t,gx,gy,gz,ax,ay,az\n");
        for (k = 1; k <= 200; k++) {
            if (k == 3) {
                len += (size_t)snprintf(text + len, sizeof text - len, "%s", cases[c].row);
            } else {
                len += (size_t)snprintf(text + len, sizeof text - len,
                                        "%.3f,0.1,0.2,0.3,0,0,9.8\n", 0.01 * k);
            }
        }
        write_file(in, text);
        printf("    %s", cases[c].row);
        assert_int_equal(import(in, out, "--time t --gyro gx,gy,gz --acc ax,ay,az --rate 100"), 1);
        assert_true(err_has(cases[c].message));
        assert_true(err_has("not written"));
        assert_false(exists(out));
        assert_int_equal(
            import(in, out, "--time t --gyro gx,gy,gz --acc ax,ay,az --rate 100 --skip-bad"), 0);
        assert_true(err_has("200 data rows read, 199 samples written, 1 skipped"));
        assert_true(err_has(cases[c].counted));
        assert_true(err_has("in.csv:4: skipped: "));
        assert_int_equal(ht_sh("%s --log %s --out %s --quiet 2>/dev/null", HT_HOST_SIM, out,
                               ht_path("bad.json")),
                         0);
        assert_int_equal(ht_load_result(ht_path("bad.json"), &r), 0);
        assert_int_equal(r.unit[0].samples + r.unit[0].lost_samples, 200);
        assert_int_equal(r.unit[0].lost_samples, 1);
        assert_int_equal(hj_num(hj_get(r.unit[0].json, "intake"), "seq_lost", -1), 1);
        ht_free_result(&r);
    }
}

/* Input that must not hang or blow up: /dev/zero, no newline at all, a long
 * line, more than --max-bytes, a gap in the stamps. */
static void test_bounded_input(void **state)
{
    KEEP(out, "z.lcmlog");
    KEEP(lng, "long.txt");
    KEEP(gap, "gap.txt");
    KEEP(small, "small.txt");
    KEEP(empty, "empty.txt");
    const char *args = "--rate 100 --gyro 1,2,3 --acc 4,5,6";
    char a2[256];
    double t0;
    struct timespec ts;
    (void)state;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    t0 = (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
    assert_int_equal(import("/dev/zero", out, args), 1);
    assert_true(err_has("/dev/zero:1: a NUL byte: not a text file"));
    snprintf(a2, sizeof a2, "%s --skip-bad", args);
    assert_int_equal(import("/dev/zero", out, a2), 1);
    assert_true(err_has("/dev/zero:1: a NUL byte"));
    assert_false(exists(out));
    /* endless digits without a newline: the line limit (strict), the byte limit (--skip-bad) */
    assert_int_equal(ht_sh("yes 1 | tr -d '\\n' | %s - %s %s 2>%s", HT_IMPORT, out, args,
                           ht_path("imp.err")),
                     1);
    assert_true(err_has("-:1: longer than --max-line 65536 bytes"));
    assert_int_equal(ht_sh("yes 1 | tr -d '\\n' | %s - %s %s --skip-bad --max-bytes 2000000 2>%s",
                           HT_IMPORT, out, args, ht_path("imp.err")),
                     1);
    assert_true(err_has("larger than --max-bytes 2000000"));
    clock_gettime(CLOCK_MONOTONIC, &ts);
    printf("    /dev/zero and endless lines refused in %.2f s\n",
           (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec - t0);
    /* a regular file over --max-bytes is refused before reading */
    write_file(small, "0 0 0 0 0 9.8\n0 0 0 0 0 9.8\n");
    snprintf(a2, sizeof a2, "%s --max-bytes 10", args);
    assert_int_equal(import(small, out, a2), 1);
    assert_true(err_has("28 bytes, larger than --max-bytes 10"));
    /* a long line among good ones: an error, or skipped */
    {
        char *text = malloc(200000);
        size_t len = 0;
        ht_result_t r;
        assert_non_null(text);
        len += (size_t)sprintf(text, "0 0 0 0 0 9.8\n");
        memset(text + len, '1', 70000);
        len += 70000;
        len += (size_t)sprintf(text + len, "\n0 0 0 0 0 9.8\n0 0 0 0 0 9.8\n");
        write_file(lng, text);
        free(text);
        assert_int_equal(import(lng, out, args), 1);
        assert_true(err_has("long.txt:2: longer than --max-line 65536 bytes"));
        snprintf(a2, sizeof a2, "%s --skip-bad", args);
        assert_int_equal(import(lng, out, a2), 0);
        assert_true(err_has("4 data rows read, 3 samples written, 1 skipped, too long 1"));
        assert_int_equal(ht_sh("%s --log %s --out %s --quiet 2>/dev/null", HT_HOST_SIM, out,
                               ht_path("long.json")),
                         0);
        assert_int_equal(ht_load_result(ht_path("long.json"), &r), 0);
        assert_int_equal(r.unit[0].samples, 3);
        assert_int_equal(r.unit[0].lost_samples, 1);
        ht_free_result(&r);
    }
    /* a gap of 10 periods in the stamps: an error, or 9 samples marked lost */
    {
        logsum_t s;
        write_file(gap, "0.01 0 0 0 0 0 9.8\n0.02 0 0 0 0 0 9.8\n"
                                       "0.12 0 0 0 0 0 9.8\n0.13 0 0 0 0 0 9.8\n");
        assert_int_equal(import(gap, out, "--time 1 --gyro 2,3,4 --acc 5,6,7 "
                                                         "--rate 100"),
                         1);
        assert_true(err_has("gap.txt:3: time step of 0.1 s, 10.0 nominal periods"));
        assert_int_equal(import(gap, out, "--time 1 --gyro 2,3,4 --acc 5,6,7 "
                                                         "--rate 100 --skip-bad"),
                         0);
        assert_true(err_has("1 time gaps (9 samples marked lost)"));
        read_log(out, &s);
        assert_int_equal(s.raw, 4);
        assert_int_equal(s.seq_gaps, 9);
        assert_int_equal(s.last_seq, 12);
        /* the gap's sample integrates one nominal period, not the gap */
        assert_true(fabs((double)s.sum_dv[2] * 1e-7 - 4 * 9.8 * 0.01) <= 1e-7);
    }
    /* nothing to import */
    write_file(empty, "# only a comment\n\n");
    assert_int_equal(import(empty, out, args), 1);
    assert_true(err_has("no data row"));
    assert_int_equal(import(small, small, args), 1);
    assert_true(err_has("is the input: not overwriting it"));
    assert_true(exists(small));
    assert_int_equal(import(ht_path("missing.txt"), out, args), 1);
    assert_true(err_has("cannot open"));
}

/* The real recording: 10,376 rows at 102.4 Hz, deg/s and m/s^2; through
 * host_sim --grade mems to its end (it does not calibrate yet: issue 14). */
static void test_ferraris_fixture(void **state)
{
    KEEP(out, "ferraris.lcmlog");
    logsum_t s;
    ht_result_t r;
    struct timespec a, b;
    (void)state;
    clock_gettime(CLOCK_MONOTONIC, &a);
    assert_int_equal(import(FERRARIS, out, "--rate 102.4 --gyro gyr_x,gyr_y,gyr_z --gyro-unit "
                                           "deg/s --acc acc_x,acc_y,acc_z --acc-unit m/s^2"),
                     0);
    clock_gettime(CLOCK_MONOTONIC, &b);
    assert_true(err_has("10377 lines, 10376 data rows read, 10376 samples written, 0 skipped"));
    read_log(out, &s);
    assert_int_equal(s.raw, 10376);
    assert_int_equal(s.seq_gaps, 0);
    assert_int_equal(s.cfg, 102); /* the start and 101 whole seconds of 101.33 s */
    assert_int_equal(s.temp, 0);
    assert_int_equal(s.end, 1);
    assert_int_equal(s.status_g + s.status_a, 0);
    assert_float_equal(s.c.sample_rate_hz, 102.4, 0.0);
    assert_int_equal(s.last_utime, 101328125); /* 10376 / 102.4 s */
    /* the first row: -0.6103515625 deg/s and 10.3321142578125 m/s^2 */
    assert_true(fabs(s.first_th[0] * 1e-8 + 0.6103515625 * IMP_PI / 180.0 / 102.4) <= 0.5e-8);
    assert_true(fabs(s.first_dv[0] * 1e-7 - 10.332114257812501 / 102.4) <= 0.5e-7);
    printf("    Ferraris CSV -> log: %.3f s (sc_import, wall)\n",
           (double)(b.tv_sec - a.tv_sec) + 1e-9 * (double)(b.tv_nsec - a.tv_nsec));
    assert_int_equal(ht_sh("%s --grade mems --log %s --out %s --quiet 2>/dev/null", HT_HOST_SIM,
                           out, ht_path("ferraris.json")),
                     0);
    assert_int_equal(ht_load_result(ht_path("ferraris.json"), &r), 0);
    assert_int_equal(r.n, 1);
    assert_int_equal(r.unit[0].samples, 10376);
    assert_int_equal(r.unit[0].lost_samples, 0);
    assert_int_equal(r.unit[0].rejected_samples, 0);
    assert_int_equal(hj_num(r.input, "end", 0), 1);
    assert_int_equal(hj_num(r.input, "malformed", -1), 0);
    assert_float_equal(hj_num(hj_get(r.unit[0].json, "stream"), "sample_rate_hz", 0), 102.4, 0.0);
    printf("    host_sim --grade mems (table mode, mems a priori): phase %s, health %s\n",
           hj_str(r.unit[0].json, "phase"), hj_str(r.unit[0].json, "health"));
    ht_free_result(&r);
}

/* The Ferraris recording through host_sim --grade consumer --motion hand,
 * beside imucal's calibration of it (fixture peer_selfcal.tsv: value and the
 * peer's uncertainty per parameter). Issue 14 asks for all 21 within 3
 * combined sigmas; health ok and all but acc.gamma.yx and acc.gamma.zy are,
 * and those two are where the recording's own checks reject the peer
 * (test_ferraris_checks_without_a_filter, docs/FERRARIS.md). */
static void test_ferraris_beside_imucal(void **state)
{
    KEEP(out, "ferraris-hand.lcmlog");
    char line[256], name[64];
    double v, u;
    ht_result_t r;
    FILE *f;
    int within = 0, n = 0, i;
    (void)state;
    assert_int_equal(import(FERRARIS, out, "--rate 102.4 --gyro gyr_x,gyr_y,gyr_z --gyro-unit "
                                           "deg/s --acc acc_x,acc_y,acc_z --acc-unit m/s^2"),
                     0);
    assert_int_equal(ht_sh("%s --log %s --out %s --grade consumer --motion hand --passes 2 --quiet "
                           "2>/dev/null",
                           HT_HOST_SIM, out, ht_path("ferraris-hand.json")),
                     0);
    assert_int_equal(ht_load_result(ht_path("ferraris-hand.json"), &r), 0);
    assert_string_equal(hj_str(r.unit[0].json, "health"), "ok");
    f = fopen(IMP_FIXTURE_DIR "/peer_selfcal.tsv", "r");
    assert_non_null(f);
    while (fgets(line, sizeof line, f) != NULL) {
        if (line[0] == '#' || sscanf(line, "%63s %lf %lf", name, &v, &u) != 3) {
            continue;
        }
        for (i = 0; i < r.unit[0].n; i++) {
            const ht_param_t *p = &r.unit[0].p[i];
            if (strcmp(p->name, name) == 0) {
                const double z = (p->estimate - v) / sqrt(p->sigma * p->sigma + u * u);
                within += fabs(z) <= 3.0;
                n++;
                if (fabs(z) > 3.0) {
                    printf("    %-14s selfcal %.6g, imucal %.6g: %+.2f combined sigmas\n", name,
                           p->estimate, v, z);
                    assert_true(strcmp(name, "acc.gamma.yx") == 0 || strcmp(name, "acc.gamma.zy") == 0);
                }
            }
        }
    }
    fclose(f);
    printf("    Ferraris, --grade consumer --motion hand --passes 2: %d of %d within 3 combined sigmas of "
           "imucal, health %s\n", within, n, hj_str(r.unit[0].json, "health"));
    assert_int_equal(n, 21);
    assert_true(within >= 19);
    ht_free_result(&r);
    {
        /* the consistency checks of make demo-real: without a calibration the
         * |f| of the 13 rests spread by tens of mg, with the peer's by a
         * fraction of one (its accelerometer calibration is the consistent
         * one: docs/FERRARIS.md); selfcal's is printed */
        const char *cons = ht_path("consistency.txt");
        double sn = -1, sp = -1, ss = -1;
        assert_int_equal(ht_sh("%s %s 102.4 --check none=none --check imucal=%s "
                               "--check selfcal=%s >%s",
                               HOST_BIN_DIR "/rest_fit", FERRARIS, IMP_FIXTURE_DIR "/peer_selfcal.tsv",
                               ht_path("ferraris-hand.json"), cons),
                         0);
        f = fopen(cons, "r");
        assert_non_null(f);
        while (fgets(line, sizeof line, f) != NULL) {
            double v2;
            if (sscanf(line, "%63s |f| at the 13 rests: mean %*f m/s^2, spread (std) %lf mg", name,
                       &v2) == 2) {
                if (strcmp(name, "none") == 0) {
                    sn = v2;
                } else if (strcmp(name, "imucal") == 0) {
                    sp = v2;
                } else if (strcmp(name, "selfcal") == 0) {
                    ss = v2;
                }
            }
        }
        fclose(f);
        printf("    |f| spread over the 13 rests: none %.3f mg, imucal %.3f mg, selfcal %.3f mg\n",
               sn, sp, ss);
        assert_true(sn > 20.0);
        assert_true(sp >= 0.0 && sp < 0.5);
        assert_true(ss >= 0.0 && ss < 0.5);
        /* and selfcal within 3 combined sigmas of a batch fit of the same
         * checks (rest_fit), on all 21 */
        assert_int_equal(ht_sh("%s %s 102.4 >%s", HOST_BIN_DIR "/rest_fit", FERRARIS,
                               ht_path("rest_fit.tsv")),
                         0);
        assert_int_equal(ht_sh("bash %s/compare_peer.sh %s %s rest_fit >%s", IMP_TOOLS_DIR,
                               ht_path("ferraris-hand.json"), ht_path("rest_fit.tsv"),
                               ht_path("vs_fit.md")),
                         0);
    }
}

/* rest_fit on the recording beside imucal's calibration, and the
 * gyro-carried links with the peer's accelerometer values held: the
 * evidence docs/FERRARIS.md gives for acc.gamma.yx and zy. The batch fit
 * is within 3 combined sigmas of the peer on all 21; held at the peer's
 * nine, the links stay at least 1.4 times the all-free fit's, freeing the
 * three misalignments brings them within 10 % of it, freeing the scale
 * factors does not. */
static double links_rms(const char *extra)
{
    char line[512];
    double v = -1.0;
    FILE *f;
    assert_int_equal(ht_sh("%s %s 102.4 --gravity 9.81 %s >%s", HOST_BIN_DIR "/rest_fit", FERRARIS,
                           extra, ht_path("rf.tsv")),
                     0);
    f = fopen(ht_path("rf.tsv"), "r");
    assert_non_null(f);
    while (fgets(line, sizeof line, f) != NULL) {
        (void)sscanf(line, "# links RMS %lf deg", &v);
    }
    fclose(f);
    printf("    rest_fit %s: links RMS %.3f deg\n", extra[0] ? extra : "(all 21)", v);
    assert_true(v > 0.0);
    return v;
}

static void test_ferraris_checks_without_a_filter(void **state)
{
    const char *hold = "--hold-acc " IMP_FIXTURE_DIR "/peer_selfcal.tsv";
    char a[512];
    double all, held, mis, scale;
    (void)state;
    assert_int_equal(ht_sh("%s %s 102.4 >%s", HOST_BIN_DIR "/rest_fit", FERRARIS, ht_path("fit.tsv")), 0);
    assert_int_equal(ht_sh("bash %s/compare_peer.sh %s %s >%s", IMP_TOOLS_DIR, ht_path("fit.tsv"),
                           IMP_FIXTURE_DIR "/peer_selfcal.tsv", ht_path("fit_vs_peer.md")),
                     0);
    all = links_rms("");
    held = links_rms(hold);
    snprintf(a, sizeof a, "%s --free acc.gamma.yx,acc.gamma.zx,acc.gamma.zy", hold);
    mis = links_rms(a);
    snprintf(a, sizeof a, "%s --free acc.gamma.xx,acc.gamma.yy,acc.gamma.zz", hold);
    scale = links_rms(a);
    assert_true(held >= 1.4 * all);
    assert_true(mis <= 1.1 * all);
    assert_true(scale >= 1.4 * all);
    /* bad use: 2, a message */
    assert_int_equal(ht_sh("%s %s 102.4 --free acc.gamma.yx 2>/dev/null", HOST_BIN_DIR "/rest_fit",
                           FERRARIS),
                     2);
    assert_int_equal(ht_sh("%s %s 102.4 %s --free gyro.bias.x 2>/dev/null", HOST_BIN_DIR "/rest_fit",
                           FERRARIS, hold),
                     2);
    assert_int_equal(ht_sh("%s %s 0 2>/dev/null", HOST_BIN_DIR "/rest_fit", FERRARIS), 2);
    assert_int_equal(ht_sh("%s /nonexistent.csv 102.4 2>/dev/null", HOST_BIN_DIR "/rest_fit"), 2);
    /* an empty field is a file:line error, never a zero */
    assert_int_equal(ht_sh("(head -20 %s; echo '5,1,2,3,,5,6') >%s", FERRARIS, ht_path("empty.csv")), 0);
    assert_int_equal(ht_sh("%s %s 102.4 2>%s", HOST_BIN_DIR "/rest_fit", ht_path("empty.csv"),
                           ht_path("empty.err")),
                     2);
    assert_int_equal(ht_sh("grep -q 'empty.csv:21: ' %s", ht_path("empty.err")), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_units_and_lsbs),
        cmocka_unit_test(test_quantiser_carries_remainder_no_drift),
        cmocka_unit_test(test_quantiser_clamps_beyond_int32),
        cmocka_unit_test(test_split_and_columns),
        cmocka_unit_test(test_options_range_checked),
        cmocka_unit_test(test_conversion_written_to_the_log),
        cmocka_unit_test(test_six_temperature_columns),
        cmocka_unit_test(test_same_log_by_name_index_format_unit),
        cmocka_unit_test(test_long_file_no_drift),
        cmocka_unit_test(test_counts_requantised_or_passed_through),
        cmocka_unit_test(test_saturation_flagged),
        cmocka_unit_test(test_bad_input_both_modes),
        cmocka_unit_test(test_bounded_input),
        cmocka_unit_test(test_ferraris_fixture),
        cmocka_unit_test(test_ferraris_beside_imucal),
        cmocka_unit_test(test_ferraris_checks_without_a_filter),
    };
    return cmocka_run_group_tests_name("host: sc_import, a recording -> an LCM log", tests, NULL,
                                       NULL);
}

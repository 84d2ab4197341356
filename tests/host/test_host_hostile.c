/* test_host_hostile.c - issue 13, "Hostile input, round two", host side:
 * the programs themselves (sc_gen, host_sim) attacked from the command
 * line, the file system and the log, each class of defect with the test
 * that shows it closed (docs/RELIABILITY.md, "Hostile input, round two"):
 *   1 hangs: every option has a range; /dev/zero, a directory, a FIFO as
 *     --log or --config end at once with a message; a utime with a flipped
 *     high bit neither hangs nor stops the calibration
 *   3 one flipped bit in an event header loses only that event; the damage
 *     is reported with its offsets and makes the exit status 3 unless
 *     --accept-damage
 *   4 refused and foreign imu_config_t cannot deny a valid unit its slot
 *   5 every string in the result is valid UTF-8, the JSON strict
 *   6 a NUL byte in a --config line is an error at file:line
 * Every program runs under timeout(1): a hang fails the test with a
 * message instead of hanging the suite. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include "ht_util.h"
#include "ht_strict_json.h"
#include "sch_channels.h"
#include "sch_transport.h"
#include "selfcal_imu_config_t.h"

/* seconds any one program may take here (the runs take well under one) */
#define LIMIT "timeout -s KILL 60"
#define HUNG 137 /* timeout -s KILL: 128 + 9 */

static const char *g_log; /* a clean 120 s log of one unit, made once */

static int setup_log(void **state)
{
    (void)state;
    g_log = strdup(ht_path("clean.lcmlog"));
    return ht_sh(LIMIT " %s --log %s --seed 5 --duration 120 --quiet", HT_GEN, g_log);
}

static int teardown_log(void **state)
{
    (void)state;
    free((void *)g_log);
    return 0;
}

/* ------------------------------------------------------------------ log files */

typedef struct {
    long off, len;   /* the event: header at off, len bytes in all */
    int imu;         /* on SELFCAL_IMU_RAW */
} ev_t;

typedef struct {
    uint8_t *buf;
    size_t n;
    ev_t *ev;
    int nev, nimu;
} log_t;

static uint32_t be32(const uint8_t *p)
{
    return ((uint32_t)p[0] << 24) | ((uint32_t)p[1] << 16) | ((uint32_t)p[2] << 8) | p[3];
}

static void log_load(const char *path, log_t *l)
{
    size_t off = 0;
    memset(l, 0, sizeof *l);
    l->buf = (uint8_t *)ht_slurp(path, &l->n);
    assert_non_null(l->buf);
    while (off + 28 <= l->n) {
        const uint32_t clen = be32(l->buf + off + 20), dlen = be32(l->buf + off + 24);
        assert_int_equal(be32(l->buf + off), 0xEDA1DA01u);
        l->ev = realloc(l->ev, sizeof *l->ev * (size_t)(l->nev + 1));
        assert_non_null(l->ev);
        l->ev[l->nev].off = (long)off;
        l->ev[l->nev].len = 28 + (long)clen + (long)dlen;
        l->ev[l->nev].imu = clen == strlen(SCH_CH_IMU_RAW) &&
                            memcmp(l->buf + off + 28, SCH_CH_IMU_RAW, clen) == 0;
        l->nimu += l->ev[l->nev].imu;
        l->nev++;
        off += 28 + clen + dlen;
    }
    assert_int_equal(off, l->n);
}

static void log_save(const log_t *l, const char *path)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(l->buf, 1, l->n, f), l->n);
    assert_int_equal(fclose(f), 0);
}

static void log_free(log_t *l)
{
    free(l->buf);
    free(l->ev);
}

/* host_sim --log IN --out OUT.json [args]: its exit status; the result
 * is checked with the strict validator by ht_load_result. */
static int host_sim(const char *in, const char *out, const char *args)
{
    const int rc = ht_sh(LIMIT " %s --log %s --out %s %s >%s 2>%s", HT_HOST_SIM, in, out, args,
                         ht_path("report.txt"), ht_path("stderr.txt"));
    if (rc == HUNG) {
        fail_msg("host_sim --log %s %s ran past 60 s (a hang)", in, args);
    }
    return rc;
}

static char *text_of(const char *name)
{
    char *t = ht_slurp(ht_path(name), NULL);
    assert_non_null(t);
    return t;
}

static long input_num(const ht_result_t *r, const char *key)
{
    return (long)hj_num(r->input, key, -1.0);
}

/* -------------------------------------------------------------- class 1 */

/* Every option of both programs refuses values outside its range (exit
 * status 2, a message naming the option), at once. */
static void test_every_option_has_a_range(void **state)
{
    static const char *const hs[] = {
        "--tick 1e13",       "--tick 0.001",       "--tick nan",         "--tick inf",
        "--timeout -1",      "--timeout 1e300",    "--checkpoint-every 0", "--checkpoint-every 1e13",
        "--grade xyz",
    };
    static const char *const gen[] = {
        "--speed 1e12",  "--speed -1",       "--duration 1e13", "--duration -5",
        "--rate 1e6",    "--rate nan",       "--t-initial 1e9", "--t-pause -1",
        "--t-rotate 1e12", "--t-remount inf", "--t-reorient 1e99", "--blocks 1000000",
        "--blocks -1",   "--seed -1",        "--units 0",       "--units 1000",
        "--utime0 -1",   "--utime0 9223372036854775807", "--imu-rate 1e9", "--drop 2",
        "--tilt 90",     "--gyro-bi 1e9",    "--acc-bi -1",     "--seed 99999999999999999999",
    };
    size_t i;
    char *t;
    (void)state;
    for (i = 0; i < sizeof hs / sizeof hs[0]; i++) {
        const int rc = ht_sh(LIMIT " %s --log %s --quiet %s 2>%s", HT_HOST_SIM, g_log, hs[i],
                             ht_path("opt.txt"));
        if (rc != 2) {
            fail_msg("host_sim %s: exit %d, expected 2 (refused)", hs[i], rc);
        }
        t = text_of("opt.txt");
        assert_non_null(strstr(t, "--"));
        free(t);
    }
    for (i = 0; i < sizeof gen / sizeof gen[0]; i++) {
        const int rc = ht_sh(LIMIT " %s --log %s --quiet %s 2>%s", HT_GEN, ht_path("g.lcmlog"),
                             gen[i], ht_path("opt.txt"));
        if (rc != 2) {
            fail_msg("sc_gen %s: exit %d, expected 2 (refused)", gen[i], rc);
        }
    }
    /* the edges themselves are accepted */
    assert_int_equal(host_sim(g_log, ht_path("edge.json"), "--tick 86400 --quiet"), 0);
    assert_int_equal(host_sim(g_log, ht_path("edge.json"), "--tick 0.01 --quiet"), 0);
}

/* Devices, FIFOs and directories as input files end at once, non-zero,
 * with a message (they used to be read for ever, or as an empty log). */
static void test_unbounded_and_wrong_kinds_of_file(void **state)
{
    static const struct {
        const char *args, *expect;
    } k[] = {
        {"--log /dev/zero", "not a regular file"},
        {"--log /tmp", "a directory"},
        {"--log FIFO", "not a regular file"},
        {"--log CLEAN --config /dev/zero", "not a regular file"},
        {"--log CLEAN --config /tmp", "not a regular file"},
        {"--log CLEAN --config FIFO", "not a regular file"},
        {"--log CLEAN --config BIG", "larger than"},
    };
    char fifo[400], big[400], args[1200];
    size_t i;
    (void)state;
    snprintf(fifo, sizeof fifo, "%s", ht_path("fifo"));
    snprintf(big, sizeof big, "%s", ht_path("big.conf"));
    assert_int_equal(mkfifo(fifo, 0600), 0);
    assert_int_equal(ht_sh("head -c 2000000 /dev/zero | tr '\\0' '#' >%s", big), 0);
    for (i = 0; i < sizeof k / sizeof k[0]; i++) {
        char *t;
        int rc;
        const char *a = k[i].args;
        size_t o = 0;
        while (*a != 0 && o + 400 < sizeof args) { /* FIFO, CLEAN, BIG -> paths */
            if (strncmp(a, "FIFO", 4) == 0) {
                o += (size_t)snprintf(args + o, sizeof args - o, "%s", fifo);
                a += 4;
            } else if (strncmp(a, "CLEAN", 5) == 0) {
                o += (size_t)snprintf(args + o, sizeof args - o, "%s", g_log);
                a += 5;
            } else if (strncmp(a, "BIG", 3) == 0) {
                o += (size_t)snprintf(args + o, sizeof args - o, "%s", big);
                a += 3;
            } else {
                args[o++] = *a++;
            }
        }
        args[o] = 0;
        rc = ht_sh("timeout -s KILL 20 %s %s --quiet 2>%s", HT_HOST_SIM, args,
                   ht_path("kind.txt"));
        if (rc == HUNG) {
            fail_msg("host_sim %s: still running after 20 s (a hang)", k[i].args);
        }
        t = text_of("kind.txt");
        if (rc == 0 || strstr(t, k[i].expect) == NULL) {
            fail_msg("host_sim %s: exit %d, message '%s' (expected non-zero and '%s')",
                     k[i].args, rc, t, k[i].expect);
        }
        free(t);
    }
}

/* A log whose IMU samples include utimes with a flipped high bit (+2^62,
 * the sign bit, +2^40) and the pair INT64_MIN + 10, INT64_MAX: no hang,
 * no sanitizer finding (SAN=1), the samples counted as time jumps, the
 * unit calibrated from the rest. */
static void test_flipped_utime_bits(void **state)
{
    static const int bits[] = {62, 63, 40, 61, 50};
    log_t l;
    ht_result_t r;
    int k = 0, e, flipped = 0;
    (void)state;
    log_load(g_log, &l);
    for (e = 0; e < l.nev && k < 7; e++) {
        if (l.ev[e].imu && e > l.nev / 4 && e % 997 == 0) {
            uint8_t *ut = l.buf + l.ev[e].off + 28 + strlen(SCH_CH_IMU_RAW) + 8;
            if (k < 5) {
                ut[7 - bits[k] / 8] ^= (uint8_t)(1u << (bits[k] % 8));
            } else {
                memset(ut, k == 5 ? 0x80 : 0x7F, 8); /* INT64_MIN + 10, INT64_MAX */
                memset(ut + 1, k == 5 ? 0x00 : 0xFF, 7);
                ut[7] = k == 5 ? 10 : 0xFF;
            }
            k++;
            flipped++;
        }
    }
    assert_int_equal(flipped, 7);
    log_save(&l, ht_path("utime.lcmlog"));
    assert_int_equal(host_sim(ht_path("utime.lcmlog"), ht_path("utime.json"), "--quiet"), 0);
    assert_int_equal(ht_load_result(ht_path("utime.json"), &r), 0);
    assert_int_equal(r.n, 1);
    assert_int_equal(input_num(&r, "time_jumps"), 7);
    assert_int_equal(hj_num(hj_get(r.unit[0].json, "intake"), "time_jumps", -1), 7);
    assert_int_equal(r.unit[0].samples, l.nimu - 7);
    assert_string_equal(hj_str(r.unit[0].json, "phase"), "running");
    ht_free_result(&r);
    log_free(&l);
}

/* -------------------------------------------------------------- class 3 */

static uint64_t g_rng = 0x9E3779B97F4A7C15ull;
static uint32_t rnd(uint32_t n)
{
    g_rng ^= g_rng << 13;
    g_rng ^= g_rng >> 7;
    g_rng ^= g_rng << 17;
    return (uint32_t)(g_rng % n);
}

/* 300 random bit flips in event headers (distinct events): host_sim loses
 * only the damaged events' samples, says where the damage was, and exits 3
 * unless --accept-damage. The old reader kept 10 % of the samples. */
static void test_300_bit_flips_in_event_headers(void **state)
{
    log_t l;
    ht_result_t r;
    char *hit;
    int i, damaged = 0, damaged_imu = 0;
    const hj_t *dmg;
    (void)state;
    log_load(g_log, &l);
    hit = calloc((size_t)l.nev, 1);
    assert_non_null(hit);
    for (i = 0; i < 300; i++) {
        int e, byte;
        do {
            e = 1 + (int)rnd((uint32_t)l.nev - 1);
        } while (hit[e]);
        byte = (int)rnd(28);
        l.buf[l.ev[e].off + byte] ^= (uint8_t)(1u << rnd(8));
        /* the event number and the time stamp are not read */
        hit[e] = byte < 4 || byte >= 20 ? 2 : 1;
        if (hit[e] == 2) {
            damaged++;
            damaged_imu += l.ev[e].imu;
        }
    }
    log_save(&l, ht_path("flips.lcmlog"));
    printf("    %d events, %d IMU samples; 300 flips, %d in a sync word or a length (%d of "
           "them IMU events)\n",
           l.nev, l.nimu, damaged, damaged_imu);
    assert_int_equal(host_sim(ht_path("flips.lcmlog"), ht_path("flips.json"), ""), 3);
    hit[0] = 0;
    {
        char *t = text_of("stderr.txt");
        assert_non_null(strstr(t, "the log is damaged"));
        assert_non_null(strstr(t, "--accept-damage"));
        free(t);
        t = text_of("report.txt");
        assert_non_null(strstr(t, "LOG DAMAGE"));
        assert_true(ht_utf8_valid(t, strlen(t)));
        free(t);
    }
    assert_int_equal(host_sim(ht_path("flips.lcmlog"), ht_path("flips.json"),
                              "--accept-damage --quiet"),
                     0);
    assert_int_equal(ht_load_result(ht_path("flips.json"), &r), 0);
    assert_int_equal(r.n, 1);
    printf("    host_sim: %ld of %d samples (lost %d), %ld damaged regions, %ld bytes "
           "skipped\n",
           r.unit[0].samples, l.nimu, l.nimu - (int)r.unit[0].samples,
           input_num(&r, "log_resyncs"), input_num(&r, "log_skipped_bytes"));
    assert_true(r.unit[0].samples >= l.nimu - damaged_imu);
    assert_true(hj_get(r.input, "log_damaged") != NULL &&
                hj_get(r.input, "log_damaged")->type == HJ_BOOL);
    assert_int_equal(input_num(&r, "log_resyncs"), damaged);
    assert_int_equal(input_num(&r, "log_skipped_events"), damaged);
    /* every region reported starts inside an event whose header was hit */
    dmg = hj_get(r.input, "log_damage");
    assert_non_null(dmg);
    assert_true(dmg->type == HJ_ARR && dmg->n == (damaged < 32 ? damaged : 32));
    for (i = 0; i < dmg->n; i++) {
        const long off = (long)hj_num(hj_at(dmg, i), "offset", -1);
        int e = 0;
        while (e + 1 < l.nev && l.ev[e + 1].off <= off) {
            e++;
        }
        if (hit[e] != 2) {
            fail_msg("damage reported at offset %ld, in event %d, whose header is intact", off,
                     e);
        }
    }
    ht_free_result(&r);
    free(hit);
    log_free(&l);
}

/* ---------------------------------------------------------- classes 4, 5 */

static void config_event(sch_transport_t *t, const selfcal_imu_config_t *base, int32_t id,
                         double lsb, const char *name)
{
    selfcal_imu_config_t m = *base;
    uint8_t buf[4096];
    int len;
    m.unit_id = id;
    m.dtheta_lsb = lsb;
    m.name = (char *)name;
    len = selfcal_imu_config_t_encode(buf, 0, (int)sizeof buf, &m);
    assert_true(len > 0);
    assert_int_equal(sch_publish(t, SCH_CH_IMU_CONFIG, buf, len, 0), 0);
}

/* Before the clean stream: eight imu_config_t with a NaN LSB and foreign
 * unit ids, eight valid ones of foreign ids (names with raw 0xff 0xfe),
 * then unit 1's own with a valid UTF-8 name longer than the buffer. The
 * real unit is calibrated, the refusals are counted per unit_id, and the
 * result is strict JSON with valid UTF-8 names cut on a character boundary. */
static void test_foreign_configs_and_hostile_names(void **state)
{
    log_t l;
    ht_result_t r;
    selfcal_imu_config_t base;
    sch_transport_t *t;
    char err[256], longname[601], *rep;
    const hj_t *refused;
    const char *nm;
    int e, i, found = 0;
    (void)state;
    log_load(g_log, &l);
    for (e = 0; e < l.nev && !found; e++) { /* the stream's own description */
        const uint8_t *p = l.buf + l.ev[e].off;
        const uint32_t clen = be32(p + 20), dlen = be32(p + 24);
        if (clen == strlen(SCH_CH_IMU_CONFIG) && memcmp(p + 28, SCH_CH_IMU_CONFIG, clen) == 0) {
            assert_true(selfcal_imu_config_t_decode(p + 28 + clen, 0, (int)dlen, &base) > 0);
            found = 1;
        }
    }
    assert_true(found);
    for (i = 0; i < 300; i += 2) {
        longname[i] = (char)0xC3; /* U+00E9, 2 bytes, 300 bytes in all */
        longname[i + 1] = (char)0xA9;
    }
    longname[300] = 0;
    t = sch_open_log(ht_path("prefix.lcmlog"), 1, err, sizeof err);
    assert_non_null(t);
    for (i = 0; i < 8; i++) {
        config_event(t, &base, 100 + i, NAN, "nan \xff\xfe");
    }
    for (i = 0; i < 8; i++) {
        config_event(t, &base, 200 + i, base.dtheta_lsb, "foreign \xff\xfe\x01\x1b[31m");
    }
    config_event(t, &base, base.unit_id, base.dtheta_lsb, longname);
    sch_close(t);
    selfcal_imu_config_t_decode_cleanup(&base);
    assert_int_equal(ht_sh("cat %s >>%s", g_log, ht_path("prefix.lcmlog")), 0);
    assert_int_equal(host_sim(ht_path("prefix.lcmlog"), ht_path("prefix.json"), ""), 0);
    assert_int_equal(ht_load_result(ht_path("prefix.json"), &r), 0);
    assert_int_equal(input_num(&r, "bad_config"), 8);
    refused = hj_get(r.input, "refused_config");
    assert_true(refused != NULL && refused->type == HJ_ARR && refused->n == 8);
    for (i = 0; i < 8; i++) {
        assert_int_equal(hj_num(hj_at(refused, i), "unit_id", -1), 100 + i);
        assert_int_equal(hj_num(hj_at(refused, i), "count", -1), 1);
    }
    assert_int_equal(input_num(&r, "units_evicted"), 1);
    found = 0;
    for (i = 0; i < r.n; i++) {
        nm = hj_str(r.unit[i].json, "name");
        assert_non_null(nm);
        assert_true(ht_utf8_valid(nm, strlen(nm)));
        if (r.unit[i].unit_id == 1) {
            found = 1;
            assert_true(r.unit[i].samples == l.nimu);
            assert_string_equal(hj_str(r.unit[i].json, "phase"), "running");
            /* cut on a character boundary: whole U+00E9 only, as many as fit */
            assert_int_equal(strlen(nm), 126);
            assert_memory_equal(nm, longname, 126);
        } else {
            assert_non_null(strstr(nm, "\xEF\xBF\xBD")); /* U+FFFD for 0xff, 0xfe, controls */
            assert_null(strchr(nm, 0x1b));
        }
    }
    assert_true(found);
    rep = text_of("report.txt");
    assert_true(ht_utf8_valid(rep, strlen(rep)));
    assert_null(strchr(rep, 0x1b));
    assert_non_null(strstr(rep, "refused imu_config_t by unit_id: 100 (1)"));
    free(rep);
    ht_free_result(&r);
    log_free(&l);
}

/* The validator itself is strict: what it must refuse, and accept. */
static void test_strict_validator(void **state)
{
    static const char *const bad[] = {
        "",  "{", "{\"a\": 1,}", "[1,]", "{\"a\": NaN}", "{\"a\": Infinity}", "[01]", "[+1]",
        "[1.]", "[.5]", "[1e]", "{\"a\" 1}", "{'a': 1}", "[\"\x01\"]", "[\"\\x\"]",
        "[\"\\ud800\"]", "[\"\\udc00\"]", "[\"\\ud800\\u0041\"]", "[\"\xff\"]",
        "[\"\xc0\xaf\"]", "[\"\xed\xa0\x80\"]", "[\"\xf4\x90\x80\x80\"]", "[\"\xc3\"]",
        "{\"a\": 1, \"a\": 2}", "[1] [2]", "[true false]", "[nul]", "\xEF\xBB\xBF[1]",
        "[\"\xe2\x82\"]",
    };
    static const char *const good[] = {
        "{}", "[]", "0", "-0.5e-3", "\"\"", "[1, 2.5, -3e+8, true, false, null]",
        "{\"a\": {\"b\": [\"\\u00e9\\ud83d\\ude00\\n\\\"\"]}}", "[\"\xc3\xa9\xe2\x82\xac\xf0\x9f\x98\x80\"]",
        " \r\n\t{\"a\": 1} ",
    };
    char err[128];
    size_t i;
    (void)state;
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        if (ht_json_strict(bad[i], strlen(bad[i]), err, sizeof err) == 0) {
            fail_msg("accepted invalid JSON #%zu: %s", i, bad[i]);
        }
    }
    for (i = 0; i < sizeof good / sizeof good[0]; i++) {
        if (ht_json_strict(good[i], strlen(good[i]), err, sizeof err) != 0) {
            fail_msg("refused valid JSON #%zu (%s): %s", i, good[i], err);
        }
    }
}

/* -------------------------------------------------------------- class 6 */

/* A NUL byte inside a --config line: an error at file:line (it used to end
 * the line silently, hiding the rest of it). */
static void test_nul_byte_in_config_line(void **state)
{
    static const char text[] = "grade nav\nsigma0 acc.bias.x 0.01\0 sigma0 acc.bias.y 1e9\n";
    FILE *f = fopen(ht_path("nul.conf"), "wb");
    char *t;
    (void)state;
    assert_non_null(f);
    assert_int_equal(fwrite(text, 1, sizeof text - 1, f), sizeof text - 1);
    fclose(f);
    assert_int_equal(ht_sh(LIMIT " %s --log %s --config %s --quiet 2>%s", HT_HOST_SIM, g_log,
                           ht_path("nul.conf"), ht_path("nul.txt")),
                     2);
    t = text_of("nul.txt");
    if (strstr(t, "nul.conf:2: a NUL byte") == NULL) {
        fail_msg("message: %s", t);
    }
    free(t);
}

/* -------------------------------------------------------------- class 7 */

/* A fake lcm-logger first on PATH (as LCM's Python package installs one)
 * that ignores SIGINT and SIGTERM: the scripts do not pick it up, and a
 * helper that ignores signals is still stopped, within a bound. */
static void test_shadowed_lcm_logger(void **state)
{
    char fake[400], lib[400];
    FILE *f;
    int rc;
    char *t;
    (void)state;
    snprintf(fake, sizeof fake, "%s", ht_path("fakebin"));
    snprintf(lib, sizeof lib, "%s/../../scripts/lcm_tools.sh", HOST_TEST_DIR);
    assert_int_equal(ht_sh("mkdir -p %s", fake), 0);
    f = fopen(ht_path("fakebin/lcm-logger"), "w");
    assert_non_null(f);
    fputs("#!/bin/sh\n# as a Python wrapper in the background: deaf to INT (and TERM here)\n"
          "trap '' INT TERM\nwhile :; do sleep 1; done\n",
          f);
    fclose(f);
    assert_int_equal(ht_sh("chmod +x %s/lcm-logger", fake), 0);
    /* the tool of the LCM built against, not the first on PATH */
    rc = ht_sh("PATH=%s:$PATH bash -c '. %s; lcm_tool lcm-logger' >%s", fake, lib,
               ht_path("tool.txt"));
    t = text_of("tool.txt");
    printf("    lcm-logger first on PATH: %s/lcm-logger (a script); lcm_tool: %s", fake,
           rc == 0 ? t : "(none: liblcm-bin not installed)\n");
    if (rc == 0) {
        assert_null(strstr(t, fake));
        assert_non_null(strstr(t, "/lcm-logger"));
    }
    free(t);
    /* started in the background of a non-interactive shell: stop_helper
     * ends it (SIGTERM ignored, then SIGKILL), bounded_wait gives up */
    rc = ht_sh_bounded(30,
                       "PATH=%s:$PATH bash -c '. %s; lcm-logger & p=$!; sleep 0.3; "
                       "stop_helper $p 1; echo stop=$?; lcm-logger & q=$!; "
                       "bounded_wait $q 1 fake-logger; echo wait=$?' >%s 2>&1",
                       fake, lib, ht_path("stop.txt"));
    t = text_of("stop.txt");
    if (rc != 0 || strstr(t, "stop=1") == NULL || strstr(t, "wait=124") == NULL ||
        strstr(t, "fake-logger: still running after 1 s: killed") == NULL) {
        fail_msg("helper not stopped within its bound (status %d): %s", rc, t);
    }
    free(t);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_option_has_a_range),
        cmocka_unit_test(test_unbounded_and_wrong_kinds_of_file),
        cmocka_unit_test(test_flipped_utime_bits),
        cmocka_unit_test(test_300_bit_flips_in_event_headers),
        cmocka_unit_test(test_foreign_configs_and_hostile_names),
        cmocka_unit_test(test_strict_validator),
        cmocka_unit_test(test_nul_byte_in_config_line),
        cmocka_unit_test(test_shadowed_lcm_logger),
    };
    return cmocka_run_group_tests_name("host: hostile input, round two (issue 13)", tests,
                                       setup_log, teardown_log);
}

/* test_host_log.c - LCM log files: what sch_transport writes is the
 * lcm-logger format (LCM's own reader reads it back), and the defensive
 * reader (port/host/sch_logread.h) survives damaged files: garbage between
 * events, a broken sync word, absurd lengths, a truncated last event. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <lcm/eventlog.h>
#include "ht_util.h"
#include "sch_logread.h"
#include "sch_transport.h"

#define N_EVENTS 20

static void payload(int k, uint8_t *p, int *len)
{
    int i;
    *len = 10 + 7 * k;
    for (i = 0; i < *len; i++) {
        p[i] = (uint8_t)(k * 31 + i);
    }
}

static void write_log(const char *path)
{
    char err[256];
    sch_transport_t *t = sch_open_log(path, 1, err, sizeof err);
    uint8_t p[256];
    int k, len;
    assert_non_null(t);
    for (k = 0; k < N_EVENTS; k++) {
        payload(k, p, &len);
        assert_int_equal(sch_publish(t, k % 2 ? "SELFCAL_IMU_RAW" : "CH_B", p, len, 1000 + k), 0);
    }
    sch_close(t);
}

/* Byte offset of event k in the undamaged file. */
static long offset_of(int k)
{
    long off = 0;
    int i, len;
    uint8_t p[256];
    for (i = 0; i < k; i++) {
        payload(i, p, &len);
        off += 28 + (i % 2 ? 15 : 4) + len;
    }
    return off;
}

static void test_written_log_is_lcm_logger_format(void **state)
{
    const char *path = ht_path("a.lcmlog");
    lcm_eventlog_t *l;
    lcm_eventlog_event_t *e;
    uint8_t p[256];
    int k = 0, len;
    (void)state;
    write_log(path);
    l = lcm_eventlog_create(path, "r");
    assert_non_null(l);
    while ((e = lcm_eventlog_read_next_event(l)) != NULL) {
        payload(k, p, &len);
        assert_int_equal(e->eventnum, k);
        assert_int_equal(e->timestamp, 1000 + k);
        assert_int_equal(e->datalen, len);
        assert_memory_equal(e->data, p, (size_t)len);
        assert_string_equal(e->channel, k % 2 ? "SELFCAL_IMU_RAW" : "CH_B");
        lcm_eventlog_free_event(e);
        k++;
    }
    lcm_eventlog_destroy(l);
    assert_int_equal(k, N_EVENTS);
}

/* Reads a file, returns the bitmask of the events recovered intact. */
static uint32_t read_back(const char *path, sch_logread_t *lr)
{
    uint32_t seen = 0;
    uint8_t p[256];
    int len;
    assert_int_equal(sch_logread_open(lr, path), 0);
    while (sch_logread_next(lr) == 1) {
        const int k = (int)(lr->timestamp - 1000);
        assert_true(k >= 0 && k < N_EVENTS);
        payload(k, p, &len);
        assert_int_equal(lr->datalen, len);
        assert_memory_equal(lr->data, p, (size_t)len);
        assert_int_equal(lr->eventnum, k);
        seen |= 1u << k;
    }
    return seen;
}

static void damage(const char *src, const char *dst, void (*fn)(char *buf, size_t *n))
{
    size_t n = 0;
    char *buf = ht_slurp(src, &n);
    FILE *f;
    assert_non_null(buf);
    buf = realloc(buf, n + 4096);
    assert_non_null(buf);
    fn(buf, &n);
    f = fopen(dst, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(buf, 1, n, f), n);
    fclose(f);
    free(buf);
}

static void garbage_between_3_and_4(char *buf, size_t *n)
{
    const long at = offset_of(4);
    memmove(buf + at + 100, buf + at, *n - (size_t)at);
    memset(buf + at, 0xED, 100); /* looks almost like sync words */
    *n += 100;
}

static void broken_sync_of_6(char *buf, size_t *n)
{
    (void)n;
    buf[offset_of(6) + 1] ^= 0x55;
}

static void absurd_length_of_8(char *buf, size_t *n)
{
    (void)n;
    memset(buf + offset_of(8) + 24, 0x7F, 4); /* data length 2 GB */
}

static void negative_channel_length_of_10(char *buf, size_t *n)
{
    (void)n;
    memset(buf + offset_of(10) + 20, 0xFF, 4);
}

static void truncated_last(char *buf, size_t *n)
{
    *n -= 5;
}

static void test_reader_survives_damage(void **state)
{
    const char *good = ht_path("a.lcmlog"), *bad = ht_path("bad.lcmlog");
    const uint32_t all = (1u << N_EVENTS) - 1;
    sch_logread_t lr;
    uint32_t seen;
    (void)state;
    write_log(good);
    seen = read_back(good, &lr);
    assert_int_equal(seen, all);
    assert_int_equal(lr.resyncs, 0);
    assert_int_equal(lr.truncated, 0);
    sch_logread_close(&lr);

    damage(good, bad, garbage_between_3_and_4);
    seen = read_back(bad, &lr);
    assert_int_equal(seen, all); /* nothing lost but the garbage */
    assert_int_equal(lr.resyncs, 1);
    assert_int_equal(lr.skipped_bytes, 100);
    sch_logread_close(&lr);

    damage(good, bad, broken_sync_of_6);
    seen = read_back(bad, &lr);
    assert_int_equal(seen, all & ~(1u << 6));
    assert_true(lr.resyncs >= 1);
    sch_logread_close(&lr);

    damage(good, bad, absurd_length_of_8);
    seen = read_back(bad, &lr);
    assert_int_equal(seen, all & ~(1u << 8));
    sch_logread_close(&lr);

    damage(good, bad, negative_channel_length_of_10);
    seen = read_back(bad, &lr);
    assert_int_equal(seen, all & ~(1u << 10));
    sch_logread_close(&lr);

    damage(good, bad, truncated_last);
    seen = read_back(bad, &lr);
    assert_int_equal(seen, all & ~(1u << (N_EVENTS - 1)));
    assert_int_equal(lr.truncated, 1);
    sch_logread_close(&lr);
}

static void test_empty_and_missing_files(void **state)
{
    sch_logread_t lr;
    FILE *f = fopen(ht_path("empty.lcmlog"), "wb");
    char err[256];
    (void)state;
    assert_non_null(f);
    fclose(f);
    assert_int_equal(sch_logread_open(&lr, ht_path("empty.lcmlog")), 0);
    assert_int_equal(sch_logread_next(&lr), 0);
    assert_int_equal(lr.truncated, 0);
    sch_logread_close(&lr);
    assert_int_equal(sch_logread_open(&lr, ht_path("missing.lcmlog")), -1);
    assert_null(sch_open_log(ht_path("missing.lcmlog"), 0, err, sizeof err));
    assert_non_null(strstr(err, "cannot open log file"));
}

/* The transport delivers only the subscribed channels, counts the rest. */
static void count_message(void *user, const char *channel, const uint8_t *data, int len)
{
    int *n = user;
    assert_string_equal(channel, "SELFCAL_IMU_RAW");
    assert_non_null(data);
    assert_true(len > 0);
    (*n)++;
}

static void test_transport_filters_channels(void **state)
{
    char err[256];
    sch_transport_t *t;
    sch_transport_stats_t st;
    int got = 0, rc;
    (void)state;
    write_log(ht_path("a.lcmlog"));
    t = sch_open_log(ht_path("a.lcmlog"), 0, err, sizeof err);
    assert_non_null(t);
    assert_int_equal(sch_subscribe(t, "SELFCAL_(IMU_RAW|TEMPERATURE)", 100, NULL, NULL), -1);
    assert_int_equal(sch_subscribe(t, "SELFCAL_(IMU_RAW|TEMPERATURE)", 100, count_message, &got),
                     0);
    while ((rc = sch_poll(t, 0)) == 1) {
    }
    assert_int_equal(rc, -1);
    sch_stats(t, &st);
    assert_int_equal(got, N_EVENTS / 2);
    assert_int_equal(st.events, N_EVENTS);
    assert_int_equal(st.other_channels, N_EVENTS / 2); /* CH_B */
    assert_true(sch_progress(t) == 1.0);
    sch_close(t);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_written_log_is_lcm_logger_format),
        cmocka_unit_test(test_reader_survives_damage),
        cmocka_unit_test(test_empty_and_missing_files),
        cmocka_unit_test(test_transport_filters_channels),
    };
    return cmocka_run_group_tests_name("host: LCM log files", tests, NULL, NULL);
}

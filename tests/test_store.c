/* test_store.c - the two-slot persistent record (sc_store.h) on a fake
 * storage device that can lose power at any byte of an erase or a program:
 * after a cut at EVERY byte offset of a save, a valid record (the old one,
 * or the new one once its commit word is complete) always loads and a torn
 * one is never taken for valid; then the typed helpers for the result and
 * checkpoints, and every error path. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "sc_store.h"
#include "sc_instance.h"

/* ------------------------------------------------------------ fake device */

#define DEV_SIZE (128u * 1024u)

typedef struct {
    uint8_t mem[DEV_SIZE];
    int nor;           /* 1: NOR flash (erase to 0xFF, program clears bits only) */
    long budget;       /* byte events (erased or programmed bytes) until the cut; < 0 none */
    int partial;       /* the byte being written at the cut ends half-way */
    int dead;          /* power is off: every call fails until reboot */
    long events;       /* byte events so far */
    int fail_read;     /* reads fail */
    int bad_prog;      /* a program over non-erased bits (a store bug on NOR) */
    uint64_t rng;
    long reads, progs, erases;
} dev_t;

static dev_t dev;

static uint8_t dev_rand(void)
{
    dev.rng = dev.rng * 6364136223846793005ull + 1442695040888963407ull;
    return (uint8_t)(dev.rng >> 56);
}

/* One byte event; returns 0 if the byte was written completely. */
static int dev_event(uint32_t addr, uint8_t value)
{
    if (dev.budget == 0) {
        if (dev.partial) {
            /* NOR: bits only go 1 -> 0 while programming, 0 -> 1 while
             * erasing, so a half-done byte lies between old and new */
            const uint8_t r = dev_rand(), old = dev.mem[addr];
            dev.mem[addr] = dev.nor ? (value == 0xFF ? (uint8_t)(old | r) : (uint8_t)(old & (value | r)))
                                    : r;
        }
        dev.dead = 1;
        return -1;
    }
    if (dev.budget > 0) {
        dev.budget--;
    }
    dev.events++;
    dev.mem[addr] = value;
    return 0;
}

static int dev_read(void *ctx, uint32_t addr, void *buf, uint32_t len)
{
    assert_ptr_equal(ctx, &dev);
    dev.reads++;
    if (dev.dead || dev.fail_read || addr > DEV_SIZE || len > DEV_SIZE - addr || len == 0u
        || len > SC_STORE_CHUNK) {
        return -1;
    }
    memcpy(buf, dev.mem + addr, len);
    return 0;
}

static uint32_t g_prog_size = 1;

static int dev_prog(void *ctx, uint32_t addr, const void *buf, uint32_t len)
{
    const uint8_t *p = buf;
    uint32_t i;
    assert_ptr_equal(ctx, &dev);
    dev.progs++;
    /* the callback contract of sc_store.h */
    assert_int_equal(addr % g_prog_size, 0);
    assert_int_equal(len % g_prog_size, 0);
    assert_true(len > 0u && len <= SC_STORE_CHUNK);
    assert_int_equal((uintptr_t)buf % 8u, 0);
    if (dev.dead || addr > DEV_SIZE || len > DEV_SIZE - addr) {
        return -1;
    }
    for (i = 0; i < len; i++) {
        if (dev.nor && (dev.mem[addr + i] & p[i]) != p[i]) {
            dev.bad_prog++;
        }
        if (dev_event(addr + i, dev.nor ? (uint8_t)(dev.mem[addr + i] & p[i]) : p[i]) != 0) {
            return -1;
        }
    }
    return 0;
}

static int dev_erase(void *ctx, uint32_t addr, uint32_t len)
{
    uint32_t i;
    assert_ptr_equal(ctx, &dev);
    dev.erases++;
    if (dev.dead || addr % 4096u != 0u || len % 4096u != 0u || addr > DEV_SIZE
        || len > DEV_SIZE - addr) {
        return -1;
    }
    for (i = 0; i < len; i++) {
        if (dev_event(addr + i, 0xFF) != 0) {
            return -1;
        }
    }
    return 0;
}

static void dev_reset(int nor)
{
    memset(&dev, 0, sizeof dev);
    memset(dev.mem, nor ? 0xFF : 0x00, sizeof dev.mem);
    dev.nor = nor;
    dev.budget = -1;
    dev.rng = 12345;
}

/* Power comes back: the memory keeps what it had. */
static void dev_reboot(void)
{
    dev.dead = 0;
    dev.budget = -1;
}

static sc_store_cfg_t make_cfg(int nor, uint32_t base, uint32_t slot_size, uint32_t prog_size)
{
    sc_store_cfg_t c;
    memset(&c, 0, sizeof c);
    c.context = &dev;
    c.read = dev_read;
    c.prog = dev_prog;
    c.erase = nor ? dev_erase : NULL;
    c.slot_addr[0] = base;
    c.slot_addr[1] = base + slot_size;
    c.slot_size = slot_size;
    c.prog_size = prog_size;
    g_prog_size = prog_size;
    return c;
}

static void fill(uint8_t *p, uint32_t n, uint32_t seed)
{
    uint32_t i, x = seed * 2654435761u + 1u;
    for (i = 0; i < n; i++) {
        x = x * 1103515245u + 12345u;
        p[i] = (uint8_t)(x >> 23);
    }
}

/* --------------------------------------------------------------- basics */

static void test_roundtrip_alternates_slots(void **state)
{
    static uint8_t a[500], b[500];
    sc_store_cfg_t cfg;
    sc_store_info_t info;
    uint32_t len = 0, k;
    (void)state;
    dev_reset(1);
    cfg = make_cfg(1, 0, 4096, 4);
    assert_int_equal(sc_store_find(&cfg, 7, &info), SC_E_STATE);
    for (k = 1; k <= 5; k++) {
        fill(a, sizeof a, k);
        assert_int_equal(sc_store_save(&cfg, 7, a, (uint32_t)sizeof a - k), SC_OK);
        memset(b, 0, sizeof b);
        assert_int_equal(sc_store_load(&cfg, 7, b, sizeof b, &len, &info), SC_OK);
        assert_int_equal(len, sizeof a - k);
        assert_memory_equal(a, b, len);
        assert_int_equal(info.seq, k);
        assert_int_equal(info.slot, (int)((k - 1) % 2));
        assert_int_equal(info.addr, cfg.slot_addr[info.slot] + sc_store_payload_offset(&cfg));
    }
    assert_int_equal(dev.bad_prog, 0);
    /* an empty record is a record */
    assert_int_equal(sc_store_save(&cfg, 8, NULL, 0), SC_OK);
    assert_int_equal(sc_store_load(&cfg, 8, NULL, 0, &len, &info), SC_OK);
    assert_int_equal(len, 0);
    /* clear: nothing stored */
    assert_int_equal(sc_store_clear(&cfg), SC_OK);
    assert_int_equal(sc_store_load(&cfg, 7, b, sizeof b, &len, &info), SC_E_STATE);
}

static void test_layout_is_documented_one(void **state)
{
    static const uint8_t payload[] = "selfcal";
    sc_store_cfg_t cfg;
    const uint8_t *s;
    (void)state;
    dev_reset(1);
    cfg = make_cfg(1, 8192, 4096, 8);
    assert_int_equal(sc_store_payload_offset(&cfg), 40); /* commit 8, header 28 -> 40 */
    assert_int_equal(sc_store_capacity(&cfg), 4096 - 40);
    assert_int_equal(sc_store_save(&cfg, 3, payload, sizeof payload), SC_OK);
    s = dev.mem + 8192;
    /* commit word, padding, magic "SCR1", version 1 | header size 28 << 16, type, len, seq */
    assert_int_equal(s[0] | s[1] << 8 | s[2] << 16 | (uint32_t)s[3] << 24, SC_STORE_COMMIT);
    assert_int_equal(s[4] & s[5] & s[6] & s[7], 0xFF);
    assert_memory_equal(s + 8, "SCR1", 4);
    assert_int_equal(s[12], 1);
    assert_int_equal(s[14], 28);
    assert_int_equal(s[16], 3);
    assert_int_equal(s[20], sizeof payload);
    assert_int_equal(s[24], 1);
    assert_memory_equal(s + 40, payload, sizeof payload);
    /* zlib CRC-32 of "selfcal\0" */
    {
        uint32_t c = 0xFFFFFFFFu, i;
        int b;
        for (i = 0; i < sizeof payload; i++) {
            c ^= payload[i];
            for (b = 0; b < 8; b++) {
                c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
            }
        }
        c = ~c;
        assert_int_equal(s[28] | s[29] << 8 | s[30] << 16 | (uint32_t)s[31] << 24, c);
    }
    /* the commit word holds no erased-looking byte */
    assert_true((SC_STORE_COMMIT & 0xFFu) != 0xFFu && (SC_STORE_COMMIT & 0xFFu) != 0u);
    assert_true((SC_STORE_COMMIT >> 24) != 0xFFu && (SC_STORE_COMMIT >> 24) != 0u);
    assert_true(((SC_STORE_COMMIT >> 8) & 0xFFu) != 0xFFu && ((SC_STORE_COMMIT >> 8) & 0xFFu) != 0u);
    assert_true(((SC_STORE_COMMIT >> 16) & 0xFFu) != 0xFFu && ((SC_STORE_COMMIT >> 16) & 0xFFu) != 0u);
}

/* ------------------------------------------------------------ power cuts */

typedef struct {
    long cuts, old_loaded, new_loaded, empty;
} cut_stats_t;

/*
 * Two records in place (older in one slot, newest `a` in the other, or
 * none when first), then a save of `b` cut after every byte event from 0
 * to the end (step 1, or `stride` in [stride_from, stride_to)). After each
 * cut and a reboot: the load returns a or (only once the save finished all
 * its bytes but the read-back) b, byte for byte, never anything else;
 * then a new save works and loads.
 */
static void cut_everywhere(int nor, int partial, uint32_t prog_size, uint32_t slot_size,
                           uint32_t len, int first, long stride, cut_stats_t *cs)
{
    static uint8_t a[40000], b[40000], c[40000], got[40000], snapshot[DEV_SIZE];
    sc_store_cfg_t cfg;
    sc_store_info_t info;
    uint32_t glen;
    const uint32_t commit_unit = prog_size > 4u ? prog_size : 4u;
    const size_t used = 4096u + 2u * slot_size;
    long total, k;
    sc_status_t st;
    assert_true(len <= sizeof a);
    assert_true(used <= DEV_SIZE);
    dev_reset(nor);
    cfg = make_cfg(nor, 4096, slot_size, prog_size);
    fill(a, len, 1);
    fill(b, len, 2);
    fill(c, len, 3);
    if (!first) {
        fill(got, len, 9);
        assert_int_equal(sc_store_save(&cfg, 5, got, len), SC_OK); /* the older one */
        assert_int_equal(sc_store_save(&cfg, 5, a, len), SC_OK);
    }
    memcpy(snapshot, dev.mem, used);
    /* how many byte events an uninterrupted save takes */
    dev.events = 0;
    assert_int_equal(sc_store_save(&cfg, 5, b, len), SC_OK);
    total = dev.events;
    assert_int_equal(dev.bad_prog, 0);
    memset(cs, 0, sizeof *cs);
    for (k = 0; k <= total; k++) {
        if (stride > 1 && k % stride != 0 && k < total - 512 && k != total) {
            continue; /* strided except the last 512 events (payload end, header, commit) */
        }
        memcpy(dev.mem, snapshot, used);
        dev.budget = k;
        dev.partial = partial;
        dev.dead = 0;
        st = sc_store_save(&cfg, 5, b, len);
        assert_int_equal(st, k < total ? SC_E_IO : SC_OK);
        dev_reboot();
        cs->cuts++;
        memset(got, 0, len);
        st = sc_store_load(&cfg, 5, got, sizeof got, &glen, &info);
        if (first && st == SC_E_STATE) {
            assert_true(k < total);
            cs->empty++;
        } else {
            assert_int_equal(st, SC_OK);
            assert_int_equal(glen, len);
            if (memcmp(got, b, len) == 0) {
                /* the new record: only once the commit word is complete (its
                 * unit's 0xFF padding, if any, comes after it; the last byte
                 * may also have come out right by chance in a partial cut) */
                assert_true(k >= total - (long)(commit_unit - 4u) - (partial ? 1 : 0));
                cs->new_loaded++;
            } else {
                assert_memory_equal(got, a, len);
                assert_true(k < total);
                cs->old_loaded++;
            }
        }
        /* life goes on: the next save lands and is the one that loads */
        assert_int_equal(sc_store_save(&cfg, 5, c, len), SC_OK);
        assert_int_equal(sc_store_load(&cfg, 5, got, sizeof got, &glen, &info), SC_OK);
        assert_memory_equal(got, c, len);
    }
    assert_int_equal(dev.bad_prog, 0);
}

static void test_power_cut_every_byte_nor(void **state)
{
    const uint32_t psz[] = {1, 4, 8};
    cut_stats_t cs;
    int i, partial;
    (void)state;
    for (partial = 0; partial < 2; partial++) {
        for (i = 0; i < 3; i++) {
            cut_everywhere(1, partial, psz[i], 4096, 301, 0, 1, &cs);
            /* 4096 erase + 301 payload (padded) + 28 header + commit events */
            assert_true(cs.cuts > 4096 + 301 + 28);
            assert_true(cs.new_loaded >= 1 && cs.old_loaded == cs.cuts - cs.new_loaded);
        }
    }
    printf("    NOR flash, prog 1/4/8, clean and half-programmed cuts: %ld cuts each, "
           "old record after every torn save\n", cs.cuts);
}

static void test_power_cut_every_byte_overwrite_in_place(void **state)
{
    cut_stats_t cs;
    int partial;
    (void)state;
    for (partial = 0; partial < 2; partial++) {
        cut_everywhere(0, partial, 1, 1024, 301, 0, 1, &cs);
        assert_true(cs.cuts > 301 + 28 + 4);
        assert_int_equal(cs.old_loaded, cs.cuts - cs.new_loaded);
    }
}

static void test_power_cut_first_save_never_gives_garbage(void **state)
{
    cut_stats_t cs;
    (void)state;
    cut_everywhere(1, 1, 4, 4096, 301, 1, 1, &cs);
    assert_int_equal(cs.old_loaded, 0);
    assert_int_equal(cs.empty, cs.cuts - cs.new_loaded);
    cut_everywhere(0, 1, 1, 1024, 301, 1, 1, &cs);
    assert_int_equal(cs.empty, cs.cuts - cs.new_loaded);
}

/* The typed result record, every byte. */
static void test_power_cut_every_byte_result_record(void **state)
{
    cut_stats_t cs;
    (void)state;
    cut_everywhere(1, 1, 4, 4096, (uint32_t)sizeof(sc_store_result_t), 0, 1, &cs);
    printf("    result record (%u bytes): %ld cuts, %ld old, %ld new\n",
           (unsigned)sizeof(sc_store_result_t), cs.cuts, cs.old_loaded, cs.new_loaded);
    assert_true(cs.new_loaded >= 1);
}

/* A checkpoint-sized record: every byte of the program phase's last 512
 * events (payload end, header, commit) and every 37th event before. */
static void test_power_cut_checkpoint_sized(void **state)
{
    cut_stats_t cs;
    const uint32_t len = (uint32_t)sc_checkpoint_size();
    uint32_t slot = 4096;
    (void)state;
    while (slot < len + 64) {
        slot += 4096;
    }
    cut_everywhere(1, 1, 8, slot, len, 0, 37, &cs);
    printf("    checkpoint-sized record (%u bytes, slot %u): %ld cuts\n", len, slot, cs.cuts);
    assert_true(cs.new_loaded >= 1);
}

/* Random garbage in a slot is never a record. */
static void test_garbage_is_never_valid(void **state)
{
    sc_store_cfg_t cfg;
    sc_store_info_t info;
    int k;
    (void)state;
    dev_reset(1);
    cfg = make_cfg(1, 0, 4096, 4);
    for (k = 0; k < 2000; k++) {
        uint32_t i;
        for (i = 0; i < 2 * 4096; i++) {
            dev.mem[i] = dev_rand();
        }
        if (k & 1) {
            /* even with the commit word in place */
            dev.mem[0] = 0xA5;
            dev.mem[1] = 0xC3;
            dev.mem[2] = 0x3C;
            dev.mem[3] = 0x5A;
        }
        assert_int_not_equal(sc_store_find(&cfg, 5, &info), SC_OK);
    }
}

/* -------------------------------------------------- corruption, errors */

static void test_corruption_falls_back_to_older_record(void **state)
{
    static uint8_t a[200], b[200], got[200];
    sc_store_cfg_t cfg;
    sc_store_info_t info;
    uint32_t len;
    (void)state;
    dev_reset(1);
    cfg = make_cfg(1, 0, 4096, 4);
    fill(a, sizeof a, 1);
    fill(b, sizeof b, 2);
    assert_int_equal(sc_store_save(&cfg, 5, a, sizeof a), SC_OK);
    assert_int_equal(sc_store_save(&cfg, 5, b, sizeof b), SC_OK);
    /* one bit of the newest payload flips: the older record loads */
    dev.mem[4096 + 32 + 100] ^= 0x10;
    assert_int_equal(sc_store_load(&cfg, 5, got, sizeof got, &len, &info), SC_OK);
    assert_memory_equal(got, a, sizeof a);
    assert_int_equal(info.seq, 1);
    /* the older one's header too: nothing valid left, CRC error */
    dev.mem[4 + 12] ^= 0x01;
    assert_int_equal(sc_store_load(&cfg, 5, got, sizeof got, &len, &info), SC_E_CRC);
    /* the next save repairs: it goes to a slot without a valid record */
    assert_int_equal(sc_store_save(&cfg, 5, b, sizeof b), SC_OK);
    assert_int_equal(sc_store_load(&cfg, 5, got, sizeof got, &len, &info), SC_OK);
    assert_memory_equal(got, b, sizeof b);
}

static void test_other_type_and_version_are_format_errors(void **state)
{
    static uint8_t a[64], got[64];
    sc_store_cfg_t cfg;
    sc_store_info_t info;
    uint32_t len;
    (void)state;
    dev_reset(1);
    cfg = make_cfg(1, 0, 4096, 1);
    fill(a, sizeof a, 1);
    assert_int_equal(sc_store_save(&cfg, 5, a, sizeof a), SC_OK);
    assert_int_equal(sc_store_load(&cfg, 6, got, sizeof got, &len, &info), SC_E_FORMAT);
    /* too small a buffer: SC_E_ARG with the length needed */
    assert_int_equal(sc_store_load(&cfg, 5, got, 10, &len, &info), SC_E_ARG);
    assert_int_equal(len, sizeof a);
    /* a future version (header CRC fixed up) is not read */
    {
        uint8_t *h = dev.mem + 4;
        uint32_t c = 0xFFFFFFFFu, i;
        int b;
        h[4] = 2;
        for (i = 0; i < 24; i++) {
            c ^= h[i];
            for (b = 0; b < 8; b++) {
                c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
            }
        }
        c = ~c;
        h[24] = (uint8_t)c;
        h[25] = (uint8_t)(c >> 8);
        h[26] = (uint8_t)(c >> 16);
        h[27] = (uint8_t)(c >> 24);
        assert_int_equal(sc_store_load(&cfg, 5, got, sizeof got, &len, &info), SC_E_FORMAT);
    }
}

static void test_bad_config_and_io_errors(void **state)
{
    static uint8_t a[64];
    sc_store_cfg_t cfg, bad;
    sc_store_info_t info;
    uint32_t len;
    (void)state;
    dev_reset(1);
    cfg = make_cfg(1, 0, 4096, 4);
    fill(a, sizeof a, 1);
    assert_int_equal(sc_store_save(NULL, 5, a, sizeof a), SC_E_ARG);
    assert_int_equal(sc_store_find(&cfg, 5, NULL), SC_E_ARG);
    bad = cfg;
    bad.read = NULL;
    assert_int_equal(sc_store_save(&bad, 5, a, sizeof a), SC_E_ARG);
    bad = cfg;
    bad.prog_size = 3;
    assert_int_equal(sc_store_save(&bad, 5, a, sizeof a), SC_E_ARG);
    bad = cfg;
    bad.prog_size = 2 * SC_STORE_CHUNK;
    assert_int_equal(sc_store_save(&bad, 5, a, sizeof a), SC_E_ARG);
    bad = cfg;
    bad.slot_addr[1] = 2048; /* overlapping slots */
    assert_int_equal(sc_store_save(&bad, 5, a, sizeof a), SC_E_ARG);
    bad = cfg;
    bad.slot_size = 16; /* no room for the header */
    assert_int_equal(sc_store_find(&bad, 5, &info), SC_E_ARG);
    bad = cfg;
    bad.slot_addr[1] = UINT32_MAX - 100;
    assert_int_equal(sc_store_find(&bad, 5, &info), SC_E_ARG);
    assert_int_equal(sc_store_save(&cfg, 5, NULL, 4), SC_E_ARG);
    assert_int_equal(sc_store_save(&cfg, 5, a, sc_store_capacity(&cfg) + 1), SC_E_ARG);
    assert_int_equal(sc_store_payload_offset(NULL), 0);
    assert_int_equal(sc_store_capacity(&bad), 0);
    /* a failing device */
    assert_int_equal(sc_store_save(&cfg, 5, a, sizeof a), SC_OK);
    dev.fail_read = 1;
    assert_int_equal(sc_store_find(&cfg, 5, &info), SC_E_IO);
    assert_int_equal(sc_store_save(&cfg, 5, a, sizeof a), SC_E_IO);
    dev.fail_read = 0;
    dev.dead = 1;
    assert_int_equal(sc_store_clear(&cfg), SC_E_IO);
    dev.dead = 0;
    assert_int_equal(sc_store_load(&cfg, 5, a, sizeof a, &len, &info), SC_OK);
}

/* A medium that accepts the write but keeps nothing is an I/O error. */
static int prog_drop(void *ctx, uint32_t addr, const void *buf, uint32_t len)
{
    (void)ctx;
    (void)addr;
    (void)buf;
    (void)len;
    return 0;
}

static void test_silently_lost_write_is_detected(void **state)
{
    static uint8_t a[64];
    sc_store_cfg_t cfg;
    (void)state;
    dev_reset(1);
    cfg = make_cfg(1, 0, 4096, 4);
    cfg.prog = prog_drop;
    fill(a, sizeof a, 1);
    assert_int_equal(sc_store_save(&cfg, 5, a, sizeof a), SC_E_IO);
}

/* Storage that changes under a load (or a disturbed read): the copy in RAM
 * does not match the record's CRC, and the load says so. */
static uint32_t flaky_addr;
static int flaky_reads;
static int read_flaky(void *ctx, uint32_t addr, void *buf, uint32_t len)
{
    const int rc = dev_read(ctx, addr, buf, len);
    if (rc == 0 && addr == flaky_addr && ++flaky_reads == 2) {
        ((uint8_t *)buf)[0] ^= 0x01; /* the second read of the payload's first chunk */
    }
    return rc;
}

static void test_payload_changing_under_load_is_caught(void **state)
{
    static uint8_t a[200], got[200];
    sc_store_cfg_t cfg;
    sc_store_info_t info;
    uint32_t len;
    (void)state;
    dev_reset(1);
    cfg = make_cfg(1, 0, 4096, 4);
    fill(a, sizeof a, 1);
    assert_int_equal(sc_store_save(&cfg, 5, a, sizeof a), SC_OK);
    assert_int_equal(sc_store_find(&cfg, 5, &info), SC_OK);
    flaky_addr = info.addr;
    flaky_reads = 0;
    cfg.read = read_flaky;
    assert_int_equal(sc_store_load(&cfg, 5, got, sizeof got, &len, &info), SC_E_CRC);
    flaky_reads = 10; /* reads are fine again */
    assert_int_equal(sc_store_load(&cfg, 5, got, sizeof got, &len, &info), SC_OK);
    assert_memory_equal(got, a, sizeof a);
}

/* --------------------------------------------------- result, checkpoint */

static void init_calib(sc_calib_t *c)
{
    sc_config_t cfg;
    int i;
    assert_int_equal(sc_config_default(&cfg, SC_GRADE_NAV), SC_OK);
    for (i = SC_N_NAV; i < SC_N_STATES; i++) {
        cfg.p0[i] = (sc_real_t)(0.01 * i);
    }
    assert_int_equal(sc_init(c, &cfg), SC_OK);
}

static void test_result_roundtrip(void **state)
{
    static sc_calib_t c;
    sc_store_result_t r, back, keep;
    sc_store_cfg_t cfg;
    int i;
    (void)state;
    init_calib(&c);
    dev_reset(1);
    cfg = make_cfg(1, 0, 4096, 8);
    assert_int_equal(sc_store_load_result(&cfg, &back), SC_E_STATE);
    assert_int_equal(sc_store_result_from_calib(&c, &r), SC_OK);
    assert_int_equal(r.layout, SC_STORE_RESULT_LAYOUT);
    for (i = 0; i < SC_N_STATES; i++) {
        assert_true(r.sigma[i] > 0);
        assert_true(i < SC_N_NAV || r.coeffs.p[i] == sc_inspect(&c)->p[i]);
    }
    assert_int_equal(sc_store_save_result(&cfg, &r), SC_OK);
    memset(&back, 0, sizeof back);
    assert_int_equal(sc_store_load_result(&cfg, &back), SC_OK);
    assert_memory_equal(&r, &back, sizeof r);
    /* what navigation mode does with it */
    {
        const int32_t dth[3] = {1000, -2000, 3000}, dv[3] = {10, 20, 98155};
        const sc_real_t T[6] = {30, 30, 30, 31, 31, 31}, Td[6] = {0};
        sc_real_t a[3], b[3], a2[3], b2[3];
        assert_int_equal(sc_compensate(&back.coeffs, (sc_real_t)1e-7, (sc_real_t)1e-6, dth, dv,
                                       (sc_real_t)0.01, T, Td, a, b), SC_OK);
        assert_int_equal(sc_compensate(&r.coeffs, (sc_real_t)1e-7, (sc_real_t)1e-6, dth, dv,
                                       (sc_real_t)0.01, T, Td, a2, b2), SC_OK);
        assert_memory_equal(a, a2, sizeof a);
        assert_memory_equal(b, b2, sizeof b);
    }
    /* another build's layout is refused, *r untouched */
    keep = back;
    r.layout ^= 0x100u;
    assert_int_equal(sc_store_save_result(&cfg, &r), SC_E_ARG);
    assert_int_equal(sc_store_save(&cfg, SC_STORE_TYPE_RESULT, &r, sizeof r), SC_OK);
    assert_int_equal(sc_store_load_result(&cfg, &back), SC_E_FORMAT);
    assert_memory_equal(&back, &keep, sizeof back);
    /* a shorter record too */
    assert_int_equal(sc_store_save(&cfg, SC_STORE_TYPE_RESULT, &keep, sizeof keep - 4), SC_OK);
    assert_int_equal(sc_store_load_result(&cfg, &back), SC_E_FORMAT);
    assert_int_equal(sc_store_result_from_calib(NULL, &r), SC_E_ARG);
    assert_int_equal(sc_store_save_result(&cfg, NULL), SC_E_ARG);
    assert_int_equal(sc_store_load_result(&cfg, NULL), SC_E_ARG);
}

static void test_checkpoint_roundtrip(void **state)
{
    static sc_calib_t c, d;
    static uint8_t scratch[sizeof(sc_calib_t) + 64];
    sc_store_cfg_t cfg;
    uint32_t slot = 4096;
    (void)state;
    init_calib(&c);
    while (slot < sc_checkpoint_size() + 64) {
        slot += 4096;
    }
    dev_reset(1);
    cfg = make_cfg(1, 0, slot, 4);
    assert_true(sizeof scratch >= sc_checkpoint_size());
    assert_int_equal(sc_store_load_checkpoint(&cfg, &d, scratch, sizeof scratch), SC_E_STATE);
    assert_int_equal(sc_store_save_checkpoint(&cfg, &c, scratch, sizeof scratch), SC_OK);
    memset(&d, 0xA5, sizeof d);
    memset(scratch, 0, sizeof scratch);
    assert_int_equal(sc_store_load_checkpoint(&cfg, &d, scratch, sizeof scratch), SC_OK);
    assert_memory_equal(&c, &d, sizeof c);
    /* scratch too small */
    assert_int_equal(sc_store_save_checkpoint(&cfg, &c, scratch, 100), SC_E_ARG);
    assert_int_equal(sc_store_load_checkpoint(&cfg, &d, scratch, 100), SC_E_ARG);
    assert_int_equal(sc_store_save_checkpoint(&cfg, NULL, scratch, sizeof scratch), SC_E_ARG);
    assert_int_equal(sc_store_load_checkpoint(&cfg, &d, NULL, sizeof scratch), SC_E_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_roundtrip_alternates_slots),
        cmocka_unit_test(test_layout_is_documented_one),
        cmocka_unit_test(test_power_cut_every_byte_nor),
        cmocka_unit_test(test_power_cut_every_byte_overwrite_in_place),
        cmocka_unit_test(test_power_cut_first_save_never_gives_garbage),
        cmocka_unit_test(test_power_cut_every_byte_result_record),
        cmocka_unit_test(test_power_cut_checkpoint_sized),
        cmocka_unit_test(test_garbage_is_never_valid),
        cmocka_unit_test(test_corruption_falls_back_to_older_record),
        cmocka_unit_test(test_other_type_and_version_are_format_errors),
        cmocka_unit_test(test_bad_config_and_io_errors),
        cmocka_unit_test(test_silently_lost_write_is_detected),
        cmocka_unit_test(test_payload_changing_under_load_is_caught),
        cmocka_unit_test(test_result_roundtrip),
        cmocka_unit_test(test_checkpoint_roundtrip),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

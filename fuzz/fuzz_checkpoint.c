/* fuzz_checkpoint.c - libFuzzer harness of sc_checkpoint_load.
 *
 * Byte 0 selects the mode:
 *   even: the rest is loaded as a checkpoint as it is (random garbage,
 *         usually of the wrong size): it must be refused (SC_E_FORMAT or
 *         SC_E_CRC) and the instance left untouched;
 *   odd:  a valid checkpoint of a running calibration is corrupted by the
 *         rest (pairs offset16, xor8) without fixing the CRC: it must be
 *         refused, unless the corruption cancelled out (then accepted and
 *         bit-identical), and the instance left untouched.
 * With -DFUZZ_CK_SEMANTIC the CRC is recomputed after the corruption (a
 * checkpoint written by a faulty firmware, or a 2^-32 CRC collision) and
 * the restored instance is run on: that is where a load without semantic
 * validation shows (docs/RELIABILITY.md, finding F1). Not in the default
 * build.
 */
#include <math.h>
#include "fuzz_common.h"
#include "sc_instance.h" /* the inspection header: looks inside sc_calib_t */

#ifndef FUZZ_ENTRY
#define FUZZ_ENTRY LLVMFuzzerTestOneInput
#endif

static sc_calib_t g_ref, g_victim, g_probe;
static uint8_t g_good[sizeof(sc_calib_t) + 64];
static uint8_t g_bad[sizeof(sc_calib_t) + 64];
static size_t g_len;
static int g_ready;

static void prepare(void)
{
    sc_config_t cfg;
    const int32_t th[3] = {0, 0, 0}, dv[3] = {0, 0, 98155};
    const int16_t tc[6] = {6400, 6400, 6400, 6400, 6400, 6400};
    int64_t t = 1000000;
    int32_t k;
    FUZZ_CHECK(sc_config_default(&cfg, SC_GRADE_NAV) == SC_OK);
    cfg.align_s = 1;
    FUZZ_CHECK(sc_init(&g_ref, &cfg) == SC_OK);
    for (k = 1; k <= 400; k++) {
        t += 10000;
        (void)sc_push_imu(&g_ref, t, k, th, dv, 0u);
        if (k % 10 == 0) {
            (void)sc_push_temperature(&g_ref, t, tc, 0u);
        }
        if (sc_pending(&g_ref)) {
            (void)sc_step(&g_ref);
        }
    }
    FUZZ_CHECK(sc_checkpoint_size() <= sizeof g_good);
    FUZZ_CHECK(sc_checkpoint_save(&g_ref, g_good, sizeof g_good, &g_len) == SC_OK);
    g_ready = 1;
}

#ifdef FUZZ_CK_SEMANTIC
#include "sc_crc.h"
static void fix_crc(uint8_t *buf, size_t len)
{
    uint32_t crc = 0u;
    memcpy(buf + 16, &crc, 4); /* header: magic, version, size, build, crc */
    crc = ~sc_crc32_update(0xFFFFFFFFu, buf, len);
    memcpy(buf + 16, &crc, 4);
}
#endif

int FUZZ_ENTRY(const uint8_t *data, size_t size);
int FUZZ_ENTRY(const uint8_t *data, size_t size)
{
    sc_status_t s;
    if (!g_ready) {
        prepare();
    }
    if (size < 1) {
        return 0;
    }
    memset(&g_victim, 0x5A, sizeof g_victim);
    memcpy(&g_probe, &g_victim, sizeof g_probe);
    if ((data[0] & 1u) == 0) {
        s = sc_checkpoint_load(&g_victim, data + 1, size - 1);
        if (s == SC_OK) {
            /* only a byte-exact valid checkpoint may pass */
            FUZZ_CHECK(size - 1 == g_len);
        } else {
            FUZZ_CHECK(s == SC_E_FORMAT || s == SC_E_CRC);
            FUZZ_CHECK(memcmp(&g_victim, &g_probe, sizeof g_probe) == 0);
        }
        return 0;
    } else {
        fuzz_in_t in = {data, size, 1};
        int changed;
        memcpy(g_bad, g_good, g_len);
        while (fuzz_left(&in)) {
            const size_t off = (size_t)fuzz_u16(&in) % g_len;
            g_bad[off] ^= fuzz_u8(&in);
        }
        changed = memcmp(g_bad, g_good, g_len) != 0;
#ifdef FUZZ_CK_SEMANTIC
        fix_crc(g_bad, g_len);
        s = sc_checkpoint_load(&g_victim, g_bad, g_len);
        if (s == SC_OK) {
            /* a CRC-valid but semantically invalid state: run on it */
            const int32_t th[3] = {0, 0, 0}, dv[3] = {0, 0, 98155};
            int k;
            for (k = 0; k < 50; k++) {
                (void)sc_push_imu(&g_victim, g_victim.last_utime_us + 10000,
                                  g_victim.last_seq + 1, th, dv, 0u);
                (void)sc_step(&g_victim);
            }
            {
                static sc_result_t r;
                (void)sc_get_result(&g_victim, &r);
            }
        }
        (void)changed;
#else
        s = sc_checkpoint_load(&g_victim, g_bad, g_len);
        if (changed) {
            FUZZ_CHECK(s == SC_E_FORMAT || s == SC_E_CRC);
            FUZZ_CHECK(memcmp(&g_victim, &g_probe, sizeof g_probe) == 0);
        } else {
            FUZZ_CHECK(s == SC_OK);
            FUZZ_CHECK(memcmp(&g_victim, &g_ref, sizeof g_ref) == 0);
        }
#endif
    }
    return 0;
}

/*
 * tt_store.c - the persistent record (sc_store.h) on the target port's
 * emulated NOR flash (port_m4.c: 2 KiB erase blocks, 8-byte program units,
 * like an STM32L4): round trip through sc_port_store_config, the result
 * and a checkpoint in their own regions, and a power cut at every byte
 * written by a save of the result record.
 */
#include "tt.h"
#include "sc_store.h"

static sc_m4_flash_t flash;
static const sc_port_storage_geom_t geom = {128u * 1024u, 2048u, 8u};

static void test_store_roundtrip(void)
{
    static sc_calib_t c, d;
    static uint8_t scratch[sizeof(sc_calib_t) + 64];
    sc_store_cfg_t res, ck;
    sc_store_result_t r, back;
    sc_store_info_t info;
    sc_config_t cfg;
    TT_EQ(sc_m4_flash_init(&flash, &geom, 1), SC_PORT_OK);
    TT_EQ(sc_port_store_config(&res, &flash, 0, (uint32_t)sizeof r + 64u), SC_PORT_OK);
    TT_EQ(sc_port_store_config(&ck, &flash, 8192, (uint32_t)sc_checkpoint_size() + 64u),
          SC_PORT_OK);
    TT_EQ(sc_store_load_result(&res, &back), SC_E_STATE);
    TT_EQ(sc_config_default(&cfg, SC_GRADE_NAV), SC_OK);
    TT_EQ(sc_init(&c, &cfg), SC_OK);
    TT_EQ(sc_store_result_from_calib(&c, &r), SC_OK);
    TT_EQ(sc_store_save_result(&res, &r), SC_OK);
    r.cycles = 7;
    TT_EQ(sc_store_save_result(&res, &r), SC_OK);
    TT_EQ(sc_store_load_result(&res, &back), SC_OK);
    TT_CHECK(memcmp(&r, &back, sizeof r) == 0);
    TT_EQ(sc_store_find(&res, SC_STORE_TYPE_RESULT, &info), SC_OK);
    TT_EQ(info.seq, 2);
    TT_EQ(info.slot, 1);
    TT_EQ(sc_store_save_checkpoint(&ck, &c, scratch, sizeof scratch), SC_OK);
    memset(&d, 0, sizeof d);
    TT_EQ(sc_store_load_checkpoint(&ck, &d, scratch, sizeof scratch), SC_OK);
    TT_CHECK(memcmp(&c, &d, sizeof c) == 0);
    /* memory-mapped flash: the checkpoint loads in place, no scratch */
    TT_EQ(sc_store_find(&ck, SC_STORE_TYPE_CHECKPOINT, &info), SC_OK);
    memset(&d, 0, sizeof d);
    TT_EQ(sc_checkpoint_load(&d, flash.mem + info.addr, info.len), SC_OK);
    TT_CHECK(memcmp(&c, &d, sizeof c) == 0);
    /* regions do not disturb each other */
    TT_EQ(sc_store_load_result(&res, &back), SC_OK);
    TT_EQ(back.cycles, 7);
    sc_m4_printf("    result record %u bytes in %u-byte slots, checkpoint %u bytes in %u-byte slots\n",
                 (unsigned)sizeof r, (unsigned)res.slot_size, (unsigned)sc_checkpoint_size(),
                 (unsigned)ck.slot_size);
}

/* Power fails after k bytes written (erase or program) for every k. */
static void test_store_power_cut_every_byte(void)
{
    static sc_calib_t c;
    static uint8_t snap[2 * 2048];
    sc_store_cfg_t res;
    sc_store_result_t a, b, got;
    sc_config_t cfg;
    long k, total, olds = 0, news = 0, bad = 0;
    uint32_t used;
    TT_EQ(sc_m4_flash_init(&flash, &geom, 1), SC_PORT_OK);
    TT_EQ(sc_port_store_config(&res, &flash, 0, (uint32_t)sizeof a + 64u), SC_PORT_OK);
    used = 2u * res.slot_size;
    TT_CHECK(used <= sizeof snap);
    TT_EQ(sc_config_default(&cfg, SC_GRADE_NAV), SC_OK);
    TT_EQ(sc_init(&c, &cfg), SC_OK);
    TT_EQ(sc_store_result_from_calib(&c, &a), SC_OK);
    b = a;
    b.cycles = 99;
    b.coeffs.p[SC_N_NAV] = 1.25f;
    TT_EQ(sc_store_save_result(&res, &a), SC_OK); /* seq 1 */
    TT_EQ(sc_store_save_result(&res, &a), SC_OK); /* seq 2: the one a cut must keep */
    memcpy(snap, flash.mem, used);
    /* how many bytes a whole save writes */
    flash.cut_after = 1L << 30;
    TT_EQ(sc_store_save_result(&res, &b), SC_OK);
    total = (1L << 30) - flash.cut_after;
    for (k = 0; k <= total; k++) {
        sc_status_t st;
        memcpy(flash.mem, snap, used);
        flash.cut_after = k;
        flash.dead = 0;
        st = sc_store_save_result(&res, &b);
        sc_m4_flash_revive(&flash);
        if (sc_store_load_result(&res, &got) != SC_OK) {
            bad++;
        } else if (memcmp(&got, &b, sizeof b) == 0) {
            news++;
            bad += k < total - 4; /* only once the commit word is complete */
        } else if (memcmp(&got, &a, sizeof a) == 0) {
            olds++;
            bad += st == SC_OK;
        } else {
            bad++;
        }
    }
    sc_m4_printf("    %ld cut points: old record %ld times, new %ld, wrong %ld\n", total + 1, olds,
                 news, bad);
    TT_EQ(bad, 0);
    TT_CHECK(news >= 1 && olds >= total - 8);
    TT_EQ(olds + news, total + 1);
}

void tt_store_tests(void)
{
    tt_run("store_roundtrip_result_and_checkpoint", test_store_roundtrip);
    tt_run("store_power_cut_every_byte", test_store_power_cut_every_byte);
}

/* test_port_posix.c - the POSIX port (port_posix.c): the storage contract
 * of sc_port.h on a file, and sc_store on top of it across a "reboot"
 * (close, reopen, load). Built by port/cortex-m4/target.mk and run by
 * `make test` (EXTRA_TEST_BIN). */
#define _POSIX_C_SOURCE 200809L
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "port_posix.h"

static char path[256];

static int setup(void **state)
{
    const char *dir = getenv("TMPDIR");
    int fd;
    (void)state;
    snprintf(path, sizeof path, "%s/sc_port_posix_XXXXXX", dir != NULL ? dir : "/tmp");
    fd = mkstemp(path);
    if (fd < 0) {
        return -1;
    }
    close(fd);
    unlink(path); /* the port creates it */
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    unlink(path);
    return 0;
}

static const sc_port_storage_geom_t geom = {64 * 1024, 4096, 8};

static void test_new_device_is_erased_and_contract_holds(void **state)
{
    sc_posix_storage_t s;
    sc_port_storage_geom_t g;
    uint8_t buf[64], w[16] __attribute__((aligned(8)));
    int i;
    (void)state;
    assert_int_equal(sc_posix_storage_open(&s, path, &geom, 1, 0), SC_PORT_OK);
    assert_int_equal(sc_port_storage_geometry(&s, &g), SC_PORT_OK);
    assert_int_equal(g.size, geom.size);
    assert_int_equal(sc_port_storage_read(&s, geom.size - 64, buf, 64), SC_PORT_OK);
    for (i = 0; i < 64; i++) {
        assert_int_equal(buf[i], 0xFF);
    }
    for (i = 0; i < 16; i++) {
        w[i] = (uint8_t)(i * 17);
    }
    assert_int_equal(sc_port_storage_prog(&s, 4096, w, 16), SC_PORT_OK);
    assert_int_equal(sc_port_storage_read(&s, 4096 + 3, buf, 5), SC_PORT_OK); /* any addr, len */
    assert_memory_equal(buf, w + 3, 5);
    /* NOR rules: no second program without an erase (unless it only clears bits) */
    w[0] = 0xFF;
    assert_int_equal(sc_port_storage_prog(&s, 4096, w, 16), SC_PORT_E_NOT_ERASED);
    assert_int_equal(sc_port_storage_erase(&s, 4096, 4096), SC_PORT_OK);
    assert_int_equal(sc_port_storage_prog(&s, 4096, w, 16), SC_PORT_OK);
    /* alignment and bounds */
    assert_int_equal(sc_port_storage_prog(&s, 4100, w, 8), SC_PORT_E_RANGE);
    assert_int_equal(sc_port_storage_prog(&s, 8192, w, 12), SC_PORT_E_RANGE);
    assert_int_equal(sc_port_storage_erase(&s, 100, 4096), SC_PORT_E_RANGE);
    assert_int_equal(sc_port_storage_erase(&s, 0, 1000), SC_PORT_E_RANGE);
    assert_int_equal(sc_port_storage_read(&s, geom.size - 4, buf, 8), SC_PORT_E_RANGE);
    assert_int_equal(sc_port_storage_read(&s, 0, buf, 0), SC_PORT_E_RANGE);
    assert_int_equal(sc_port_storage_erase(&s, geom.size, 4096), SC_PORT_E_RANGE);
    sc_posix_storage_close(&s);
    assert_int_equal(sc_port_storage_read(&s, 0, buf, 4), SC_PORT_E_RANGE); /* closed */
    /* bad geometry */
    {
        sc_port_storage_geom_t bad = geom;
        bad.prog_size = 3;
        assert_int_equal(sc_posix_storage_open(&s, path, &bad, 1, 0), SC_PORT_E_RANGE);
        bad = geom;
        bad.size = 5000;
        assert_int_equal(sc_posix_storage_open(&s, path, &bad, 1, 0), SC_PORT_E_RANGE);
        assert_int_equal(sc_posix_storage_open(&s, "/nonexistent-dir/x", &geom, 1, 0),
                         SC_PORT_E_IO);
    }
}

/* A result saved before a "reboot" (close) loads after it (reopen), and the
 * next saves alternate. */
static void test_store_survives_reopen(void **state)
{
    static sc_calib_t c;
    sc_posix_storage_t s;
    sc_store_cfg_t cfg;
    sc_store_result_t r, back;
    sc_store_info_t info;
    sc_config_t cc;
    (void)state;
    assert_int_equal(sc_config_default(&cc, SC_GRADE_NAV), SC_OK);
    assert_int_equal(sc_init(&c, &cc), SC_OK);
    assert_int_equal(sc_store_result_from_calib(&c, &r), SC_OK);
    assert_int_equal(sc_posix_storage_open(&s, path, &geom, 1, 1), SC_PORT_OK);
    assert_int_equal(sc_port_store_config(&cfg, &s, 8192, (uint32_t)sizeof r + 64), SC_PORT_OK);
    assert_int_equal(cfg.slot_size, 4096);
    assert_int_equal(cfg.prog_size, 8);
    assert_int_equal(sc_store_save_result(&cfg, &r), SC_OK);
    r.cycles = 42;
    assert_int_equal(sc_store_save_result(&cfg, &r), SC_OK);
    sc_posix_storage_close(&s);

    memset(&s, 0, sizeof s);
    assert_int_equal(sc_posix_storage_open(&s, path, &geom, 1, 0), SC_PORT_OK);
    assert_int_equal(sc_port_store_config(&cfg, &s, 8192, (uint32_t)sizeof r + 64), SC_PORT_OK);
    assert_int_equal(sc_store_load_result(&cfg, &back), SC_OK);
    assert_memory_equal(&back, &r, sizeof r);
    assert_int_equal(sc_store_find(&cfg, SC_STORE_TYPE_RESULT, &info), SC_OK);
    assert_int_equal(info.seq, 2);
    assert_int_equal(info.slot, 1);
    /* a checkpoint region next to it */
    {
        static uint8_t scratch[sizeof(sc_calib_t) + 64];
        static sc_calib_t d;
        sc_store_cfg_t ck;
        assert_int_equal(sc_port_store_config(&ck, &s, 16384, (uint32_t)sc_checkpoint_size() + 64),
                         SC_PORT_OK);
        assert_true(ck.slot_addr[1] + ck.slot_size <= geom.size);
        assert_int_equal(sc_store_save_checkpoint(&ck, &c, scratch, sizeof scratch), SC_OK);
        assert_int_equal(sc_store_load_checkpoint(&ck, &d, scratch, sizeof scratch), SC_OK);
        assert_memory_equal(&c, &d, sizeof c);
        /* the result region is untouched */
        assert_int_equal(sc_store_load_result(&cfg, &back), SC_OK);
        assert_int_equal(back.cycles, 42);
    }
    /* a region that does not fit */
    assert_int_equal(sc_port_store_config(&cfg, &s, 61440, 4096), SC_PORT_E_RANGE);
    assert_int_equal(sc_port_store_config(&cfg, &s, 100, 4096), SC_PORT_E_RANGE);
    sc_posix_storage_close(&s);
}

static void test_time_is_monotonic_and_log_works(void **state)
{
    int64_t t0 = sc_port_time_us(), t1;
    int i;
    (void)state;
    assert_true(t0 > 0);
    for (i = 0; i < 1000; i++) {
        t1 = sc_port_time_us();
        assert_true(t1 >= t0);
        t0 = t1;
    }
    sc_port_log("test_port_posix: log line");
    sc_port_log(NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_new_device_is_erased_and_contract_holds, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(test_store_survives_reopen, setup, teardown),
        cmocka_unit_test(test_time_is_monotonic_and_log_works),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* fuzz_config.c - libFuzzer harness of the one configuration validation
 * (sc_config_check, used by sc_init and by checkpoint restore).
 *
 * The input is a list of edits of a grade's default configuration: each
 * picks a field (by its byte offset, so every field of sc_config_t and its
 * thermal part is reachable) and overwrites 1 to 8 bytes there, so values
 * can be NaN, infinite, huge, negative or just outside a range. Invariants:
 * sc_init and sc_config_check agree; a configuration they accept runs a
 * short stream at rest (3 s with temperatures, 1 s gap, 2 s more) without
 * a crash, a non-positive or non-finite D, or a non-finite estimate; and a
 * checkpoint of it restores. */
#include <math.h>
#include "sc_instance.h"
#include "fuzz_common.h"

#ifndef FUZZ_ENTRY
#define FUZZ_ENTRY LLVMFuzzerTestOneInput
#endif

static sc_calib_t g_cal, g_back;
static uint8_t g_ck[sizeof(sc_calib_t) + 64];

static void run_stream(sc_calib_t *c, const sc_config_t *cfg)
{
    const double dt = 1.0 / (double)cfg->sample_rate_hz;
    const double g = (double)cfg->gravity;
    const int32_t dv_z = (int32_t)fmin(fmax(g * dt / (double)cfg->dv_lsb, -1e9), 1e9);
    const int32_t th[3] = {0, 0, 0}, dv[3] = {0, 0, dv_z};
    const int16_t tc[6] = {6400, 6401, 6400, 6401, 6400, 6401};
    const int n = (int)fmin(6.0 / dt, 6000.0);
    int k;
    for (k = 1; k <= n; k++) {
        const int64_t t = (int64_t)((double)k * dt * 1e6) + (k > n / 2 ? 1000000 : 0);
        (void)sc_push_imu(c, t, k, th, dv, 0u);
        if (k % 10 == 0 && k < n / 2) {
            (void)sc_push_temperature(c, t, tc, 0u);
        }
        if (sc_pending(c)) {
            (void)sc_step(c);
        }
    }
}

int FUZZ_ENTRY(const uint8_t *data, size_t size);
int FUZZ_ENTRY(const uint8_t *data, size_t size)
{
    fuzz_in_t in = {data, size, 0};
    sc_config_t cfg;
    sc_result_t r;
    size_t len = 0;
    int i, edits = 0;
    FUZZ_CHECK(sc_config_default(&cfg, (sc_grade_t)(fuzz_u8(&in) % SC_GRADE_COUNT)) == SC_OK);
    while (fuzz_left(&in) && edits++ < 16) {
        const size_t off = fuzz_u16(&in) % sizeof cfg;
        size_t n = 1u + (size_t)(fuzz_u8(&in) % 8u), j;
        if (off + n > sizeof cfg) {
            n = sizeof cfg - off;
        }
        for (j = 0; j < n; j++) {
            ((uint8_t *)&cfg)[off + j] = fuzz_u8(&in);
        }
    }
    {
        const sc_status_t chk = sc_config_check(&cfg);
        const sc_status_t ini = sc_init(&g_cal, &cfg);
        FUZZ_CHECK(chk == SC_OK || chk == SC_E_ARG);
        FUZZ_CHECK((chk == SC_OK) == (ini == SC_OK));
        if (ini != SC_OK) {
            return 0;
        }
    }
    run_stream(&g_cal, &cfg);
    FUZZ_CHECK(sc_get_result(&g_cal, &r) == SC_OK);
    for (i = 0; i < SC_N_STATES; i++) {
        const sc_real_t d = sc_inspect(&g_cal)->ud.d[i];
        FUZZ_CHECK(isfinite((double)d) && d > (sc_real_t)0);
        FUZZ_CHECK(isfinite((double)sc_inspect(&g_cal)->x[i]));
        FUZZ_CHECK(isfinite((double)sc_inspect(&g_cal)->p[i]));
    }
    FUZZ_CHECK(r.health != SC_HEALTH_OK || r.counters.meas_used > 0u);
    FUZZ_CHECK(sc_checkpoint_save(&g_cal, g_ck, sizeof g_ck, &len) == SC_OK);
    FUZZ_CHECK(sc_checkpoint_load(&g_back, g_ck, len) == SC_OK);
    return 0;
}

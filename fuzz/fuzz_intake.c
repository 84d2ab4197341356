/* fuzz_intake.c - libFuzzer harness of the library's intake API.
 *
 * The input is a program of operations on one sc_calib_t: runs of plausible
 * samples (static or rotating, with temperatures, so that alignment and the
 * filter are reached), raw samples with arbitrary utime / seq / counts /
 * status, temperature readings with arbitrary counts and masks, seq gaps,
 * clock jumps, repeats, saturation, explicit sc_step, checkpoint round
 * trips. Invariants (checked after every filter cycle and at the end):
 * every call returns SC_OK or a defined negative status, no sanitizer
 * finding, the U-D factor's D stays > 0 and finite (sc_ud_variances finite
 * and > 0), estimates, sigmas and the filter mean stay finite.
 */
#include <math.h>
#include "fuzz_common.h"
#include "sc_instance.h" /* the inspection header: looks inside sc_calib_t */

#ifndef FUZZ_ENTRY
#define FUZZ_ENTRY LLVMFuzzerTestOneInput
#endif

#define MAX_SAMPLES 6000L    /* per input: keeps an execution short */

typedef struct {
    sc_calib_t cal;
    uint8_t ck[sizeof(sc_calib_t) + 64];
    int64_t t;
    int32_t seq;
    int32_t th[3], dv[3];    /* the current plausible sample */
    int16_t temp[6];
    long samples;
    int cycles_checked;
} fz_t;

static fz_t g;

static int status_ok(sc_status_t s)
{
    return s == SC_OK || s == SC_E_REJECTED || s == SC_E_STATE || s == SC_E_NAN
           || s == SC_E_NOT_POSDEF || s == SC_E_ARG || s == SC_E_DIM;
}

static void check_health(const sc_calib_t *c)
{
    static sc_result_t r;
    sc_real_t var[SC_UD_NMAX];
    int i;
    FUZZ_CHECK(sc_get_result(c, &r) == SC_OK);
    FUZZ_CHECK(sc_inspect(c)->ud.n == SC_N_STATES);
    FUZZ_CHECK(sc_ud_variances(&sc_inspect(c)->ud, var) == SC_OK);
    for (i = 0; i < sc_inspect(c)->ud.n; i++) {
        FUZZ_CHECK(isfinite((double)sc_inspect(c)->ud.d[i]) && sc_inspect(c)->ud.d[i] > (sc_real_t)0);
        FUZZ_CHECK(isfinite((double)var[i]) && var[i] > (sc_real_t)0);
        FUZZ_CHECK(isfinite((double)sc_inspect(c)->p[i]) && isfinite((double)sc_inspect(c)->x[i]));
    }
    for (i = 0; i < SC_N_PARAMS; i++) {
        FUZZ_CHECK(isfinite((double)r.value[i]));
        FUZZ_CHECK(isfinite((double)r.sigma[i]) && r.sigma[i] > (sc_real_t)0);
    }
    for (i = 0; i < 3; i++) {
        FUZZ_CHECK(isfinite((double)r.att_sigma_rad[i]));
    }
}

static void step_if_pending(fz_t *f)
{
    if (sc_pending(&f->cal)) {
        FUZZ_CHECK(status_ok(sc_step(&f->cal)));
        /* the full check is O(n^2): every 8th cycle, and always at the end */
        if ((f->cycles_checked++ & 7) == 0) {
            check_health(&f->cal);
        }
    }
}

static void push(fz_t *f, int64_t t, int32_t seq, const int32_t th[3], const int32_t dv[3],
                 uint32_t st)
{
    const sc_status_t s = sc_push_imu(&f->cal, t, seq, th, dv, st);
    FUZZ_CHECK(s == SC_OK || s == SC_E_REJECTED);
    f->samples++;
    step_if_pending(f);
}

static void push_temp(fz_t *f, int64_t t, const int16_t tc[6], uint32_t mask)
{
    const sc_status_t s = sc_push_temperature(&f->cal, t, tc, mask);
    FUZZ_CHECK(s == SC_OK || s == SC_E_REJECTED);
}

/* n nominal samples at 100 Hz with a temperature every 10th */
static void run_nominal(fz_t *f, int n)
{
    int k;
    for (k = 0; k < n && f->samples < MAX_SAMPLES; k++) {
        f->t += 10000;
        f->seq++;
        push(f, f->t, f->seq, f->th, f->dv, 0u);
        if ((f->seq % 10) == 0) {
            push_temp(f, f->t, f->temp, 0u);
        }
    }
}

int FUZZ_ENTRY(const uint8_t *data, size_t size);
int FUZZ_ENTRY(const uint8_t *data, size_t size)
{
    fz_t *f = &g;
    fuzz_in_t in = {data, size, 0};
    sc_config_t cfg;
    const uint8_t h = fuzz_u8(&in);
    int i, ops = 0;
    memset(f, 0, sizeof *f);
    FUZZ_CHECK(sc_config_default(&cfg, (h & 1u) ? SC_GRADE_MEMS : SC_GRADE_NAV) == SC_OK);
    cfg.align_s = 1 + (int32_t)((h >> 1) & 3u);       /* 1..4 s: reach the filter fast */
    cfg.max_bridge = (int32_t)((h >> 3) & 7u);
    cfg.gyrocompass = (h & 0x40u) ? 0 : cfg.gyrocompass;
    if (h & 0x80u) {
        cfg.groups = SC_GROUP_ACC_BIAS | SC_GROUP_GYRO_BIAS;
    }
    FUZZ_CHECK(sc_init(&f->cal, &cfg) == SC_OK);
    f->t = 1000000;
    f->dv[2] = 98155;                 /* 1 g over 10 ms at 1e-6 m/s */
    for (i = 0; i < 6; i++) {
        f->temp[i] = (int16_t)(25 * 256);
    }
    run_nominal(f, 120);              /* something to align on (align_s >= 1) */
    while (fuzz_left(&in) && f->samples < MAX_SAMPLES && ops++ < 4096) {
        const uint8_t op = fuzz_u8(&in);
        switch (op % 14u) {
        case 0: /* a run of nominal samples */
            run_nominal(f, 1 + (int)fuzz_u8(&in) * 2);
            break;
        case 1: { /* rotation about one axis (counts per sample), gravity turned a little */
            const int ax = fuzz_u8(&in) % 3;
            f->th[0] = f->th[1] = f->th[2] = 0;
            f->th[ax] = (int32_t)fuzz_i16(&in) * 16;
            f->dv[0] = (int32_t)fuzz_i16(&in);
            f->dv[1] = (int32_t)fuzz_i16(&in);
            break;
        }
        case 2: { /* an arbitrary sample */
            int32_t th[3], dv[3];
            const int64_t t = f->t + (int64_t)fuzz_i32(&in);
            const uint8_t how = fuzz_u8(&in);
            /* seq: near the current one, or anywhere (wrap-around deltas) */
            const int32_t seq = (how & 1u) ? (int32_t)((uint32_t)f->seq + fuzz_u32(&in))
                                           : f->seq + (int32_t)fuzz_i16(&in);
            for (i = 0; i < 3; i++) {
                th[i] = fuzz_i32(&in);
                dv[i] = fuzz_i32(&in);
            }
            push(f, t, seq, th, dv, fuzz_u8(&in));
            break;
        }
        case 3: { /* an arbitrary temperature reading */
            int16_t tc[6];
            const int64_t t = f->t + (int64_t)fuzz_i32(&in);
            for (i = 0; i < 6; i++) {
                tc[i] = fuzz_i16(&in);
            }
            push_temp(f, t, tc, fuzz_u8(&in));
            break;
        }
        case 4: /* the nominal temperature moves (one channel or all) */
            if (fuzz_u8(&in) & 1u) {
                f->temp[fuzz_u8(&in) % 6] = fuzz_i16(&in);
            } else {
                const int16_t v = fuzz_i16(&in);
                for (i = 0; i < 6; i++) {
                    f->temp[i] = v;
                }
            }
            break;
        case 5: /* sc_step whether pending or not */
            FUZZ_CHECK(status_ok(sc_step(&f->cal)));
            break;
        case 6: { /* lost samples: seq and time jump together */
            const int32_t n = 1 + (int32_t)fuzz_u16(&in);
            f->seq += n;
            f->t += 10000 * (int64_t)n;
            break;
        }
        case 7: /* a repeat of the last sample */
            push(f, f->t, f->seq, f->th, f->dv, 0u);
            break;
        case 8: /* the clock jumps (either way), seq continues */
            f->t += (int64_t)fuzz_i32(&in) * 100;
            break;
        case 9: /* flagged samples */
            f->t += 10000;
            f->seq++;
            push(f, f->t, f->seq, f->th, f->dv, (uint32_t)fuzz_u8(&in));
            break;
        case 10: /* a reordered pair */
            push(f, f->t + 20000, f->seq + 2, f->th, f->dv, 0u);
            push(f, f->t + 10000, f->seq + 1, f->th, f->dv, 0u);
            f->t += 20000;
            f->seq += 2;
            break;
        case 11:
            check_health(&f->cal);
            break;
        case 12: { /* checkpoint round trip: bit exact */
            size_t len = 0;
            static sc_calib_t copy;
            FUZZ_CHECK(sc_checkpoint_size() <= sizeof f->ck);
            FUZZ_CHECK(sc_checkpoint_save(&f->cal, f->ck, sizeof f->ck, &len) == SC_OK);
            memcpy(&copy, &f->cal, sizeof copy);
            memset(&f->cal, 0xA5, sizeof f->cal);
            FUZZ_CHECK(sc_checkpoint_load(&f->cal, f->ck, len) == SC_OK);
            FUZZ_CHECK(memcmp(&copy, &f->cal, sizeof copy) == 0);
            break;
        }
        case 13: /* an int32-extreme sample in sequence */
            f->t += 10000;
            f->seq++;
            {
                int32_t th[3] = {INT32_MAX, INT32_MIN, 0}, dv[3] = {INT32_MIN, 0, INT32_MAX};
                push(f, f->t, f->seq, th, dv, 0u);
            }
            break;
        default:
            break;
        }
    }
    run_nominal(f, 20);
    check_health(&f->cal);
    return 0;
}

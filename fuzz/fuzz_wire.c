/* fuzz_wire.c - libFuzzer harness of host_sim's message path: the LCM edge
 * (port/host sch_msgs / sch_wire structural check, the generated decoders)
 * and host_sim's intake (hs_intake_message -> hs_units -> the library).
 *
 * The input is a sequence of records [sel u8][len u16][payload]:
 *   sel & 7      channel: 0..5 the calibrator's input channels, 6 our
 *                estimate channel (not an input), 7 a foreign name;
 *   sel & 0x08   the payload's first 8 bytes are replaced by the channel
 *                type's fingerprint (gets past the type check);
 *   sel & 0x10   instead of raw bytes, a well-formed message of the channel's
 *                type is encoded from the payload's bytes (semantically
 *                random imu_config_t / imu_raw_t / temperature_t / control_t);
 * Invariants: no sanitizer finding; sch_msg_check OK implies that the
 * generated decoder accepts the bytes and consumes exactly len of them; a
 * message is counted exactly once (used, malformed or other channel).
 */
#include <math.h>
#include "fuzz_common.h"
#include "sch_msgs.h"
#include "sch_channels.h"
#include "hs_intake.h"
#include "hs_units.h"
#include "selfcal_imu_config_t.h"
#include "selfcal_imu_raw_t.h"
#include "selfcal_temperature_t.h"
#include "selfcal_turntable_t.h"
#include "selfcal_params_t.h"
#include "selfcal_control_t.h"

#ifndef FUZZ_ENTRY
#define FUZZ_ENTRY LLVMFuzzerTestOneInput
#endif

#define MAX_MSG 2048

static const struct {
    const char *ch;
    sch_type_t type;
} k_ch[8] = {
    {SCH_CH_IMU_RAW, SCH_T_IMU_RAW},       {SCH_CH_TEMPERATURE, SCH_T_TEMPERATURE},
    {SCH_CH_IMU_CONFIG, SCH_T_IMU_CONFIG}, {SCH_CH_TURNTABLE, SCH_T_TURNTABLE},
    {SCH_CH_TRUTH, SCH_T_PARAMS},          {SCH_CH_CONTROL, SCH_T_CONTROL},
    {SCH_CH_ESTIMATE, SCH_T_PARAMS},       {"FOREIGN_CHANNEL", SCH_T_IMU_RAW},
};

static hs_units_t g_units;
static hs_intake_t g_in;

static void on_tick(void *user, struct hs_units *t, hs_unit_t *u, int64_t utime)
{
    static sc_result_t r;
    int i;
    (void)user;
    (void)t;
    (void)utime;
    if (hs_unit_result(u, &r) == SC_OK) {
        for (i = 0; i < SC_N_PARAMS; i++) {
            FUZZ_CHECK(isfinite((double)r.value[i]) && isfinite((double)r.sigma[i]));
        }
    }
}

static double f64(fuzz_in_t *in)
{
    const uint8_t k = fuzz_u8(in);
    double v;
    switch (k & 7u) {  /* plausible, extreme and non-finite values */
    case 0: return 100.0;
    case 1: return 1e-7;
    case 2: return -1.0;
    case 3: return 0.0;
    case 4: return NAN;
    case 5: return INFINITY;
    case 6: return 1e300;
    default: {
        uint64_t u = (uint64_t)fuzz_u32(in) | ((uint64_t)fuzz_u32(in) << 32);
        memcpy(&v, &u, sizeof v);
        return v;
    }
    }
}

/* a well-formed message of type t from the bytes; returns its length or -1 */
static int encode(sch_type_t t, fuzz_in_t *in, uint8_t *buf, int cap)
{
    char name[16] = "fz";
    int i;
    switch (t) {
    case SCH_T_IMU_CONFIG: {
        selfcal_imu_config_t m;
        memset(&m, 0, sizeof m);
        m.utime = (int64_t)fuzz_i32(in);
        m.unit_id = (int32_t)(fuzz_u8(in) % 12u) - 1;
        m.sample_rate_hz = (fuzz_u8(in) & 1u) ? 100.0 : f64(in);
        m.dtheta_lsb = (fuzz_u8(in) & 1u) ? 1e-7 : f64(in);
        m.dv_lsb = (fuzz_u8(in) & 1u) ? 1e-6 : f64(in);
        m.temp_lsb = (fuzz_u8(in) & 1u) ? 1.0 / 256.0 : f64(in);
        m.latitude = (fuzz_u8(in) & 1u) ? 0.97 : f64(in);
        m.gravity = (fuzz_u8(in) & 1u) ? 9.8155 : f64(in);
        m.name = name;
        return selfcal_imu_config_t_encode(buf, 0, cap, &m);
    }
    case SCH_T_IMU_RAW: {
        selfcal_imu_raw_t m;
        memset(&m, 0, sizeof m);
        m.utime = (int64_t)fuzz_u32(in) * 1000;
        m.unit_id = (int32_t)(fuzz_u8(in) % 12u) - 1;
        m.seq = fuzz_i32(in);
        for (i = 0; i < 3; i++) {
            m.dtheta[i] = fuzz_i32(in);
            m.dv[i] = fuzz_i32(in);
        }
        m.status = fuzz_i32(in);
        return selfcal_imu_raw_t_encode(buf, 0, cap, &m);
    }
    case SCH_T_TEMPERATURE: {
        selfcal_temperature_t m;
        memset(&m, 0, sizeof m);
        m.utime = (int64_t)fuzz_u32(in) * 1000;
        m.unit_id = (int32_t)(fuzz_u8(in) % 12u) - 1;
        m.seq = fuzz_i32(in);
        for (i = 0; i < 3; i++) {
            m.accel[i] = fuzz_i16(in);
            m.gyro[i] = fuzz_i16(in);
        }
        m.status = fuzz_i32(in);
        return selfcal_temperature_t_encode(buf, 0, cap, &m);
    }
    case SCH_T_CONTROL: {
        selfcal_control_t m;
        static const char *cmds[4] = {"start", "end", "", "reset"};
        char cmd[8];
        memset(&m, 0, sizeof m);
        m.utime = (int64_t)fuzz_i32(in);
        m.unit_id = (int32_t)(fuzz_u8(in) % 12u) - 1;
        strcpy(cmd, cmds[fuzz_u8(in) & 3u]);
        m.command = cmd;
        return selfcal_control_t_encode(buf, 0, cap, &m);
    }
    default:
        return -1;
    }
}

/* the structural check agrees with the generated decoder */
static void check_decode(sch_type_t t, const uint8_t *buf, int len)
{
    int n = -1;
    if (sch_msg_check(t, buf, len) != SCH_WIRE_OK) {
        return;
    }
    switch (t) {
#define DEC(T)                                          \
    {                                                   \
        T m;                                            \
        n = T##_decode(buf, 0, len, &m);                \
        if (n >= 0) {                                   \
            T##_decode_cleanup(&m);                     \
        }                                               \
        break;                                          \
    }
    case SCH_T_IMU_CONFIG: DEC(selfcal_imu_config_t)
    case SCH_T_IMU_RAW: DEC(selfcal_imu_raw_t)
    case SCH_T_TEMPERATURE: DEC(selfcal_temperature_t)
    case SCH_T_TURNTABLE: DEC(selfcal_turntable_t)
    case SCH_T_PARAMS: DEC(selfcal_params_t)
    case SCH_T_CONTROL: DEC(selfcal_control_t)
#undef DEC
    default:
        break;
    }
    FUZZ_CHECK(n == len);
}

int FUZZ_ENTRY(const uint8_t *data, size_t size);
int FUZZ_ENTRY(const uint8_t *data, size_t size)
{
    static uint8_t buf[MAX_MSG];
    fuzz_in_t in = {data, size, 0};
    int msgs = 0;
    hs_units_init(&g_units, (size > 0 && (data[0] & 0x80u)) ? SC_GRADE_MEMS : SC_GRADE_NAV,
                  1000000, on_tick, NULL);
    hs_intake_init(&g_in, &g_units);
    while (fuzz_left(&in) && msgs < 2000) {
        const uint8_t sel = fuzz_u8(&in);
        const int c = sel & 7;
        int len = (int)(fuzz_u16(&in) % MAX_MSG);
        long before, after;
        if (sel & 0x10u) {
            len = encode(k_ch[c].type, &in, buf, (int)sizeof buf);
            if (len < 0) {
                continue;
            }
        } else {
            int i;
            fuzz_bytes(&in, buf, (size_t)len);
            if ((sel & 0x08u) && len >= 8) {
                const int64_t fp = sch_msg_fingerprint(k_ch[c].type);
                for (i = 0; i < 8; i++) {
                    buf[i] = (uint8_t)((uint64_t)fp >> (56 - 8 * i));
                }
            }
        }
        check_decode(k_ch[c].type, buf, len);
        before = g_in.st.other_channel + hs_intake_malformed(&g_in.st);
        for (int t = 0; t < SCH_T_COUNT; t++) {
            before += g_in.st.used[t];
        }
        hs_intake_message(&g_in, k_ch[c].ch, buf, len);
        after = g_in.st.other_channel + hs_intake_malformed(&g_in.st);
        for (int t = 0; t < SCH_T_COUNT; t++) {
            after += g_in.st.used[t];
        }
        FUZZ_CHECK(after == before + 1);
        msgs++;
    }
    hs_units_end(&g_units, -1);
    hs_units_free(&g_units);
    return 0;
}

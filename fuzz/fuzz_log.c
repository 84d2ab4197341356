/* fuzz_log.c - libFuzzer harness of host_sim's whole intake from a log
 * file: an LCM log built from the input (structure-aware), then damaged at
 * the event level, read by the defensive reader (port/host sch_logread)
 * and delivered, as host_sim --log does, to hs_intake_message -> hs_units
 * -> the library.
 *
 * The input is a program of records [op u8][bytes...]:
 *   op % 10  0 imu_config_t (unit 0..3, fields plausible or extreme/NaN;
 *              the name arbitrary bytes, long ones included)
 *            1 a run of 1..256 plausible static samples and temperature
 *              readings of a unit (alignment and the filter are reached)
 *            2 one imu_raw_t with an arbitrary utime (any 64 bits), seq,
 *              counts, status
 *            3 temperature_t with an arbitrary utime and counts
 *            4 control_t ("end", "start", other) or a turntable_t
 *            5 a raw event: one of the channels, arbitrary bytes
 *            6 the last event's header damaged: a bit flipped in the sync
 *              word, the event number, the time stamp or a length
 *            7 the last event's data or channel length set to a value
 *              (plausible, past the end, negative, huge)
 *            8 garbage bytes between events (sync-word look-alikes too)
 *            9 the file cut short by a few bytes (at the end only)
 * Invariants: no sanitizer finding and no hang (libFuzzer -timeout); the
 * reader's accounting is exact (bytes of the events delivered + bytes
 * skipped = the file's size), it reads at most size / 28 + 1 events, and a
 * log never damaged (no op 6-9) is read whole without any resync; every
 * message is counted once; every unit's result is finite where the
 * library says OK, and its name is valid UTF-8.
 */
#include <math.h>
#include "fuzz_common.h"
#include "sch_logread.h"
#include "sch_channels.h"
#include "sch_text.h"
#include "hs_intake.h"
#include "hs_units.h"
#include "selfcal_imu_config_t.h"
#include "selfcal_imu_raw_t.h"
#include "selfcal_temperature_t.h"
#include "selfcal_turntable_t.h"
#include "selfcal_control_t.h"

#ifndef FUZZ_ENTRY
#define FUZZ_ENTRY LLVMFuzzerTestOneInput
#endif

#define LOG_CAP (1 << 20)     /* bytes of log per input */
#define MAX_SAMPLES 4000L     /* plausible samples per input: keeps it short */
#define RATE 100.0
#define G 9.81
#define DTH_LSB 1e-7
#define DV_LSB 1e-6

static const char *const k_ch[8] = {
    SCH_CH_IMU_RAW, SCH_CH_TEMPERATURE, SCH_CH_IMU_CONFIG, SCH_CH_TURNTABLE,
    SCH_CH_TRUTH,   SCH_CH_CONTROL,     SCH_CH_ESTIMATE,   "FOREIGN",
};

typedef struct {
    uint8_t *log;
    size_t n;
    size_t last;              /* offset of the last event's header */
    int have_last;
    int damaged;              /* ops 6-9 applied */
    long events;
    long samples;
    int64_t t[4];             /* per unit: utime of its plausible stream */
    int32_t seq[4];
} fz_t;

static fz_t g;
static uint8_t g_msg[65536];
static hs_units_t g_units;
static hs_intake_t g_in;

static void put32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v >> 24);
    p[1] = (uint8_t)(v >> 16);
    p[2] = (uint8_t)(v >> 8);
    p[3] = (uint8_t)v;
}

static void put64(uint8_t *p, uint64_t v)
{
    put32(p, (uint32_t)(v >> 32));
    put32(p + 4, (uint32_t)v);
}

/* Appends an event (lcm-logger format) if it fits. */
static void event(const char *ch, const uint8_t *data, int len, int64_t ts)
{
    const size_t clen = strlen(ch);
    if (len < 0 || g.n + 28 + clen + (size_t)len > LOG_CAP) {
        return;
    }
    put32(g.log + g.n, SCH_LOG_SYNC);
    put64(g.log + g.n + 4, (uint64_t)g.events);
    put64(g.log + g.n + 12, (uint64_t)ts);
    put32(g.log + g.n + 20, (uint32_t)clen);
    put32(g.log + g.n + 24, (uint32_t)len);
    memcpy(g.log + g.n + 28, ch, clen);
    memcpy(g.log + g.n + 28 + clen, data, (size_t)len);
    g.last = g.n;
    g.have_last = 1;
    g.n += 28 + clen + (size_t)len;
    g.events++;
}

static double f64(fuzz_in_t *in, double plausible)
{
    const uint8_t k = fuzz_u8(in);
    double v;
    switch (k & 7u) {
    case 0: case 1: case 2: case 3: return plausible;
    case 4: return NAN;
    case 5: return -INFINITY;
    case 6: return plausible * 1e300;
    default: {
        uint64_t u = (uint64_t)fuzz_u32(in) | ((uint64_t)fuzz_u32(in) << 32);
        memcpy(&v, &u, sizeof v);
        return v;
    }
    }
}

static void op_config(fuzz_in_t *in)
{
    selfcal_imu_config_t m;
    char name[400];
    size_t k, len = fuzz_u8(in) % 8u == 0 ? (size_t)fuzz_u16(in) % sizeof name : fuzz_u8(in) % 40u;
    memset(&m, 0, sizeof m);
    m.unit_id = (int32_t)(fuzz_u8(in) & 3u);
    m.sample_rate_hz = f64(in, RATE);
    m.dtheta_lsb = f64(in, DTH_LSB);
    m.dv_lsb = f64(in, DV_LSB);
    m.temp_lsb = f64(in, 1.0 / 256.0);
    m.latitude = f64(in, 0.97);
    m.gravity = f64(in, G);
    for (k = 0; k < len && k + 1 < sizeof name; k++) {
        name[k] = (char)(fuzz_u8(in) | 1u); /* no NUL: LCM strings end at one */
    }
    name[k] = 0;
    m.name = name;
    event(SCH_CH_IMU_CONFIG, g_msg, selfcal_imu_config_t_encode(g_msg, 0, sizeof g_msg, &m), 0);
}

static void op_run(fuzz_in_t *in)
{
    const int unit = fuzz_u8(in) & 3;
    int n = 1 + fuzz_u8(in), k;
    for (k = 0; k < n && g.samples < MAX_SAMPLES; k++) {
        selfcal_imu_raw_t m;
        memset(&m, 0, sizeof m);
        m.unit_id = unit;
        m.seq = g.seq[unit]++;
        g.t[unit] += 10000;
        m.utime = g.t[unit];
        m.dv[2] = (int32_t)(G / RATE / DV_LSB + 0.5);
        event(SCH_CH_IMU_RAW, g_msg, selfcal_imu_raw_t_encode(g_msg, 0, sizeof g_msg, &m), m.utime);
        g.samples++;
        if (m.seq % 10 == 0) {
            selfcal_temperature_t t;
            int i;
            memset(&t, 0, sizeof t);
            t.unit_id = unit;
            t.seq = m.seq / 10;
            t.utime = m.utime;
            for (i = 0; i < 3; i++) {
                t.accel[i] = 25 * 256;
                t.gyro[i] = 25 * 256;
            }
            event(SCH_CH_TEMPERATURE, g_msg,
                  selfcal_temperature_t_encode(g_msg, 0, sizeof g_msg, &t), t.utime);
        }
    }
}

static void op_raw_sample(fuzz_in_t *in)
{
    selfcal_imu_raw_t m;
    int i;
    memset(&m, 0, sizeof m);
    m.unit_id = (int32_t)(fuzz_u8(in) & 3u);
    m.utime = (int64_t)((uint64_t)fuzz_u32(in) | ((uint64_t)fuzz_u32(in) << 32));
    m.seq = fuzz_i32(in);
    for (i = 0; i < 3; i++) {
        m.dtheta[i] = fuzz_i32(in);
        m.dv[i] = fuzz_i32(in);
    }
    m.status = fuzz_i32(in);
    event(SCH_CH_IMU_RAW, g_msg, selfcal_imu_raw_t_encode(g_msg, 0, sizeof g_msg, &m), m.utime);
}

static void op_temperature(fuzz_in_t *in)
{
    selfcal_temperature_t m;
    int i;
    memset(&m, 0, sizeof m);
    m.unit_id = (int32_t)(fuzz_u8(in) & 3u);
    m.utime = (int64_t)((uint64_t)fuzz_u32(in) | ((uint64_t)fuzz_u32(in) << 32));
    m.seq = fuzz_i32(in);
    for (i = 0; i < 3; i++) {
        m.accel[i] = fuzz_i16(in);
        m.gyro[i] = fuzz_i16(in);
    }
    m.status = fuzz_i32(in);
    event(SCH_CH_TEMPERATURE, g_msg, selfcal_temperature_t_encode(g_msg, 0, sizeof g_msg, &m),
          m.utime);
}

static void op_control(fuzz_in_t *in)
{
    const uint8_t k = fuzz_u8(in);
    if (k & 1u) {
        selfcal_control_t m;
        static const char *const cmds[4] = {"end", "start", "", "reboot"};
        memset(&m, 0, sizeof m);
        m.unit_id = (int32_t)(k >> 1 & 7u) - 1;
        m.command = (char *)cmds[k >> 4 & 3u];
        event(SCH_CH_CONTROL, g_msg, selfcal_control_t_encode(g_msg, 0, sizeof g_msg, &m), 0);
    } else {
        selfcal_turntable_t m;
        double a[2] = {0.0, 1.0}, r[2] = {0.0, 0.1};
        char phase[64];
        size_t i, len = fuzz_u8(in) % sizeof phase;
        for (i = 0; i < len; i++) {
            phase[i] = (char)(fuzz_u8(in) | 1u);
        }
        phase[len] = 0;
        memset(&m, 0, sizeof m);
        m.seq = fuzz_i32(in);
        m.naxes = (int8_t)(k >> 1 & 1u) + 1;
        m.angle = a;
        m.rate = r;
        m.phase = phase;
        event(SCH_CH_TURNTABLE, g_msg, selfcal_turntable_t_encode(g_msg, 0, sizeof g_msg, &m), 0);
    }
}

static void op_raw_event(fuzz_in_t *in)
{
    const char *ch = k_ch[fuzz_u8(in) & 7u];
    const int len = fuzz_u8(in);
    fuzz_bytes(in, g_msg, (size_t)len);
    event(ch, g_msg, len, 0);
}

static void op_flip(fuzz_in_t *in)
{
    const uint8_t b = fuzz_u8(in);
    if (g.have_last) {
        g.log[g.last + b % 28u] ^= (uint8_t)(1u << (fuzz_u8(in) & 7u));
        g.damaged = 1;
    }
}

static void op_length(fuzz_in_t *in)
{
    static const uint32_t k_len[8] = {0u, 1u, 27u, 0x7FFFFFFFu, 0xFFFFFFFFu, 16u << 20, 255u, 256u};
    const uint8_t b = fuzz_u8(in);
    uint32_t v;
    if (!g.have_last) {
        return;
    }
    {
        uint8_t *p = g.log + g.last + (b & 16u ? 20u : 24u);
        const uint32_t now = ((uint32_t)p[0] << 24) | ((uint32_t)p[1] << 16) |
                             ((uint32_t)p[2] << 8) | p[3];
        /* a fixed suspicious value, or near the true one (plausible, wrong) */
        v = b & 8u ? k_len[b & 7u] : now + (uint32_t)(int32_t)(int8_t)fuzz_u8(in);
        put32(p, v);
    }
    g.damaged = 1;
}

static void op_garbage(fuzz_in_t *in)
{
    const int len = fuzz_u8(in);
    const uint8_t fill = fuzz_u8(in);
    int k;
    if (g.n + (size_t)len + 4 > LOG_CAP) {
        return;
    }
    for (k = 0; k < len; k++) {
        g.log[g.n++] = (fill & 1u) ? (uint8_t)(fuzz_u8(in)) : (uint8_t)(0xED ^ (k & 1));
    }
    if (fill & 2u) { /* a sync word with nothing plausible after it */
        put32(g.log + g.n, SCH_LOG_SYNC);
        g.n += 4;
    }
    g.damaged |= len > 0 || (fill & 2u);
}

static int utf8_ok(const char *s)
{
    const size_t n = strlen(s);
    size_t i = 0;
    while (i < n) {
        const int l = sch_utf8_char((const unsigned char *)s + i, n - i);
        if (l <= 0 || (unsigned char)s[i] < 0x20 || s[i] == 0x7F) {
            return 0;
        }
        i += (size_t)l;
    }
    return 1;
}

int FUZZ_ENTRY(const uint8_t *data, size_t size)
{
    fuzz_in_t in = {data, size, 0};
    sch_logread_t r;
    long long delivered_bytes = 0;
    long reads = 0, cut = 0;
    int i;
    if (g.log == NULL) {
        g.log = malloc(LOG_CAP);
        if (g.log == NULL) {
            return 0;
        }
    }
    g.n = 0;
    g.have_last = 0;
    g.damaged = 0;
    g.events = 0;
    g.samples = 0;
    for (i = 0; i < 4; i++) {
        g.t[i] = 1000000;
        g.seq[i] = 0;
    }
    while (fuzz_left(&in)) {
        switch (fuzz_u8(&in) % 10u) {
        case 0: op_config(&in); break;
        case 1: op_run(&in); break;
        case 2: op_raw_sample(&in); break;
        case 3: op_temperature(&in); break;
        case 4: op_control(&in); break;
        case 5: op_raw_event(&in); break;
        case 6: op_flip(&in); break;
        case 7: op_length(&in); break;
        case 8: op_garbage(&in); break;
        default: cut = fuzz_u8(&in) % 40u; break;
        }
    }
    if (cut > 0 && (size_t)cut <= g.n) {
        g.n -= (size_t)cut;
        g.damaged = 1;
    }

    hs_units_init(&g_units, SC_GRADE_NAV, 1000000, NULL, NULL);
    hs_intake_init(&g_in, &g_units);
    sch_logread_open_mem(&r, g.log, g.n);
    while (sch_logread_next(&r) == 1) {
        FUZZ_CHECK(r.datalen >= 0 && r.datalen <= SCH_LOG_MAX_DATA);
        FUZZ_CHECK(r.data >= g.log && r.data + r.datalen <= g.log + g.n);
        delivered_bytes += 28 + (long long)strlen(r.channel) + r.datalen;
        reads++;
        hs_intake_message(&g_in, r.channel, r.data, (int)r.datalen);
        if (hs_intake_done(&g_in)) {
            break;
        }
    }
    if (!hs_intake_done(&g_in)) {
        long n = 0;
        int k;
        /* the reader's accounting: every byte delivered or skipped, once
         * (a channel name with a NUL byte inside is shorter as a string:
         * only <= then) */
        FUZZ_CHECK(delivered_bytes + r.skipped_bytes <= (long long)g.n);
        FUZZ_CHECK(g.damaged || delivered_bytes + r.skipped_bytes == (long long)g.n);
        FUZZ_CHECK(reads <= (long)(g.n / 28) + 1);
        FUZZ_CHECK(g.damaged || (r.resyncs == 0 && !r.truncated && reads == g.events));
        FUZZ_CHECK(r.n_damage <= SCH_LOG_DAMAGE_MAX && r.n_damage <= r.resyncs);
        for (k = 0; k < SCH_T_COUNT; k++) {
            n += g_in.st.used[k] + g_in.st.malformed[k];
        }
        FUZZ_CHECK(n + g_in.st.other_channel == g_in.st.messages);
    }
    sch_logread_close(&r);
    hs_units_end(&g_units, -1);
    for (i = 0; i < g_units.n; i++) {
        static sc_result_t res;
        int k;
        const hs_unit_t *u = &g_units.unit[i];
        FUZZ_CHECK(u->configured && u->cal != NULL); /* a slot only when accepted */
        FUZZ_CHECK(utf8_ok(u->name));
        if (hs_unit_result(u, &res) == SC_OK) {
            for (k = 0; k < SC_N_PARAMS; k++) {
                FUZZ_CHECK(isfinite((double)res.value[k]) && isfinite((double)res.sigma[k]));
            }
        }
    }
    FUZZ_CHECK(g_units.n <= HS_MAX_UNITS);
    hs_units_free(&g_units);
    return 0;
}

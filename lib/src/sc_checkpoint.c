/* sc_checkpoint.c - the checkpoint format: the whole instance behind a
 * versioned header with a CRC-32 (sc_calib.h). A record whose CRC is right
 * must still describe a state this library could be in: its configuration
 * passes the same sc_config_check as sc_init, and the filter's own state
 * is checked as well. */
#include <stddef.h>
#include <string.h>
#include "sc_instance.h"
#include "sc_crc.h"
#include "sc_math.h"
#include "sc_attr.h"


typedef struct {
    uint32_t magic, version, size, build, crc;
} ck_header_t;

#define CK_BUILD ((uint32_t)(SC_REAL_DOUBLE) | ((uint32_t)SC_N_STATES << 8))

/* The restored state: its configuration valid (sc_config_check), the right
 * dimension, a known phase and flags, D positive and finite, estimates
 * finite. The buffer may be unaligned for sc_instance_t: fields are read
 * with memcpy. */
/* The configuration passes sc_config_check and everything derived from it
 * (intake limits, rest thresholds, the temperature pipeline's constants) is
 * what sc_init derives from it. */
SC_COLD static int derived_sane(const uint8_t *b)
{
    sc_config_t cfg;
    sc_thermal_config_t tc;
    union {
        sc_intake_t in;
        sc_rest_cfg_t rc;
        sc_thermal_consts_t k;
    } want, have;
    (void)memcpy(&cfg, b + offsetof(sc_instance_t, cfg), sizeof cfg);
    if (sc_config_check(&cfg) != SC_OK) {
        return 0;
    }
    (void)memcpy(&have.in, b + offsetof(sc_instance_t, in), sizeof have.in);
    sc_intake_init(&want.in, &cfg);
    if (have.in.nominal_dt_us != want.in.nominal_dt_us
        || have.in.max_dth_counts != want.in.max_dth_counts
        || have.in.max_dv_counts != want.in.max_dv_counts) {
        return 0;
    }
    (void)memcpy(&have.rc, b + offsetof(sc_instance_t, rest) + offsetof(sc_rest_t, cfg),
                 sizeof have.rc);
    sc_rest_cfg_from(&cfg, &want.rc);
    if (memcmp(&have.rc, &want.rc, sizeof want.rc) != 0) {
        return 0;
    }
    (void)memcpy(&have.k, b + offsetof(sc_instance_t, thermal) + offsetof(sc_thermal_t, k),
                 sizeof have.k);
    tc = cfg.thermal;
    tc.lsb_c = cfg.temp_lsb_c;
    (void)memset(&want.k, 0, sizeof want.k);
    return sc_thermal_consts(&tc, &want.k) == SC_OK
           && memcmp(&have.k, &want.k, sizeof want.k) == 0;
}

SC_COLD static int checkpoint_sane(const sc_instance_t *p)
{
    const uint8_t *b = (const uint8_t *)(const void *)p;
    sc_real_t v;
    int n, i;
    if (!derived_sane(b)) {
        return 0;
    }
    (void)memcpy(&n, b + offsetof(sc_instance_t, ud) + offsetof(sc_ud_t, n), sizeof n);
    if (n != SC_N_STATES) {
        return 0;
    }
    {
        int16_t pend;
        uint8_t flags[2];
        (void)memcpy(&pend, b + offsetof(sc_instance_t, pending), sizeof pend);
        (void)memcpy(&flags[0], b + offsetof(sc_instance_t, att_applied), 1);
        (void)memcpy(&flags[1], b + offsetof(sc_instance_t, moving_latched), 1);
        if ((pend != 0 && pend != 1) || flags[0] > 1u || flags[1] > 1u) {
            return 0;
        }
    }
    {
        sc_phase_t ph;
        (void)memcpy(&ph, b + offsetof(sc_instance_t, phase), sizeof ph);
        if (ph != SC_PHASE_WAIT_STATIC && ph != SC_PHASE_RUNNING) {
            return 0;
        }
    }
    for (i = 0; i < SC_N_STATES; i++) {
        (void)memcpy(&v, b + offsetof(sc_instance_t, ud) + offsetof(sc_ud_t, d) + (size_t)i * sizeof v,
               sizeof v);
        if (!sc_isfinite(v) || !(v > SC_R(0.0))) {
            return 0;
        }
        (void)memcpy(&v, b + offsetof(sc_instance_t, p) + (size_t)i * sizeof v, sizeof v);
        if (!sc_isfinite(v)) {
            return 0;
        }
        (void)memcpy(&v, b + offsetof(sc_instance_t, x) + (size_t)i * sizeof v, sizeof v);
        if (!sc_isfinite(v)) {
            return 0;
        }
    }
    (void)memcpy(&v, b + offsetof(sc_instance_t, nis), sizeof v);
    if (!sc_isfinite(v) || !(v >= SC_R(0.0))) {
        return 0;
    }
    for (i = 0; i < 2; i++) {
        (void)memcpy(&v, b + offsetof(sc_instance_t, nu_mean) + (size_t)i * sizeof v, sizeof v);
        if (!sc_isfinite(v)) {
            return 0;
        }
    }
    return 1;
}

size_t sc_checkpoint_size(void)
{
    return sizeof(ck_header_t) + sizeof(sc_instance_t);
}

SC_COLD sc_status_t sc_checkpoint_save(const sc_calib_t *cal, uint8_t *buf, size_t cap, size_t *len)
{
    const sc_instance_t *const c = sc_inspect(cal);
    ck_header_t h;
    if (cal == NULL || buf == NULL || cap < sc_checkpoint_size()) {
        return SC_E_ARG;
    }
    h.magic = SC_CHECKPOINT_MAGIC;
    h.version = SC_CHECKPOINT_VERSION;
    h.size = (uint32_t)sizeof(sc_instance_t);
    h.build = CK_BUILD;
    h.crc = 0u;
    h.crc = ~sc_crc32_update(sc_crc32_update(0xFFFFFFFFu, (const uint8_t *)&h, sizeof h),
                          (const uint8_t *)c, sizeof *c);
    (void)memcpy(buf, &h, sizeof h);
    (void)memcpy(buf + sizeof h, c, sizeof *c);
    if (len != NULL) {
        *len = sc_checkpoint_size();
    }
    return SC_OK;
}

SC_COLD sc_status_t sc_checkpoint_load(sc_calib_t *cal, const uint8_t *buf, size_t len)
{
    sc_instance_t *const c = sc_inspect_mut(cal);
    ck_header_t h;
    uint32_t crc, want;
    if (cal == NULL || buf == NULL) {
        return SC_E_ARG;
    }
    if (len != sc_checkpoint_size()) {
        return SC_E_FORMAT;
    }
    (void)memcpy(&h, buf, sizeof h);
    if (h.magic != SC_CHECKPOINT_MAGIC || h.version != SC_CHECKPOINT_VERSION
        || h.size != (uint32_t)sizeof(sc_instance_t) || h.build != CK_BUILD) {
        return SC_E_FORMAT;
    }
    want = h.crc;
    h.crc = 0u;
    crc = ~sc_crc32_update(sc_crc32_update(0xFFFFFFFFu, (const uint8_t *)&h, sizeof h),
                        buf + sizeof h, sizeof(sc_instance_t));
    if (crc != want) {
        return SC_E_CRC;
    }
    if (!checkpoint_sane((const sc_instance_t *)(const void *)(buf + sizeof h))) {
        return SC_E_FORMAT; /* intact but not a state this library could be in */
    }
    (void)memcpy(c, buf + sizeof h, sizeof *c);
    /* the opaque type's tail past the instance: zero, as after sc_init */
    (void)memset((uint8_t *)(void *)cal + sizeof *c, 0, sizeof *cal - sizeof *c);
    return SC_OK;
}

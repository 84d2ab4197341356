/*
 * sc_store.c - two-slot persistent records (sc_store.h): layout, CRC-32,
 * the save order that makes a torn save invalid, and the typed helpers for
 * results and checkpoints. Storage is reached only through the caller's
 * callbacks.
 */
#include <string.h>
#include "sc_store.h"
#include "sc_instance.h"
#include "sc_crc.h"
#include "sc_math.h"
#include "sc_attr.h"

#define HDR SC_STORE_HEADER_BYTES

#if (SC_STORE_CHUNK) < 64u || ((SC_STORE_CHUNK) & ((SC_STORE_CHUNK) - 1u)) != 0u
#error "SC_STORE_CHUNK must be a power of two >= 64"
#endif

/* ------------------------------------------------------------ byte order */

SC_COLD static void put_u32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
    p[2] = (uint8_t)(v >> 16);
    p[3] = (uint8_t)(v >> 24);
}

SC_COLD static uint32_t get_u32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16)
           | ((uint32_t)p[3] << 24);
}

/* ---------------------------------------------------------------- layout */

typedef union {
    uint8_t b[SC_STORE_CHUNK];
    uint64_t align; /* the prog callback gets an 8-byte aligned buffer */
} chunk_t;

SC_COLD static uint32_t round_up(uint32_t x, uint32_t p)
{
    return (x + p - 1u) & ~(p - 1u);
}

/* offset of the header: the commit word has a program unit of its own */
SC_COLD static uint32_t hdr_off(const sc_store_cfg_t *cfg)
{
    return round_up(4u, cfg->prog_size);
}

SC_COLD static uint32_t data_off(const sc_store_cfg_t *cfg)
{
    return round_up(hdr_off(cfg) + HDR, cfg->prog_size);
}

SC_COLD static int cfg_ok(const sc_store_cfg_t *cfg)
{
    uint32_t p, lo, hi;
    if (cfg == NULL || cfg->read == NULL || cfg->prog == NULL) {
        return 0;
    }
    p = cfg->prog_size;
    if (p == 0u || p > SC_STORE_CHUNK || (p & (p - 1u)) != 0u) {
        return 0;
    }
    if (cfg->slot_size % p != 0u || cfg->slot_addr[0] % p != 0u || cfg->slot_addr[1] % p != 0u) {
        return 0;
    }
    if (cfg->slot_size <= data_off(cfg)) {
        return 0;
    }
    lo = cfg->slot_addr[0] < cfg->slot_addr[1] ? cfg->slot_addr[0] : cfg->slot_addr[1];
    hi = cfg->slot_addr[0] < cfg->slot_addr[1] ? cfg->slot_addr[1] : cfg->slot_addr[0];
    if (hi - lo < cfg->slot_size || hi > UINT32_MAX - cfg->slot_size) {
        return 0; /* overlapping slots, or past the end of the address space */
    }
    return 1;
}

SC_COLD uint32_t sc_store_payload_offset(const sc_store_cfg_t *cfg)
{
    return cfg_ok(cfg) ? data_off(cfg) : 0u;
}

SC_COLD uint32_t sc_store_capacity(const sc_store_cfg_t *cfg)
{
    return cfg_ok(cfg) ? cfg->slot_size - data_off(cfg) : 0u;
}

/* ------------------------------------------------------------- slot scan */

typedef enum {
    SLOT_EMPTY = 0, /* no commit word: erased, torn before the commit, invalidated */
    SLOT_CORRUPT,   /* committed, but a CRC fails */
    SLOT_FOREIGN,   /* a good record of another type, or an unknown version */
    SLOT_VALID      /* a good record of the type asked for */
} slot_state_t;

typedef struct {
    slot_state_t state;
    uint32_t seq, len, crc;
} slot_t;

SC_COLD static int newer(uint32_t a, uint32_t b)
{
    return (int32_t)(a - b) > 0;
}

/* CRC-32 of n bytes of storage at addr. */
SC_COLD static sc_status_t crc_storage(const sc_store_cfg_t *cfg, uint32_t addr, uint32_t n,
                               uint32_t *crc)
{
    chunk_t buf;
    uint32_t c = 0xFFFFFFFFu;
    while (n > 0u) {
        const uint32_t k = n < SC_STORE_CHUNK ? n : SC_STORE_CHUNK;
        if (cfg->read(cfg->context, addr, buf.b, k) != 0) {
            return SC_E_IO;
        }
        c = sc_crc32_update(c, buf.b, k);
        addr += k;
        n -= k;
    }
    *crc = ~c;
    return SC_OK;
}

SC_COLD static sc_status_t scan_slot(const sc_store_cfg_t *cfg, int s, uint32_t type, slot_t *out)
{
    const uint32_t base = cfg->slot_addr[s];
    uint8_t h[HDR];
    uint8_t commit[4];
    uint32_t crc;
    sc_status_t st;
    (void)memset(out, 0, sizeof *out);
    out->state = SLOT_EMPTY;
    if (cfg->read(cfg->context, base, commit, 4u) != 0) {
        return SC_E_IO;
    }
    if (get_u32(commit) != SC_STORE_COMMIT) {
        return SC_OK;
    }
    if (cfg->read(cfg->context, base + hdr_off(cfg), h, HDR) != 0) {
        return SC_E_IO;
    }
    if (~sc_crc32_update(0xFFFFFFFFu, h, HDR - 4u) != get_u32(h + 24)) {
        out->state = SLOT_CORRUPT;
        return SC_OK;
    }
    out->seq = get_u32(h + 16);
    out->len = get_u32(h + 12);
    out->crc = get_u32(h + 20);
    if (get_u32(h) != SC_STORE_MAGIC
        || get_u32(h + 4) != (SC_STORE_VERSION | ((uint32_t)HDR << 16))) {
        out->state = SLOT_FOREIGN;
        return SC_OK;
    }
    if (out->len > cfg->slot_size - data_off(cfg)) {
        out->state = SLOT_CORRUPT; /* a good CRC over a length we never write */
        return SC_OK;
    }
    if (get_u32(h + 8) != type) {
        out->state = SLOT_FOREIGN;
        return SC_OK;
    }
    st = crc_storage(cfg, base + data_off(cfg), out->len, &crc);
    if (st != SC_OK) {
        return st;
    }
    out->state = crc == out->crc ? SLOT_VALID : SLOT_CORRUPT;
    return SC_OK;
}

/* Scans both slots; *best = newest valid slot or -1. */
SC_COLD static sc_status_t scan(const sc_store_cfg_t *cfg, uint32_t type, slot_t sl[2], int *best)
{
    sc_status_t st;
    int s;
    *best = -1;
    for (s = 0; s < 2; s++) {
        st = scan_slot(cfg, s, type, &sl[s]);
        if (st != SC_OK) {
            return st;
        }
        if (sl[s].state == SLOT_VALID && (*best < 0 || newer(sl[s].seq, sl[*best].seq))) {
            *best = s;
        }
    }
    return SC_OK;
}

SC_COLD sc_status_t sc_store_find(const sc_store_cfg_t *cfg, uint32_t type, sc_store_info_t *info)
{
    slot_t sl[2];
    sc_status_t st;
    int best;
    if (!cfg_ok(cfg) || info == NULL) {
        return SC_E_ARG;
    }
    st = scan(cfg, type, sl, &best);
    if (st != SC_OK) {
        return st;
    }
    if (best < 0) {
        if (sl[0].state == SLOT_FOREIGN || sl[1].state == SLOT_FOREIGN) {
            return SC_E_FORMAT;
        }
        if (sl[0].state == SLOT_CORRUPT || sl[1].state == SLOT_CORRUPT) {
            return SC_E_CRC;
        }
        return SC_E_STATE;
    }
    info->type = type;
    info->seq = sl[best].seq;
    info->len = sl[best].len;
    info->crc = sl[best].crc;
    info->slot = best;
    info->addr = cfg->slot_addr[best] + data_off(cfg);
    return SC_OK;
}

SC_COLD sc_status_t sc_store_load(const sc_store_cfg_t *cfg, uint32_t type, void *buf, uint32_t cap,
                          uint32_t *len, sc_store_info_t *info)
{
    sc_store_info_t in;
    uint8_t *dst = (uint8_t *)buf;
    uint32_t off;
    sc_status_t st;
    if (!cfg_ok(cfg) || (buf == NULL && cap > 0u)) {
        return SC_E_ARG;
    }
    st = sc_store_find(cfg, type, &in);
    if (st != SC_OK) {
        return st;
    }
    if (len != NULL) {
        *len = in.len;
    }
    if (in.len > cap) {
        return SC_E_ARG;
    }
    for (off = 0; off < in.len; off += SC_STORE_CHUNK) {
        const uint32_t k = in.len - off < SC_STORE_CHUNK ? in.len - off : SC_STORE_CHUNK;
        if (cfg->read(cfg->context, in.addr + off, dst + off, k) != 0) {
            return SC_E_IO;
        }
    }
    /* the bytes in RAM are those of the record (storage did not change
     * under the load, the read was not disturbed) */
    if (~sc_crc32_update(0xFFFFFFFFu, dst, in.len) != in.crc) {
        return SC_E_CRC;
    }
    if (info != NULL) {
        *info = in;
    }
    return SC_OK;
}

/* ------------------------------------------------------------------ save */

/* Programs n bytes from src at addr, padding the last unit with 0xFF. */
SC_COLD static sc_status_t prog_bytes(const sc_store_cfg_t *cfg, uint32_t addr, const uint8_t *src,
                              uint32_t n)
{
    chunk_t buf;
    while (n > 0u) {
        const uint32_t k = n < SC_STORE_CHUNK ? n : SC_STORE_CHUNK;
        const uint32_t kp = round_up(k, cfg->prog_size);
        (void)memcpy(buf.b, src, k);
        (void)memset(buf.b + k, 0xFF, kp - k);
        if (cfg->prog(cfg->context, addr, buf.b, kp) != 0) {
            return SC_E_IO;
        }
        addr += kp;
        src = &src[k];
        n -= k;
    }
    return SC_OK;
}

/* The commit unit: the commit word (or zeros, to invalidate) and 0xFF. */
SC_COLD static sc_status_t prog_commit(const sc_store_cfg_t *cfg, uint32_t base, int valid)
{
    chunk_t buf;
    const uint32_t n = hdr_off(cfg);
    (void)memset(buf.b, 0xFF, n);
    if (valid != 0) {
        put_u32(buf.b, SC_STORE_COMMIT);
    } else {
        (void)memset(buf.b, 0x00, n);
    }
    return cfg->prog(cfg->context, base, buf.b, n) != 0 ? SC_E_IO : SC_OK;
}

SC_COLD sc_status_t sc_store_save(const sc_store_cfg_t *cfg, uint32_t type, const void *data,
                          uint32_t len)
{
    slot_t sl[2], chk;
    uint8_t h[HDR];
    uint32_t base, seq;
    sc_status_t st;
    int best, s;
    if (!cfg_ok(cfg) || (data == NULL && len > 0u) || len > cfg->slot_size - data_off(cfg)) {
        return SC_E_ARG;
    }
    st = scan(cfg, type, sl, &best);
    if (st != SC_OK) {
        return st;
    }
    s = best < 0 ? 0 : 1 - best;
    seq = best < 0 ? 1u : sl[best].seq + 1u;
    base = cfg->slot_addr[s];
    /* 1. the target slot stops being a record before any of it changes */
    if (cfg->erase != NULL) {
        if (cfg->erase(cfg->context, base, cfg->slot_size) != 0) {
            return SC_E_IO;
        }
    } else {
        st = prog_commit(cfg, base, 0);
        if (st != SC_OK) {
            return st;
        }
    }
    /* 2. payload, 3. header, 4. commit word */
    st = prog_bytes(cfg, base + data_off(cfg), (const uint8_t *)data, len);
    if (st != SC_OK) {
        return st;
    }
    put_u32(h + 0, SC_STORE_MAGIC);
    put_u32(h + 4, SC_STORE_VERSION | ((uint32_t)HDR << 16));
    put_u32(h + 8, type);
    put_u32(h + 12, len);
    put_u32(h + 16, seq);
    put_u32(h + 20, ~sc_crc32_update(0xFFFFFFFFu, (const uint8_t *)data, len));
    put_u32(h + 24, ~sc_crc32_update(0xFFFFFFFFu, h, HDR - 4u));
    st = prog_bytes(cfg, base + hdr_off(cfg), h, HDR);
    if (st != SC_OK) {
        return st;
    }
    st = prog_commit(cfg, base, 1);
    if (st != SC_OK) {
        return st;
    }
    /* read back: a medium that silently dropped the write is an I/O error */
    st = scan_slot(cfg, s, type, &chk);
    if (st != SC_OK) {
        return st;
    }
    if (chk.state != SLOT_VALID || chk.seq != seq || chk.len != len) {
        return SC_E_IO;
    }
    return SC_OK;
}

SC_COLD sc_status_t sc_store_clear(const sc_store_cfg_t *cfg)
{
    sc_status_t st;
    int s;
    if (!cfg_ok(cfg)) {
        return SC_E_ARG;
    }
    for (s = 0; s < 2; s++) {
        if (cfg->erase != NULL) {
            if (cfg->erase(cfg->context, cfg->slot_addr[s], cfg->slot_size) != 0) {
                return SC_E_IO;
            }
        } else {
            st = prog_commit(cfg, cfg->slot_addr[s], 0);
            if (st != SC_OK) {
                return st;
            }
        }
    }
    return SC_OK;
}

/* ---------------------------------------------------------------- result */

SC_COLD sc_status_t sc_store_result_from_calib(const sc_calib_t *c, sc_store_result_t *r)
{
    sc_real_t sigma[SC_N_STATES];
    sc_status_t st;
    if (c == NULL || r == NULL) {
        return SC_E_ARG;
    }
    st = sc_instance_sigmas(sc_inspect(c), sigma);
    if (st != SC_OK) {
        return st;
    }
    (void)memset(r, 0, sizeof *r);
    r->layout = SC_STORE_RESULT_LAYOUT;
    r->cycles = sc_inspect(c)->cnt.cycles;
    r->duration_s = sc_inspect(c)->duration_s;
    st = sc_coeffs_from_calib(c, &r->coeffs);
    if (st != SC_OK) {
        return st;
    }
    (void)memcpy(r->sigma, sigma, sizeof r->sigma);
    return SC_OK;
}

SC_COLD sc_status_t sc_store_save_result(const sc_store_cfg_t *cfg, const sc_store_result_t *r)
{
    if (r == NULL || r->layout != SC_STORE_RESULT_LAYOUT) {
        return SC_E_ARG;
    }
    return sc_store_save(cfg, SC_STORE_TYPE_RESULT, r, (uint32_t)sizeof *r);
}

SC_COLD sc_status_t sc_store_load_result(const sc_store_cfg_t *cfg, sc_store_result_t *r)
{
    sc_store_result_t tmp;
    uint32_t len = 0;
    sc_status_t st;
    if (r == NULL) {
        return SC_E_ARG;
    }
    st = sc_store_load(cfg, SC_STORE_TYPE_RESULT, &tmp, (uint32_t)sizeof tmp, &len, NULL);
    if (st == SC_E_ARG && cfg_ok(cfg)) {
        return SC_E_FORMAT; /* a longer record than this build's */
    }
    if (st != SC_OK) {
        return st;
    }
    if (len != (uint32_t)sizeof tmp || tmp.layout != SC_STORE_RESULT_LAYOUT) {
        return SC_E_FORMAT;
    }
    *r = tmp;
    return SC_OK;
}

/* ------------------------------------------------------------ checkpoint */

SC_COLD sc_status_t sc_store_save_checkpoint(const sc_store_cfg_t *cfg, const sc_calib_t *c,
                                     uint8_t *scratch, size_t cap)
{
    size_t len = 0;
    sc_status_t st;
    if (c == NULL || scratch == NULL) {
        return SC_E_ARG;
    }
    st = sc_checkpoint_save(c, scratch, cap, &len);
    if (st != SC_OK) {
        return st;
    }
    return sc_store_save(cfg, SC_STORE_TYPE_CHECKPOINT, scratch, (uint32_t)len);
}

SC_COLD sc_status_t sc_store_load_checkpoint(const sc_store_cfg_t *cfg, sc_calib_t *c,
                                     uint8_t *scratch, size_t cap)
{
    uint32_t len = 0;
    sc_status_t st;
    if (c == NULL || scratch == NULL) {
        return SC_E_ARG;
    }
    st = sc_store_load(cfg, SC_STORE_TYPE_CHECKPOINT, scratch,
                       (uint32_t)(cap < (size_t)UINT32_MAX ? cap : (size_t)UINT32_MAX), &len, NULL);
    if (st != SC_OK) {
        return st;
    }
    return sc_checkpoint_load(c, scratch, len);
}

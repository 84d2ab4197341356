/* sch_wire.c - structural check of LCM wire data (see sch_wire.h). */
#include <stddef.h>
#include "sch_wire.h"

#define SCH_WIRE_MAX_FIELDS 16

int64_t sch_wire_be64(const uint8_t *p)
{
    uint64_t v = 0;
    int i;
    for (i = 0; i < 8; i++) {
        v = (v << 8) | p[i];
    }
    return (int64_t)v;
}

static int64_t be_signed(const uint8_t *p, int nbytes)
{
    uint64_t v = 0;
    int i;
    for (i = 0; i < nbytes; i++) {
        v = (v << 8) | p[i];
    }
    if (nbytes < 8 && (p[0] & 0x80u) != 0) {
        v |= ~(uint64_t)0 << (8 * nbytes); /* sign extension */
    }
    return (int64_t)v;
}

static int width(sch_wire_kind_t k)
{
    return k == SCH_W_F64 ? 8 : (int)k;
}

sch_wire_status_t sch_wire_check(const sch_wire_layout_t *l, int64_t fingerprint,
                                 const uint8_t *buf, int len)
{
    int64_t value[SCH_WIRE_MAX_FIELDS]; /* first element of each integer field */
    long pos = 8;
    int f;
    if (buf == NULL || len < 8) {
        return SCH_WIRE_TRUNCATED;
    }
    if (sch_wire_be64(buf) != fingerprint) {
        return SCH_WIRE_FINGERPRINT;
    }
    for (f = 0; f < l->n_fields && f < SCH_WIRE_MAX_FIELDS; f++) {
        const sch_wire_field_t *fd = &l->fields[f];
        long n = fd->count, e;
        value[f] = 0;
        if (fd->size_field >= 0) {
            n = (long)value[fd->size_field];
            if (n < 0 || n > l->max_elements) {
                return SCH_WIRE_BAD_SIZE;
            }
        }
        for (e = 0; e < n; e++) {
            if (fd->kind == SCH_W_STR) {
                int64_t slen;
                if (len - pos < 4) {
                    return SCH_WIRE_TRUNCATED;
                }
                slen = be_signed(buf + pos, 4);
                pos += 4;
                if (slen < 1 || slen > l->max_string) {
                    return SCH_WIRE_BAD_STRING;
                }
                if (len - pos < slen) {
                    return SCH_WIRE_TRUNCATED;
                }
                if (buf[pos + slen - 1] != 0) {
                    return SCH_WIRE_BAD_STRING;
                }
                pos += (long)slen;
            } else {
                const int w = width(fd->kind);
                if (len - pos < w) {
                    return SCH_WIRE_TRUNCATED;
                }
                if (e == 0 && fd->kind != SCH_W_F64) {
                    value[f] = be_signed(buf + pos, w);
                }
                pos += w;
            }
        }
    }
    return pos == len ? SCH_WIRE_OK : SCH_WIRE_TRAILING;
}

const char *sch_wire_status_str(sch_wire_status_t s)
{
    switch (s) {
    case SCH_WIRE_OK:
        return "ok";
    case SCH_WIRE_TRUNCATED:
        return "truncated";
    case SCH_WIRE_FINGERPRINT:
        return "wrong fingerprint";
    case SCH_WIRE_BAD_SIZE:
        return "bad array size";
    case SCH_WIRE_BAD_STRING:
        return "bad string";
    case SCH_WIRE_TRAILING:
        return "trailing bytes";
    }
    return "?";
}

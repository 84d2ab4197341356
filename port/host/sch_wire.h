/*
 * sch_wire.h - structural check of LCM wire data before decoding.
 *
 * lcm-gen's C decoders (LCM 1.3.1) trust the data more than a receiver of
 * foreign or damaged messages can: a negative or huge array size is passed
 * to malloc, a string need not end in NUL, and a failure half-way leaks
 * what was already allocated (and leaves pointers that decode_cleanup would
 * free uninitialised). This walks the encoding of a message from a table of
 * its fields, without allocating, and accepts it only if the generated
 * decoder can then decode exactly `len` bytes into sane sizes.
 */
#ifndef SCH_WIRE_H
#define SCH_WIRE_H

#include <stdint.h>

typedef enum {
    SCH_W_I8 = 1,
    SCH_W_I16 = 2,
    SCH_W_I32 = 4,
    SCH_W_I64 = 8,
    SCH_W_F64 = 9,   /* 8 bytes */
    SCH_W_STR = 10   /* int32 length including NUL, then the bytes */
} sch_wire_kind_t;

typedef struct {
    sch_wire_kind_t kind;
    int count;       /* fixed number of elements (1 for a scalar) ... */
    int size_field;  /* ... or, if >= 0, the index of the earlier integer
                        field whose value is the number of elements */
} sch_wire_field_t;

typedef struct {
    const char *type_name;           /* "imu_raw_t" */
    const sch_wire_field_t *fields;
    int n_fields;
    int max_elements;                /* largest variable array accepted */
    int max_string;                  /* longest string accepted, bytes incl. NUL */
} sch_wire_layout_t;

typedef enum {
    SCH_WIRE_OK = 0,
    SCH_WIRE_TRUNCATED = -1,    /* shorter than its fields say */
    SCH_WIRE_FINGERPRINT = -2,  /* another type (or another version of it) */
    SCH_WIRE_BAD_SIZE = -3,     /* negative or too large array size */
    SCH_WIRE_BAD_STRING = -4,   /* string length < 1, too long, or no NUL */
    SCH_WIRE_TRAILING = -5      /* bytes left over after the last field */
} sch_wire_status_t;

/* Checks len bytes at buf against the layout and the expected fingerprint
 * (the first 8 bytes, big-endian). */
sch_wire_status_t sch_wire_check(const sch_wire_layout_t *l, int64_t fingerprint,
                                 const uint8_t *buf, int len);

/* Short constant description of a status ("truncated", ...). */
const char *sch_wire_status_str(sch_wire_status_t s);

/* Big-endian 64-bit value at p (the fingerprint of an encoded message). */
int64_t sch_wire_be64(const uint8_t *p);

#endif /* SCH_WIRE_H */

/*
 * sc_store.h - persistent records of selfcal: the calibration result that
 * navigation mode applies, and checkpoints of a running calibration.
 *
 * The storage itself belongs to the platform: the caller describes one
 * region of it in an sc_store_cfg_t (three callbacks with a void *context,
 * the littlefs pattern; port/sc_port.h has ready-made ones for the host and
 * the Cortex-M4 target). The library never touches storage any other way.
 *
 * TWO SLOTS, WRITTEN ALTERNATELY. A region holds two slots. A save goes to
 * the slot that does NOT hold the newest valid record, so a power cut at
 * any moment of a save leaves the previous record intact; a load takes the
 * valid record with the highest sequence number. Use one region (one
 * sc_store_cfg_t) per kind of record: a checkpoint saved into the result's
 * region would push the previous result out.
 *
 * SLOT LAYOUT (P = cfg->prog_size, every field little-endian):
 *   offset 0            commit word 0x5A3CC3A5, alone in its program unit
 *                       (round_up(4, P) bytes, the rest padded with 0xFF)
 *   offset H = round_up(4, P)   header, 28 bytes:
 *       magic "SCR1" (0x31524353), version (u16) | header size (u16) << 16,
 *       type, payload length, sequence number, CRC-32 of the payload,
 *       CRC-32 of the 24 bytes before it
 *   offset D = round_up(H + 28, P)   payload, padded with 0xFF to a multiple of P
 * A save erases the slot, programs the payload, then the header, then the
 * commit word, each unit once. A record counts only with the exact commit
 * word, a good header CRC, a known version and a good payload CRC, so a
 * save cut short anywhere before its last program call is never taken for
 * valid: the commit word is written last and none of its bytes is 0x00 or
 * 0xFF (the erased value of common flash), so a torn commit word cannot
 * read as complete. CRC-32 is the IEEE/zlib one (reflected 0xEDB88320,
 * init and final xor 0xFFFFFFFF), so host tools can check a dump.
 *
 * The payload is opaque bytes. The typed helpers below store structs of the
 * library in their in-memory layout with a layout word (real type, state
 * count, version) that the load checks: a record is read back by the same
 * build configuration, on the same kind of processor, not interchanged
 * between a double host build and a float32 target.
 *
 * No allocation, no globals. Writes are staged through a 64-byte buffer on
 * the stack (SC_STORE_CHUNK), so prog always gets an address and a length
 * that are multiples of prog_size and a buffer aligned to 8 bytes; reads
 * are made in pieces of at most SC_STORE_CHUNK bytes. Time: a save scans
 * both slots, erases one, makes ceil(len / 64) + 2 program calls and reads
 * the slot back; a load reads and CRCs both slots and the payload once more
 * (about 10 instructions per byte, nibble-table CRC). Stack: at most 680
 * bytes (sc_store_load_result, float build, -O2). Not reentrant per
 * region: one caller at a time.
 */
#ifndef SC_STORE_H
#define SC_STORE_H

#include "sc_types.h"
#include "sc_calib.h"

/* Largest program unit (bytes, a power of two) and the staging buffer. */
#ifndef SC_STORE_CHUNK
#define SC_STORE_CHUNK 64u
#endif

#define SC_STORE_MAGIC 0x31524353u   /* "SCR1" */
#define SC_STORE_COMMIT 0x5A3CC3A5u
#define SC_STORE_VERSION 1u
#define SC_STORE_HEADER_BYTES 28u

/* Record types of the typed helpers (any other value is the caller's). */
#define SC_STORE_TYPE_RESULT 1u
#define SC_STORE_TYPE_CHECKPOINT 2u

/*
 * Storage callbacks. addr is relative to the device the context describes;
 * every callback blocks until done and returns 0 on success or a negative
 * value on failure (the store reports SC_E_IO).
 *   read   any addr, 1 <= len <= SC_STORE_CHUNK, buf of any alignment
 *          (sc_store_load reads straight into the caller's buffer).
 *   prog   addr and len multiples of prog_size, len <= SC_STORE_CHUNK,
 *          buf aligned to 8 bytes; programs bytes that were erased since
 *          they were last programmed; returns when the data is durable, in
 *          call order (a write cache must be flushed).
 *   erase  addr = a slot address, len = slot_size; afterwards the slot
 *          reads as the medium's erased value (0xFF on NOR flash). May be
 *          NULL for media that can overwrite in place (RAM, FRAM, a file):
 *          the store then first overwrites the commit unit with zeros, so
 *          the old record is invalid before its bytes change.
 */
typedef int (*sc_store_read_fn)(void *context, uint32_t addr, void *buf, uint32_t len);
typedef int (*sc_store_prog_fn)(void *context, uint32_t addr, const void *buf, uint32_t len);
typedef int (*sc_store_erase_fn)(void *context, uint32_t addr, uint32_t len);

typedef struct {
    void *context;              /* passed to every callback */
    sc_store_read_fn read;
    sc_store_prog_fn prog;
    sc_store_erase_fn erase;    /* NULL: overwrite in place (see above) */
    uint32_t slot_addr[2];      /* the two slots, each a whole number of erase blocks */
    uint32_t slot_size;         /* bytes per slot, multiple of prog_size */
    uint32_t prog_size;         /* program unit: 1, 2, 4, ... SC_STORE_CHUNK */
} sc_store_cfg_t;

/* Where a valid record is. */
typedef struct {
    uint32_t type;
    uint32_t seq;               /* 1 for the first save, +1 per save (wraps) */
    uint32_t len;               /* payload bytes */
    uint32_t crc;               /* CRC-32 of the payload */
    int slot;                   /* 0 or 1 */
    uint32_t addr;              /* storage address of the payload */
} sc_store_info_t;

/* Payload offset and the largest payload one slot of cfg holds. */
uint32_t sc_store_payload_offset(const sc_store_cfg_t *cfg);
uint32_t sc_store_capacity(const sc_store_cfg_t *cfg);

/*
 * Saves len bytes as a record of the given type into the slot that does not
 * hold the newest valid record of that type (a slot holding something else
 * - another type, a torn or corrupt record - is overwritten first).
 * Errors: SC_E_ARG (NULL or inconsistent cfg, slots overlapping, len larger
 * than sc_store_capacity), SC_E_IO (a callback failed: the previous record
 * is still the one that loads).
 */
sc_status_t sc_store_save(const sc_store_cfg_t *cfg, uint32_t type, const void *data,
                          uint32_t len);

/*
 * Finds the newest valid record of the type (both slots are read and their
 * CRCs checked) and describes it in *info. Errors: SC_E_ARG, SC_E_IO, and
 * when there is no valid record of the type: SC_E_FORMAT if a slot holds a
 * valid record of another type or an unknown version, else SC_E_CRC if a
 * slot holds a committed record whose CRC fails, else SC_E_STATE (nothing
 * stored: both slots erased, or only torn saves). On memory-mapped flash
 * the payload can then be used in place at info->addr.
 */
sc_status_t sc_store_find(const sc_store_cfg_t *cfg, uint32_t type, sc_store_info_t *info);

/*
 * sc_store_find, then reads the payload into buf (cap bytes) and checks the
 * CRC of what arrived in RAM against the record's. *len (may be NULL) receives the payload length,
 * also on SC_E_ARG when cap is too small; info may be NULL. Errors: those
 * of sc_store_find, SC_E_ARG (cap too small), SC_E_CRC (the payload read
 * back does not match: storage changed under the load); buf is then
 * garbage.
 */
sc_status_t sc_store_load(const sc_store_cfg_t *cfg, uint32_t type, void *buf, uint32_t cap,
                          uint32_t *len, sc_store_info_t *info);

/* Erases both slots (factory reset of the region). SC_E_ARG, SC_E_IO. */
sc_status_t sc_store_clear(const sc_store_cfg_t *cfg);

/* ---- the calibration result ------------------------------------------ */

/* What navigation mode needs (sc_compensate) and how good it is. */
#define SC_STORE_RESULT_VERSION 1u
#define SC_STORE_RESULT_LAYOUT                                                       \
    ((uint32_t)sizeof(sc_real_t) | ((uint32_t)SC_N_STATES << 8)                     \
     | ((uint32_t)SC_STORE_RESULT_VERSION << 24))

typedef struct {
    uint32_t layout;            /* SC_STORE_RESULT_LAYOUT */
    uint32_t cycles;            /* filter cycles behind the estimates */
    sc_real_t duration_s;       /* time covered by used samples */
    sc_coeffs_t coeffs;         /* estimates (internal units) and t_ref_c */
    sc_real_t sigma[SC_N_STATES]; /* 1-sigma of each state, internal units */
} sc_store_result_t;

/* Fills *r from a calibration (estimates as sc_coeffs_from_calib, sigmas
 * from the factor). SC_E_ARG, or the factor's error (SC_E_DIM, SC_E_NAN). */
sc_status_t sc_store_result_from_calib(const sc_calib_t *c, sc_store_result_t *r);

/* Saves *r as an SC_STORE_TYPE_RESULT record (SC_E_ARG if r->layout is not
 * this build's). Errors of sc_store_save. */
sc_status_t sc_store_save_result(const sc_store_cfg_t *cfg, const sc_store_result_t *r);

/* Loads the newest result into *r, which is untouched on any error.
 * Errors of sc_store_load; SC_E_FORMAT if the record's size or layout word
 * is not this build's. */
sc_status_t sc_store_load_result(const sc_store_cfg_t *cfg, sc_store_result_t *r);

/* ---- checkpoints of a running calibration ----------------------------- */

/*
 * sc_checkpoint_save into scratch (cap >= sc_checkpoint_size() bytes), then
 * sc_store_save as SC_STORE_TYPE_CHECKPOINT. The scratch buffer is the
 * price of keeping the checkpoint format in sc_checkpoint.c; it may be any RAM
 * that is free at that moment. Errors of both.
 */
sc_status_t sc_store_save_checkpoint(const sc_store_cfg_t *cfg, const sc_calib_t *c,
                                     uint8_t *scratch, size_t cap);

/*
 * sc_store_load into scratch, then sc_checkpoint_load into *c (untouched on
 * any error). On memory-mapped flash, sc_store_find and sc_checkpoint_load
 * on the payload in place need no scratch. Errors of both.
 */
sc_status_t sc_store_load_checkpoint(const sc_store_cfg_t *cfg, sc_calib_t *c,
                                     uint8_t *scratch, size_t cap);

#endif /* SC_STORE_H */

/*
 * hs_checkpoint.h - host_sim's power-loss protection: --checkpoint DIR saves
 * the whole run (every unit's calibration, via sc_checkpoint_save, plus
 * host_sim's own counters) every --checkpoint-every S seconds of stream time
 * into one two-slot record store (lib/include/sc_store.h) on the POSIX
 * port's file-backed storage (port/host/port_posix.h, NOR rules enforced),
 * with an fdatasync at each of the store's ordering points (after the
 * erase, before the header, before and after the commit word; none with
 * --checkpoint-no-sync).
 * --resume loads the newest valid record at the start.
 *
 * ONE RECORD FOR ALL UNITS. A save writes every unit at the same message
 * boundary, so a power cut anywhere leaves either the previous or the new
 * record of the whole run, never units from different moments. Record
 * (type HS_CKPT_TYPE, this build's in-memory layout, like the library's
 * checkpoint): a head (stream position, intake statistics), then per unit
 * its hs_unit_t and its sc_checkpoint_save bytes, each 16-byte aligned.
 *
 * RESUME. From a log, the first `delivered` messages of the log (the
 * stream position of the record) are skipped, after checking that the log
 * is the one the record was made from (CRC-32 of the last message before
 * the checkpoint), so nothing is fed twice and the run continues exactly
 * where the record was taken: the final result is the uninterrupted run's,
 * bit for bit (tests/host/test_host_ckpt.c). Live, nothing is skipped:
 * samples sent while host_sim was down are seq gaps (lost samples).
 * Anything else - no file, both slots erased, torn or corrupt records, a
 * record of another build, a record of another log, a unit whose library
 * checkpoint does not load - is reported on stderr, in the report and in
 * the JSON ("checkpoint"), and the run starts cleanly from scratch (all
 * units: a partial restore would skip data of the others).
 */
#ifndef HS_CHECKPOINT_H
#define HS_CHECKPOINT_H

#include <stdint.h>
#include <stdio.h>
#include "sc_store.h"
#include "port_posix.h"
#include "hs_units.h"
#include "hs_intake.h"

#define HS_CKPT_FILE "host_sim.ckpt"
#define HS_CKPT_TYPE 0x4B435348u      /* "HSCK": the store's record type */
#define HS_CKPT_MAGIC 0x31504B43u     /* "CKP1": the record's head */
#define HS_CKPT_VERSION 2u /* 2: issue 13 counters (refused per unit_id, evictions, time jumps) */

/* What --resume found. */
typedef enum {
    HS_CKPT_OFF = 0,        /* no --resume */
    HS_CKPT_RESUMED,        /* restored */
    HS_CKPT_NONE,           /* no checkpoint: no file, or both slots erased */
    HS_CKPT_TORN,           /* only torn saves (power cut during the first one) */
    HS_CKPT_CORRUPT,        /* a committed record fails its CRC (both slots) */
    HS_CKPT_FORMAT,         /* a record of another build, version or type */
    HS_CKPT_MISMATCH,       /* a record of another log */
    HS_CKPT_ERROR           /* the file could not be read */
} hs_ckpt_resume_t;

/* State of one slot of the store, as --resume found it. */
typedef enum {
    HS_SLOT_ERASED = 0,     /* every byte 0xFF */
    HS_SLOT_VALID,          /* a complete record (seq) */
    HS_SLOT_TORN,           /* written, but without a commit word: a save cut short */
    HS_SLOT_CORRUPT,        /* committed, CRC fails */
    HS_SLOT_FOREIGN,        /* a valid record of another type or version */
    HS_SLOT_UNREAD          /* not inspected (no file, I/O error) */
} hs_slot_state_t;

typedef struct {
    /* configuration */
    char path[4096];
    double every_s;
    int sync;
    int live;                       /* set by the caller: the input is live LCM */
    int open;
    sc_posix_storage_t dev;
    sc_store_cfg_t cfg;
    uint8_t *rec;                   /* record staging, capacity rec_cap */
    size_t rec_cap;
    /* stream position: messages delivered by the transport, and the last one */
    long delivered;
    uint8_t *last;
    size_t last_len, last_cap;
    int64_t next_utime;             /* next save at this stream time (us) */
    int have_next;
    /* saves */
    long saves, save_failures;
    uint32_t last_seq;              /* store sequence number of the last save */
    double last_stream_s;           /* stream time of the last save */
    /* resume */
    hs_ckpt_resume_t resume;
    hs_slot_state_t slot[2];
    uint32_t slot_seq[2];
    long skip;                      /* messages still to drop (log resume) */
    long skipped;                   /* messages dropped */
    uint32_t resumed_seq;
    double resumed_stream_s;
    int units_restored;
    char detail[256];               /* why a resume failed, for humans */
} hs_ckpt_t;

/* Bytes of the storage file and of one slot (fixed by HS_MAX_UNITS and the build). */
uint32_t hs_ckpt_slot_bytes(void);
uint32_t hs_ckpt_device_bytes(void);

/* Creates dir if needed and opens dir/HS_CKPT_FILE as the storage device.
 * 0, or -1 with the reason in err. */
int hs_ckpt_open(hs_ckpt_t *k, const char *dir, double every_s, int sync, char *err, size_t n);
void hs_ckpt_close(hs_ckpt_t *k);

/* --resume: inspects both slots, loads the newest valid record into units
 * and in (which must be freshly initialised), checks it against the log
 * (log_path; NULL for live) and arms the skip. Reports on stderr. Returns
 * k->resume; on anything but HS_CKPT_RESUMED, units and in are clean. */
hs_ckpt_resume_t hs_ckpt_resume(hs_ckpt_t *k, hs_units_t *units, hs_intake_t *in,
                                const char *log_path);

/* Every message from the transport, before the intake: 1 = drop it (part of
 * the stream a resumed record already holds), 0 = feed it. Keeps the last
 * message for the record's log check. */
int hs_ckpt_message(hs_ckpt_t *k, const char *channel, const uint8_t *data, int len);

/* After every message fed: saves when the stream time reached the next
 * checkpoint time. */
void hs_ckpt_after_message(hs_ckpt_t *k, const hs_units_t *units, const hs_intake_t *in);

/* Saves now (also at a SIGINT/SIGTERM stop). 0, or -1 (counted, reported). */
int hs_ckpt_save(hs_ckpt_t *k, const hs_units_t *units, const hs_intake_t *in);

/* Names for the report and the JSON. */
const char *hs_ckpt_resume_name(hs_ckpt_resume_t r);
const char *hs_ckpt_slot_name(hs_slot_state_t s);

/* One line per fact, for the report on stdout. */
void hs_ckpt_report(const hs_ckpt_t *k, FILE *f);

/* Adds "checkpoint": {...} as the last key of host_sim's result JSON at
 * path (written by hs_json_write just before). 0 or -1. */
int hs_ckpt_json_append(const hs_ckpt_t *k, const char *path);

/* Inspects a checkpoint file without loading it (tests, tools): both
 * slots' states and sequence numbers. 0, or -1 if it cannot be opened. */
int hs_ckpt_inspect_file(const char *path, hs_slot_state_t state[2], uint32_t seq[2]);

#endif /* HS_CHECKPOINT_H */

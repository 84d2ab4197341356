/*
 * sch_logread.h - reading an LCM log file (the lcm-logger format) without
 * trusting it: events are 28-byte big-endian headers (sync word 0xEDA1DA01,
 * event number, timestamp, channel length, data length), then the channel
 * name and the data.
 *
 * The file must be a regular file; it is mapped once and read only up to
 * the size it had when opened, so every loop is bounded by that size. An
 * event is taken only if its header is plausible (sync word, channel length
 * 1..255, data length 0..16 MiB) and the bytes right after it are the next
 * header's sync word or the end of the file. Otherwise the reader
 * resynchronises on the next sync word after the damaged header's start:
 * if that is inside the event the lengths claimed, the lengths were wrong
 * and the event is dropped; if it is after the event's end, the event is
 * kept and the bytes between are garbage. Each skipped region is counted
 * (offset and length, the first SCH_LOG_DAMAGE_MAX of them kept); only a
 * damaged tail without any later sync word ends the log ("truncated").
 * Work is linear in the file size: no byte is scanned more than twice.
 */
#ifndef SCH_LOGREAD_H
#define SCH_LOGREAD_H

#include <stddef.h>
#include <stdint.h>

#define SCH_LOG_SYNC 0xEDA1DA01u
#define SCH_LOG_MAX_CHANNEL 255
#define SCH_LOG_MAX_DATA (16 * 1024 * 1024)
#define SCH_LOG_DAMAGE_MAX 32

typedef struct {
    long long offset;        /* byte offset of the first skipped byte */
    long long bytes;         /* skipped bytes */
} sch_log_damage_t;

typedef struct {
    int fd;                  /* -1: a buffer in memory (not mapped) */
    const uint8_t *map;      /* the file, size bytes (NULL if empty) */
    long long size;          /* file size when opened, bytes */
    long long pos;           /* bytes consumed */
    char chan[SCH_LOG_MAX_CHANNEL + 1];
    /* the current event */
    int64_t eventnum;
    int64_t timestamp;
    const char *channel;     /* NUL-terminated */
    const uint8_t *data;     /* inside the mapping */
    int32_t datalen;
    /* damage found */
    long long skipped_bytes; /* bytes skipped while resynchronising */
    long resyncs;            /* damaged regions (event headers) skipped */
    int truncated;           /* the file ended inside an event */
    int n_damage;            /* regions kept in damage[] */
    sch_log_damage_t damage[SCH_LOG_DAMAGE_MAX];
} sch_logread_t;

/* 0 on success, -1 if the file cannot be opened or is not a regular file
 * (errno set: EISDIR for a directory, EINVAL for another kind of file). */
int sch_logread_open(sch_logread_t *r, const char *path);

/* The same over len bytes in memory (not copied: they must outlive the
 * reader); for the fuzzers and tests. */
void sch_logread_open_mem(sch_logread_t *r, const uint8_t *buf, size_t len);

/* Next event: 1 (fields above valid until the next call), 0 at the end. */
int sch_logread_next(sch_logread_t *r);

/* Share of the file consumed, 0..1. */
double sch_logread_progress(const sch_logread_t *r);

void sch_logread_close(sch_logread_t *r);

#endif /* SCH_LOGREAD_H */

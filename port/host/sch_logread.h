/*
 * sch_logread.h - reading an LCM log file (the lcm-logger format) without
 * trusting it: events are 28-byte big-endian headers (sync word 0xEDA1DA01,
 * event number, timestamp, channel length, data length), then the channel
 * name and the data. A damaged header (wrong sync word, absurd lengths) is
 * skipped by searching for the next sync word, and counted; a truncated
 * last event ends the log. One buffer is reused for every event.
 */
#ifndef SCH_LOGREAD_H
#define SCH_LOGREAD_H

#include <stdint.h>
#include <stdio.h>

#define SCH_LOG_SYNC 0xEDA1DA01u
#define SCH_LOG_MAX_CHANNEL 255
#define SCH_LOG_MAX_DATA (16 * 1024 * 1024)

typedef struct {
    FILE *f;
    long long size;          /* file size, bytes */
    long long pos;           /* bytes consumed */
    uint8_t *buf;            /* channel NUL data */
    size_t cap;
    /* the current event */
    int64_t eventnum;
    int64_t timestamp;
    const char *channel;     /* NUL-terminated, inside buf */
    const uint8_t *data;
    int32_t datalen;
    /* damage found */
    long long skipped_bytes; /* bytes skipped while resynchronising */
    long resyncs;            /* damaged headers skipped */
    int truncated;           /* the file ended inside an event */
} sch_logread_t;

/* 0 on success, -1 if the file cannot be opened (errno set). */
int sch_logread_open(sch_logread_t *r, const char *path);

/* Next event: 1 (fields above valid until the next call), 0 at the end. */
int sch_logread_next(sch_logread_t *r);

/* Share of the file consumed, 0..1. */
double sch_logread_progress(const sch_logread_t *r);

void sch_logread_close(sch_logread_t *r);

#endif /* SCH_LOGREAD_H */

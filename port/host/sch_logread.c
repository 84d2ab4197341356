/* sch_logread.c - defensive reader of LCM log files (sch_logread.h). */
#include <stdlib.h>
#include <string.h>
#include "sch_logread.h"

#define HEADER_BYTES 28

static uint32_t be32(const uint8_t *p)
{
    return ((uint32_t)p[0] << 24) | ((uint32_t)p[1] << 16) | ((uint32_t)p[2] << 8) | p[3];
}

static int64_t be64(const uint8_t *p)
{
    return (int64_t)(((uint64_t)be32(p) << 32) | be32(p + 4));
}

int sch_logread_open(sch_logread_t *r, const char *path)
{
    memset(r, 0, sizeof *r);
    r->f = fopen(path, "rb");
    if (r->f == NULL) {
        return -1;
    }
    if (fseek(r->f, 0, SEEK_END) == 0) {
        r->size = ftell(r->f);
    }
    rewind(r->f);
    (void)setvbuf(r->f, NULL, _IOFBF, 1 << 16);
    return 0;
}

static int grow(sch_logread_t *r, size_t need)
{
    if (need > r->cap) {
        uint8_t *b = realloc(r->buf, need);
        if (b == NULL) {
            return -1;
        }
        r->buf = b;
        r->cap = need;
    }
    return 0;
}

/* Reads n bytes; 0 on success, -1 at the end of the file. */
static int take(sch_logread_t *r, void *dst, size_t n)
{
    size_t got = fread(dst, 1, n, r->f);
    r->pos += (long long)got;
    return got == n ? 0 : -1;
}

/* The event header at `bad` is damaged: find the next sync word after it
 * and position the file at its start. 0, or -1 if there is none. */
static int resync(sch_logread_t *r, long long bad)
{
    uint32_t w = 0;
    long long p = bad + 1;
    int c, k = 0;
    r->resyncs++;
    if (fseek(r->f, (long)p, SEEK_SET) != 0) {
        return -1;
    }
    while ((c = fgetc(r->f)) != EOF) {
        w = (w << 8) | (uint32_t)c;
        if (++k >= 4 && w == SCH_LOG_SYNC) {
            const long long found = p + k - 4;
            r->skipped_bytes += found - bad;
            r->pos = found;
            return fseek(r->f, (long)found, SEEK_SET) == 0 ? 0 : -1;
        }
    }
    r->skipped_bytes += p + k - bad;
    r->pos = p + k;
    return -1;
}

int sch_logread_next(sch_logread_t *r)
{
    uint8_t h[HEADER_BYTES];
    if (r->f == NULL) {
        return 0;
    }
    for (;;) {
        const long long start = r->pos;
        int32_t clen, dlen;
        int plausible;
        if (take(r, h, HEADER_BYTES) != 0) {
            if (r->pos > start) { /* a last header cut short */
                r->truncated = 1;
                r->skipped_bytes += r->pos - start;
            }
            return 0;
        }
        clen = (int32_t)be32(h + 20);
        dlen = (int32_t)be32(h + 24);
        plausible = be32(h) == SCH_LOG_SYNC && clen > 0 && clen <= SCH_LOG_MAX_CHANNEL &&
                    dlen >= 0 && dlen <= SCH_LOG_MAX_DATA;
        if (plausible && r->size > 0 && (long long)clen + dlen > r->size - r->pos) {
            /* the last event cut short by the end of the file */
            r->truncated = 1;
            r->skipped_bytes += r->size - start;
            r->pos = r->size;
            return 0;
        }
        if (!plausible) {
            if (resync(r, start) != 0) {
                return 0;
            }
            continue;
        }
        if (grow(r, (size_t)clen + 1 + (size_t)dlen + 1) != 0 ||
            take(r, r->buf, (size_t)clen) != 0 ||
            take(r, r->buf + clen + 1, (size_t)dlen) != 0) {
            r->truncated = 1;
            return 0;
        }
        r->buf[clen] = 0;
        r->eventnum = be64(h + 4);
        r->timestamp = be64(h + 12);
        r->channel = (const char *)r->buf;
        r->data = r->buf + clen + 1;
        r->datalen = dlen;
        return 1;
    }
}

double sch_logread_progress(const sch_logread_t *r)
{
    return r->size > 0 ? (double)r->pos / (double)r->size : 1.0;
}

void sch_logread_close(sch_logread_t *r)
{
    if (r->f != NULL) {
        fclose(r->f);
    }
    free(r->buf);
    memset(r, 0, sizeof *r);
}

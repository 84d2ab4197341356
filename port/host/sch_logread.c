/* sch_logread.c - defensive reader of LCM log files (sch_logread.h). */
#include <errno.h>
#include <fcntl.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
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
    struct stat st;
    memset(r, 0, sizeof *r);
    r->fd = open(path, O_RDONLY | O_NONBLOCK); /* a FIFO must not block the open */
    if (r->fd < 0) {
        return -1;
    }
    if (fstat(r->fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        const int e = S_ISDIR(st.st_mode) ? EISDIR : EINVAL;
        close(r->fd);
        r->fd = -1;
        errno = e;
        return -1;
    }
    r->size = (long long)st.st_size;
    if (r->size > 0) {
        void *m = mmap(NULL, (size_t)r->size, PROT_READ, MAP_PRIVATE, r->fd, 0);
        if (m == MAP_FAILED) {
            const int e = errno;
            close(r->fd);
            r->fd = -1;
            errno = e;
            return -1;
        }
        r->map = m;
    }
    return 0;
}

void sch_logread_open_mem(sch_logread_t *r, const uint8_t *buf, size_t len)
{
    memset(r, 0, sizeof *r);
    r->fd = -1;
    r->map = len > 0 ? buf : NULL;
    r->size = (long long)len;
}

static int sync_at(const sch_logread_t *r, long long p)
{
    return p + 4 <= r->size && be32(r->map + p) == SCH_LOG_SYNC;
}

/* Offset of the first sync word after `from`, or the file size. */
static long long next_sync(const sch_logread_t *r, long long from)
{
    long long p = from + 1;
    while (p + 4 <= r->size) {
        const uint8_t *q = memchr(r->map + p, 0xED, (size_t)(r->size - 3 - p));
        if (q == NULL) {
            break;
        }
        p = (long long)(q - r->map);
        if (sync_at(r, p)) {
            return p;
        }
        p++;
    }
    return r->size;
}

static void skipped(sch_logread_t *r, long long from, long long to)
{
    if (to <= from) {
        return;
    }
    r->resyncs++;
    r->skipped_bytes += to - from;
    if (r->n_damage < SCH_LOG_DAMAGE_MAX) {
        r->damage[r->n_damage].offset = from;
        r->damage[r->n_damage].bytes = to - from;
        r->n_damage++;
    }
}

int sch_logread_next(sch_logread_t *r)
{
    while (r->pos < r->size) {
        const long long start = r->pos;
        const uint8_t *h = r->map + start;
        long long end, s;
        int32_t clen, dlen;
        if (r->size - start < HEADER_BYTES) {
            s = next_sync(r, start);
            skipped(r, start, s);
            r->truncated = s >= r->size;
            r->pos = s;
            continue;
        }
        clen = (int32_t)be32(h + 20);
        dlen = (int32_t)be32(h + 24);
        if (be32(h) != SCH_LOG_SYNC || clen <= 0 || clen > SCH_LOG_MAX_CHANNEL || dlen < 0 ||
            dlen > SCH_LOG_MAX_DATA) {
            s = next_sync(r, start);
            skipped(r, start, s);
            r->pos = s;
            continue;
        }
        end = start + HEADER_BYTES + clen + dlen;
        if (end == r->size || (end < r->size && sync_at(r, end))) {
            r->pos = end; /* the usual case: a plausible event, then the next one */
        } else {
            s = next_sync(r, start);
            if (s < end || end > r->size) {
                /* the lengths point past the next header (or the end of the
                 * file): they are wrong, or the event is cut short */
                skipped(r, start, s);
                r->truncated = s >= r->size;
                r->pos = s;
                continue;
            }
            /* the event ends before the next sync word: garbage after it */
            skipped(r, end, s);
            r->pos = s;
        }
        memcpy(r->chan, h + HEADER_BYTES, (size_t)clen);
        r->chan[clen] = 0;
        r->eventnum = be64(h + 4);
        r->timestamp = be64(h + 12);
        r->channel = r->chan;
        r->data = h + HEADER_BYTES + clen;
        r->datalen = dlen;
        return 1;
    }
    return 0;
}

double sch_logread_progress(const sch_logread_t *r)
{
    return r->size > 0 ? (double)r->pos / (double)r->size : 1.0;
}

void sch_logread_close(sch_logread_t *r)
{
    if (r->map != NULL && r->fd >= 0) {
        munmap((void *)r->map, (size_t)r->size);
    }
    if (r->fd >= 0) {
        close(r->fd);
    }
    memset(r, 0, sizeof *r);
    r->fd = -1;
}

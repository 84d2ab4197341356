/*
 * port_posix.c - the POSIX port of sc_port.h (see port_posix.h).
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>
#include "port_posix.h"

/* ---------------------------------------------------------------- time */

int64_t sc_port_time_us(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_MONOTONIC, &ts) != 0) {
        return 0;
    }
    return (int64_t)ts.tv_sec * 1000000 + (int64_t)(ts.tv_nsec / 1000);
}

/* ----------------------------------------------------------------- log */

void sc_port_log(const char *line)
{
    if (line != NULL) {
        fputs(line, stderr);
        fputc('\n', stderr);
    }
}

/* ------------------------------------------------------------- storage */

static int pow2(uint32_t x)
{
    return x != 0u && (x & (x - 1u)) == 0u;
}

static int full_pread(int fd, uint8_t *p, size_t n, off_t off)
{
    while (n > 0) {
        const ssize_t r = pread(fd, p, n, off);
        if (r < 0 && errno == EINTR) {
            continue;
        }
        if (r <= 0) {
            return SC_PORT_E_IO;
        }
        p += r;
        n -= (size_t)r;
        off += r;
    }
    return SC_PORT_OK;
}

static int full_pwrite(int fd, const uint8_t *p, size_t n, off_t off)
{
    while (n > 0) {
        const ssize_t r = pwrite(fd, p, n, off);
        if (r < 0 && errno == EINTR) {
            continue;
        }
        if (r <= 0) {
            return SC_PORT_E_IO;
        }
        p += r;
        n -= (size_t)r;
        off += r;
    }
    return SC_PORT_OK;
}

static int in_range(const sc_posix_storage_t *s, uint32_t addr, uint32_t len)
{
    return s != NULL && s->fd >= 0 && len > 0u && addr < s->geom.size
           && len <= s->geom.size - addr;
}

int sc_posix_storage_open(sc_posix_storage_t *s, const char *path,
                          const sc_port_storage_geom_t *geom, int nor, int sync)
{
    struct stat st;
    uint8_t ff[4096];
    off_t have;
    if (s == NULL || path == NULL || geom == NULL || !pow2(geom->erase_size)
        || !pow2(geom->prog_size) || geom->prog_size > SC_STORE_CHUNK || geom->size == 0u
        || geom->size % geom->erase_size != 0u || geom->erase_size % geom->prog_size != 0u) {
        return SC_PORT_E_RANGE;
    }
    s->fd = open(path, O_RDWR | O_CREAT, 0644);
    if (s->fd < 0) {
        return SC_PORT_E_IO;
    }
    s->geom = *geom;
    s->nor = nor;
    s->sync = sync;
    if (fstat(s->fd, &st) != 0) {
        sc_posix_storage_close(s);
        return SC_PORT_E_IO;
    }
    /* a new device is erased */
    memset(ff, 0xFF, sizeof ff);
    for (have = st.st_size; have < (off_t)geom->size;) {
        const size_t k = (off_t)geom->size - have < (off_t)sizeof ff ? (size_t)((off_t)geom->size - have)
                                                                      : sizeof ff;
        if (full_pwrite(s->fd, ff, k, have) != SC_PORT_OK) {
            sc_posix_storage_close(s);
            return SC_PORT_E_IO;
        }
        have += (off_t)k;
    }
    if (sync && fsync(s->fd) != 0) {
        sc_posix_storage_close(s);
        return SC_PORT_E_IO;
    }
    return SC_PORT_OK;
}

void sc_posix_storage_close(sc_posix_storage_t *s)
{
    if (s != NULL && s->fd >= 0) {
        close(s->fd);
        s->fd = -1;
    }
}

int sc_port_storage_geometry(void *context, sc_port_storage_geom_t *geom)
{
    const sc_posix_storage_t *s = context;
    if (s == NULL || geom == NULL || s->fd < 0) {
        return SC_PORT_E_RANGE;
    }
    *geom = s->geom;
    return SC_PORT_OK;
}

int sc_port_storage_read(void *context, uint32_t addr, void *buf, uint32_t len)
{
    sc_posix_storage_t *s = context;
    if (buf == NULL || !in_range(s, addr, len)) {
        return SC_PORT_E_RANGE;
    }
    return full_pread(s->fd, buf, len, (off_t)addr);
}

int sc_port_storage_prog(void *context, uint32_t addr, const void *buf, uint32_t len)
{
    sc_posix_storage_t *s = context;
    if (buf == NULL || !in_range(s, addr, len) || addr % s->geom.prog_size != 0u
        || len % s->geom.prog_size != 0u) {
        return SC_PORT_E_RANGE;
    }
    if (s->nor) {
        /* NOR flash: programming only clears bits; refuse to program bytes
         * that were not erased (a real part would silently AND them) */
        uint8_t old[256];
        uint32_t off = 0, i;
        const uint8_t *p = buf;
        while (off < len) {
            const uint32_t k = len - off < (uint32_t)sizeof old ? len - off : (uint32_t)sizeof old;
            if (full_pread(s->fd, old, k, (off_t)(addr + off)) != SC_PORT_OK) {
                return SC_PORT_E_IO;
            }
            for (i = 0; i < k; i++) {
                if (old[i] != 0xFFu && (old[i] & p[off + i]) != p[off + i]) {
                    return SC_PORT_E_NOT_ERASED;
                }
            }
            off += k;
        }
    }
    if (full_pwrite(s->fd, buf, len, (off_t)addr) != SC_PORT_OK) {
        return SC_PORT_E_IO;
    }
    if (s->sync && fdatasync(s->fd) != 0) {
        return SC_PORT_E_IO;
    }
    return SC_PORT_OK;
}

int sc_port_storage_erase(void *context, uint32_t addr, uint32_t len)
{
    sc_posix_storage_t *s = context;
    uint8_t ff[4096];
    uint32_t off;
    if (!in_range(s, addr, len) || addr % s->geom.erase_size != 0u
        || len % s->geom.erase_size != 0u) {
        return SC_PORT_E_RANGE;
    }
    memset(ff, 0xFF, sizeof ff);
    for (off = 0; off < len;) {
        const uint32_t k = len - off < (uint32_t)sizeof ff ? len - off : (uint32_t)sizeof ff;
        if (full_pwrite(s->fd, ff, k, (off_t)(addr + off)) != SC_PORT_OK) {
            return SC_PORT_E_IO;
        }
        off += k;
    }
    if (s->sync && fdatasync(s->fd) != 0) {
        return SC_PORT_E_IO;
    }
    return SC_PORT_OK;
}

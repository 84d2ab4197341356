/* sch_text.c - see sch_text.h. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include "sch_text.h"
#include "sc_calib.h"

int sch_text_number(const char *s, double *out)
{
    char *end;
    errno = 0;
    *out = strtod(s, &end);
    return errno == 0 && end != s && *end == 0 ? 0 : -1;
}

int sch_text_real(const char *s, double *out)
{
    return sch_text_number(s, out) == 0 && isfinite(*out) ? 0 : -1;
}

int sch_text_long(const char *s, long lo, long hi, long *out)
{
    char *end;
    errno = 0;
    *out = strtol(s, &end, 10);
    return errno == 0 && end != s && *end == 0 && *out >= lo && *out <= hi ? 0 : -1;
}

int sch_text_grade(const char *s, sc_grade_t *g)
{
    if (strcmp(s, "nav") == 0) {
        *g = SC_GRADE_NAV;
        return 0;
    }
    if (strcmp(s, "mems") == 0) {
        *g = SC_GRADE_MEMS;
        return 0;
    }
    if (strcmp(s, "consumer") == 0) {
        *g = SC_GRADE_CONSUMER;
        return 0;
    }
    return -1;
}

int sch_text_motion(const char *s, int16_t *m)
{
    if (strcmp(s, "table") == 0) {
        *m = SC_MOTION_TABLE;
        return 0;
    }
    if (strcmp(s, "hand") == 0) {
        *m = SC_MOTION_HAND;
        return 0;
    }
    return -1;
}

const char *sch_text_motion_name(int m)
{
    return m == SC_MOTION_HAND ? "hand" : "table";
}

const char *sch_text_grade_name(sc_grade_t g)
{
    return g == SC_GRADE_MEMS ? "mems" : g == SC_GRADE_CONSUMER ? "consumer" : "nav";
}

int sch_text_words(char *s, char **w, int max)
{
    int k = 0;
    char *hash = strchr(s, '#');
    if (hash != NULL) {
        *hash = 0;
    }
    for (;;) {
        while (*s != 0 && isspace((unsigned char)*s)) {
            s++;
        }
        if (*s == 0) {
            return k;
        }
        if (k == max) {
            return max + 1;
        }
        w[k++] = s;
        while (*s != 0 && !isspace((unsigned char)*s)) {
            s++;
        }
        if (*s != 0) {
            *s++ = 0;
        }
    }
}

FILE *sch_text_open_regular(const char *path)
{
    struct stat st;
    FILE *f;
    int e;
    const int fd = open(path, O_RDONLY | O_NONBLOCK);
    if (fd < 0) {
        return NULL;
    }
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        e = S_ISDIR(st.st_mode) ? EISDIR : EINVAL;
        close(fd);
        errno = e;
        return NULL;
    }
    if (fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) & ~O_NONBLOCK) != 0 ||
        (f = fdopen(fd, "r")) == NULL) {
        e = errno;
        close(fd);
        errno = e;
        return NULL;
    }
    return f;
}

static const char *open_why(int e)
{
    return e == EISDIR ? "a directory, not a regular file"
           : e == EINVAL ? "not a regular file (a device, pipe or socket)"
                         : strerror(e);
}

char *sch_text_slurp(const char *path, size_t max_bytes, char *err, size_t n)
{
    FILE *f = sch_text_open_regular(path);
    char *buf = NULL;
    size_t len = 0, cap = 0;
    if (f == NULL) {
        snprintf(err, n, "%s: cannot open: %s", path, open_why(errno));
        return NULL;
    }
    for (;;) {
        if (len == cap) {
            char *t;
            if (cap > max_bytes) {
                snprintf(err, n, "%s: larger than %zu bytes", path, max_bytes);
                break;
            }
            cap = cap == 0 ? 65536 : 2 * cap;
            t = realloc(buf, cap + 1);
            if (t == NULL) {
                snprintf(err, n, "%s: out of memory", path);
                break;
            }
            buf = t;
        }
        len += fread(buf + len, 1, cap - len, f);
        if (ferror(f)) {
            snprintf(err, n, "%s: read error: %s", path, strerror(errno));
            break;
        }
        if (feof(f)) {
            const char *z = memchr(buf, 0, len);
            if (z != NULL) {
                const char *p;
                int line = 1;
                for (p = buf; p < z; p++) {
                    line += *p == '\n';
                }
                snprintf(err, n, "%s:%d: a NUL byte: not a text file", path, line);
                break;
            }
            buf[len] = 0;
            fclose(f);
            return buf;
        }
    }
    free(buf);
    fclose(f);
    return NULL;
}

int sch_utf8_char(const unsigned char *s, size_t n)
{
    const unsigned c = s[0];
    unsigned lo = 0x80, hi = 0xBF;
    int len, i;
    if (n == 0) {
        return 0;
    }
    if (c < 0x80) {
        return 1;
    }
    if (c >= 0xC2 && c <= 0xDF) {
        len = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
        len = 3;
        lo = c == 0xE0 ? 0xA0 : 0x80; /* no overlong form */
        hi = c == 0xED ? 0x9F : 0xBF; /* no surrogate */
    } else if (c >= 0xF0 && c <= 0xF4) {
        len = 4;
        lo = c == 0xF0 ? 0x90 : 0x80;
        hi = c == 0xF4 ? 0x8F : 0xBF; /* at most U+10FFFF */
    } else {
        return 0;
    }
    if ((size_t)len > n || s[1] < lo || s[1] > hi) {
        return 0;
    }
    for (i = 2; i < len; i++) {
        if (s[i] < 0x80 || s[i] > 0xBF) {
            return 0;
        }
    }
    return len;
}

int sch_utf8_copy(char *dst, size_t cap, const char *src)
{
    static const char repl[] = "\xEF\xBF\xBD";
    const unsigned char *s = (const unsigned char *)src;
    size_t n = strlen(src), i = 0, o = 0;
    int bad = 0;
    while (i < n) {
        int len = sch_utf8_char(s + i, n - i);
        const char *from = (const char *)s + i;
        size_t take = (size_t)len;
        if (len == 0 || s[i] < 0x20 || s[i] == 0x7F) {
            from = repl;
            take = 3;
            len = 1;
            bad++;
        }
        if (o + take > cap - 1) {
            bad++;
            break;
        }
        memcpy(dst + o, from, take);
        o += take;
        i += (size_t)len;
    }
    dst[o] = 0;
    return bad;
}

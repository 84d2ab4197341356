/* sch_text.c - see sch_text.h. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "sch_text.h"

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
    return -1;
}

const char *sch_text_grade_name(sc_grade_t g)
{
    return g == SC_GRADE_MEMS ? "mems" : "nav";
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

char *sch_text_slurp(const char *path, size_t max_bytes, char *err, size_t n)
{
    FILE *f = fopen(path, "rb");
    char *buf = NULL;
    size_t len = 0, cap = 0;
    if (f == NULL) {
        snprintf(err, n, "%s: cannot open: %s", path, strerror(errno));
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
            if (memchr(buf, 0, len) != NULL) {
                snprintf(err, n, "%s: a NUL byte: not a text file", path);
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

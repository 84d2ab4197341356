/* ht_strict_json.c - strict RFC 8259 + RFC 3629 validator (ht_strict_json.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "ht_strict_json.h"

#define MAX_DEPTH 256
#define MAX_KEYS 4096

typedef struct {
    const unsigned char *s;
    size_t n, i;
    int depth;
    char *err;
    size_t en;
    int failed;
} sj_t;

static int fail(sj_t *j, const char *why)
{
    if (!j->failed) {
        snprintf(j->err, j->en, "byte %zu: %s", j->i, why);
        j->failed = 1;
    }
    return -1;
}

static void ws(sj_t *j)
{
    while (j->i < j->n && (j->s[j->i] == ' ' || j->s[j->i] == '\t' || j->s[j->i] == '\n' ||
                           j->s[j->i] == '\r')) {
        j->i++;
    }
}

/* One UTF-8 character at j->i (>= 0x80 first byte); advances. */
static int utf8(sj_t *j)
{
    const unsigned char *p = j->s + j->i;
    const size_t left = j->n - j->i;
    const unsigned c = p[0];
    unsigned lo = 0x80, hi = 0xBF;
    size_t len, k;
    if (c >= 0xC2 && c <= 0xDF) {
        len = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
        len = 3;
        lo = c == 0xE0 ? 0xA0 : 0x80;
        hi = c == 0xED ? 0x9F : 0xBF;
    } else if (c >= 0xF0 && c <= 0xF4) {
        len = 4;
        lo = c == 0xF0 ? 0x90 : 0x80;
        hi = c == 0xF4 ? 0x8F : 0xBF;
    } else {
        return fail(j, "invalid UTF-8 lead byte");
    }
    if (len > left || p[1] < lo || p[1] > hi) {
        return fail(j, "invalid UTF-8 sequence");
    }
    for (k = 2; k < len; k++) {
        if (p[k] < 0x80 || p[k] > 0xBF) {
            return fail(j, "invalid UTF-8 continuation byte");
        }
    }
    j->i += len;
    return 0;
}

static int hex4(sj_t *j, unsigned *v)
{
    int k;
    *v = 0;
    if (j->n - j->i < 4) {
        return fail(j, "short \\u escape");
    }
    for (k = 0; k < 4; k++) {
        const unsigned char c = j->s[j->i++];
        *v <<= 4;
        if (c >= '0' && c <= '9') {
            *v |= c - '0';
        } else if (c >= 'a' && c <= 'f') {
            *v |= c - 'a' + 10;
        } else if (c >= 'A' && c <= 'F') {
            *v |= c - 'A' + 10;
        } else {
            return fail(j, "bad hex digit in \\u escape");
        }
    }
    return 0;
}

/* A string at j->i (the opening quote); its bytes from..to in *a, *b. */
static int string(sj_t *j, size_t *a, size_t *b)
{
    j->i++;
    *a = j->i;
    while (j->i < j->n) {
        const unsigned char c = j->s[j->i];
        if (c == '"') {
            *b = j->i;
            j->i++;
            return 0;
        }
        if (c < 0x20) {
            return fail(j, "raw control character in a string");
        }
        if (c == '\\') {
            unsigned v, w;
            j->i++;
            if (j->i >= j->n) {
                break;
            }
            switch (j->s[j->i++]) {
            case '"': case '\\': case '/': case 'b': case 'f': case 'n': case 'r': case 't':
                break;
            case 'u':
                if (hex4(j, &v) != 0) {
                    return -1;
                }
                if (v >= 0xDC00 && v <= 0xDFFF) {
                    return fail(j, "lone low surrogate escape");
                }
                if (v >= 0xD800 && v <= 0xDBFF) {
                    if (j->n - j->i < 6 || j->s[j->i] != '\\' || j->s[j->i + 1] != 'u') {
                        return fail(j, "high surrogate escape without its low half");
                    }
                    j->i += 2;
                    if (hex4(j, &w) != 0) {
                        return -1;
                    }
                    if (w < 0xDC00 || w > 0xDFFF) {
                        return fail(j, "high surrogate escape without its low half");
                    }
                }
                break;
            default:
                return fail(j, "unknown escape");
            }
        } else if (c >= 0x80) {
            if (utf8(j) != 0) {
                return -1;
            }
        } else {
            j->i++;
        }
    }
    return fail(j, "unterminated string");
}

static int digits(sj_t *j)
{
    const size_t from = j->i;
    while (j->i < j->n && j->s[j->i] >= '0' && j->s[j->i] <= '9') {
        j->i++;
    }
    return j->i > from ? 0 : fail(j, "digit expected");
}

static int number(sj_t *j)
{
    if (j->s[j->i] == '-') {
        j->i++;
    }
    if (j->i < j->n && j->s[j->i] == '0') {
        j->i++;
        if (j->i < j->n && j->s[j->i] >= '0' && j->s[j->i] <= '9') {
            return fail(j, "leading zero");
        }
    } else if (digits(j) != 0) {
        return -1;
    }
    if (j->i < j->n && j->s[j->i] == '.') {
        j->i++;
        if (digits(j) != 0) {
            return -1;
        }
    }
    if (j->i < j->n && (j->s[j->i] == 'e' || j->s[j->i] == 'E')) {
        j->i++;
        if (j->i < j->n && (j->s[j->i] == '+' || j->s[j->i] == '-')) {
            j->i++;
        }
        if (digits(j) != 0) {
            return -1;
        }
    }
    return 0;
}

static int literal(sj_t *j, const char *w)
{
    const size_t len = strlen(w);
    if (j->n - j->i < len || memcmp(j->s + j->i, w, len) != 0) {
        return fail(j, "unexpected character");
    }
    j->i += len;
    return 0;
}

static int value(sj_t *j);

static int object(sj_t *j)
{
    size_t (*keys)[2] = NULL;
    int nk = 0, rc = -1;
    j->i++;
    ws(j);
    if (j->i < j->n && j->s[j->i] == '}') {
        j->i++;
        return 0;
    }
    keys = malloc(sizeof *keys * MAX_KEYS);
    if (keys == NULL) {
        return fail(j, "out of memory");
    }
    for (;;) {
        size_t a, b;
        int k;
        ws(j);
        if (j->i >= j->n || j->s[j->i] != '"') {
            fail(j, "object key expected");
            break;
        }
        if (string(j, &a, &b) != 0) {
            break;
        }
        for (k = 0; k < nk; k++) {
            if (keys[k][1] - keys[k][0] == b - a && memcmp(j->s + keys[k][0], j->s + a, b - a) == 0) {
                break;
            }
        }
        if (k < nk) {
            fail(j, "duplicate key");
            break;
        }
        if (nk < MAX_KEYS) {
            keys[nk][0] = a;
            keys[nk][1] = b;
            nk++;
        }
        ws(j);
        if (j->i >= j->n || j->s[j->i] != ':') {
            fail(j, "':' expected");
            break;
        }
        j->i++;
        if (value(j) != 0) {
            break;
        }
        ws(j);
        if (j->i < j->n && j->s[j->i] == ',') {
            j->i++;
            continue;
        }
        if (j->i < j->n && j->s[j->i] == '}') {
            j->i++;
            rc = 0;
        } else {
            fail(j, "',' or '}' expected");
        }
        break;
    }
    free(keys);
    return rc;
}

static int array(sj_t *j)
{
    j->i++;
    ws(j);
    if (j->i < j->n && j->s[j->i] == ']') {
        j->i++;
        return 0;
    }
    for (;;) {
        if (value(j) != 0) {
            return -1;
        }
        ws(j);
        if (j->i < j->n && j->s[j->i] == ',') {
            j->i++;
            continue;
        }
        if (j->i < j->n && j->s[j->i] == ']') {
            j->i++;
            return 0;
        }
        return fail(j, "',' or ']' expected");
    }
}

static int value(sj_t *j)
{
    int rc;
    size_t a, b;
    ws(j);
    if (j->i >= j->n) {
        return fail(j, "value expected");
    }
    if (++j->depth > MAX_DEPTH) {
        return fail(j, "nested too deeply");
    }
    switch (j->s[j->i]) {
    case '{':
        rc = object(j);
        break;
    case '[':
        rc = array(j);
        break;
    case '"':
        rc = string(j, &a, &b);
        break;
    case 't':
        rc = literal(j, "true");
        break;
    case 'f':
        rc = literal(j, "false");
        break;
    case 'n':
        rc = literal(j, "null");
        break;
    default:
        rc = (j->s[j->i] == '-' || (j->s[j->i] >= '0' && j->s[j->i] <= '9'))
                 ? number(j)
                 : fail(j, "unexpected character");
    }
    j->depth--;
    return rc;
}

int ht_json_strict(const char *s, size_t len, char *err, size_t n)
{
    sj_t j;
    memset(&j, 0, sizeof j);
    j.s = (const unsigned char *)s;
    j.n = len;
    j.err = err;
    j.en = n;
    if (len >= 3 && memcmp(s, "\xEF\xBB\xBF", 3) == 0) {
        return fail(&j, "byte order mark");
    }
    if (value(&j) != 0) {
        return -1;
    }
    ws(&j);
    return j.i == j.n ? 0 : fail(&j, "content after the value");
}

int ht_json_strict_file(const char *path, char *err, size_t n)
{
    FILE *f = fopen(path, "rb");
    char *buf;
    long len;
    int rc;
    if (f == NULL || fseek(f, 0, SEEK_END) != 0 || (len = ftell(f)) < 0 ||
        fseek(f, 0, SEEK_SET) != 0) {
        snprintf(err, n, "%s: cannot read", path);
        if (f != NULL) {
            fclose(f);
        }
        return -1;
    }
    buf = malloc((size_t)len + 1);
    if (buf == NULL || fread(buf, 1, (size_t)len, f) != (size_t)len) {
        snprintf(err, n, "%s: cannot read", path);
        free(buf);
        fclose(f);
        return -1;
    }
    fclose(f);
    rc = ht_json_strict(buf, (size_t)len, err, n);
    free(buf);
    return rc;
}

int ht_utf8_valid(const char *s, size_t n)
{
    sj_t j;
    char err[8];
    memset(&j, 0, sizeof j);
    j.s = (const unsigned char *)s;
    j.n = n;
    j.err = err;
    j.en = sizeof err;
    while (j.i < j.n) {
        if (j.s[j.i] < 0x80) {
            j.i++;
        } else if (utf8(&j) != 0) {
            return 0;
        }
    }
    return 1;
}

/* gen_json.c - a strict recursive-descent JSON reader (gen_json.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "gen_json.h"

#define GJ_MAX_DEPTH 64

typedef struct {
    const char *p;
    int line;
    int depth;
    char *err;
    size_t n;
} cur_t;

static int value(cur_t *c, gj_t *out);
static void release(gj_t *v);

static int fail(cur_t *c, const char *what)
{
    if (c->err[0] == 0) {
        snprintf(c->err, c->n, "line %d: %s", c->line, what);
    }
    return -1;
}

static void ws(cur_t *c)
{
    while (*c->p == ' ' || *c->p == '\n' || *c->p == '\t' || *c->p == '\r') {
        if (*c->p == '\n') {
            c->line++;
        }
        c->p++;
    }
}

typedef struct {
    char *s;
    size_t len, cap;
} buf_t;

static int put(buf_t *b, char ch)
{
    if (b->len + 2 > b->cap) {
        const size_t cap = b->cap < 16 ? 16 : 2 * b->cap;
        char *t = realloc(b->s, cap);
        if (t == NULL) {
            return -1;
        }
        b->s = t;
        b->cap = cap;
    }
    b->s[b->len++] = ch;
    b->s[b->len] = 0;
    return 0;
}

static int hex4(const char *p, unsigned *out)
{
    unsigned v = 0;
    int i;
    for (i = 0; i < 4; i++) {
        const char h = p[i];
        v <<= 4;
        if (h >= '0' && h <= '9') {
            v |= (unsigned)(h - '0');
        } else if (h >= 'a' && h <= 'f') {
            v |= (unsigned)(h - 'a' + 10);
        } else if (h >= 'A' && h <= 'F') {
            v |= (unsigned)(h - 'A' + 10);
        } else {
            return -1;
        }
    }
    *out = v;
    return 0;
}

/* A code point as UTF-8. */
static int put_utf8(buf_t *b, unsigned cp)
{
    if (cp < 0x80u) {
        return put(b, (char)cp);
    }
    if (cp < 0x800u) {
        return put(b, (char)(0xC0u | (cp >> 6))) || put(b, (char)(0x80u | (cp & 0x3Fu)));
    }
    if (cp < 0x10000u) {
        return put(b, (char)(0xE0u | (cp >> 12))) || put(b, (char)(0x80u | ((cp >> 6) & 0x3Fu))) ||
               put(b, (char)(0x80u | (cp & 0x3Fu)));
    }
    return put(b, (char)(0xF0u | (cp >> 18))) || put(b, (char)(0x80u | ((cp >> 12) & 0x3Fu))) ||
           put(b, (char)(0x80u | ((cp >> 6) & 0x3Fu))) || put(b, (char)(0x80u | (cp & 0x3Fu)));
}

static int escape(cur_t *c, buf_t *b)
{
    const char e = *c->p++;
    unsigned cp, lo;
    switch (e) {
    case '"': return put(b, '"');
    case '\\': return put(b, '\\');
    case '/': return put(b, '/');
    case 'b': return put(b, '\b');
    case 'f': return put(b, '\f');
    case 'n': return put(b, '\n');
    case 'r': return put(b, '\r');
    case 't': return put(b, '\t');
    case 'u':
        if (hex4(c->p, &cp) != 0) {
            return fail(c, "bad \\u escape");
        }
        c->p += 4;
        if (cp >= 0xD800u && cp < 0xDC00u) { /* a surrogate pair */
            if (c->p[0] != '\\' || c->p[1] != 'u' || hex4(c->p + 2, &lo) != 0 ||
                lo < 0xDC00u || lo >= 0xE000u) {
                return fail(c, "unpaired UTF-16 surrogate in a \\u escape");
            }
            c->p += 6;
            cp = 0x10000u + ((cp - 0xD800u) << 10) + (lo - 0xDC00u);
        } else if (cp >= 0xDC00u && cp < 0xE000u) {
            return fail(c, "unpaired UTF-16 surrogate in a \\u escape");
        }
        if (cp == 0) {
            return fail(c, "\\u0000 in a string");
        }
        return put_utf8(b, cp);
    default:
        return fail(c, "bad escape in a string");
    }
}

static int string(cur_t *c, char **out)
{
    buf_t b = {NULL, 0, 0};
    if (*c->p != '"') {
        return fail(c, "expected a string");
    }
    c->p++;
    if (put(&b, 0) != 0) { /* an empty string is "" */
        return fail(c, "out of memory");
    }
    b.len = 0;
    while (*c->p != '"') {
        const unsigned char ch = (unsigned char)*c->p;
        int rc;
        if (ch == 0) {
            free(b.s);
            return fail(c, "unterminated string");
        }
        if (ch < 0x20u) {
            free(b.s);
            return fail(c, "control character in a string");
        }
        c->p++;
        rc = ch == '\\' ? escape(c, &b) : put(&b, (char)ch);
        if (rc != 0) {
            free(b.s);
            return fail(c, "out of memory");
        }
    }
    c->p++;
    *out = b.s;
    return 0;
}

static int push(cur_t *c, gj_t *v, int *cap, char *key, const gj_t *item)
{
    if (v->n == *cap) {
        const int nc = *cap < 8 ? 8 : 2 * *cap;
        gj_t *items = realloc(v->items, (size_t)nc * sizeof *items);
        if (items == NULL) {
            return fail(c, "out of memory");
        }
        v->items = items;
        if (v->type == GJ_OBJ) {
            char **keys = realloc(v->keys, (size_t)nc * sizeof *keys);
            if (keys == NULL) {
                return fail(c, "out of memory");
            }
            v->keys = keys;
        }
        *cap = nc;
    }
    if (v->type == GJ_OBJ) {
        v->keys[v->n] = key;
    }
    v->items[v->n++] = *item;
    return 0;
}

static int container(cur_t *c, gj_t *out, int obj)
{
    const char close = obj ? '}' : ']';
    int cap = 0;
    out->type = obj ? GJ_OBJ : GJ_ARR;
    c->p++;
    ws(c);
    if (*c->p == close) {
        c->p++;
        return 0;
    }
    for (;;) {
        char *key = NULL;
        gj_t item;
        ws(c);
        if (obj) {
            if (string(c, &key) != 0) {
                return -1;
            }
            ws(c);
            if (*c->p != ':') {
                free(key);
                return fail(c, "expected ':' after a key");
            }
            c->p++;
        }
        if (value(c, &item) != 0) {
            release(&item);
            free(key);
            return -1;
        }
        if (push(c, out, &cap, key, &item) != 0) {
            release(&item);
            free(key);
            return -1;
        }
        ws(c);
        if (*c->p == ',') {
            c->p++;
            continue;
        }
        if (*c->p != close) {
            return fail(c, obj ? "expected ',' or '}'" : "expected ',' or ']'");
        }
        c->p++;
        return 0;
    }
}

static int digits(const char **p)
{
    const char *s = *p;
    while (**p >= '0' && **p <= '9') {
        (*p)++;
    }
    return *p > s;
}

/* JSON's number grammar (no NaN, infinities, hex, leading '+' or zeros). */
static int number(cur_t *c, gj_t *out)
{
    const char *p = c->p;
    char tmp[64];
    if (*p == '-') {
        p++;
    }
    if (*p == '0') {
        p++;
    } else if (!digits(&p)) {
        return fail(c, "expected a value");
    }
    if (*p == '.') {
        p++;
        if (!digits(&p)) {
            return fail(c, "bad number");
        }
    }
    if (*p == 'e' || *p == 'E') {
        p++;
        if (*p == '+' || *p == '-') {
            p++;
        }
        if (!digits(&p)) {
            return fail(c, "bad number");
        }
    }
    if ((size_t)(p - c->p) >= sizeof tmp) {
        return fail(c, "number too long");
    }
    memcpy(tmp, c->p, (size_t)(p - c->p));
    tmp[p - c->p] = 0;
    out->type = GJ_NUM;
    out->num = strtod(tmp, NULL); /* overflow gives +-HUGE_VAL: checked by the user */
    c->p = p;
    return 0;
}

static int value(cur_t *c, gj_t *out)
{
    int rc;
    memset(out, 0, sizeof *out);
    ws(c);
    out->line = c->line;
    if (++c->depth > GJ_MAX_DEPTH) {
        return fail(c, "nested too deeply");
    }
    switch (*c->p) {
    case '{':
    case '[':
        rc = container(c, out, *c->p == '{');
        break;
    case '"':
        out->type = GJ_STR;
        rc = string(c, &out->str);
        break;
    case 't':
    case 'f':
    case 'n': {
        const char *w = *c->p == 't' ? "true" : (*c->p == 'f' ? "false" : "null");
        if (strncmp(c->p, w, strlen(w)) != 0) {
            return fail(c, "expected a value");
        }
        out->type = *c->p == 'n' ? GJ_NULL : GJ_BOOL;
        out->num = *c->p == 't';
        c->p += strlen(w);
        rc = 0;
        break;
    }
    default:
        rc = number(c, out);
        break;
    }
    c->depth--;
    return rc;
}

static void release(gj_t *v)
{
    int i;
    for (i = 0; i < v->n; i++) {
        release(&v->items[i]);
        if (v->keys != NULL) {
            free(v->keys[i]);
        }
    }
    free(v->items);
    free(v->keys);
    free(v->str);
}

gj_t *gj_parse(const char *text, char *err, size_t n)
{
    cur_t c;
    gj_t *v = calloc(1, sizeof *v);
    c.p = text;
    c.line = 1;
    c.depth = 0;
    c.err = err;
    c.n = n;
    err[0] = 0;
    if (v == NULL) {
        snprintf(err, n, "out of memory");
        return NULL;
    }
    if (value(&c, v) != 0) {
        gj_free(v);
        return NULL;
    }
    ws(&c);
    if (*c.p != 0) {
        fail(&c, "text after the document");
        gj_free(v);
        return NULL;
    }
    return v;
}

void gj_free(gj_t *v)
{
    if (v != NULL) {
        release(v);
        free(v);
    }
}

const gj_t *gj_get(const gj_t *v, const char *key)
{
    int i;
    if (v == NULL || v->type != GJ_OBJ) {
        return NULL;
    }
    for (i = 0; i < v->n; i++) {
        if (strcmp(v->keys[i], key) == 0) {
            return &v->items[i];
        }
    }
    return NULL;
}

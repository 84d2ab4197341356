/* ht_json.c - a small recursive-descent JSON reader (ht_json.h). */
#include <stdlib.h>
#include <string.h>
#include "ht_json.h"

typedef struct {
    const char *p;
    int depth;
} cur_t;

static int value(cur_t *c, hj_t *out);
static void release(hj_t *v);

static void ws(cur_t *c)
{
    while (*c->p == ' ' || *c->p == '\n' || *c->p == '\t' || *c->p == '\r') {
        c->p++;
    }
}

static int string(cur_t *c, char **out)
{
    size_t cap = 16, n = 0;
    char *s;
    if (*c->p != '"') {
        return -1;
    }
    c->p++;
    s = malloc(cap);
    while (s != NULL && *c->p != '"') {
        char ch = *c->p++;
        if (ch == 0) {
            free(s);
            return -1;
        }
        if (ch == '\\') {
            ch = *c->p++;
            if (ch == 'u') { /* host_sim only escapes control characters */
                char hex[5] = {0};
                if (strlen(c->p) < 4) {
                    free(s);
                    return -1;
                }
                memcpy(hex, c->p, 4);
                c->p += 4;
                ch = (char)strtol(hex, NULL, 16);
            } else if (ch == 'n') {
                ch = '\n';
            } else if (ch == 't') {
                ch = '\t';
            } else if (ch == 0) {
                free(s);
                return -1;
            }
        }
        if (n + 2 > cap) {
            char *t = realloc(s, cap *= 2);
            if (t == NULL) {
                free(s);
                return -1;
            }
            s = t;
        }
        s[n++] = ch;
    }
    if (s == NULL) {
        return -1;
    }
    s[n] = 0;
    c->p++;
    *out = s;
    return 0;
}

static int push(hj_t *v, char *key, const hj_t *item)
{
    hj_t *items = realloc(v->items, (size_t)(v->n + 1) * sizeof *items);
    if (items == NULL) {
        return -1;
    }
    v->items = items;
    if (v->type == HJ_OBJ) {
        char **keys = realloc(v->keys, (size_t)(v->n + 1) * sizeof *keys);
        if (keys == NULL) {
            return -1;
        }
        v->keys = keys;
        v->keys[v->n] = key;
    }
    v->items[v->n++] = *item;
    return 0;
}

static int container(cur_t *c, hj_t *out, int obj)
{
    const char close = obj ? '}' : ']';
    out->type = obj ? HJ_OBJ : HJ_ARR;
    c->p++;
    ws(c);
    if (*c->p == close) {
        c->p++;
        return 0;
    }
    for (;;) {
        char *key = NULL;
        hj_t item;
        ws(c);
        if (obj) {
            if (string(c, &key) != 0) {
                return -1;
            }
            ws(c);
            if (*c->p++ != ':') {
                free(key);
                return -1;
            }
        }
        if (value(c, &item) != 0 || push(out, key, &item) != 0) {
            release(&item);
            free(key);
            return -1;
        }
        ws(c);
        if (*c->p == ',') {
            c->p++;
            continue;
        }
        if (*c->p++ != close) {
            return -1;
        }
        return 0;
    }
}

static int value(cur_t *c, hj_t *out)
{
    memset(out, 0, sizeof *out);
    ws(c);
    if (++c->depth > 64) {
        return -1;
    }
    switch (*c->p) {
    case '{':
    case '[': {
        const int rc = container(c, out, *c->p == '{');
        c->depth--;
        return rc;
    }
    case '"':
        out->type = HJ_STR;
        c->depth--;
        return string(c, &out->str);
    case 't':
    case 'f':
    case 'n': {
        const char *w = *c->p == 't' ? "true" : (*c->p == 'f' ? "false" : "null");
        if (strncmp(c->p, w, strlen(w)) != 0) {
            return -1;
        }
        out->type = *c->p == 'n' ? HJ_NULL : HJ_BOOL;
        out->num = *c->p == 't';
        c->p += strlen(w);
        c->depth--;
        return 0;
    }
    default: {
        char *end;
        out->type = HJ_NUM;
        out->num = strtod(c->p, &end);
        if (end == c->p) {
            return -1;
        }
        c->p = end;
        c->depth--;
        return 0;
    }
    }
}

static void release(hj_t *v)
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

hj_t *hj_parse(const char *text)
{
    cur_t c;
    hj_t *v = calloc(1, sizeof *v);
    c.p = text;
    c.depth = 0;
    if (v == NULL) {
        return NULL;
    }
    if (value(&c, v) != 0) {
        release(v);
        free(v);
        return NULL;
    }
    ws(&c);
    if (*c.p != 0) {
        hj_free(v);
        return NULL;
    }
    return v;
}

void hj_free(hj_t *v)
{
    if (v != NULL) {
        release(v);
        free(v);
    }
}

const hj_t *hj_get(const hj_t *v, const char *key)
{
    int i;
    if (v == NULL || v->type != HJ_OBJ) {
        return NULL;
    }
    for (i = 0; i < v->n; i++) {
        if (strcmp(v->keys[i], key) == 0) {
            return &v->items[i];
        }
    }
    return NULL;
}

const hj_t *hj_at(const hj_t *v, int i)
{
    return v != NULL && (v->type == HJ_ARR || v->type == HJ_OBJ) && i >= 0 && i < v->n
               ? &v->items[i]
               : NULL;
}

double hj_num(const hj_t *v, const char *key, double dflt)
{
    const hj_t *m = hj_get(v, key);
    return m != NULL && m->type == HJ_NUM ? m->num : dflt;
}

const char *hj_str(const hj_t *v, const char *key)
{
    const hj_t *m = hj_get(v, key);
    return m != NULL && m->type == HJ_STR ? m->str : NULL;
}

/*
 * gen_json.h - a small, strict JSON reader for the generator's --truth
 * files (host_sim's --out result): the whole document as a tree, every
 * value with the line it starts on, so that errors can name it.
 */
#ifndef GEN_JSON_H
#define GEN_JSON_H

#include <stddef.h>

typedef enum { GJ_NULL, GJ_BOOL, GJ_NUM, GJ_STR, GJ_ARR, GJ_OBJ } gj_type_t;

typedef struct gj {
    gj_type_t type;
    int line;             /* 1-based line of the value's first character */
    double num;           /* GJ_NUM; GJ_BOOL: 0 or 1 */
    char *str;            /* GJ_STR (NUL-terminated, escapes decoded) */
    int n;                /* GJ_ARR, GJ_OBJ: number of members */
    struct gj *items;     /* GJ_ARR, GJ_OBJ */
    char **keys;          /* GJ_OBJ */
} gj_t;

/* Parses text (RFC 8259; nesting at most 64 deep). The tree, or NULL with
 * "line L: reason" in err. Free with gj_free. */
gj_t *gj_parse(const char *text, char *err, size_t n);
void gj_free(gj_t *v);

/* Member of an object (NULL if absent or v is not an object). */
const gj_t *gj_get(const gj_t *v, const char *key);

#endif /* GEN_JSON_H */

/* ht_json.c - the host tests' JSON accessors (ht_json.h). */
#include <stdio.h>
#include "ht_json.h"

hj_t *hj_parse(const char *text)
{
    char err[160];
    hj_t *v = gj_parse(text, err, sizeof err);
    if (v == NULL) {
        fprintf(stderr, "hj_parse: %s\n", err);
    }
    return v;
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

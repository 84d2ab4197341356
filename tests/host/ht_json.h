/*
 * ht_json.h - JSON for the host tests (host_sim's --out files): the
 * generator's strict reader (tools/generator/gen_json.h) under the names
 * the tests use, plus a few accessors.
 */
#ifndef HT_JSON_H
#define HT_JSON_H

#include "gen_json.h"

typedef gj_t hj_t;
#define HJ_NULL GJ_NULL
#define HJ_BOOL GJ_BOOL
#define HJ_NUM GJ_NUM
#define HJ_STR GJ_STR
#define HJ_ARR GJ_ARR
#define HJ_OBJ GJ_OBJ

/* The document, or NULL if it is not valid JSON. Free with hj_free. */
hj_t *hj_parse(const char *text);
#define hj_free gj_free
/* Member of an object (NULL if absent or v is not an object). */
#define hj_get gj_get
/* Item i of an array (NULL if out of range). */
const hj_t *hj_at(const hj_t *v, int i);
/* Number member, or dflt if absent or not a number. */
double hj_num(const hj_t *v, const char *key, double dflt);
/* String member, or NULL. */
const char *hj_str(const hj_t *v, const char *key);

#endif /* HT_JSON_H */

/*
 * ht_json.h - a small JSON reader for the host tests (host_sim's --out
 * files): parses a whole document into a tree.
 */
#ifndef HT_JSON_H
#define HT_JSON_H

typedef enum { HJ_NULL, HJ_BOOL, HJ_NUM, HJ_STR, HJ_ARR, HJ_OBJ } hj_type_t;

typedef struct hj {
    hj_type_t type;
    double num;          /* HJ_NUM, HJ_BOOL (0/1) */
    char *str;           /* HJ_STR */
    int n;               /* HJ_ARR, HJ_OBJ: number of items */
    struct hj *items;    /* HJ_ARR, HJ_OBJ */
    char **keys;         /* HJ_OBJ */
} hj_t;

/* The document, or NULL if it is not valid JSON. Free with hj_free. */
hj_t *hj_parse(const char *text);
void hj_free(hj_t *v);

/* Member of an object (NULL if absent or v is not an object). */
const hj_t *hj_get(const hj_t *v, const char *key);
/* Item i of an array (NULL if out of range). */
const hj_t *hj_at(const hj_t *v, int i);
/* Number member, or dflt if absent or not a number. */
double hj_num(const hj_t *v, const char *key, double dflt);
/* String member, or NULL. */
const char *hj_str(const hj_t *v, const char *key);

#endif /* HT_JSON_H */

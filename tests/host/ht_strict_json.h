/*
 * ht_strict_json.h - a strict RFC 8259 validator for the JSON files the
 * tools write: exactly one value, the grammar's numbers only (no NaN, no
 * leading zeros or '+'), strings with the defined escapes only, \u
 * escapes forming whole surrogate pairs, no raw control characters, and
 * every byte well-formed UTF-8 (RFC 3629: no overlong forms, surrogates or
 * code points above U+10FFFF); duplicate keys in an object are refused
 * too. Independent of the tools' own code (it shares nothing with them).
 */
#ifndef HT_STRICT_JSON_H
#define HT_STRICT_JSON_H

#include <stddef.h>

/* 0 if the len bytes at s are one valid JSON text; -1 otherwise, with
 * the byte offset and the reason in err. */
int ht_json_strict(const char *s, size_t len, char *err, size_t n);

/* The same for a file; -1 also if it cannot be read. */
int ht_json_strict_file(const char *path, char *err, size_t n);

/* 1 if the n bytes at s are well-formed UTF-8 (RFC 3629). */
int ht_utf8_valid(const char *s, size_t n);

#endif /* HT_STRICT_JSON_H */

/*
 * sch_text.h - the strict parsing sc_gen and host_sim share for command-line
 * values and the words of their text files (host_sim --config, sc_gen
 * --truth): a value is the whole string or it is refused, and a line's
 * comment starts at '#'. Every function returns 0 on success, -1 otherwise
 * (the caller words the message: it knows the option or file:line).
 */
#ifndef SCH_TEXT_H
#define SCH_TEXT_H

#include <stddef.h>
#include <stdio.h>
#include "sc_params.h"

/* The whole of s as a number (strtod: "inf" and "nan" included). */
int sch_text_number(const char *s, double *out);

/* The same, and finite. */
int sch_text_real(const char *s, double *out);

/* The whole of s as a decimal integer in [lo, hi]. */
int sch_text_long(const char *s, long lo, long hi, long *out);

/* "table" or "hand" (SC_MOTION_*): 0, or -1 for anything else. */
int sch_text_motion(const char *s, int16_t *m);
const char *sch_text_motion_name(int m);

/* "nav", "mems" or "consumer". */
int sch_text_grade(const char *s, sc_grade_t *g);
const char *sch_text_grade_name(sc_grade_t g);

/* Cuts s at '#' and splits the rest into words in place (w[0..], at most
 * max); returns the count, or max + 1 if there are more. */
int sch_text_words(char *s, char **w, int max);

/* The whole file, NUL-terminated (free it): NULL, with a reason in err,
 * if it cannot be read, is larger than max_bytes or holds a NUL byte. */
char *sch_text_slurp(const char *path, size_t max_bytes, char *err, size_t n);

/* fopen(path, "r") of a regular file only: a FIFO, a device (/dev/zero)
 * or a directory is refused without blocking or reading it. NULL with
 * errno set (EISDIR, EINVAL for another kind of file) if it fails. */
FILE *sch_text_open_regular(const char *path);

/* Length (1..4) of the well-formed UTF-8 character (RFC 3629: no overlong
 * forms, no surrogates, at most U+10FFFF) at s, of the n bytes left; 0 if
 * the bytes there are not one. A C0 control or DEL counts as one byte. */
int sch_utf8_char(const unsigned char *s, size_t n);

/* Copies the NUL-terminated src into dst (cap bytes, cap >= 4) as valid
 * UTF-8 without control characters: every byte that does not start a
 * well-formed character, and every C0 control or DEL, becomes U+FFFD; a
 * string too long is cut on a character boundary. Returns the number of
 * replacements (a cut counts as one). */
int sch_utf8_copy(char *dst, size_t cap, const char *src);

#endif /* SCH_TEXT_H */

/* fuzz_common.h - shared by the libFuzzer harnesses of selfcal (fuzz/).
 *
 * Each harness defines FUZZ_ENTRY(data, size). Built with clang
 * -fsanitize=fuzzer it is LLVMFuzzerTestOneInput and a violated invariant
 * aborts (libFuzzer saves the input as a crash). Built with -DFUZZ_REPLAY
 * (plain gcc, the CMocka corpus replay in tests/reliability/) the entry
 * points get their own names and a violated invariant is recorded through
 * fuzz_fail(), which the replay suite defines.
 */
#ifndef FUZZ_COMMON_H
#define FUZZ_COMMON_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef FUZZ_REPLAY
void fuzz_fail(const char *file, int line, const char *what);
#else
static void fuzz_fail(const char *file, int line, const char *what)
{
    fprintf(stderr, "%s:%d: invariant violated: %s\n", file, line, what);
    abort();
}
#endif

#define FUZZ_CHECK(c)                                 \
    do {                                              \
        if (!(c)) {                                   \
            fuzz_fail(__FILE__, __LINE__, #c);        \
        }                                             \
    } while (0)

/* A cursor over the fuzzer's bytes; reads past the end give 0. */
typedef struct {
    const uint8_t *p;
    size_t n, i;
} fuzz_in_t;

static inline int fuzz_left(const fuzz_in_t *in)
{
    return in->i < in->n;
}
static inline uint8_t fuzz_u8(fuzz_in_t *in)
{
    return in->i < in->n ? in->p[in->i++] : 0u;
}
static inline uint16_t fuzz_u16(fuzz_in_t *in)
{
    const uint16_t a = fuzz_u8(in);
    return (uint16_t)(a | (uint16_t)(fuzz_u8(in) << 8));
}
static inline uint32_t fuzz_u32(fuzz_in_t *in)
{
    const uint32_t a = fuzz_u16(in);
    return a | ((uint32_t)fuzz_u16(in) << 16);
}
/* n bytes into dst, as n fuzz_u8() calls would give them (0 past the end) */
static inline void fuzz_bytes(fuzz_in_t *in, uint8_t *dst, size_t n)
{
    const size_t have = in->n - in->i, k = n < have ? n : have;
    if (k > 0u) {
        memcpy(dst, in->p + in->i, k);
        in->i += k;
    }
    if (n > k) {
        memset(dst + k, 0, n - k);
    }
}
static inline int16_t fuzz_i16(fuzz_in_t *in)
{
    return (int16_t)fuzz_u16(in);
}
static inline int32_t fuzz_i32(fuzz_in_t *in)
{
    return (int32_t)fuzz_u32(in);
}

#endif

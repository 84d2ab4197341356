/*
 * tt.h - the target test harness (CMocka does not run on bare metal): tests
 * are functions, checks count failures, the summary line is the one the CI
 * runner reads ("N passed, N failed", counting tests like CMocka does).
 */
#ifndef TT_H
#define TT_H

#include <stdint.h>
#include <string.h>
#include "port_m4.h"

extern int tt_checks_failed; /* in the current test */

int tt_check_(int ok, const char *expr, const char *file, int line);
#define TT_CHECK(c) tt_check_((c) ? 1 : 0, #c, __FILE__, __LINE__)
/* integer equality with both values in the message */
int tt_eq_(long long a, long long b, const char *ea, const char *eb, const char *file, int line);
#define TT_EQ(a, b) tt_eq_((long long)(a), (long long)(b), #a, #b, __FILE__, __LINE__)
/* |a - b| <= tol, floats only (no double anywhere on the target) */
int tt_near_(float a, float b, float tol, const char *ea, const char *eb, const char *file,
             int line);
#define TT_NEAR(a, b, tol) tt_near_((a), (b), (tol), #a, #b, __FILE__, __LINE__)

void tt_run(const char *name, void (*fn)(void));
int tt_summary(void); /* prints "N passed, N failed"; returns the failed count */

/* Stack depth of one call: paints TT_STACK_PAINT_BYTES below the current
 * stack pointer, runs the statement, returns how many bytes below it were
 * touched. Must be used in the function that makes the call (the stack
 * pointer is read there). */
#define TT_STACK_PAINT_BYTES 4096u
#define TT_PAINT 0xC5A3E1F7u
static inline uint32_t tt_sp(void)
{
    uint32_t sp;
    __asm__ volatile("mov %0, sp" : "=r"(sp));
    return sp;
}
static inline void tt_paint(uint32_t sp)
{
    volatile uint32_t *p = (volatile uint32_t *)(uintptr_t)(sp - TT_STACK_PAINT_BYTES);
    volatile uint32_t *const hi = (volatile uint32_t *)(uintptr_t)sp;
    while (p < hi) {
        *p++ = TT_PAINT;
    }
}
static inline uint32_t tt_used(uint32_t sp)
{
    const volatile uint32_t *p = (const volatile uint32_t *)(uintptr_t)(sp - TT_STACK_PAINT_BYTES);
    const volatile uint32_t *const hi = (const volatile uint32_t *)(uintptr_t)sp;
    while (p < hi && *p == TT_PAINT) {
        p++;
    }
    return (uint32_t)((uintptr_t)hi - (uintptr_t)p);
}
#define TT_STACK(used, stmt)            \
    do {                                \
        const uint32_t sp_ = tt_sp();   \
        tt_paint(sp_);                  \
        stmt;                           \
        (used) = tt_used(sp_);          \
    } while (0)

/* Instructions of one statement under QEMU -icount shift=0 (40 per
 * SysTick tick, resolution 40); SysTick must be running. */
#define TT_INSNS(n, stmt)                                   \
    do {                                                    \
        const uint32_t a_ = sc_m4_systick_now();            \
        stmt;                                               \
        (n) = (((a_ - sc_m4_systick_now()) & 0xFFFFFFu) * 40u); \
    } while (0)

/* the groups of tests (tt_unit.c, tt_store.c, tt_e2e.c) */
void tt_unit_tests(void);
void tt_store_tests(void);
void tt_e2e_tests(const char *dir);

char *tt_f(float v); /* v formatted with 6 digits, from a small ring of buffers */

#endif /* TT_H */

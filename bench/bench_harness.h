/*
 * bench_harness.h - the host side of the bench protocol, shared by every
 * bench/bench_*.c (scripts/bench.sh drives it; each bench is one
 * translation unit, so this header holds static definitions):
 *   bench_x --list       one line per kernel, tab-separated:
 *                        name, baseline kernel or "-", goal or "-", description
 *                        (goal G: the kernel must be >= G times cheaper than
 *                        its baseline; the goals live in bench/goals.txt as
 *                        speedup.<binary>.<kernel>, so the benches say "-")
 *   bench_x NAME K       runs kernel NAME K times; callgrind collection is
 *                        toggled on around each call only (the setup and the
 *                        restoring of the inputs between calls are not
 *                        counted). Run under
 *                        valgrind --tool=callgrind --collect-atstart=no.
 * Every call starts from the same inputs (the kernel's restore), so each of
 * the K calls costs the same; bench.sh divides the total by K. Counted,
 * never timed.
 */
#ifndef BENCH_HARNESS_H
#define BENCH_HARNESS_H

#include <string.h>

typedef struct {
    const char *name, *baseline, *goal, *desc;
    int (*fn)(void);          /* the counted call: 0 on success */
    /* its inputs, set before every call (not counted): restore() if not
     * NULL, then size bytes from `from` to `to` if from is not NULL (a
     * snapshot of the calibration, say) */
    void (*restore)(void);
    const void *from;
    void *to;
    size_t size;
} bench_kernel_t;

/* The restore fields of a row: a function, or a copy of a snapshot. */
#define BENCH_RESTORE(fn) (fn), NULL, NULL, 0
#define BENCH_SNAPSHOT(from, to) NULL, &(from), &(to), sizeof(to)

static void bench_restore(const bench_kernel_t *k)
{
    if (k->restore != NULL) {
        k->restore();
    }
    if (k->from != NULL) {
        memcpy(k->to, k->from, k->size);
    }
}

#if !defined(__arm__) /* the host side; bench_target.c has its own target main */
#include <stdio.h>
#include <stdlib.h>

#if defined(__has_include)
#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#define HAVE_CALLGRIND 1
#endif
#endif
#ifndef HAVE_CALLGRIND
/* Without the header the counts come out as zero and bench.sh says why. */
#define CALLGRIND_TOGGLE_COLLECT
#endif

/* The protocol over kernels[0..n-1]; suffix is appended to every
 * description in parentheses; setup() runs once before the calls (0: ok). */
static int bench_main(int argc, char **argv, const bench_kernel_t *kernels, int n,
                      const char *suffix, int (*setup)(void))
{
    static volatile int sink;
    int i, k, calls;
    if (argc == 2 && strcmp(argv[1], "--list") == 0) {
        for (i = 0; i < n; i++) {
            printf("%s\t%s\t%s\t%s (%s)\n", kernels[i].name, kernels[i].baseline, kernels[i].goal,
                   kernels[i].desc, suffix);
        }
        return 0;
    }
    if (argc != 3 || (calls = atoi(argv[2])) < 1) {
        fprintf(stderr, "usage: %s --list | %s KERNEL CALLS\n", argv[0], argv[0]);
        return 2;
    }
    for (i = 0; i < n && strcmp(argv[1], kernels[i].name) != 0; i++) {
    }
    if (i == n) {
        fprintf(stderr, "%s: unknown kernel '%s'\n", argv[0], argv[1]);
        return 2;
    }
    if (setup() != 0) {
        fprintf(stderr, "%s: setup failed\n", argv[0]);
        return 1;
    }
    for (k = 0; k < calls; k++) {
        int st;
        bench_restore(&kernels[i]);
        CALLGRIND_TOGGLE_COLLECT;
        st = kernels[i].fn();
        CALLGRIND_TOGGLE_COLLECT;
        if (st != 0) {
            fprintf(stderr, "%s: kernel %s failed (%d)\n", argv[0], kernels[i].name, st);
            return 1;
        }
        sink += st;
    }
    return 0;
}
#endif /* !__arm__ */

#endif /* BENCH_HARNESS_H */

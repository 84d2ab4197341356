/* sc_attr.h - private to lib/src: compiler hints that change no result.
 *
 * SC_COLD marks code that runs rarely (initialisation, alignment, results,
 * checkpoints, storage, gaps and anomalies): GCC and clang then optimise it
 * for size (-Os, minsize) even in an -O2 build and lay it out away from the
 * hot path, so the flash spent on speed goes to the per-sample and
 * per-cycle code only (docs/FIRMWARE.md, "Footprint"). SC_NOINLINE keeps
 * one copy of a helper that would otherwise be expanded at every use.
 * Other compilers ignore both. */
#ifndef SC_ATTR_H
#define SC_ATTR_H

#if defined(__clang__)
#define SC_COLD __attribute__((cold, minsize))
#define SC_NOINLINE __attribute__((noinline))
#elif defined(__GNUC__)
#define SC_COLD __attribute__((cold, optimize("Os")))
#define SC_NOINLINE __attribute__((noinline))
#else
#define SC_COLD
#define SC_NOINLINE
#endif

/* SC_SMALL marks the code that runs once per filter interval (10 Hz: the
 * filter cycle, the interval's close): compiled for size in an -O2 build
 * too, because on the Cortex-M4F it also runs in fewer instructions that
 * way (no cache, cheap branches, and fewer spills without -O2's scheduling
 * and inlining: make target-bench, filter_cycle at -O2 and -Os); the
 * per-sample path keeps -O2. On other targets (the x86 host build, where
 * -O2 is the faster) it does nothing. */
#if !defined(__arm__)
#define SC_SMALL /* measured on the Cortex-M4F only: elsewhere -O2 as built */
#elif defined(__clang__)
#define SC_SMALL __attribute__((minsize))
#elif defined(__GNUC__)
#define SC_SMALL __attribute__((optimize("Os")))
#else
#define SC_SMALL
#endif

#endif

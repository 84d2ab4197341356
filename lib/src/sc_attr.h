/* sc_attr.h - private to lib/src: compiler hints that change no result.
 *
 * SC_COLD marks code that runs rarely (initialisation, alignment, results,
 * checkpoints, storage, reference algorithms kept for tests): GCC and clang
 * then optimise it for size even in an -O2 build and lay it out away from
 * the hot path, so the flash spent on speed goes to the per-sample and
 * per-cycle code only (docs/FIRMWARE.md, "Footprint"). SC_NOINLINE keeps
 * one copy of a helper that would otherwise be expanded at every use.
 * Other compilers ignore both. */
#ifndef SC_ATTR_H
#define SC_ATTR_H

#if defined(__GNUC__)
#define SC_COLD __attribute__((cold))
#define SC_NOINLINE __attribute__((noinline))
#else
#define SC_COLD
#define SC_NOINLINE
#endif

#endif

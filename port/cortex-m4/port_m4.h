/*
 * port_m4.h - the bare-metal Cortex-M4F port of sc_port.h (QEMU
 * mps2-an386, or any Cortex-M4 with the board specifics below replaced):
 *   - startup.S + mps2_an386.ld: vectors, FPU on before any float
 *     instruction, .data/.bss, a 64 KiB stack, a 128 KiB .storage region;
 *   - semihosting (ARM "bkpt 0xAB"): console output, files of the host,
 *     the command line, exit with a status (QEMU's exit status);
 *   - SysTick as the clock: sc_port_time_us, and an instruction counter
 *     under QEMU -icount shift=0 (one tick per 40 instructions there);
 *   - storage: a RAM region that behaves as NOR flash (erase to 0xFF,
 *     program erased bytes only), with power-cut injection for tests.
 * Semihosting needs a debugger or QEMU: on a board without one, a BKPT
 * halts the core. Replace sc_m4_semi_* (and sc_port_log) by a UART there.
 */
#ifndef SC_PORT_M4_H
#define SC_PORT_M4_H

#include <stddef.h>
#include <stdint.h>
#include "sc_port.h"

/* ---- semihosting ---------------------------------------------------------- */
#define SC_M4_OPEN_RB 1   /* fopen modes of the semihosting SYS_OPEN call */
#define SC_M4_OPEN_WB 5

int sc_m4_semi_open(const char *path, int mode);          /* handle, or -1 */
int sc_m4_semi_close(int fd);                             /* 0, or -1 */
/* Bytes read (0 at end of file), or -1. */
long sc_m4_semi_read(int fd, void *buf, uint32_t len);
/* 0 when all len bytes were written, else -1. */
int sc_m4_semi_write(int fd, const void *buf, uint32_t len);
long sc_m4_semi_flen(int fd);                             /* file length, or -1 */
/* The command line QEMU passes (-semihosting-config arg=..., or the
 * kernel name and -append): NUL-terminated into buf; 0, or -1. */
int sc_m4_semi_cmdline(char *buf, uint32_t cap);
/* Ends the program; QEMU exits with status (SYS_EXIT_EXTENDED). */
void sc_m4_exit(int status) __attribute__((noreturn));

/* Console output (buffered by line). %d %i %u %x %X %s %c %p %%, the l and
 * ll length modifiers, width, '-' and '0' flags. int, long and int32_t are
 * all 32 bits here, so %u/%lu take any of them; 64-bit values need %lld /
 * %llu. (No format attribute: GCC would insist on %lu for uint32_t, which
 * is unsigned long on arm-none-eabi.) No floating point: varargs would
 * promote to double; use sc_m4_fmt_real. */
void sc_m4_printf(const char *fmt, ...);
void sc_m4_flush(void);
/* v in scientific notation with sig (1..9) significant digits, float
 * arithmetic only; returns buf. */
char *sc_m4_fmt_real(char *buf, size_t cap, float v, int sig);

/* ---- SysTick ------------------------------------------------------------ */
#define SC_M4_CPU_HZ 25000000u   /* mps2-an386 system clock */
/* Starts SysTick on the processor clock, reload 2^24 - 1. irq = 1 also
 * counts wraps in SysTick_Handler so sc_m4_ticks is 64-bit. */
void sc_m4_systick_start(int irq);
/* Ticks since sc_m4_systick_start (counting up; modulo 2^24 without irq). */
uint64_t sc_m4_ticks(void);
/* The raw 24-bit down-counter, for short intervals: ticks = (a - b) & 0xFFFFFF. */
static inline uint32_t sc_m4_systick_now(void)
{
    return *(volatile uint32_t *)0xE000E018u;
}

/* ---- emulated NOR flash (the storage of sc_port.h) ---------------------- */
typedef struct {
    uint8_t *mem;                /* the .storage region of the linker script */
    sc_port_storage_geom_t geom;
    long cut_after;              /* tests: power fails after this many byte writes (-1: never) */
    int dead;                    /* power failed: every call fails until revived */
    uint32_t reads, progs, erases;
} sc_m4_flash_t;

/* Uses the linker script's .storage region with geom (size <= the region,
 * erase_size and prog_size powers of two); erase_all = 1 erases it (a new
 * part), 0 keeps its contents (a warm restart). SC_PORT_OK or
 * SC_PORT_E_RANGE. */
int sc_m4_flash_init(sc_m4_flash_t *f, const sc_port_storage_geom_t *geom, int erase_all);
/* Power back after a cut (the memory keeps what it held). */
void sc_m4_flash_revive(sc_m4_flash_t *f);

#endif /* SC_PORT_M4_H */

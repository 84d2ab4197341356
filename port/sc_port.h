/*
 * sc_port.h - what a platform supplies to a selfcal firmware: a monotonic
 * clock, a persistent storage device, a log sink. The library (lib/) calls
 * none of these itself: it takes time stamps as arguments and reaches
 * storage only through the callbacks of an sc_store_cfg_t (sc_store.h),
 * so the port is the firmware's glue, and this header is its contract.
 *
 * Implementations in this tree:
 *   port/host/port_posix.c        POSIX: CLOCK_MONOTONIC, a file as the
 *                                 storage device (NOR-flash rules optional),
 *                                 stderr as the log
 *   port/cortex-m4/port_m4.c      bare metal Cortex-M4F (QEMU mps2-an386):
 *                                 SysTick, a RAM region emulating NOR flash,
 *                                 semihosting as the log
 * A new board: copy one of them, replace the bodies, keep the contracts
 * (port/README.md walks through it).
 *
 * Return codes of the storage functions: SC_PORT_OK (0) or a negative
 * SC_PORT_E_*; sc_store maps any failure to SC_E_IO.
 */
#ifndef SC_PORT_H
#define SC_PORT_H

#include <stdint.h>
#include "sc_store.h"

#define SC_PORT_OK 0
#define SC_PORT_E_IO (-1)          /* the device failed (or power is going) */
#define SC_PORT_E_RANGE (-2)       /* address or length outside the device, or misaligned */
#define SC_PORT_E_NOT_ERASED (-3)  /* program over bytes not erased since (NOR rules) */

/* ---- 1. monotonic time --------------------------------------------------
 * Microseconds since an arbitrary origin (boot), never going backward,
 * 64-bit so it does not wrap in practice. Non-blocking, callable from any
 * context including interrupts; resolution as fine as the platform allows
 * (the library needs none of it: IMU samples carry the sensor's own time
 * stamps; the firmware uses it for scheduling, logs and time-outs). */
int64_t sc_port_time_us(void);

/* ---- 2. persistent storage ----------------------------------------------
 * One device per context (a flash bank, a file, an EEPROM), addressed
 * 0..size-1, with the geometry below. All three calls block until done;
 * none is called from an interrupt by the library (the firmware decides
 * from where it saves: a low-priority task, never the IMU interrupt).
 *   read   any addr, any len >= 1 with addr + len <= size, buf any alignment.
 *   prog   addr and len multiples of prog_size, buf aligned to 8 bytes
 *          (sc_store guarantees it); on NOR flash only erased bytes may be
 *          programmed (SC_PORT_E_NOT_ERASED otherwise). Returns when the
 *          bytes are durable (flash programmed, file data synced), and
 *          completes calls in order.
 *   erase  addr and len multiples of erase_size; afterwards every byte
 *          reads 0xFF.
 * Errors: SC_PORT_E_RANGE (bounds, alignment), SC_PORT_E_IO (device). A
 * power cut may leave the bytes of the unit being written in any state
 * between old and new: sc_store is built for exactly that. */
typedef struct {
    uint32_t size;          /* bytes */
    uint32_t erase_size;    /* erase block, bytes (power of two) */
    uint32_t prog_size;     /* program unit, bytes (power of two, <= SC_STORE_CHUNK) */
} sc_port_storage_geom_t;

int sc_port_storage_read(void *context, uint32_t addr, void *buf, uint32_t len);
int sc_port_storage_prog(void *context, uint32_t addr, const void *buf, uint32_t len);
int sc_port_storage_erase(void *context, uint32_t addr, uint32_t len);
int sc_port_storage_geometry(void *context, sc_port_storage_geom_t *geom);

/* ---- 3. log sink ---------------------------------------------------------
 * One line of text (NUL-terminated, without the newline). May block
 * briefly; never called by the library. Output buffering and dropping when
 * the link is down are the port's choice. */
void sc_port_log(const char *line);

/* ---- glue ----------------------------------------------------------------
 * An sc_store region of two slots on the port's storage: slot 0 at base,
 * slot 1 right after it, each slot_bytes rounded up to whole erase blocks.
 * Returns SC_PORT_E_RANGE if they do not fit the device. */
static inline int sc_port_store_config(sc_store_cfg_t *cfg, void *context, uint32_t base,
                                       uint32_t slot_bytes)
{
    sc_port_storage_geom_t g;
    uint32_t slot;
    if (cfg == 0 || sc_port_storage_geometry(context, &g) != SC_PORT_OK || g.erase_size == 0u) {
        return SC_PORT_E_RANGE;
    }
    slot = (slot_bytes + g.erase_size - 1u) / g.erase_size * g.erase_size;
    if (slot == 0u || base % g.erase_size != 0u || base > g.size || slot > (g.size - base) / 2u) {
        return SC_PORT_E_RANGE;
    }
    cfg->context = context;
    cfg->read = sc_port_storage_read;
    cfg->prog = sc_port_storage_prog;
    cfg->erase = sc_port_storage_erase;
    cfg->slot_addr[0] = base;
    cfg->slot_addr[1] = base + slot;
    cfg->slot_size = slot;
    cfg->prog_size = g.prog_size;
    return SC_PORT_OK;
}

#endif /* SC_PORT_H */

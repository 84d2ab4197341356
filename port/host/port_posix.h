/*
 * port_posix.h - the POSIX port (sc_port.h): CLOCK_MONOTONIC, a file as the
 * storage device, stderr as the log sink. Used by host programs and tests.
 */
#ifndef SC_PORT_POSIX_H
#define SC_PORT_POSIX_H

#include "sc_port.h"

/* A file-backed storage device; pass its address as the context. */
typedef struct {
    int fd;                      /* -1 when closed */
    sc_port_storage_geom_t geom;
    int nor;                     /* 1: enforce NOR rules (program erased bytes only) */
    int sync;                    /* 1: fdatasync after every program and erase */
} sc_posix_storage_t;

/*
 * Opens (creating if needed) the file at path as a device of geom->size
 * bytes; a new or shorter file is extended with 0xFF (erased). geom's
 * erase_size and prog_size must be powers of two, prog_size <=
 * SC_STORE_CHUNK, erase_size dividing size. nor and sync as above.
 * Returns SC_PORT_OK, SC_PORT_E_RANGE (bad geometry), SC_PORT_E_IO
 * (open, read or write failed; errno tells why).
 */
int sc_posix_storage_open(sc_posix_storage_t *s, const char *path,
                          const sc_port_storage_geom_t *geom, int nor, int sync);
void sc_posix_storage_close(sc_posix_storage_t *s);

#endif /* SC_PORT_POSIX_H */

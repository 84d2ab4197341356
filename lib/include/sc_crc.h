/*
 * sc_crc.h - CRC-32 (IEEE 802.3 / zlib: reflected 0xEDB88320, initial value
 * and final xor 0xFFFFFFFF), the one integrity check of checkpoints and
 * stored records. Four bits per step with a 64-byte table.
 *
 *     uint32_t c = ~sc_crc32_update(0xFFFFFFFFu, data, n);   // whole CRC
 *
 * sc_crc32_update may be chained over several buffers before the final ~.
 * "123456789" gives 0xCBF43926.
 */
#ifndef SC_CRC_H
#define SC_CRC_H

#include <stddef.h>
#include <stdint.h>

uint32_t sc_crc32_update(uint32_t crc, const uint8_t *p, size_t n);

#endif /* SC_CRC_H */

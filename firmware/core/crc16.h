/* CRC-16/CCITT-FALSE: polynomial 0x1021, initial value 0xFFFF, no reflection,
 * no final XOR. Check value: crc16_ccitt("123456789", 9) == 0x29B1. */
#ifndef PITATTO_CRC16_H
#define PITATTO_CRC16_H

#include <stddef.h>
#include <stdint.h>

#define CRC16_INIT 0xFFFFu

/* CRC of data[0 .. len); data may be NULL when len is 0. */
uint16_t crc16_ccitt(const uint8_t *data, size_t len);

/* Continue a CRC over more bytes: crc16_ccitt(d, n) == crc16_update(CRC16_INIT, d, n). */
uint16_t crc16_update(uint16_t crc, const uint8_t *data, size_t len);

#endif

/* CRC-16/CCITT-FALSE, byte at a time without a table: the polynomial
 * x^16 + x^12 + x^5 + 1 lets the eight bit steps of one byte fold into
 * three shifts of the nibble-reduced index (small and fast on 8-bit cores). */
#include "crc16.h"

uint16_t crc16_update(uint16_t crc, const uint8_t *data, size_t len)
{
    size_t i;
    for (i = 0; i < len; i++) {
        uint8_t x = (uint8_t)((crc >> 8) ^ data[i]);
        x ^= (uint8_t)(x >> 4);
        crc = (uint16_t)((crc << 8) ^ ((uint16_t)x << 12) ^ ((uint16_t)x << 5) ^ (uint16_t)x);
    }
    return crc;
}

uint16_t crc16_ccitt(const uint8_t *data, size_t len)
{
    return crc16_update(CRC16_INIT, data, len);
}

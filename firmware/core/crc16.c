/* CRC-16/CCITT-FALSE, byte at a time without a table: the polynomial
 * x^16 + x^12 + x^5 + 1 lets the eight bit steps of one byte fold into
 * three shifts of the nibble-reduced index, here written on the two bytes of
 * the CRC so that 8-bit cores shift bytes, never 16-bit words:
 *   crc' = (crc << 8) ^ (x << 12) ^ (x << 5) ^ x,  x = (crc >> 8) ^ b, x ^= x >> 4. */
#include "crc16.h"

uint16_t crc16_update(uint16_t crc, const uint8_t *data, size_t len)
{
    uint8_t hi = (uint8_t)(crc >> 8), lo = (uint8_t)crc;
    size_t i;
    for (i = 0; i < len; i++) {
        uint8_t x = (uint8_t)(hi ^ data[i]);
        x ^= (uint8_t)(x >> 4);
        hi = (uint8_t)(lo ^ (uint8_t)(x << 4) ^ (uint8_t)(x >> 3));
        lo = (uint8_t)((uint8_t)(x << 5) ^ x);
    }
    return (uint16_t)(((uint16_t)hi << 8) | lo);
}

uint16_t crc16_ccitt(const uint8_t *data, size_t len)
{
    return crc16_update(CRC16_INIT, data, len);
}

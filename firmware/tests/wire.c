#include "wire.h"

#include <string.h>

#include "../core/cobs.h"
#include "../core/crc16.h"

uint16_t wire_u16(const uint8_t *p)
{
    return (uint16_t)(p[0] | p[1] << 8);
}

int16_t wire_i16(const uint8_t *p)
{
    return (int16_t)wire_u16(p);
}

uint32_t wire_u32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

int wire_decode(const uint8_t *seg, size_t len, wire_frame_t *f)
{
    uint8_t b[FRAME_MAX_DECODED];
    cobs_result_t r;
    if (len > FRAME_MAX_ENCODED) {
        return -1;
    }
    r = cobs_decode(b, sizeof b, seg, len);
    if (r.status != COBS_OK || r.out_len < FRAME_HEADER_LEN + FRAME_CRC_LEN) {
        return -1;
    }
    if (crc16_ccitt(b, r.out_len - 2) != wire_u16(b + r.out_len - 2)) {
        return -1;
    }
    f->version = b[0];
    f->type = b[1];
    f->seq = wire_u16(b + 2);
    f->time_us = wire_u32(b + 4);
    f->payload_len = r.out_len - FRAME_HEADER_LEN - FRAME_CRC_LEN;
    memcpy(f->payload, b + FRAME_HEADER_LEN, f->payload_len);
    return 0;
}

int wire_split(const uint8_t *bytes, size_t len, wire_frame_t *frames, int max, int *empty)
{
    size_t start = 0, i;
    int n = 0;
    if (empty != NULL) {
        *empty = 0;
    }
    for (i = 0; i < len; i++) {
        if (bytes[i] != 0) {
            continue;
        }
        if (i == start) {
            if (empty != NULL) {
                (*empty)++;
            }
        } else {
            if (n == max || wire_decode(bytes + start, i - start, &frames[n]) != 0) {
                return -1;
            }
            n++;
        }
        start = i + 1;
    }
    return start == len ? n : -1;
}

/* Test-side frame reader: splits a byte stream at 0x00, COBS-decodes each
 * segment and checks its CRC. (The real decoder is core-wasm's; this one only
 * reads back what the C encoder wrote.) */
#ifndef PITATTO_TEST_WIRE_H
#define PITATTO_TEST_WIRE_H

#include <stddef.h>
#include <stdint.h>

#include "../core/frame.h"

typedef struct {
    uint8_t version;
    uint8_t type;
    uint16_t seq;
    uint32_t time_us;
    uint8_t payload[FRAME_MAX_DECODED];
    size_t payload_len;
} wire_frame_t;

/* Decode one segment (no delimiter): 0 ok, -1 bad COBS, short or bad CRC. */
int wire_decode(const uint8_t *seg, size_t len, wire_frame_t *f);

/* Split bytes into frames. Empty segments are skipped and counted in *empty
 * (may be NULL). Returns the frame count, or -1 if a segment is bad, bytes
 * follow the last delimiter, or more than max frames. */
int wire_split(const uint8_t *bytes, size_t len, wire_frame_t *frames, int max, int *empty);

int16_t wire_i16(const uint8_t *p);
uint16_t wire_u16(const uint8_t *p);
uint32_t wire_u32(const uint8_t *p);

#endif

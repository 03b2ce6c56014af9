/* Wire protocol v1 encoder: fill the decoded frame, append the CRC, COBS it
 * straight into the caller's buffer and close it with 0x00. */
#include "frame.h"
#include "cobs.h"
#include "crc16.h"

static void put_u16(uint8_t *p, uint16_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
}

static void put_u32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
    p[2] = (uint8_t)(v >> 16);
    p[3] = (uint8_t)(v >> 24);
}

static void put_i16s(uint8_t *p, const int16_t *v, unsigned n)
{
    unsigned i;
    for (i = 0u; i < n; i++) {
        put_u16(p + 2u * i, (uint16_t)v[i]);
    }
}

static void put_header(uint8_t *p, uint8_t type, uint16_t seq, uint32_t time_us)
{
    p[0] = FRAME_VERSION;
    p[1] = type;
    put_u16(p + 2, seq);
    put_u32(p + 4, time_us);
}

/* CRC over header + payload, then COBS + delimiter into out. */
static size_t finish(uint8_t out[FRAME_MAX_WIRE], uint8_t *frame, size_t payload_len)
{
    size_t n = FRAME_HEADER_LEN + payload_len;
    cobs_result_t r;
    put_u16(frame + n, crc16_ccitt(frame, n));
    n += FRAME_CRC_LEN;
    r = cobs_encode(out, FRAME_MAX_ENCODED, frame, n);
    out[r.out_len] = 0u;
    return r.out_len + 1u;
}

size_t frame_encode_sample(uint8_t out[FRAME_MAX_WIRE], const frame_sample_t *f)
{
    uint8_t b[FRAME_MAX_DECODED];
    uint8_t *p = b + FRAME_HEADER_LEN;
    put_header(b, FRAME_TYPE_SAMPLE, f->seq, f->time_us);
    put_i16s(p, f->e123_q14, 9u);
    put_i16s(p + 18, f->gyro_counts, 3u);
    put_i16s(p + 24, f->accel_counts, 3u);
    p[30] = f->status;
    p[31] = f->ranges;
    return finish(out, b, FRAME_SAMPLE_PAYLOAD);
}

size_t frame_encode_compact(uint8_t out[FRAME_MAX_WIRE], const frame_compact_t *f)
{
    uint8_t b[FRAME_MAX_DECODED];
    uint8_t *p = b + FRAME_HEADER_LEN;
    put_header(b, FRAME_TYPE_COMPACT, f->seq, f->time_us);
    put_i16s(p, f->quat_q14, 4u);
    put_i16s(p + 8, f->gyro_counts, 3u);
    p[14] = f->status;
    p[15] = f->ranges;
    return finish(out, b, FRAME_COMPACT_PAYLOAD);
}

/* Bytes of name to send: at most FRAME_NAME_MAX, cut before a UTF-8 sequence
 * that would not fit whole. */
static size_t name_length(const char *name)
{
    size_t n = 0u;
    if (name == NULL) {
        return 0u;
    }
    while (n < FRAME_NAME_MAX && name[n] != '\0') {
        n++;
    }
    if (n == FRAME_NAME_MAX) {
        while (n > 0u && ((uint8_t)name[n] & 0xC0u) == 0x80u) {
            n--;
        }
    }
    return n;
}

size_t frame_encode_info(uint8_t out[FRAME_MAX_WIRE], const frame_info_t *f)
{
    uint8_t b[FRAME_MAX_DECODED];
    uint8_t *p = b + FRAME_HEADER_LEN;
    size_t name_len = name_length(f->name);
    size_t i;
    put_header(b, FRAME_TYPE_INFO, f->seq, f->time_us);
    p[0] = f->fw_version[0];
    p[1] = f->fw_version[1];
    p[2] = f->fw_version[2];
    p[3] = f->sensor_model;
    put_u16(p + 4, f->rate_hz);
    put_u16(p + 6, f->gyro_fs_dps);
    p[8] = f->accel_fs_g;
    p[9] = (uint8_t)name_len;
    for (i = 0u; i < name_len; i++) {
        p[FRAME_INFO_FIXED_PAYLOAD + i] = (uint8_t)f->name[i];
    }
    return finish(out, b, FRAME_INFO_FIXED_PAYLOAD + name_len);
}

size_t frame_encode_event(uint8_t out[FRAME_MAX_WIRE], const frame_event_t *f)
{
    uint8_t b[FRAME_MAX_DECODED];
    uint8_t *p = b + FRAME_HEADER_LEN;
    put_header(b, FRAME_TYPE_EVENT, f->seq, f->time_us);
    p[0] = f->kind;
    put_u32(p + 1, (uint32_t)f->value);
    return finish(out, b, FRAME_EVENT_PAYLOAD);
}

/* The largest frame (info with a full name) must fit the static buffers. */
typedef char frame_info_fits_[(FRAME_HEADER_LEN + FRAME_INFO_FIXED_PAYLOAD + FRAME_NAME_MAX +
                               FRAME_CRC_LEN <= FRAME_MAX_DECODED) ? 1 : -1];
typedef char frame_cobs_fits_[(COBS_ENCODE_MAX(FRAME_MAX_DECODED) <= FRAME_MAX_ENCODED) ? 1 : -1];

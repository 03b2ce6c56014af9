/* COBS encode / decode. See cobs.h for the block convention. */
#include "cobs.h"

cobs_result_t cobs_encode(uint8_t *out, size_t out_cap, const uint8_t *in, size_t len)
{
    cobs_result_t r = { 0u, COBS_OK };
    uint8_t *code_at = out;       /* where the open block's code byte goes */
    uint8_t *at = out + 1;        /* next data byte position */
    uint8_t *const end = out + out_cap;
    const uint8_t *const in_end = in + len;
    uint8_t code = 1u;            /* open block length + 1 */

    if (out == NULL || (in == NULL && len != 0u)) {
        r.status = COBS_NULL_POINTER;
        return r;
    }
    if (out_cap == 0u) {
        r.status = COBS_OUT_OVERFLOW;
        return r;
    }
    while (in != in_end) {
        const uint8_t b = *in++;
        if (at >= end) {
            r.status = COBS_OUT_OVERFLOW;
            break;
        }
        if (b == 0u) {
            /* a zero closes the block */
            *code_at = code;
            code_at = at++;
            code = 1u;
        } else {
            *at++ = b;
            if (++code == 0xFFu) {
                /* 254 data bytes: close the block without a zero */
                *code_at = code;
                code_at = at++;
                code = 1u;
            }
        }
    }
    if (code_at >= end) {
        r.status = COBS_OUT_OVERFLOW;
        r.out_len = out_cap;
        return r;
    }
    *code_at = code;
    r.out_len = at < end ? (size_t)(at - out) : out_cap;
    return r;
}

cobs_result_t cobs_decode(uint8_t *out, size_t out_cap, const uint8_t *in, size_t len)
{
    cobs_result_t r = { 0u, COBS_OK };
    size_t i = 0u;

    if (out == NULL || (in == NULL && len != 0u)) {
        r.status = COBS_NULL_POINTER;
        return r;
    }
    while (i < len) {
        uint8_t code = in[i++];
        size_t n;
        if (code == 0u) {
            r.status |= COBS_ZERO_IN_INPUT;
            return r;
        }
        n = (size_t)code - 1u;
        if (n > len - i) {
            r.status |= COBS_INPUT_TOO_SHORT;
            n = len - i;
        }
        while (n-- > 0u) {
            if (in[i] == 0u) {
                r.status |= COBS_ZERO_IN_INPUT;
                return r;
            }
            if (r.out_len >= out_cap) {
                r.status |= COBS_OUT_OVERFLOW;
                return r;
            }
            out[r.out_len++] = in[i++];
        }
        /* every block but a full one and the last ends in a zero */
        if (i < len && code != 0xFFu) {
            if (r.out_len >= out_cap) {
                r.status |= COBS_OUT_OVERFLOW;
                return r;
            }
            out[r.out_len++] = 0u;
        }
    }
    return r;
}

/* Consistent Overhead Byte Stuffing (Cheshire & Baker), the framing of the
 * wire protocol. The encoded bytes never contain 0x00; the caller appends the
 * 0x00 delimiter. Buffers can be static: size them with the macros below.
 *
 * A block of 254 non-zero bytes is closed by code 0xFF; when the input ends
 * right there, a final code 0x01 still follows (an empty last block), so the
 * last code byte always marks the implicit trailing zero that the decoder
 * drops. The decoder accepts both forms. */
#ifndef PITATTO_COBS_H
#define PITATTO_COBS_H

#include <stddef.h>
#include <stdint.h>

/* Worst-case sizes, for static buffers. */
#define COBS_ENCODE_MAX(n) ((n) + (n) / 254u + 1u)
#define COBS_DECODE_MAX(n) (n)

/* status flag bits; 0 = ok */
#define COBS_OK 0
#define COBS_NULL_POINTER 0x01   /* out or in is NULL */
#define COBS_OUT_OVERFLOW 0x02   /* out_cap too small: output truncated */
#define COBS_ZERO_IN_INPUT 0x04  /* decode: a 0x00 inside the encoded data */
#define COBS_INPUT_TOO_SHORT 0x08 /* decode: a code byte points past the end */

typedef struct {
    size_t out_len; /* bytes written to out */
    int status;     /* COBS_* flag bits, 0 = ok */
} cobs_result_t;

/* Encode in[0 .. len) into out (without the 0x00 delimiter). */
cobs_result_t cobs_encode(uint8_t *out, size_t out_cap, const uint8_t *in, size_t len);

/* Decode one encoded segment in[0 .. len) (delimiter removed) into out.
 * Safe on untrusted input: never writes past out_cap, never reads past len. */
cobs_result_t cobs_decode(uint8_t *out, size_t out_cap, const uint8_t *in, size_t len);

#endif

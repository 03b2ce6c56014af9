/* COBS, CRC and frame encoder cases the shared vectors do not cover:
 * round trips, buffer limits, malformed (untrusted) COBS input, name cuts. */
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "wire.h"
#include "../core/cobs.h"
#include "../core/crc16.h"
#include "../core/frame.h"

#define GUARD 0xA5u

static uint32_t rng_state = 12345u;

static uint32_t rng(void)
{
    /* xorshift32: deterministic cases */
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 17;
    rng_state ^= rng_state << 5;
    return rng_state;
}

static int guard_intact(const uint8_t *b, size_t from, size_t to)
{
    size_t i;
    for (i = from; i < to; i++) {
        if (b[i] != GUARD) {
            return 0;
        }
    }
    return 1;
}

static void cobs_round_trips(void)
{
    static const struct {
        size_t len;
        unsigned zero_in_256; /* chance of a zero byte, per 256 */
        const char *why;
    } cases[] = {
        { 0, 0, "empty input encodes to one code byte and decodes back to nothing" },
        { 1, 256, "a lone zero round-trips" },
        { 253, 0, "253 non-zero bytes: one block short of full" },
        { 254, 0, "254 non-zero bytes: exactly one full block" },
        { 255, 0, "255 non-zero bytes: a full block then one more" },
        { 508, 0, "two full blocks" },
        { 600, 256, "all zeros: every byte is a code byte" },
        { 700, 8, "sparse zeros across several full blocks" },
        { 64, 64, "a frame-sized buffer with many zeros" },
        { 64, 0, "the largest decoded frame with no zeros: COBS_ENCODE_MAX(64) = 65 is reached" },
    };
    size_t c;
    for (c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        uint8_t raw[800], enc[830], dec[800];
        cobs_result_t e, d;
        size_t i, zeros_out = 0;
        int rep, ok = 1;
        for (rep = 0; rep < 20 && ok; rep++) {
            for (i = 0; i < cases[c].len; i++) {
                uint32_t r = rng();
                raw[i] = (r & 0xFFu) < cases[c].zero_in_256 ? 0u : (uint8_t)(1u + (r >> 8) % 255u);
            }
            memset(enc, GUARD, sizeof enc);
            e = cobs_encode(enc, COBS_ENCODE_MAX(cases[c].len), raw, cases[c].len);
            for (i = 0; i < e.out_len; i++) {
                zeros_out += enc[i] == 0;
            }
            d = cobs_decode(dec, sizeof dec, enc, e.out_len);
            ok = e.status == COBS_OK && d.status == COBS_OK && zeros_out == 0 &&
                 e.out_len <= COBS_ENCODE_MAX(cases[c].len) && e.out_len >= cases[c].len + 1 &&
                 guard_intact(enc, COBS_ENCODE_MAX(cases[c].len), sizeof enc) && d.out_len == cases[c].len &&
                 memcmp(dec, raw, cases[c].len) == 0;
        }
        check(ok, cases[c].why, "len %zu: encode %zu status %d, decode %zu status %d, zeros %zu",
              cases[c].len, e.out_len, e.status, d.out_len, d.status, zeros_out);
    }
    check(COBS_ENCODE_MAX(64u) == FRAME_MAX_ENCODED, "FRAME_MAX_ENCODED is the COBS worst case of 64 bytes",
          "COBS_ENCODE_MAX(64) = %u", (unsigned)COBS_ENCODE_MAX(64u));
}

static void cobs_limits(void)
{
    static const uint8_t raw[8] = { 1, 2, 0, 3, 4, 5, 0, 6 }; /* encodes to 9 bytes */
    size_t cap;
    for (cap = 0; cap < 9; cap++) {
        uint8_t out[16];
        cobs_result_t r;
        memset(out, GUARD, sizeof out);
        r = cobs_encode(out, cap, raw, sizeof raw);
        check((r.status & COBS_OUT_OVERFLOW) != 0 && r.out_len <= cap && guard_intact(out, cap, sizeof out),
              "cobs_encode into a too-small buffer flags overflow and writes nothing past out_cap",
              "cap %zu: status %d out_len %zu", cap, r.status, r.out_len);
    }
    {
        uint8_t out[4];
        cobs_result_t r = cobs_encode(NULL, 4, raw, sizeof raw);
        cobs_result_t d = cobs_decode(out, sizeof out, NULL, 3);
        check(r.status == COBS_NULL_POINTER && d.status == COBS_NULL_POINTER,
              "NULL buffers are refused, not dereferenced", "encode %d decode %d", r.status, d.status);
    }
}

static void cobs_untrusted(void)
{
    static const struct {
        const char *hex_in;
        size_t out_cap;
        int status;
        size_t out_len;
        const char *why;
    } cases[] = {
        { "0311002233", 16, COBS_ZERO_IN_INPUT, 1, "a 0x00 inside a block is flagged" },
        { "00", 16, COBS_ZERO_IN_INPUT, 0, "a 0x00 code byte is flagged" },
        { "051122", 16, COBS_INPUT_TOO_SHORT, 2, "a code byte pointing past the end is flagged" },
        { "ff11", 16, COBS_INPUT_TOO_SHORT, 1, "a truncated full block is flagged" },
        { "0511223344", 3, COBS_OUT_OVERFLOW, 3, "output longer than out_cap is flagged and cut" },
        { "01010101", 2, COBS_OUT_OVERFLOW, 2, "implicit zeros count against out_cap too" },
        { "01", 0, COBS_OK, 0, "a lone 01 decodes to nothing" },
        { "", 16, COBS_OK, 0, "an empty segment decodes to nothing" },
    };
    size_t c;
    uint8_t in[64], out[80];
    for (c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        size_t n = strlen(cases[c].hex_in) / 2, i;
        cobs_result_t r;
        unsigned v;
        for (i = 0; i < n; i++) {
            sscanf(cases[c].hex_in + 2 * i, "%2x", &v);
            in[i] = (uint8_t)v;
        }
        memset(out, GUARD, sizeof out);
        r = cobs_decode(out, cases[c].out_cap, in, n);
        check(r.status == cases[c].status && r.out_len == cases[c].out_len &&
                  guard_intact(out, cases[c].out_cap, sizeof out),
              cases[c].why, "%s: status %d (want %d), out_len %zu (want %zu)", cases[c].hex_in, r.status,
              cases[c].status, r.out_len, cases[c].out_len);
    }
    /* random garbage: never writes past out_cap, out_len within it */
    {
        int k, ok = 1;
        for (k = 0; k < 20000 && ok; k++) {
            size_t n = rng() % 64u, cap = rng() % 70u, i;
            cobs_result_t r;
            for (i = 0; i < n; i++) {
                uint32_t x = rng();
                in[i] = (x & 7u) == 0u ? 0u : (uint8_t)(x >> 8);
            }
            memset(out, GUARD, sizeof out);
            r = cobs_decode(out, cap, in, n);
            ok = r.out_len <= cap && guard_intact(out, cap, sizeof out);
        }
        check(ok, "random untrusted segments never overrun the output buffer", "case %d", k);
    }
}

static void crc_cases(void)
{
    static const uint8_t msg[] = "123456789";
    uint16_t split = crc16_update(crc16_update(CRC16_INIT, msg, 4), msg + 4, 5);
    check(split == 0x29B1u, "a CRC continued over two pieces equals the one-shot CRC", "got %04x", split);
    check(crc16_ccitt(NULL, 0) == 0xFFFFu, "no bytes leave the initial value", "got %04x", crc16_ccitt(NULL, 0));
}

static void name_cases(void)
{
    static const struct {
        const char *name;
        size_t want_len;
        const char *why;
    } cases[] = {
        { NULL, 0, "a NULL name is sent as empty" },
        { "", 0, "an empty name has name_len 0" },
        { "0123456789012345678901234567890123", 34, "34 bytes fit exactly" },
        { "0123456789012345678901234567890123456789", 34, "a longer ASCII name is cut to 34 bytes" },
        { "\xc3\xa9\xc3\xa9\xc3\xa9\xc3\xa9\xc3\xa9\xc3\xa9\xc3\xa9\xc3\xa9\xc3\xa9\xc3\xa9\xc3\xa9\xc3\xa9"
          "\xc3\xa9\xc3\xa9\xc3\xa9\xc3\xa9\xc3\xa9\xc3\xa9",
          34, "18 two-byte characters: the cut falls between characters, 17 kept" },
        { "\xe3\x81\xb4\xe3\x81\xb4\xe3\x81\xb4\xe3\x81\xb4\xe3\x81\xb4\xe3\x81\xb4\xe3\x81\xb4\xe3\x81\xb4"
          "\xe3\x81\xb4\xe3\x81\xb4\xe3\x81\xb4\xe3\x81\xb4",
          33, "twelve 3-byte characters (36 bytes): cut before the one that would split, 11 kept" },
        { "ab\xf0\x9f\x98\x80\xf0\x9f\x98\x80\xf0\x9f\x98\x80\xf0\x9f\x98\x80\xf0\x9f\x98\x80\xf0\x9f\x98\x80"
          "\xf0\x9f\x98\x80\xf0\x9f\x98\x80",
          34, "2 + eight 4-byte characters = 34 bytes: no cut needed" },
        { "abc\xf0\x9f\x98\x80\xf0\x9f\x98\x80\xf0\x9f\x98\x80\xf0\x9f\x98\x80\xf0\x9f\x98\x80\xf0\x9f\x98\x80"
          "\xf0\x9f\x98\x80\xf0\x9f\x98\x80",
          31, "3 + eight 4-byte characters = 35: the last character is dropped whole" },
    };
    size_t c;
    for (c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        frame_info_t f = { 7, 1000, { 0, 1, 0 }, FRAME_SENSOR_VIRTUAL, 100, 1000, 8, NULL };
        uint8_t wire[FRAME_MAX_WIRE + 8];
        wire_frame_t fr;
        size_t n;
        int ok;
        memset(wire, GUARD, sizeof wire);
        f.name = cases[c].name;
        n = frame_encode_info(wire, &f);
        ok = n <= FRAME_MAX_WIRE && guard_intact(wire, n, sizeof wire) && wire[n - 1] == 0 &&
             wire_decode(wire, n - 1, &fr) == 0 && fr.type == FRAME_TYPE_INFO &&
             fr.payload_len == FRAME_INFO_FIXED_PAYLOAD + cases[c].want_len && fr.payload[9] == cases[c].want_len &&
             (cases[c].want_len == 0 || memcmp(fr.payload + 10, cases[c].name, cases[c].want_len) == 0);
        check(ok, cases[c].why, "wire %zu bytes, name_len %u (want %zu)", n, ok ? fr.payload[9] : 0u,
              cases[c].want_len);
    }
}

static void frame_sizes(void)
{
    frame_sample_t s;
    frame_compact_t q;
    frame_event_t e = { 1, 2, FRAME_EVENT_BUTTON, 3 };
    uint8_t wire[FRAME_MAX_WIRE];
    size_t i;
    memset(&s, 0x11, sizeof s);
    memset(&q, 0x11, sizeof q);
    check(frame_encode_sample(wire, &s) == 44, "a sample frame with no zero bytes is 44 bytes on the wire",
          "%zu", frame_encode_sample(wire, &s));
    check(frame_encode_compact(wire, &q) == 28, "a compact frame with no zero bytes is 28 bytes on the wire",
          "%zu", frame_encode_compact(wire, &q));
    check(frame_encode_event(wire, &e) <= 18, "an event frame is at most 18 bytes on the wire", "%zu",
          frame_encode_event(wire, &e));
    for (i = 0; i < 4; i++) {
        check(FRAME_RANGES(i, 3 - i) == (uint8_t)(i | (3 - i) << 2), "FRAME_RANGES packs gyro bits 0-1, accel 2-3",
              "gyro %zu accel %zu -> %u", i, 3 - i, FRAME_RANGES(i, 3 - i));
    }
    check(FRAME_RANGES(7, 7) == 15, "FRAME_RANGES keeps the reserved bits 4-7 zero", "%u", FRAME_RANGES(7, 7));
}

int main(void)
{
    cobs_round_trips();
    cobs_limits();
    cobs_untrusted();
    crc_cases();
    name_cases();
    frame_sizes();
    return check_finish("codec");
}

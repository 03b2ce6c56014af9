/* Fixed-point formats and the few multiply helpers every core module uses.
 *
 * All multiplies in core/ go through these helpers (and quat.h) so that a
 * port can swap them for faster code that returns the same bits (config.h).
 * Signed right shifts are assumed arithmetic (true for gcc, clang,
 * avr-gcc and arm-none-eabi-gcc); the check below stops a build where not. */
#ifndef PITATTO_FIXED_H
#define PITATTO_FIXED_H

#include <stdint.h>
#include "config.h"

#if ((-1) >> 1) != -1
#error "pitatto core needs an arithmetic right shift of negative integers"
#endif

typedef int32_t q30_t; /* Q1.30: 1.0 = 2^30, range [-2, 2) */
typedef int16_t q14_t; /* Q1.14: 1.0 = 2^14, range [-2, 2) */

#define Q30_ONE ((q30_t)1 << 30)
#define Q14_ONE ((q14_t)16384)

/* The one primitive: signed 32 x 32 -> 64-bit product. */
#ifdef FIXED_PORT_MUL_32X32
int64_t fixed_mul_32x32(int32_t a, int32_t b);
#else
static inline int64_t fixed_mul_32x32(int32_t a, int32_t b)
{
    return (int64_t)a * (int64_t)b;
}
#endif

/* Signed 16 x 16 -> 32-bit product (one hardware multiply on most cores). */
#ifdef FIXED_PORT_MUL_16X16
int32_t fixed_mul_16x16(int16_t a, int16_t b);
#else
static inline int32_t fixed_mul_16x16(int16_t a, int16_t b)
{
    return (int32_t)a * (int32_t)b;
}
#endif

/* v / 2^shift rounded to nearest (halves toward +infinity); shift 1..62. */
static inline int64_t fixed_shr_round(int64_t v, unsigned shift)
{
    return (v + ((int64_t)1 << (shift - 1u))) >> shift;
}

/* The same for 32-bit values; the caller keeps v + 2^(shift-1) in int32. */
static inline int32_t fixed_shr_round32(int32_t v, unsigned shift)
{
    return (v + ((int32_t)1 << (shift - 1u))) >> shift;
}

/* Q30 product, rounded to nearest; the caller keeps |a * b| < 2. */
#ifdef FIXED_PORT_MUL_Q30
q30_t q30_mul(q30_t a, q30_t b);
#else
static inline q30_t q30_mul(q30_t a, q30_t b)
{
    return (q30_t)fixed_shr_round(fixed_mul_32x32(a, b), 30u);
}
#endif

/* Q30 -> Q14, rounded to nearest and clamped to [-32768, 32767]. */
static inline q14_t q30_to_q14(q30_t x)
{
    /* floor((x + 2^15) / 2^16) without overflow: the high half plus bit 15
     * (shifts by whole bytes, so 8-bit cores need no shift loop) */
    int32_t r = (x >> 16) + (int32_t)((uint16_t)x >> 15);
    if (r > INT16_MAX) {
        return INT16_MAX;
    }
    if (r < INT16_MIN) {
        return INT16_MIN;
    }
    return (q14_t)r;
}

#endif

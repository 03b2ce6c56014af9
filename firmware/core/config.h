/* Compile-time options for the Pitatto firmware core.
 *
 * Every option is commented out by default. A port enables one by defining
 * it here or on the compiler command line (-DFIXED_MUL_32X32=...). */
#ifndef PITATTO_CONFIG_H
#define PITATTO_CONFIG_H

/* Replace the 32 x 32 -> 64-bit signed multiply that every fixed-point
 * helper uses, e.g. with a hand-written AVR routine. The macro takes two
 * int32_t and yields an int64_t. */
/* #define FIXED_MUL_32X32(a, b) avr_mul_32x32((a), (b)) */

/* Likewise for the signed 16 x 16 -> 32-bit multiply. */
/* #define FIXED_MUL_16X16(a, b) avr_mul_16x16((a), (b)) */

#endif

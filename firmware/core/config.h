/* Compile-time options for the Pitatto firmware core.
 *
 * Every option is commented out by default. A port enables one by defining
 * it here or on the compiler command line (-DFIXED_PORT_MUL_Q30). Each
 * FIXED_PORT_* / QUAT_PORT_* option says: the port links its own function of
 * that name and signature (declared in fixed.h / quat.h) instead of the
 * portable C, and that function must return exactly the same bits. The host
 * tests check the portable C; a port's own test checks its replacement
 * against it (ports/avr: make -C firmware test-avr-fixed, under simavr). */
#ifndef PITATTO_CONFIG_H
#define PITATTO_CONFIG_H

/* int64_t fixed_mul_32x32(int32_t a, int32_t b): signed 32 x 32 -> 64. */
/* #define FIXED_PORT_MUL_32X32 */

/* int32_t fixed_mul_16x16(int16_t a, int16_t b): signed 16 x 16 -> 32. */
/* #define FIXED_PORT_MUL_16X16 */

/* q30_t q30_mul(q30_t a, q30_t b): the rounded Q30 product. */
/* #define FIXED_PORT_MUL_Q30 */

/* quat_mac_q29(), quat_unit_fix_q30(), quat_products_q30(),
 * quat_to_e123_q14() (quat.h). */
/* #define QUAT_PORT_MAC_Q29 */
/* #define QUAT_PORT_UNIT_FIX_Q30 */
/* #define QUAT_PORT_PRODUCTS_Q30 */
/* #define QUAT_PORT_TO_E123_Q14 */

/* tracker_step() (tracker.h): one whole step, on tracker_t's own layout. */
/* #define TRACKER_PORT_STEP */

#endif

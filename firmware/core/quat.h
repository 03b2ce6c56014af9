/* The heavy fixed-point steps of the tracker, on Euler-Rodrigues parameters
 * (a unit quaternion w x y z in Q1.30, Hamilton convention): the attitude
 * increment, and the rebuild of E123 from it.
 *
 * All are exact integer functions of their inputs, so a port can replace
 * the product kernels with its own code (config.h: QUAT_PORT_MAC_Q29,
 * QUAT_PORT_UNIT_FIX_Q30, QUAT_PORT_PRODUCTS_Q30, QUAT_PORT_TO_E123_Q14) as
 * long as it returns the same bits; ports/avr does, and its test compares
 * them on random inputs. */
#ifndef PITATTO_QUAT_H
#define PITATTO_QUAT_H

#include "fixed.h"

/* q <- q + q (x) d with d in Q29 (1.0 = 2^29): each component takes the
 * exact sum of its four products, rounded once to Q30. |q| <= 1.0001 and
 * |d_i| < 0.5 (the tracker's d is the small change of one sample). */
void quat_mac_q29(q30_t q[4], const int32_t d[4]);

/* (1 - |q|^2) / 2 in Q30, from the exact sum of the squares, rounded once:
 * the first-order correction that makes q unit (the tracker folds it into
 * its next step). |q| <= 1.0001. */
q30_t quat_unit_fix_q30(const q30_t q[4]);

/* The ten products E123 needs, each rounded once from the exact product:
 * p[0..3] = w^2 x^2 y^2 z^2 in Q30, p[4..9] = 2wx 2wy 2wz 2xy 2xz 2yz in Q30.
 * |q| <= 1.0001. */
void quat_products_q30(const q30_t q[4], q30_t p[10]);

/* e <- R(q), the rotation matrix of q, column-major (e1x e1y e1z e2x ...):
 * sums of the products above, scaled by 1 + 2 fix ~ 1 / |q|^2 (fix =
 * quat_unit_fix_q30(q)), so E is orthonormal to within its rounding even
 * while |q| is a few LSB off 1. */
void quat_to_e123_q30(const q30_t q[4], q30_t fix, q30_t e[9]);

/* The same matrix in Q1.14 for the wire, from q rounded to Q14 and 32-bit
 * products (within 1.5 LSB of rounding the Q30 matrix; no 64-bit step).
 * |q| <= 1.0001. */
void quat_to_e123_q14(const q30_t q[4], q14_t e[9]);

#endif

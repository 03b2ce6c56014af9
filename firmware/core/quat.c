/* Quaternion increment and E123 rebuild (see quat.h). */
#include "quat.h"

#ifndef QUAT_PORT_MAC_Q29
void quat_mac_q29(q30_t q[4], const int32_t d[4])
{
    const q30_t w = q[0], x = q[1], y = q[2], z = q[3];
    /* Hamilton product q (x) d, Q59 */
    int64_t sw = fixed_mul_32x32(w, d[0]) - fixed_mul_32x32(x, d[1]) - fixed_mul_32x32(y, d[2]) -
                 fixed_mul_32x32(z, d[3]);
    int64_t sx = fixed_mul_32x32(w, d[1]) + fixed_mul_32x32(x, d[0]) + fixed_mul_32x32(y, d[3]) -
                 fixed_mul_32x32(z, d[2]);
    int64_t sy = fixed_mul_32x32(w, d[2]) - fixed_mul_32x32(x, d[3]) + fixed_mul_32x32(y, d[0]) +
                 fixed_mul_32x32(z, d[1]);
    int64_t sz = fixed_mul_32x32(w, d[3]) + fixed_mul_32x32(x, d[2]) - fixed_mul_32x32(y, d[1]) +
                 fixed_mul_32x32(z, d[0]);
    q[0] = w + (q30_t)fixed_shr_round(sw, 29u);
    q[1] = x + (q30_t)fixed_shr_round(sx, 29u);
    q[2] = y + (q30_t)fixed_shr_round(sy, 29u);
    q[3] = z + (q30_t)fixed_shr_round(sz, 29u);
}
#endif

#ifndef QUAT_PORT_UNIT_FIX_Q30
q30_t quat_unit_fix_q30(const q30_t q[4])
{
    const int64_t n = fixed_mul_32x32(q[0], q[0]) + fixed_mul_32x32(q[1], q[1]) +
                      fixed_mul_32x32(q[2], q[2]) + fixed_mul_32x32(q[3], q[3]);
    /* (1 - n) / 2 = (2^60 - n_Q60) / 2^31 */
    return (q30_t)fixed_shr_round(((int64_t)1 << 60) - n, 31u);
}
#endif

#ifndef QUAT_PORT_PRODUCTS_Q30
static q30_t product(q30_t a, q30_t b, unsigned shift)
{
    return (q30_t)fixed_shr_round(fixed_mul_32x32(a, b), shift);
}

void quat_products_q30(const q30_t q[4], q30_t p[10])
{
    int i;
    for (i = 0; i < 4; i++) {
        p[i] = product(q[i], q[i], 30u);
    }
    p[4] = product(q[0], q[1], 29u);
    p[5] = product(q[0], q[2], 29u);
    p[6] = product(q[0], q[3], 29u);
    p[7] = product(q[1], q[2], 29u);
    p[8] = product(q[1], q[3], 29u);
    p[9] = product(q[2], q[3], 29u);
}
#endif

void quat_to_e123_q30(const q30_t q[4], q30_t fix, q30_t e[9])
{
    q30_t p[10];
    int32_t scale;
    int i;

    quat_products_q30(q, p);
    /* R(q) |q|^2 */
    e[0] = p[0] + p[1] - p[2] - p[3];
    e[1] = p[7] + p[6];
    e[2] = p[8] - p[5];
    e[3] = p[7] - p[6];
    e[4] = p[0] - p[1] + p[2] - p[3];
    e[5] = p[9] + p[4];
    e[6] = p[8] + p[5];
    e[7] = p[9] - p[4];
    e[8] = p[0] - p[1] - p[2] + p[3];
    /* e / n ~ e (1 + 2 fix): 2 fix is a few LSB, so the top 16 bits of e carry
     * the product (error below 2^-11 LSB). In Q16 (8 fix), clamped to 16 bits. */
    scale = fix > INT16_MAX / 8 ? INT16_MAX : fix < INT16_MIN / 8 ? INT16_MIN : 8 * fix;
    for (i = 0; i < 9; i++) {
        e[i] += (fixed_mul_16x16((int16_t)(e[i] >> 16), (int16_t)scale) + 0x8000) >> 16;
    }
}

#ifndef QUAT_PORT_TO_E123_Q14
/* x / 2^14 rounded, for |x| < 2^29: as (4 x + 2^15) / 2^16, a shift by two
 * whole bytes */
static q14_t round14(int32_t x)
{
    return q30_to_q14(x * 4);
}

void quat_to_e123_q14(const q30_t q[4], q14_t e[9])
{
    /* q in Q14: |q_i| <= 16385, every product and sum below 2^30 (Q28) */
    const int16_t w = q30_to_q14(q[0]), x = q30_to_q14(q[1]), y = q30_to_q14(q[2]), z = q30_to_q14(q[3]);
    const int32_t ww = fixed_mul_16x16(w, w), xx = fixed_mul_16x16(x, x);
    const int32_t yy = fixed_mul_16x16(y, y), zz = fixed_mul_16x16(z, z);
    const int32_t wx = fixed_mul_16x16(w, x), wy = fixed_mul_16x16(w, y), wz = fixed_mul_16x16(w, z);
    const int32_t xy = fixed_mul_16x16(x, y), xz = fixed_mul_16x16(x, z), yz = fixed_mul_16x16(y, z);
    e[0] = round14(ww + xx - yy - zz);
    e[1] = round14(2 * (xy + wz));
    e[2] = round14(2 * (xz - wy));
    e[3] = round14(2 * (xy - wz));
    e[4] = round14(ww - xx + yy - zz);
    e[5] = round14(2 * (yz + wx));
    e[6] = round14(2 * (xz + wy));
    e[7] = round14(2 * (yz - wx));
    e[8] = round14(ww - xx - yy + zz);
}
#endif

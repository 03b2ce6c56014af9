/* E123 tracker: the paper's Rodrigues update in fixed point.
 *
 * Derivation. Per sample the body turns by phi = rate * k (rad), theta = |phi|.
 * The paper rotates each axis e_i about r = E w_hat by theta:
 *   p' = (r.p) r + (p - (r.p) r) cos(theta) + (r x p) sin(theta).
 * With p = e_i: r.e_i = w_hat_i and r x e_i = E (w_hat x u_i), so all three
 * together are E <- E R, R = I + a [phi]x + b [phi]x^2 (body-frame Rodrigues),
 *   a = sin(theta) / theta,  b = (1 - cos(theta)) / theta^2.
 * Half-angle form, x = theta / 2, h = x^2 = theta^2 / 4:
 *   s = sin(x) / x              (the one sine per sample, a series in h),
 *   cos(x) = sqrt(1 - sin^2 x) = sqrt(1 - h s^2)   (the paper's cos from sin,
 *            by its binomial series: h s^2 = sin^2(x) <= 0.09),
 *   a = 2 sin(x) cos(x) / (2x) = s cos(x),   b = 2 sin^2(x) / (4 x^2) = s^2 / 2.
 * Neither theta nor 1/theta is needed: only theta^2 = phi.phi, so no square
 * root and no division per sample, and theta = 0 is not a special case.
 *
 * The rounding remainder of each axis' phi (below one Q30 LSB, 1e-9 rad) is
 * carried into the next sample, so a steady slow rate integrates without a
 * systematic drift from rounding the same way every sample.
 *
 * Then re-orthonormalise to first order (errors are ~1e-9 per sample):
 *   e1 <- e1 (3 - e1.e1)/2 - (e1.e2)/2 e2,  e2 likewise,  e3 = e1 x e2.
 *
 * Ranges: |phi_i| <= 0.35 rad per axis (tracker_init), so theta <= 0.61,
 * h <= 0.093, sin^2 x <= 0.09; the truncated series are below 1e-9 there. */
#include <stddef.h>

#include "tracker.h"

const tracker_settings_t tracker_default_settings = { 100u, 1000u };

#define PI_Q29 1686629713LL /* pi * 2^29 */

/* sin(x)/x = 1 - h/6 + h^2/120 - h^3/5040 + h^4/362880, h = x^2 */
static const q30_t sinc_q30[4] = { -178956971, 8947849, -213044, 2959 };
/* sqrt(1-u) = 1 - u/2 - u^2/8 - u^3/16 - 5u^4/128 - 7u^5/256 - 21u^6/1024 */
static const q30_t sqrt_q30[6] = { 536870912, 134217728, 67108864, 41943040, 29360128, 22020096 };

static q30_t sinc_half(q30_t h)
{
    q30_t acc = sinc_q30[3];
    acc = sinc_q30[2] + q30_mul(h, acc);
    acc = sinc_q30[1] + q30_mul(h, acc);
    acc = sinc_q30[0] + q30_mul(h, acc);
    return Q30_ONE + q30_mul(h, acc);
}

static q30_t sqrt_one_minus(q30_t u)
{
    q30_t acc = sqrt_q30[5];
    int i;
    for (i = 4; i >= 0; i--) {
        acc = sqrt_q30[i] + q30_mul(u, acc);
    }
    return Q30_ONE - q30_mul(u, acc);
}

/* round((a0 b0 + a1 b1 + a2 b2) / 2^30); the caller keeps the sum < 2 */
static q30_t dot3(q30_t a0, q30_t b0, q30_t a1, q30_t b1, q30_t a2, q30_t b2)
{
    int64_t acc = fixed_mul_32x32(a0, b0) + fixed_mul_32x32(a1, b1) + fixed_mul_32x32(a2, b2);
    return (q30_t)fixed_shr_round(acc, 30u);
}

/* round((a0 b0 - a1 b1) / 2^30) */
static q30_t cross2(q30_t a0, q30_t b0, q30_t a1, q30_t b1)
{
    return (q30_t)fixed_shr_round(fixed_mul_32x32(a0, b0) - fixed_mul_32x32(a1, b1), 30u);
}

static int32_t clamp_rate(int32_t r)
{
    if (r > TRACKER_RATE_Q8_MAX) {
        return TRACKER_RATE_Q8_MAX;
    }
    if (r < -TRACKER_RATE_Q8_MAX) {
        return -TRACKER_RATE_Q8_MAX;
    }
    return r;
}

int tracker_init(tracker_t *t, const tracker_settings_t *s)
{
    uint64_t num, den, q, rem;
    unsigned shift = 0u;

    if (t == NULL || s == NULL || s->rate_hz == 0u || s->gyro_fs_dps == 0u) {
        return -1;
    }
    /* full scale per sample = fs * pi / (180 * rate) rad; reject > 0.35 rad */
    if ((uint64_t)s->gyro_fs_dps * (uint64_t)PI_Q29 > 63u * (uint64_t)s->rate_hz * ((uint64_t)1 << 29)) {
        return -1;
    }
    /* Q30 rad per Q8 count = fs * pi * 2^30 / (180 * rate * 32768 * 256)
     *                      = (fs * PI_Q29) / (180 * rate * 2^22).
     * Long division to 31 significant bits: k_q / 2^k_shift, k_q in [2^30, 2^31). */
    num = (uint64_t)s->gyro_fs_dps * (uint64_t)PI_Q29;
    den = 180u * (uint64_t)s->rate_hz * ((uint64_t)1 << 22);
    q = num / den; /* <= 45 after the range check */
    rem = num % den;
    while (q < ((uint64_t)1 << 30)) {
        rem <<= 1;
        q <<= 1;
        if (rem >= den) {
            rem -= den;
            q |= 1u;
        }
        shift++;
    }
    if (2u * rem >= den) {
        q++; /* round the last bit */
    }
    if (q == ((uint64_t)1 << 31)) {
        q >>= 1;
        shift--;
    }
    t->k_q = (int32_t)q;
    t->k_shift = (uint8_t)shift;
    tracker_reset(t);
    return 0;
}

void tracker_reset(tracker_t *t)
{
    int i;
    for (i = 0; i < 9; i++) {
        t->e123_q30[i] = (i % 4 == 0) ? Q30_ONE : 0;
    }
    for (i = 0; i < 3; i++) {
        t->carry[i] = 0;
    }
}

/* phi of one axis, Q30 rad, with the remainder carried to the next sample */
static q30_t rotation_of(tracker_t *t, int axis, int32_t rate_q8)
{
    const int64_t half = (int64_t)1 << (t->k_shift - 1u);
    int64_t acc = fixed_mul_32x32(clamp_rate(rate_q8), t->k_q) + t->carry[axis] + half;
    /* acc = phi 2^k_shift + low, 0 <= low < 2^k_shift; carry = low - half */
    t->carry[axis] = (acc & (2 * half - 1)) - half;
    return (q30_t)(acc >> t->k_shift);
}

void tracker_update(tracker_t *t, const int32_t rate_q8[3])
{
    q30_t *e = t->e123_q30;
    q30_t px, py, pz, h, s, s2, c, a, b;
    q30_t ax, ay, az, bx, by, bz, bxx, byy, bzz, bxy, bxz, byz, bt2;
    q30_t m[9]; /* M = a [phi]x + b [phi]x^2, row-major; R = I + M */
    q30_t e1[3], e2[3];
    q30_t n1, n2, d;
    int i;

    /* rotation vector of this sample */
    px = rotation_of(t, 0, rate_q8[0]);
    py = rotation_of(t, 1, rate_q8[1]);
    pz = rotation_of(t, 2, rate_q8[2]);

    /* the one sine: s = sin(x)/x, then cos(x) from it, a and b */
    h = (dot3(px, px, py, py, pz, pz) + 2) >> 2;
    s = sinc_half(h);
    s2 = q30_mul(s, s);
    c = sqrt_one_minus(q30_mul(h, s2));
    a = q30_mul(s, c);
    b = s2 >> 1;

    /* body-frame Rodrigues increment M */
    ax = q30_mul(a, px);
    ay = q30_mul(a, py);
    az = q30_mul(a, pz);
    bx = q30_mul(b, px);
    by = q30_mul(b, py);
    bz = q30_mul(b, pz);
    bxx = q30_mul(bx, px);
    byy = q30_mul(by, py);
    bzz = q30_mul(bz, pz);
    bxy = q30_mul(bx, py);
    bxz = q30_mul(bx, pz);
    byz = q30_mul(by, pz);
    bt2 = bxx + byy + bzz; /* b theta^2 */
    m[0] = bxx - bt2;
    m[1] = bxy - az;
    m[2] = bxz + ay;
    m[3] = bxy + az;
    m[4] = byy - bt2;
    m[5] = byz - ax;
    m[6] = bxz - ay;
    m[7] = byz + ax;
    m[8] = bzz - bt2;

    /* rotate e1 and e2: E <- E (I + M); e3 is rebuilt below */
    for (i = 0; i < 3; i++) {
        e1[i] = e[i] + dot3(e[i], m[0], e[3 + i], m[3], e[6 + i], m[6]);
        e2[i] = e[3 + i] + dot3(e[i], m[1], e[3 + i], m[4], e[6 + i], m[7]);
    }

    /* re-orthonormalise: unit length and half the cross term from each */
    n1 = dot3(e1[0], e1[0], e1[1], e1[1], e1[2], e1[2]);
    n2 = dot3(e2[0], e2[0], e2[1], e2[1], e2[2], e2[2]);
    d = dot3(e1[0], e2[0], e1[1], e2[1], e1[2], e2[2]);
    for (i = 0; i < 3; i++) {
        e[i] = e1[i] + (q30_t)fixed_shr_round(
                           fixed_mul_32x32(e1[i], Q30_ONE - n1) - fixed_mul_32x32(e2[i], d), 31u);
        e[3 + i] = e2[i] + (q30_t)fixed_shr_round(
                               fixed_mul_32x32(e2[i], Q30_ONE - n2) - fixed_mul_32x32(e1[i], d), 31u);
    }

    /* e3 = e1 x e2 */
    e[6] = cross2(e[1], e[5], e[2], e[4]);
    e[7] = cross2(e[2], e[3], e[0], e[5]);
    e[8] = cross2(e[0], e[4], e[1], e[3]);
}

void tracker_get_e123_q14(const tracker_t *t, q14_t out[9])
{
    int i;
    for (i = 0; i < 9; i++) {
        out[i] = q30_to_q14(t->e123_q30[i]);
    }
}

/* floor(sqrt(v)) for v < 2^62 */
static uint32_t isqrt64(uint64_t v)
{
    uint64_t root = 0u;
    uint64_t bit = (uint64_t)1 << 62;
    while (bit > v) {
        bit >>= 2;
    }
    while (bit != 0u) {
        if (v >= root + bit) {
            v -= root + bit;
            root = (root >> 1) + bit;
        } else {
            root >>= 1;
        }
        bit >>= 2;
    }
    return (uint32_t)root;
}

/* Shepperd's method: take the largest of 4w^2, 4x^2, 4y^2, 4z^2 (>= 1) by its
 * square root, the other three from the off-diagonal sums and differences.
 * Runs in compact mode only; the one division is per call, not per term. */
void tracker_get_quat_q14(const tracker_t *t, q14_t out[4])
{
    const q30_t *e = t->e123_q30;
    /* R(row i, col j) = e[3j + i] */
    const int64_t r00 = e[0], r11 = e[4], r22 = e[8];
    int64_t sq[4]; /* w^2 x^2 y^2 z^2, Q30 */
    q30_t q[4], diff[4] = { 0, 0, 0, 0 }, inv_2c, c;
    int m = 0, i;

    sq[0] = ((int64_t)Q30_ONE + r00 + r11 + r22) >> 2;
    sq[1] = ((int64_t)Q30_ONE + r00 - r11 - r22) >> 2;
    sq[2] = ((int64_t)Q30_ONE - r00 + r11 - r22) >> 2;
    sq[3] = ((int64_t)Q30_ONE - r00 - r11 + r22) >> 2;
    for (i = 1; i < 4; i++) {
        if (sq[i] > sq[m]) {
            m = i;
        }
    }
    c = (q30_t)isqrt64((uint64_t)sq[m] << 30); /* in [0.5, 1] */

    /* halved 4*(pair products), pair = (m, i); Q30 */
    switch (m) {
    case 0: /* w */
        diff[1] = (e[5] >> 1) - (e[7] >> 1); /* 4wx = R21 - R12 */
        diff[2] = (e[6] >> 1) - (e[2] >> 1); /* 4wy = R02 - R20 */
        diff[3] = (e[1] >> 1) - (e[3] >> 1); /* 4wz = R10 - R01 */
        break;
    case 1: /* x */
        diff[0] = (e[5] >> 1) - (e[7] >> 1); /* 4wx */
        diff[2] = (e[1] >> 1) + (e[3] >> 1); /* 4xy = R10 + R01 */
        diff[3] = (e[6] >> 1) + (e[2] >> 1); /* 4xz = R02 + R20 */
        break;
    case 2: /* y */
        diff[0] = (e[6] >> 1) - (e[2] >> 1); /* 4wy */
        diff[1] = (e[1] >> 1) + (e[3] >> 1); /* 4xy */
        diff[3] = (e[5] >> 1) + (e[7] >> 1); /* 4yz = R21 + R12 */
        break;
    default: /* z */
        diff[0] = (e[1] >> 1) - (e[3] >> 1); /* 4wz */
        diff[1] = (e[6] >> 1) + (e[2] >> 1); /* 4xz */
        diff[2] = (e[5] >> 1) + (e[7] >> 1); /* 4yz */
        break;
    }
    /* other = 4 (c other) / (4 c) = diff / (2 c) */
    inv_2c = (q30_t)((((uint64_t)1 << 59) + ((uint64_t)c >> 1)) / (uint64_t)c);
    for (i = 0; i < 4; i++) {
        q[i] = (i == m) ? c : q30_mul(diff[i], inv_2c);
    }
    if (q[0] < 0) {
        for (i = 0; i < 4; i++) {
            q[i] = -q[i];
        }
    }
    for (i = 0; i < 4; i++) {
        out[i] = q30_to_q14(q[i]);
    }
}

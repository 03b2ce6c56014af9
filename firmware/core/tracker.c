/* E123 tracker: the paper's Rodrigues update in fixed point.
 *
 * Derivation. Per sample the body turns by phi = rate * k (rad), theta = |phi|.
 * The paper rotates each axis e_i about r = E w_hat by theta:
 *   p' = (r.p) r + (p - (r.p) r) cos(theta) + (r x p) sin(theta),
 * which for all three axes together is E <- E R(phi), R the body-frame
 * rotation. The same rotation, written with its Euler-Rodrigues parameters
 * (half angle x = theta / 2), is the unit quaternion
 *   dq = (cos x, (sin(x) / x) phi / 2),   and   q <- q (x) dq,   E = R(q).
 * Only x^2 = (phi / 2).(phi / 2) is needed, so no square root, no division,
 * and theta = 0 is not a special case; cos x and sin(x)/x are short series
 * in x^2 with as many terms as this x needs (1 to 4, thresholds below).
 *
 * Why a quaternion under E123, measured on an ATmega328P: rotating e1 e2 by
 * E (I + M) and rebuilding e3 = e1 x e2 costs 24 full 32 x 32 products per
 * sample plus 10 to build M; the quaternion step costs 16 products (8 with
 * the Howell-Lafon form, ports/avr) with one small operand, and E = R(q) is
 * only needed when someone reads it (the wire's Q14 copy costs twelve
 * 16 x 16 products). E is rebuilt from q, so its rounding never accumulates,
 * and E is orthonormal to the rounding of q.
 *
 * Fixed point. d = dq - 1 is formed in Q29 (a small operand: three bytes up
 * to about 180 dps) as phi / 2 scaled by sin(x) / x, the sinc folded into the
 * scale k (one product instead of three), each axis' rounding remainder
 * carried to the next sample, and likewise for w = cos x - 1: a slow steady
 * rate integrates without drift from rounding the same way every sample, and
 * the turn so far is exact to half a Q29 LSB (1e-9 rad). x^2 only feeds the
 * second-order terms, so it comes from the rates rounded to whole counts
 * (16 x 16 squares): at most 1/2 count off, 2e-9 of the full-scale angle.
 * q is kept unit to first order by folding (1 - |q|^2) / 2 into w, measured
 * every TRACKER_UNIT_EVERY samples (tracker.h: often enough by a wide margin).
 *
 * Ranges: |phi_i| <= 0.35 rad per axis (tracker_init), so x <= 0.303,
 * x^2 <= 0.092; each dropped series term is below 2^-33. */
#include <stddef.h>

#include "quat.h"
#include "tracker.h"

const tracker_settings_t tracker_default_settings = { 100u, 1000u };

#define PI_Q29 1686629713LL          /* pi * 2^29 */
#define PI_Q45 110534964875444ULL     /* pi * 2^45 */
#define D_SHIFT 27u                   /* d_i (Q29) = (rate k + rem) >> 27 */
#define D_REM_MASK 0x07FFFFFFu
#define D_REM_HALF 0x04000000u        /* half an LSB of d: rounding to nearest */
#define W_REM_HALF 1u                 /* the same for w, Q30 -> Q29 */

/* 1 - cos(x) = x2/2 - x2^2/24 + x2^3/720 - x2^4/40320 (x2 = x^2) */
const q30_t tracker_versine_q30[4] = { 536870912, 44739243, 1491308, 26631 };
/* 1 - sin(x)/x = x2/6 - x2^2/120 + x2^3/5040 - x2^4/362880 */
const q30_t tracker_sinc_deficit_q30[4] = { 178956971, 8947849, 213044, 2959 };
/* Largest x2 (Q30) for which 1, 2, 3 terms leave an error below 2^-33; for the
 * sinc the error is weighted by x, since it scales phi. */
const q30_t tracker_versine_upto_q30[3] = { 56755, 4699093, 49978421 };
const q30_t tracker_sinc_upto_q30[3] = { 774419, 17801407, 114511595 };

#ifndef TRACKER_PORT_STEP
/* x2 (c0 - x2 (c1 - x2 (c2 - ...))) with the terms x2 needs */
static q30_t series(q30_t x2, const q30_t c[4], const q30_t upto[3])
{
    int n = 0;
    q30_t acc;
    while (n < 3 && x2 > upto[n]) {
        n++;
    }
    acc = c[n];
    while (n-- > 0) {
        acc = c[n] - q30_mul(x2, acc);
    }
    return q30_mul(x2, acc);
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
#endif

int tracker_init(tracker_t *t, const tracker_settings_t *s)
{
    uint64_t den;

    if (t == NULL || s == NULL || s->rate_hz == 0u || s->gyro_fs_dps == 0u) {
        return -1;
    }
    /* full scale per sample = fs * pi / (180 * rate) rad; reject > 0.35 rad */
    if ((uint64_t)s->gyro_fs_dps * (uint64_t)PI_Q29 > 63u * (uint64_t)s->rate_hz * ((uint64_t)1 << 29)) {
        return -1;
    }
    /* the half angle of rate_q8 is rate_q8 c / 2^24 rad, c = fs * pi / (180 *
     * rate) <= 0.35 the full-scale angle; in Q29 rate_q8 k / 2^27 with k = c 2^32,
     * below 2^31 */
    den = 180u * (uint64_t)s->rate_hz << 13;
    t->step_k = (int32_t)(((uint64_t)s->gyro_fs_dps * PI_Q45 + den / 2u) / den);
    t->step_k2 = (int32_t)fixed_shr_round(fixed_mul_32x32(t->step_k, t->step_k), 32u);
    tracker_reset(t);
    return 0;
}

void tracker_reset(tracker_t *t)
{
    int i;
    t->quat_q30[0] = Q30_ONE;
    for (i = 1; i < 4; i++) {
        t->quat_q30[i] = 0;
    }
    t->rem[0] = W_REM_HALF;
    for (i = 1; i < 4; i++) {
        t->rem[i] = D_REM_HALF;
    }
    t->unit_fix_q30 = 0;
    t->steps = 0;
    tracker_refresh(t);
}

void tracker_refresh(tracker_t *t)
{
    quat_to_e123_q30(t->quat_q30, quat_unit_fix_q30(t->quat_q30), t->e123_q30);
}

void tracker_update(tracker_t *t, const int32_t rate_q8[3])
{
    tracker_step(t, rate_q8);
    tracker_refresh(t);
}

#ifndef TRACKER_PORT_STEP
/* The step's arithmetic before the quaternion product: d = dq - 1 in Q29 from
 * the rates, with the unit fix on w and every remainder carried in rem. */
static void delta(const int32_t rate_q8[3], int32_t k, int32_t k2, q30_t unit_fix, uint32_t rem[4], int32_t d[4])
{
    int32_t r[3];
    uint32_t c2 = 0u;
    q30_t x2, versine, sinc_deficit, w;
    int32_t ks;
    int i;

    for (i = 0; i < 3; i++) {
        int32_t c;
        r[i] = clamp_rate(rate_q8[i]);
        c = (r[i] + 128) >> 8; /* whole counts, |c| <= 32768 */
        c = c < 0 ? -c : c;
        c2 += (uint32_t)c * (uint32_t)c;
    }
    /* x^2 = |phi / 2|^2 in Q30 = c2 (256 k / 2^56)^2 2^30 = (c2 / 2) k2 / 2^33,
     * with c2 / 2 < 2^31 and k2 = k^2 / 2^32 */
    x2 = (q30_t)fixed_shr_round(fixed_mul_32x32((int32_t)(c2 >> 1), k2), 33u);
    /* 1 - cos x; one term is x2 / 2, exactly q30_mul(x2, 1/2) without the product */
    versine = x2 <= tracker_versine_upto_q30[0] ? fixed_shr_round32(x2, 1u)
                                                 : series(x2, tracker_versine_q30, tracker_versine_upto_q30);
    sinc_deficit = series(x2, tracker_sinc_deficit_q30, tracker_sinc_upto_q30);

    /* d = dq - 1 in Q29: ((sin(x) / x) phi / 2, cos x - 1 with the unit fix),
     * the sinc folded into the scale, each remainder carried */
    ks = k - q30_mul(sinc_deficit, k);
    for (i = 0; i < 3; i++) {
        const int64_t sum = fixed_mul_32x32(r[i], ks) + (int64_t)rem[1 + i];
        rem[1 + i] = (uint32_t)sum & D_REM_MASK;
        d[1 + i] = (int32_t)(sum >> D_SHIFT);
    }
    w = unit_fix - versine + (int32_t)rem[0];
    rem[0] = (uint32_t)w & 1u;
    d[0] = w >> 1;
}

/* (ports/avr/fixed.S has the same in assembly) */
void tracker_step(tracker_t *t, const int32_t rate_q8[3])
{
    int32_t d[4];
    delta(rate_q8, t->step_k, t->step_k2, t->unit_fix_q30, t->rem, d);
    quat_mac_q29(t->quat_q30, d);
    /* keep q unit to first order: measure every TRACKER_UNIT_EVERY steps, fold
     * the correction into the next */
    t->unit_fix_q30 = 0;
    if (++t->steps >= TRACKER_UNIT_EVERY) {
        t->steps = 0;
        t->unit_fix_q30 = quat_unit_fix_q30(t->quat_q30);
    }
}
#endif

void tracker_get_e123_q14(const tracker_t *t, q14_t out[9])
{
    quat_to_e123_q14(t->quat_q30, out);
}

void tracker_get_quat_q14(const tracker_t *t, q14_t out[4])
{
    /* q and -q are the same rotation: send the one with w >= 0 */
    const int flip = t->quat_q30[0] < 0;
    int i;
    for (i = 0; i < 4; i++) {
        out[i] = q30_to_q14(flip ? -t->quat_q30[i] : t->quat_q30[i]);
    }
}

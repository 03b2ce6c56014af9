/* rng.c: PCG32 (O'Neill, pcg-random.org: XSH RR 64/32) and the few distributions the simulator needs. */
#include "rng.h"

#include <math.h>

void rng_seed(rng_t *r, const uint64_t seed, const uint64_t stream)
{
    r->state = 0u;
    r->inc = (stream << 1) | 1u;
    (void)rng_next_u32(r);
    r->state += seed;
    (void)rng_next_u32(r);
}

uint32_t rng_next_u32(rng_t *r)
{
    const uint64_t old = r->state;
    r->state = old * 6364136223846793005ull + r->inc;
    const uint32_t xorshifted = (uint32_t)(((old >> 18) ^ old) >> 27);
    const uint32_t rot = (uint32_t)(old >> 59);
    return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
}

double rng_uniform(rng_t *r)
{
    const uint64_t hi = (uint64_t)(rng_next_u32(r) >> 5);  /* 27 bits */
    const uint64_t lo = (uint64_t)(rng_next_u32(r) >> 6);  /* 26 bits */
    return (double)((hi << 26) | lo) * (1.0 / 9007199254740992.0);
}

double rng_uniform_pm(rng_t *r, const double half_width)
{
    return (2.0 * rng_uniform(r) - 1.0) * half_width;
}

double rng_gauss(rng_t *r)
{
    /* Box-Muller, one value per call (no cached second value, so the state is just the generator). */
    const double u1 = 1.0 - rng_uniform(r);  /* (0, 1]: log stays finite */
    const double u2 = rng_uniform(r);
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}

/* rng.h: deterministic pseudo-random numbers for the virtual sensor (PCG32).
 *
 * One generator per purpose (motion variability, sensor noise, radio drops), each seeded from the
 * same --seed on its own stream, so changing how one draws numbers never shifts the others.
 */
#ifndef PITATTO_HOST_RNG_H
#define PITATTO_HOST_RNG_H

#include <stdint.h>

/* Generator state: owned by the caller, private. */
typedef struct {
    uint64_t state;
    uint64_t inc;
} rng_t;

/* Stream numbers used by the host port. */
#define RNG_STREAM_MOTION 1u
#define RNG_STREAM_SENSOR 2u
#define RNG_STREAM_DROP   3u

void     rng_seed(rng_t *r, uint64_t seed, uint64_t stream);
uint32_t rng_next_u32(rng_t *r);
double   rng_uniform(rng_t *r);                          /* [0, 1), 53 bits */
double   rng_uniform_pm(rng_t *r, double half_width);    /* [-half_width, +half_width) */
double   rng_gauss(rng_t *r);                            /* standard normal (Box-Muller) */

#endif

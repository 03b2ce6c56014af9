#include "gait.h"

#include <math.h>

#define PI 3.14159265358979323846
#define MAX_SEGMENTS 64

typedef enum { STAND, STRIDE, TURN } kind_t;

typedef struct {
    kind_t kind;
    double start_s, len_s;
    double swing_rad_s; /* stride: sagittal peak in swing */
    double twist_rad_s; /* stride: twist peak in swing */
} segment_t;

static segment_t seg[MAX_SEGMENTS];
static int nseg;
static uint32_t rng_state;

static uint32_t next(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 17;
    rng_state ^= rng_state << 5;
    return rng_state;
}

double gait_uniform(void)
{
    return (next() >> 8) / 16777216.0;
}

static double gauss(void)
{
    double u = gait_uniform() + 1e-12, v = gait_uniform();
    return sqrt(-2.0 * log(u)) * cos(2.0 * PI * v);
}

static double add(kind_t kind, double start, double len)
{
    segment_t *s = &seg[nseg++];
    s->kind = kind;
    s->start_s = start;
    s->len_s = len;
    s->swing_rad_s = 3.5 + 2.0 * gait_uniform();
    s->twist_rad_s = 0.3 + 0.5 * gait_uniform();
    return start + len;
}

static double walk(double t, int strides)
{
    int i;
    for (i = 0; i < strides; i++) {
        t = add(STRIDE, t, 0.95 + 0.15 * gait_uniform());
    }
    return t;
}

void gait_init(uint32_t seed)
{
    double t = 0.0;
    rng_state = seed != 0 ? seed : 1u;
    nseg = 0;
    t = add(STAND, t, 3.0);
    t = walk(t, 16);
    t = add(STAND, t, 2.0);
    t = add(TURN, t, 2.5);
    t = add(STAND, t, 1.5);
    t = walk(t, 18);
    t = add(TURN, t, 2.5);
    t = walk(t, 9);
    add(STAND, t, GAIT_DURATION_S + 1.0 - t);
}

static double sin2(double x)
{
    double s = sin(x);
    return s * s;
}

void gait_rate(double t, double w[3])
{
    int i;
    w[0] = w[1] = w[2] = 0.0;
    for (i = 0; i < nseg; i++) {
        const segment_t *s = &seg[i];
        double p;
        if (t < s->start_s || t >= s->start_s + s->len_s) {
            continue;
        }
        p = (t - s->start_s) / s->len_s;
        switch (s->kind) {
        case STAND: /* a little postural sway */
            w[1] = 0.01 * sin(2.0 * PI * 0.3 * t);
            w[2] = 0.015 * sin(2.0 * PI * 0.2 * t + 1.0);
            break;
        case TURN: /* 180 deg about the shank axis */
            w[0] = 2.0 * PI / s->len_s * sin2(PI * p);
            break;
        case STRIDE:
            if (p < 0.6) { /* stance: the shank rolls forward over the foot */
                w[2] = -s->swing_rad_s * (0.4 / 0.6) * sin2(PI * p / 0.6);
            } else { /* swing, with a twist out and back */
                w[2] = s->swing_rad_s * sin2(PI * (p - 0.6) / 0.4);
                w[0] = s->twist_rad_s * sin(2.0 * PI * (p - 0.6) / 0.4);
            }
            w[1] = 0.4 * sin(2.0 * PI * p);
            break;
        }
        return;
    }
}

static int16_t clamp16(double v)
{
    double r = floor(v + 0.5);
    if (r > 32767.0) {
        return 32767;
    }
    if (r < -32768.0) {
        return -32768;
    }
    return (int16_t)r;
}

void gait_counts(double t, const int16_t bias[3], double noise_dps, int16_t gyro[3], int16_t accel[3])
{
    const double counts_per_rad_s = 32768.0 / (GAIT_GYRO_FS_DPS * PI / 180.0);
    const double counts_per_g = 32768.0 / GAIT_ACCEL_FS_G;
    double w[3];
    int i;
    gait_rate(t, w);
    for (i = 0; i < 3; i++) {
        gyro[i] = clamp16(w[i] * counts_per_rad_s + bias[i] + noise_dps * 32768.0 / GAIT_GYRO_FS_DPS * gauss());
    }
    /* gravity on +x; during motion the swing adds a centripetal-like term */
    accel[0] = clamp16(counts_per_g * (1.0 + 0.05 * w[2] * w[2]) + 10.0 * gauss());
    accel[1] = clamp16(counts_per_g * 0.1 * w[2] + 10.0 * gauss());
    accel[2] = clamp16(counts_per_g * 0.05 * w[0] + 10.0 * gauss());
}

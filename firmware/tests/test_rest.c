/* Rest detection and gyro-bias estimate: a table of motions. */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "gait.h"
#include "../core/rest.h"

#define PI 3.14159265358979323846
#define COUNTS_PER_DPS (32768.0 / 1000.0) /* default 1000 dps */
#define COUNTS_PER_G (32768.0 / 8.0)      /* default 8 g */

typedef enum { END = 0, STILL, ROTATE, GYRO_BUZZ, ACCEL_BUZZ, WALK } motion_t;

typedef struct {
    motion_t kind;
    int samples;
    double amp;     /* ROTATE: dps about z; GYRO_BUZZ: dps; ACCEL_BUZZ: g */
    double freq_hz; /* buzz frequency */
    int16_t bias[3];
} phase_t;

typedef struct {
    uint16_t rate_hz;
    double noise_dps; /* gyro white noise, rms */
    phase_t phase[4];
    int want_resting, want_calibrated;
    int check_bias; /* compare with the last phase's bias */
    double bias_tol_counts;
    const char *why;
} rest_case_t;

#define B1 { 31, -18, 9 }
#define B2 { -60, 44, -25 }
#define B0 { 0, 0, 0 }

static const rest_case_t cases[] = {
    { 100, 0.05, { { STILL, 300, 0, 0, B1 } }, 1, 1, 1, 0.5,
      "still for 3 s with a 1 dps bias: resting, calibrated, bias within 0.5 count" },
    { 100, 0.0, { { STILL, 300, 0, 0, B0 } }, 1, 1, 1, 0.0, "still with no bias and no noise: the bias is exactly 0" },
    { 100, 0.2, { { STILL, 1200, 0, 0, B1 } }, 1, 1, 1, 0.6,
      "a long rest averages many blocks: 0.2 dps noise leaves under 0.6 count of bias error (one block: ~0.8 rms)" },
    { 100, 0.0, { { STILL, 300, 0, 0, { -100, 50, 7 } } }, 1, 1, 1, 0.0,
      "a 3.4 dps raw bias (uncalibrated MPU-6050) is still under the still-rate threshold, and exact" },
    { 100, 0.05, { { STILL, 500, 0, 0, { 262, 0, 0 } } }, 0, 0, 0, 0,
      "an 8 dps raw bias exceeds the still-rate threshold: never taken as rest (documented limit)" },
    { 100, 0.05, { { ROTATE, 500, 30.0, 0, B1 } }, 0, 0, 0, 0,
      "a steady 30 dps turn is not rest, though every axis is constant" },
    { 100, 0.05, { { ROTATE, 500, 6.0, 0, B0 } }, 0, 0, 0, 0, "a steady 6 dps turn, just over the threshold, is not rest" },
    { 100, 0.05, { { GYRO_BUZZ, 500, 5.0, 12.0, B1 } }, 0, 0, 0, 0,
      "gyro vibration of 5 dps at 12 Hz around a still mean is not rest" },
    { 100, 0.05, { { ACCEL_BUZZ, 500, 0.2, 25.0, B1 } }, 0, 0, 0, 0,
      "accelerometer vibration of 0.2 g (a buzzing phone) with a quiet gyro is not rest" },
    { 100, 0.05, { { WALK, 1000, 0, 0, B1 } }, 0, 0, 0, 0, "10 s of walking never looks like rest" },
    { 100, 0.0, { { STILL, 74, 0, 0, B1 } }, 0, 0, 0, 0, "74 quiet samples: 10 ms short of quiet_ms (750 ms)" },
    { 100, 0.0, { { STILL, 75, 0, 0, B1 } }, 1, 0, 0, 0, "75 quiet samples: resting now, no block averaged yet" },
    { 100, 0.0, { { STILL, 75 + 62, 0, 0, B1 } }, 1, 0, 0, 0, "one sample short of the first full 64-sample block" },
    { 100, 0.0, { { STILL, 75 + 63, 0, 0, B1 } }, 1, 1, 1, 0.0, "the first full block calibrates the bias" },
    { 200, 0.0, { { STILL, 149, 0, 0, B1 } }, 0, 0, 0, 0, "at 200 Hz quiet_ms is 150 samples: 149 is not enough" },
    { 200, 0.0, { { STILL, 150 + 126, 0, 0, B1 } }, 1, 0, 0, 0, "at 200 Hz the block is 128 samples: one short" },
    { 200, 0.0, { { STILL, 150 + 127, 0, 0, B1 } }, 1, 1, 1, 0.0, "at 200 Hz the 128-sample block calibrates" },
    { 100, 0.05, { { STILL, 300, 0, 0, B1 }, { ROTATE, 100, 30.0, 0, B1 } }, 0, 1, 1, 0.5,
      "motion ends the rest at once but keeps the bias estimated during it" },
    { 100, 0.05, { { STILL, 300, 0, 0, B1 }, { WALK, 500, 0, 0, B1 }, { STILL, 300, 0, 0, B2 } }, 1, 1, 1, 0.5,
      "a later rest re-estimates a bias that drifted during the walk" },
    { 100, 0.05, { { STILL, 300, 0, 0, B1 }, { STILL, 200, 0, 0, B2 } }, 1, 1, 1, 0.5,
      "a sudden 3 dps bias step ends the rest; the rest that follows replaces the estimate" },
    { 100, 0.05, { { WALK, 400, 0, 0, B1 }, { STILL, 200, 0, 0, B1 }, { WALK, 300, 0, 0, B1 } }, 0, 1, 1, 0.5,
      "a 2 s pause between walks is enough to calibrate" },
};

static uint32_t noise_state = 99u;

static double gauss(void)
{
    double u, v;
    noise_state = noise_state * 1664525u + 1013904223u;
    u = ((noise_state >> 8) + 1.0) / 16777217.0;
    noise_state = noise_state * 1664525u + 1013904223u;
    v = (noise_state >> 8) / 16777216.0;
    return sqrt(-2.0 * log(u)) * cos(2.0 * PI * v);
}

static int16_t q(double v)
{
    double r = floor(v + 0.5);
    return (int16_t)(r > 32767 ? 32767 : (r < -32768 ? -32768 : r));
}

/* One sample of a phase at sample index i of the phase. */
static void sample(const phase_t *p, int i, uint16_t rate_hz, double noise_dps, int16_t g[3], int16_t a[3])
{
    double t = (double)i / rate_hz;
    double w[3] = { 0, 0, 0 }, acc[3] = { 1.0, 0.0, 0.0 }; /* g on +x (shank up) */
    int k;
    switch (p->kind) {
    case ROTATE:
        w[2] = p->amp;
        break;
    case GYRO_BUZZ:
        w[0] = p->amp * sin(2 * PI * p->freq_hz * t);
        w[1] = p->amp * cos(2 * PI * p->freq_hz * t);
        break;
    case ACCEL_BUZZ:
        acc[1] += p->amp * sin(2 * PI * p->freq_hz * t);
        break;
    case WALK: {
        int16_t zero[3] = { 0, 0, 0 }, gc[3], ac[3];
        gait_counts(3.0 + t, zero, 0.0, gc, ac); /* the gait's first walking bout */
        for (k = 0; k < 3; k++) {
            w[k] = gc[k] / COUNTS_PER_DPS;
            acc[k] = ac[k] / COUNTS_PER_G;
        }
        break;
    }
    default:
        break;
    }
    for (k = 0; k < 3; k++) {
        g[k] = q(w[k] * COUNTS_PER_DPS + p->bias[k] + noise_dps * COUNTS_PER_DPS * gauss());
        a[k] = q(acc[k] * COUNTS_PER_G + (noise_dps > 0 ? 8.0 * gauss() : 0.0));
    }
}

int main(void)
{
    size_t c;
    gait_init(3u);
    for (c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        const rest_case_t *rc = &cases[c];
        rest_settings_t s = rest_default_settings;
        rest_t r;
        int32_t bias[3];
        int p, i, k, ok;
        const phase_t *last = &rc->phase[0];
        double worst = 0.0;
        s.rate_hz = rc->rate_hz;
        rest_init(&r, &s);
        for (p = 0; p < 4 && rc->phase[p].kind != END; p++) {
            last = &rc->phase[p];
            for (i = 0; i < rc->phase[p].samples; i++) {
                int16_t g[3], a[3];
                sample(&rc->phase[p], i, rc->rate_hz, rc->noise_dps, g, a);
                rest_update(&r, g, a);
            }
        }
        rest_get_bias_q8(&r, bias);
        ok = (rest_is_resting(&r) != 0) == rc->want_resting && (rest_is_calibrated(&r) != 0) == rc->want_calibrated;
        if (rc->check_bias) {
            for (k = 0; k < 3; k++) {
                worst = fmax(worst, fabs(bias[k] / 256.0 - last->bias[k]));
            }
            ok = ok && worst <= rc->bias_tol_counts;
        }
        check(ok, rc->why, "resting %d (want %d), calibrated %d (want %d), bias %.3f %.3f %.3f counts (err %.3f)",
              rest_is_resting(&r), rc->want_resting, rest_is_calibrated(&r), rc->want_calibrated, bias[0] / 256.0,
              bias[1] / 256.0, bias[2] / 256.0, worst);
    }
    {
        rest_t r;
        int32_t bias[3];
        rest_init(&r, &rest_default_settings);
        rest_get_bias_q8(&r, bias);
        check(!rest_is_resting(&r) && !rest_is_calibrated(&r) && bias[0] == 0 && bias[1] == 0 && bias[2] == 0,
              "a fresh detector is neither resting nor calibrated, bias 0", "%d %d", rest_is_resting(&r),
              rest_is_calibrated(&r));
    }
    return check_finish("rest");
}

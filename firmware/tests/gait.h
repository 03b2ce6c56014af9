/* Deterministic walking-like test motion for the tracker and device tests:
 * stand, walk (sagittal swing peaking 3.5-5.5 rad/s at ~1 Hz, twist during
 * swing, frontal sway), stand, turn 180 deg about the shank axis, walk again,
 * turn, walk, stand: 60 s. Rates are body rates in sensor axes (x along the
 * shank, up; y forward; z lateral, the sagittal axis). */
#ifndef PITATTO_TEST_GAIT_H
#define PITATTO_TEST_GAIT_H

#include <stdint.h>

#define GAIT_DURATION_S 60.0
#define GAIT_GYRO_FS_DPS 1000.0
#define GAIT_ACCEL_FS_G 8.0

/* Build the stride table from a seed. */
void gait_init(uint32_t seed);
/* True body rate at t, rad/s. */
void gait_rate(double t_s, double w_rad_s[3]);
/* Quantised sensor counts at t: rate + bias_counts + white noise
 * (noise_dps rms), accel = gravity on +x plus a gait swing, clamped to int16. */
void gait_counts(double t_s, const int16_t bias_counts[3], double noise_dps, int16_t gyro[3],
                   int16_t accel[3]);
/* Uniform in [0, 1) from the signal's own generator (noise). */
double gait_uniform(void);

#endif

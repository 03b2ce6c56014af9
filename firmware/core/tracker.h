/* E123 attitude tracker: integrates gyro rates into the direction cosine
 * matrix E123 = (e1 e2 e3), the sensor axes expressed in the reference frame
 * (the attitude at the last reset). One sine series per sample, no float,
 * no division, no square root (Kai & Matsushita, "Pitatto Capture").
 *
 *   tracker_settings_t s = tracker_default_settings;
 *   s.rate_hz = 200;
 *   if (tracker_init(&t, &s) != 0) { ...settings rejected... }
 *   per sample: tracker_update(&t, rate_q8);   read t.e123_q30
 */
#ifndef PITATTO_TRACKER_H
#define PITATTO_TRACKER_H

#include <stdint.h>
#include "fixed.h"

/* Largest rate a tracker_update takes per axis, Q8 counts; larger values
 * are clamped (a rate beyond the gyro's full scale is not a measurement). */
#define TRACKER_RATE_Q8_MAX ((int32_t)32768 * 256)

typedef struct {
    uint16_t rate_hz;     /* sample rate, Hz */
    uint16_t gyro_fs_dps; /* gyro full scale (32768 counts), dps */
} tracker_settings_t;

extern const tracker_settings_t tracker_default_settings; /* 100 Hz, 1000 dps */

typedef struct {
    /* public, read-only: column-major e1x e1y e1z e2x e2y e2z e3x e3y e3z */
    q30_t e123_q30[9];
    /* private */
    int32_t k_q;       /* rad per Q8 count, in Q30 radians, scaled by 2^k_shift */
    uint8_t k_shift;
    int64_t carry[3];  /* rounding remainder of phi, carried to the next sample */
} tracker_t;

/* 0 ok; -1 when rate_hz or gyro_fs_dps is 0 or a full-scale rate would turn
 * more than 0.35 rad per sample on one axis (the series range). Resets E123. */
int tracker_init(tracker_t *t, const tracker_settings_t *s);

/* E123 = I: the current attitude becomes the reference. */
void tracker_reset(tracker_t *t);

/* One sample: rate_q8 = gyro counts minus bias, in Q8 (counts * 256). */
void tracker_update(tracker_t *t, const int32_t rate_q8[3]);

/* E123 in Q1.14, rounded, clamped; column-major as e123_q30. */
void tracker_get_e123_q14(const tracker_t *t, q14_t out[9]);

/* The same attitude as a unit quaternion w x y z in Q1.14 (Hamilton,
 * sensor -> reference, w >= 0). */
void tracker_get_quat_q14(const tracker_t *t, q14_t out[4]);

#endif

/* E123 attitude tracker: integrates gyro rates into the direction cosine
 * matrix E123 = (e1 e2 e3), the sensor axes expressed in the reference frame
 * (the attitude at the last reset). Each sample turns the attitude by the
 * exact Rodrigues rotation of its rotation vector (Kai & Matsushita, "Pitatto
 * Capture"): no float, no division, no square root, no trigonometric call.
 * The rotation is carried as its Euler-Rodrigues parameters (a unit
 * quaternion) and E123 is rebuilt from them every sample (see tracker.c).
 *
 *   tracker_settings_t s = tracker_default_settings;
 *   s.rate_hz = 200;
 *   if (tracker_init(&t, &s) != 0) { ...settings rejected... }
 *   per sample: tracker_update(&t, rate_q8);   read t.e123_q30
 *
 * A device that only sends the attitude on the wire (Q14) calls
 * tracker_step() per sample and tracker_get_e123_q14() for the frame, and
 * skips rebuilding the Q30 matrix; tracker_refresh() brings e123_q30 up to
 * date whenever it is wanted. Both paths turn the attitude identically.
 */
#ifndef PITATTO_TRACKER_H
#define PITATTO_TRACKER_H

#include <stdint.h>
#include "fixed.h"

/* Largest rate a tracker_update takes per axis, Q8 counts; larger values
 * are clamped (a rate beyond the gyro's full scale is not a measurement). */
#define TRACKER_RATE_Q8_MAX ((int32_t)32768 * 256)

/* |q| is measured (and corrected on the next step) every this many steps:
 * rounding moves it by at most 2 LSB (2e-9) a step, so between corrections
 * it stays within 2e-8 of 1, 3000 times below what the Q14 output resolves
 * and without effect on the rotation. tracker_refresh() measures afresh. */
#define TRACKER_UNIT_EVERY 8u

typedef struct {
    uint16_t rate_hz;     /* sample rate, Hz */
    uint16_t gyro_fs_dps; /* gyro full scale (32768 counts), dps */
} tracker_settings_t;

extern const tracker_settings_t tracker_default_settings; /* 100 Hz, 1000 dps */

typedef struct {
    /* private (this order: ports/avr/fixed.S reads them at fixed offsets) */
    q30_t quat_q30[4];      /* w x y z, Hamilton, sensor -> reference; |q| = 1 to a few LSB */
    q30_t unit_fix_q30;     /* (1 - |q|^2) / 2, folded into the next update */
    int32_t step_k;         /* the step's scale: d_i (Q29) = rate_q8 * step_k / 2^27 */
    int32_t step_k2;        /* step_k^2 / 2^32 */
    uint32_t rem[4];        /* carried remainders of d = dq - 1 (Q29): w, then x y z */
    uint8_t steps;          /* counts to TRACKER_UNIT_EVERY: when to measure |q| again */
    /* public, read-only: column-major e1x e1y e1z e2x e2y e2z e3x e3y e3z */
    q30_t e123_q30[9];
} tracker_t;

/* 0 ok; -1 when rate_hz or gyro_fs_dps is 0 or a full-scale rate would turn
 * more than 0.35 rad per sample on one axis (the series range). Resets E123. */
int tracker_init(tracker_t *t, const tracker_settings_t *s);

/* E123 = I: the current attitude becomes the reference. */
void tracker_reset(tracker_t *t);

/* One sample: rate_q8 = gyro counts minus bias, in Q8 (counts * 256).
 * tracker_step() then tracker_refresh(). */
void tracker_update(tracker_t *t, const int32_t rate_q8[3]);

/* One sample, without rebuilding e123_q30 (left as it was). A port may
 * supply its own (config.h, TRACKER_PORT_STEP) with the same bits. */
void tracker_step(tracker_t *t, const int32_t rate_q8[3]);

/* e123_q30 <- the current attitude. */
void tracker_refresh(tracker_t *t);

/* E123 in Q1.14, column-major as e123_q30, straight from the attitude
 * (within 1.5 LSB of rounding e123_q30; current after either update). */
void tracker_get_e123_q14(const tracker_t *t, q14_t out[9]);

/* The series coefficients and thresholds of tracker.c (cos x and sin(x)/x in
 * x^2), shared with a port's own tracker_step (config.h, TRACKER_PORT_STEP). */
extern const q30_t tracker_versine_q30[4], tracker_sinc_deficit_q30[4];
extern const q30_t tracker_versine_upto_q30[3], tracker_sinc_upto_q30[3];

/* The same attitude as a unit quaternion w x y z in Q1.14 (Hamilton,
 * sensor -> reference, w >= 0): the tracker's own state, rounded. */
void tracker_get_quat_q14(const tracker_t *t, q14_t out[4]);

#endif

/* motion.h: the body model of the virtual sensor, a shank-mounted sensor in the paper's walking protocol.
 *
 * Frames. World: z up, walks start along +x (so y is the walker's left). Sensor, as strapped below the
 * knee: x along the shank up toward the knee, y forward (anterior), z = x cross y (the walker's left).
 * Standing, the sensor reads e1 = world z, e2 = world x, e3 = world y, and its accelerometer +g on x.
 *
 * Angles (all deg in the truth): sagittal = shank inclination, positive when the ankle is ahead of the
 * knee (heel strike ~+20, toe-off ~-45); twist = rotation about the shank's long axis, positive
 * counter-clockwise seen from above (the toes turn to the walker's left).
 */
#ifndef PITATTO_HOST_MOTION_H
#define PITATTO_HOST_MOTION_H

#include <stdint.h>

typedef enum {
    MOTION_STANDSTILL = 0,   /* 30 s standing perfectly still */
    MOTION_WALK_NORMAL = 1,  /* the walking protocol, no twist in either bout */
    MOTION_WALK_TWIST = 2,   /* the habitual first bout twists the shank during swing; the second does not */
    MOTION_WAVE = 3          /* a hand-held stick: still 3 s, then waved with no rest; the recording ends mid-swing */
} motion_scenario_t;

typedef struct {
    motion_scenario_t scenario;
    double twist_deg;        /* walk-twist: twist at heel strike in bout 1, deg */
    uint64_t seed;           /* per-stride variability */
} motion_settings_t;

extern const motion_settings_t motion_default_settings;  /* walk-normal, twist 10 deg, seed 1 */

#define MOTION_BOUTS      2
#define MOTION_STRIDES    15   /* strides of the instrumented leg per bout */
#define MOTION_KEYFRAMES  11
#define MOTION_WAVE_TONES 3    /* sinusoids per angle and per axis of the hand's path in the wave */

/* Sensor position relative to the knee, sensor axes, m: below the knee, on the front of the shank. */
#define MOTION_SENSOR_X_M (-0.10)
#define MOTION_SENSOR_Y_M 0.05

/* Ground truth of one stride: from toe-off of the instrumented leg to its next toe-off. */
typedef struct {
    double toe_off_s;
    double heel_strike_s;
    double end_s;             /* the next toe-off; for the last stride, the end of the bout */
    double twist_deg;         /* twist reached at heel strike (set value + noise) */
    double period_s;          /* nominal stride period */
    double amplitude;         /* sagittal amplitude factor, ~1 */
    double length_m;          /* stride length */
} motion_stride_t;

/* The model's state at one instant. */
typedef struct {
    double q[4];              /* w x y z, Hamilton, sensor -> world */
    double gyro_rad_s[3];     /* true body rate, sensor axes (analytic) */
    double accel_m_s2[3];     /* specific force a - g, sensor axes */
    double vel_m_s[3];        /* sensor velocity, world */
    double knee_vel_m_s[3];   /* knee velocity, world */
    int step;                 /* 1-based stride in the bout, 0 when not in a stride */
    int bout;                 /* 1 or 2 while walking (incl. the first push-off and last stance), else 0 */
    double twist_deg;         /* twist about the shank axis now */
    double sagittal_deg;      /* shank inclination now */
    double heading_deg;       /* walking direction about world z, 0 = +x */
    double phase;             /* gait phase since toe-off, [0, 1); -1 when not in a stride */
} motion_truth_t;

/* Model state: owned by the caller, private, no heap. */
typedef struct {
    motion_settings_t settings;
    double key_m[MOTION_KEYFRAMES];                  /* spline second derivatives */
    struct {
        double start_s;                              /* first push-off begins */
        double knot_s[MOTION_STRIDES + 1];           /* toe-offs; [MOTION_STRIDES] = end of bout */
        double period_s[MOTION_STRIDES + 1];
        double amplitude[MOTION_STRIDES + 1];
        double length_m[MOTION_STRIDES + 1];
        double twist_deg[MOTION_STRIDES];
        double heading_rad;
    } bouts[MOTION_BOUTS];
    double turn_start_s;
    double duration_s;
    struct {                                         /* the wave: per angle (heading, frontal, sagittal, */
        double amp[4][MOTION_WAVE_TONES];            /* twist) rad, and per world axis of the hand m */
        double freq_hz[4][MOTION_WAVE_TONES];
        double phase_rad[4][MOTION_WAVE_TONES];
        double hand_m[3][MOTION_WAVE_TONES];
        double hand_hz[3][MOTION_WAVE_TONES];
        double hand_rad[3][MOTION_WAVE_TONES];
    } wave;
} motion_t;

int    motion_init(motion_t *m, const motion_settings_t *s);  /* 0 ok, -1 bad settings */
double motion_duration_s(const motion_t *m);
void   motion_at(const motion_t *m, double t_s, motion_truth_t *out);
/* What a sensor sampling every window_s reports at t_s: the truth at t_s, but gyro_rad_s and accel_m_s2 are their
 * means over (t_s - window_s, t_s]. The MPU-6050's low-pass (DLPF_CFG 3: 42 Hz gyro, 44 Hz accel, 4.8 / 4.9 ms
 * delay) does much the same at 100 Hz: each sample lags the motion by about half a sample interval. */
void   motion_sample(const motion_t *m, double t_s, double window_s, motion_truth_t *out);
int    motion_get_stride(const motion_t *m, int bout, int stride, motion_stride_t *out);  /* 1-based; 0 ok, -1 none */

#endif

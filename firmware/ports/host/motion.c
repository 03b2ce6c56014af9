/* motion.c: the shank model behind the virtual sensor.
 *
 * The attitude is a chain of elementary rotations, sensor -> world:
 *   R = R0 * Rx(heading) * Ry(frontal) * Rz(-sagittal) * Rx(twist)
 * R0 is the standing mount (sensor x, y, z = world z, x, y); because R0 maps sensor x to world z, Rx(heading)
 * right after it turns about world vertical. Each angle is a C2 function of time, so the body rate follows
 * analytically from the chain: w = Rx(tw)^T [ d(tw) x + Rz^T [ d(sag) z + Ry^T [ d(fr) y + Rx(hd)^T d(hd) x ]]].
 *
 * A walking bout runs in gait phase p (one unit per stride, 0 at the first toe-off of the instrumented leg):
 * p in [-STANCE, 0) is the push-off stance from standing, p in [k-1, k) is stride k, and the bout ends at
 * p = MOTION_STRIDES after the last stance. Per-stride period, amplitude and length blend between strides
 * with a quintic smoothstep, so every signal stays C2 across stride boundaries; dt/dp is the blended period,
 * integrated in closed form and inverted by Newton.
 *
 * The wave (a stick waved by hand, unlike any walk) drives the same chain with a sum of sinusoids per
 * angle and moves the hand along one per world axis; after 3 s still it never rests again, and its
 * strongest tone is timed so that the recording ends at that tone's fastest swing.
 */
#include "motion.h"
#include "rng.h"

#include <math.h>
#include <stddef.h>

#define PI      3.14159265358979323846
#define DEG     (PI / 180.0)
#define G_M_S2  9.80665

/* Timeline of the walking scenarios, s. */
#define STAND_FIRST_S   3.0
#define STAND_AFTER_S   2.0
#define TURN_S          2.5
#define STAND_TURNED_S  2.0
#define STAND_LAST_S    3.0
#define STANDSTILL_S    30.0

/* The wave: still, a 1.5 s fade-in, then waving to the end. */
#define WAVE_STILL_S    3.0
#define WAVE_FADE_S     1.5
#define WAVE_S          90.0
#define WAVE_FREQ_VAR   0.10        /* +- fraction, uniform per tone */
#define WAVE_AMP_VAR    0.15

/* Per angle (heading, frontal, sagittal, twist): tone amplitudes (deg) and frequencies (Hz). Tone 0 of
 * the sagittal angle is the strongest; peak body rates come to ~4-6 rad/s, as a brisk wave. */
static const double wave_deg[4][MOTION_WAVE_TONES] = { { 18.0, 8.0, 3.0 }, { 10.0, 5.0, 2.0 }, { 30.0, 8.0, 3.0 }, { 12.0, 5.0, 2.0 } };
static const double wave_hz[4][MOTION_WAVE_TONES]  = { { 0.35, 0.9, 1.7 }, { 0.5, 1.1, 1.9 }, { 1.0, 0.45, 1.6 }, { 0.7, 1.3, 2.1 } };
/* The hand's path per world axis: amplitudes (m) and frequencies (Hz); up to ~1 g of linear acceleration. */
static const double hand_m[3][MOTION_WAVE_TONES]   = { { 0.08, 0.03, 0.008 }, { 0.07, 0.03, 0.008 }, { 0.06, 0.02, 0.008 } };
static const double hand_hz[3][MOTION_WAVE_TONES]  = { { 0.8, 1.5, 2.3 }, { 0.6, 1.3, 2.0 }, { 1.0, 1.7, 2.5 } };

/* Gait, in phase units from toe-off. */
#define HEEL_STRIKE_P   0.40        /* swing is 40 % of the stride */
#define STANCE_P        (1.0 - HEEL_STRIKE_P)
#define PERIOD_S        1.12        /* stride period: 0.89 strides/s, 107 steps/min */
#define PERIOD_VAR      0.03        /* +- fraction, uniform per stride */
#define AMPLITUDE_VAR   0.04
#define LENGTH_M        1.30
#define LENGTH_VAR      0.03
#define TWIST_NOISE_DEG 0.3         /* +- deg, uniform per stride */
#define FRONTAL_DEG     2.5         /* ab/adduction sway amplitude */
#define KNEE_SURGE      0.25        /* knee speed swings +-25 % about walking speed, fastest in mid swing */
#define KNEE_BOB_M      0.015       /* knee height, two bumps per stride */

static const double sensor_r_m[3] = { MOTION_SENSOR_X_M, MOTION_SENSOR_Y_M, 0.0 };

/* Standing mount R0 (sensor x, y, z -> world z, x, y): -120 deg about (1,1,1). */
static const double mount_q[4] = { 0.5, -0.5, -0.5, -0.5 };

/* Shank inclination keyframes over one stride from toe-off (phase, deg), after typical gait-lab curves:
 * toe-off -45, swing forward through vertical to a terminal-swing peak of +30, retract to +20 at heel
 * strike, then roll over the foot through vertical in mid stance back to toe-off. */
static const double key_p[MOTION_KEYFRAMES]   = { 0.00, 0.07, 0.14, 0.21, 0.28, 0.33, 0.40, 0.50, 0.64, 0.80, 0.92 };
static const double key_deg[MOTION_KEYFRAMES] = { -44.0, -37.0, -19.0, 3.0, 23.0, 29.0, 21.0, 14.0, 4.0, -12.0, -32.0 };

const motion_settings_t motion_default_settings = { MOTION_WALK_NORMAL, 10.0, 1u };

/* Quintic smoothstep on [0, 1] and its derivative: zero slope and curvature at both ends. */
static double smooth(const double x)
{
    if (x <= 0.0) return 0.0;
    if (x >= 1.0) return 1.0;
    return x * x * x * (10.0 + x * (-15.0 + 6.0 * x));
}

static double smooth_d(const double x)
{
    if (x <= 0.0 || x >= 1.0) return 0.0;
    return 30.0 * x * x * (1.0 - x) * (1.0 - x);
}

/* Integral of smooth() from 0 to x, for x in [0, 1]. */
static double smooth_i(const double x)
{
    return x * x * x * x * (2.5 + x * (-3.0 + x));
}

/* Periodic cubic spline (period 1): solve the cyclic system for the knot second derivatives. */
static void spline_init(double m_out[MOTION_KEYFRAMES])
{
    enum { N = MOTION_KEYFRAMES };
    double a[N][N + 1] = { { 0.0 } };
    for (int i = 0; i < N; i++) {
        const int ip = (i + 1) % N, im = (i + N - 1) % N;
        const double h0 = i == 0 ? key_p[0] + 1.0 - key_p[N - 1] : key_p[i] - key_p[im];
        const double h1 = ip == 0 ? key_p[0] + 1.0 - key_p[i] : key_p[ip] - key_p[i];
        a[i][im] += h0;
        a[i][i] += 2.0 * (h0 + h1);
        a[i][ip] += h1;
        a[i][N] = 6.0 * ((key_deg[ip] - key_deg[i]) / h1 - (key_deg[i] - key_deg[im]) / h0);
    }
    /* Gaussian elimination; the matrix is strictly diagonally dominant, so no pivoting is needed. */
    for (int c = 0; c < N; c++) {
        for (int r = c + 1; r < N; r++) {
            const double f = a[r][c] / a[c][c];
            for (int k = c; k <= N; k++) a[r][k] -= f * a[c][k];
        }
    }
    for (int r = N - 1; r >= 0; r--) {
        double s = a[r][N];
        for (int k = r + 1; k < N; k++) s -= a[r][k] * m_out[k];
        m_out[r] = s / a[r][r];
    }
}

/* Shank inclination (deg) and its phase derivative (deg per phase unit) at phase u in [0, 1). */
static void spline_eval(const double m[MOTION_KEYFRAMES], const double u, double *y, double *dy)
{
    enum { N = MOTION_KEYFRAMES };
    int i = N - 1;
    while (i > 0 && u < key_p[i]) i--;
    const int ip = (i + 1) % N;
    const double x0 = key_p[i];
    const double x1 = ip == 0 ? key_p[0] + 1.0 : key_p[ip];
    const double h = x1 - x0, a = x1 - u, b = u - x0;
    const double c0 = key_deg[i] / h - m[i] * h / 6.0;
    const double c1 = key_deg[ip] / h - m[ip] * h / 6.0;
    *y = (m[i] * a * a * a + m[ip] * b * b * b) / (6.0 * h) + c0 * a + c1 * b;
    *dy = (-m[i] * a * a + m[ip] * b * b) / (2.0 * h) - c0 + c1;
}

/* Hamilton product r = a * b. */
static void quat_mul(const double a[4], const double b[4], double r[4])
{
    const double w = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
    const double x = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
    const double y = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
    const double z = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
    r[0] = w; r[1] = x; r[2] = y; r[3] = z;
}

/* Append an elementary rotation about axis (0 x, 1 y, 2 z) of the current frame: q <- q * q_axis(angle). */
static void quat_turn(double q[4], const int axis, const double angle_rad)
{
    double e[4] = { cos(0.5 * angle_rad), 0.0, 0.0, 0.0 };
    e[1 + axis] = sin(0.5 * angle_rad);
    double r[4];
    quat_mul(q, e, r);
    for (int i = 0; i < 4; i++) q[i] = r[i];
}

/* v_world = R(q) v. */
static void quat_rotate(const double q[4], const double v[3], double out[3])
{
    /* t = 2 (q.xyz x v); out = v + w t + q.xyz x t */
    const double tx = 2.0 * (q[2] * v[2] - q[3] * v[1]);
    const double ty = 2.0 * (q[3] * v[0] - q[1] * v[2]);
    const double tz = 2.0 * (q[1] * v[1] - q[2] * v[0]);
    out[0] = v[0] + q[0] * tx + (q[2] * tz - q[3] * ty);
    out[1] = v[1] + q[0] * ty + (q[3] * tx - q[1] * tz);
    out[2] = v[2] + q[0] * tz + (q[1] * ty - q[2] * tx);
}

/* v <- Raxis(angle)^T v: a vector of the outer frame expressed in the turned frame. */
static void unturn(double v[3], const int axis, const double angle_rad)
{
    const double c = cos(angle_rad), s = sin(angle_rad);
    const int i = (axis + 1) % 3, j = (axis + 2) % 3;
    const double vi = v[i], vj = v[j];
    v[i] = c * vi + s * vj;
    v[j] = -s * vi + c * vj;
}

/* Everything the chain needs at one instant. */
typedef struct {
    double heading, frontal, sagittal, twist;          /* rad */
    double heading_d, frontal_d, sagittal_d, twist_d;  /* rad/s */
    double knee_vel[3];                                /* world, m/s */
    int step, bout;
    double phase;
} pose_t;

/* Blend of a per-stride parameter at phase p in [0, n]: x[k] at toe-off k, smooth in between.
 * *dx_dp (if not NULL) gets the phase derivative. */
static double blend(const double *x, const double p, double *dx_dp)
{
    int k = p < 0.0 ? 0 : (int)floor(p);
    if (k >= MOTION_STRIDES) k = MOTION_STRIDES - 1;
    const double u = p < 0.0 ? 0.0 : p - k;
    if (dx_dp != NULL) *dx_dp = (x[k + 1] - x[k]) * smooth_d(u);
    return x[k] + (x[k + 1] - x[k]) * smooth(u);
}

/* Gait phase of bout b at time t (within the bout) and dp/dt. */
static double bout_phase(const motion_t *m, const int b, const double t, double *p_dot)
{
    const double *T = m->bouts[b].period_s;
    const double *knot = m->bouts[b].knot_s;
    if (t < knot[0]) {
        *p_dot = 1.0 / T[0];
        return -STANCE_P + (t - m->bouts[b].start_s) / T[0];
    }
    int k = 0;
    while (k < MOTION_STRIDES - 1 && t >= knot[k + 1]) k++;
    /* t - knot[k] = T_k u + (T_k+1 - T_k) smooth_i(u): monotone in u, Newton from the mean-period guess. */
    const double tau = t - knot[k], dT = T[k + 1] - T[k];
    double u = tau / (0.5 * (T[k] + T[k + 1]));
    for (int it = 0; it < 30; it++) {
        if (u < 0.0) u = 0.0;
        if (u > 1.0) u = 1.0;
        const double f = T[k] * u + dT * smooth_i(u) - tau;
        const double step = f / (T[k] + dT * smooth(u));
        u -= step;
        if (fabs(step) < 1e-15) break;
    }
    if (u < 0.0) u = 0.0;
    if (u > 1.0) u = 1.0;
    *p_dot = 1.0 / (T[k] + dT * smooth(u));
    return k + u;
}

/* Time of phase p in bout b (p >= 0). */
static double bout_time(const motion_t *m, const int b, const double p)
{
    int k = (int)floor(p);
    if (k >= MOTION_STRIDES) return m->bouts[b].knot_s[MOTION_STRIDES];
    const double *T = m->bouts[b].period_s;
    const double u = p - k;
    return m->bouts[b].knot_s[k] + T[k] * u + (T[k + 1] - T[k]) * smooth_i(u);
}

/* The walking pose of bout b at time t inside it. */
static void walk_pose(const motion_t *m, const int b, const double t, pose_t *o)
{
    double p_dot;
    const double p = bout_phase(m, b, t, &p_dot);

    /* Envelope: 0 standing -> 1 from the first toe-off to the last heel strike -> 0 standing. */
    double w, w_p;
    if (p < 0.0) {
        w = smooth((p + STANCE_P) / STANCE_P);
        w_p = smooth_d((p + STANCE_P) / STANCE_P) / STANCE_P;
    } else if (p > MOTION_STRIDES - STANCE_P) {
        const double x = (p - (MOTION_STRIDES - STANCE_P)) / STANCE_P;
        w = 1.0 - smooth(x);
        w_p = -smooth_d(x) / STANCE_P;
    } else {
        w = 1.0;
        w_p = 0.0;
    }

    double amp_p;
    const double amp = blend(m->bouts[b].amplitude, p, &amp_p);
    const double len = blend(m->bouts[b].length_m, p, NULL);
    const double per = blend(m->bouts[b].period_s, p, NULL);

    const double u = p - floor(p);
    double shank_deg, shank_deg_p;
    spline_eval(m->key_m, u, &shank_deg, &shank_deg_p);
    const double sag = w * amp * shank_deg * DEG;
    const double sag_p = (w_p * amp * shank_deg + w * amp_p * shank_deg + w * amp * shank_deg_p) * DEG;

    /* Twist: 0 at toe-off, ramps to the stride's value at heel strike, relaxes to 0 over the stance. */
    double tw = 0.0, tw_p = 0.0;
    o->step = 0;
    o->phase = -1.0;
    if (p >= 0.0 && p < MOTION_STRIDES) {
        const int k = (int)floor(p);
        const double target = m->bouts[b].twist_deg[k] * DEG;
        if (u < HEEL_STRIKE_P) {
            tw = target * smooth(u / HEEL_STRIKE_P);
            tw_p = target * smooth_d(u / HEEL_STRIKE_P) / HEEL_STRIKE_P;
        } else {
            tw = target * (1.0 - smooth((u - HEEL_STRIKE_P) / STANCE_P));
            tw_p = -target * smooth_d((u - HEEL_STRIKE_P) / STANCE_P) / STANCE_P;
        }
        o->step = k + 1;
        o->phase = u;
    }

    const double fr = w * FRONTAL_DEG * DEG * sin(2.0 * PI * p);
    const double fr_p = FRONTAL_DEG * DEG * (w_p * sin(2.0 * PI * p) + w * 2.0 * PI * cos(2.0 * PI * p));

    /* Knee: forward at walking speed with a surge in swing; height bobs twice per stride. */
    const double hd = m->bouts[b].heading_rad;
    const double speed = w * (len / per) * (1.0 + KNEE_SURGE * cos(2.0 * PI * (p - 0.5 * HEEL_STRIKE_P)));
    const double bob_p = KNEE_BOB_M * (w_p * cos(4.0 * PI * p) - w * 4.0 * PI * sin(4.0 * PI * p));

    o->heading = hd;
    o->heading_d = 0.0;
    o->frontal = fr;
    o->frontal_d = fr_p * p_dot;
    o->sagittal = sag;
    o->sagittal_d = sag_p * p_dot;
    o->twist = tw;
    o->twist_d = tw_p * p_dot;
    o->knee_vel[0] = speed * cos(hd);
    o->knee_vel[1] = speed * sin(hd);
    o->knee_vel[2] = bob_p * p_dot;
    o->bout = b + 1;
}

/* Sum of tones A sin(2 pi f (t - end) + phase) faded in by w(t); *d gets its time derivative. */
static double tones(const double *amp, const double *hz, const double *phase, const double t, const double w,
                    const double w_d, double *d)
{
    double y = 0.0, y_d = 0.0;
    for (int k = 0; k < MOTION_WAVE_TONES; k++) {
        const double omega = 2.0 * PI * hz[k], x = omega * (t - WAVE_S) + phase[k];
        y += amp[k] * sin(x);
        y_d += amp[k] * omega * cos(x);
    }
    *d = w_d * y + w * y_d;
    return w * y;
}

/* The wave's pose at time t. */
static void wave_pose(const motion_t *m, const double t, pose_t *o)
{
    const double x = (t - WAVE_STILL_S) / WAVE_FADE_S;
    const double w = smooth(x), w_d = smooth_d(x) / WAVE_FADE_S;
    o->heading = tones(m->wave.amp[0], m->wave.freq_hz[0], m->wave.phase_rad[0], t, w, w_d, &o->heading_d);
    o->frontal = tones(m->wave.amp[1], m->wave.freq_hz[1], m->wave.phase_rad[1], t, w, w_d, &o->frontal_d);
    o->sagittal = tones(m->wave.amp[2], m->wave.freq_hz[2], m->wave.phase_rad[2], t, w, w_d, &o->sagittal_d);
    o->twist = tones(m->wave.amp[3], m->wave.freq_hz[3], m->wave.phase_rad[3], t, w, w_d, &o->twist_d);
    for (int i = 0; i < 3; i++) {
        (void)tones(m->wave.hand_m[i], m->wave.hand_hz[i], m->wave.hand_rad[i], t, w, w_d, &o->knee_vel[i]);
    }
}

static void pose_at(const motion_t *m, const double t, pose_t *o)
{
    o->heading = o->frontal = o->sagittal = o->twist = 0.0;
    o->heading_d = o->frontal_d = o->sagittal_d = o->twist_d = 0.0;
    o->knee_vel[0] = o->knee_vel[1] = o->knee_vel[2] = 0.0;
    o->step = 0;
    o->bout = 0;
    o->phase = -1.0;
    if (m->settings.scenario == MOTION_STANDSTILL) return;
    if (m->settings.scenario == MOTION_WAVE) {
        wave_pose(m, t, o);
        return;
    }

    for (int b = 0; b < MOTION_BOUTS; b++) {
        if (t >= m->bouts[b].start_s && t < m->bouts[b].knot_s[MOTION_STRIDES]) {
            walk_pose(m, b, t, o);
            return;
        }
    }
    /* Standing or turning in place about world vertical. */
    const double x = (t - m->turn_start_s) / TURN_S;
    o->heading = PI * smooth(x);
    o->heading_d = PI * smooth_d(x) / TURN_S;
}

/* Attitude, body rate and sensor velocity of a pose. */
static void pose_kinematics(const pose_t *o, double q[4], double w[3], double vel[3])
{
    for (int i = 0; i < 4; i++) q[i] = mount_q[i];
    quat_turn(q, 0, o->heading);
    quat_turn(q, 1, o->frontal);
    quat_turn(q, 2, -o->sagittal);
    quat_turn(q, 0, o->twist);

    w[0] = o->heading_d; w[1] = 0.0; w[2] = 0.0;
    unturn(w, 1, o->frontal);
    w[1] += o->frontal_d;
    unturn(w, 2, -o->sagittal);
    w[2] -= o->sagittal_d;
    unturn(w, 0, o->twist);
    w[0] += o->twist_d;

    /* Sensor velocity: knee velocity plus the shank turning about the knee, w x r in sensor axes. */
    const double wr[3] = {
        w[1] * sensor_r_m[2] - w[2] * sensor_r_m[1],
        w[2] * sensor_r_m[0] - w[0] * sensor_r_m[2],
        w[0] * sensor_r_m[1] - w[1] * sensor_r_m[0],
    };
    quat_rotate(q, wr, vel);
    for (int i = 0; i < 3; i++) vel[i] += o->knee_vel[i];
}

/* The wave's tones for one seed: amplitudes and frequencies spread about the tables, phases at random,
 * but the strongest (sagittal tone 0) at phase 0, so the recording ends at its fastest swing. */
static void wave_init(motion_t *m, const uint64_t seed)
{
    rng_t rng;
    rng_seed(&rng, seed, RNG_STREAM_MOTION);
    for (int a = 0; a < 4; a++) {
        for (int k = 0; k < MOTION_WAVE_TONES; k++) {
            m->wave.amp[a][k] = wave_deg[a][k] * DEG * (1.0 + rng_uniform_pm(&rng, WAVE_AMP_VAR));
            m->wave.freq_hz[a][k] = wave_hz[a][k] * (1.0 + rng_uniform_pm(&rng, WAVE_FREQ_VAR));
            m->wave.phase_rad[a][k] = 2.0 * PI * rng_uniform(&rng);
        }
    }
    m->wave.phase_rad[2][0] = 0.0;
    for (int i = 0; i < 3; i++) {
        for (int k = 0; k < MOTION_WAVE_TONES; k++) {
            m->wave.hand_m[i][k] = hand_m[i][k] * (1.0 + rng_uniform_pm(&rng, WAVE_AMP_VAR));
            m->wave.hand_hz[i][k] = hand_hz[i][k] * (1.0 + rng_uniform_pm(&rng, WAVE_FREQ_VAR));
            m->wave.hand_rad[i][k] = 2.0 * PI * rng_uniform(&rng);
        }
    }
}

int motion_init(motion_t *m, const motion_settings_t *s)
{
    if (m == NULL || s == NULL) return -1;
    if (s->scenario != MOTION_STANDSTILL && s->scenario != MOTION_WALK_NORMAL && s->scenario != MOTION_WALK_TWIST &&
        s->scenario != MOTION_WAVE) return -1;
    if (!(fabs(s->twist_deg) <= 45.0)) return -1;
    m->settings = *s;
    spline_init(m->key_m);

    if (s->scenario == MOTION_STANDSTILL || s->scenario == MOTION_WAVE) {
        m->duration_s = s->scenario == MOTION_WAVE ? WAVE_S : STANDSTILL_S;
        m->turn_start_s = 2.0 * m->duration_s;  /* never */
        for (int b = 0; b < MOTION_BOUTS; b++) {
            m->bouts[b].start_s = 2.0 * STANDSTILL_S;
            m->bouts[b].knot_s[MOTION_STRIDES] = m->bouts[b].start_s;
        }
        if (s->scenario == MOTION_WAVE) wave_init(m, s->seed);
        return 0;
    }

    /* Draw the same numbers in both walking scenarios, so walk-normal and walk-twist differ only by twist. */
    rng_t rng;
    rng_seed(&rng, s->seed, RNG_STREAM_MOTION);
    double t = STAND_FIRST_S;
    for (int b = 0; b < MOTION_BOUTS; b++) {
        const double twist_set = (b == 0 && s->scenario == MOTION_WALK_TWIST) ? s->twist_deg : 0.0;
        for (int k = 0; k < MOTION_STRIDES; k++) {
            m->bouts[b].period_s[k] = PERIOD_S * (1.0 + rng_uniform_pm(&rng, PERIOD_VAR));
            m->bouts[b].amplitude[k] = 1.0 + rng_uniform_pm(&rng, AMPLITUDE_VAR);
            m->bouts[b].length_m[k] = LENGTH_M * (1.0 + rng_uniform_pm(&rng, LENGTH_VAR));
            m->bouts[b].twist_deg[k] = twist_set + rng_uniform_pm(&rng, TWIST_NOISE_DEG);
        }
        m->bouts[b].period_s[MOTION_STRIDES] = m->bouts[b].period_s[MOTION_STRIDES - 1];
        m->bouts[b].amplitude[MOTION_STRIDES] = m->bouts[b].amplitude[MOTION_STRIDES - 1];
        m->bouts[b].length_m[MOTION_STRIDES] = m->bouts[b].length_m[MOTION_STRIDES - 1];
        m->bouts[b].heading_rad = b == 0 ? 0.0 : PI;

        m->bouts[b].start_s = t;
        m->bouts[b].knot_s[0] = t + STANCE_P * m->bouts[b].period_s[0];
        for (int k = 0; k < MOTION_STRIDES; k++) {
            m->bouts[b].knot_s[k + 1] = m->bouts[b].knot_s[k] + 0.5 * (m->bouts[b].period_s[k] + m->bouts[b].period_s[k + 1]);
        }
        t = m->bouts[b].knot_s[MOTION_STRIDES];
        if (b == 0) {
            m->turn_start_s = t + STAND_AFTER_S;
            t = m->turn_start_s + TURN_S + STAND_TURNED_S;
        }
    }
    m->duration_s = t + STAND_LAST_S;
    return 0;
}

double motion_duration_s(const motion_t *m)
{
    return m->duration_s;
}

int motion_get_stride(const motion_t *m, const int bout, const int stride, motion_stride_t *out)
{
    if (m->settings.scenario == MOTION_STANDSTILL || m->settings.scenario == MOTION_WAVE) return -1;
    if (bout < 1 || bout > MOTION_BOUTS || stride < 1 || stride > MOTION_STRIDES) return -1;
    const int b = bout - 1, k = stride - 1;
    out->toe_off_s = m->bouts[b].knot_s[k];
    out->heel_strike_s = bout_time(m, b, k + HEEL_STRIKE_P);
    out->end_s = m->bouts[b].knot_s[k + 1];
    out->twist_deg = m->bouts[b].twist_deg[k];
    out->period_s = m->bouts[b].period_s[k];
    out->amplitude = m->bouts[b].amplitude[k];
    out->length_m = m->bouts[b].length_m[k];
    return 0;
}

void motion_sample(const motion_t *m, const double t_s, const double window_s, motion_truth_t *out)
{
    /* 4-point Gauss-Legendre on the window: exact for polynomials of degree 7, ~1e-9 rad/s here */
    static const double node[4] = { -0.861136311594053, -0.339981043584856, 0.339981043584856, 0.861136311594053 };
    static const double weight[4] = { 0.347854845137454, 0.652145154862546, 0.652145154862546, 0.347854845137454 };
    motion_at(m, t_s, out);
    double g[3] = { 0.0, 0.0, 0.0 }, a[3] = { 0.0, 0.0, 0.0 };
    for (int i = 0; i < 4; i++) {
        motion_truth_t at;
        motion_at(m, t_s - 0.5 * window_s * (1.0 - node[i]), &at);
        for (int j = 0; j < 3; j++) {
            g[j] += 0.5 * weight[i] * at.gyro_rad_s[j];
            a[j] += 0.5 * weight[i] * at.accel_m_s2[j];
        }
    }
    for (int j = 0; j < 3; j++) {
        out->gyro_rad_s[j] = g[j];
        out->accel_m_s2[j] = a[j];
    }
}

void motion_at(const motion_t *m, const double t_s, motion_truth_t *out)
{
    pose_t o;
    pose_at(m, t_s, &o);
    pose_kinematics(&o, out->q, out->gyro_rad_s, out->vel_m_s);

    /* Linear acceleration by a central difference of the sensor velocity (C1 everywhere: error ~1e-5 m/s^2). */
    const double dt = 1e-4;
    double q[4], w[3], v_plus[3], v_minus[3];
    pose_t o2;
    pose_at(m, t_s + dt, &o2);
    pose_kinematics(&o2, q, w, v_plus);
    pose_at(m, t_s - dt, &o2);
    pose_kinematics(&o2, q, w, v_minus);

    /* Specific force: a - g with g = (0, 0, -9.80665), into sensor axes by R^T. */
    const double f_world[3] = {
        (v_plus[0] - v_minus[0]) / (2.0 * dt),
        (v_plus[1] - v_minus[1]) / (2.0 * dt),
        (v_plus[2] - v_minus[2]) / (2.0 * dt) + G_M_S2,
    };
    const double q_inv[4] = { out->q[0], -out->q[1], -out->q[2], -out->q[3] };
    quat_rotate(q_inv, f_world, out->accel_m_s2);

    for (int i = 0; i < 3; i++) out->knee_vel_m_s[i] = o.knee_vel[i];
    out->step = o.step;
    out->bout = o.bout;
    out->phase = o.phase;
    out->twist_deg = o.twist / DEG;
    out->sagittal_deg = o.sagittal / DEG;
    out->heading_deg = o.heading / DEG;
}

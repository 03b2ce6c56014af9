/* test_motion.c: the body model against physics and the paper's protocol.
 *
 * A table of cases, each with the reason it exists. Measurements come from the model's outputs (rate,
 * specific force, attitude), not from its internals, wherever that is possible: cadence is counted from
 * gyro peaks, the rate is checked by integrating it, the specific force by integrating it into velocity.
 * Prints one line per case and `motion: N passed, M failed`; exits 1 on any failure.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "motion.h"
#include "test_cases.h"

#define PI     3.14159265358979323846
#define DEG    (PI / 180.0)
#define G_M_S2 9.80665

static char detail[256];

/* ---- small helpers -------------------------------------------------------------------------- */

static motion_t model(const motion_scenario_t sc, const double twist_deg, const uint64_t seed)
{
    motion_t m;
    motion_settings_t s = motion_default_settings;
    s.scenario = sc;
    s.twist_deg = twist_deg;
    s.seed = seed;
    if (motion_init(&m, &s) != 0) fprintf(stderr, "motion_init failed\n");
    return m;
}

static void qmul(const double a[4], const double b[4], double r[4])
{
    r[0] = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
    r[1] = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
    r[2] = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
    r[3] = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
}

/* conj(a) * b: the rotation from a to b in a's frame. */
static void qdiff(const double a[4], const double b[4], double r[4])
{
    const double ac[4] = { a[0], -a[1], -a[2], -a[3] };
    qmul(ac, b, r);
}

/* Angle between two attitudes, rad (robust near 0). */
static double qangle(const double a[4], const double b[4])
{
    double d[4];
    qdiff(a, b, d);
    const double v = sqrt(d[1] * d[1] + d[2] * d[2] + d[3] * d[3]);
    return 2.0 * atan2(v, fabs(d[0]));
}

/* v_world = R(q) v */
static void qrot(const double q[4], const double v[3], double out[3])
{
    const double p[4] = { 0.0, v[0], v[1], v[2] };
    const double qc[4] = { q[0], -q[1], -q[2], -q[3] };
    double t[4], r[4];
    qmul(q, p, t);
    qmul(t, qc, r);
    out[0] = r[1];
    out[1] = r[2];
    out[2] = r[3];
}

/* dq/dt = q * (0, w) / 2 */
static void qdot(const double q[4], const double w[3], double out[4])
{
    const double p[4] = { 0.0, w[0], w[1], w[2] };
    qmul(q, p, out);
    for (int i = 0; i < 4; i++) out[i] *= 0.5;
}

/* The sensor's linear acceleration in the world: its specific force turned to the world, gravity taken off. */
static void linear_accel(const motion_truth_t *tr, double a[3])
{
    qrot(tr->q, tr->accel_m_s2, a);
    a[2] -= G_M_S2;
}

/* ---- cases ---------------------------------------------------------------------------------- */

/* Every stride's sagittal swing peak (sensor z) is 3..6 rad/s, over several seeds. */
static int case_swing_peak(void)
{
    double lo = 1e9, hi = 0.0;
    for (uint64_t seed = 1; seed <= 6; seed++) {
        const motion_t m = model(MOTION_WALK_TWIST, 10.0, seed);
        for (int b = 1; b <= MOTION_BOUTS; b++) {
            for (int k = 1; k <= MOTION_STRIDES; k++) {
                motion_stride_t st;
                motion_get_stride(&m, b, k, &st);
                double peak = 0.0;
                for (double t = st.toe_off_s; t <= st.heel_strike_s; t += 0.001) {
                    motion_truth_t tr;
                    motion_at(&m, t, &tr);
                    if (fabs(tr.gyro_rad_s[2]) > peak) peak = fabs(tr.gyro_rad_s[2]);
                }
                if (peak < lo) lo = peak;
                if (peak > hi) hi = peak;
            }
        }
    }
    snprintf(detail, sizeof detail, "swing peaks %.2f .. %.2f rad/s", lo, hi);
    return lo >= 3.0 && hi <= 6.0;
}

/* Count strides from the gyro itself: swing peaks of the sagittal rate, per bout. */
static int case_cadence(void)
{
    const motion_t m = model(MOTION_WALK_NORMAL, 0.0, 3);
    int ok = 1;
    char *w = detail;
    for (int b = 1; b <= MOTION_BOUTS; b++) {
        int peaks = 0;
        double first = 0.0, last = 0.0, prev = 0.0, prev2 = 0.0, last_peak = -1.0;
        for (double t = 0.0; t < motion_duration_s(&m); t += 0.01) {
            motion_truth_t tr;
            motion_at(&m, t, &tr);
            const double r = tr.bout == b ? -tr.gyro_rad_s[2] : 0.0;  /* forward swing is -z */
            if (prev > 2.0 && prev >= prev2 && prev > r && t - last_peak > 0.5) {
                if (peaks == 0) first = t - 0.01;
                last = t - 0.01;
                last_peak = t;
                peaks++;
            }
            prev2 = prev;
            prev = r;
        }
        const double hz = peaks > 1 ? (peaks - 1) / (last - first) : 0.0;
        w += snprintf(w, sizeof detail - (size_t)(w - detail), "bout %d: %d swings, %.3f strides/s; ", b, peaks, hz);
        ok &= peaks >= MOTION_STRIDES - 1 && peaks <= MOTION_STRIDES + 1 && hz >= 0.8 && hz <= 1.2;
    }
    return ok;
}

/* The step field counts strides 1..15 in each bout, and 0 outside strides. */
static int case_step_count(void)
{
    const motion_t m = model(MOTION_WALK_TWIST, 10.0, 1);
    int max_step[3] = { 0, 0, 0 }, changes[3] = { 0, 0, 0 }, prev = 0, ok = 1;
    for (double t = 0.0; t < motion_duration_s(&m) + 1.0; t += 0.005) {
        motion_truth_t tr;
        motion_at(&m, t, &tr);
        if (tr.bout < 0 || tr.bout > 2) ok = 0;
        if (tr.bout == 0 && tr.step != 0) ok = 0;
        if (tr.step > max_step[tr.bout]) max_step[tr.bout] = tr.step;
        if (tr.step != prev && tr.step != 0) changes[tr.bout]++;
        prev = tr.step;
    }
    snprintf(detail, sizeof detail, "bout 1: %d strides (%d starts), bout 2: %d strides (%d starts)", max_step[1], changes[1],
             max_step[2], changes[2]);
    return ok && max_step[1] == MOTION_STRIDES && max_step[2] == MOTION_STRIDES && changes[1] == MOTION_STRIDES &&
           changes[2] == MOTION_STRIDES;
}

/* The shank inclination hits the gait-lab keyframes: ~+20 at heel strike, ~-45 at toe-off, ~+30 late swing. */
static int case_keyframes(void)
{
    const motion_t m = model(MOTION_WALK_NORMAL, 0.0, 2);
    double hs_lo = 1e9, hs_hi = -1e9, to_lo = 1e9, to_hi = -1e9, sw_lo = 1e9, sw_hi = -1e9;
    for (int b = 1; b <= MOTION_BOUTS; b++) {
        for (int k = 1; k <= MOTION_STRIDES; k++) {
            motion_stride_t st;
            motion_get_stride(&m, b, k, &st);
            motion_truth_t tr;
            motion_at(&m, st.heel_strike_s, &tr);
            hs_lo = fmin(hs_lo, tr.sagittal_deg);
            hs_hi = fmax(hs_hi, tr.sagittal_deg);
            motion_at(&m, st.toe_off_s, &tr);
            to_lo = fmin(to_lo, tr.sagittal_deg);
            to_hi = fmax(to_hi, tr.sagittal_deg);
            double peak = -1e9;
            for (double t = st.toe_off_s; t <= st.heel_strike_s; t += 0.002) {
                motion_at(&m, t, &tr);
                peak = fmax(peak, tr.sagittal_deg);
            }
            sw_lo = fmin(sw_lo, peak);
            sw_hi = fmax(sw_hi, peak);
        }
    }
    snprintf(detail, sizeof detail, "heel strike %.1f..%.1f, toe-off %.1f..%.1f, swing max %.1f..%.1f deg", hs_lo, hs_hi, to_lo,
             to_hi, sw_lo, sw_hi);
    return hs_lo > 17.0 && hs_hi < 24.0 && to_lo > -50.0 && to_hi < -40.0 && sw_lo > 26.0 && sw_hi < 34.0;
}

/* Twist at heel strike: the set value in bout 1 of walk-twist, ~0 in bout 2 and in walk-normal. */
static int twist_case(const double twist_deg)
{
    const motion_t mt = model(MOTION_WALK_TWIST, twist_deg, 4);
    const motion_t mn = model(MOTION_WALK_NORMAL, twist_deg, 4);
    double err1 = 0.0, abs2 = 0.0, abs_n = 0.0;
    for (int k = 1; k <= MOTION_STRIDES; k++) {
        motion_stride_t st;
        motion_truth_t tr;
        motion_get_stride(&mt, 1, k, &st);
        motion_at(&mt, st.heel_strike_s, &tr);
        err1 = fmax(err1, fabs(tr.twist_deg - twist_deg));
        motion_get_stride(&mt, 2, k, &st);
        motion_at(&mt, st.heel_strike_s, &tr);
        abs2 = fmax(abs2, fabs(tr.twist_deg));
        for (int b = 1; b <= 2; b++) {
            motion_get_stride(&mn, b, k, &st);
            motion_at(&mn, st.heel_strike_s, &tr);
            abs_n = fmax(abs_n, fabs(tr.twist_deg));
        }
    }
    snprintf(detail, sizeof detail, "bout 1 |twist - %.1f| <= %.3f, bout 2 |twist| <= %.3f, walk-normal |twist| <= %.3f deg",
             twist_deg, err1, abs2, abs_n);
    return err1 < 0.5 && abs2 < 0.5 && abs_n < 0.5;
}
static int case_twist_10(void) { return twist_case(10.0); }
static int case_twist_neg(void) { return twist_case(-7.5); }

/* The twist is in the attitude: walk-twist = walk-normal turned about the sensor x axis by the set twist. */
static int case_twist_in_attitude(void)
{
    const double set = 12.0;
    const motion_t mt = model(MOTION_WALK_TWIST, set, 5);
    const motion_t mn = model(MOTION_WALK_NORMAL, set, 5);
    double err = 0.0, off_axis = 0.0, err2 = 0.0;
    for (int b = 1; b <= 2; b++) {
        for (int k = 1; k <= MOTION_STRIDES; k++) {
            motion_stride_t st;
            motion_get_stride(&mt, b, k, &st);
            motion_truth_t a, c;
            motion_at(&mn, st.heel_strike_s, &a);
            motion_at(&mt, st.heel_strike_s, &c);
            double d[4];
            qdiff(a.q, c.q, d);
            const double about_x_deg = 2.0 * atan2(d[1], d[0]) / DEG;
            off_axis = fmax(off_axis, fmax(fabs(d[2]), fabs(d[3])));
            if (b == 1) err = fmax(err, fabs(about_x_deg - set));
            else err2 = fmax(err2, fabs(about_x_deg));
        }
    }
    snprintf(detail, sizeof detail, "bout 1 twist-normal about x: |d - %.0f| <= %.2g deg; bout 2 <= %.2g deg; off-axis %.2g", set, err,
             err2, off_axis);
    return err < 1e-9 && err2 < 1e-9 && off_axis < 1e-12;
}

/* Integrating the reported rate reproduces the reported attitude (RK4 at 1 kHz over the whole walk). */
static int integrate_case(const motion_scenario_t sc)
{
    const motion_t m = model(sc, 10.0, 6);
    const double dt = 0.001;
    motion_truth_t tr, mid, end;
    motion_at(&m, 0.0, &tr);
    double q[4], w0[3];
    memcpy(q, tr.q, sizeof q);
    memcpy(w0, tr.gyro_rad_s, sizeof w0);
    double worst = 0.0, norm_err = 0.0;
    const long n = (long)(motion_duration_s(&m) / dt);
    for (long i = 0; i < n; i++) {
        const double t = i * dt;
        motion_at(&m, t + 0.5 * dt, &mid);
        motion_at(&m, t + dt, &end);
        double k1[4], k2[4], k3[4], k4[4], x[4];
        qdot(q, w0, k1);
        for (int j = 0; j < 4; j++) x[j] = q[j] + 0.5 * dt * k1[j];
        qdot(x, mid.gyro_rad_s, k2);
        for (int j = 0; j < 4; j++) x[j] = q[j] + 0.5 * dt * k2[j];
        qdot(x, mid.gyro_rad_s, k3);
        for (int j = 0; j < 4; j++) x[j] = q[j] + dt * k3[j];
        qdot(x, end.gyro_rad_s, k4);
        double nq = 0.0;
        for (int j = 0; j < 4; j++) {
            q[j] += dt / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
            nq += q[j] * q[j];
        }
        for (int j = 0; j < 4; j++) q[j] /= sqrt(nq);
        memcpy(w0, end.gyro_rad_s, sizeof w0);
        worst = fmax(worst, qangle(q, end.q));
        norm_err = fmax(norm_err, fabs(sqrt(end.q[0] * end.q[0] + end.q[1] * end.q[1] + end.q[2] * end.q[2] + end.q[3] * end.q[3]) - 1.0));
    }
    snprintf(detail, sizeof detail, "max |integrated - q| %.2g deg over %.1f s; max | |q| - 1 | %.2g", worst / DEG, n * dt, norm_err);
    return worst / DEG < 0.1 && norm_err < 1e-12;
}
static int case_integrate_twist(void) { return integrate_case(MOTION_WALK_TWIST); }
static int case_integrate_normal(void) { return integrate_case(MOTION_WALK_NORMAL); }
static int case_integrate_wave(void) { return integrate_case(MOTION_WAVE); }

/* The specific force is a - g in sensor axes: rotating it to the world, adding g and integrating gives
 * the sensor velocity, back to 0 after each bout, and each bout travels its stride lengths along its heading. */
static int case_accel_integrates(void)
{
    const motion_t m = model(MOTION_WALK_TWIST, 10.0, 7);
    const double dt = 0.001;
    double v[3] = { 0.0, 0.0, 0.0 }, x[3] = { 0.0, 0.0, 0.0 }, a_prev[3] = { 0.0, 0.0, 0.0 }, v_err = 0.0;
    double bout_x[3] = { 0.0, 0.0, 0.0 };
    int prev_bout = 0;
    const long n = (long)(motion_duration_s(&m) / dt);
    for (long i = 0; i <= n; i++) {
        motion_truth_t tr;
        motion_at(&m, i * dt, &tr);
        double a[3];
        linear_accel(&tr, a);
        for (int j = 0; j < 3; j++) {
            if (i > 0) {
                const double v_old = v[j];
                v[j] += 0.5 * dt * (a[j] + a_prev[j]);
                x[j] += 0.5 * dt * (v[j] + v_old);
            }
            a_prev[j] = a[j];
            v_err = fmax(v_err, fabs(v[j] - tr.vel_m_s[j]));
        }
        if (tr.bout != prev_bout) {
            if (prev_bout != 0) bout_x[prev_bout] = x[0];
            else x[0] = x[1] = x[2] = 0.0;
        }
        prev_bout = tr.bout;
    }
    double len[3] = { 0.0, 0.0, 0.0 };
    for (int b = 1; b <= 2; b++) {
        for (int k = 1; k <= MOTION_STRIDES; k++) {
            motion_stride_t st;
            motion_get_stride(&m, b, k, &st);
            len[b] += st.length_m;
        }
    }
    const double r1 = bout_x[1] / len[1], r2 = -bout_x[2] / len[2];
    snprintf(detail, sizeof detail, "max |v_int - v| %.2g m/s, final |v| %.2g; bout 1 %+.2f m (%.2f of strides), bout 2 %+.2f m (%.2f)",
             v_err, sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]), bout_x[1], r1, bout_x[2], r2);
    return v_err < 1e-3 && fabs(v[0]) + fabs(v[1]) + fabs(v[2]) < 1e-3 && r1 > 0.97 && r1 < 1.03 && r2 > 0.97 && r2 < 1.03;
}

/* The sensor rides on the shank: its velocity is the knee's plus w x r for the documented lever arm. */
static int case_lever_arm(void)
{
    const motion_t m = model(MOTION_WALK_TWIST, 10.0, 7);
    const double r[3] = { MOTION_SENSOR_X_M, MOTION_SENSOR_Y_M, 0.0 };
    double err = 0.0, peak = 0.0;
    for (double t = 0.0; t < motion_duration_s(&m); t += 0.005) {
        motion_truth_t tr;
        motion_at(&m, t, &tr);
        const double *w = tr.gyro_rad_s;
        const double wr[3] = { w[1] * r[2] - w[2] * r[1], w[2] * r[0] - w[0] * r[2], w[0] * r[1] - w[1] * r[0] };
        double u[3];
        qrot(tr.q, wr, u);
        for (int j = 0; j < 3; j++) err = fmax(err, fabs(tr.vel_m_s[j] - tr.knee_vel_m_s[j] - u[j]));
        peak = fmax(peak, sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]));
    }
    snprintf(detail, sizeof detail, "max |v - v_knee - R (w x r)| %.2g m/s, lever-arm speed up to %.2f m/s", err, peak);
    return err < 1e-12 && peak > 0.3;
}

/* Standing: no rate, and the accelerometer reads +g along sensor x (up the shank), e2 forward along world x. */
static int case_rest_mount(void)
{
    const motion_t m = model(MOTION_WALK_TWIST, 10.0, 1);
    const double times[] = { 0.0, 1.5, 2.9, motion_duration_s(&m) - 0.5, motion_duration_s(&m) + 10.0 };
    double werr = 0.0, aerr = 0.0, e2err = 0.0;
    for (int i = 0; i < 5; i++) {
        motion_truth_t tr;
        motion_at(&m, times[i], &tr);
        const double turned = i >= 3 ? -1.0 : 1.0;  /* after the turn e2 points along -x */
        const double want_a[3] = { G_M_S2, 0.0, 0.0 }, y[3] = { 0.0, 1.0, 0.0 };
        double e2[3];
        qrot(tr.q, y, e2);
        for (int j = 0; j < 3; j++) {
            werr = fmax(werr, fabs(tr.gyro_rad_s[j]));
            aerr = fmax(aerr, fabs(tr.accel_m_s2[j] - want_a[j]));
        }
        e2err = fmax(e2err, fabs(e2[0] - turned) + fabs(e2[1]) + fabs(e2[2]));
    }
    snprintf(detail, sizeof detail, "max |w| %.2g rad/s, |f - (g,0,0)| %.2g m/s^2, |e2 - heading| %.2g", werr, aerr, e2err);
    return werr < 1e-12 && aerr < 1e-6 && e2err < 1e-9;
}

/* At every instant the accelerometer agrees with q and gravity to first order: its gravity share is
 * R^T (0,0,g) and the rest is bounded like walking (under 2 g of linear acceleration). */
static int case_accel_plausible(void)
{
    const motion_t m = model(MOTION_WALK_NORMAL, 0.0, 8);
    double lin_max = 0.0;
    for (double t = 0.0; t < motion_duration_s(&m); t += 0.002) {
        motion_truth_t tr;
        motion_at(&m, t, &tr);
        double a[3];
        linear_accel(&tr, a);
        lin_max = fmax(lin_max, sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]));
    }
    snprintf(detail, sizeof detail, "max linear acceleration %.2f m/s^2", lin_max);
    return lin_max > 3.0 && lin_max < 2.0 * G_M_S2;
}

/* The turn is 180 deg about world vertical: the rate integrates to pi and stays on sensor x (vertical). */
static int case_turn(void)
{
    const motion_t m = model(MOTION_WALK_NORMAL, 0.0, 1);
    motion_stride_t last1, first2;
    motion_get_stride(&m, 1, MOTION_STRIDES, &last1);
    motion_get_stride(&m, 2, 1, &first2);
    double angle = 0.0, off = 0.0, peak = 0.0;
    const double dt = 0.001;
    for (double t = last1.end_s + 0.1; t < first2.toe_off_s - 1.0; t += dt) {
        motion_truth_t tr;
        motion_at(&m, t, &tr);
        angle += tr.gyro_rad_s[0] * dt;
        off = fmax(off, fabs(tr.gyro_rad_s[1]) + fabs(tr.gyro_rad_s[2]));
        peak = fmax(peak, fabs(tr.gyro_rad_s[0]));
    }
    snprintf(detail, sizeof detail, "turned %.3f deg, off-axis %.2g rad/s, peak %.2f rad/s", angle / DEG, off, peak);
    return fabs(angle / DEG - 180.0) < 0.1 && off < 1e-12 && peak < 4.0;
}

/* The protocol's timeline: stand 3 s, bout, stand 2 s, turn 2.5 s, stand 2 s, bout, stand 3 s. */
static int case_timeline(void)
{
    const motion_t m = model(MOTION_WALK_TWIST, 10.0, 9);
    motion_stride_t a, b, c, d;
    motion_get_stride(&m, 1, 1, &a);
    motion_get_stride(&m, 1, MOTION_STRIDES, &b);
    motion_get_stride(&m, 2, 1, &c);
    motion_get_stride(&m, 2, MOTION_STRIDES, &d);
    /* the first movement starts one stance before the first toe-off */
    double first_move = -1.0;
    for (double t = 0.0; t < a.toe_off_s && first_move < 0.0; t += 0.001) {
        motion_truth_t tr;
        motion_at(&m, t, &tr);
        if (fabs(tr.gyro_rad_s[0]) + fabs(tr.gyro_rad_s[1]) + fabs(tr.gyro_rad_s[2]) > 1e-9) first_move = t;
    }
    const double gap = c.toe_off_s - b.end_s, tail = motion_duration_s(&m) - d.end_s;
    snprintf(detail, sizeof detail, "moves at %.2f s, bout 1 ends %.2f s, %.2f s to the next toe-off, %.2f s standing at the end, %.1f s total",
             first_move, b.end_s, gap, tail, motion_duration_s(&m));
    return first_move > 2.99 && first_move < 3.05 && gap > 6.5 && gap < 7.5 && fabs(tail - 3.0) < 1e-9 &&
           motion_duration_s(&m) > 40.0 && motion_duration_s(&m) < 55.0;
}

/* Seeded variability: strides differ within a run, runs differ between seeds, a seed repeats exactly. */
static int case_variability(void)
{
    const motion_t a = model(MOTION_WALK_NORMAL, 0.0, 11), b = model(MOTION_WALK_NORMAL, 0.0, 11), c = model(MOTION_WALK_NORMAL, 0.0, 12);
    double pmin = 1e9, pmax = 0.0, amin = 1e9, amax = 0.0, tmax = 0.0;
    int same = 1, differ = 0;
    for (int k = 1; k <= MOTION_STRIDES; k++) {
        motion_stride_t sa, sb, sc;
        motion_get_stride(&a, 1, k, &sa);
        motion_get_stride(&b, 1, k, &sb);
        motion_get_stride(&c, 1, k, &sc);
        pmin = fmin(pmin, sa.period_s);
        pmax = fmax(pmax, sa.period_s);
        amin = fmin(amin, sa.amplitude);
        amax = fmax(amax, sa.amplitude);
        tmax = fmax(tmax, fabs(sa.twist_deg));
        same &= sa.period_s == sb.period_s && sa.heel_strike_s == sb.heel_strike_s;
        differ |= sa.period_s != sc.period_s;
    }
    motion_truth_t ta, tb;
    motion_at(&a, 20.123, &ta);
    motion_at(&b, 20.123, &tb);
    same &= memcmp(&ta, &tb, sizeof ta) == 0;
    snprintf(detail, sizeof detail, "period %.3f..%.3f s, amplitude %.3f..%.3f, twist noise <= %.2f deg", pmin, pmax, amin, amax, tmax);
    return same && differ && pmax - pmin > 0.01 && amax - amin > 0.01 && tmax > 0.01 && tmax < 0.5;
}

/* The second bout is the same straight walk in both scenarios; walk-twist with twist 0 is walk-normal. */
static int case_scenarios_relate(void)
{
    const motion_t t10 = model(MOTION_WALK_TWIST, 10.0, 13), t0 = model(MOTION_WALK_TWIST, 0.0, 13), n = model(MOTION_WALK_NORMAL, 10.0, 13);
    motion_stride_t s2;
    motion_get_stride(&n, 2, 1, &s2);
    double bout2 = 0.0, zero = 0.0;
    for (double t = 0.0; t < motion_duration_s(&n); t += 0.01) {
        motion_truth_t a, b, c;
        motion_at(&t10, t, &a);
        motion_at(&t0, t, &b);
        motion_at(&n, t, &c);
        if (t > s2.toe_off_s - 1.0) bout2 = fmax(bout2, qangle(a.q, c.q));
        zero = fmax(zero, qangle(b.q, c.q));
    }
    snprintf(detail, sizeof detail, "bout 2 twist vs normal %.2g rad, twist 0 vs normal %.2g rad", bout2, zero);
    return bout2 < 1e-12 && zero < 1e-12;
}

/* Standstill: 30 s, no rate, constant +g on x. */
static int case_standstill(void)
{
    const motion_t m = model(MOTION_STANDSTILL, 10.0, 1);
    double w = 0.0, a = 0.0;
    int walking = 0;
    for (double t = 0.0; t < 31.0; t += 0.01) {
        motion_truth_t tr;
        motion_at(&m, t, &tr);
        for (int j = 0; j < 3; j++) w = fmax(w, fabs(tr.gyro_rad_s[j]));
        a = fmax(a, fabs(tr.accel_m_s2[0] - G_M_S2) + fabs(tr.accel_m_s2[1]) + fabs(tr.accel_m_s2[2]));
        walking |= tr.step != 0 || tr.bout != 0;
    }
    motion_stride_t st;
    snprintf(detail, sizeof detail, "%.0f s, max |w| %.2g, |f - (g,0,0)| %.2g", motion_duration_s(&m), w, a);
    return motion_duration_s(&m) == 30.0 && w == 0.0 && a < 1e-6 && !walking && motion_get_stride(&m, 1, 1, &st) == -1;
}

/* The wave: still for 3 s, then no rest anywhere (every half second has a swing), brisk peaks, about 1 g
 * of hand motion, no gait fields, and the recording's last sample in a fast swing. */
static int case_wave_never_rests(void)
{
    const motion_t m = model(MOTION_WAVE, 0.0, 1);
    const double end = motion_duration_s(&m);
    double still_w = 0.0, still_a = 0.0, peak = 0.0, lin_max = 0.0, quietest = 1e9, window = 0.0;
    int walking = 0;
    double next_window = 5.0;
    for (double t = 0.0; t <= end + 1e-9; t += 0.002) {
        motion_truth_t tr;
        motion_at(&m, t, &tr);
        const double *w = tr.gyro_rad_s;
        const double rate = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
        double a[3];
        linear_accel(&tr, a);
        if (t < 2.99) {
            still_w = fmax(still_w, rate);
            still_a = fmax(still_a, fabs(tr.accel_m_s2[0] - G_M_S2) + fabs(tr.accel_m_s2[1]) + fabs(tr.accel_m_s2[2]));
        }
        if (t >= 5.0) {
            window = fmax(window, rate);
            if (t >= next_window + 0.5) {
                quietest = fmin(quietest, window);
                window = 0.0;
                next_window += 0.5;
            }
        }
        peak = fmax(peak, rate);
        lin_max = fmax(lin_max, sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]));
        walking |= tr.step != 0 || tr.bout != 0;
    }
    motion_truth_t last;
    motion_at(&m, end, &last);
    const double *w = last.gyro_rad_s;
    const double end_rate = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    motion_stride_t st;
    snprintf(detail, sizeof detail, "%.0f s; still: |w| %.2g, |f - (g,0,0)| %.2g; quietest 0.5 s after 5 s peaks at %.2f rad/s; "
             "peak %.2f rad/s, %.1f m/s^2; last sample %.2f rad/s", end, still_w, still_a, quietest, peak, lin_max, end_rate);
    return end == 90.0 && still_w == 0.0 && still_a < 1e-6 && quietest > 1.0 && peak > 3.0 && peak < 8.0 &&
           lin_max > 3.0 && lin_max < 1.5 * G_M_S2 && end_rate > 2.0 && !walking && motion_get_stride(&m, 1, 1, &st) == -1;
}

/* The wave's specific force, rotated to the world with g removed, integrates to the sensor's velocity. */
static int case_wave_accel_integrates(void)
{
    const motion_t m = model(MOTION_WAVE, 0.0, 2);
    const double dt = 0.001;
    double v[3] = { 0.0, 0.0, 0.0 }, a_prev[3] = { 0.0, 0.0, 0.0 }, err = 0.0, v_peak = 0.0;
    const long n = (long)(motion_duration_s(&m) / dt);
    for (long i = 0; i <= n; i++) {
        motion_truth_t tr;
        motion_at(&m, i * dt, &tr);
        double a[3];
        linear_accel(&tr, a);
        for (int j = 0; j < 3; j++) {
            if (i > 0) v[j] += 0.5 * dt * (a[j] + a_prev[j]);
            a_prev[j] = a[j];
            err = fmax(err, fabs(v[j] - tr.vel_m_s[j]));
            v_peak = fmax(v_peak, fabs(tr.vel_m_s[j]));
        }
    }
    snprintf(detail, sizeof detail, "max |v_int - v| %.2g m/s over %.0f s (speed up to %.2f m/s)", err, n * dt, v_peak);
    return err < 1e-3 && v_peak > 0.3;
}

/* Seeded: a seed repeats the wave exactly, another seed waves differently but as briskly. */
static int case_wave_seeded(void)
{
    const motion_t a = model(MOTION_WAVE, 0.0, 21), b = model(MOTION_WAVE, 0.0, 21), c = model(MOTION_WAVE, 0.0, 22);
    double same = 0.0, apart = 0.0;
    for (double t = 0.0; t < motion_duration_s(&a); t += 0.05) {
        motion_truth_t ta, tb, tc;
        motion_at(&a, t, &ta);
        motion_at(&b, t, &tb);
        motion_at(&c, t, &tc);
        same = fmax(same, qangle(ta.q, tb.q));
        apart = fmax(apart, qangle(ta.q, tc.q));
    }
    snprintf(detail, sizeof detail, "same seed %.2g rad apart, seeds 21 and 22 up to %.1f deg apart", same, apart / DEG);
    return same < 1e-12 && apart / DEG > 10.0;
}

/* motion_sample is the mean of the rate and the specific force over the window before t, and the truth at t. */
static int case_sample_is_the_window_mean(void)
{
    const motion_t walk = model(MOTION_WALK_TWIST, 10.0, 3), wave = model(MOTION_WAVE, 0.0, 3);
    const motion_t *models[2] = { &walk, &wave };
    const double times[] = { 0.004, 6.01, 11.37, 23.5, 41.999 }, window = 0.01;
    double g_err = 0.0, a_err = 0.0, q_err = 0.0;
    for (int mi = 0; mi < 2; mi++) {
        for (int i = 0; i < 5; i++) {
            motion_truth_t s, at;
            motion_sample(models[mi], times[i], window, &s);
            motion_at(models[mi], times[i], &at);
            double g[3] = { 0.0, 0.0, 0.0 }, a[3] = { 0.0, 0.0, 0.0 };
            const int n = 2000;
            for (int k = 0; k < n; k++) {
                motion_truth_t x;
                motion_at(models[mi], times[i] - window + (k + 0.5) * window / n, &x);
                for (int j = 0; j < 3; j++) {
                    g[j] += x.gyro_rad_s[j] / n;
                    a[j] += x.accel_m_s2[j] / n;
                }
            }
            for (int j = 0; j < 3; j++) {
                g_err = fmax(g_err, fabs(s.gyro_rad_s[j] - g[j]));
                a_err = fmax(a_err, fabs(s.accel_m_s2[j] - a[j]));
            }
            q_err = fmax(q_err, qangle(s.q, at.q));
        }
    }
    snprintf(detail, sizeof detail, "vs a 2000-point mean: |rate| %.2g rad/s, |force| %.2g m/s^2; q is the truth at t (%.2g rad)",
             g_err, a_err, q_err);
    return g_err < 1e-6 && a_err < 1e-4 && q_err < 1e-12;
}

/* Sampled that way, one rotation per sample about the sample's rate (the firmware's and the core's step: the rate of
 * sample k turns the interval that ends at t_k) takes the truth at t_(k-1) to the truth at t_k; an instantaneous
 * rate at t_k turns it too early by half a sample, its error growing with the angular acceleration. */
static int case_sampled_rates_follow_the_truth(void)
{
    const motion_t m = model(MOTION_WAVE, 0.0, 4);
    const double dt = 0.01;
    double err_mean = 0.0, err_now = 0.0;
    motion_truth_t prev;
    motion_at(&m, 0.0, &prev);
    const long n = (long)(motion_duration_s(&m) / dt);
    for (long k = 1; k <= n; k++) {
        motion_truth_t s, at;
        motion_sample(&m, k * dt, dt, &s);
        motion_at(&m, k * dt, &at);
        const double *ws[2] = { s.gyro_rad_s, at.gyro_rad_s };
        double *errs[2] = { &err_mean, &err_now };
        for (int v = 0; v < 2; v++) {
            const double *w = ws[v];
            const double rate = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]), half = 0.5 * rate * dt;
            const double f = rate > 0.0 ? sin(half) / rate : 0.0;
            const double e[4] = { cos(half), f * w[0], f * w[1], f * w[2] };
            double q[4];
            qmul(prev.q, e, q);
            *errs[v] = fmax(*errs[v], qangle(q, at.q));
        }
        prev = at;
    }
    snprintf(detail, sizeof detail, "wave at 100 Hz, worst one-step error from the truth: window means %.2g deg, instantaneous "
             "rates %.2g deg", err_mean / DEG, err_now / DEG);
    return err_mean < 0.01 * err_now;
}

/* Bad settings are refused rather than modelled. */
static int case_bad_settings(void)
{
    motion_t m;
    motion_settings_t s = motion_default_settings;
    int ok = motion_init(&m, &s) == 0;
    s.scenario = (motion_scenario_t)7;
    ok &= motion_init(&m, &s) == -1;
    s = motion_default_settings;
    s.twist_deg = 90.0;
    ok &= motion_init(&m, &s) == -1;
    s.twist_deg = NAN;
    ok &= motion_init(&m, &s) == -1;
    motion_stride_t st;
    ok &= motion_init(&m, &motion_default_settings) == 0 && motion_get_stride(&m, 3, 1, &st) == -1 &&
          motion_get_stride(&m, 1, 16, &st) == -1 && motion_get_stride(&m, 1, 0, &st) == -1;
    snprintf(detail, sizeof detail, "unknown scenario, twist 90 and NaN rejected; stride indices checked");
    return ok;
}

static const test_case_t cases[] = {
    { "swing peak rate", case_swing_peak, "the shank's sagittal rate must peak at 3-6 rad/s in swing, as in real gait" },
    { "cadence from gyro", case_cadence, "~1 stride per second and 15 +-1 strides per bout, counted from the signal a detector sees" },
    { "step field", case_step_count, "the stride index ground truth counts 1..15 in each bout and is 0 when not walking" },
    { "sagittal keyframes", case_keyframes, "heel strike ~+20, toe-off ~-45, terminal swing ~+30 deg, like gait-lab shank curves" },
    { "twist 10 at heel strike", case_twist_10, "the habitual bout twists by --twist at heel strike (0.5 deg), the straight bout does not" },
    { "twist -7.5 at heel strike", case_twist_neg, "a negative (outward) twist works the same way" },
    { "twist is in the attitude", case_twist_in_attitude, "the twist must rotate the sensor about its own x (shank) axis, not only a label" },
    { "rate integrates to q (twist)", case_integrate_twist, "gyro_rad_s and q must describe the same motion: < 0.1 deg over the whole walk" },
    { "rate integrates to q (normal)", case_integrate_normal, "the same for the straight scenario, including the 180 deg turn" },
    { "accel integrates to velocity", case_accel_integrates, "specific force in sensor axes with g removed must give the walk's velocity and distance" },
    { "lever arm", case_lever_arm, "the accelerometer sits 0.1 m below the knee, so the shank's rotation adds w x r to its motion" },
    { "rest and mounting", case_rest_mount, "standing reads +g on x (up the shank), no rate, e2 along the walking direction" },
    { "accel magnitude", case_accel_plausible, "walking linear acceleration of a shank is a few m/s^2, not zero and not many g" },
    { "turn in place", case_turn, "the turn is 180 deg about world vertical, which is sensor x while standing" },
    { "protocol timeline", case_timeline, "stand 3 s, walk, stand 2 s, turn 2.5 s, stand 2 s, walk, stand 3 s (the paper's protocol)" },
    { "seeded variability", case_variability, "strides vary with the seed but a seed reproduces the run exactly" },
    { "scenarios relate", case_scenarios_relate, "walk-twist differs from walk-normal only by the twist of bout 1" },
    { "standstill", case_standstill, "the still scenario is 30 s of exactly no motion" },
    { "rate integrates to q (wave)", case_integrate_wave, "the wave's gyro_rad_s and q describe the same motion, like the walks'" },
    { "wave never rests", case_wave_never_rests, "unlike a walk: one rest at the start, then motion to the last sample, as a stick waved by hand" },
    { "wave accel integrates", case_wave_accel_integrates, "the hand's motion is in the specific force: it integrates to the sensor's velocity" },
    { "wave seeded", case_wave_seeded, "each seed is another wave, and a seed reproduces its wave exactly" },
    { "sample = window mean", case_sample_is_the_window_mean, "a sample is the sensor's low-passed reading over its interval, not an instant" },
    { "sampled rates follow the truth", case_sampled_rates_follow_the_truth, "so the sim's truth and its samples agree on when a rate acts, as a real sensor's do" },
    { "bad settings", case_bad_settings, "impossible settings are refused, out-of-range stride queries answer -1" },
};

int main(void)
{
    return test_cases_run("motion", cases, sizeof cases / sizeof cases[0], detail);
}

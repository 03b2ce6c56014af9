/* test_sensor.c: the virtual MPU-6050 (quantisation, saturation, bias, noise) against its settings.
 *
 * Statistics are measured from the counts the sensor returns, with tolerances sized for the sample
 * counts used. Prints one line per case and `sensor: N passed, M failed`; exits 1 on any failure.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sensor.h"
#include "test_cases.h"

#define PI     3.14159265358979323846
#define G_M_S2 9.80665

static char detail[256];

static sensor_t make(const sensor_settings_t *s)
{
    sensor_t x;
    if (sensor_init(&x, s) != 0) fprintf(stderr, "sensor_init failed\n");
    return x;
}

static sensor_settings_t ideal(void)
{
    sensor_settings_t s = sensor_default_settings;
    s.gyro_bias_dps = s.gyro_bias_walk_dps_rt_s = s.gyro_noise_dps = s.accel_noise_m_s2 = 0.0;
    return s;
}

/* An ideal sensor rounds to the nearest count and clamps at the int16 limits (saturation). */
static int case_quantise(void)
{
    static const struct {
        double gyro_dps, accel_g;
        int16_t gyro, accel;
        const char *why;
    } rows[] = {
        { 0.0, 0.0, 0, 0, "zero reads zero" },
        { 1000.0 / 32768.0, 8.0 / 32768.0, 1, 1, "one count is fs / 32768" },
        { 0.49 * 1000.0 / 32768.0, 0.49 * 8.0 / 32768.0, 0, 0, "below half a count rounds down" },
        { 0.51 * 1000.0 / 32768.0, 0.51 * 8.0 / 32768.0, 1, 1, "above half a count rounds up" },
        { -2.6 * 1000.0 / 32768.0, -2.6 * 8.0 / 32768.0, -3, -3, "negative values round to nearest too" },
        { 500.0, 4.0, 16384, 16384, "half scale" },
        { 999.9, 7.999, 32765, 32764, "just under full scale is not saturated" },
        { 1000.0, 8.0, 32767, 32767, "+full scale is 32768 counts: clamps to 32767" },
        { -1000.0, -8.0, -32768, -32768, "-full scale is exactly -32768" },
        { 5000.0, 50.0, 32767, 32767, "far beyond full scale saturates high" },
        { -5000.0, -50.0, -32768, -32768, "and low" },
        { INFINITY, -INFINITY, 32767, -32768, "infinities clamp without undefined conversion" },
        { NAN, NAN, 0, 0, "NaN reads 0 rather than garbage" },
    };
    const sensor_settings_t s = ideal();
    sensor_t x = make(&s);
    int bad = 0;
    char *w = detail;
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
        const double g[3] = { rows[i].gyro_dps * PI / 180.0, 0.0, 0.0 };
        const double a[3] = { 0.0, rows[i].accel_g * G_M_S2, 0.0 };
        int16_t gc[3], ac[3];
        sensor_read(&x, g, a, gc, ac);
        const int ok = gc[0] == rows[i].gyro && ac[1] == rows[i].accel && gc[1] == 0 && gc[2] == 0 && ac[0] == 0 && ac[2] == 0;
        if (!ok) {
            bad++;
            w += snprintf(w, sizeof detail - (size_t)(w - detail), "[%s: got %d / %d] ", rows[i].why, gc[0], ac[1]);
            if (w >= detail + sizeof detail - 1) break;
        }
    }
    if (bad == 0) snprintf(detail, sizeof detail, "%zu rows: rounding, both limits, inf, NaN", sizeof rows / sizeof rows[0]);
    return bad == 0;
}

/* The scales match the protocol's conversions (docs/protocol.md, ranges byte). */
static int case_scales(void)
{
    const sensor_settings_t s = ideal();
    sensor_t x = make(&s);
    const double g = sensor_gyro_lsb_rad_s(&x), a = sensor_accel_lsb_m_s2(&x);
    const double g_want = 1000.0 / 32768.0 * PI / 180.0, a_want = 8.0 * 9.80665 / 32768.0;
    /* counts * scale, re-read, gives the same counts (the CSV round trip) */
    int round_trip = 1;
    for (int c = -32768; c <= 32767; c += 97) {
        const double gv[3] = { c * g, 0.0, 0.0 }, av[3] = { c * a, 0.0, 0.0 };
        int16_t gc[3], ac[3];
        sensor_read(&x, gv, av, gc, ac);
        round_trip &= gc[0] == c && ac[0] == c;
    }
    snprintf(detail, sizeof detail, "gyro %.9g rad/s, accel %.9g m/s^2 per count; counts*scale re-reads exactly: %s", g, a,
             round_trip ? "yes" : "no");
    return fabs(g - g_want) < 1e-18 && fabs(a - a_want) < 1e-15 && round_trip;
}

/* Mean of n still samples on each axis, dps (noise averages out), and the differenced noise rms. */
static void still_stats(sensor_t *x, const int n, double mean_dps[3], double gyro_rms_dps[3], double accel_rms[3])
{
    const double zero[3] = { 0.0, 0.0, 0.0 }, up[3] = { G_M_S2, 0.0, 0.0 };
    const double g_lsb_dps = (double)x->settings.gyro_fs_dps / 32768.0;
    const double a_lsb = sensor_accel_lsb_m_s2(x);
    double sum[3] = { 0 }, d2g[3] = { 0 }, d2a[3] = { 0 };
    int16_t pg[3] = { 0 }, pa[3] = { 0 };
    for (int i = 0; i < n; i++) {
        int16_t g[3], a[3];
        sensor_read(x, zero, up, g, a);
        for (int j = 0; j < 3; j++) {
            sum[j] += g[j] * g_lsb_dps;
            if (i > 0) {
                const double dg = (g[j] - pg[j]) * g_lsb_dps, da = (a[j] - pa[j]) * a_lsb;
                d2g[j] += dg * dg;
                d2a[j] += da * da;
            }
            pg[j] = g[j];
            pa[j] = a[j];
        }
    }
    /* first differences cancel the (slow) bias: var(diff) = 2 var(noise) */
    for (int j = 0; j < 3; j++) {
        mean_dps[j] = sum[j] / n;
        gyro_rms_dps[j] = sqrt(d2g[j] / (2.0 * (n - 1)));
        accel_rms[j] = sqrt(d2a[j] / (2.0 * (n - 1)));
    }
}

/* White noise: 0.05 dps and 0.04 m/s^2 rms at 100 Hz, twice that at 400 Hz (constant density). */
static int noise_case(const uint16_t rate_hz)
{
    sensor_settings_t s = sensor_default_settings;
    s.rate_hz = rate_hz;
    s.seed = 21;
    sensor_t x = make(&s);
    double mean[3], g_rms[3], a_rms[3];
    still_stats(&x, 20000, mean, g_rms, a_rms);
    const double k = sqrt(rate_hz / 100.0);
    /* quantisation adds lsb^2/12: 0.0088 dps for the gyro, 0.0007 m/s^2 for the accelerometer */
    const double g_want = sqrt(pow(0.05 * k, 2) + pow(1000.0 / 32768.0, 2) / 12.0), a_want = 0.04 * k;
    int ok = 1;
    for (int j = 0; j < 3; j++) ok &= fabs(g_rms[j] / g_want - 1.0) < 0.05 && fabs(a_rms[j] / a_want - 1.0) < 0.05;
    snprintf(detail, sizeof detail, "%u Hz: gyro %.4f %.4f %.4f dps (want %.4f), accel %.4f %.4f %.4f m/s^2 (want %.4f)", rate_hz,
             g_rms[0], g_rms[1], g_rms[2], g_want, a_rms[0], a_rms[1], a_rms[2], a_want);
    return ok;
}
static int case_noise_100(void) { return noise_case(100); }
static int case_noise_400(void) { return noise_case(400); }

/* Constant bias: within +-1 dps per axis, different per seed, spread over the range, repeatable. */
static int case_bias(void)
{
    double lo = 1e9, hi = -1e9, sum = 0.0, err = 0.0;
    int n = 0;
    for (uint64_t seed = 1; seed <= 60; seed++) {
        sensor_settings_t s = sensor_default_settings;
        s.seed = seed;
        s.gyro_bias_walk_dps_rt_s = 0.0;
        sensor_t x = make(&s);
        double set[3];
        sensor_get_bias_dps(&x, set);
        double mean[3], g_rms[3], a_rms[3];
        still_stats(&x, 1000, mean, g_rms, a_rms);
        for (int j = 0; j < 3; j++) {
            lo = fmin(lo, mean[j]);
            hi = fmax(hi, mean[j]);
            sum += mean[j];
            err = fmax(err, fabs(mean[j] - set[j]));
            n++;
        }
    }
    sensor_settings_t s = sensor_default_settings;
    s.seed = 5;
    sensor_t a = make(&s), b = make(&s);
    double ba[3], bb[3];
    sensor_get_bias_dps(&a, ba);
    sensor_get_bias_dps(&b, bb);
    snprintf(detail, sizeof detail, "measured bias %.3f .. %.3f dps, mean %.3f, |measured - set| <= %.4f dps", lo, hi, sum / n, err);
    return lo >= -1.02 && hi <= 1.02 && lo < -0.8 && hi > 0.8 && fabs(sum / n) < 0.15 && err < 0.01 && memcmp(ba, bb, sizeof ba) == 0;
}

/* The bias wanders slowly: drift over 300 s has the rms of a 0.005 dps/rt(s) random walk. */
static int case_bias_walk(void)
{
    double sq = 0.0;
    int n = 0;
    for (uint64_t seed = 1; seed <= 40; seed++) {
        sensor_settings_t s = sensor_default_settings;
        s.seed = 100 + seed;
        s.gyro_noise_dps = 0.0;
        s.accel_noise_m_s2 = 0.0;
        sensor_t x = make(&s);
        double b0[3], b1[3];
        sensor_get_bias_dps(&x, b0);
        const double zero[3] = { 0 }, up[3] = { G_M_S2, 0, 0 };
        for (int i = 0; i < 30000; i++) {
            int16_t g[3], a[3];
            sensor_read(&x, zero, up, g, a);
        }
        sensor_get_bias_dps(&x, b1);
        for (int j = 0; j < 3; j++) {
            sq += (b1[j] - b0[j]) * (b1[j] - b0[j]);
            n++;
        }
    }
    const double rms = sqrt(sq / n), want = 0.005 * sqrt(300.0);
    snprintf(detail, sizeof detail, "drift rms over 300 s %.4f dps (want %.4f)", rms, want);
    return fabs(rms / want - 1.0) < 0.25;
}

/* Same seed, same counts; another seed, other counts. */
static int case_deterministic(void)
{
    sensor_settings_t s = sensor_default_settings;
    s.seed = 77;
    sensor_t a = make(&s), b = make(&s);
    s.seed = 78;
    sensor_t c = make(&s);
    const double w[3] = { 1.0, -2.0, 3.0 }, f[3] = { 1.0, 2.0, 9.0 };
    int same = 1, differ = 0;
    for (int i = 0; i < 1000; i++) {
        int16_t ga[3], aa[3], gb[3], ab[3], gc[3], ac[3];
        sensor_read(&a, w, f, ga, aa);
        sensor_read(&b, w, f, gb, ab);
        sensor_read(&c, w, f, gc, ac);
        same &= memcmp(ga, gb, sizeof ga) == 0 && memcmp(aa, ab, sizeof aa) == 0;
        differ |= memcmp(ga, gc, sizeof ga) != 0;
    }
    snprintf(detail, sizeof detail, "seed 77 twice: %s; seed 78: %s", same ? "identical" : "DIFFERENT", differ ? "different" : "IDENTICAL");
    return same && differ;
}

/* Settings the model cannot honour are refused. */
static int case_bad_settings(void)
{
    sensor_t x;
    sensor_settings_t s = sensor_default_settings;
    int ok = sensor_init(&x, &s) == 0;
    s.rate_hz = 0;
    ok &= sensor_init(&x, &s) == -1;
    s = sensor_default_settings;
    s.gyro_fs_dps = 0;
    ok &= sensor_init(&x, &s) == -1;
    s = sensor_default_settings;
    s.gyro_noise_dps = -1.0;
    ok &= sensor_init(&x, &s) == -1;
    s = sensor_default_settings;
    s.accel_noise_m_s2 = NAN;
    ok &= sensor_init(&x, &s) == -1;
    snprintf(detail, sizeof detail, "rate 0, full scale 0, negative and NaN noise");
    return ok;
}

static const test_case_t cases[] = {
    { "quantise and saturate", case_quantise, "counts are round-to-nearest and clamp at -32768..32767 like the chip" },
    { "scales", case_scales, "counts * scale must equal the protocol's conversion, so the CSV replays to the same counts" },
    { "noise at 100 Hz", case_noise_100, "white noise 0.05 dps and 0.04 m/s^2 rms at 100 Hz, as specified" },
    { "noise at 400 Hz", case_noise_400, "a fixed noise density: rms grows with sqrt(rate)" },
    { "constant bias", case_bias, "an uncalibrated MPU-6050 reads about +-1 dps at rest, different per part (seed)" },
    { "bias random walk", case_bias_walk, "the bias drifts slowly, so a tracker's rest re-calibration matters" },
    { "deterministic", case_deterministic, "a seed reproduces a run bit for bit" },
    { "bad settings", case_bad_settings, "impossible settings are refused" },
};

int main(void)
{
    return test_cases_run("sensor", cases, sizeof cases / sizeof cases[0], detail);
}

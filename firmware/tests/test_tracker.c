/* The fixed-point E123 tracker against closed forms and an exact f64
 * Rodrigues integrator fed the same quantised counts minus the same bias. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "gait.h"
#include "ref64.h"
#include "../core/fixed.h"
#include "../core/tracker.h"

#define PI 3.14159265358979323846
#define DEG (180.0 / PI)

/* ---- f64 reference ---- */

static double k_exact(const tracker_settings_t *s)
{
    return s->gyro_fs_dps * PI / 180.0 / 32768.0 / s->rate_hz; /* rad per count per sample */
}

static void ref_step(double e[9], const int32_t rate_q8[3], double k)
{
    double phi[3], r[9], out[9];
    int i;
    for (i = 0; i < 3; i++) {
        phi[i] = rate_q8[i] / 256.0 * k;
    }
    ref64_rodrigues(phi, r);
    ref64_mul(e, r, out);
    memcpy(e, out, sizeof out);
}

static void fixed_to_double(const tracker_t *t, double e[9])
{
    int i;
    for (i = 0; i < 9; i++) {
        e[i] = t->e123_q30[i] / 1073741824.0;
    }
}

/* max |E^T E - I| */
static double ortho_error(const double e[9])
{
    double worst = 0.0;
    int i, j, k;
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            double d = 0.0;
            for (k = 0; k < 3; k++) {
                d += e[3 * i + k] * e[3 * j + k];
            }
            d -= (i == j) ? 1.0 : 0.0;
            worst = fabs(d) > worst ? fabs(d) : worst;
        }
    }
    return worst;
}

/* Q14 quaternion -> rotation matrix, then angle to e */
static double quat_angle_to(const q14_t q14[4], const double e[9])
{
    const double q[4] = { q14[0] / 16384.0, q14[1] / 16384.0, q14[2] / 16384.0, q14[3] / 16384.0 };
    double r[9];
    ref64_from_quat(q, r);
    return ref64_angle_rad(r, e);
}

/* ---- cases ---- */

static void fixed_cases(void)
{
    static const struct {
        q30_t a, b, want;
        const char *why;
    } mul[] = {
        { Q30_ONE, Q30_ONE, Q30_ONE, "1 * 1 = 1 exactly" },
        { Q30_ONE / 2, Q30_ONE / 2, Q30_ONE / 4, "0.5 * 0.5 = 0.25 exactly" },
        { -Q30_ONE, 357913941, -357913941, "sign carries through (-1 * 1/3)" },
        { 1, 1 << 29, 1, "an exact half rounds up (0.5 LSB -> 1)" },
        { -1, 1 << 29, 0, "a negative exact half rounds toward +inf (-0.5 LSB -> 0), not away" },
        { 3, (1 << 29) + 1, 2, "1.5 LSB + a bit rounds to 2: rounding, not truncation" },
        { -Q30_ONE, -Q30_ONE, Q30_ONE, "-1 * -1 = 1" },
    };
    static const struct {
        q30_t x;
        q14_t want;
        const char *why;
    } to14[] = {
        { Q30_ONE, 16384, "1.0 is 16384 in Q14" },
        { -Q30_ONE, -16384, "-1.0 is -16384 in Q14" },
        { 1 << 15, 1, "half a Q14 LSB rounds up" },
        { (1 << 15) - 1, 0, "just under half a Q14 LSB rounds down" },
        { INT32_MAX, 32767, "values near +2 clamp to 32767" },
        { INT32_MIN, -32768, "-2 is -32768, the clamp floor" },
    };
    size_t i;
    for (i = 0; i < sizeof mul / sizeof mul[0]; i++) {
        q30_t got = q30_mul(mul[i].a, mul[i].b);
        check(got == mul[i].want, mul[i].why, "q30_mul(%ld, %ld) = %ld, want %ld", (long)mul[i].a,
              (long)mul[i].b, (long)got, (long)mul[i].want);
    }
    for (i = 0; i < sizeof to14 / sizeof to14[0]; i++) {
        q14_t got = q30_to_q14(to14[i].x);
        check(got == to14[i].want, to14[i].why, "q30_to_q14(%ld) = %d, want %d", (long)to14[i].x, got,
              to14[i].want);
    }
    check(fixed_shr_round(15, 1) == 8 && fixed_shr_round(-15, 1) == -7 && fixed_shr_round32(15, 1) == 8 &&
              fixed_shr_round32(-15, 1) == -7,
          "fixed_shr_round rounds 7.5 to 8 and -7.5 to -7 (halves toward +inf)", "%ld %ld",
          (long)fixed_shr_round(15, 1), (long)fixed_shr_round(-15, 1));
    check(fixed_shr_round((int64_t)3 << 40, 40) == 3 && fixed_mul_32x32(INT32_MIN, INT32_MIN) == (int64_t)1 << 62 &&
              fixed_mul_16x16(INT16_MIN, INT16_MIN) == (int32_t)1 << 30,
          "the multiply helpers keep full precision at their extremes", "mismatch");
}

static void init_cases(void)
{
    static const struct {
        uint16_t rate_hz, gyro_fs_dps;
        int want;
        const char *why;
    } cases[] = {
        { 100, 1000, 0, "the default, 100 Hz at 1000 dps (0.175 rad per sample at full scale)" },
        { 0, 1000, -1, "a zero rate is impossible" },
        { 100, 0, -1, "a zero full scale is impossible" },
        { 100, 2000, 0, "2000 dps at 100 Hz is 0.349 rad per sample: inside the series range" },
        { 99, 2000, -1, "2000 dps at 99 Hz is 0.353 rad per sample: beyond 0.35, rejected" },
        { 50, 1000, 0, "1000 dps at 50 Hz: 0.349 rad, accepted" },
        { 49, 1000, -1, "1000 dps at 49 Hz: 0.356 rad, rejected" },
        { 13, 250, 0, "250 dps at 13 Hz: 0.336 rad, accepted" },
        { 12, 250, -1, "250 dps at 12 Hz: 0.364 rad, rejected" },
        { 10, 2000, -1, "2000 dps at 10 Hz: 3.5 rad per sample, far beyond" },
        { 1000, 2000, 0, "1000 Hz at 2000 dps: a small k" },
        { 65535, 1, 0, "the smallest k the settings can express still normalises" },
        { 1, 1, 0, "1 dps at 1 Hz: the slowest rate" },
    };
    size_t i;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        tracker_settings_t s;
        tracker_t t;
        int rc;
        s.rate_hz = cases[i].rate_hz;
        s.gyro_fs_dps = cases[i].gyro_fs_dps;
        rc = tracker_init(&t, &s);
        if (rc != cases[i].want) {
            check(0, cases[i].why, "tracker_init(%u Hz, %u dps) = %d, want %d", s.rate_hz, s.gyro_fs_dps, rc,
                  cases[i].want);
            continue;
        }
        if (rc == 0) {
            /* the scale k: one full-scale sample about z turns by exactly 32768 k */
            const int32_t rate_q8[3] = { 0, 0, TRACKER_RATE_Q8_MAX };
            double want = 32768.0 * k_exact(&s), got, tol;
            tracker_update(&t, rate_q8);
            got = atan2(t.e123_q30[1] / 1073741824.0, t.e123_q30[0] / 1073741824.0);
            tol = fmax(1e-8 * want, 4.0 / 1073741824.0);
            check(fabs(got - want) <= tol, cases[i].why, "one full-scale sample: %.12g rad, want %.12g", got, want);
        } else {
            check(1, cases[i].why, "rejected");
        }
    }
    check(tracker_default_settings.rate_hz == 100 && tracker_default_settings.gyro_fs_dps == 1000,
          "the default settings are 100 Hz and 1000 dps", "%u Hz %u dps", tracker_default_settings.rate_hz,
          tracker_default_settings.gyro_fs_dps);
}

static void rest_identity_case(void)
{
    tracker_t t;
    const int32_t zero[3] = { 0, 0, 0 };
    q14_t e14[9], q14[4];
    int i, exact = 1;
    tracker_init(&t, &tracker_default_settings);
    for (i = 0; i < 100000; i++) {
        tracker_update(&t, zero);
    }
    for (i = 0; i < 9; i++) {
        exact &= t.e123_q30[i] == ((i % 4 == 0) ? Q30_ONE : 0);
    }
    check(exact, "at rest (zero rate) E123 stays exactly the identity for 1000 s", "e1x %ld e1y %ld",
          (long)t.e123_q30[0], (long)t.e123_q30[1]);
    tracker_get_e123_q14(&t, e14);
    tracker_get_quat_q14(&t, q14);
    check(e14[0] == 16384 && e14[4] == 16384 && e14[8] == 16384 && e14[1] == 0 && e14[3] == 0 && e14[7] == 0,
          "identity reads out as 16384 on the diagonal in Q14", "%d %d %d", e14[0], e14[4], e14[8]);
    check(q14[0] == 16384 && q14[1] == 0 && q14[2] == 0 && q14[3] == 0, "identity is the quaternion (1, 0, 0, 0)",
          "%d %d %d %d", q14[0], q14[1], q14[2], q14[3]);
}

static void single_axis_cases(void)
{
    static const struct {
        uint16_t rate_hz, gyro_fs_dps;
        int32_t rate_q8[3];
        int n;
        double max_err_rad; /* about 2x what was measured */
        const char *why;
    } cases[] = {
        { 100, 1000, { 754975, 0, 0 }, 100, 1e-7, "about 90 deg about x at 90 dps" },
        { 100, 1000, { 0, -754975, 0 }, 100, 1e-7, "about -90 deg about y" },
        { 100, 1000, { 0, 0, 754975 }, 200, 2e-7, "about 180 deg about z" },
        { 100, 1000, { 0, 0, -754975 }, 300, 3e-7, "about 270 deg the other way about z" },
        { 100, 1000, { 32767 * 256, 0, 0 }, 36, 1e-7, "a full turn about x at full scale (0.175 rad per sample)" },
        { 100, 2000, { 0, 32767 * 256, 0 }, 18, 1e-7,
          "full scale at 2000 dps: 0.349 rad per sample, the series' edge" },
        { 100, 2000, { TRACKER_RATE_Q8_MAX, TRACKER_RATE_Q8_MAX, TRACKER_RATE_Q8_MAX }, 100, 2e-7,
          "all three axes at full scale, 0.605 rad per sample about the diagonal: the largest step" },
        { 100, 2000, { -TRACKER_RATE_Q8_MAX, TRACKER_RATE_Q8_MAX, -TRACKER_RATE_Q8_MAX }, 37, 1e-7,
          "the largest step about another diagonal" },
        { 13, 250, { 0, 0, 30000 * 256 }, 20, 1e-7, "250 dps at 13 Hz: 0.31 rad per sample" },
        { 100, 1000, { 0, 0, 1 }, 200000, 1e-7,
          "one Q8 LSB of rate (22 Q30 LSB per sample) for 2000 s: the carried remainder keeps it unbiased" },
        { 100, 1000, { 77, -300, 5000 }, 1000, 8e-7,
          "a slow steady rate about a skew axis (worst case: rounding of M repeats, 0.4 LSB per sample)" },
        { 1000, 2000, { 1000 * 256, 2000 * 256, -3000 * 256 }, 1000, 1e-6, "1 kHz sampling: many small steps" },
    };
    size_t c;
    for (c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        tracker_settings_t s;
        tracker_t t;
        double phi[3], total[3], r[9], e[9], w, ang, err, orth, qerr;
        q14_t q14[4];
        int i;
        s.rate_hz = cases[c].rate_hz;
        s.gyro_fs_dps = cases[c].gyro_fs_dps;
        if (tracker_init(&t, &s) != 0) {
            check(0, cases[c].why, "tracker_init rejected the case's settings");
            continue;
        }
        for (i = 0; i < cases[c].n; i++) {
            tracker_update(&t, cases[c].rate_q8);
        }
        for (i = 0; i < 3; i++) {
            phi[i] = cases[c].rate_q8[i] / 256.0 * k_exact(&s);
            total[i] = phi[i] * cases[c].n;
        }
        ref64_rodrigues(total, r); /* constant axis: the closed form is one rotation */
        fixed_to_double(&t, e);
        err = ref64_angle_rad(e, r);
        orth = ortho_error(e);
        tracker_get_quat_q14(&t, q14);
        qerr = quat_angle_to(q14, r);
        ang = sqrt(total[0] * total[0] + total[1] * total[1] + total[2] * total[2]);
        w = cos(ang / 2.0);
        check(err < cases[c].max_err_rad && orth < 1e-8 && qerr < 2e-4 && (q14[0] >= 0 || fabs(w) < 1e-4), cases[c].why,
              "%.3f deg: error %.3g rad, orthonormality %.3g, quaternion error %.3g rad (w %d)", ang * DEG, err,
              orth, qerr, q14[0]);
    }
    /* clamping: a rate beyond full scale turns like full scale */
    {
        tracker_t a, b;
        const int32_t huge[3] = { INT32_MAX, INT32_MIN, 0 };
        const int32_t fs[3] = { TRACKER_RATE_Q8_MAX, -TRACKER_RATE_Q8_MAX, 0 };
        tracker_init(&a, &tracker_default_settings);
        tracker_init(&b, &tracker_default_settings);
        tracker_update(&a, huge);
        tracker_update(&b, fs);
        check(memcmp(a.e123_q30, b.e123_q30, sizeof a.e123_q30) == 0,
              "rates beyond the full scale are clamped to it, never overflow", "e1y %ld vs %ld", (long)a.e123_q30[1],
              (long)b.e123_q30[1]);
    }
}

static void walk_case(void)
{
    const int16_t bias_counts[3] = { 31, -18, 9 };
    const int32_t bias_q8[3] = { 31 * 256 + 77, -18 * 256 - 40, 9 * 256 + 3 }; /* an estimate, not exact */
    tracker_t t;
    double ref[9], e[9], k = k_exact(&tracker_default_settings);
    double max_err = 0.0, max_orth = 0.0, max_qerr = 0.0, peak_rate = 0.0, end_angle;
    int n = (int)(GAIT_DURATION_S * 100.0), i, j, w_negative = 0;

    gait_init(7u);
    tracker_init(&t, &tracker_default_settings);
    ref64_identity(ref);
    for (i = 0; i < n; i++) {
        int16_t gyro[3], accel[3];
        int32_t rate_q8[3];
        double w[3];
        gait_counts(i / 100.0, bias_counts, 0.05, gyro, accel);
        gait_rate(i / 100.0, w);
        peak_rate = fmax(peak_rate, fabs(w[2]));
        for (j = 0; j < 3; j++) {
            rate_q8[j] = (int32_t)gyro[j] * 256 - bias_q8[j];
        }
        tracker_update(&t, rate_q8);
        ref_step(ref, rate_q8, k);
        fixed_to_double(&t, e);
        max_err = fmax(max_err, ref64_angle_rad(e, ref));
        max_orth = fmax(max_orth, ortho_error(e));
        if (i % 10 == 0) {
            q14_t q14[4];
            tracker_get_quat_q14(&t, q14);
            max_qerr = fmax(max_qerr, quat_angle_to(q14, e));
            w_negative += q14[0] < 0;
        }
    }
    ref64_identity(e);
    end_angle = ref64_angle_rad(ref, e);
    printf("measured: 60 s walk vs f64: max error %.3g deg, max |E^T E - I| %.3g, quaternion %.3g deg, "
           "sagittal peak %.2f rad/s, final attitude %.1f deg from the start\n",
           max_err * DEG, max_orth, max_qerr * DEG, peak_rate, end_angle * DEG);
    check(peak_rate >= 3.0 && peak_rate <= 6.0 && end_angle > 10.0 / DEG,
          "the test walk is realistic: swing peaks within 3-6 rad/s and the attitude ends far from the start",
          "peak %.2f rad/s, end %.1f deg", peak_rate, end_angle * DEG);
    check(max_err < 0.05 / DEG, "60 s of walking at 100 Hz stays within 0.05 deg of the exact f64 integration",
          "max error %.4g deg", max_err * DEG);
    check(max_err < 0.0005 / DEG,
          "fixed-point rounding stays 100x inside that budget (0.0005 deg), leaving room for ports",
          "max error %.4g deg", max_err * DEG);
    check(max_orth < 1e-8, "re-orthonormalisation keeps max |E^T E - I| below 1e-8 throughout",
          "max %.3g", max_orth);
    check(max_qerr < 0.02 / DEG && w_negative == 0,
          "the Q14 quaternion is the same rotation as E123 (Q14 rounding only) with w >= 0",
          "max %.4g deg, %d negative w", max_qerr * DEG, w_negative);

    tracker_reset(&t);
    fixed_to_double(&t, e);
    ref64_identity(ref);
    check(ref64_angle_rad(e, ref) == 0.0 && t.e123_q30[0] == Q30_ONE, "tracker_reset returns E123 to the identity",
          "e1x %ld", (long)t.e123_q30[0]);
}

static void reversal_case(void)
{
    tracker_t t;
    const int32_t fwd[3] = { 12345 * 256, -2222 * 256, 7000 * 256 };
    const int32_t back[3] = { -12345 * 256, 2222 * 256, -7000 * 256 };
    double e[9], id[9];
    int i;
    tracker_init(&t, &tracker_default_settings);
    for (i = 0; i < 500; i++) {
        tracker_update(&t, fwd);
    }
    for (i = 0; i < 500; i++) {
        tracker_update(&t, back);
    }
    fixed_to_double(&t, e);
    ref64_identity(id);
    check(ref64_angle_rad(e, id) < 1e-6, "turning about an axis and back returns to the start (1e-6 rad)",
          "%.3g rad", ref64_angle_rad(e, id));
}

int main(void)
{
    fixed_cases();
    init_cases();
    rest_identity_case();
    single_axis_cases();
    walk_case();
    reversal_case();
    return check_finish("tracker");
}

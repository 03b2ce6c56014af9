/* main.c: pitatto-sim, the virtual sensor: its options, then the run. A motion model (or a recording,
 * read by csv_input.c, the one CSV reader of the host tools) feeds the MPU-6050-like sensor model,
 * whose counts run through the same firmware core as a real board; stdout gets the wire protocol
 * bytes (or a CSV of the counts and the ground truth). Usage: see usage_text or --help.
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../../core/pitatto.h"
#include "csv_input.h"
#include "motion.h"
#include "rng.h"
#include "sensor.h"

#define PROG "pitatto-sim"
#define EXIT_USAGE 2
#define GYRO_FS_DPS 1000u
#define ACCEL_FS_G 8u
#define G_M_S2 9.80665
#define SECONDS_MAX 1.0e6

static const char usage_text[] =
    "usage: " PROG " [options] > out\n"
    "\n"
    "The Pitatto virtual sensor: a shank-mounted gyro + accelerometer (+-1000 dps, +-8 g, auto-ranging to\n"
    "+-2000 dps and +-16 g in the bin format, as the firmware does) walking the\n"
    "paper's protocol, run through the real firmware core. stdout gets data only; messages go to stderr.\n"
    "\n"
    "  --scenario NAME   standstill | walk-normal | walk-twist | wave | csv:FILE  (default walk-normal)\n"
    "                    walk-*: stand 3 s, 15 strides, stand 2 s, turn 180 deg, stand 2 s, 15 strides\n"
    "                    back, stand 3 s; walk-twist twists the shank in swing on the first bout only.\n"
    "                    wave: a stick held in the hand, still 3 s, then waved (up to ~5 rad/s, ~1 g)\n"
    "                    with no rest for 87 s; it ends mid-swing, and waves on past its end.\n"
    "                    csv:FILE replays a recording: header with t,gx,gy,gz (s, rad/s) and optionally\n"
    "                    ax,ay,az (m/s^2; else 0,0,9.80665); resampled to --rate by linear interpolation;\n"
    "                    FILE.gz is read through zlib; quantised without added noise or bias.\n"
    "  --seconds N       length (default: the whole scenario or file); past its end the leg stands still\n"
    "  --rate HZ         sample rate, 10..1000 (default 100; the bin format needs >= 50 at 1000 dps)\n"
    "  --drop P          bin only: lose each frame with probability P, 0..1 (default 0), like a lossy\n"
    "                    radio; the device's sequence numbers still advance. Ignored for csv.\n"
    "  --link NAME       bin only: the frame type and frame rate the firmware picks for that link\n"
    "                    (docs/links.md): usb, hc05, nus (full frames, 100 Hz), hm10-115200 (compact,\n"
    "                    50 Hz), hm10-9600 (compact, 25 Hz); default usb. The tracker runs at --rate.\n"
    "  --seed S          seed of the stride variability, sensor bias and noise, and drops (default 1)\n"
    "  --twist DEG       walk-twist: twist at heel strike in the first bout, -45..45 (default 10)\n"
    "  --format F        bin: protocol v1 bytes (docs/protocol.md): boot, then one sample frame per\n"
    "                    sample and an info frame every second (default)\n"
    "                    csv: t,gx,gy,gz,ax,ay,az,qw,qx,qy,qz,step,bout,twist_deg, one row per sample;\n"
    "                    gyro and accel are the quantised counts times their scale, so the file replays\n"
    "                    to the same counts; q (w x y z, sensor -> world), step, bout and twist are the\n"
    "                    model's truth (passed through from a csv:FILE that has them, else empty)\n"
    "                    events: the model's gait events, bout,stride,toe_off_s,heel_strike_s,end_s,\n"
    "                    twist_deg, one row per stride (toe-off = the shank angle's minimum, heel strike\n"
    "                    = phase 0.40; header only for standstill and wave; not for csv:FILE)\n"
    "  --help            this text\n";

/* ---- messages and output ---------------------------------------------------------------------- */

static void die(const int code, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs(PROG ": ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
    exit(code);
}

/* The reader went away (EPIPE): that is a normal end for a stream, leave quietly. */
static void check_stdout(void)
{
    if (!ferror(stdout)) return;
    if (errno == EPIPE) exit(0);
    die(1, "write error: %s", strerror(errno));
}

static void out_bytes(const uint8_t *p, const size_t n)
{
    if (n == 0) return;
    if (fwrite(p, 1, n, stdout) != n) check_stdout();
}

/* ---- options ---------------------------------------------------------------------------------- */

typedef struct {
    motion_scenario_t scenario;
    const char *csv_path;     /* non-NULL: replay this file instead of a scenario */
    double seconds;           /* < 0: the whole scenario or file */
    unsigned rate_hz;
    double drop;
    uint64_t seed;
    double twist_deg;
    int format_csv;
    int format_events;
    const link_profile_t *link;
} options_t;

static double parse_double(const char *opt, const char *v)
{
    char *end;
    errno = 0;
    const double x = strtod(v, &end);
    if (end == v || *end != '\0' || errno == ERANGE || !isfinite(x)) {
        die(EXIT_USAGE, "%s: '%s' is not a number", opt, v);
    }
    return x;
}

static uint64_t parse_u64(const char *opt, const char *v)
{
    char *end;
    if (v[0] < '0' || v[0] > '9') die(EXIT_USAGE, "%s: '%s' is not a non-negative integer", opt, v);
    errno = 0;
    const unsigned long long x = strtoull(v, &end, 10);
    if (*end != '\0' || errno == ERANGE) die(EXIT_USAGE, "%s: '%s' is not a non-negative integer", opt, v);
    return (uint64_t)x;
}

static void parse_options(const int argc, char **argv, options_t *o)
{
    o->scenario = MOTION_WALK_NORMAL;
    o->csv_path = NULL;
    o->seconds = -1.0;
    o->rate_hz = 100u;
    o->drop = 0.0;
    o->seed = 1u;
    o->twist_deg = 10.0;
    o->format_csv = 0;
    o->format_events = 0;
    o->link = &link_profiles[LINK_USB];

    for (int i = 1; i < argc; i++) {
        const char *arg = argv[i];
        if (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0) {
            fputs(usage_text, stdout);
            fflush(stdout);
            check_stdout();
            exit(0);
        }
        if (strncmp(arg, "--", 2) != 0) die(EXIT_USAGE, "unexpected argument '%s' (try --help)", arg);

        /* --name value or --name=value */
        char name[32];
        const char *eq = strchr(arg, '=');
        const size_t len = eq != NULL ? (size_t)(eq - arg) : strlen(arg);
        if (len >= sizeof name) die(EXIT_USAGE, "unknown option '%s' (try --help)", arg);
        memcpy(name, arg, len);
        name[len] = '\0';
        static const char *const known[] = { "--scenario", "--seconds", "--rate", "--drop", "--seed", "--twist", "--format", "--link" };
        int k = -1;
        for (int j = 0; j < (int)(sizeof known / sizeof known[0]); j++) {
            if (strcmp(name, known[j]) == 0) k = j;
        }
        if (k < 0) die(EXIT_USAGE, "unknown option '%s' (try --help)", name);
        const char *v;
        if (eq != NULL) {
            v = eq + 1;
        } else {
            if (i + 1 >= argc) die(EXIT_USAGE, "%s needs a value", name);
            v = argv[++i];
        }

        switch (k) {
        case 0:
            if (strcmp(v, "standstill") == 0) o->scenario = MOTION_STANDSTILL;
            else if (strcmp(v, "walk-normal") == 0) o->scenario = MOTION_WALK_NORMAL;
            else if (strcmp(v, "walk-twist") == 0) o->scenario = MOTION_WALK_TWIST;
            else if (strcmp(v, "wave") == 0) o->scenario = MOTION_WAVE;
            else if (strncmp(v, "csv:", 4) == 0 && v[4] != '\0') o->csv_path = v + 4;
            else die(EXIT_USAGE, "--scenario: unknown scenario '%s' (standstill, walk-normal, walk-twist, wave, csv:FILE)", v);
            if (strncmp(v, "csv:", 4) != 0) o->csv_path = NULL;
            break;
        case 1:
            o->seconds = parse_double(name, v);
            if (!(o->seconds > 0.0 && o->seconds <= SECONDS_MAX)) die(EXIT_USAGE, "--seconds: %s is outside (0, 1e6]", v);
            break;
        case 2: {
            const uint64_t r = parse_u64(name, v);
            if (r < 10u || r > 1000u) die(EXIT_USAGE, "--rate: %s Hz is outside 10..1000", v);
            o->rate_hz = (unsigned)r;
            break;
        }
        case 3:
            o->drop = parse_double(name, v);
            if (!(o->drop >= 0.0 && o->drop <= 1.0)) die(EXIT_USAGE, "--drop: probability %s is outside [0, 1]", v);
            break;
        case 4:
            o->seed = parse_u64(name, v);
            break;
        case 5:
            o->twist_deg = parse_double(name, v);
            if (!(fabs(o->twist_deg) <= 45.0)) die(EXIT_USAGE, "--twist: %s deg is outside -45..45", v);
            break;
        case 7:
            o->link = link_find(v);
            if (o->link == NULL) die(EXIT_USAGE, "--link: unknown link '%s' (usb, hc05, hm10-9600, hm10-115200, nus)", v);
            break;
        default:
            o->format_csv = o->format_events = 0;
            if (strcmp(v, "bin") == 0) o->format_csv = 0;
            else if (strcmp(v, "csv") == 0) o->format_csv = 1;
            else if (strcmp(v, "events") == 0) o->format_events = 1;
            else die(EXIT_USAGE, "--format: unknown format '%s' (bin, csv, events)", v);
            break;
        }
    }
}

/* ---- the run ---------------------------------------------------------------------------------- */

/* One sample from whichever source: true rate and specific force, and the truth columns. */
typedef struct {
    double gyro_rad_s[3];
    double accel_m_s2[3];
    double q[4];
    int step, bout;
    double twist_deg;
    int has_truth;
} input_t;

static void write_csv_row(const double t, const int16_t g[3], const int16_t a[3], const double g_lsb, const double a_lsb,
                          const input_t *in)
{
    printf("%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", t, g[0] * g_lsb, g[1] * g_lsb, g[2] * g_lsb, a[0] * a_lsb, a[1] * a_lsb,
           a[2] * a_lsb);
    if (in->has_truth) {
        printf(",%.9g,%.9g,%.9g,%.9g,%d,%d,%.9g\n", in->q[0], in->q[1], in->q[2], in->q[3], in->step, in->bout, in->twist_deg);
    } else {
        fputs(",,,,,,,\n", stdout);
    }
    check_stdout();
}

/* The model's gait events: one row per stride of each bout (none for standstill). */
static void print_events(const motion_t *m)
{
    fputs("bout,stride,toe_off_s,heel_strike_s,end_s,twist_deg\n", stdout);
    for (int b = 1; b <= MOTION_BOUTS; b++) {
        motion_stride_t s;
        for (int k = 1; motion_get_stride(m, b, k, &s) == 0; k++) {
            printf("%d,%d,%.9g,%.9g,%.9g,%.9g\n", b, k, s.toe_off_s, s.heel_strike_s, s.end_s, s.twist_deg);
        }
    }
    if (fflush(stdout) != 0) check_stdout();
    check_stdout();
}

/* Drop the frames in buf[0..n) (each ends at its 00) with probability p; lone 00 delimiters always go out. */
static void out_frames(const uint8_t *buf, const size_t n, const double p, rng_t *drop)
{
    size_t start = 0;
    for (size_t i = 0; i < n; i++) {
        if (buf[i] != 0u) continue;
        const size_t len = i + 1 - start;
        if (len == 1 || !(rng_uniform(drop) < p)) out_bytes(buf + start, len);
        start = i + 1;
    }
}

int main(int argc, char **argv)
{
    signal(SIGPIPE, SIG_IGN);  /* a closed reader shows up as EPIPE, handled in check_stdout */
    static char stdout_buf[1 << 16];
    setvbuf(stdout, stdout_buf, _IOFBF, sizeof stdout_buf);

    options_t o;
    parse_options(argc, argv, &o);
    const double rate = (double)o.rate_hz;

    /* Source: the motion model through the noisy sensor, or a recording through an ideal quantiser. */
    motion_t motion;
    csv_input_t csv;
    sensor_settings_t ss = sensor_default_settings;
    ss.rate_hz = (uint16_t)o.rate_hz;
    ss.gyro_fs_dps = GYRO_FS_DPS;
    ss.accel_fs_g = ACCEL_FS_G;
    ss.seed = o.seed;
    long long samples;
    if (o.csv_path != NULL) {
        if (o.format_events) die(EXIT_USAGE, "--format events: a csv:FILE recording has no model events");
        if (csv_input_open(&csv, o.csv_path, rate) != 0) die(EXIT_USAGE, "%s", csv.err);
        ss.gyro_bias_dps = ss.gyro_bias_walk_dps_rt_s = ss.gyro_noise_dps = ss.accel_noise_m_s2 = 0.0;
        samples = o.seconds > 0.0 ? llround(o.seconds * rate) : -1;  /* -1: until the file ends */
    } else {
        motion_settings_t ms = motion_default_settings;
        ms.scenario = o.scenario;
        ms.twist_deg = o.twist_deg;
        ms.seed = o.seed;
        if (motion_init(&motion, &ms) != 0) die(EXIT_USAGE, "bad motion settings");
        if (o.format_events) {
            print_events(&motion);
            return 0;
        }
        samples = llround((o.seconds > 0.0 ? o.seconds : motion_duration_s(&motion)) * rate);
    }
    sensor_t sensor;
    if (sensor_init(&sensor, &ss) != 0) die(EXIT_USAGE, "bad sensor settings");
    const double g_lsb = sensor_gyro_lsb_rad_s(&sensor);
    const double a_lsb = sensor_accel_lsb_m_s2(&sensor);

    device_t device;
    rng_t drop;
    rng_seed(&drop, o.seed, RNG_STREAM_DROP);
    static uint8_t buf[DEVICE_BOOT_MAX];
    if (o.format_csv) {
        fputs("t,gx,gy,gz,ax,ay,az,qw,qx,qy,qz,step,bout,twist_deg\n", stdout);
        check_stdout();
    } else {
        device_settings_t ds = device_default_settings;
        ds.tracker.rate_hz = (uint16_t)o.rate_hz;
        ds.tracker.gyro_fs_dps = GYRO_FS_DPS;
        ds.accel_fs_g = ACCEL_FS_G;
        ds.sensor_model = FRAME_SENSOR_VIRTUAL;
        ds.name = PROG;
        ds.compact = o.link->compact;
        ds.frame_divider = o.link->frame_divider;
        if (device_init(&device, &ds) != 0) {
            die(EXIT_USAGE, "--rate: the device rejects %u Hz at %u dps with --link %s (full scale would turn more than "
                "0.35 rad per sample, or %u Hz is not a multiple of the link's frame divider %u)",
                o.rate_hz, GYRO_FS_DPS, o.link->name, o.rate_hz, o.link->frame_divider);
        }
        out_frames(buf, device_boot(&device, 0u, buf), o.drop, &drop);
    }

    int file_ended = 0;
    csv_row_t last = { { 0.0 } };
    for (long long i = 0; samples < 0 || i < samples; i++) {
        const double t = (double)i / rate;
        input_t in;
        if (o.csv_path != NULL) {
            csv_row_t r;
            const int got = file_ended ? 0 : csv_input_sample(&csv, i, &r);
            if (got < 0) die(EXIT_USAGE, "%s", csv.err);
            if (got > 0) {
                last = r;
            } else {
                /* Past the end of the file: the leg stands still in its last attitude. */
                if (samples < 0) break;
                file_ended = 1;
                r = last;
                r.v[CSV_GX] = r.v[CSV_GY] = r.v[CSV_GZ] = 0.0;
                r.v[CSV_STEP] = r.v[CSV_BOUT] = 0.0;
            }
            for (int k = 0; k < 3; k++) {
                in.gyro_rad_s[k] = r.v[CSV_GX + k];
                in.accel_m_s2[k] = r.v[CSV_AX + k];
            }
            for (int k = 0; k < 4; k++) in.q[k] = r.v[CSV_QW + k];
            in.step = csv.has_truth ? (int)r.v[CSV_STEP] : 0;
            in.bout = csv.has_truth ? (int)r.v[CSV_BOUT] : 0;
            in.twist_deg = csv.has_truth ? r.v[CSV_TWIST] : 0.0;
            in.has_truth = csv.has_truth;
        } else {
            motion_truth_t tr;
            motion_sample(&motion, t, 1.0 / rate, &tr);
            for (int k = 0; k < 3; k++) {
                in.gyro_rad_s[k] = tr.gyro_rad_s[k];
                in.accel_m_s2[k] = tr.accel_m_s2[k];
            }
            for (int k = 0; k < 4; k++) in.q[k] = tr.q[k];
            in.step = tr.step;
            in.bout = tr.bout;
            in.twist_deg = tr.twist_deg;
            in.has_truth = 1;
        }

        int16_t g[3], a[3];
        sensor_read(&sensor, in.gyro_rad_s, in.accel_m_s2, g, a);
        if (o.format_csv) {
            write_csv_row(t, g, a, g_lsb, a_lsb, &in);
        } else {
            const uint32_t time_us = (uint32_t)((uint64_t)llround((double)i * 1e6 / rate) & 0xFFFFFFFFu);
            out_frames(buf, device_sample(&device, g, a, time_us, buf), o.drop, &drop);
            sensor_set_ranges(&sensor, device_sensor_ranges(&device)); /* auto-ranging, before the next read */
            if (device_info_due(&device)) out_frames(buf, device_info(&device, time_us, buf), o.drop, &drop);
        }
    }

    if (o.csv_path != NULL) csv_input_close(&csv);
    if (fflush(stdout) != 0) check_stdout();
    check_stdout();
    return 0;
}

/* demo.c: the virtual sensor as a WebAssembly module, for the page's demo device.
 *
 * The same parts as pitatto-sim (ports/host: motion model, MPU-6050-like sensor model) run
 * through the same firmware core, and the protocol bytes land in one static buffer that the
 * caller reads from linear memory. The walk loops: when the scenario ends, the motion model
 * starts again with the next seed, while the device (tracker, counters, clock) runs on.
 *
 *   demo_init(scenario, seed, twist_mdeg) -> 0 ok, -1 bad settings; boot bytes are then in the buffer
 *   demo_step(n) -> bytes of n more samples (and the info frames that fall due), n <= DEMO_STEP_MAX
 *   demo_buffer() -> address of the bytes; demo_buffer_size() -> its capacity
 *   demo_time_us() -> device time of the next sample
 */
#include <stddef.h>
#include <stdint.h>

#include "../../core/pitatto.h"
#include "../host/motion.h"
#include "../host/sensor.h"

#define DEMO_RATE_HZ 100u
#define DEMO_GYRO_FS_DPS 1000u
#define DEMO_ACCEL_FS_G 8u
/* Most samples one call may make: half a second at 100 Hz. */
#define DEMO_STEP_MAX 50u
/* Each sample is one frame; at most one info frame per call at 100 Hz and 50 samples. */
#define DEMO_BUFFER_BYTES (DEVICE_BOOT_MAX + (2u * DEMO_STEP_MAX) * FRAME_MAX_WIRE)

#define EXPORT(name) __attribute__((export_name(#name)))

static motion_t motion;
static motion_settings_t motion_settings;
static sensor_t sensor;
static device_t device;
static uint8_t out[DEMO_BUFFER_BYTES];
static uint64_t sample_index;
static double motion_start_s; /* device time at which the current pass of the walk began */
static int ready;

EXPORT(demo_buffer) uint8_t *demo_buffer(void) { return out; }
EXPORT(demo_buffer_size) uint32_t demo_buffer_size(void) { return (uint32_t)sizeof out; }
EXPORT(demo_step_max) uint32_t demo_step_max(void) { return DEMO_STEP_MAX; }

EXPORT(demo_time_us) double demo_time_us(void)
{
    return (double)sample_index * 1e6 / DEMO_RATE_HZ;
}

EXPORT(demo_init) int32_t demo_init(const int32_t scenario, const uint32_t seed, const int32_t twist_mdeg)
{
    ready = 0;
    if (scenario < MOTION_STANDSTILL || scenario > MOTION_WALK_TWIST) return -1;
    motion_settings = motion_default_settings;
    motion_settings.scenario = (motion_scenario_t)scenario;
    motion_settings.seed = seed;
    motion_settings.twist_deg = twist_mdeg / 1000.0;
    if (motion_init(&motion, &motion_settings) != 0) return -1;

    sensor_settings_t ss = sensor_default_settings;
    ss.rate_hz = DEMO_RATE_HZ;
    ss.gyro_fs_dps = DEMO_GYRO_FS_DPS;
    ss.accel_fs_g = DEMO_ACCEL_FS_G;
    ss.seed = seed;
    if (sensor_init(&sensor, &ss) != 0) return -1;

    device_settings_t ds = device_default_settings;
    ds.tracker.rate_hz = DEMO_RATE_HZ;
    ds.tracker.gyro_fs_dps = DEMO_GYRO_FS_DPS;
    ds.accel_fs_g = DEMO_ACCEL_FS_G;
    ds.sensor_model = FRAME_SENSOR_VIRTUAL;
    ds.name = "pitatto-demo";
    if (device_init(&device, &ds) != 0) return -1;

    sample_index = 0;
    motion_start_s = 0.0;
    ready = 1;
    return (int32_t)device_boot(&device, 0u, out);
}

EXPORT(demo_step) int32_t demo_step(const uint32_t n)
{
    if (!ready || n > DEMO_STEP_MAX) return -1;
    size_t len = 0;
    for (uint32_t k = 0; k < n; k++, sample_index++) {
        const double t_s = (double)sample_index / DEMO_RATE_HZ;
        /* loop the walk: a new pass with the next seed (the device only sees rates, so no jump) */
        if (t_s - motion_start_s >= motion_duration_s(&motion)) {
            motion_settings.seed++;
            motion_init(&motion, &motion_settings);
            motion_start_s = t_s;
        }
        motion_truth_t tr;
        motion_sample(&motion, t_s - motion_start_s, 1.0 / DEMO_RATE_HZ, &tr);
        int16_t g[3], a[3];
        sensor_read(&sensor, tr.gyro_rad_s, tr.accel_m_s2, g, a);
        const uint32_t time_us = (uint32_t)((sample_index * 1000000u / DEMO_RATE_HZ) & 0xFFFFFFFFu);
        len += device_sample(&device, g, a, time_us, out + len);
        sensor_set_ranges(&sensor, device_sensor_ranges(&device)); /* auto-ranging, before the next read */
        if (device_info_due(&device)) len += device_info(&device, time_us, out + len);
    }
    return (int32_t)len;
}

/* The portable core on a Cortex-M0 (no FPU, no hardware divide, no 32 x 32
 * -> 64 multiply), in QEMU's BBC micro:bit: M0_SAMPLES samples of synthetic
 * motion (2 s at rest, then turns on all axes up to 900 dps, with noise)
 * through device_sample to the UART, exactly as a board would send them.
 * The test (test_m0.c) counts the instructions between the marks and checks
 * the frames against the same core built for the host.
 *
 * Each sample first runs a bare tracker (tracker_step and the frame's E123)
 * between m0_mark_tracker_begin/end, then device_sample between
 * m0_mark_sample_begin/end. */
#include "../../core/pitatto.h"
#include "uart.h"

#define M0_SAMPLES 400
#define RATE_HZ 100u

/* marks for the instruction counter: distinct functions, never inlined */
__attribute__((noinline)) void m0_mark_tracker_begin(void) { __asm__ volatile(""); }
__attribute__((noinline)) void m0_mark_tracker_end(void) { __asm__ volatile(""); }
__attribute__((noinline)) void m0_mark_sample_begin(void) { __asm__ volatile(""); }
__attribute__((noinline)) void m0_mark_sample_end(void) { __asm__ volatile(""); }

static uint32_t rng = 12345u;
static int32_t noise(int32_t amplitude)
{
    rng = rng * 1664525u + 1013904223u;
    return (int32_t)(rng >> 16) % (2 * amplitude + 1) - amplitude;
}

/* a triangle wave of period p samples and peak a counts */
static int32_t triangle(int32_t k, int32_t p, int32_t a)
{
    int32_t ph = k % p;
    return ph < p / 2 ? a * (4 * ph - p) / p : a * (3 * p - 4 * ph) / p;
}

static int16_t clamp16(int32_t v)
{
    return (int16_t)(v > 32767 ? 32767 : (v < -32768 ? -32768 : v));
}

static void synth(int32_t k, int16_t g[3], int16_t a[3])
{
    const int32_t m = k < 2 * (int32_t)RATE_HZ ? 0 : 1; /* at rest first: the bias calibrates */
    g[0] = clamp16(21 + m * triangle(k, 87, 29000) + noise(3));
    g[1] = clamp16(-13 + m * triangle(k, 151, 12000) + noise(3));
    g[2] = clamp16(8 + m * triangle(k, 53, 6000) + noise(3));
    a[0] = clamp16(4096 + m * triangle(k, 61, 900) + noise(8));
    a[1] = clamp16(m * triangle(k, 97, 700) + noise(8));
    a[2] = clamp16(noise(8));
}

int main(void)
{
    static uint8_t out[DEVICE_BOOT_MAX];
    static device_t dev;
    static tracker_t bare;
    device_settings_t s = device_default_settings;
    int32_t k;

    uart_init();
    s.name = "pitatto-m0";
    if (device_init(&dev, &s) != 0 || tracker_init(&bare, &tracker_default_settings) != 0) {
        return 1;
    }
    uart_write(out, device_boot(&dev, 0u, out));
    for (k = 0; k < M0_SAMPLES; k++) {
        const uint32_t time_us = (uint32_t)(k + 1) * (1000000u / RATE_HZ);
        int16_t g[3], a[3];
        int32_t rate_q8[3];
        q14_t e14[9];
        size_t n;
        int i;
        synth(k, g, a);
        for (i = 0; i < 3; i++) {
            rate_q8[i] = (int32_t)g[i] * 256;
        }
        m0_mark_tracker_begin();
        tracker_step(&bare, rate_q8);
        tracker_get_e123_q14(&bare, e14);
        m0_mark_tracker_end();

        m0_mark_sample_begin();
        n = device_sample(&dev, g, a, time_us, out);
        m0_mark_sample_end();
        uart_write(out, n);
        if (device_info_due(&dev)) {
            uart_write(out, device_info(&dev, time_us, out));
        }
    }
    return 0;
}

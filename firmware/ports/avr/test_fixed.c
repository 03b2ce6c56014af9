/* Runs on the ATmega328P (in simavr, build/test_avr_fixed): every kernel of
 * fixed.S against the portable C of fixed.h / quat.c compiled for the same
 * MCU (and tracker.c's tracker_step), on random and edge operands within each kernel's stated range. Prints
 * one line per kernel on the UART, "<name> <cases> <mismatches> <mean> <min>
 * <max> <C mean>", then "done": cycles a call, timed with Timer1 at the CPU
 * clock, for the kernel and for the portable C it replaces (0: not timed). */
#include <avr/io.h>
#include <stdio.h>
#include <string.h>

#include "../../core/fixed.h"
#include "../../core/quat.h"
#include "../../core/tracker.h"

/* the kernels, by their symbols (the portable versions are the inline ones
 * of fixed.h, and quat.c renamed ref_*) */
q30_t avr_q30_mul(q30_t a, q30_t b) __asm__("q30_mul");
void ref_quat_mac_q29(q30_t q[4], const int32_t d[4]);
q30_t ref_quat_unit_fix_q30(const q30_t q[4]);
void ref_quat_to_e123_q14(const q30_t q[4], q14_t e[9]);
int ref_tracker_init(tracker_t *t, const tracker_settings_t *s);
void ref_tracker_step(tracker_t *t, const int32_t rate_q8[3]);

#define CASES 1000u

static int put(char c, FILE *f)
{
    (void)f;
    while (!(UCSR0A & (1 << UDRE0))) {
    }
    UDR0 = (uint8_t)c;
    return 0;
}
static FILE uart = FDEV_SETUP_STREAM(put, NULL, _FDEV_SETUP_WRITE);

static uint32_t rng = 2463534242u;
static uint32_t next(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 17;
    rng ^= rng << 5;
    return rng;
}

/* any int32, biased to the edges the byte-wise code must get right */
static int32_t operand(void)
{
    const uint32_t r = next();
    switch (r & 15u) {
    case 0: return INT32_MIN;
    case 1: return INT32_MAX;
    case 2: return 0;
    case 3: return -1;
    case 4: return (int32_t)(next() >> 8) - ((int32_t)1 << 23); /* 3 bytes */
    case 5: return (int32_t)(next() >> 16) - 32768;             /* 2 bytes */
    case 6: return (int8_t)next();                               /* 1 byte */
    case 7: return (int32_t)1 << 23;
    case 8: return -((int32_t)1 << 23) - 1;
    case 9: return 32768;
    case 10: return -32769;
    case 11: return 128;
    default: return (int32_t)next();
    }
}

/* a value of magnitude below 2^bits */
static int32_t below(unsigned bits)
{
    return (int32_t)(next() >> (32u - bits)) - ((int32_t)1 << (bits - 1u));
}

/* a quaternion with |q| within 1e-4 of 1, as the tracker keeps it: random
 * components scaled to unit norm (Newton steps in 64 bits, here only) */
static void unitish(q30_t q[4])
{
    int64_t n;
    int i, k;
    for (i = 0; i < 4; i++) {
        q[i] = (next() & 7u) == 0u ? 0 : below(30);
    }
    q[next() & 3u] |= (int32_t)1 << 28; /* |q| >= 0.25: Newton converges in a few steps */
    if ((next() & 15u) == 0u) { /* the identity and its negation */
        q[0] = (next() & 1u) ? Q30_ONE : -Q30_ONE;
        q[1] = q[2] = q[3] = (int32_t)(next() % 9u) - 4;
    }
    for (k = 0; k < 8; k++) {
        n = 0;
        for (i = 0; i < 4; i++) {
            n += ((int64_t)q[i] * q[i]) >> 30;
        }
        /* q <- q (3 - n) / 2 */
        for (i = 0; i < 4; i++) {
            q[i] = (q30_t)(((int64_t)q[i] * ((3 * (int64_t)Q30_ONE - n) / 2)) >> 30);
        }
    }
    q[next() & 3u] += (int32_t)(next() % 2001u) - 1000; /* up to 1e-6 off unit */
}

static uint16_t t0;
static void tic(void)
{
    t0 = TCNT1;
}
static uint16_t toc(void)
{
    return (uint16_t)(TCNT1 - t0 - 4u); /* the two TCNT1 reads */
}

/* cycle statistics of one kernel and of its portable C */
static uint32_t sum, ref_sum;
static uint16_t lo, hi;
static void note(uint16_t c)
{
    sum += c;
    lo = c < lo ? c : lo;
    hi = c > hi ? c : hi;
}
static void report(const char *name, unsigned long n, unsigned long bad)
{
    printf("%s %lu %lu %lu %u %u %lu\n", name, n, bad, sum / n, lo, hi, ref_sum / n);
    sum = ref_sum = 0u;
    lo = 0xFFFFu;
    hi = 0u;
}

int main(void)
{
    unsigned long n, bad;
    UBRR0 = 3;
    UCSR0B = 1 << TXEN0;
    TCCR1B = 1 << CS10; /* Timer1 at the CPU clock */
    stdout = &uart;
    lo = 0xFFFFu;

    /* q30_mul: |a b| < 2 */
    for (n = bad = 0; n < CASES; n++) {
        const q30_t a = operand() >> 1, b = operand() >> 1;
        tic();
        const q30_t got = avr_q30_mul(a, b);
        note(toc());
        bad += got != q30_mul(a, b);
    }
    report("q30_mul", n, bad);

    /* quat_mac_q29: |q| <= 1.0001, |d_i| < 0.5 (Q29) */
    for (n = bad = 0; n < CASES; n++) {
        q30_t q1[4], q2[4];
        int32_t d[4];
        int i;
        unitish(q1);
        memcpy(q2, q1, sizeof q1);
        for (i = 0; i < 4; i++) {
            d[i] = (n & 3u) == 0u ? below(29) : below(24 - (unsigned)(n % 20u));
        }
        tic();
        ref_quat_mac_q29(q1, d);
        ref_sum += toc();
        tic();
        quat_mac_q29(q2, d);
        note(toc());
        bad += memcmp(q1, q2, sizeof q1) != 0;
    }
    report("quat_mac_q29", n, bad);

    /* quat_unit_fix_q30 and quat_to_e123_q14: |q| <= 1.0001 */
    for (n = bad = 0; n < CASES; n++) {
        q30_t q[4];
        unitish(q);
        tic();
        const q30_t got = quat_unit_fix_q30(q);
        note(toc());
        tic();
        const q30_t want = ref_quat_unit_fix_q30(q);
        ref_sum += toc();
        bad += got != want;
    }
    report("quat_unit_fix_q30", n, bad);
    for (n = bad = 0; n < CASES; n++) {
        q30_t q[4];
        q14_t e1[9], e2[9];
        unitish(q);
        tic();
        ref_quat_to_e123_q14(q, e1);
        ref_sum += toc();
        tic();
        quat_to_e123_q14(q, e2);
        note(toc());
        bad += memcmp(e1, e2, sizeof e1) != 0;
    }
    report("quat_to_e123_q14", n, bad);

    /* tracker_step: random states (q near unit, remainders in range and not,
     * k up to tracker_init's 0.35 rad full scale, every count to the unit
     * fix), any rate (clamped) */
    for (n = bad = 0; n < CASES; n++) {
        static const int32_t edge[6] = { TRACKER_RATE_Q8_MAX, -TRACKER_RATE_Q8_MAX, TRACKER_RATE_Q8_MAX + 1,
                                         -TRACKER_RATE_Q8_MAX - 1, TRACKER_RATE_Q8_MAX - 1, 0 };
        static tracker_t t1, t2;
        int32_t rate[3];
        int i;
        ref_tracker_init(&t1, &tracker_default_settings);
        if ((n & 7u) != 0u) {
            t1.step_k = (int32_t)(next() % 1503238554u);
            t1.step_k2 = (int32_t)(((int64_t)t1.step_k * t1.step_k + ((int64_t)1 << 31)) >> 32);
        }
        unitish(t1.quat_q30);
        t1.unit_fix_q30 = below(1u + (unsigned)(n % 16u));
        for (i = 0; i < 4; i++) {
            t1.rem[i] = (n & 15u) == 0u ? next() : i == 0 ? next() & 1u : next() >> 5;
        }
        t1.steps = (uint8_t)((n & 31u) == 1u ? 255u : next() % TRACKER_UNIT_EVERY);
        for (i = 0; i < 3; i++) {
            const uint32_t r = next() & 7u;
            rate[i] = r == 0u ? edge[next() % 6u] : r < 3u ? operand() : below(1u + (unsigned)(next() % 24u));
        }
        t2 = t1;
        tic();
        ref_tracker_step(&t1, rate);
        ref_sum += toc();
        tic();
        tracker_step(&t2, rate);
        note(toc());
        bad += memcmp(&t1, &t2, sizeof t1) != 0;
    }
    report("tracker_step", n, bad);
    printf("done\n");
    for (;;) {
    }
}

/* The Cortex-M0 build in QEMU (BBC micro:bit): the core runs, its UART
 * frames equal the host-built core's for the same counts, and the
 * instructions of every tracker update and device_sample are counted from
 * QEMU's instruction trace (-d exec -singlestep: one line per instruction).
 *
 *   test_m0 build/m0/pitatto-m0.elf */
#define _XOPEN_SOURCE 700
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "../../sim/replica.h"
#include "../../tests/check.h"

#define SAMPLES 400

enum { TRACKER_BEGIN, TRACKER_END, SAMPLE_BEGIN, SAMPLE_END, MARKS };
static const char *const mark_names[MARKS] = { "m0_mark_tracker_begin", "m0_mark_tracker_end",
                                               "m0_mark_sample_begin", "m0_mark_sample_end" };

static int cmp(const void *a, const void *b)
{
    const unsigned long x = *(const unsigned long *)a, y = *(const unsigned long *)b;
    return (x > y) - (x < y);
}

static void stats(unsigned long *v, size_t n, unsigned long *mn, unsigned long *md, unsigned long *mx)
{
    *mn = *md = *mx = 0;
    if (n == 0) {
        return;
    }
    qsort(v, n, sizeof *v, cmp);
    *mn = v[0];
    *md = v[n / 2];
    *mx = v[n - 1];
}

int main(int argc, char **argv)
{
    static unsigned long tracker[SAMPLES + 8], sample[SAMPLES + 8];
    size_t n_tracker = 0, n_sample = 0;
    unsigned long addr[MARKS] = { 0 }, count = 0, start_t = 0, start_s = 0, mn, md, mx;
    int in_t = 0, in_s = 0, i, status;
    char cmd[2048], line[512], uart[256];
    FILE *p;
    replica_t r;

    if (argc != 2) {
        fprintf(stderr, "usage: test_m0 pitatto-m0.elf\n");
        return 2;
    }
    /* the marks' addresses (Thumb: bit 0 set in the symbol) */
    snprintf(cmd, sizeof cmd, "arm-none-eabi-nm '%s'", argv[1]);
    p = popen(cmd, "r");
    while (p && fgets(line, sizeof line, p)) {
        unsigned long a;
        char type, name[256];
        if (sscanf(line, "%lx %c %255s", &a, &type, name) == 3) {
            for (i = 0; i < MARKS; i++) {
                if (strcmp(name, mark_names[i]) == 0) {
                    addr[i] = a & ~1ul;
                }
            }
        }
    }
    if (p) {
        pclose(p);
    }
    check(addr[0] && addr[1] && addr[2] && addr[3], "the M0 ELF has its four marks", "%s", argv[1]);

    snprintf(uart, sizeof uart, "/tmp/pitatto-m0-%d.bin", (int)getpid());
    snprintf(cmd, sizeof cmd,
             "timeout 300 qemu-system-arm -M microbit -display none -monitor none -serial file:%s -semihosting "
             "-kernel '%s' -singlestep -d exec,nochain -D /dev/stdout 2>/dev/null",
             uart, argv[1]);
    p = popen(cmd, "r");
    while (p && fgets(line, sizeof line, p)) {
        unsigned long pc;
        const char *b = strchr(line, '[');
        if (strncmp(line, "Trace", 5) != 0 || b == NULL || sscanf(b, "[%*x/%lx/", &pc) != 1) {
            continue;
        }
        count++;
        if (pc == addr[TRACKER_BEGIN] && !in_t) {
            in_t = 1;
            start_t = count;
        } else if (pc == addr[TRACKER_END] && in_t) {
            in_t = 0;
            if (n_tracker < SAMPLES + 8) {
                tracker[n_tracker++] = count - start_t - 2; /* less the mark's return and the call */
            }
        } else if (pc == addr[SAMPLE_BEGIN] && !in_s) {
            in_s = 1;
            start_s = count;
        } else if (pc == addr[SAMPLE_END] && in_s) {
            in_s = 0;
            if (n_sample < SAMPLES + 8) {
                sample[n_sample++] = count - start_s - 2;
            }
        }
    }
    status = p ? pclose(p) : -1;
    status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    check(status == 0 && count > 100000, "the M0 build runs to its end under QEMU and exits 0 (semihosting)",
          "exit %d after %lu instructions", status, count);

    /* the frames, through the replica */
    replica_init(&r, 0);
    {
        FILE *f = fopen(uart, "rb");
        int c;
        while (f && (c = fgetc(f)) != EOF) {
            replica_byte(&r, (uint8_t)c);
        }
        if (f) {
            fclose(f);
        }
    }
    remove(uart);
    check(r.frames[FRAME_TYPE_SAMPLE] == SAMPLES && r.boots == 1 && r.frames[FRAME_TYPE_INFO] == 1 + SAMPLES / 100 &&
              r.bad == 0,
          "the M0 UART carries the boot frames, 400 sample frames and an info frame a second, all valid",
          "%lu samples, %lu boots, %lu info, %lu bad", r.frames[FRAME_TYPE_SAMPLE], r.boots, r.frames[FRAME_TYPE_INFO],
          r.bad);
    check(r.compared == SAMPLES && r.mismatches == 0,
          "every M0 sample frame equals the host-built core's for the same counts: the core is portable as it is",
          "%lu compared, %lu mismatches", r.compared, r.mismatches);
    check(r.saturated == 0 && r.fault_samples == 0, "the synthetic motion stays within the full scale, no fault",
          "%lu saturated, %lu faults", r.saturated, r.fault_samples);

    check(n_tracker == SAMPLES && n_sample == SAMPLES, "an instruction count for every tracker update and sample",
          "%zu tracker, %zu samples", n_tracker, n_sample);
    stats(tracker, n_tracker, &mn, &md, &mx);
    printf("measured: M0 tracker (tracker_step + E123 for the frame): min %lu median %lu max %lu instructions\n", mn,
           md, mx);
    stats(sample, n_sample, &mn, &md, &mx);
    printf("measured: M0 device_sample: min %lu median %lu max %lu instructions\n", mn, md, mx);
    check(md > 1000, "device_sample takes a plausible number of instructions", "median %lu", md);
    return check_finish("m0");
}

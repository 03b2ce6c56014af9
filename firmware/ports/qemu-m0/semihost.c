/* SYS_EXIT_EXTENDED (0x20) with ADP_Stopped_ApplicationExit: QEMU exits with
 * the given status. */
#include <stdint.h>

#include "semihost.h"

void semihost_exit(int status)
{
    static uint32_t block[2];
    block[0] = 0x20026u; /* ADP_Stopped_ApplicationExit */
    block[1] = (uint32_t)status;
    for (;;) {
        register uint32_t op __asm__("r0") = 0x20u;
        register uint32_t arg __asm__("r1") = (uint32_t)block;
        __asm__ volatile("bkpt 0xAB" : "+r"(op) : "r"(arg) : "memory");
    }
}

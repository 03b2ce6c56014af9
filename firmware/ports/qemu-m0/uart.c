/* nRF51 UART0 at 0x40002000: ENABLE = 4, STARTTX, then per byte TXD and
 * wait for EVENTS_TXDRDY. */
#include "uart.h"

#define UART0 0x40002000u
#define REG(off) (*(volatile uint32_t *)(UART0 + (off)))
#define TASKS_STARTTX 0x008u
#define EVENTS_TXDRDY 0x11Cu
#define ENABLE 0x500u
#define TXD 0x51Cu

void uart_init(void)
{
    REG(ENABLE) = 4u;
    REG(TASKS_STARTTX) = 1u;
}

void uart_write(const uint8_t *p, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) {
        REG(EVENTS_TXDRDY) = 0u;
        REG(TXD) = p[i];
        while (REG(EVENTS_TXDRDY) == 0u) {
        }
    }
}

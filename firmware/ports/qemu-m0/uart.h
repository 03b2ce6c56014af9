/* nRF51 UART0 transmit, polled (QEMU's microbit serial). */
#ifndef PITATTO_M0_UART_H
#define PITATTO_M0_UART_H

#include <stddef.h>
#include <stdint.h>

void uart_init(void);
void uart_write(const uint8_t *p, size_t n);

#endif

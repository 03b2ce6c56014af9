/* Interrupt-driven UART transmit. The sender never waits: a block that does
 * not fit in the queue is refused whole (the caller counts it as dropped),
 * so a slow or stalled link can never hold up the sample clock. */
#ifndef PITATTO_AVR_UART_H
#define PITATTO_AVR_UART_H

#include <stddef.h>
#include <stdint.h>

#define UART_QUEUE_BYTES 128u /* power of two; two sample frames (uart_isr.S masks with 0x7F) */

void uart_init(void);
/* Queue n bytes; 0 if queued, -1 if they do not all fit (nothing queued). */
int8_t uart_send(const uint8_t *p, size_t n);
/* Bytes that can be queued now. */
size_t uart_space(void);

#endif

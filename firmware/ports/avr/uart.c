/* USART0 TX at BOARD_BAUD (8 N 1) from a ring buffer, one byte per UDRE
 * interrupt. RX is not enabled: the protocol has no commands. */
#include <avr/interrupt.h>
#include <avr/io.h>

#include "board.h"
#include "uart.h"

#define UBRR_VALUE ((F_CPU + 4u * BOARD_BAUD) / (8u * BOARD_BAUD) - 1u) /* U2X: 8 MHz -> 8 (111 kbaud) */
#define MASK (UART_QUEUE_BYTES - 1u)

/* shared with the interrupt in uart_isr.S */
uint8_t uart_queue[UART_QUEUE_BYTES];
volatile uint8_t uart_head; /* next byte to write */
volatile uint8_t uart_tail; /* next byte to send */
#define queue uart_queue
#define head uart_head
#define tail uart_tail

void uart_init(void)
{
    UBRR0 = UBRR_VALUE;
    UCSR0A = 1 << U2X0;
    UCSR0C = (1 << UCSZ01) | (1 << UCSZ00);
    UCSR0B = 1 << TXEN0;
    head = tail = 0;
}

size_t uart_space(void)
{
    return (size_t)((tail - head - 1u) & MASK);
}

int8_t uart_send(const uint8_t *p, size_t n)
{
    uint8_t h = head;
    size_t i;
    if (n > uart_space()) {
        return -1;
    }
    for (i = 0; i < n; i++) {
        queue[h] = p[i];
        h = (uint8_t)((h + 1u) & MASK);
    }
    head = h;
    UCSR0B |= 1 << UDRIE0;
    return 0;
}

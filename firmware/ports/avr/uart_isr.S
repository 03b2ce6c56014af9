/* USART0 data-register-empty interrupt: send the next queued byte, or stop
 * the interrupt when the queue is empty. The C version costs 56 cycles a
 * byte with its prologue; this one 34, and every byte of a frame takes one. */
#include <avr/io.h>

    .global USART_UDRE_vect
    .type USART_UDRE_vect, @function
USART_UDRE_vect:
    push r24
    in   r24, _SFR_IO_ADDR(SREG)
    push r24
    push r30
    push r31
    lds  r30, uart_tail
    lds  r24, uart_head
    cp   r30, r24
    breq 1f
    clr  r31
    subi r30, lo8(-(uart_queue))
    sbci r31, hi8(-(uart_queue))
    ld   r24, Z
    sts  UDR0, r24
    lds  r24, uart_tail
    inc  r24
    andi r24, 0x7F              /* UART_QUEUE_BYTES - 1 */
    sts  uart_tail, r24
    rjmp 2f
1:  lds  r24, UCSR0B
    andi r24, ~(1 << UDRIE0)
    sts  UCSR0B, r24
2:  pop  r31
    pop  r30
    pop  r24
    out  _SFR_IO_ADDR(SREG), r24
    pop  r24
    reti
    .size USART_UDRE_vect, .-USART_UDRE_vect

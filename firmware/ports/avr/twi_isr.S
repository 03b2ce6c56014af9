/* TWI interrupt: a data byte received with ACK (0x50, most interrupts of a
 * burst read) is stored here in 34 cycles; any other status goes to the C
 * state machine (twi_isr_slow in twi.c), with the registers as they were. */
#include <avr/io.h>

#define TWCR_GO ((1 << TWINT) | (1 << TWEN) | (1 << TWIE))

    .global TWI_vect
    .type TWI_vect, @function
TWI_vect:
    push r24
    in   r24, _SFR_IO_ADDR(SREG)
    push r24
    lds  r24, TWSR
    andi r24, 0xF8
    cpi  r24, 0x50
    breq 1f
    pop  r24
    out  _SFR_IO_ADDR(SREG), r24
    pop  r24
    jmp  twi_isr_slow
1:  push r25
    push r30
    push r31
    lds  r30, twi_read_buf      /* twi_read_buf[twi_read_at++] = TWDR */
    lds  r31, twi_read_buf + 1
    lds  r25, twi_read_at
    add  r30, r25
    brcc 2f
    inc  r31
2:  lds  r24, TWDR
    st   Z, r24
    inc  r25
    sts  twi_read_at, r25
    inc  r25                    /* ACK the next byte unless it is the last */
    lds  r24, twi_read_n
    cp   r25, r24
    ldi  r24, TWCR_GO | (1 << TWEA)
    brlo 3f
    ldi  r24, TWCR_GO
3:  sts  TWCR, r24
    pop  r31
    pop  r30
    pop  r25
    pop  r24
    out  _SFR_IO_ADDR(SREG), r24
    pop  r24
    reti
    .size TWI_vect, .-TWI_vect

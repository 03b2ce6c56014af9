/* Timer1 CTC at F_CPU / 8 (1 MHz at 8 MHz, 2 MHz at 16 MHz), a compare
 * match every BOARD_TICK_US. */
#include <avr/interrupt.h>
#include <avr/io.h>
#include <util/atomic.h>

#include "board.h"
#include "clock.h"

#define TIMER_HZ (F_CPU / 8u)
#if TIMER_HZ % 1000000UL != 0 || TIMER_HZ / 1000000UL * BOARD_TICK_US > 65536UL
#error "clock.c: F_CPU / 8 must be a whole number of MHz and a tick must fit Timer1 (8 or 16 MHz)"
#endif

static volatile uint32_t ticks;
volatile uint8_t clock_tick8;

ISR(TIMER1_COMPA_vect)
{
    ticks++;
    clock_tick8++;
}

void clock_init(void)
{
    TCCR1A = 0;
    TCCR1B = (1 << WGM12) | (1 << CS11); /* CTC on OCR1A, clk / 8 */
    OCR1A = (uint16_t)(TIMER_HZ / 1000000UL * BOARD_TICK_US - 1u);
    TCNT1 = 0;
    ticks = 0;
    clock_tick8 = 0;
    TIMSK1 = 1 << OCIE1A;
}

uint32_t clock_ticks(void)
{
    uint32_t t;
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE)
    {
        t = ticks;
    }
    return t;
}

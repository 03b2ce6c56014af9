/* The 100 Hz sample clock: Timer1 in CTC mode at 1 MHz (1 count = 1 us). */
#ifndef PITATTO_AVR_CLOCK_H
#define PITATTO_AVR_CLOCK_H

#include <stdint.h>

void clock_init(void);
/* Ticks since clock_init (one per sample period); read with interrupts on. */
uint32_t clock_ticks(void);

/* The low byte of the tick count: one load, for loops that wait for a tick. */
extern volatile uint8_t clock_tick8;

#endif

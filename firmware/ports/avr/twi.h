/* Interrupt-driven TWI (I2C) master for register reads and writes. A
 * transfer runs in the background; the caller polls twi_state() (sleeping in
 * between) and gives up with twi_abort() when its deadline passes, so a
 * missing sensor or a stuck bus never hangs the firmware. */
#ifndef PITATTO_AVR_TWI_H
#define PITATTO_AVR_TWI_H

#include <stdint.h>

typedef enum {
    TWI_IDLE = 0, /* no transfer since the last twi_abort or at boot */
    TWI_BUSY,
    TWI_DONE,     /* the last transfer completed, ACKed throughout */
    TWI_NACK,     /* the device did not acknowledge its address or a byte */
    TWI_BUS_ERROR /* arbitration lost or an illegal bus state */
} twi_state_t;

void twi_init(void);
/* Start writing value to register reg of the 7-bit address addr. */
void twi_start_write(uint8_t addr, uint8_t reg, uint8_t value);
/* Start reading n (1..32) bytes from register reg on into buf. */
void twi_start_read(uint8_t addr, uint8_t reg, uint8_t *buf, uint8_t n);
twi_state_t twi_state(void);
/* Stop any transfer and reset the peripheral (releases the bus). */
void twi_abort(void);

#endif

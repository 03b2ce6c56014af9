/* TWI master state machine, driven by the TWSR status of each interrupt. */
#include <avr/interrupt.h>
#include <avr/io.h>

#include "board.h"
#include "twi.h"

#define TWCR_GO ((1 << TWINT) | (1 << TWEN) | (1 << TWIE))

static volatile twi_state_t state;
static uint8_t sla;            /* address << 1 */
static uint8_t reg_addr;
static uint8_t write_value;
/* shared with the data-byte fast path in twi_isr.S */
uint8_t *twi_read_buf;
uint8_t twi_read_n;
uint8_t twi_read_at;
#define read_buf twi_read_buf
#define read_n twi_read_n
#define read_at twi_read_at
static uint8_t reading;        /* 1: register read, 0: register write */
static uint8_t acked;          /* bytes acknowledged in the write phase: address, register, value */

static void finish(twi_state_t s)
{
    TWCR = (1 << TWINT) | (1 << TWEN) | (1 << TWSTO); /* STOP, interrupt off */
    state = s;
}

/* The TWI interrupt for every status but 0x50 (a byte received with ACK:
 * 12 of the 16 interrupts of a sample read), which twi_isr.S handles
 * itself before jumping here. */
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmisspelled-isr" /* reached from TWI_vect, not the vector table */
void twi_isr_slow(void) __attribute__((signal, used, externally_visible));
void twi_isr_slow(void)
{
    switch (TWSR & 0xF8u) {
    case 0x08: /* START */
        acked = 0;
        TWDR = sla;
        TWCR = TWCR_GO;
        break;
    case 0x10: /* repeated START */
        TWDR = (uint8_t)(sla | 1u);
        TWCR = TWCR_GO;
        break;
    case 0x18: /* SLA+W ACK */
    case 0x28: /* data ACK. simavr 1.6 reports the SLA+W ACK as 0x28 too, so
                * count what was acknowledged instead of trusting the code */
        switch (acked++) {
        case 0: /* the address: send the register */
            TWDR = reg_addr;
            TWCR = TWCR_GO;
            break;
        case 1: /* the register: read from it, or write the value */
            if (reading) {
                TWCR = TWCR_GO | (1 << TWSTA);
            } else {
                TWDR = write_value;
                TWCR = TWCR_GO;
            }
            break;
        default: /* the value */
            finish(TWI_DONE);
            break;
        }
        break;
    case 0x40: /* SLA+R ACK */
        TWCR = read_n > 1u ? (TWCR_GO | (1 << TWEA)) : TWCR_GO;
        break;
    case 0x50: /* byte received, ACK sent */
        read_buf[read_at++] = TWDR;
        TWCR = (uint8_t)(read_at + 1u < read_n ? (TWCR_GO | (1 << TWEA)) : TWCR_GO);
        break;
    case 0x58: /* last byte received, NACK sent */
        read_buf[read_at++] = TWDR;
        finish(TWI_DONE);
        break;
    case 0x20: /* SLA+W NACK */
    case 0x30: /* data NACK */
    case 0x48: /* SLA+R NACK */
        finish(TWI_NACK);
        break;
    default: /* 0x38 arbitration lost, 0x00 bus error, anything else */
        finish(TWI_BUS_ERROR);
        break;
    }
}
#pragma GCC diagnostic pop

void twi_init(void)
{
    TWSR = 0;                                          /* prescaler 1 */
    TWBR = (uint8_t)((F_CPU / BOARD_TWI_HZ - 16u) / 2u); /* 8 MHz, 400 kHz: 2 */
    TWCR = 1 << TWEN;
    state = TWI_IDLE;
}

static void start(uint8_t addr, uint8_t reg)
{
    sla = (uint8_t)(addr << 1);
    reg_addr = reg;
    read_at = 0;
    state = TWI_BUSY;
    TWCR = TWCR_GO | (1 << TWSTA);
}

void twi_start_write(uint8_t addr, uint8_t reg, uint8_t value)
{
    reading = 0;
    write_value = value;
    start(addr, reg);
}

void twi_start_read(uint8_t addr, uint8_t reg, uint8_t *buf, uint8_t n)
{
    reading = 1;
    read_buf = buf;
    read_n = n;
    start(addr, reg);
}

twi_state_t twi_state(void)
{
    return state;
}

void twi_abort(void)
{
    TWCR = 0; /* disable: releases SDA and SCL */
    TWCR = 1 << TWEN;
    state = TWI_IDLE;
}

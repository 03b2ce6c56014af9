/* MPU-6050 register file behind simavr's TWI messages. simavr's master sends
 * each condition as a message on the TWI output IRQ and expects the slave to
 * answer at once on the input IRQ (an ACK, or the byte read); no answer is a
 * NACK, which is how an absent sensor looks. */
#include <string.h>

#include "avr_twi.h"
#include "mpu_model.h"

#define REG_GYRO_CONFIG 0x1Bu
#define REG_ACCEL_CONFIG 0x1Cu
#define REG_DATA 0x3Bu /* ACCEL_XOUT_H .. GYRO_ZOUT_L: 14 bytes */
#define REG_PWR_MGMT_1 0x6Bu
#define REG_WHO_AM_I 0x75u

enum { IRQ_TO_AVR = 0, IRQ_FROM_AVR, IRQ_COUNT };

static void reply(mpu_model_t *m, uint8_t cond, uint8_t data)
{
    avr_raise_irq(m->irq + IRQ_TO_AVR, avr_twi_irq_msg(cond, (uint8_t)(MPU_MODEL_ADDR << 1), data));
}

static void write_reg(mpu_model_t *m, uint8_t reg, uint8_t v)
{
    reg &= 0x7Fu;
    if (reg == REG_WHO_AM_I || (reg >= REG_DATA && reg < REG_DATA + 14u)) {
        return; /* read-only */
    }
    if (reg == REG_PWR_MGMT_1 && (v & 0x80u)) {
        /* DEVICE_RESET: registers to their reset values */
        memset(m->regs, 0, sizeof m->regs);
        m->regs[REG_PWR_MGMT_1] = 0x40u;
        m->regs[REG_WHO_AM_I] = 0x68u;
        return;
    }
    m->regs[reg] = v;
}

static void on_message(struct avr_irq_t *irq, uint32_t value, void *param)
{
    mpu_model_t *m = (mpu_model_t *)param;
    avr_twi_msg_irq_t msg;
    (void)irq;
    msg.u.v = value;

    if (msg.u.twi.msg & TWI_COND_STOP) {
        m->selected = 0;
        m->have_reg = 0;
    }
    if (msg.u.twi.msg & TWI_COND_START) {
        m->selected = 0;
        if ((msg.u.twi.addr >> 1) == MPU_MODEL_ADDR) {
            if (m->absent) {
                m->nacks++;
                return;
            }
            m->selected = 1;
            if (msg.u.twi.addr & 1u) { /* a read: the data, when it starts at 0x3B */
                if (m->reg == REG_DATA) {
                    m->data_reads++;
                    if (m->on_sample) {
                        m->on_sample(m, m->ctx);
                    }
                }
            } else {
                m->have_reg = 0;
            }
            reply(m, TWI_COND_ACK, 1);
        }
        return;
    }
    if (!m->selected) {
        return;
    }
    if (msg.u.twi.msg & TWI_COND_WRITE) {
        reply(m, TWI_COND_ACK, 1);
        if (!m->have_reg) {
            m->reg = msg.u.twi.data & 0x7Fu;
            m->have_reg = 1;
        } else {
            write_reg(m, m->reg, msg.u.twi.data);
            m->reg = (uint8_t)((m->reg + 1u) & 0x7Fu);
        }
    }
    if (msg.u.twi.msg & TWI_COND_READ) {
        uint8_t v = m->regs[m->reg];
        if (m->reg >= REG_DATA && m->reg < REG_DATA + 14u && mpu_model_sleeping(m)) {
            v = 0; /* asleep: no conversions */
        }
        reply(m, TWI_COND_READ, v);
        m->reg = (uint8_t)((m->reg + 1u) & 0x7Fu);
    }
}

void mpu_model_init(mpu_model_t *m, avr_t *avr, mpu_model_sample_fn on_sample, void *ctx)
{
    static const char *names[IRQ_COUNT] = { "8>mpu6050.out", "32<mpu6050.in" };
    memset(m, 0, sizeof *m);
    m->regs[REG_PWR_MGMT_1] = 0x40u; /* reset state: asleep */
    m->regs[REG_WHO_AM_I] = 0x68u;
    m->on_sample = on_sample;
    m->ctx = ctx;
    m->irq = avr_alloc_irq(&avr->irq_pool, 0, IRQ_COUNT, names);
    avr_irq_register_notify(m->irq + IRQ_FROM_AVR, on_message, m);
    avr_connect_irq(m->irq + IRQ_TO_AVR, avr_io_getirq(avr, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_INPUT));
    avr_connect_irq(avr_io_getirq(avr, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_OUTPUT), m->irq + IRQ_FROM_AVR);
}

unsigned mpu_model_gyro_fs_dps(const mpu_model_t *m)
{
    return 250u << ((m->regs[REG_GYRO_CONFIG] >> 3) & 3u);
}

unsigned mpu_model_accel_fs_g(const mpu_model_t *m)
{
    return 2u << ((m->regs[REG_ACCEL_CONFIG] >> 3) & 3u);
}

int mpu_model_sleeping(const mpu_model_t *m)
{
    return (m->regs[REG_PWR_MGMT_1] & 0x40u) != 0u;
}

void mpu_model_set_counts(mpu_model_t *m, const int16_t gyro[3], const int16_t accel[3])
{
    int i;
    if (m->stuck) {
        return;
    }
    for (i = 0; i < 3; i++) {
        m->regs[REG_DATA + 2 * i] = (uint8_t)((uint16_t)accel[i] >> 8);
        m->regs[REG_DATA + 2 * i + 1] = (uint8_t)accel[i];
        m->regs[REG_DATA + 8 + 2 * i] = (uint8_t)((uint16_t)gyro[i] >> 8);
        m->regs[REG_DATA + 8 + 2 * i + 1] = (uint8_t)gyro[i];
    }
    m->regs[REG_DATA + 6] = 0x0Du; /* temperature: about 36.5 C + 3341 / 340 */
    m->regs[REG_DATA + 7] = 0x05u;
}

uint8_t mpu_model_reg(const mpu_model_t *m, uint8_t reg)
{
    return m->regs[reg & 0x7Fu];
}

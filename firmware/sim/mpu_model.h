/* An MPU-6050 on the simulated ATmega328P's TWI bus: the register file
 * (WHO_AM_I, PWR_MGMT_1, the configuration registers, the data registers
 * from 0x3B), the I2C protocol (address, register pointer, auto-increment
 * burst reads), and the faults a harness test injects: no acknowledge (the
 * sensor is absent) and data that stops changing (a stuck sensor). */
#ifndef PITATTO_SIM_MPU_MODEL_H
#define PITATTO_SIM_MPU_MODEL_H

#include <stdint.h>

#include "sim_avr.h"

#define MPU_MODEL_ADDR 0x68u

typedef struct mpu_model mpu_model_t;

/* Called when the master starts reading the data registers (0x3B on), so
 * the harness can load the sample of this instant with mpu_model_set_counts. */
typedef void (*mpu_model_sample_fn)(mpu_model_t *m, void *ctx);

struct mpu_model {
    /* private */
    avr_irq_t *irq;
    uint8_t regs[128];
    uint8_t selected;   /* 1 while addressed */
    uint8_t have_reg;   /* the register pointer was written in this transfer */
    uint8_t reg;        /* register pointer, auto-incremented */
    mpu_model_sample_fn on_sample;
    void *ctx;
    /* fault injection, set by the harness at any time */
    uint8_t absent;     /* nonzero: acknowledge nothing */
    uint8_t stuck;      /* nonzero: data registers keep their last values */
    /* counts, for tests */
    uint32_t data_reads;
    uint32_t nacks;
};

void mpu_model_init(mpu_model_t *m, avr_t *avr, mpu_model_sample_fn on_sample, void *ctx);
/* Full scales from GYRO_CONFIG / ACCEL_CONFIG as the firmware set them. */
unsigned mpu_model_gyro_fs_dps(const mpu_model_t *m);
unsigned mpu_model_accel_fs_g(const mpu_model_t *m);
/* 1 while PWR_MGMT_1 has the sleep bit (the reset state): data reads 0. */
int mpu_model_sleeping(const mpu_model_t *m);
/* Load the data registers (big-endian, as the chip) unless stuck. */
void mpu_model_set_counts(mpu_model_t *m, const int16_t gyro[3], const int16_t accel[3]);
/* The register file as the firmware left it. */
uint8_t mpu_model_reg(const mpu_model_t *m, uint8_t reg);

#endif

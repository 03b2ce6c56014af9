/* Wire protocol v1 encoder (docs/protocol.md): header | payload | CRC-16,
 * COBS-encoded, followed by one 0x00 delimiter.
 *
 * The encoder's input is the firmware's own state and is trusted; every
 * field is written as given (reserved bits are the caller's to keep 0). */
#ifndef PITATTO_FRAME_H
#define PITATTO_FRAME_H

#include <stddef.h>
#include <stdint.h>
#include "fixed.h"

#define FRAME_VERSION 1u

#define FRAME_HEADER_LEN 8u
#define FRAME_CRC_LEN 2u
#define FRAME_MAX_DECODED 64u /* header + payload + CRC */
#define FRAME_MAX_ENCODED 65u /* COBS of FRAME_MAX_DECODED */
#define FRAME_MAX_WIRE 66u    /* encoded + the 0x00 delimiter */

/* frame types */
#define FRAME_TYPE_INFO 1u
#define FRAME_TYPE_SAMPLE 2u
#define FRAME_TYPE_COMPACT 3u
#define FRAME_TYPE_EVENT 4u

/* payload lengths */
#define FRAME_SAMPLE_PAYLOAD 32u
#define FRAME_COMPACT_PAYLOAD 16u
#define FRAME_EVENT_PAYLOAD 5u
#define FRAME_INFO_FIXED_PAYLOAD 10u
#define FRAME_NAME_MAX 34u

/* status bits (sample and compact) */
#define FRAME_STATUS_RESTING 0x01u
#define FRAME_STATUS_BIAS_CALIBRATED 0x02u
#define FRAME_STATUS_GYRO_SATURATED 0x04u
#define FRAME_STATUS_ACCEL_SATURATED 0x08u
#define FRAME_STATUS_SENSOR_FAULT 0x10u

/* ranges byte: MPU-6050 FS_SEL (gyro 250 * 2^g dps) and AFS_SEL (accel 2 * 2^a g) */
#define FRAME_GYRO_250DPS 0u
#define FRAME_GYRO_500DPS 1u
#define FRAME_GYRO_1000DPS 2u
#define FRAME_GYRO_2000DPS 3u
#define FRAME_ACCEL_2G 0u
#define FRAME_ACCEL_4G 1u
#define FRAME_ACCEL_8G 2u
#define FRAME_ACCEL_16G 3u
#define FRAME_RANGES(gyro_code, accel_code) \
    ((uint8_t)(((unsigned)(gyro_code) & 3u) | (((unsigned)(accel_code) & 3u) << 2)))

/* event kinds */
#define FRAME_EVENT_BUTTON 1u         /* value: press count */
#define FRAME_EVENT_MARK 2u           /* value: 0 */
#define FRAME_EVENT_BOOT 3u           /* value: 0 */
#define FRAME_EVENT_SENSOR_FAULT 4u   /* value: error code */
#define FRAME_EVENT_FRAMES_DROPPED 5u /* value: total dropped so far */

/* sensor_model codes (device info) */
#define FRAME_SENSOR_UNKNOWN 0u
#define FRAME_SENSOR_MPU6050 1u
#define FRAME_SENSOR_MPU6500 2u
#define FRAME_SENSOR_ICM20602 3u
#define FRAME_SENSOR_VIRTUAL 4u

typedef struct {
    uint16_t seq;
    uint32_t time_us;
    q14_t e123_q14[9];       /* column-major: e1x e1y e1z e2x e2y e2z e3x e3y e3z */
    int16_t gyro_counts[3];  /* raw, before bias removal */
    int16_t accel_counts[3]; /* raw */
    uint8_t status;          /* FRAME_STATUS_* */
    uint8_t ranges;          /* FRAME_RANGES() */
} frame_sample_t;

typedef struct {
    uint16_t seq;
    uint32_t time_us;
    q14_t quat_q14[4]; /* w x y z, Hamilton, sensor -> reference */
    int16_t gyro_counts[3];
    uint8_t status;
    uint8_t ranges;
} frame_compact_t;

typedef struct {
    uint16_t seq;
    uint32_t time_us;
    uint8_t fw_version[3]; /* major minor patch */
    uint8_t sensor_model;  /* FRAME_SENSOR_* */
    uint16_t rate_hz;
    uint16_t gyro_fs_dps;
    uint8_t accel_fs_g;
    const char *name; /* UTF-8, NUL-terminated, NULL = empty */
} frame_info_t;

typedef struct {
    uint16_t seq;
    uint32_t time_us;
    uint8_t kind; /* FRAME_EVENT_* */
    int32_t value;
} frame_event_t;

/* Each writes one complete frame (COBS bytes + 0x00) to out and returns the
 * number of bytes written, including the delimiter. */
size_t frame_encode_sample(uint8_t out[FRAME_MAX_WIRE], const frame_sample_t *f);
size_t frame_encode_compact(uint8_t out[FRAME_MAX_WIRE], const frame_compact_t *f);
/* The name is cut to at most FRAME_NAME_MAX bytes, never inside a UTF-8 sequence. */
size_t frame_encode_info(uint8_t out[FRAME_MAX_WIRE], const frame_info_t *f);
size_t frame_encode_event(uint8_t out[FRAME_MAX_WIRE], const frame_event_t *f);

#endif

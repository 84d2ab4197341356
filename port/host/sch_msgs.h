/*
 * sch_msgs.h - the six LCM types of INTERFACES.md: their wire layouts and
 * fingerprints, and the check a receiver runs before decoding (sch_wire.h).
 */
#ifndef SCH_MSGS_H
#define SCH_MSGS_H

#include <stdint.h>
#include "sch_wire.h"

typedef enum {
    SCH_T_IMU_CONFIG = 0,
    SCH_T_IMU_RAW,
    SCH_T_TEMPERATURE,
    SCH_T_TURNTABLE,
    SCH_T_PARAMS,
    SCH_T_CONTROL,
    SCH_T_COUNT
} sch_type_t;

/* Limits of what a receiver accepts. */
#define SCH_MAX_PARAMS 256     /* params_t.n */
#define SCH_MAX_AXES 8         /* turntable_t.naxes */
#define SCH_MAX_STRING 4096    /* bytes of one string, NUL included */

/* Name of the type ("imu_raw_t"). */
const char *sch_msg_name(sch_type_t t);

/* The type's fingerprint: the first 8 bytes of every encoding of it. */
int64_t sch_msg_fingerprint(sch_type_t t);

/* Wire layout of the type (field table mirroring port/host/lcm/<type>.lcm). */
const sch_wire_layout_t *sch_msg_layout(sch_type_t t);

/* sch_wire_check of buf against type t: SCH_WIRE_OK when the generated
 * decoder of t can decode it safely. */
sch_wire_status_t sch_msg_check(sch_type_t t, const uint8_t *buf, int len);

#endif /* SCH_MSGS_H */

/* sch_msgs.c - wire layouts and fingerprints of the LCM types (sch_msgs.h). */
#include <string.h>
#include "sch_msgs.h"
#include "selfcal_imu_config_t.h"
#include "selfcal_imu_raw_t.h"
#include "selfcal_temperature_t.h"
#include "selfcal_turntable_t.h"
#include "selfcal_params_t.h"
#include "selfcal_control_t.h"

/* Field tables, in the order of the .lcm files. A variable array names the
 * index of its size field. */
static const sch_wire_field_t k_imu_config[] = {
    {SCH_W_I64, 1, -1}, {SCH_W_I32, 1, -1}, {SCH_W_F64, 1, -1}, {SCH_W_F64, 1, -1},
    {SCH_W_F64, 1, -1}, {SCH_W_F64, 1, -1}, {SCH_W_F64, 1, -1}, {SCH_W_F64, 1, -1},
    {SCH_W_STR, 1, -1},
};
static const sch_wire_field_t k_imu_raw[] = {
    {SCH_W_I64, 1, -1}, {SCH_W_I32, 1, -1}, {SCH_W_I32, 1, -1},
    {SCH_W_I32, 3, -1}, {SCH_W_I32, 3, -1}, {SCH_W_I32, 1, -1},
};
static const sch_wire_field_t k_temperature[] = {
    {SCH_W_I64, 1, -1}, {SCH_W_I32, 1, -1}, {SCH_W_I32, 1, -1},
    {SCH_W_I16, 3, -1}, {SCH_W_I16, 3, -1}, {SCH_W_I32, 1, -1},
};
static const sch_wire_field_t k_turntable[] = {
    {SCH_W_I64, 1, -1}, {SCH_W_I32, 1, -1}, {SCH_W_I8, 1, -1},
    {SCH_W_F64, 0, 2}, {SCH_W_F64, 0, 2}, {SCH_W_STR, 1, -1},
};
static const sch_wire_field_t k_params[] = {
    {SCH_W_I64, 1, -1}, {SCH_W_I32, 1, -1}, {SCH_W_F64, 1, -1}, {SCH_W_I32, 1, -1},
    {SCH_W_STR, 0, 3}, {SCH_W_F64, 0, 3}, {SCH_W_F64, 0, 3},
};
static const sch_wire_field_t k_control[] = {
    {SCH_W_I64, 1, -1}, {SCH_W_I32, 1, -1}, {SCH_W_STR, 1, -1},
};

#define LAYOUT(name, tab, maxel) \
    {name, tab, (int)(sizeof tab / sizeof tab[0]), maxel, SCH_MAX_STRING}

static const sch_wire_layout_t k_layouts[SCH_T_COUNT] = {
    LAYOUT("imu_config_t", k_imu_config, 0),
    LAYOUT("imu_raw_t", k_imu_raw, 0),
    LAYOUT("temperature_t", k_temperature, 0),
    LAYOUT("turntable_t", k_turntable, SCH_MAX_AXES),
    LAYOUT("params_t", k_params, SCH_MAX_PARAMS),
    LAYOUT("control_t", k_control, 0),
};

/* The fingerprint of each type, read back from the encoding of an empty
 * message (public API only). */
static int64_t encoded_fingerprint(sch_type_t t)
{
    uint8_t buf[128];
    char empty[1] = {0};
    int n = -1;
    switch (t) {
    case SCH_T_IMU_CONFIG: {
        selfcal_imu_config_t m;
        memset(&m, 0, sizeof m);
        m.name = empty;
        n = selfcal_imu_config_t_encode(buf, 0, (int)sizeof buf, &m);
        break;
    }
    case SCH_T_IMU_RAW: {
        selfcal_imu_raw_t m;
        memset(&m, 0, sizeof m);
        n = selfcal_imu_raw_t_encode(buf, 0, (int)sizeof buf, &m);
        break;
    }
    case SCH_T_TEMPERATURE: {
        selfcal_temperature_t m;
        memset(&m, 0, sizeof m);
        n = selfcal_temperature_t_encode(buf, 0, (int)sizeof buf, &m);
        break;
    }
    case SCH_T_TURNTABLE: {
        selfcal_turntable_t m;
        memset(&m, 0, sizeof m);
        m.phase = empty;
        n = selfcal_turntable_t_encode(buf, 0, (int)sizeof buf, &m);
        break;
    }
    case SCH_T_PARAMS: {
        selfcal_params_t m;
        memset(&m, 0, sizeof m);
        n = selfcal_params_t_encode(buf, 0, (int)sizeof buf, &m);
        break;
    }
    case SCH_T_CONTROL: {
        selfcal_control_t m;
        memset(&m, 0, sizeof m);
        m.command = empty;
        n = selfcal_control_t_encode(buf, 0, (int)sizeof buf, &m);
        break;
    }
    default:
        break;
    }
    return n >= 8 ? sch_wire_be64(buf) : 0;
}

const char *sch_msg_name(sch_type_t t)
{
    return (unsigned)t < SCH_T_COUNT ? k_layouts[t].type_name : "?";
}

int64_t sch_msg_fingerprint(sch_type_t t)
{
    static int64_t fp[SCH_T_COUNT];
    static int done[SCH_T_COUNT];
    if ((unsigned)t >= SCH_T_COUNT) {
        return 0;
    }
    if (!done[t]) {
        fp[t] = encoded_fingerprint(t);
        done[t] = 1;
    }
    return fp[t];
}

const sch_wire_layout_t *sch_msg_layout(sch_type_t t)
{
    return (unsigned)t < SCH_T_COUNT ? &k_layouts[t] : NULL;
}

sch_wire_status_t sch_msg_check(sch_type_t t, const uint8_t *buf, int len)
{
    if ((unsigned)t >= SCH_T_COUNT) {
        return SCH_WIRE_FINGERPRINT;
    }
    return sch_wire_check(&k_layouts[t], sch_msg_fingerprint(t), buf, len);
}

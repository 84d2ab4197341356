/* hs_intake.c - checking, decoding and routing messages (hs_intake.h). */
#include <string.h>
#include "hs_intake.h"
#include "sch_channels.h"
#include "sch_text.h"
#include "selfcal_turntable_t.h"
#include "selfcal_control_t.h"

static const struct {
    const char *channel;
    sch_type_t type;
} k_inputs[] = {
    {SCH_CH_IMU_RAW, SCH_T_IMU_RAW},         {SCH_CH_TEMPERATURE, SCH_T_TEMPERATURE},
    {SCH_CH_IMU_CONFIG, SCH_T_IMU_CONFIG},   {SCH_CH_TURNTABLE, SCH_T_TURNTABLE},
    {SCH_CH_TRUTH, SCH_T_PARAMS},            {SCH_CH_CONTROL, SCH_T_CONTROL},
};

void hs_intake_init(hs_intake_t *in, hs_units_t *units)
{
    memset(in, 0, sizeof *in);
    in->units = units;
}

static void on_turntable(hs_intake_t *in, const selfcal_turntable_t *m)
{
    /* modular difference (F7, as F5 in hs_units.c): no overflow, wraps */
    const int32_t d = (int32_t)((uint32_t)m->seq - (uint32_t)in->last_tt_seq);
    if (in->have_tt_seq && d > 1) {
        in->st.turntable_lost += (long)d - 1;
    }
    in->have_tt_seq = 1;
    in->last_tt_seq = m->seq;
    (void)sch_utf8_copy(in->st.phase, sizeof in->st.phase, m->phase); /* valid UTF-8, cut whole */
}

static void on_control(hs_intake_t *in, const selfcal_control_t *m)
{
    if (strcmp(m->command, "end") == 0) {
        hs_units_end(in->units, m->unit_id);
        if (m->unit_id == -1) {
            in->st.end_all = 1;
        }
    } else if (strcmp(m->command, "start") != 0) {
        in->st.control_unknown++;
    }
}

/* Decodes (the bytes passed sch_msg_check) and routes; 0, or -1 if the
 * generated decoder still refused. */
static int dispatch(hs_intake_t *in, sch_type_t type, const uint8_t *data, int len)
{
    switch (type) {
    case SCH_T_IMU_RAW: {
        selfcal_imu_raw_t m;
        if (selfcal_imu_raw_t_decode(data, 0, len, &m) < 0) {
            return -1;
        }
        hs_units_imu(in->units, &m);
        return 0;
    }
    case SCH_T_TEMPERATURE: {
        selfcal_temperature_t m;
        if (selfcal_temperature_t_decode(data, 0, len, &m) < 0) {
            return -1;
        }
        hs_units_temperature(in->units, &m);
        return 0;
    }
    case SCH_T_IMU_CONFIG: {
        selfcal_imu_config_t m;
        if (selfcal_imu_config_t_decode(data, 0, len, &m) < 0) {
            return -1;
        }
        hs_units_config(in->units, &m);
        selfcal_imu_config_t_decode_cleanup(&m);
        return 0;
    }
    case SCH_T_TURNTABLE: {
        selfcal_turntable_t m;
        if (selfcal_turntable_t_decode(data, 0, len, &m) < 0) {
            return -1;
        }
        on_turntable(in, &m);
        selfcal_turntable_t_decode_cleanup(&m);
        return 0;
    }
    case SCH_T_PARAMS: {
        selfcal_params_t m;
        if (selfcal_params_t_decode(data, 0, len, &m) < 0) {
            return -1;
        }
        hs_units_truth(in->units, &m);
        selfcal_params_t_decode_cleanup(&m);
        return 0;
    }
    case SCH_T_CONTROL: {
        selfcal_control_t m;
        if (selfcal_control_t_decode(data, 0, len, &m) < 0) {
            return -1;
        }
        on_control(in, &m);
        selfcal_control_t_decode_cleanup(&m);
        return 0;
    }
    default:
        return -1;
    }
}

void hs_intake_message(void *user, const char *channel, const uint8_t *data, int len)
{
    hs_intake_t *in = user;
    size_t i;
    in->st.messages++;
    for (i = 0; i < sizeof k_inputs / sizeof k_inputs[0]; i++) {
        if (strcmp(channel, k_inputs[i].channel) == 0) {
            const sch_type_t type = k_inputs[i].type;
            const sch_wire_status_t ws = sch_msg_check(type, data, len);
            if (ws != SCH_WIRE_OK) {
                in->st.malformed[type]++;
                in->st.reason[-(int)ws]++;
            } else if (dispatch(in, type, data, len) != 0) {
                in->st.malformed[type]++;
            } else {
                in->st.used[type]++;
            }
            return;
        }
    }
    in->st.other_channel++;
}

int hs_intake_done(const hs_intake_t *in)
{
    return in->st.end_all || hs_units_all_ended(in->units);
}

long hs_intake_malformed(const hs_intake_stats_t *s)
{
    long n = 0;
    int i;
    for (i = 0; i < SCH_T_COUNT; i++) {
        n += s->malformed[i];
    }
    return n;
}

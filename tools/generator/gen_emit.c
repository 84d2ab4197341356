/* gen_emit.c - encoding and publishing the generator's messages (gen_emit.h). */
#include <string.h>
#include "gen_emit.h"
#include "sch_channels.h"
#include "selfcal_imu_config_t.h"
#include "selfcal_imu_raw_t.h"
#include "selfcal_temperature_t.h"
#include "selfcal_turntable_t.h"
#include "selfcal_params_t.h"
#include "selfcal_control_t.h"

static int send(gen_emit_t *e, sch_type_t type, const char *channel, int len, int64_t utime)
{
    if (len < 0 || sch_publish(e->t, channel, e->buf, len, utime) != 0) {
        e->failed++;
        return -1;
    }
    e->sent[type]++;
    return 0;
}

int gen_emit_imu(gen_emit_t *e, const sc_sim_imu_t *m)
{
    selfcal_imu_raw_t r;
    memset(&r, 0, sizeof r);
    r.utime = m->utime;
    r.unit_id = m->unit_id;
    r.seq = m->seq;
    memcpy(r.dtheta, m->dtheta, sizeof r.dtheta);
    memcpy(r.dv, m->dv, sizeof r.dv);
    r.status = m->status;
    return send(e, SCH_T_IMU_RAW, SCH_CH_IMU_RAW,
                selfcal_imu_raw_t_encode(e->buf, 0, GEN_EMIT_BUF, &r), m->utime);
}

int gen_emit_temperature(gen_emit_t *e, const sc_sim_temp_t *m)
{
    selfcal_temperature_t r;
    memset(&r, 0, sizeof r);
    r.utime = m->utime;
    r.unit_id = m->unit_id;
    r.seq = m->seq;
    memcpy(r.accel, m->accel, sizeof r.accel);
    memcpy(r.gyro, m->gyro, sizeof r.gyro);
    r.status = m->status;
    return send(e, SCH_T_TEMPERATURE, SCH_CH_TEMPERATURE,
                selfcal_temperature_t_encode(e->buf, 0, GEN_EMIT_BUF, &r), m->utime);
}

int gen_emit_config(gen_emit_t *e, const sc_sim_config_t *c, int32_t unit_id, int64_t utime,
                    const char *name)
{
    selfcal_imu_config_t r;
    memset(&r, 0, sizeof r);
    r.utime = utime;
    r.unit_id = unit_id;
    r.sample_rate_hz = c->sample_rate;
    r.dtheta_lsb = c->dtheta_lsb;
    r.dv_lsb = c->dv_lsb;
    r.temp_lsb = c->temp_lsb;
    r.latitude = c->latitude;
    r.gravity = c->gravity;
    r.name = (char *)name;
    return send(e, SCH_T_IMU_CONFIG, SCH_CH_IMU_CONFIG,
                selfcal_imu_config_t_encode(e->buf, 0, GEN_EMIT_BUF, &r), utime);
}

int gen_emit_truth(gen_emit_t *e, const sc_sim_t *s, int unit, int64_t utime)
{
    const char *names[SC_SIM_NP];
    double values[SC_SIM_NP], sigmas[SC_SIM_NP];
    selfcal_params_t r;
    const int n = sc_sim_truth_list(s, unit, names, values, SC_SIM_NP);
    if (n < 0) {
        e->failed++;
        return -1;
    }
    memset(sigmas, 0, sizeof sigmas);
    memset(&r, 0, sizeof r);
    r.utime = utime;
    r.unit_id = s->unit[unit].unit_id;
    r.t_ref = s->cfg.t_ref;
    r.n = n;
    r.names = (char **)names;
    r.values = values;
    r.sigmas = sigmas;
    if (selfcal_params_t_encoded_size(&r) > GEN_EMIT_BUF) {
        e->failed++;
        return -1;
    }
    return send(e, SCH_T_PARAMS, SCH_CH_TRUTH,
                selfcal_params_t_encode(e->buf, 0, GEN_EMIT_BUF, &r), utime);
}

int gen_emit_turntable(gen_emit_t *e, const sc_sim_table_t *tt, int32_t seq, int64_t utime)
{
    selfcal_turntable_t r;
    double angle[2], rate[2];
    memset(&r, 0, sizeof r);
    r.utime = utime;
    r.seq = seq;
    r.naxes = (int8_t)(tt->naxes > 2 ? 2 : tt->naxes);
    memcpy(angle, tt->angle, sizeof angle);
    memcpy(rate, tt->rate, sizeof rate);
    r.angle = angle;
    r.rate = rate;
    r.phase = (char *)(tt->phase != NULL ? tt->phase : "");
    return send(e, SCH_T_TURNTABLE, SCH_CH_TURNTABLE,
                selfcal_turntable_t_encode(e->buf, 0, GEN_EMIT_BUF, &r), utime);
}

int gen_emit_control(gen_emit_t *e, int32_t unit_id, const char *command, int64_t utime)
{
    selfcal_control_t r;
    memset(&r, 0, sizeof r);
    r.utime = utime;
    r.unit_id = unit_id;
    r.command = (char *)command;
    return send(e, SCH_T_CONTROL, SCH_CH_CONTROL,
                selfcal_control_t_encode(e->buf, 0, GEN_EMIT_BUF, &r), utime);
}

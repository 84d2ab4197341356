/*
 * gen_emit.h - the generator's messages: simulator records -> the LCM types
 * of INTERFACES.md, encoded and handed to the transport.
 */
#ifndef GEN_EMIT_H
#define GEN_EMIT_H

#include <stdint.h>
#include "sc_sim.h"
#include "sch_msgs.h"
#include "sch_transport.h"

#define GEN_EMIT_BUF 16384

typedef struct {
    sch_transport_t *t;
    long sent[SCH_T_COUNT];   /* messages handed to the transport, per type */
    long failed;              /* publications the transport refused */
    uint8_t buf[GEN_EMIT_BUF];
} gen_emit_t;

/* Each returns 0, or -1 if the message could not be encoded or published
 * (counted in failed). */
int gen_emit_imu(gen_emit_t *e, const sc_sim_imu_t *m);
int gen_emit_temperature(gen_emit_t *e, const sc_sim_temp_t *m);
int gen_emit_config(gen_emit_t *e, const sc_sim_config_t *c, int32_t unit_id, int64_t utime,
                    const char *name);
/* The truth of simulator unit `unit` on SELFCAL_TRUTH (sigmas 0). */
int gen_emit_truth(gen_emit_t *e, const sc_sim_t *s, int unit, int64_t utime);
int gen_emit_turntable(gen_emit_t *e, const sc_sim_table_t *tt, int32_t seq, int64_t utime);
int gen_emit_control(gen_emit_t *e, int32_t unit_id, const char *command, int64_t utime);

#endif /* GEN_EMIT_H */

/*
 * hs_intake.h - host_sim's receiver: (channel, bytes) from the transport ->
 * checked (sch_msgs.h), decoded, routed to the units. Whatever cannot be
 * used (truncated, wrong fingerprint, foreign type on our channel, unknown
 * command) is counted and skipped; nothing stops the run but control_t
 * "end".
 */
#ifndef HS_INTAKE_H
#define HS_INTAKE_H

#include <stdint.h>
#include "sch_msgs.h"
#include "hs_units.h"

#define HS_N_WIRE_REASONS 6   /* -SCH_WIRE_TRAILING + 1 */

typedef struct {
    long messages;                      /* delivered by the transport */
    long used[SCH_T_COUNT];             /* decoded and used */
    long malformed[SCH_T_COUNT];        /* refused, per expected type */
    long reason[HS_N_WIRE_REASONS];     /* refused, per sch_wire_status_t (index -status) */
    long other_channel;                 /* not a calibrator input channel */
    long control_unknown;               /* control_t with another command */
    long turntable_lost;                /* gaps in turntable_t.seq */
    char phase[32];                     /* last turntable_t.phase */
    int end_all;                        /* control_t "end" for every unit heard */
} hs_intake_stats_t;

typedef struct {
    hs_units_t *units;
    hs_intake_stats_t st;
    int have_tt_seq;
    int32_t last_tt_seq;
} hs_intake_t;

void hs_intake_init(hs_intake_t *in, hs_units_t *units);

/* The transport's receiver (sch_recv_fn); user is the hs_intake_t. */
void hs_intake_message(void *user, const char *channel, const uint8_t *data, int len);

/* 1 once the run is over: "end" for all units, or every unit ended. */
int hs_intake_done(const hs_intake_t *in);

/* Messages refused, all types. */
long hs_intake_malformed(const hs_intake_stats_t *s);

#endif /* HS_INTAKE_H */

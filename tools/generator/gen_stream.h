/*
 * gen_stream.h - the generator's run: the simulator's events in time order,
 * interleaved with the periodic messages (imu_config_t and the truth every
 * second per unit, turntable_t at 10 Hz), between control_t "start" and
 * "end".
 */
#ifndef GEN_STREAM_H
#define GEN_STREAM_H

#include <signal.h>
#include "sc_sim.h"
#include "gen_emit.h"
#include "gen_pace.h"

typedef struct {
    long imu, temperature;    /* simulator events published */
    long seq_gaps;            /* IMU samples missing from the stream (dropped, gaps) */
    double sim_s;             /* simulated time covered */
    int sim_error;            /* the simulator failed (sc_sim_next < 0) */
} gen_stream_stats_t;

typedef struct {
    sc_sim_t *sim;
    gen_emit_t *emit;
    const gen_pace_t *pace;   /* NULL: no pacing (log files) */
    int end_repeats;          /* control_t "end" sent this many times (UDP: > 1) */
    const char *label;        /* free text for imu_config_t.name */
    volatile sig_atomic_t *stop; /* set asynchronously: end early (NULL: never) */
} gen_stream_t;

/* Runs the whole plan. 0, or -1 if the simulator failed or a message could
 * not be written to a log (live publication failures are only counted). */
int gen_stream_run(const gen_stream_t *g, gen_stream_stats_t *st);

#endif /* GEN_STREAM_H */

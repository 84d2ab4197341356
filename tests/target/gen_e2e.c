/*
 * gen_e2e.c - host generator of the target's end-to-end input (built by
 * port/cortex-m4/target.mk against the host float32 build of the library
 * and the truth simulator): a short experiment (15 s static for the
 * alignment, then the three-cycle plan with 20 s rotations at 10 deg/s and
 * tumbling re-mounts, self-heating temperature, nav grade, noise on, about
 * 3 minutes at 100 Hz), written as e2e_format.h records, and the host
 * float32 library's result on exactly those records.
 *
 * Usage: gen_e2e STREAM_FILE REF_FILE [SEED]
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "e2e_plan.h"
#include "run_sim.h"

#if SC_REAL_DOUBLE
#error "gen_e2e is the host float32 reference: build it with -DSC_REAL_DOUBLE=0"
#endif

static sc_sim_t sim;
static sc_calib_t cal;

int main(int argc, char **argv)
{
    sc_sim_config_t s;
    sc_sim_event_t ev;
    e2e_header_t h;
    e2e_ref_t ref;
    sc_config_t cc;
    sc_result_t res;
    FILE *fs, *fr;
    int rc, i;
    if (argc < 3) {
        fprintf(stderr, "usage: %s STREAM_FILE REF_FILE [SEED]\n", argv[0]);
        return 2;
    }
    if (e2e_sim_config(&s, argc > 3 ? strtoull(argv[3], NULL, 10) : 1) != SC_OK
        || sc_sim_init(&sim, &s) != SC_OK) {
        fprintf(stderr, "%s: simulator setup failed\n", argv[0]);
        return 1;
    }
    e2e_header_from_sim(&s, &h);
    if (e2e_config(&h, &cc) != SC_OK || sc_init(&cal, &cc) != SC_OK) {
        fprintf(stderr, "%s: sc_init failed\n", argv[0]);
        return 1;
    }
    fs = fopen(argv[1], "wb");
    fr = fopen(argv[2], "wb");
    if (fs == NULL || fr == NULL) {
        perror("gen_e2e: fopen");
        return 1;
    }
    memset(&ref, 0, sizeof ref);
    fwrite(&h, sizeof h, 1, fs); /* rewritten with the counts at the end */
    while ((rc = sc_sim_next(&sim, &ev)) == 1) {
        e2e_rec_t r;
        if (!e2e_rec_from_event(&ev, &r)) {
            continue;
        }
        if (r.type == E2E_IMU) {
            h.n_imu++;
        } else {
            h.n_temp++;
        }
        e2e_feed(&cal, &r, &ref.tally);
        fwrite(&r, sizeof r, 1, fs);
        h.n_records++;
    }
    if (rc < 0) {
        fprintf(stderr, "%s: simulator error %d\n", argv[0], rc);
        return 1;
    }
    if (sc_get_result(&cal, &res) != SC_OK) {
        fprintf(stderr, "%s: sc_get_result failed\n", argv[0]);
        return 1;
    }
    ref.magic = E2E_REF_MAGIC;
    ref.version = E2E_VERSION;
    ref.n_params = SC_N_PARAMS;
    ref.n_states = SC_N_STATES;
    ref.rec_size = (uint32_t)sizeof(e2e_rec_t);
    ref.ref_size = (uint32_t)sizeof(e2e_ref_t);
    ref.phase = (uint32_t)res.phase;
    ref.cnt = res.counters;
    ref.duration_s = res.duration_s;
    for (i = 0; i < SC_N_PARAMS; i++) {
        const int k = run_sim_index(SC_N_NAV + i);
        ref.value[i] = res.value[i];
        ref.sigma[i] = res.sigma[i];
        ref.sigma0[i] = res.sigma0[i];
        ref.truth[i] = k >= 0 ? (float)sim.unit[0].p[k] : 0.0f;
    }
    for (i = 0; i < 3; i++) {
        ref.att_sigma_rad[i] = res.att_sigma_rad[i];
    }
    fwrite(&ref, sizeof ref, 1, fr);
    if (fseek(fs, 0, SEEK_SET) != 0 || fwrite(&h, sizeof h, 1, fs) != 1 || fclose(fs) != 0
        || fclose(fr) != 0) {
        perror("gen_e2e: write");
        return 1;
    }
    {
        int shrunk = 0;
        for (i = 0; i < SC_N_PARAMS; i++) {
            shrunk += ref.sigma[i] < 0.5f * ref.sigma0[i];
        }
        printf("gen_e2e: %u records (%u IMU, %u temperature, %.1f s), host float32: %u cycles, "
               "%u measurements used, %u rejected, %d of %d sigmas below half their a priori\n",
               h.n_records, h.n_imu, h.n_temp, (double)res.duration_s, res.counters.cycles,
               res.counters.meas_used, res.counters.meas_rejected, shrunk, SC_N_PARAMS);
    }
    return 0;
}

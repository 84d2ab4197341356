/* run_sim.c - drive the library with the truth simulator. */
#include <stdio.h>
#include <string.h>
#include <stdlib.h>
#include <math.h>
#include "run_sim.h"
#include "sc_math.h"

int run_sim_index(int k)
{
    const sc_state_info_t *inf = sc_state_info(k);
    int i;
    if (inf == NULL) {
        return -1;
    }
    for (i = 0; i < SC_SIM_NP; i++) {
        const char *n = sc_sim_param_name(i);
        if (n != NULL && strcmp(n, inf->name) == 0) {
            return i;
        }
    }
    return -1;
}

/* The part of the final error that the a priori values explain. For a
 * linear model without process noise the posterior mean is
 * m = P (P0^-1 m0 + H^T R^-1 z); on noise-free data z = H x, so
 * m - x = P P0^-1 (m0 - x): the a priori errors of the parameters, -truth
 * when m0 = 0, pulled through the final covariance. Over truths drawn from
 * the prior its covariance is P P0^-1 P, whose diagonal (prior_spread) is
 * small against P only where no poorly determined parameter is
 * correlated with the one at hand. The frame states' a priori errors are
 * left out (re-initialised at every alignment, uninformative). */
static void prior_term(const sc_calib_t *cal, const sc_config_t *cc, const double *truth,
                       run_sim_out_t *out)
{
    static sc_real_t P[SC_N_STATES * SC_N_STATES];
    double e0[SC_N_STATES];
    int a, b;
    if (sc_ud_to_cov(&sc_inspect(cal)->ud, P) != SC_OK) {
        return;
    }
    for (b = SC_N_NAV; b < SC_N_STATES; b++) {
        const int sb = run_sim_index(b);
        const double t = sb >= 0 ? truth[sb] / (double)sc_state_info(b)->unit->si_per_unit : 0.0;
        e0[b] = ((double)cc->p0[b] - t) / ((double)cc->sigma0[b] * (double)cc->sigma0[b]);
    }
    for (a = SC_N_NAV; a < SC_N_STATES; a++) {
        const double u = (double)sc_state_info(a)->unit->si_per_unit;
        double e = 0.0, v = 0.0;
        for (b = SC_N_NAV; b < SC_N_STATES; b++) {
            const double pab = (double)P[a * SC_N_STATES + b];
            e += pab * e0[b];
            v += pab * pab / ((double)cc->sigma0[b] * (double)cc->sigma0[b]);
        }
        out->err_prior[a - SC_N_NAV] = e * u;
        out->prior_spread[a - SC_N_NAV] = sqrt(v) * u;
    }
}

int run_sim(const sc_sim_config_t *scfg, const sc_config_t *ccfg, run_sim_out_t *out)
{
    sc_sim_t *sim = malloc(sizeof *sim);
    sc_calib_t *cal = malloc(sizeof *cal);
    sc_sim_event_t ev;
    int i, rc = 0;
    sc_config_t cc = *ccfg;
    const long ck = out->checkpoint_at;
    const double step_at = out->step_at_s;
    const double step[3] = {out->gyro_step[0], out->gyro_step[1], out->gyro_step[2]};
    double frac[3] = {0, 0, 0};
    int64_t t_first = -1;
    memset(out, 0, sizeof *out);
    out->checkpoint_at = ck;
    out->step_at_s = step_at;
    memcpy(out->gyro_step, step, sizeof step);
    /* the stream's own description, as imu_config_t would carry it */
    cc.sample_rate_hz = (sc_real_t)scfg->sample_rate;
    cc.dtheta_lsb = (sc_real_t)scfg->dtheta_lsb;
    cc.dtheta_lsb_lo = (sc_real_t)(scfg->dtheta_lsb - (double)cc.dtheta_lsb);
    cc.dv_lsb = (sc_real_t)scfg->dv_lsb;
    cc.temp_lsb_c = (sc_real_t)scfg->temp_lsb;
    /* a noise-free stream has a noise-free temperature sensor, and the
     * integrator would configure it so: the rate estimator's lag follows
     * from the configured noise at the fixed rate_psd (sc_thermal.h; 4 s at
     * the default 0.005 C, 1.9 s for 1/256 C quantisation alone) */
    if (scfg->noise_free) {
        cc.thermal.noise_c = (sc_real_t)0.0;
    }
    cc.latitude_rad = (sc_real_t)scfg->latitude;
    cc.gravity = (sc_real_t)scfg->gravity;
    cc.t_ref_c = (sc_real_t)scfg->t_ref;
    if (sim == NULL || cal == NULL || sc_sim_init(sim, scfg) != SC_OK
        || sc_init(cal, &cc) != SC_OK) {
        free(sim);
        free(cal);
        return -1;
    }
    while ((rc = sc_sim_next(sim, &ev)) == 1) {
        if (ev.unit != 0) {
            continue;
        }
        if (ev.type == SC_SIM_EV_IMU) {
            if (t_first < 0) {
                t_first = ev.imu.utime;
            }
            if (step_at > 0.0 && (double)(ev.imu.utime - t_first) * 1e-6 >= step_at) {
                /* a bias jump: the increments gain step dt, in whole counts with
                 * the remainder carried */
                for (i = 0; i < 3; i++) {
                    const double c = frac[i] + step[i] / scfg->sample_rate / scfg->dtheta_lsb;
                    const double n = floor(c + 0.5);
                    frac[i] = c - n;
                    ev.imu.dtheta[i] += (int32_t)n;
                }
            }
            (void)sc_push_imu(cal, ev.imu.utime, ev.imu.seq, ev.imu.dtheta, ev.imu.dv,
                              (uint32_t)ev.imu.status);
            out->imu_events++;
            if (out->checkpoint_at > 0 && out->imu_events == out->checkpoint_at) {
                /* save, wipe, restore into the same memory: a reset */
                size_t n = sc_checkpoint_size(), len = 0;
                uint8_t *buf = malloc(n);
                if (buf == NULL || sc_checkpoint_save(cal, buf, n, &len) != SC_OK) {
                    rc = -1;
                    free(buf);
                    break;
                }
                memset(cal, 0xA5, sizeof *cal);
                out->checkpoint_status = sc_checkpoint_load(cal, buf, len);
                free(buf);
            }
            if (sc_pending(cal)) {
                (void)sc_step(cal);
            }
        } else {
            const int16_t tc[6] = {ev.temp.accel[0], ev.temp.accel[1], ev.temp.accel[2],
                                   ev.temp.gyro[0], ev.temp.gyro[1], ev.temp.gyro[2]};
            (void)sc_push_temperature(cal, ev.temp.utime, tc, (uint32_t)ev.temp.status);
            out->temp_events++;
        }
    }
    sc_get_result(cal, &out->res);
    prior_term(cal, &cc, sim->unit[0].p, out);
    for (i = 0; i < SC_N_PARAMS; i++) {
        const int s = run_sim_index(SC_N_NAV + i);
        out->truth[i] = s >= 0 ? sc_sim_param_now(sim, 0, s) : 0.0; /* a wandering bias: now */
        if (step_at > 0.0 && SC_N_NAV + i >= SC_X_GYRO_BIAS && SC_N_NAV + i < SC_X_GYRO_BIAS + 3) {
            out->truth[i] += step[SC_N_NAV + i - SC_X_GYRO_BIAS];
        }
        out->err[i] = (double)out->res.value[i] - out->truth[i];
        out->sigma[i] = (double)out->res.sigma[i];
        out->sigma0[i] = (double)out->res.sigma0[i];
    }
    free(sim);
    free(cal);
    return rc < 0 || out->checkpoint_status != SC_OK ? -1 : 0;
}

void run_sim_print(const run_sim_out_t *o)
{
    int i;
    printf("%-20s %13s %13s %13s %13s %8s %8s %8s %8s  (%s)\n", "parameter", "truth", "error",
           "sigma", "sigma0", "err/sig", "s0/sig", "sys/sig", "pri/sig", "internal units");
    for (i = 0; i < SC_N_PARAMS; i++) {
        const sc_state_info_t *inf = sc_state_info(SC_N_NAV + i);
        const double u = (double)inf->unit->si_per_unit;
        printf("%-20s %13.5g %13.5g %13.5g %13.5g %8.2f %8.1f %8.2f %8.2f  %s\n", inf->name,
               o->truth[i] / u, o->err[i] / u, o->sigma[i] / u, o->sigma0[i] / u,
               o->err[i] / o->sigma[i], o->sigma0[i] / o->sigma[i],
               (o->err[i] - o->err_prior[i]) / o->sigma[i], o->prior_spread[i] / o->sigma[i],
               inf->unit->eng_unit);
    }
    printf("sys/sig: (error - its a priori part -P P0^-1 (truth - p0)) / sigma, the part of the\n"
           "error a linear noise-free filter would not have; pri/sig: spread of that a priori\n"
           "part over truths drawn from the prior, sqrt(diag(P P0^-1 P)) / sigma\n");
    printf("samples %u used %u lost %u cycles %u meas used %u rejected %u numeric %u "
           "realign %u late %u notemp %u\n",
           o->res.counters.samples, o->res.counters.used, o->res.counters.lost,
           o->res.counters.cycles, o->res.counters.meas_used, o->res.counters.meas_rejected,
           o->res.counters.numeric_errors, o->res.counters.realignments,
           o->res.counters.late_cycles, o->res.counters.no_temperature);
    printf("health %s, mean nu^2/s %.2f, reinflations %u, biased-innovation episodes %u\n",
           sc_health_str(o->res.health), (double)o->res.nis, o->res.counters.reinflations,
           o->res.counters.innov_biased);
}

/* soak_run.c - long-run filter health: a plan of about HOURS simulated
 * hours (three cycles x/y/z with long rotations), one grade, checking after
 * every filter cycle that D is finite and > 0 (positive definiteness of the
 * U-D factor) and that the estimates are finite. Prints one line per
 * parameter "name value sigma truth" (SI) for soak.sh, which compares the
 * float build with the double build.
 * Usage: soak_run nav|mems HOURS [SEED] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "run_sim.h"

int main(int argc, char **argv)
{
    static sc_sim_t sim;
    static sc_calib_t cal;
    static sc_result_t res;
    sc_sim_config_t s;
    sc_sim_plan_opts_t po;
    sc_config_t c;
    sc_sim_event_t ev;
    const sc_grade_t grade = argc > 1 && strcmp(argv[1], "mems") == 0 ? SC_GRADE_MEMS
                                                                       : SC_GRADE_NAV;
    const double hours = argc > 2 ? atof(argv[2]) : 3.0;
    const uint64_t seed = argc > 3 ? (uint64_t)atoll(argv[3]) : 11u;
    long cycles = 0, bad = 0;
    double dmin = INFINITY, dmax = 0.0;
    int i;
    sc_sim_config_default(&s);
    s.grade = grade;
    s.seed = seed;
    sc_sim_plan_opts_default(&po);
    /* 120 + 3 (20 + 2 t_rot + 40) + 2 * 60 s = hours * 3600 */
    po.t_rotate = (hours * 3600.0 - 240.0 - 180.0) / 6.0;
    if (po.t_rotate < 60.0) {
        po.t_rotate = 60.0;
    }
    if (sc_sim_plan_three_cycles(&s, &po) != SC_OK) {
        return 2;
    }
    sc_config_default(&c, grade);
    c.sample_rate_hz = (sc_real_t)s.sample_rate;
    c.dtheta_lsb = (sc_real_t)s.dtheta_lsb;
    c.dtheta_lsb_lo = (sc_real_t)(s.dtheta_lsb - (double)c.dtheta_lsb);
    c.dv_lsb = (sc_real_t)s.dv_lsb;
    c.temp_lsb_c = (sc_real_t)s.temp_lsb;
    c.latitude_rad = (sc_real_t)s.latitude;
    c.gravity = (sc_real_t)s.gravity;
    c.t_ref_c = (sc_real_t)s.t_ref;
    if (sc_sim_init(&sim, &s) != SC_OK || sc_init(&cal, &c) != SC_OK) {
        return 2;
    }
    while (sc_sim_next(&sim, &ev) == 1) {
        if (ev.unit != 0) {
            continue;
        }
        if (ev.type == SC_SIM_EV_IMU) {
            (void)sc_push_imu(&cal, ev.imu.utime, ev.imu.seq, ev.imu.dtheta, ev.imu.dv,
                              (uint32_t)ev.imu.status);
            if (sc_pending(&cal)) {
                (void)sc_step(&cal);
                cycles++;
                for (i = 0; i < sc_inspect(&cal)->ud.n; i++) {
                    const double d = (double)sc_inspect(&cal)->ud.d[i];
                    if (!(isfinite(d) && d > 0.0) || !isfinite((double)sc_inspect(&cal)->x[i])
                        || !isfinite((double)sc_inspect(&cal)->p[i])) {
                        bad++;
                    } else {
                        dmin = d < dmin ? d : dmin;
                        dmax = d > dmax ? d : dmax;
                    }
                }
            }
        } else {
            const int16_t tc[6] = {ev.temp.accel[0], ev.temp.accel[1], ev.temp.accel[2],
                                   ev.temp.gyro[0], ev.temp.gyro[1], ev.temp.gyro[2]};
            (void)sc_push_temperature(&cal, ev.temp.utime, tc, (uint32_t)ev.temp.status);
        }
    }
    sc_get_result(&cal, &res);
    printf("# grade %s real %s simulated %.3f h cycles %ld numeric_errors %u bad_D %ld "
           "D_min %.3e D_max %.3e\n",
           grade == SC_GRADE_NAV ? "nav" : "mems", SC_REAL_DOUBLE ? "double" : "float",
           sc_sim_duration(&sim) / 3600.0, cycles, res.counters.numeric_errors, bad, dmin, dmax);
    for (i = 0; i < SC_N_PARAMS; i++) {
        const int k = run_sim_index(SC_N_NAV + i);
        printf("%s %.9e %.9e %.9e\n", res.name[i], (double)res.value[i], (double)res.sigma[i],
               k >= 0 ? sim.unit[0].p[k] : 0.0);
    }
    return bad == 0 && res.counters.numeric_errors == 0 ? 0 : 1;
}

/*
 * bench_calib.c - instruction counts of the calibration's per-call work
 * (the bench protocol of bench_harness.h): one IMU sample in the middle of an
 * interval, the sample that closes an interval (end of interval, feedback,
 * next compensation), and one filter cycle (sc_step: rows, structured time
 * update, three Bierman updates) at the build's state count. The state is
 * a snapshot of a real run (the simulator's default plan, 200 s in, the
 * table turning), restored before every call and not counted.
 */
#include "sc_instance.h" /* the inspection header: looks inside sc_calib_t */
#include "sc_sim.h"
#include "bench_harness.h"

static sc_sim_t sim;
static sc_calib_t cal, snap_mid, snap_close, snap_step;
static sc_sim_imu_t s_mid, s_close;

/* Runs the simulator to t = 200 s and keeps three snapshots. */
static int setup(void)
{
    sc_sim_config_t s;
    sc_config_t c;
    sc_sim_event_t ev;
    int have_mid = 0, have_close = 0, have_step = 0;
    sc_sim_config_default(&s);
    if (sc_sim_init(&sim, &s) != SC_OK) {
        return -1;
    }
    sc_config_default(&c, SC_GRADE_NAV);
    if (sc_init(&cal, &c) != SC_OK) {
        return -1;
    }
    while (sc_sim_next(&sim, &ev) == 1) {
        if (ev.type == SC_SIM_EV_TEMP) {
            const int16_t tc[6] = {ev.temp.accel[0], ev.temp.accel[1], ev.temp.accel[2],
                                   ev.temp.gyro[0], ev.temp.gyro[1], ev.temp.gyro[2]};
            (void)sc_push_temperature(&cal, ev.temp.utime, tc, (uint32_t)ev.temp.status);
            continue;
        }
        if (ev.imu.t > 200.0) {
            /* the next sample either stays inside the interval or closes it */
            const int64_t left = sc_inspect(&cal)->interval_start_us + sc_inspect(&cal)->cfg.filter_period_us - ev.imu.utime;
            if (!have_mid && left > 20000 && !sc_pending(&cal)) {
                snap_mid = cal;
                s_mid = ev.imu;
                have_mid = 1;
            } else if (!have_close && left <= 0 && !sc_pending(&cal)) {
                snap_close = cal;
                s_close = ev.imu;
                have_close = 1;
            }
        }
        (void)sc_push_imu(&cal, ev.imu.utime, ev.imu.seq, ev.imu.dtheta, ev.imu.dv,
                          (uint32_t)ev.imu.status);
        if (ev.imu.t > 200.0 && !have_step && sc_pending(&cal)) {
            snap_step = cal;
            have_step = 1;
        }
        if (sc_pending(&cal)) {
            (void)sc_step(&cal);
        }
        if (have_mid && have_close && have_step) {
            return 0;
        }
    }
    return -1;
}

static int k_imu_sample(void)
{
    return sc_push_imu(&cal, s_mid.utime, s_mid.seq, s_mid.dtheta, s_mid.dv, 0u);
}

static int k_imu_sample_close(void)
{
    return sc_push_imu(&cal, s_close.utime, s_close.seq, s_close.dtheta, s_close.dv, 0u);
}

static int k_filter_cycle(void)
{
    return sc_step(&cal);
}

static const bench_kernel_t kernels[] = {
    {"imu_sample", "-", "-",
     "sc_push_imu inside an interval (intake, compensation, strapdown, sums)", k_imu_sample,
     BENCH_SNAPSHOT(snap_mid, cal)},
    {"imu_sample_close", "-", "-",
     "sc_push_imu closing an interval (+ float-float update, feedback, next compensation)",
     k_imu_sample_close, BENCH_SNAPSHOT(snap_close, cal)},
    {"filter_cycle", "-", "-", "sc_step (rows, structured time update, 3 Bierman updates)",
     k_filter_cycle, BENCH_SNAPSHOT(snap_step, cal)},
};

int main(int argc, char **argv)
{
    char suffix[64];
    snprintf(suffix, sizeof suffix, "%d states, %s", SC_N_STATES, SC_REAL_NAME);
    return bench_main(argc, argv, kernels, (int)(sizeof kernels / sizeof kernels[0]), suffix, setup);
}

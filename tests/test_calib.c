/* test_calib.c - the calibration end to end on the truth simulator
 * (default plan: 120 s static, three cycles x/y/z with both directions and
 * re-mounts, self-heating temperature record, about 37 min at 100 Hz). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "run_sim.h"

static run_sim_out_t g_out;

static void setup_run(sc_grade_t grade, int ideal, uint64_t seed, sc_sim_config_t *s,
                      sc_config_t *c)
{
    sc_sim_config_default(s);
    if (ideal) {
        sc_sim_config_ideal(s);
    }
    s->grade = grade;
    s->seed = seed;
    sc_config_default(c, grade);
}

/* Noise-free data: systematic model, frame or integration errors show
 * first here. A correct filter is not error-free on such data: its
 * posterior mean on z = H x is m - x = P P0^-1 (m0 - x), the a priori
 * errors pulled through the final covariance, and over truths drawn from
 * the prior that term has the spread sqrt(diag(P P0^-1 P)). Where a
 * parameter is correlated with one the data barely inform (gyro.bias and
 * gyro.bias_tc with gyro.bias_tdot, s0/sig 1.4-3.3 on this profile) the
 * spread is 0.36-0.38 sigma although the parameter's own sigma shrank 6-10x
 * (seed 1): given the exact temperature rate, the a priori part alone
 * exceeds 0.5 sigma on 8 of seeds 1-12. The spec's target, every parameter
 * whose sigma shrank at least 5x within 0.5 sigma, is therefore checked on
 * the error minus that a priori part (run_sim: err_prior, the whole error
 * of an exact linear filter on noise-free data), i.e. on what model,
 * linearisation and integration errors add; the raw error must be within
 * 0.5 sigma plus 3 times the a priori part's spread. Seeds 1-6. Measured
 * (docs/MODEL-NOTES.md, seeds 1-12): without the a priori part at most
 * 0.24 sigma (seed 6, gyro.bias_tc.y; before the two releases of sc_step's
 * second-order terms seed 5 was 1.09); raw at most 0.65 of its bound
 * (seed 11). The temperature sensor is configured noise-free too
 * (run_sim), which sets the rate estimator's lag to 1.9 s instead of 4 s. */
/* The opaque sc_calib_t holds the instance, with at most 16 bytes to spare
 * (its size formula in sc_calib.h follows the instance's layout). */
static void test_opaque_size_holds_the_instance_tightly(void **state)
{
    (void)state;
    printf("    sizeof(sc_calib_t) %zu, instance %zu\n", sizeof(sc_calib_t), sizeof(sc_instance_t));
    assert_true(sizeof(sc_instance_t) <= sizeof(sc_calib_t));
    assert_true(sizeof(sc_calib_t) - sizeof(sc_instance_t) <= 16);
    assert_int_equal(sc_calib_sizeof(), sizeof(sc_calib_t));
}

static void test_noise_free_nav_errors_within_sigma(void **state)
{
    uint64_t seed;
    (void)state;
    for (seed = 1; seed <= 6; seed++) {
        sc_sim_config_t s;
        sc_config_t c;
        int i, checked = 0;
        double worst = 0.0, worst_sys = 0.0;
        setup_run(SC_GRADE_NAV, 1, seed, &s, &c);
        assert_int_equal(run_sim(&s, &c, &g_out), 0);
        assert_int_equal(g_out.res.phase, SC_PHASE_RUNNING);
        assert_int_equal(g_out.res.counters.meas_rejected, 0);
        assert_int_equal(g_out.res.counters.numeric_errors, 0);
        for (i = 0; i < SC_N_PARAMS; i++) {
            if (g_out.sigma0[i] / g_out.sigma[i] >= 5.0) {
                const double r = fabs(g_out.err[i] / g_out.sigma[i]);
                const double rs = fabs((g_out.err[i] - g_out.err_prior[i]) / g_out.sigma[i]);
                const double bound = 0.5 + 3.0 * g_out.prior_spread[i] / g_out.sigma[i];
                checked++;
                if (r / bound > worst) {
                    worst = r / bound;
                }
                if (rs > worst_sys) {
                    worst_sys = rs;
                }
                if (r >= bound || rs >= 0.5) {
                    printf("    seed %d %s: error %.3g a priori part %.3g (spread %.3g) sigma %.3g\n",
                           (int)seed, sc_state_info(SC_N_NAV + i)->name, g_out.err[i],
                           g_out.err_prior[i], g_out.prior_spread[i], g_out.sigma[i]);
                }
                assert_true(r < bound);
                assert_true(rs < 0.5);
            }
        }
        printf("    noise-free nav seed %d: %d parameters shrank >= 5x, worst |error|/sigma "
               "without the a priori part %.2f, raw error at %.2f of its bound\n",
               (int)seed, checked, worst_sys, worst);
        assert_true(checked >= 30);
    }
}

/* Noisy data over several seeds: normalised errors consistent with the
 * reported sigmas (RMS of error/sigma in 0.6..1.5, none beyond 4). */
static void test_noisy_nav_errors_consistent_with_sigmas(void **state)
{
    const uint64_t seeds[] = {1, 2, 3};
    double ss = 0.0, worst = 0.0;
    int n = 0, k, i;
    (void)state;
    for (k = 0; k < 3; k++) {
        sc_sim_config_t s;
        sc_config_t c;
        setup_run(SC_GRADE_NAV, 0, seeds[k], &s, &c);
        assert_int_equal(run_sim(&s, &c, &g_out), 0);
        assert_int_equal(g_out.res.health, SC_HEALTH_OK); /* no false alarm */
        assert_int_equal(g_out.res.counters.reinflations, 0);
        for (i = 0; i < SC_N_PARAMS; i++) {
            const double r = g_out.err[i] / g_out.sigma[i];
            ss += r * r;
            n++;
            if (fabs(r) > worst) {
                worst = fabs(r);
            }
        }
    }
    printf("    noisy nav, 3 seeds x %d parameters: RMS error/sigma %.2f, max %.2f\n",
           SC_N_PARAMS, sqrt(ss / n), worst);
    assert_true(sqrt(ss / n) > 0.6 && sqrt(ss / n) < 1.5);
    assert_true(worst < 4.0);
}

/* MEMS grade (10 mg, 3000 ppm, 50 deg/h errors), seeds 1-6: the spec's
 * bounds (RMS error/sigma 0.6..1.5, none beyond 4). What it took is in
 * docs/MODEL-NOTES.md: the tilt states turn with the fed-back azimuth, the
 * scale columns use the noise-free specific force, |f| - g is weighted for
 * its shared second-order bias, and what the accelerometer bias states take
 * up of the scale error times the unresolved tilt is given back when the
 * tilt is resolved (and what the common scales took up of the magnitude's
 * second-order term). Measured (double): seeds 1-6 RMS 0.71 / 0.81 / 1.09
 * / 0.85 / 0.88 / 1.11, pooled 0.92, worst 2.95 sigma (seed 6,
 * gyro.bias_tc.y); before the releases seed 5 was 7.6 sigma off
 * (acc.bias.z). Health: no re-inflation and no biased innovations. */
static void test_noisy_mems_errors_consistent_with_sigmas(void **state)
{
    double ss = 0.0, worst = 0.0;
    int n = 0, k, i;
    (void)state;
    for (k = 1; k <= 6; k++) {
        sc_sim_config_t s;
        sc_config_t c;
        double ssk = 0.0;
        setup_run(SC_GRADE_MEMS, 0, (uint64_t)k, &s, &c);
        assert_int_equal(run_sim(&s, &c, &g_out), 0);
        assert_int_equal(g_out.res.counters.numeric_errors, 0);
        assert_int_equal(g_out.res.health, SC_HEALTH_OK);
        for (i = 0; i < SC_N_PARAMS; i++) {
            const double r = g_out.err[i] / g_out.sigma[i];
            ss += r * r;
            ssk += r * r;
            n++;
            if (fabs(r) > worst) {
                worst = fabs(r);
            }
        }
        printf("    mems seed %d: RMS error/sigma %.2f, health %s (biased-innovation episodes %u, "
               "reinflations %u)\n",
               k, sqrt(ssk / SC_N_PARAMS), sc_health_str(g_out.res.health),
               g_out.res.counters.innov_biased, g_out.res.counters.reinflations);
    }
    printf("    noisy mems, seeds 1-6 x %d parameters: RMS error/sigma %.2f, max %.2f\n",
           SC_N_PARAMS, sqrt(ss / n), worst);
    assert_true(sqrt(ss / n) > 0.6 && sqrt(ss / n) < 1.5);
    assert_true(worst < 4.0);
}

/* Filter health: a jump of every gyro bias at 1500 s (nav grade, whose
 * final gyro-bias sigmas are ~0.01 deg/h), a sensor event the
 * constant-bias model does not have. The result must not claim health:
 * 10 deg/h (10 a priori sigmas) and 1 deg/h. Recovery is not claimed (see
 * docs/RELIABILITY.md 4a). */
static void test_gyro_bias_jump_is_detected_and_reported(void **state)
{
    static run_sim_out_t jump_out; /* its inputs must not leak into g_out */
    const double steps[2] = {10.0, 1.0};
    sc_sim_config_t s;
    sc_config_t c;
    int k, i;
    (void)state;
    for (k = 0; k < 2; k++) {
        setup_run(SC_GRADE_NAV, 0, 1, &s, &c);
        memset(&jump_out, 0, sizeof jump_out);
        jump_out.step_at_s = 1500.0;
        for (i = 0; i < 3; i++) {
            jump_out.gyro_step[i] = steps[k] * 4.84813681109536e-6;
        }
        assert_int_equal(run_sim(&s, &c, &jump_out), 0);
        printf("    gyro bias jump %.0f deg/h at 1500 s: health %s (biased-innovation episodes %u, "
               "reinflations %u)\n",
               steps[k], sc_health_str(jump_out.res.health), jump_out.res.counters.innov_biased,
               jump_out.res.counters.reinflations);
        assert_true(jump_out.res.health == SC_HEALTH_INCONSISTENT
                    || jump_out.res.health == SC_HEALTH_DIVERGED);
    }
}

#if SC_WITH_LEVER
/* Optional groups: the unit sits off the rotation centre (lever arm drawn
 * with 0.5 m sigma) and has g-sensitive gyro drift; both are estimated. */
static void test_lever_arm_and_gsens_estimated_within_4_sigma(void **state)
{
    sc_sim_config_t s;
    sc_config_t c;
    int i;
    (void)state;
    setup_run(SC_GRADE_NAV, 0, 3, &s, &c);
    s.with_lever = 1;
    s.with_gsens = SC_WITH_GSENS;
    assert_int_equal(run_sim(&s, &c, &g_out), 0);
    for (i = 0; i < 3; i++) {
        const int k = SC_X_LEVER + i - SC_N_NAV;
        printf("    %s: truth %.1f mm, error %.3f mm, sigma %.3f mm\n",
               sc_state_info(SC_X_LEVER + i)->name, g_out.truth[k] * 1e3, g_out.err[k] * 1e3,
               g_out.sigma[k] * 1e3);
        assert_true(g_out.sigma[k] < 2e-3);
    }
    for (i = 0; i < SC_N_PARAMS; i++) {
        assert_true(fabs(g_out.err[i] / g_out.sigma[i]) < 4.0);
    }
}
#endif

/* Faults injected into a nav run: lost samples (bridged), a saturated
 * sample, a repeated sample, the clock jumping 5 s forward, the gyro-x
 * temperature channel dying, and the re-mounts done as data gaps (the
 * attitude is lost: re-alignment). Each is counted; the result stays
 * consistent with its sigmas. */
typedef struct {
    int64_t clock_offset;
    int dup_done, sat_done;
} faults_t;

static sc_sim_fault_action_t inject(void *user, sc_sim_event_t *ev)
{
    faults_t *f = user;
    if (ev->type == SC_SIM_EV_IMU) {
        const double t = ev->imu.t;
        if (t > 700.0) {
            f->clock_offset = 5000000;
        }
        ev->imu.utime += f->clock_offset;
        if (t > 300.0 && t < 300.035) {
            return SC_SIM_FAULT_DROP;       /* 3 samples lost */
        }
        if (t > 500.0 && !f->sat_done) {
            f->sat_done = 1;
            ev->imu.status |= SC_SIM_ST_GYRO_SAT;
        }
        if (t > 600.0 && !f->dup_done) {
            f->dup_done = 1;
            return SC_SIM_FAULT_DUPLICATE;
        }
    } else {
        ev->temp.utime += f->clock_offset;
    }
    return SC_SIM_FAULT_PASS;
}

static void test_faults_are_counted_and_the_result_stays_consistent(void **state)
{
    sc_sim_config_t s;
    sc_config_t c;
    sc_sim_plan_opts_t po;
    static faults_t f;
    const sc_counters_t *k;
    double ss = 0.0, worst = 0.0;
    int i;
    (void)state;
    setup_run(SC_GRADE_NAV, 0, 21, &s, &c);
    sc_sim_plan_opts_default(&po);
    po.remount_gap = 1;
    assert_int_equal(sc_sim_plan_three_cycles(&s, &po), SC_OK);
    memset(&f, 0, sizeof f);
    s.fault_cb = inject;
    s.fault_user = &f;
    s.temp_dead_mask = 1u << 3; /* gyro x temperature */
    s.temp_dead_from = 800.0;
    assert_int_equal(run_sim(&s, &c, &g_out), 0);
    k = &g_out.res.counters;
    printf("    lost %u bridged %u rej_status %u rej_duplicate %u time_anomalies %u "
           "realignments %u temp_substituted %u thermal rej_flagged %u\n",
           k->lost, k->bridged, k->rej_status, k->rej_duplicate, k->time_anomalies,
           k->realignments, k->temp_substituted, g_out.res.thermal.rej_flagged);
    assert_int_equal(k->rej_status, 1);
    assert_int_equal(k->rej_duplicate, 1);
    assert_int_equal(k->bridged, 4);          /* the 3 lost and the saturated one */
    assert_true(k->time_anomalies >= 1);
    assert_int_equal(k->realignments, 2);     /* two re-mounts as data gaps */
    assert_int_equal(k->lost, 3 + 2 * 6000); /* 3 dropped, two 60 s gaps */
    assert_true(k->temp_substituted > 1000);
    assert_true(g_out.res.thermal.rej_flagged > 1000);
    assert_int_equal(g_out.res.phase, SC_PHASE_RUNNING);
    for (i = 0; i < SC_N_PARAMS; i++) {
        const double r = g_out.err[i] / g_out.sigma[i];
        assert_true(isfinite(r) && g_out.sigma[i] > 0.0);
        ss += r * r;
        if (fabs(r) > worst) {
            worst = fabs(r);
        }
    }
    printf("    with faults: RMS error/sigma %.2f, max %.2f\n", sqrt(ss / SC_N_PARAMS), worst);
    assert_true(worst < 4.5);
}

/* A unit whose temperature sensors are all dead from the start is a unit
 * without a temperature sensor: its temperature terms cannot be modelled,
 * so those groups keep their a priori (no false confidence, reported as not
 * estimated), and everything else is measured. */
static void test_dead_temperature_sensors_fix_the_temperature_groups(void **state)
{
    sc_sim_config_t s;
    sc_config_t c;
    double worst_t = 1.0, best_other = 1.0;
    int i;
    (void)state;
    setup_run(SC_GRADE_NAV, 0, 4, &s, &c);
    s.temp_dead_mask = 0x3Fu;
    s.temp_dead_from = 0.0;
    assert_int_equal(run_sim(&s, &c, &g_out), 0);
    assert_true(g_out.res.counters.cycles > 20000);
    assert_int_equal(g_out.res.counters.no_temperature, g_out.res.counters.cycles);
    assert_true(g_out.res.counters.meas_used > 2 * g_out.res.counters.cycles);
    assert_int_equal(g_out.res.groups_unobserved, SC_GROUP_TEMPERATURE);
    for (i = 0; i < SC_N_PARAMS; i++) {
        const int k = SC_N_NAV + i;
        const double r = g_out.sigma0[i] / g_out.sigma[i];
        if (k >= SC_X_ACC_BIAS_TC && k < SC_X_END_BASE) {
            worst_t = r > worst_t ? r : worst_t;
        } else {
            best_other = r > best_other ? r : best_other;
        }
    }
    printf("    all temperature channels dead: %u cycles measured at t_ref, temperature groups "
           "largest sigma0/sigma %.4f, the others up to %.0f\n",
           g_out.res.counters.no_temperature, worst_t, best_other);
    /* their columns are exactly zero; what moves their sigmas is the
     * float32 round-off of the Bierman update's d_j alpha_{j-1} / alpha_j
     * on states it does not touch (1e-4 over 66,000 updates; double: 0) */
    assert_true(worst_t < 1.001);
    assert_true(best_other > 10.0);
}

/* Checkpoint mid-run, restore into wiped memory, continue: the result is
 * the uninterrupted run's, bit for bit. */
static void test_checkpoint_resume_is_bit_exact(void **state)
{
    sc_sim_config_t s;
    sc_config_t c;
    static run_sim_out_t a, b;
    (void)state;
    setup_run(SC_GRADE_NAV, 0, 7, &s, &c);
    a.checkpoint_at = 0;
    assert_int_equal(run_sim(&s, &c, &a), 0);
    b.checkpoint_at = 77777;
    assert_int_equal(run_sim(&s, &c, &b), 0);
    assert_int_equal(b.checkpoint_status, SC_OK);
    assert_memory_equal(a.res.value, b.res.value, sizeof a.res.value);
    assert_memory_equal(a.res.sigma, b.res.sigma, sizeof a.res.sigma);
}

/* A corrupted or truncated checkpoint is refused; the instance is untouched. */
static void test_checkpoint_corrupted_or_truncated_is_refused(void **state)
{
    static sc_calib_t c1, c2;
    sc_config_t cfg;
    size_t n = sc_checkpoint_size(), len = 0;
    uint8_t *buf = malloc(n);
    (void)state;
    assert_non_null(buf);
    sc_config_default(&cfg, SC_GRADE_NAV);
    assert_int_equal(sc_init(&c1, &cfg), SC_OK);
    assert_int_equal(sc_checkpoint_save(&c1, buf, n, &len), SC_OK);
    assert_int_equal(len, n);
    assert_int_equal(sc_checkpoint_save(&c1, buf, n - 1, &len), SC_E_ARG);
    memset(&c2, 0x5A, sizeof c2);
    assert_int_equal(sc_checkpoint_load(&c2, buf, n - 1), SC_E_FORMAT);
    buf[n / 2] ^= 0x10;
    assert_int_equal(sc_checkpoint_load(&c2, buf, n), SC_E_CRC);
    buf[n / 2] ^= 0x10;
    buf[0] ^= 0x01; /* magic */
    assert_int_equal(sc_checkpoint_load(&c2, buf, n), SC_E_FORMAT);
    buf[0] ^= 0x01;
    assert_int_equal(((uint8_t *)&c2)[100], 0x5A);
    assert_int_equal(sc_checkpoint_load(&c2, buf, n), SC_OK);
    /* intact (CRC right) but unhealthy: a non-positive D is refused */
    sc_inspect_mut(&c1)->ud.d[3] = (sc_real_t)-1.0;
    assert_int_equal(sc_checkpoint_save(&c1, buf, n, &len), SC_OK);
    assert_int_equal(sc_checkpoint_load(&c2, buf, n), SC_E_FORMAT);
    sc_inspect_mut(&c1)->ud.d[3] = (sc_real_t)NAN;
    assert_int_equal(sc_checkpoint_save(&c1, buf, n, &len), SC_OK);
    assert_int_equal(sc_checkpoint_load(&c2, buf, n), SC_E_FORMAT);
    free(buf);
}

/* Bad samples at the API are rejected and counted; the filter stays healthy. */
static void test_bad_samples_rejected_and_counted(void **state)
{
    static sc_calib_t c;
    sc_config_t cfg;
    sc_result_t r;
    const int32_t th[3] = {0, 0, 0};
    const int32_t v[3] = {0, 0, 98155}; /* 1 g over 10 ms at 1e-6 m/s */
    const int32_t absurd[3] = {0x7FFFFFFF, 0, 0};
    int64_t t = 1000000;
    int32_t seq = 0;
    int k;
    (void)state;
    sc_config_default(&cfg, SC_GRADE_NAV);
    assert_int_equal(sc_init(&c, &cfg), SC_OK);
    for (k = 0; k < 100; k++) {
        t += 10000;
        assert_int_equal(sc_push_imu(&c, t, ++seq, th, v, 0), SC_OK);
    }
    assert_int_equal(sc_push_imu(&c, t, seq, th, v, 0), SC_E_REJECTED);          /* repeat */
    assert_int_equal(sc_push_imu(&c, t - 5000, seq + 1, th, v, 0), SC_E_REJECTED); /* time back */
    assert_int_equal(sc_push_imu(&c, t + 10000, seq - 3, th, v, 0), SC_E_REJECTED); /* seq back */
    assert_int_equal(sc_push_imu(&c, t + 10000, seq + 1, th, v, SC_IMU_GYRO_SAT), SC_E_REJECTED);
    assert_int_equal(sc_push_imu(&c, t + 20000, seq + 2, absurd, v, 0), SC_E_REJECTED);
    assert_int_equal(sc_push_imu(&c, t + 30000, seq + 3, th, v, 0), SC_OK); /* bridges 2 */
    assert_int_equal(sc_push_imu(NULL, t, seq, th, v, 0), SC_E_ARG);
    assert_int_equal(sc_get_result(&c, &r), SC_OK);
    assert_int_equal(r.counters.rej_duplicate, 1);
    assert_int_equal(r.counters.rej_order, 2);
    assert_int_equal(r.counters.rej_status, 1);
    assert_int_equal(r.counters.rej_range, 1);
    assert_int_equal(r.counters.lost, 0);     /* both missing ones were rejected, not lost */
    assert_int_equal(r.counters.bridged, 2);
    for (k = 0; k < SC_N_PARAMS; k++) {
        assert_true(isfinite((double)r.value[k]) && isfinite((double)r.sigma[k]));
    }
}

static int tdot_index(int axis)
{
    return SC_X_GYRO_BIAS_TDOT + axis - SC_N_NAV;
}

static void profile_ratios(void (*prof)(sc_sim_temp_cfg_t *), double ramp, double ratio[3])
{
    sc_sim_config_t s;
    sc_config_t c;
    int a;
    setup_run(SC_GRADE_NAV, 0, 1, &s, &c);
    if (prof != NULL) {
        prof(&s.temp);
    } else {
        sc_sim_temp_ramp(&s.temp, ramp);
    }
    assert_int_equal(run_sim(&s, &c, &g_out), 0);
    for (a = 0; a < 3; a++) {
        ratio[a] = g_out.sigma0[tdot_index(a)] / g_out.sigma[tdot_index(a)];
    }
}

/* MODEL.md's observability facts: with a single exponential dT/dt is an
 * affine function of T, with a single ramp it is constant, so the drift's
 * dependence on dT/dt cannot be told from the bias and its temperature
 * coefficient: gyro.bias_tdot's sigma barely shrinks. A chamber sawtooth
 * (both signs of dT/dt) separates them. */
static void test_degenerate_profiles_do_not_separate_bias_tdot(void **state)
{
    double r_exp[3], r_ramp[3], r_ch[3], r_sh[3];
    int a;
    (void)state;
    profile_ratios(sc_sim_temp_single_exp, 0.0, r_exp);
    profile_ratios(NULL, 0.005, r_ramp);
    profile_ratios(sc_sim_temp_chamber, 0.0, r_ch);
    profile_ratios(sc_sim_temp_self_heating, 0.0, r_sh);
    printf("    sigma0/sigma of gyro.bias_tdot x y z:\n"
           "      single exponential %5.1f %5.1f %5.1f\n"
           "      single ramp        %5.1f %5.1f %5.1f\n"
           "      self-heating       %5.1f %5.1f %5.1f   (several time constants)\n"
           "      chamber sawtooth   %5.1f %5.1f %5.1f\n",
           r_exp[0], r_exp[1], r_exp[2], r_ramp[0], r_ramp[1], r_ramp[2],
           r_sh[0], r_sh[1], r_sh[2], r_ch[0], r_ch[1], r_ch[2]);
    for (a = 0; a < 3; a++) {
        assert_true(r_exp[a] < 1.5);
        assert_true(r_ramp[a] < 1.2);
        assert_true(r_ch[a] > 10.0);
        assert_true(r_sh[a] > r_exp[a]);
    }
}

/* Heading (MODEL.md): gyrocompassing with a 1 deg/h bias leaves an azimuth
 * uncertainty of about 0.1 rad, and a filter linearised in azimuth would
 * then bias the along-axis gyro bias by several sigmas. Here the azimuth is
 * never linearised (docs/MODEL-NOTES.md): the static period leaves the
 * horizontal Earth rate known only to the gyro bias, i.e. the azimuth to
 * ~0.1 rad, and the gyro biases end up consistent with their sigmas over
 * several seeds. */
static void test_heading_uncertainty_of_gyrocompassing_keeps_gyro_biases_consistent(void **state)
{
    const uint64_t seeds[] = {11, 12, 13, 14, 15};
    double worst = 0.0, az;
    int k, a;
    (void)state;
    {
        sc_sim_config_t s;
        sc_config_t c;
        const double uh = 7.292115e-5 * cos(0.97302106);
        setup_run(SC_GRADE_NAV, 0, 11, &s, &c);
        sc_sim_plan_clear(&s);
        sc_sim_plan_static(&s, 120.0);
        assert_int_equal(run_sim(&s, &c, &g_out), 0);
        /* the horizontal Earth rate's error across north is the azimuth */
        az = (double)g_out.res.earth_sigma[0] / uh;
        printf("    after 120 s static: azimuth sigma %.3f rad (earth.e sigma %.3f deg/h)\n", az,
               (double)g_out.res.earth_sigma[0] / 4.84813681109536e-6);
        assert_true(az > 0.05 && az < 0.3);
    }
    for (k = 0; k < 5; k++) {
        sc_sim_config_t s;
        sc_config_t c;
        setup_run(SC_GRADE_NAV, 0, seeds[k], &s, &c);
        assert_int_equal(run_sim(&s, &c, &g_out), 0);
        assert_int_equal(g_out.res.health, SC_HEALTH_OK); /* no false alarm */
        assert_int_equal(g_out.res.counters.reinflations, 0);
        for (a = 0; a < 3; a++) {
            const int i = SC_X_GYRO_BIAS + a - SC_N_NAV;
            const double r = g_out.err[i] / g_out.sigma[i];
            if (fabs(r) > worst) {
                worst = fabs(r);
            }
        }
    }
    printf("    gyro.bias x y z over 5 seeds: worst |error|/sigma %.2f\n", worst);
    assert_true(worst < 3.5);
}

/* The golden result (tests/golden/nav_seed5.txt, written by the double
 * build with `make golden`): a change indicator in the double build (any
 * numerical change shows, tolerance 1e-6 sigma), and the float32 build's
 * agreement with double (estimates within 0.1 sigma, sigmas within 1 %). */
static void test_float_and_double_agree_with_golden(void **state)
{
    sc_sim_config_t s;
    sc_config_t c;
    FILE *f;
    char name[64];
    double v, sg, worst_v = 0.0, worst_s = 0.0;
    int i, n = 0;
    (void)state;
    if (SC_N_STATES != 41) {
        skip(); /* the golden is of the default configuration */
    }
    setup_run(SC_GRADE_NAV, 0, 5, &s, &c);
    assert_int_equal(run_sim(&s, &c, &g_out), 0);
    if (getenv("SC_WRITE_GOLDEN") != NULL) {
        f = fopen("tests/golden/nav_seed5.txt", "w");
        assert_non_null(f);
        for (i = 0; i < SC_N_PARAMS; i++) {
            fprintf(f, "%s %.17g %.17g\n", sc_state_info(SC_N_NAV + i)->name,
                    (double)g_out.res.value[i], (double)g_out.res.sigma[i]);
        }
        fclose(f);
        skip();
    }
    f = fopen("tests/golden/nav_seed5.txt", "r");
    assert_non_null(f);
    while (fscanf(f, "%63s %lf %lf", name, &v, &sg) == 3) {
        const int k = sc_state_index(name);
        double dv, ds;
        assert_true(k >= SC_N_NAV);
        dv = fabs((double)g_out.res.value[k - SC_N_NAV] - v) / sg;
        ds = fabs((double)g_out.res.sigma[k - SC_N_NAV] - sg) / sg;
        if (dv > worst_v) worst_v = dv;
        if (ds > worst_s) worst_s = ds;
        n++;
    }
    fclose(f);
    assert_int_equal(n, SC_N_PARAMS);
    printf("    %s build against the double golden: estimates within %.2e sigma, sigmas within %.2e\n",
           SC_REAL_NAME, worst_v, worst_s);
#if SC_REAL_DOUBLE
    assert_true(worst_v < 1e-6 && worst_s < 1e-6);
#else
    assert_true(worst_v < 0.1 && worst_s < 0.01);
#endif
}

/* sc_recentre_prior (lib/ref): x += P P0^-1 (p0 - cfg.p0) with P the full
 * covariance of the factors, P0 = diag(s^2) as sc_init set it (s = sigma0,
 * or sigma0 * SC_FIXED_SIGMA_SCALE for a held group), no weight on the
 * SC_N_NAV frame states; then cfg.p0 = p0. Checked against a dense double
 * reference on a known non-diagonal P, then the identity it rests on with
 * the library's own Bierman updates: a run from prior mean a recentred on
 * b equals the run from prior mean b. */
static double rc_pattern(int i, int j)
{
    /* fixed pseudo-random values in [-1, 1] */
    const unsigned h = (unsigned)(i * 7919 + j * 104729 + 12345) * 2654435761u;
    return (double)(h >> 8) / (double)(1u << 24) * 2.0 - 1.0;
}

static double rc_sigma(const sc_instance_t *ci, int k)
{
    return sc_estimated(ci, k) ? (double)ci->cfg.sigma0[k]
                               : (double)ci->cfg.sigma0[k] * (double)SC_FIXED_SIGMA_SCALE;
}

/* The identity sc_recentre_prior rests on, with the library's Bierman
 * update as measure() applies it (x is the part not yet applied to p, the
 * innovation about p + x): 20 scalar measurements of 8 states, run A from
 * cfg.p0 = a (with cfg.sigma0 = tight where tight is not NULL) and
 * swapped to the prior (b, sigma0), run B from cfg.p0 = b. In this linear
 * problem p + x and the covariance must agree exactly (to rounding). */
static void check_recentre_prior_run(const double *tight);
static void check_recentre_prior_matches_a_run_from_the_other_prior(void)
{
    enum { N = SC_N_STATES };
    double tight[N];
    int k;
    check_recentre_prior_run(NULL);
    for (k = 0; k < N; k++) {
        /* a pass from a previous estimate: some sigmas 0.3 of the user's,
         * one larger, a nav state's too (not swapped: kept as it is) */
        tight[k] = k == SC_X_GYRO_BIAS + 2 ? 1.5 : (k % 3 == 0 ? 0.3 : 1.0);
    }
    check_recentre_prior_run(tight);
}

static void check_recentre_prior_run(const double *tight)
{
    enum { N = SC_N_STATES, M = 20, NS = 8 };
    static sc_calib_t ca, cb;
    static const int st[NS] = {SC_X_ATT + 0,          SC_X_ACC_BIAS + 0, SC_X_ACC_GAMMA + 2,
                               SC_X_GYRO_BIAS + 1,    SC_X_GYRO_BIAS + 2, SC_X_GYRO_THETA + 0,
                               SC_X_ACC_SCALE_TC + 1, SC_X_GYRO_BIAS_TC + 2};
    const double tol = sizeof(sc_real_t) == sizeof(float) ? 1e-4 : 1e-9;
    const double sr = 1.5; /* measurement noise sigma, normalised units */
    sc_config_t cfg;
    sc_instance_t *ia, *ib;
    sc_real_t a[N], b[N], h[N], s_user[N], va[N], vb[N];
    double xt[N], z[M], worst = 0.0, worst_v = 0.0, naive = 0.0;
    int j, k, q;
    sc_config_default(&cfg, SC_GRADE_MEMS);
    memcpy(a, cfg.p0, sizeof a);
    for (q = 1; q < NS; q++) {
        k = st[q];
        a[k] += (sc_real_t)(0.2 * (double)cfg.sigma0[k] * rc_pattern(k, 2000));
    }
    memcpy(b, a, sizeof b);
    for (q = 1; q < NS; q++) {
        k = st[q];
        b[k] += (sc_real_t)((double)cfg.sigma0[k] * (q % 2 ? 0.9 : -0.6));
    }
    for (k = 0; k < N; k++) {
        xt[k] = (k < SC_N_NAV ? 0.0 : (double)a[k]) + 0.7 * (double)cfg.sigma0[k] * rc_pattern(k, 3000);
    }
    for (j = 0; j < M; j++) {
        double v = 0.0;
        for (q = 0; q < NS; q++) {
            v += rc_pattern(j, 4000 + q) / (double)cfg.sigma0[st[q]] * xt[st[q]];
        }
        z[j] = v + sr * rc_pattern(j, 5000);
    }
    memcpy(cfg.p0, b, sizeof b);
    assert_int_equal(sc_init(&cb, &cfg), SC_OK);
    memcpy(s_user, cfg.sigma0, sizeof s_user);
    for (k = 0; tight != NULL && k < N; k++) {
        cfg.sigma0[k] = k < SC_N_NAV ? cfg.sigma0[k] : (sc_real_t)(tight[k] * (double)cfg.sigma0[k]);
    }
    memcpy(cfg.p0, a, sizeof a);
    assert_int_equal(sc_init(&ca, &cfg), SC_OK);
    ia = sc_inspect_mut(&ca);
    ib = sc_inspect_mut(&cb);
    for (j = 0; j < M; j++) {
        sc_instance_t *const ci[2] = {ia, ib};
        int r;
        memset(h, 0, sizeof h);
        for (q = 0; q < NS; q++) {
            h[st[q]] = (sc_real_t)(rc_pattern(j, 4000 + q) / (double)cfg.sigma0[st[q]]);
        }
        for (r = 0; r < 2; r++) {
            double zp = z[j];
            for (k = 0; k < N; k++) {
                zp -= (double)h[k] * (double)ci[r]->p[k];
            }
            assert_int_equal(sc_ud_bierman_update(&ci[r]->ud, ci[r]->x, h, (sc_real_t)zp,
                                                  (sc_real_t)(sr * sr), SC_R(0.0), NULL, NULL),
                             SC_OK);
        }
    }
    for (k = 0; k < N; k++) {
        /* without recentring the two runs differ by about the prior shift */
        const double d = fabs(((double)ia->p[k] + (double)ia->x[k]) - ((double)ib->p[k] + (double)ib->x[k]));
        if (d / (double)cfg.sigma0[k] > naive) {
            naive = d / (double)cfg.sigma0[k];
        }
    }
    assert_int_equal(sc_recentre_prior(&ca, b, s_user), SC_OK);
    assert_memory_equal(ia->cfg.sigma0, s_user, sizeof s_user);
    assert_int_equal(sc_ud_variances(&ia->ud, va), SC_OK);
    assert_int_equal(sc_ud_variances(&ib->ud, vb), SC_OK);
    for (k = 0; k < N; k++) {
        const double d = fabs(((double)ia->p[k] + (double)ia->x[k]) - ((double)ib->p[k] + (double)ib->x[k]));
        const double dv = fabs(sqrt((double)va[k]) - sqrt((double)vb[k])) / rc_sigma(ib, k);
        if (d / rc_sigma(ia, k) > worst) {
            worst = d / rc_sigma(ia, k);
        }
        worst_v = dv > worst_v ? dv : worst_v;
    }
    printf("    %s run A vs run B: max |diff|/sigma0 %.3g, sigmas %.3g (tol %.0e), not swapped %.3g\n",
           tight ? "prior-swapped" : "recentred", worst, worst_v, tol, naive);
    assert_true(naive > 0.1);
    assert_true(worst <= tol);
    assert_true(worst_v <= tol);
}

static void test_recentre_prior_against_dense_reference(void **state)
{
    enum { N = SC_N_STATES };
    static sc_calib_t cal;
    static double Pk[N * N], A[N * N];
    static sc_real_t Pr[N * N];
    const double tol = sizeof(sc_real_t) == sizeof(float) ? 1e-4 : 1e-9;
    const int held = SC_X_GYRO_BIAS_TDOT + 1;
    sc_config_t cfg;
    sc_instance_t *c;
    sc_real_t p0_new[N], p0_bad[N], x0[N], x1[N];
    sc_ud_t ud0;
    double s[N], w[N], dx_ref[N], mag[N], worst = 0.0, nav_gap = 0.0, dx_max = 0.0;
    int i, j, k;
    (void)state;

    /* 1. an instance with one group held, its factors replaced by a dense SPD P */
    sc_config_default(&cfg, SC_GRADE_MEMS);
    cfg.groups &= ~SC_GROUP_GYRO_BIAS_TDOT;
    assert_int_equal(sc_init(&cal, &cfg), SC_OK);
    c = sc_inspect_mut(&cal);
    assert_false(sc_estimated(c, held));
    for (k = 0; k < N; k++) {
        s[k] = rc_sigma(c, k);
        assert_true(s[k] > 0.0);
        for (j = 0; j < N; j++) {
            A[k * N + j] = rc_pattern(k, j);
        }
    }
    /* P = S (A A^T / N + 0.5 I) S: correlations up to about 0.5, the
     * diagonal about s^2 */
    for (i = 0; i < N; i++) {
        for (j = 0; j < N; j++) {
            double a = 0.0;
            for (k = 0; k < N; k++) {
                a += A[i * N + k] * A[j * N + k];
            }
            a = a / N + (i == j ? 0.5 : 0.0);
            Pk[i * N + j] = s[i] * a * s[j];
        }
    }
    for (i = 0; i < N; i++) {
        for (j = 0; j < N; j++) {
            Pr[i * N + j] = (sc_real_t)Pk[i * N + j];
        }
    }
    assert_int_equal(sc_ud_factor(&c->ud, N, Pr), SC_OK);
    /* the factors hold P_known (to rounding) */
    assert_int_equal(sc_ud_to_cov(&c->ud, Pr), SC_OK);
    for (i = 0; i < N * N; i++) {
        assert_true(fabs((double)Pr[i] - Pk[i]) <= tol * sqrt(Pk[(i / N) * (N + 1)] * Pk[(i % N) * (N + 1)]));
    }
    for (k = 0; k < N; k++) {
        c->x[k] = (sc_real_t)(0.3 * s[k] * rc_pattern(k, 1000));
    }

    /* 2. offsets on several parameters, one held state and one nav state */
    memcpy(p0_new, c->cfg.p0, sizeof p0_new);
    p0_new[SC_X_ACC_BIAS + 1] += (sc_real_t)(0.5 * s[SC_X_ACC_BIAS + 1]);
    p0_new[SC_X_ACC_GAMMA + 3] += (sc_real_t)(-0.7 * s[SC_X_ACC_GAMMA + 3]);
    p0_new[SC_X_GYRO_BIAS + 2] += (sc_real_t)(-0.8 * s[SC_X_GYRO_BIAS + 2]);
    p0_new[SC_X_GYRO_THETA + 4] += (sc_real_t)(0.3 * s[SC_X_GYRO_THETA + 4]);
    p0_new[SC_X_ACC_BIAS_TC] += (sc_real_t)(1.2 * s[SC_X_ACC_BIAS_TC]);
    p0_new[held] += (sc_real_t)(0.4 * s[held]);
    p0_new[SC_X_EARTH + 1] += (sc_real_t)(2.0 * s[SC_X_EARTH + 1]); /* no effect */
    for (k = 0; k < N; k++) {
        w[k] = k < SC_N_NAV ? 0.0 : ((double)p0_new[k] - (double)c->cfg.p0[k]) / (s[k] * s[k]);
    }
    for (i = 0; i < N; i++) {
        double a = 0.0, m = 0.0, nav = 0.0;
        for (k = 0; k < N; k++) {
            a += Pk[i * N + k] * w[k];
            m += fabs(Pk[i * N + k] * w[k]);
        }
        /* what a weight on the nav state would have added */
        nav = Pk[i * N + SC_X_EARTH + 1] * ((double)p0_new[SC_X_EARTH + 1] - (double)c->cfg.p0[SC_X_EARTH + 1])
              / (s[SC_X_EARTH + 1] * s[SC_X_EARTH + 1]);
        dx_ref[i] = a;
        mag[i] = m + fabs((double)c->x[i]);
        if (fabs(nav) / mag[i] > nav_gap) {
            nav_gap = fabs(nav) / mag[i];
        }
        if (fabs(a) / s[i] > dx_max) {
            dx_max = fabs(a) / s[i];
        }
    }
    assert_true(dx_max > 0.5);       /* the reference moves x by sigmas */
    assert_true(nav_gap > 100.0 * tol); /* a nav weight would be seen */
    memcpy(x0, c->x, sizeof x0);
    ud0 = c->ud;
    assert_int_equal(sc_recentre_prior(&cal, p0_new, c->cfg.sigma0), SC_OK);
    for (i = 0; i < N; i++) {
        const double e = fabs(((double)c->x[i] - (double)x0[i]) - dx_ref[i]) / mag[i];
        if (e > worst) {
            worst = e;
        }
    }
    printf("    recentre: max |dx - P P0^-1 dp| / scale %.3g (tol %.0e), max |dx|/s %.3g\n",
           worst, tol, dx_max);
    assert_true(worst <= tol);
    assert_memory_equal(c->cfg.p0, p0_new, sizeof p0_new);
    assert_memory_equal(&c->ud, &ud0, sizeof ud0); /* the variances unchanged */

    /* 3. the same p0 again: nothing moves */
    memcpy(x1, c->x, sizeof x1);
    assert_int_equal(sc_recentre_prior(&cal, p0_new, c->cfg.sigma0), SC_OK);
    assert_memory_equal(c->x, x1, sizeof x1);
    assert_memory_equal(c->cfg.p0, p0_new, sizeof p0_new);

    /* 4. bad arguments */
    assert_int_equal(sc_recentre_prior(NULL, p0_new, c->cfg.sigma0), SC_E_ARG);
    assert_int_equal(sc_recentre_prior(&cal, NULL, c->cfg.sigma0), SC_E_ARG);
    memcpy(p0_bad, p0_new, sizeof p0_bad);
    p0_bad[SC_X_GYRO_BIAS] = (sc_real_t)NAN;
    assert_int_equal(sc_recentre_prior(&cal, p0_bad, c->cfg.sigma0), SC_E_NAN);
    assert_memory_equal(c->x, x1, sizeof x1);
    assert_memory_equal(c->cfg.p0, p0_new, sizeof p0_new);
    assert_memory_equal(&c->ud, &ud0, sizeof ud0);
    memcpy(p0_bad, p0_new, sizeof p0_bad);
    p0_bad[SC_X_ATT] = (sc_real_t)NAN; /* a nav entry has no weight, but is not taken */
    assert_int_equal(sc_recentre_prior(&cal, p0_bad, c->cfg.sigma0), SC_E_NAN);
    assert_memory_equal(c->cfg.p0, p0_new, sizeof p0_new);
    assert_int_equal(sc_recentre_prior(&cal, p0_new, NULL), SC_E_ARG);
    memcpy(p0_bad, c->cfg.sigma0, sizeof p0_bad);
    p0_bad[SC_X_GYRO_THETA + 3] = (sc_real_t)NAN;
    assert_int_equal(sc_recentre_prior(&cal, p0_new, p0_bad), SC_E_NAN);
    p0_bad[SC_X_GYRO_THETA + 3] = SC_R(0.0); /* a zero prior sigma */
    assert_int_equal(sc_recentre_prior(&cal, p0_new, p0_bad), SC_E_NAN);
    assert_memory_equal(c->x, x1, sizeof x1);
    assert_memory_equal(&c->ud, &ud0, sizeof ud0);

    /* 5. the linear-Gaussian identity, with Bierman updates */
    check_recentre_prior_matches_a_run_from_the_other_prior();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_opaque_size_holds_the_instance_tightly),
        cmocka_unit_test(test_noise_free_nav_errors_within_sigma),
        cmocka_unit_test(test_noisy_nav_errors_consistent_with_sigmas),
        cmocka_unit_test(test_noisy_mems_errors_consistent_with_sigmas),
#if SC_WITH_LEVER
        cmocka_unit_test(test_lever_arm_and_gsens_estimated_within_4_sigma),
#endif
        cmocka_unit_test(test_gyro_bias_jump_is_detected_and_reported),
        cmocka_unit_test(test_checkpoint_resume_is_bit_exact),
        cmocka_unit_test(test_checkpoint_corrupted_or_truncated_is_refused),
        cmocka_unit_test(test_bad_samples_rejected_and_counted),
        cmocka_unit_test(test_faults_are_counted_and_the_result_stays_consistent),
        cmocka_unit_test(test_dead_temperature_sensors_fix_the_temperature_groups),
        cmocka_unit_test(test_degenerate_profiles_do_not_separate_bias_tdot),
        cmocka_unit_test(test_heading_uncertainty_of_gyrocompassing_keeps_gyro_biases_consistent),
        cmocka_unit_test(test_float_and_double_agree_with_golden),
        cmocka_unit_test(test_recentre_prior_against_dense_reference),
    };
    return cmocka_run_group_tests_name("calib", tests, NULL, NULL);
}

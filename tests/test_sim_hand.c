/* test_sim_hand.c - hand motion in the truth simulator (tools/sim): the
 * Ferraris-like and poses hand plans and the three-cycle plan with hand
 * re-mounts. Rests really at rest (zero relative rate, |f| = g, zero
 * velocity); rates and translation accelerations within the requested
 * bounds (and reaching a good part of them); the kinematics against finite
 * differences (w from C, pos -> vel -> acc, f = C^T (acc + (0,0,g)));
 * the exact increments, integrated by a strapdown, give back the true
 * attitude, velocity and position; determinism; bad options refused. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "sc_params.h"
#include "sc_sim.h"

#define DEG SC_SIM_DEG
#define GRAV 9.8155
#define OMEGA 7.292115e-5
#define LAT (55.75 * DEG)

static sc_sim_t g_sim, g_sim2;

/* ------------------------------------------------------------ helpers */

static double norm3(const double a[3])
{
    return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

static void cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

static void mat_vec(const double A[9], const double x[3], double y[3])
{
    int i;
    for (i = 0; i < 3; i++) {
        y[i] = A[3 * i] * x[0] + A[3 * i + 1] * x[1] + A[3 * i + 2] * x[2];
    }
}

static void mat_tvec(const double A[9], const double x[3], double y[3])
{
    int i;
    for (i = 0; i < 3; i++) {
        y[i] = A[i] * x[0] + A[3 + i] * x[1] + A[6 + i] * x[2];
    }
}

static void mat_mul(const double A[9], const double B[9], double C[9])
{
    int i, j;
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            C[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
        }
    }
}

/* angle of A B^T (small angles: |A - B|_F / sqrt 2, no acos round-off) */
static double angle_between(const double A[9], const double B[9])
{
    double c = 0.0;
    int i;
    for (i = 0; i < 9; i++) {
        c += (A[i] - B[i]) * (A[i] - B[i]);
    }
    c = sqrt(0.5 * c);
    return c < 1.0 ? 2.0 * asin(0.5 * c) : c;
}

static void ideal(sc_sim_config_t *cfg)
{
    sc_sim_config_default(cfg);
    sc_sim_config_ideal(cfg);
    cfg->truth_mode = SC_SIM_TRUTH_ZERO;
    cfg->wobble = 0.0;
    cfg->mount_sigma = 0.0;
}

typedef struct {
    double max_rate_move, max_rate_spin, max_acc, max_rest_rate, max_rest_fdev, max_rest_vel;
    double max_tilt_rest; /* not used in assertions */
    int n_rest_samples, n_move_samples;
} motion_stats_t;

/* Samples the truth every h seconds over the whole plan. */
static void scan(sc_sim_t *s, double h, motion_stats_t *m)
{
    const double T = sc_sim_duration(s);
    double t;
    memset(m, 0, sizeof *m);
    for (t = 0.0; t <= T; t += h) {
        sc_sim_truth_t tr;
        const sc_sim_segment_t *g;
        assert_int_equal(sc_sim_truth_at(s, 0, t, &tr), SC_OK);
        if (tr.table.seg < 0) {
            continue;
        }
        g = &s->cfg.seg[tr.table.seg];
        if (norm3(tr.acc) > m->max_acc) {
            m->max_acc = norm3(tr.acc);
        }
        if (g->type == SC_SIM_SEG_STATIC) {
            const double dev = fabs(norm3(tr.f) - GRAV);
            m->n_rest_samples++;
            m->max_rest_rate = fmax(m->max_rest_rate, norm3(tr.w_rel));
            m->max_rest_fdev = fmax(m->max_rest_fdev, dev);
            m->max_rest_vel = fmax(m->max_rest_vel, norm3(tr.vel));
        } else if (g->type == SC_SIM_SEG_HAND) {
            m->n_move_samples++;
            if (g->hand_kind == SC_SIM_HAND_SPIN) {
                m->max_rate_spin = fmax(m->max_rate_spin, norm3(tr.w_rel));
            } else {
                m->max_rate_move = fmax(m->max_rate_move, norm3(tr.w_rel));
            }
        }
    }
}

static void count_segments(const sc_sim_config_t *cfg, int *n_hand, int *n_spin, int *n_rest)
{
    int k;
    *n_hand = *n_spin = *n_rest = 0;
    for (k = 0; k < cfg->n_segs; k++) {
        if (cfg->seg[k].type == SC_SIM_SEG_HAND) {
            (*n_hand)++;
            *n_spin += cfg->seg[k].hand_kind == SC_SIM_HAND_SPIN;
        } else if (cfg->seg[k].type == SC_SIM_SEG_STATIC) {
            (*n_rest)++;
        }
    }
}

/* ------------------------------------------------------------ tests */

/* Ferraris: six faces, each instrument axis up then down, at rest 9 s;
 * then a spin per axis with that axis vertical. Rests: zero relative rate,
 * |f| = g and zero velocity exactly; the bounds hold and are approached. */
static void test_ferraris_plan_properties(void **state)
{
    sc_sim_config_t cfg;
    sc_sim_hand_opts_t o;
    motion_stats_t m;
    int nh, ns, nr, k, face = 0;
    static const int axes[6] = {2, 2, 0, 0, 1, 1};
    (void)state;
    ideal(&cfg);
    sc_sim_hand_opts_default(&o);
    assert_int_equal(sc_sim_plan_hand_ferraris(&cfg, &o), SC_OK);
    count_segments(&cfg, &nh, &ns, &nr);
    assert_int_equal(nh, 12);
    assert_int_equal(ns, 3);
    assert_true(cfg.gyro_range >= 2000.0 * DEG);
    assert_int_equal(sc_sim_init(&g_sim, &cfg), SC_OK);
    /* the faces: in the middle of rest k (after move k), axis axes[k] is
     * up (then down) within the 0.6 deg of random tilt */
    for (k = 0; k < cfg.n_segs && face < 6; k++) {
        if (cfg.seg[k].type == SC_SIM_SEG_HAND) {
            sc_sim_truth_t tr;
            const double t = g_sim.segx[k + 1].t0 + 0.5 * cfg.seg[k + 1].duration;
            const double sg = face % 2 ? -1.0 : 1.0;
            assert_int_equal(cfg.seg[k + 1].type, SC_SIM_SEG_STATIC);
            assert_true(fabs(cfg.seg[k + 1].duration - 9.0) < 1e-12);
            sc_sim_truth_at(&g_sim, 0, t, &tr);
            /* f = C^T (0, 0, g): axis up -> f along +axis */
            assert_true(sg * tr.f[axes[face]] / GRAV > cos(0.6 * DEG));
            face++;
        }
    }
    assert_int_equal(face, 6);
    scan(&g_sim, 0.002, &m);
    printf("    ferraris: %.1f s, %d segments; max move rate %.1f deg/s (bound %.0f), spin %.1f "
           "deg/s (%.0f), max |a| %.2f m/s^2 (bound %.1f); rests: |w_rel| %.1e, ||f|-g| %.1e, "
           "|v| %.1e\n",
           sc_sim_duration(&g_sim), cfg.n_segs, m.max_rate_move / DEG, o.rate / DEG,
           m.max_rate_spin / DEG, o.spin_rate / DEG, m.max_acc, o.acc, m.max_rest_rate,
           m.max_rest_fdev, m.max_rest_vel);
    assert_true(m.n_rest_samples > 1000 && m.n_move_samples > 1000);
    assert_true(m.max_rest_rate == 0.0);
    assert_true(m.max_rest_fdev < 1e-12);
    assert_true(m.max_rest_vel == 0.0);
    assert_true(m.max_rate_move <= o.rate);
    assert_true(m.max_rate_move >= 0.5 * o.rate);
    assert_true(m.max_rate_spin <= o.spin_rate * (1.0 + 1e-12));
    assert_true(m.max_rate_spin >= o.spin_rate * 0.999);
    assert_true(m.max_acc <= o.acc);
    assert_true(m.max_acc >= 0.4 * o.acc);
}

/* Spins: the spin axis is the instrument axis held vertical (nominal, no
 * installation error here): during a spin the rate is along that axis and
 * the specific force stays along it too; the spin's angle is the whole
 * number of turns (rate integrated by the increments). */
static void test_ferraris_spins(void **state)
{
    sc_sim_config_t cfg;
    sc_sim_event_t ev;
    double th[3][3];
    int k, n = 0, spin_k[3] = {-1, -1, -1}, i, j;
    (void)state;
    ideal(&cfg);
    assert_int_equal(sc_sim_plan_hand_ferraris(&cfg, NULL), SC_OK);
    for (k = 0; k < cfg.n_segs; k++) {
        if (cfg.seg[k].type == SC_SIM_SEG_HAND && cfg.seg[k].hand_kind == SC_SIM_HAND_SPIN) {
            spin_k[n++] = k;
        }
    }
    assert_int_equal(n, 3);
    assert_int_equal(sc_sim_init(&g_sim, &cfg), SC_OK);
    memset(th, 0, sizeof th);
    while (sc_sim_next(&g_sim, &ev) == 1) {
        if (ev.type != SC_SIM_EV_IMU) {
            continue;
        }
        for (j = 0; j < 3; j++) {
            const sc_sim_segx_t *x = &g_sim.segx[spin_k[j]];
            if (ev.imu.t - ev.imu.dt >= x->t0 - 1e-9 && ev.imu.t <= x->t1 + 1e-9) {
                for (i = 0; i < 3; i++) {
                    th[j][i] += ev.imu.dtheta_true[i];
                }
            }
        }
    }
    for (j = 0; j < 3; j++) {
        const sc_sim_segment_t *g = &cfg.seg[spin_k[j]];
        const double want = 2.0 * SC_SIM_PI * 3.0;
        sc_sim_truth_t tr;
        assert_int_equal(g->axis, j);
        /* the segment is whole samples only if its ends fall on samples;
         * the Earth rate adds ~1e-4 rad: compare within 1e-3 + the two
         * partial samples (15.7 rad/s x 10 ms) */
        printf("    spin %c: %.6f rad about %c (want %.6f), cross-axis %.2e %.2e\n", "xyz"[j],
               th[j][j], "xyz"[j], want, th[j][(j + 1) % 3], th[j][(j + 2) % 3]);
        assert_true(fabs(th[j][j] - want) < 0.32);
        assert_true(fabs(th[j][(j + 1) % 3]) < 1e-3 && fabs(th[j][(j + 2) % 3]) < 1e-3);
        sc_sim_truth_at(&g_sim, 0, g_sim.segx[spin_k[j]].t0 + 0.5 * g->duration, &tr);
        assert_true(fabs(tr.w_rel[j] - g->rate) < 1e-9 * g->rate);
        assert_true(tr.f[j] / GRAV > 0.9999);
    }
}

/* imu_tk-like: n random poses with rests 3..5 s, every move within the
 * bounds, rests exactly at rest; the poses cover the sphere (gravity seen
 * in every octant of the instrument frame). */
static void test_poses_plan_properties(void **state)
{
    sc_sim_config_t cfg;
    sc_sim_hand_opts_t o;
    motion_stats_t m;
    int nh, ns, nr, k, octant = 0;
    (void)state;
    ideal(&cfg);
    sc_sim_hand_opts_default(&o);
    o.rate = 200.0 * DEG;
    o.acc = 8.0;
    assert_int_equal(sc_sim_plan_hand_poses(&cfg, &o), SC_OK);
    count_segments(&cfg, &nh, &ns, &nr);
    assert_int_equal(nh, 36);
    assert_int_equal(ns, 0);
    assert_int_equal(nr, 37);
    for (k = 1; k < cfg.n_segs; k++) {
        if (cfg.seg[k].type == SC_SIM_SEG_STATIC) {
            assert_true(cfg.seg[k].duration >= 3.0 && cfg.seg[k].duration <= 5.0);
            assert_true(cfg.seg[k].hand);
        }
    }
    assert_int_equal(sc_sim_init(&g_sim, &cfg), SC_OK);
    for (k = 1; k < cfg.n_segs; k++) {
        if (cfg.seg[k].type == SC_SIM_SEG_STATIC) {
            sc_sim_truth_t tr;
            sc_sim_truth_at(&g_sim, 0, g_sim.segx[k].t0 + 1.0, &tr);
            octant |= 1 << ((tr.f[0] > 0) + 2 * (tr.f[1] > 0) + 4 * (tr.f[2] > 0));
        }
    }
    scan(&g_sim, 0.002, &m);
    printf("    poses: %.1f s; max rate %.1f deg/s (bound %.0f), max |a| %.2f m/s^2 (bound %.1f); "
           "gravity octants 0x%02x; rests: |w_rel| %.1e, ||f|-g| %.1e, |v| %.1e\n",
           sc_sim_duration(&g_sim), m.max_rate_move / DEG, o.rate / DEG, m.max_acc, o.acc,
           octant, m.max_rest_rate, m.max_rest_fdev, m.max_rest_vel);
    assert_int_equal(octant, 0xff);
    assert_true(m.max_rest_rate == 0.0);
    assert_true(m.max_rest_fdev < 1e-12);
    assert_true(m.max_rest_vel == 0.0);
    assert_true(m.max_rate_move <= o.rate && m.max_rate_move >= 0.5 * o.rate);
    assert_true(m.max_acc <= o.acc && m.max_acc >= 0.4 * o.acc);
}

/* Every hand position stays within max_offset of the start; positions at
 * rest are those the plan asked for. */
static void test_positions_bounded(void **state)
{
    sc_sim_config_t cfg;
    sc_sim_hand_opts_t o;
    double T, t, pmax = 0.0, lift = 0.0;
    (void)state;
    ideal(&cfg);
    sc_sim_hand_opts_default(&o);
    assert_int_equal(sc_sim_plan_hand_poses(&cfg, &o), SC_OK);
    assert_int_equal(sc_sim_init(&g_sim, &cfg), SC_OK);
    T = sc_sim_duration(&g_sim);
    for (t = 0.0; t < T; t += 0.01) {
        sc_sim_truth_t tr;
        sc_sim_truth_at(&g_sim, 0, t, &tr);
        pmax = fmax(pmax, norm3(tr.pos));
        if (tr.table.seg >= 0 && cfg.seg[tr.table.seg].type == SC_SIM_SEG_STATIC) {
            const double *p = g_sim.segx[tr.table.seg].pos0;
            assert_true(fabs(tr.pos[0] - p[0]) + fabs(tr.pos[1] - p[1]) + fabs(tr.pos[2] - p[2]) ==
                        0.0);
        } else if (tr.table.seg >= 0) {
            const double *p = g_sim.segx[tr.table.seg].pos0;
            double d[3] = {tr.pos[0] - p[0], tr.pos[1] - p[1], tr.pos[2] - p[2]};
            lift = fmax(lift, norm3(d));
        }
    }
    printf("    poses: positions within %.3f m of the start (max_offset %.2f m + lifts), largest "
           "excursion in a move %.3f m\n",
           pmax, o.max_offset, lift);
    assert_true(pmax < o.max_offset + 0.5);
    assert_true(lift > 0.02);
}

/* A bound of zero acceleration: rotation only, no translation at all
 * (hand plans and hand re-mounts). */
static void test_zero_acceleration_bound(void **state)
{
    sc_sim_config_t cfg;
    sc_sim_hand_opts_t o;
    sc_sim_plan_opts_t po;
    motion_stats_t m;
    (void)state;
    ideal(&cfg);
    sc_sim_hand_opts_default(&o);
    o.acc = 0.0;
    o.n_poses = 10;
    assert_int_equal(sc_sim_plan_hand_poses(&cfg, &o), SC_OK);
    assert_int_equal(sc_sim_init(&g_sim, &cfg), SC_OK);
    scan(&g_sim, 0.01, &m);
    assert_true(m.max_acc == 0.0);
    assert_true(m.max_rate_move > 0.5 * o.rate);
    ideal(&cfg);
    sc_sim_plan_opts_default(&po);
    po.remount_gap = 2;
    po.hand_acc = 0.0;
    assert_int_equal(sc_sim_plan_three_cycles(&cfg, &po), SC_OK);
    assert_int_equal(sc_sim_init(&g_sim, &cfg), SC_OK);
    scan(&g_sim, 0.01, &m);
    assert_true(m.max_acc == 0.0);
}

/* Finite differences: w_rel from C, vel from pos, acc from vel, wdot from
 * w; f = C^T (acc + (0,0,g)) and w = w_rel + C^T u exactly; with tremor. */
static void test_hand_kinematics_against_finite_differences(void **state)
{
    sc_sim_config_t cfg;
    sc_sim_hand_opts_t o;
    const double h = 1e-5;
    double T;
    int k, i;
    (void)state;
    ideal(&cfg);
    cfg.wobble = 1e-4;
    cfg.tremor_rot = 0.05 * DEG;
    cfg.tremor_pos = 0.5e-3;
    sc_sim_hand_opts_default(&o);
    o.n_poses = 6;
    assert_int_equal(sc_sim_plan_hand_poses(&cfg, &o), SC_OK);
    assert_int_equal(sc_sim_init(&g_sim, &cfg), SC_OK);
    T = sc_sim_duration(&g_sim);
    for (k = 0; k < 2000; k++) {
        const double t = 0.01 + (T - 0.02) * (k + 0.5) / 2000.0;
        sc_sim_truth_t a, mm, p;
        double D[9], Ct[9], wfd[3], g[3] = {0, 0, GRAV}, fe[3], f[3], u[3], ub[3];
        int j;
        sc_sim_truth_at(&g_sim, 0, t - h, &mm);
        sc_sim_truth_at(&g_sim, 0, t, &a);
        sc_sim_truth_at(&g_sim, 0, t + h, &p);
        if (mm.table.seg != p.table.seg) {
            continue; /* across a boundary the second derivatives may jump */
        }
        for (i = 0; i < 3; i++) {
            for (j = 0; j < 3; j++) {
                Ct[3 * i + j] = mm.C[3 * j + i];
            }
        }
        mat_mul(Ct, p.C, D);
        wfd[0] = (D[7] - D[5]) / (4.0 * h);
        wfd[1] = (D[2] - D[6]) / (4.0 * h);
        wfd[2] = (D[3] - D[1]) / (4.0 * h);
        for (i = 0; i < 3; i++) {
            const double vfd = (p.pos[i] - mm.pos[i]) / (2.0 * h);
            const double afd = (p.vel[i] - mm.vel[i]) / (2.0 * h);
            const double wdfd = (p.w_rel[i] - mm.w_rel[i]) / (2.0 * h);
            assert_true(fabs(wfd[i] - a.w_rel[i]) < 1e-6 + 1e-6 * norm3(a.w_rel));
            assert_true(fabs(vfd - a.vel[i]) < 1e-7);
            assert_true(fabs(afd - a.acc[i]) < 1e-5);
            assert_true(fabs(wdfd - a.wdot_rel[i]) < 1e-4);
        }
        for (i = 0; i < 3; i++) {
            fe[i] = a.acc[i] + g[i];
        }
        mat_tvec(a.C, fe, f);
        u[0] = 0.0;
        u[1] = OMEGA * cos(LAT);
        u[2] = OMEGA * sin(LAT);
        mat_tvec(a.C, u, ub);
        for (i = 0; i < 3; i++) {
            assert_true(fabs(a.f[i] - f[i]) < 1e-12);
            assert_true(fabs(a.w[i] - (a.w_rel[i] + ub[i])) < 1e-15);
        }
    }
}

/* A strapdown on the exact increments (dtheta_true, dv_true) at 1 kHz:
 * C_k = Rot(-u dt) C_{k-1} Rot(dth + dth_prev x dth / 12),
 * v_k = v_{k-1} + Rot(-u dt/2) C_{k-1} (dv + k1 dth x dv + k2 dth x (dth x
 * dv) + (dth_prev x dv + dv_prev x dth) / 12) - (0,0,g) dt (k1, k2 the
 * constant-rate coefficients, below), p by the trapezoid rule. It must
 * follow the true attitude, velocity and position: every rest at zero
 * velocity, the end where the truth ends. */
static void strapdown_run(sc_sim_config_t *cfg, const char *label, double *e_att, double *e_vel,
                          double *e_pos, double *v_rest)
{
    sc_sim_event_t ev;
    double C[9], v[3] = {0, 0, 0}, p[3] = {0, 0, 0}, thp[3] = {0, 0, 0}, dvp[3] = {0, 0, 0};
    double u[3];
    int first = 1, i;
    u[0] = 0.0;
    u[1] = OMEGA * cos(LAT);
    u[2] = OMEGA * sin(LAT);
    *e_att = *e_vel = *e_pos = *v_rest = 0.0;
    assert_int_equal(sc_sim_init(&g_sim, cfg), SC_OK);
    while (sc_sim_next(&g_sim, &ev) == 1) {
        const sc_sim_imu_t *m = &ev.imu;
        double phi[3], c1[3], R[9], Eu[9], Eh[9], C2[9], dvc[3], dvn[3], dvn2[3], vo[3], ue[3];
        sc_sim_truth_t tr;
        if (ev.type != SC_SIM_EV_IMU) {
            continue;
        }
        if (first) {
            /* start from the truth at the first sample's start (t = 0) */
            sc_sim_truth_at(&g_sim, 0, 0.0, &tr);
            memcpy(C, tr.C, sizeof C);
            first = 0;
        }
        cross(thp, m->dtheta_true, c1);
        for (i = 0; i < 3; i++) {
            phi[i] = m->dtheta_true[i] + c1[i] / 12.0;
            ue[i] = -u[i] * m->dt;
        }
        /* velocity with the attitude at the start of the sample */
        {
            /* rotation within the sample to all orders for a constant rate
             * (a = |dth|): (1 - cos a) / a^2 dth x dv + (a - sin a) / a^3
             * dth x (dth x dv); sculling for its variation */
            double a1[3], a2[3], a3[3], a4[3];
            const double a = norm3(m->dtheta_true);
            const double k1 = a > 1e-4 ? (1.0 - cos(a)) / (a * a) : 0.5 - a * a / 24.0;
            const double k2 = a > 1e-3 ? (a - sin(a)) / (a * a * a) : 1.0 / 6.0 - a * a / 120.0;
            cross(m->dtheta_true, m->dv_true, a1);
            cross(m->dtheta_true, a1, a4);
            cross(thp, m->dv_true, a2);
            cross(dvp, m->dtheta_true, a3);
            for (i = 0; i < 3; i++) {
                dvc[i] = m->dv_true[i] + k1 * a1[i] + k2 * a4[i] + (a2[i] + a3[i]) / 12.0;
            }
        }
        mat_vec(C, dvc, dvn);
        for (i = 0; i < 3; i++) {
            ue[i] *= 0.5;
        }
        sc_sim_rotvec_to_dcm(ue, Eh);
        mat_vec(Eh, dvn, dvn2);
        for (i = 0; i < 3; i++) {
            vo[i] = v[i];
            v[i] += dvn2[i] - (i == 2 ? GRAV * m->dt : 0.0);
            p[i] += 0.5 * (vo[i] + v[i]) * m->dt;
            ue[i] = -u[i] * m->dt;
        }
        sc_sim_rotvec_to_dcm(phi, R);
        sc_sim_rotvec_to_dcm(ue, Eu);
        mat_mul(C, R, C2);
        mat_mul(Eu, C2, C);
        memcpy(thp, m->dtheta_true, sizeof thp);
        memcpy(dvp, m->dv_true, sizeof dvp);
        sc_sim_truth_at(&g_sim, 0, m->t, &tr);
        {
            double dv3[3] = {v[0] - tr.vel[0], v[1] - tr.vel[1], v[2] - tr.vel[2]};
            double dp3[3] = {p[0] - tr.pos[0], p[1] - tr.pos[1], p[2] - tr.pos[2]};
            *e_att = fmax(*e_att, angle_between(C, tr.C));
            *e_vel = fmax(*e_vel, norm3(dv3));
            *e_pos = fmax(*e_pos, norm3(dp3));
            if (tr.table.seg >= 0 && g_sim.cfg.seg[tr.table.seg].type == SC_SIM_SEG_STATIC) {
                *v_rest = fmax(*v_rest, norm3(v));
            }
        }
    }
    printf("    %s: strapdown on the exact increments vs truth: attitude %.2e rad, velocity "
           "%.2e m/s (at rest: |v| %.2e), position %.2e m; end at %.3f, %.3f, %.3f m\n",
           label, *e_att, *e_vel, *v_rest, *e_pos, p[0], p[1], p[2]);
}

static void test_increments_integrate_back(void **state)
{
    sc_sim_config_t cfg;
    sc_sim_hand_opts_t o;
    double ea, ev, ep, vr, ea2, ev2, ep2, vr2;
    (void)state;
    /* Ferraris (1-turn spins, 3 s rests) at 500 Hz and 1 kHz: the residual
     * is the strapdown's truncation (third order: 8x smaller at half the
     * step), so the increments are the exact integrals of the true motion */
    ideal(&cfg);
    cfg.sample_rate = 500.0;
    sc_sim_hand_opts_default(&o);
    o.spin_turns = 1;
    o.rest = 3.0;
    assert_int_equal(sc_sim_plan_hand_ferraris(&cfg, &o), SC_OK);
    strapdown_run(&cfg, "ferraris (1-turn spins), 500 Hz", &ea2, &ev2, &ep2, &vr2);
    cfg.sample_rate = 1000.0;
    assert_int_equal(sc_sim_plan_hand_ferraris(&cfg, &o), SC_OK);
    strapdown_run(&cfg, "ferraris (1-turn spins), 1 kHz", &ea, &ev, &ep, &vr);
    assert_true(ea < 2e-8);
    assert_true(ev < 3e-6);
    assert_true(vr < 3e-6); /* every rest at zero velocity */
    assert_true(ep < 5e-5);
    assert_true(ev2 / ev > 6.0 && ea2 / ea > 6.0);
    /* random poses with hand tremor in the rests (velocity there is the
     * tremor's, so compare with the truth only) */
    ideal(&cfg);
    cfg.sample_rate = 1000.0;
    cfg.tremor_rot = 0.05 * DEG;
    cfg.tremor_pos = 0.5e-3;
    sc_sim_hand_opts_default(&o);
    o.n_poses = 8;
    assert_int_equal(sc_sim_plan_hand_poses(&cfg, &o), SC_OK);
    strapdown_run(&cfg, "poses with tremor (8 poses), 1 kHz", &ea, &ev, &ep, &vr);
    assert_true(ea < 2e-8);
    assert_true(ev < 3e-6);
    assert_true(ep < 5e-5);
}

/* The three-cycle plan with hand re-mounts: each re-mount ends exactly in
 * the new mounting (the attitude after it equals the tumble plan's, same
 * seed and installation errors), with translation during it and none left
 * after; the turntable part is unchanged. */
static void test_three_cycles_hand_remount(void **state)
{
    sc_sim_config_t cfg, ref;
    sc_sim_plan_opts_t o;
    motion_stats_t m;
    int k, n_hand = 0;
    double t;
    (void)state;
    sc_sim_config_default(&cfg);
    sc_sim_config_ideal(&cfg);
    sc_sim_plan_opts_default(&o);
    o.t_rotate = 40.0;
    o.t_pause = 5.0;
    o.t_initial = 20.0;
    o.t_remount = 30.0;
    ref = cfg;
    assert_int_equal(sc_sim_plan_three_cycles(&ref, &o), SC_OK);
    o.remount_gap = 2;
    assert_int_equal(sc_sim_plan_three_cycles(&cfg, &o), SC_OK);
    for (k = 0; k < cfg.n_segs; k++) {
        n_hand += cfg.seg[k].type == SC_SIM_SEG_HAND;
    }
    assert_int_equal(n_hand, 4);
    assert_true(fabs(sc_sim_plan_duration(&cfg) - sc_sim_plan_duration(&ref)) < 1e-9);
    assert_int_equal(sc_sim_init(&g_sim, &cfg), SC_OK);
    assert_int_equal(sc_sim_init(&g_sim2, &ref), SC_OK);
    /* identical outside the re-mounts (rotations, pauses) */
    for (t = 0.0; t < sc_sim_duration(&g_sim); t += 0.37) {
        sc_sim_truth_t a, b;
        sc_sim_truth_at(&g_sim, 0, t, &a);
        sc_sim_truth_at(&g_sim2, 0, t, &b);
        if (strcmp(b.table.phase, "remount") != 0) {
            assert_true(angle_between(a.C, b.C) < 1e-12);
            assert_true(norm3(a.pos) == 0.0 && norm3(a.vel) == 0.0);
            assert_true(fabs(a.f[0] - b.f[0]) + fabs(a.f[1] - b.f[1]) + fabs(a.f[2] - b.f[2]) <
                        1e-12);
        }
    }
    scan(&g_sim, 0.005, &m);
    printf("    three cycles, hand re-mounts: max hand rate %.1f deg/s (bound %.0f), max |a| %.2f "
           "m/s^2 (bound %.1f); rests |w_rel| %.1e ||f|-g| %.1e\n",
           m.max_rate_move / DEG, o.hand_rate / DEG, m.max_acc, o.hand_acc, m.max_rest_rate,
           m.max_rest_fdev);
    assert_true(m.max_rate_move <= o.hand_rate && m.max_rate_move > 0.3 * o.hand_rate);
    assert_true(m.max_acc <= o.hand_acc && m.max_acc > 0.3 * o.hand_acc);
    assert_true(m.max_rest_fdev < 1e-12);
    /* too short a re-mount for the hand: refused */
    o.t_remount = 4.0;
    assert_int_equal(sc_sim_plan_three_cycles(&cfg, &o), SC_E_ARG);
}

/* Same seed: the same plan and the same sample stream; another seed:
 * another plan. */
static void test_hand_determinism(void **state)
{
    sc_sim_config_t a, b;
    sc_sim_hand_opts_t o;
    sc_sim_event_t ea, eb;
    long n = 0;
    (void)state;
    sc_sim_config_default(&a);
    a.grade = SC_GRADE_MEMS;
    b = a;
    sc_sim_hand_opts_default(&o);
    o.seed = 42;
    assert_int_equal(sc_sim_plan_hand_poses(&a, &o), SC_OK);
    assert_int_equal(sc_sim_plan_hand_poses(&b, &o), SC_OK);
    assert_memory_equal(a.seg, b.seg, sizeof a.seg);
    assert_int_equal(sc_sim_init(&g_sim, &a), SC_OK);
    assert_int_equal(sc_sim_init(&g_sim2, &b), SC_OK);
    while (sc_sim_next(&g_sim, &ea) == 1) {
        assert_int_equal(sc_sim_next(&g_sim2, &eb), 1);
        assert_int_equal(ea.type, eb.type);
        if (ea.type == SC_SIM_EV_IMU) {
            assert_memory_equal(ea.imu.dtheta, eb.imu.dtheta, sizeof ea.imu.dtheta);
            assert_memory_equal(ea.imu.dv, eb.imu.dv, sizeof ea.imu.dv);
            n++;
        }
    }
    assert_true(n > 10000);
    o.seed = 43;
    assert_int_equal(sc_sim_plan_hand_poses(&b, &o), SC_OK);
    assert_true(memcmp(a.seg, b.seg, sizeof a.seg) != 0);
}

static void test_hand_bad_options(void **state)
{
    sc_sim_config_t cfg;
    sc_sim_hand_opts_t o;
    (void)state;
    sc_sim_config_default(&cfg);
    sc_sim_hand_opts_default(&o);
    o.rate = 0.0;
    assert_int_equal(sc_sim_plan_hand_ferraris(&cfg, &o), SC_E_ARG);
    sc_sim_hand_opts_default(&o);
    o.acc = -1.0;
    assert_int_equal(sc_sim_plan_hand_poses(&cfg, &o), SC_E_ARG);
    sc_sim_hand_opts_default(&o);
    o.n_poses = 100; /* 201 segments do not fit */
    assert_int_equal(sc_sim_plan_hand_poses(&cfg, &o), SC_E_ARG);
    sc_sim_hand_opts_default(&o);
    o.spin_turns = 0;
    assert_int_equal(sc_sim_plan_hand_ferraris(&cfg, &o), SC_E_ARG);
    sc_sim_hand_opts_default(&o);
    o.rest = 1.0;
    assert_int_equal(sc_sim_plan_hand_poses(&cfg, &o), SC_E_ARG);
    /* a HAND segment with a bad kind or axis */
    sc_sim_config_default(&cfg);
    assert_int_equal(sc_sim_plan_hand_poses(&cfg, NULL), SC_OK);
    cfg.seg[1].hand_kind = (sc_sim_hand_kind_t)7;
    assert_int_equal(sc_sim_init(&g_sim, &cfg), SC_E_ARG);
    assert_int_equal(sc_sim_plan_hand_ferraris(&cfg, NULL), SC_OK);
    cfg.seg[1].hand_kind = SC_SIM_HAND_SPIN;
    cfg.seg[1].axis = 3;
    assert_int_equal(sc_sim_init(&g_sim, &cfg), SC_E_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ferraris_plan_properties),
        cmocka_unit_test(test_ferraris_spins),
        cmocka_unit_test(test_poses_plan_properties),
        cmocka_unit_test(test_positions_bounded),
        cmocka_unit_test(test_zero_acceleration_bound),
        cmocka_unit_test(test_hand_kinematics_against_finite_differences),
        cmocka_unit_test(test_increments_integrate_back),
        cmocka_unit_test(test_three_cycles_hand_remount),
        cmocka_unit_test(test_hand_determinism),
        cmocka_unit_test(test_hand_bad_options),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/*
 * sim_motion.c - the turntable plan and the true motion.
 *
 * C(t) = Wob(eps sin(phi0 + psi)) R0(phi0) R1(phi1) Q(t) M: every factor a
 * rotation about an axis fixed in its parent, so the spatial rate and its
 * derivative follow exactly from the angle jets (sim_chain_push). Angle
 * profiles: raised-cosine rate ramps (ROTATE, plus a small rate ripple that
 * vanishes at rest), cycloidal moves (MOVE), and for a manual re-mount a
 * cycloidal rotation to the new mounting with two random wobbles of
 * sin^4-bump envelopes (zero rate and acceleration at both ends).
 */
#include <stdlib.h>
#include <math.h>
#include <string.h>
#include "sim_internal.h"

#define TWO_PI (2.0 * SC_SIM_PI)

/* ---------------------------------------------------------------- plans */

void sc_sim_plan_opts_default(sc_sim_plan_opts_t *o)
{
    memset(o, 0, sizeof *o);
    o->t_initial = 120.0;
    o->t_pause = 20.0;
    o->t_rotate = 300.0;
    o->rate = 10.0 * SC_SIM_DEG;
    o->accel_time = 2.0;
    o->t_remount = 60.0;
    o->remount_gap = 0;
    o->t_rotate_multi = 60.0;
    o->t_pause_multi = 5.0;
    o->t_reorient = 5.0;
    o->n_blocks = 5;
    o->hand_rate = 300.0 * SC_SIM_DEG;
    o->hand_acc = 5.0;
    o->hand_seed = 1;
}

void sc_sim_plan_clear(sc_sim_config_t *cfg)
{
    cfg->n_segs = 0;
    memset(cfg->seg, 0, sizeof cfg->seg);
}

sc_status_t sc_sim_plan_add(sc_sim_config_t *cfg, const sc_sim_segment_t *seg)
{
    if (cfg == NULL || seg == NULL || cfg->n_segs >= SC_SIM_MAX_SEGS) {
        return SC_E_ARG;
    }
    cfg->seg[cfg->n_segs++] = *seg;
    return SC_OK;
}

sc_status_t sc_sim_plan_static(sc_sim_config_t *cfg, double duration)
{
    sc_sim_segment_t g;
    memset(&g, 0, sizeof g);
    g.type = SC_SIM_SEG_STATIC;
    g.duration = duration;
    return sc_sim_plan_add(cfg, &g);
}

sc_status_t sc_sim_plan_rotate(sc_sim_config_t *cfg, int axis, double rate, double duration)
{
    sc_sim_segment_t g;
    memset(&g, 0, sizeof g);
    g.type = SC_SIM_SEG_ROTATE;
    g.axis = axis;
    g.rate = rate;
    g.duration = duration;
    return sc_sim_plan_add(cfg, &g);
}

sc_status_t sc_sim_plan_move(sc_sim_config_t *cfg, int axis, double angle, double duration)
{
    sc_sim_segment_t g;
    memset(&g, 0, sizeof g);
    g.type = SC_SIM_SEG_MOVE;
    g.axis = axis;
    g.angle = angle;
    g.duration = duration;
    return sc_sim_plan_add(cfg, &g);
}

sc_status_t sc_sim_plan_remount(sc_sim_config_t *cfg, int mount, double duration, int gap)
{
    sc_sim_segment_t g;
    memset(&g, 0, sizeof g);
    g.type = gap ? SC_SIM_SEG_GAP : SC_SIM_SEG_REMOUNT;
    g.mount = mount;
    g.duration = duration;
    return sc_sim_plan_add(cfg, &g);
}

/* ------------------------------------------------------------ hand plans */

static sim_jet_t minjerk(double tau, double D);
static sim_jet_t bump4(double tau, double D);
static sim_jet_t shake(double tau, double D);

/* Peak-acceleration factors of the translation shapes (times |amplitude| / D^2):
 * min jerk 10 / sqrt(3), sin^4 4 pi^2, the shake (sampled, +1 %). */
#define K_MJ_RATE 1.875
#define K_MJ_ACC 5.773502691896258
#define K_B4_RATE 4.082 /* 4 pi max sin^3 cos = 4.0810, rounded up */
#define K_B4_ACC 39.47841760435743

static double shake_acc_factor(void)
{
    static double k = 0.0;
    if (k == 0.0) {
        double m = 0.0;
        int i;
        for (i = 0; i <= 4000; i++) {
            const double a = fabs(shake((double)i / 4000.0, 1.0).dd);
            m = a > m ? a : m;
        }
        k = 1.01 * m;
    }
    return k;
}

typedef struct {
    sc_sim_config_t *cfg;
    double rate, acc, max_off, mount_margin;
    sc_sim_rng_t r;
    double C[9];     /* nominal attitude now (instrument -> ENU) */
    double pos[3];   /* position now, ENU, m */
    int err;
} hand_b_t;

static void hb_unit_vector(hand_b_t *b, double v[3])
{
    do {
        v[0] = sc_sim_rng_gauss(&b->r);
        v[1] = sc_sim_rng_gauss(&b->r);
        v[2] = sc_sim_rng_gauss(&b->r);
    } while (sim_norm(v) < 1e-6);
    sim_normalize(v);
}

static double hb_uniform(hand_b_t *b, double lo, double hi)
{
    return lo + (hi - lo) * sc_sim_rng_uniform(&b->r);
}

static void hb_add(hand_b_t *b, const sc_sim_segment_t *g)
{
    if (sc_sim_plan_add(b->cfg, g) != SC_OK) {
        b->err = 1;
    }
}

static void hb_rest(hand_b_t *b, double duration, int in_hand)
{
    sc_sim_segment_t g;
    memset(&g, 0, sizeof g);
    g.type = SC_SIM_SEG_STATIC;
    g.duration = duration;
    g.hand = in_hand;
    if (!(duration > 0.0)) {
        b->err = 1;
    }
    hb_add(b, &g);
}

/* angle of the rotation A B^T */
static double rot_angle(const double A[9], const double B[9])
{
    double Bt[9], D[9], c;
    sim_mat_transpose(B, Bt);
    sim_mat_mul(A, Bt, D);
    c = 0.5 * (D[0] + D[4] + D[8] - 1.0);
    c = c > 1.0 ? 1.0 : (c < -1.0 ? -1.0 : c);
    return acos(c);
}

/* A hand move to nominal attitude Ct (POSE, or MOUNT to `mount`) and to
 * position pt (NULL: a random point within max_off); returns its duration. */
static double hb_move(hand_b_t *b, const double Ct[9], int mount, const double *pt,
                      double swing_max)
{
    sc_sim_segment_t g;
    double theta, sw, D, A, dp[3], tgt[3], ndp, rest, f, dir[3], ksh = shake_acc_factor();
    int i;
    memset(&g, 0, sizeof g);
    g.type = SC_SIM_SEG_HAND;
    g.hand_kind = mount >= 0 ? SC_SIM_HAND_MOUNT : SC_SIM_HAND_POSE;
    g.mount = mount >= 0 ? mount : 0;
    theta = rot_angle(Ct, b->C) + (mount >= 0 ? b->mount_margin : 1e-3);
    sc_sim_dcm_to_rotvec(Ct, g.pose);
    /* the swing about a random axis */
    sw = hb_uniform(b, 0.3, 1.0) * swing_max;
    hb_unit_vector(b, dir);
    for (i = 0; i < 3; i++) {
        g.swing[i] = sw * dir[i];
    }
    D = (K_MJ_RATE * theta + K_B4_RATE * sw) / b->rate;
    D = D < 0.4 ? 0.4 : D;
    g.duration = D;
    /* translation: displacement, lift, shake within acc u D^2 */
    A = b->acc * hb_uniform(b, 0.6, 1.0) * D * D;
    if (pt != NULL) {
        for (i = 0; i < 3; i++) {
            tgt[i] = pt[i];
        }
    } else {
        double v[3];
        const double rr = b->max_off * cbrt(sc_sim_rng_uniform(&b->r));
        hb_unit_vector(b, v);
        for (i = 0; i < 3; i++) {
            tgt[i] = rr * v[i];
        }
    }
    for (i = 0; i < 3; i++) {
        /* no acceleration allowed: no translation */
        dp[i] = b->acc > 0.0 ? tgt[i] - b->pos[i] : 0.0;
    }
    ndp = sim_norm(dp);
    if (K_MJ_ACC * ndp > 0.5 * A) {
        if (pt != NULL) {
            /* a fixed target: slower instead of nearer */
            D = sqrt(K_MJ_ACC * ndp / (0.5 * b->acc * 0.6));
            D = D > g.duration ? D : g.duration;
            g.duration = D;
            A = b->acc * 0.6 * D * D;
        } else {
            const double k = 0.5 * A / (K_MJ_ACC * ndp);
            for (i = 0; i < 3; i++) {
                dp[i] *= k;
            }
            ndp *= k;
        }
    }
    for (i = 0; i < 3; i++) {
        g.pos[i] = b->pos[i] + dp[i];
    }
    rest = A - K_MJ_ACC * ndp;
    rest = rest > 0.0 ? rest : 0.0;
    f = hb_uniform(b, 0.3, 0.7);
    hb_unit_vector(b, dir);
    dir[2] = fabs(dir[2]) + 0.5; /* a lift: mostly up */
    sim_normalize(dir);
    for (i = 0; i < 3; i++) {
        g.bump[i] = f * rest / K_B4_ACC * dir[i];
    }
    hb_unit_vector(b, dir);
    for (i = 0; i < 3; i++) {
        g.shake[i] = (1.0 - f) * rest / ksh * dir[i];
        b->pos[i] = g.pos[i];
    }
    for (i = 0; i < 9; i++) {
        b->C[i] = Ct[i];
    }
    hb_add(b, &g);
    return g.duration;
}

/* A spin of `turns` turns about nominal instrument axis `axis` at plateau
 * rate w (ramps ta): rotate_profile's peak rate is exactly w. */
static double hb_spin(hand_b_t *b, int axis, double turns, double w, double ta)
{
    sc_sim_segment_t g;
    double a[3], e[3] = {0.0, 0.0, 0.0}, R[9], C2[9];
    int i;
    memset(&g, 0, sizeof g);
    g.type = SC_SIM_SEG_HAND;
    g.hand_kind = SC_SIM_HAND_SPIN;
    g.axis = axis;
    g.rate = w;
    g.accel_time = ta;
    g.duration = TWO_PI * turns / fabs(w) + ta;
    for (i = 0; i < 3; i++) {
        g.pos[i] = b->pos[i];
    }
    e[axis] = 1.0;
    sim_mat_vec(b->C, e, a);
    sim_rot(a, w * (g.duration - ta), R);
    sim_mat_mul(R, b->C, C2);
    for (i = 0; i < 9; i++) {
        b->C[i] = C2[i];
    }
    hb_add(b, &g);
    return g.duration;
}

void sc_sim_hand_opts_default(sc_sim_hand_opts_t *o)
{
    memset(o, 0, sizeof *o);
    o->rate = 300.0 * SC_SIM_DEG;
    o->acc = 5.0;
    o->spin_rate = 900.0 * SC_SIM_DEG;
    o->spin_turns = 3;
    o->rest = 0.0; /* the session's: Ferraris 9 s, poses 4 s */
    o->n_poses = 36;
    o->t_initial = 10.0;
    o->max_offset = 0.3;
    o->seed = 1;
}

static int hand_opts_valid(const sc_sim_hand_opts_t *o)
{
    return o->rate > 0.0 && o->rate <= 10.0 && o->acc >= 0.0 && o->acc <= 100.0 &&
           o->spin_rate > 0.0 && o->spin_rate <= 40.0 && o->spin_turns >= 1 &&
           o->spin_turns <= 20 && o->rest >= 0.0 && o->rest <= 1e5 && o->n_poses >= 1 &&
           o->n_poses <= (SC_SIM_MAX_SEGS - 1) / 2 && o->t_initial > 0.0 && o->max_offset >= 0.0 &&
           o->max_offset <= 10.0;
}

static void hb_start(hand_b_t *b, sc_sim_config_t *cfg, double rate, double acc, double max_off,
                     uint64_t seed)
{
    memset(b, 0, sizeof *b);
    b->cfg = cfg;
    b->rate = rate;
    b->acc = acc;
    b->max_off = max_off;
    b->mount_margin = 0.1 + 6.0 * cfg->mount_sigma;
    sc_sim_rng_seed(&b->r, seed ^ UINT64_C(0x68616E64)); /* "hand" */
}

static void hand_plan_setup(sc_sim_config_t *cfg)
{
    sc_sim_plan_clear(cfg);
    cfg->naxes = 1;
    cfg->initial_mount = SC_SIM_MOUNT_X;
    cfg->rate_ripple = 0.0;
    if (cfg->gyro_range < 2000.0 * SC_SIM_DEG) {
        cfg->gyro_range = 2000.0 * SC_SIM_DEG;
    }
}

/* Nominal attitude with instrument axis `axis` (sign sg) up, heading psi,
 * and a small tilt (rad, random direction). */
static void face_attitude(hand_b_t *b, int axis, int sg, double psi, double tilt, double C[9])
{
    static const double ex[3] = {1, 0, 0}, ey[3] = {0, 1, 0}, ez[3] = {0, 0, 1};
    double B[9], Z[9], T[9], Tl[9], v[3];
    sim_mat_identity(B);
    if (axis == 2) {
        sim_rot(ex, sg > 0 ? 0.0 : SC_SIM_PI, B);
    } else if (axis == 0) {
        sim_rot(ey, sg > 0 ? -0.5 * SC_SIM_PI : 0.5 * SC_SIM_PI, B);
    } else {
        sim_rot(ex, sg > 0 ? 0.5 * SC_SIM_PI : -0.5 * SC_SIM_PI, B);
    }
    sim_rot(ez, psi, Z);
    sim_mat_mul(Z, B, T);
    hb_unit_vector(b, v);
    v[2] = 0.0;
    if (sim_norm(v) < 1e-9) {
        v[0] = 1.0;
    }
    sim_normalize(v);
    sim_rot(v, tilt, Tl);
    sim_mat_mul(Tl, T, C);
}

sc_status_t sc_sim_plan_hand_ferraris(sc_sim_config_t *cfg, const sc_sim_hand_opts_t *o)
{
    sc_sim_hand_opts_t d;
    hand_b_t b;
    double rest, C[9];
    int k;
    if (o == NULL) {
        sc_sim_hand_opts_default(&d);
        o = &d;
    }
    if (cfg == NULL || !hand_opts_valid(o)) {
        return SC_E_ARG;
    }
    rest = o->rest > 0.0 ? o->rest : 9.0;
    hand_plan_setup(cfg);
    hb_start(&b, cfg, o->rate, o->acc, o->max_offset, o->seed);
    sc_sim_nominal_attitude(cfg, cfg->initial_mount, b.C);
    hb_rest(&b, o->t_initial, 0);
    for (k = 0; k < 6; k++) {
        static const int axes[3] = {2, 0, 1};
        face_attitude(&b, axes[k / 2], k % 2 ? -1 : 1, hb_uniform(&b, -0.5, 0.5),
                      hb_uniform(&b, 0.0, 0.01), C);
        hb_move(&b, C, -1, NULL, 0.3);
        hb_rest(&b, rest, 0);
    }
    for (k = 0; k < 3; k++) {
        const double r2 = rest / 3.0 > 2.0 ? rest / 3.0 : 2.0;
        face_attitude(&b, k, 1, hb_uniform(&b, -0.5, 0.5), hb_uniform(&b, 0.0, 0.01), C);
        hb_move(&b, C, -1, NULL, 0.3);
        hb_rest(&b, r2, 1);
        hb_spin(&b, k, (double)o->spin_turns, o->spin_rate, 0.5);
        hb_rest(&b, r2, 0);
    }
    return b.err ? SC_E_ARG : SC_OK;
}

sc_status_t sc_sim_plan_hand_poses(sc_sim_config_t *cfg, const sc_sim_hand_opts_t *o)
{
    sc_sim_hand_opts_t d;
    hand_b_t b;
    double rest;
    int k;
    if (o == NULL) {
        sc_sim_hand_opts_default(&d);
        o = &d;
    }
    if (cfg == NULL || !hand_opts_valid(o)) {
        return SC_E_ARG;
    }
    rest = o->rest > 0.0 ? o->rest : 4.0;
    if (rest < 1.5) {
        return SC_E_ARG;
    }
    hand_plan_setup(cfg);
    hb_start(&b, cfg, o->rate, o->acc, o->max_offset, o->seed);
    sc_sim_nominal_attitude(cfg, cfg->initial_mount, b.C);
    hb_rest(&b, o->t_initial, 0);
    for (k = 0; k < o->n_poses; k++) {
        double q[4], C[9], n;
        int i;
        /* uniform on SO(3): a normalised 4-D Gaussian */
        do {
            for (i = 0; i < 4; i++) {
                q[i] = sc_sim_rng_gauss(&b.r);
            }
            n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
        } while (n < 1e-6);
        for (i = 0; i < 4; i++) {
            q[i] /= n;
        }
        sc_sim_quat_to_dcm(q, C);
        hb_move(&b, C, -1, NULL, 0.4);
        hb_rest(&b, hb_uniform(&b, rest - 1.0, rest + 1.0), 1);
    }
    return b.err ? SC_E_ARG : SC_OK;
}

/* A re-mount by hand (sc_sim_plan_opts_t.remount_gap 2): on the table a
 * third of t_remount, picked up (a move to a random pose half-way between
 * the mountings, lifted 0.15-0.3 m), held 1.5 s, put onto the new mounting
 * (exactly, per unit), the rest of t_remount on the table. */
static sc_status_t hand_remount(sc_sim_config_t *cfg, const sc_sim_plan_opts_t *o, int from,
                                int to, int ordinal)
{
    hand_b_t b;
    double Cn[9], Ca[9], Cf[9], Cft[9], D[9], e[3], phi[3], R[9], Rw[9], T[9], pt[3], v[3];
    double th, t0, used;
    const double zero[3] = {0.0, 0.0, 0.0};
    int i;
    hb_start(&b, cfg, o->hand_rate, o->hand_acc, 0.2,
             o->hand_seed * UINT64_C(0x9E3779B97F4A7C15) + (uint64_t)ordinal);
    if (!(o->hand_rate > 0.0) || !(o->hand_acc >= 0.0)) {
        return SC_E_ARG;
    }
    sc_sim_nominal_attitude(cfg, from, Cf);
    sc_sim_nominal_attitude(cfg, to, Cn);
    for (i = 0; i < 9; i++) {
        b.C[i] = Cf[i];
    }
    /* half-way (slerp 0.5) between the mountings, times a random turn */
    sim_mat_transpose(Cf, Cft);
    sim_mat_mul(Cn, Cft, D);
    sc_sim_dcm_to_rotvec(D, phi);
    th = sim_norm(phi);
    for (i = 0; i < 3; i++) {
        e[i] = th > 0.0 ? phi[i] / th : (i == 0);
    }
    sim_rot(e, 0.5 * th, R);
    hb_unit_vector(&b, v);
    sim_rot(v, hb_uniform(&b, 0.2, 0.6), Rw);
    sim_mat_mul(Rw, R, T);
    sim_mat_mul(T, Cf, Ca);
    hb_unit_vector(&b, v);
    pt[0] = 0.2 * v[0];
    pt[1] = 0.2 * v[1];
    pt[2] = hb_uniform(&b, 0.15, 0.3);
    if (!(o->hand_acc > 0.0)) {
        pt[0] = pt[1] = pt[2] = 0.0; /* no translation */
    }
    t0 = o->t_remount / 3.0;
    hb_rest(&b, t0, 0);
    used = t0 + hb_move(&b, Ca, -1, pt, 0.3);
    hb_rest(&b, 1.5, 1);
    used += 1.5 + hb_move(&b, Cn, to, zero, 0.2);
    if (!(o->t_remount - used >= 1.0)) {
        return SC_E_ARG;
    }
    hb_rest(&b, o->t_remount - used, 0);
    return b.err ? SC_E_ARG : SC_OK;
}

sc_status_t sc_sim_plan_three_cycles(sc_sim_config_t *cfg, const sc_sim_plan_opts_t *o)
{
    sc_sim_plan_opts_t d;
    sc_status_t st = SC_OK;
    int m;
    if (cfg == NULL) {
        return SC_E_ARG;
    }
    if (o == NULL) {
        sc_sim_plan_opts_default(&d);
        o = &d;
    }
    sc_sim_plan_clear(cfg);
    cfg->naxes = 1;
    cfg->initial_mount = SC_SIM_MOUNT_X;
    cfg->accel_time = o->accel_time;
    st |= sc_sim_plan_static(cfg, o->t_initial);
    for (m = SC_SIM_MOUNT_X; m <= SC_SIM_MOUNT_Z; m++) {
        if (m != SC_SIM_MOUNT_X) {
            if (o->remount_gap == 2) {
                st |= hand_remount(cfg, o, m - 1, m, m);
            } else {
                st |= sc_sim_plan_remount(cfg, m, o->t_remount, o->remount_gap);
            }
        }
        st |= sc_sim_plan_static(cfg, o->t_pause);
        st |= sc_sim_plan_rotate(cfg, 0, o->rate, o->t_rotate);
        st |= sc_sim_plan_static(cfg, o->t_pause);
        st |= sc_sim_plan_rotate(cfg, 0, -o->rate, o->t_rotate);
        st |= sc_sim_plan_static(cfg, o->t_pause);
    }
    return st == SC_OK ? SC_OK : SC_E_ARG;
}

sc_status_t sc_sim_plan_multi_axis(sc_sim_config_t *cfg, const sc_sim_plan_opts_t *o)
{
    sc_sim_plan_opts_t d;
    sc_status_t st = SC_OK;
    int b, m;
    if (cfg == NULL) {
        return SC_E_ARG;
    }
    if (o == NULL) {
        sc_sim_plan_opts_default(&d);
        o = &d;
    }
    sc_sim_plan_clear(cfg);
    cfg->naxes = 2;
    cfg->initial_mount = SC_SIM_MOUNT_X;
    cfg->accel_time = o->accel_time;
    st |= sc_sim_plan_static(cfg, o->t_initial);
    for (b = 0; b < o->n_blocks; b++) {
        for (m = 0; m < 3; m++) {
            st |= sc_sim_plan_rotate(cfg, 0, o->rate, o->t_rotate_multi);
            st |= sc_sim_plan_static(cfg, o->t_pause_multi);
            st |= sc_sim_plan_rotate(cfg, 0, -o->rate, o->t_rotate_multi);
            st |= sc_sim_plan_static(cfg, o->t_pause_multi);
            st |= sc_sim_plan_move(cfg, 1, -TWO_PI / 3.0, o->t_reorient);
        }
    }
    return st == SC_OK ? SC_OK : SC_E_ARG;
}

double sc_sim_plan_duration(const sc_sim_config_t *cfg)
{
    double T = 0.0;
    int k;
    for (k = 0; k < cfg->n_segs; k++) {
        T += cfg->seg[k].duration;
    }
    return T;
}

const char *sc_sim_phase_name(sc_sim_seg_type_t type)
{
    switch (type) {
    case SC_SIM_SEG_STATIC:
        return "static";
    case SC_SIM_SEG_ROTATE:
        return "rotate";
    case SC_SIM_SEG_MOVE:
        return "reorient";
    case SC_SIM_SEG_REMOUNT:
    case SC_SIM_SEG_GAP:
        return "remount";
    case SC_SIM_SEG_HAND:
        return "hand";
    default:
        return "unknown";
    }
}

static double seg_accel_time(const sc_sim_t *s, const sc_sim_segment_t *g)
{
    double ta = g->accel_time > 0.0 ? g->accel_time : s->cfg.accel_time;
    if (ta > 0.5 * g->duration) {
        ta = 0.5 * g->duration;
    }
    return ta;
}

sc_status_t sim_plan_prepare(sc_sim_t *s)
{
    const sc_sim_config_t *c = &s->cfg;
    double t = 0.0, phi[2] = {0.0, 0.0}, pos[3] = {0.0, 0.0, 0.0};
    int k, i, mount = c->initial_mount, nrem = 0;
    s->hand_plan = 0;
    if (c->n_segs < 1 || c->n_segs > SC_SIM_MAX_SEGS || mount < 0 || mount >= SC_SIM_N_MOUNTS) {
        return SC_E_ARG;
    }
    for (k = 0; k < c->n_segs; k++) {
        const sc_sim_segment_t *g = &c->seg[k];
        sc_sim_segx_t *x = &s->segx[k];
        if (!(g->duration >= 0.0) || g->type < SC_SIM_SEG_STATIC || g->type > SC_SIM_SEG_HAND) {
            return SC_E_ARG;
        }
        x->t0 = t;
        x->t1 = t + g->duration;
        x->phi0[0] = phi[0];
        x->phi0[1] = phi[1];
        x->mount0 = mount;
        x->remount = -1;
        for (i = 0; i < 3; i++) {
            x->pos0[i] = pos[i];
        }
        if (g->type == SC_SIM_SEG_STATIC && g->hand) {
            s->hand_plan = 1;
        }
        switch (g->type) {
        case SC_SIM_SEG_HAND:
            s->hand_plan = 1;
            if ((int)g->hand_kind < SC_SIM_HAND_POSE || g->hand_kind > SC_SIM_HAND_SPIN ||
                !(g->duration > 0.0)) {
                return SC_E_ARG;
            }
            if (g->hand_kind == SC_SIM_HAND_SPIN && (g->axis < 0 || g->axis > 2)) {
                return SC_E_ARG;
            }
            if (g->hand_kind == SC_SIM_HAND_MOUNT) {
                if (g->mount < 0 || g->mount >= SC_SIM_N_MOUNTS) {
                    return SC_E_ARG;
                }
                mount = g->mount;
            }
            for (i = 0; i < 3; i++) {
                if (!(fabs(g->pos[i]) < 1e6) || !(fabs(g->bump[i]) < 1e6) ||
                    !(fabs(g->shake[i]) < 1e6) || !(fabs(g->swing[i]) < 1e3) ||
                    !(fabs(g->pose[i]) < 1e3)) {
                    return SC_E_ARG;
                }
                pos[i] = g->pos[i];
            }
            break;
        case SC_SIM_SEG_ROTATE:
        case SC_SIM_SEG_MOVE:
            if (g->axis < 0 || g->axis >= c->naxes) {
                return SC_E_ARG;
            }
            if (g->type == SC_SIM_SEG_ROTATE) {
                phi[g->axis] += g->rate * (g->duration - seg_accel_time(s, g));
            } else {
                phi[g->axis] += g->angle;
            }
            break;
        case SC_SIM_SEG_REMOUNT:
        case SC_SIM_SEG_GAP:
            if (g->mount < 0 || g->mount >= SC_SIM_N_MOUNTS) {
                return SC_E_ARG;
            }
            if (g->type == SC_SIM_SEG_REMOUNT) {
                if (nrem >= SC_SIM_MAX_REMOUNTS) {
                    return SC_E_ARG;
                }
                x->remount = nrem++;
            }
            mount = g->mount;
            break;
        default:
            break;
        }
        t = x->t1;
    }
    for (i = 0; i < 3; i++) {
        s->pos_end[i] = pos[i];
    }
    s->total = t;
    s->cur_seg = 0;
    return SC_OK;
}

int sim_find_seg(sc_sim_t *s, double t)
{
    const int n = s->cfg.n_segs;
    int k = s->cur_seg;
    if (t >= s->total) {
        return n;
    }
    if (k < 0 || k >= n) {
        k = 0;
    }
    while (k > 0 && t < s->segx[k].t0) {
        k--;
    }
    while (k < n - 1 && t >= s->segx[k].t1) {
        k++;
    }
    s->cur_seg = k;
    return k;
}

/* ------------------------------------------------------------ profiles */

/* ROTATE: angle jet relative to the start and the jerk, for plateau W. */
static sim_jet_t rotate_profile(double tau, double D, double W, double ta, double *jerk)
{
    const double total = W * (D - ta);
    if (ta <= 0.0) {
        *jerk = 0.0;
        return sim_jet(W * tau, W, 0.0);
    }
    if (tau < ta) {
        const double x = SC_SIM_PI * tau / ta;
        *jerk = W * SC_SIM_PI * SC_SIM_PI / (2.0 * ta * ta) * cos(x);
        return sim_jet(0.5 * W * (tau - ta / SC_SIM_PI * sin(x)), 0.5 * W * (1.0 - cos(x)),
                       W * SC_SIM_PI / (2.0 * ta) * sin(x));
    }
    if (tau <= D - ta) {
        *jerk = 0.0;
        return sim_jet(0.5 * W * ta + W * (tau - ta), W, 0.0);
    }
    {
        const double sg = D - tau;
        const double x = SC_SIM_PI * sg / ta;
        *jerk = W * SC_SIM_PI * SC_SIM_PI / (2.0 * ta * ta) * cos(x);
        return sim_jet(total - 0.5 * W * (sg - ta / SC_SIM_PI * sin(x)), 0.5 * W * (1.0 - cos(x)),
                       -W * SC_SIM_PI / (2.0 * ta) * sin(x));
    }
}

/* cycloidal 0 -> 1 over D */
static sim_jet_t cycloid(double tau, double D)
{
    const double x = tau / D;
    return sim_jet(x - sin(TWO_PI * x) / TWO_PI, (1.0 - cos(TWO_PI * x)) / D,
                   TWO_PI * sin(TWO_PI * x) / (D * D));
}

/* sin^4(pi x) bump over D: zero value, rate and acceleration at both ends */
static sim_jet_t bump4(double tau, double D)
{
    const double w = SC_SIM_PI / D;
    const double sn = sin(w * tau), cs = cos(w * tau);
    const double s2 = sn * sn;
    return sim_jet(s2 * s2, 4.0 * s2 * sn * cs * w, 4.0 * w * w * (3.0 * s2 * cs * cs - s2 * s2));
}

/* ------------------------------------------------------------ kinematics */

void sim_table_kin(sc_sim_t *s, double t, sim_kin_t *k)
{
    const sc_sim_config_t *c = &s->cfg;
    sim_jet_t ph[2];
    int seg, i;
    k->t = t;
    seg = sim_find_seg(s, t < 0.0 ? 0.0 : t);
    k->seg = seg;
    if (seg >= c->n_segs) {
        /* after the end: at rest where the plan left the table */
        const sc_sim_segx_t *x = &s->segx[c->n_segs - 1];
        const sc_sim_segment_t *g = &c->seg[c->n_segs - 1];
        ph[0] = sim_jet(x->phi0[0], 0.0, 0.0);
        ph[1] = sim_jet(x->phi0[1], 0.0, 0.0);
        if (g->type == SC_SIM_SEG_ROTATE) {
            ph[g->axis].v += g->rate * (g->duration - seg_accel_time(s, g));
        } else if (g->type == SC_SIM_SEG_MOVE) {
            ph[g->axis].v += g->angle;
        }
    } else {
        const sc_sim_segx_t *x = &s->segx[seg];
        const sc_sim_segment_t *g = &c->seg[seg];
        const double tau = (t < 0.0 ? 0.0 : t) - x->t0;
        ph[0] = sim_jet(x->phi0[0], 0.0, 0.0);
        ph[1] = sim_jet(x->phi0[1], 0.0, 0.0);
        if (g->type == SC_SIM_SEG_ROTATE && g->rate != 0.0) {
            double jerk;
            const double ta = seg_accel_time(s, g);
            sim_jet_t a = rotate_profile(tau, g->duration, g->rate, ta, &jerk);
            if (c->rate_ripple != 0.0 && c->ripple_freq > 0.0) {
                const double om = TWO_PI * c->ripple_freq;
                const sim_jet_t env = sim_jet(a.d / g->rate, a.dd / g->rate, jerk / g->rate);
                const sim_jet_t sn = sim_jet_sin(sim_jet(om * t, om, 0.0));
                a = sim_jet_add(a, sim_jet_scale(sim_jet_mul(env, sn), c->rate_ripple * g->rate / om));
            }
            ph[g->axis] = sim_jet_add(ph[g->axis], a);
        } else if (g->type == SC_SIM_SEG_MOVE && g->duration > 0.0) {
            ph[g->axis] = sim_jet_add(ph[g->axis], sim_jet_scale(cycloid(tau, g->duration), g->angle));
        }
    }
    for (i = 0; i < 2; i++) {
        k->angle[i] = ph[i].v;
        k->rate[i] = ph[i].d;
        k->accel[i] = ph[i].dd;
    }
    sim_chain_init(&k->ch);
    if (c->wobble != 0.0) {
        sim_chain_push(&k->ch, s->wob_axis,
                       sim_jet_scale(sim_jet_sin(sim_jet_add(ph[0], sim_jet(0.7, 0.0, 0.0))), c->wobble));
    }
    sim_chain_push(&k->ch, s->a0, ph[0]);
    if (c->naxes > 1) {
        sim_chain_push(&k->ch, s->a1, ph[1]);
    }
}

/* minimum jerk 0 -> 1 over D: 10x^3 - 15x^4 + 6x^5 (zero rate and
 * acceleration at both ends; peak rate 1.875 / D, peak |accel| 5.7735 / D^2) */
static sim_jet_t minjerk(double tau, double D)
{
    double x = tau / D;
    if (x <= 0.0) {
        return sim_jet(0.0, 0.0, 0.0);
    }
    if (x >= 1.0) {
        return sim_jet(1.0, 0.0, 0.0);
    }
    return sim_jet(x * x * x * (10.0 + x * (-15.0 + 6.0 * x)),
                   30.0 * x * x * (1.0 - x) * (1.0 - x) / D,
                   60.0 * x * (1.0 - x) * (1.0 - 2.0 * x) / (D * D));
}

/* sin(2 pi x) sin^4(pi x): back and forth, zero to third order at both ends */
static sim_jet_t shake(double tau, double D)
{
    return sim_jet_mul(sim_jet_sin(sim_jet(TWO_PI * tau / D, TWO_PI / D, 0.0)), bump4(tau, D));
}

/* flat-top window over a rest of D: min-jerk ramps of r = min(0.2 s, D/4) */
static sim_jet_t window(double tau, double D)
{
    const double r = D / 4.0 < 0.2 ? D / 4.0 : 0.2;
    if (tau < r) {
        return minjerk(tau, r);
    }
    if (tau > D - r) {
        const sim_jet_t m = minjerk(D - tau, r);
        return sim_jet(m.v, -m.d, m.dd);
    }
    return sim_jet(1.0, 0.0, 0.0);
}

static const double k_tremor_hz[3] = {8.3, 9.7, 11.1};

/* tremor component j (0..2 rotation, 3..5 translation) of rest segment k */
static sim_jet_t tremor(int k, int j, double t, double tau, double D, double amp)
{
    const double om = TWO_PI * k_tremor_hz[j % 3];
    const double ph = 1.3 * (double)k + 2.1 * (double)j;
    return sim_jet_scale(sim_jet_mul(window(tau, D), sim_jet_sin(sim_jet(om * t + ph, om, 0.0))),
                         amp);
}

static int hand_rest(const sc_sim_t *s, const sc_sim_segment_t *g)
{
    return g->type == SC_SIM_SEG_STATIC && g->hand &&
           (s->cfg.tremor_rot != 0.0 || s->cfg.tremor_pos != 0.0) && g->duration > 0.0;
}

/* Mounting after segment k. */
static int mount_after(const sc_sim_t *s, int k)
{
    const sc_sim_segment_t *g = &s->cfg.seg[k];
    if (g->type == SC_SIM_SEG_REMOUNT || g->type == SC_SIM_SEG_GAP ||
        (g->type == SC_SIM_SEG_HAND && g->hand_kind == SC_SIM_HAND_MOUNT)) {
        return g->mount;
    }
    return s->segx[k].mount0;
}

/* Hand translation (ENU jets) in segment seg at time t. */
static void hand_trans(const sc_sim_t *s, int seg, double t, sim_jet_t p[3])
{
    const sc_sim_config_t *c = &s->cfg;
    int i;
    if (seg >= c->n_segs) {
        for (i = 0; i < 3; i++) {
            p[i] = sim_jet(s->pos_end[i], 0.0, 0.0);
        }
        return;
    }
    {
        const sc_sim_segx_t *x = &s->segx[seg];
        const sc_sim_segment_t *g = &c->seg[seg];
        const double tau = (t < x->t0 ? x->t0 : t) - x->t0, D = g->duration;
        for (i = 0; i < 3; i++) {
            p[i] = sim_jet(x->pos0[i], 0.0, 0.0);
        }
        if (g->type == SC_SIM_SEG_HAND) {
            const sim_jet_t m = minjerk(tau, D), b = bump4(tau, D), sh = shake(tau, D);
            for (i = 0; i < 3; i++) {
                p[i] = sim_jet_add(p[i], sim_jet_scale(m, g->pos[i] - x->pos0[i]));
                p[i] = sim_jet_add(p[i], sim_jet_scale(b, g->bump[i]));
                p[i] = sim_jet_add(p[i], sim_jet_scale(sh, g->shake[i]));
            }
        } else if (hand_rest(s, g) && c->tremor_pos != 0.0) {
            for (i = 0; i < 3; i++) {
                p[i] = sim_jet_add(p[i], tremor(seg, 3 + i, t, tau, D, c->tremor_pos));
            }
        }
    }
}

void sim_unit_kin_full(const sc_sim_t *s, int unit, const sim_kin_t *k, double C[9],
                       double ws[3], double wsdot[3], double pos[3], double vel[3],
                       double acc[3])
{
    const sc_sim_config_t *c = &s->cfg;
    const sc_sim_unit_t *U = &s->unit[unit];
    const double *M;
    sim_chain_t ch = k->ch;
    sim_jet_t p[3];
    int i;
    for (i = 0; i < 3; i++) {
        pos[i] = vel[i] = acc[i] = 0.0;
    }
    if (s->hand_plan) {
        hand_trans(s, k->seg, k->t, p);
        for (i = 0; i < 3; i++) {
            pos[i] = p[i].v;
            vel[i] = p[i].d;
            acc[i] = p[i].dd;
        }
    }
    if (k->seg >= c->n_segs) {
        /* after the end: the mounting (and hand attitude) the last segment leaves */
        M = U->M[mount_after(s, c->n_segs - 1)];
        if (s->hand_plan) {
            double GM[9];
            sim_mat_mul(U->hand[c->n_segs].G0, M, GM);
            sim_mat_mul(ch.P, GM, C);
        } else {
            sim_mat_mul(ch.P, M, C);
        }
        for (i = 0; i < 3; i++) {
            ws[i] = ch.ws[i];
            wsdot[i] = ch.wsdot[i];
        }
        return;
    }
    {
        const sc_sim_segx_t *x = &s->segx[k->seg];
        const sc_sim_segment_t *g = &c->seg[k->seg];
        const double tau = (k->t < x->t0 ? 0.0 : k->t - x->t0), D = g->duration;
        M = U->M[x->mount0];
        if (g->type == SC_SIM_SEG_REMOUNT && x->remount >= 0 && g->duration > 0.0) {
            const sc_sim_tumble_t *tb = &U->tumble[x->remount];
            const sim_jet_t b = bump4(tau, D);
            const double xx = tau / D;
            sim_jet_t w1, w2;
            w1 = sim_jet_mul(b, sim_jet_sin(sim_jet(TWO_PI * tb->n1 * xx + tb->p1,
                                                    TWO_PI * tb->n1 / D, 0.0)));
            w2 = sim_jet_mul(b, sim_jet_sin(sim_jet(TWO_PI * tb->n2 * xx + tb->p2,
                                                    TWO_PI * tb->n2 / D, 0.0)));
            sim_chain_push(&ch, tb->e1, sim_jet_scale(w1, tb->a1));
            sim_chain_push(&ch, tb->e2, sim_jet_scale(w2, tb->a2));
            sim_chain_push(&ch, tb->e, sim_jet_scale(cycloid(tau, D), tb->theta));
            sim_mat_mul(ch.P, M, C);
            for (i = 0; i < 3; i++) {
                ws[i] = ch.ws[i];
                wsdot[i] = ch.wsdot[i];
                pos[i] += c->lift * b.v * tb->lift_dir[i];
                vel[i] += c->lift * b.d * tb->lift_dir[i];
                acc[i] += c->lift * b.dd * tb->lift_dir[i];
            }
            return;
        }
        if (s->hand_plan) {
            const sc_sim_hand_t *H = &U->hand[k->seg];
            double GM[9];
            if (g->type == SC_SIM_SEG_HAND && g->hand_kind == SC_SIM_HAND_SPIN) {
                double jerk;
                const double ta = seg_accel_time(s, g);
                sim_chain_push(&ch, H->spin, rotate_profile(tau, D, g->rate, ta, &jerk));
            } else if (g->type == SC_SIM_SEG_HAND) {
                const double sw = sim_norm(g->swing);
                sim_chain_push(&ch, H->e, sim_jet_scale(minjerk(tau, D), H->theta));
                if (sw > 0.0) {
                    const double a[3] = {g->swing[0] / sw, g->swing[1] / sw, g->swing[2] / sw};
                    sim_chain_push(&ch, a, sim_jet_scale(bump4(tau, D), sw));
                }
            } else if (hand_rest(s, g) && c->tremor_rot != 0.0) {
                static const double ax[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
                for (i = 0; i < 3; i++) {
                    sim_chain_push(&ch, ax[i], tremor(k->seg, i, k->t, tau, D, c->tremor_rot));
                }
            }
            sim_mat_mul(H->G0, M, GM);
            sim_mat_mul(ch.P, GM, C);
        } else {
            sim_mat_mul(ch.P, M, C);
        }
        for (i = 0; i < 3; i++) {
            ws[i] = ch.ws[i];
            wsdot[i] = ch.wsdot[i];
        }
    }
}

void sim_unit_kin(const sc_sim_t *s, int unit, const sim_kin_t *k, double C[9], double ws[3],
                  double wsdot[3], double acc[3])
{
    double pos[3], vel[3];
    sim_unit_kin_full(s, unit, k, C, ws, wsdot, pos, vel, acc);
}

void sim_unit_fw(const sc_sim_t *s, int unit, const double C[9], const double ws[3],
                 const double wsdot[3], const double acc[3], double f[3], double w[3],
                 double w_rel[3], double wdot_rel[3])
{
    const double *r = s->unit[unit].lever;
    double fe[3], we[3];
    int i;
    fe[0] = acc[0];
    fe[1] = acc[1];
    fe[2] = acc[2] + s->cfg.gravity;
    sim_mat_tvec(C, fe, f);
    for (i = 0; i < 3; i++) {
        we[i] = s->u[i] + ws[i];
    }
    sim_mat_tvec(C, we, w);
    sim_mat_tvec(C, ws, w_rel);
    sim_mat_tvec(C, wsdot, wdot_rel);
    if (r[0] != 0.0 || r[1] != 0.0 || r[2] != 0.0) {
        double a1[3], a2[3], a3[3];
        sim_cross(wdot_rel, r, a1);
        sim_cross(w_rel, r, a2);
        sim_cross(w_rel, a2, a3);
        for (i = 0; i < 3; i++) {
            f[i] += a1[i] + a3[i];
        }
    }
}

sc_status_t sc_sim_table_at(sc_sim_t *s, double t, sc_sim_table_t *tt)
{
    sim_kin_t k;
    int i;
    if (s == NULL || tt == NULL || !s->initialised) {
        return SC_E_ARG;
    }
    sim_table_kin(s, t, &k);
    memset(tt, 0, sizeof *tt);
    tt->t = t;
    tt->naxes = s->cfg.naxes;
    for (i = 0; i < 2; i++) {
        tt->angle[i] = k.angle[i];
        tt->rate[i] = k.rate[i];
        tt->accel[i] = k.accel[i];
    }
    if (k.seg >= s->cfg.n_segs) {
        const sc_sim_segment_t *g = &s->cfg.seg[s->cfg.n_segs - 1];
        tt->phase = "end";
        tt->seg = -1;
        tt->seg_type = SC_SIM_SEG_STATIC;
        (void)g;
        tt->mount = mount_after(s, s->cfg.n_segs - 1);
    } else {
        const sc_sim_segment_t *g = &s->cfg.seg[k.seg];
        tt->seg = k.seg;
        tt->seg_type = g->type;
        tt->phase = sc_sim_phase_name(g->type);
        tt->mount = mount_after(s, k.seg);
        tt->in_gap = (g->type == SC_SIM_SEG_GAP);
    }
    return SC_OK;
}

/* Two-axis table: the unit is mounted with x along table axis 0; a move of
 * -120 deg about axis 1 (the diagonal of the x mounting) takes x -> y -> z
 * -> x along axis 0, as in the multi-axis plan, +120 deg the other way. */
sc_status_t sc_sim_plan_cycles(sc_sim_config_t *cfg, const sc_sim_plan_opts_t *o, int naxes,
                               const sc_sim_cycle_t *cyc, int n)
{
    static const int mounts[3] = {SC_SIM_MOUNT_X, SC_SIM_MOUNT_Y, SC_SIM_MOUNT_Z};
    sc_sim_plan_opts_t d;
    sc_status_t st = SC_OK;
    int i, cur, n_remount = 0;
    if (o == NULL) {
        sc_sim_plan_opts_default(&d);
        o = &d;
    }
    if (cfg == NULL || cyc == NULL || n < 1 || n > SC_SIM_MAX_CYCLES || (naxes != 1 && naxes != 2)
        || !(o->t_initial > 0.0)) {
        return SC_E_ARG;
    }
    for (i = 0; i < n; i++) {
        if (cyc[i].axis < 0 || cyc[i].axis > 2 || !(cyc[i].t_rotate >= 2.0 * o->accel_time + 1.0)
            || !(cyc[i].t_pause > 0.0) || !(cyc[i].t_wait >= 0.0)) {
            return SC_E_ARG;
        }
    }
    sc_sim_plan_clear(cfg);
    cfg->naxes = naxes;
    cfg->accel_time = o->accel_time;
    cur = naxes == 1 ? cyc[0].axis : 0;
    cfg->initial_mount = mounts[cur];
    st |= sc_sim_plan_static(cfg, o->t_initial);
    for (i = 0; i < n; i++) {
        const sc_sim_cycle_t *c = &cyc[i];
        if (c->axis != cur) {
            if (naxes == 1) {
                if (++n_remount > SC_SIM_MAX_REMOUNTS) {
                    return SC_E_ARG;
                }
                if (o->remount_gap == 2) {
                    st |= hand_remount(cfg, o, mounts[cur], mounts[c->axis], n_remount);
                } else {
                    st |= sc_sim_plan_remount(cfg, mounts[c->axis], o->t_remount,
                                              o->remount_gap);
                }
            } else {
                const double step = c->axis == (cur + 1) % 3 ? -1.0 : 1.0;
                st |= sc_sim_plan_move(cfg, 1, step * 2.0 * 3.14159265358979323846 / 3.0,
                                       o->t_reorient);
            }
            cur = c->axis;
        }
        st |= sc_sim_plan_static(cfg, c->t_wait + c->t_pause);
        st |= sc_sim_plan_rotate(cfg, 0, o->rate, c->t_rotate);
        st |= sc_sim_plan_static(cfg, c->t_pause);
        st |= sc_sim_plan_rotate(cfg, 0, -o->rate, c->t_rotate);
        st |= sc_sim_plan_static(cfg, c->t_pause);
    }
    return st == SC_OK ? SC_OK : SC_E_ARG;
}

int sc_sim_parse_cycles(const char *str, double default_pause, sc_sim_cycle_t *cyc, int max)
{
    const char *p = str;
    int n = 0;
    if (str == NULL || cyc == NULL) {
        return -1;
    }
    while (*p != '\0') {
        sc_sim_cycle_t c;
        char *e;
        if (n >= max) {
            return -1;
        }
        if (*p == 'x' || *p == 'X') {
            c.axis = 0;
        } else if (*p == 'y' || *p == 'Y') {
            c.axis = 1;
        } else if (*p == 'z' || *p == 'Z') {
            c.axis = 2;
        } else {
            return -1;
        }
        p++;
        if (*p != ':') {
            return -1;
        }
        c.t_rotate = strtod(p + 1, &e);
        if (e == p + 1) {
            return -1;
        }
        p = e;
        c.t_pause = default_pause;
        c.t_wait = 0.0;
        if (*p == ':') {
            c.t_pause = strtod(p + 1, &e);
            if (e == p + 1) {
                return -1;
            }
            p = e;
            if (*p == ':') {
                c.t_wait = strtod(p + 1, &e);
                if (e == p + 1) {
                    return -1;
                }
                p = e;
            }
        }
        cyc[n++] = c;
        if (*p == ',') {
            p++;
        } else if (*p != '\0') {
            return -1;
        }
    }
    return n > 0 ? n : -1;
}

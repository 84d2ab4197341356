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
            st |= sc_sim_plan_remount(cfg, m, o->t_remount, o->remount_gap);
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
    double t = 0.0, phi[2] = {0.0, 0.0};
    int k, mount = c->initial_mount, nrem = 0;
    if (c->n_segs < 1 || c->n_segs > SC_SIM_MAX_SEGS || mount < 0 || mount >= SC_SIM_N_MOUNTS) {
        return SC_E_ARG;
    }
    for (k = 0; k < c->n_segs; k++) {
        const sc_sim_segment_t *g = &c->seg[k];
        sc_sim_segx_t *x = &s->segx[k];
        if (!(g->duration >= 0.0) || g->type < SC_SIM_SEG_STATIC || g->type > SC_SIM_SEG_GAP) {
            return SC_E_ARG;
        }
        x->t0 = t;
        x->t1 = t + g->duration;
        x->phi0[0] = phi[0];
        x->phi0[1] = phi[1];
        x->mount0 = mount;
        x->remount = -1;
        switch (g->type) {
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

void sim_unit_kin(const sc_sim_t *s, int unit, const sim_kin_t *k, double C[9], double ws[3],
                  double wsdot[3], double acc[3])
{
    const sc_sim_config_t *c = &s->cfg;
    const sc_sim_unit_t *U = &s->unit[unit];
    const double *M;
    int i;
    acc[0] = acc[1] = acc[2] = 0.0;
    if (k->seg >= c->n_segs) {
        /* after the end: the mounting the last segment leaves */
        const sc_sim_segment_t *g = &c->seg[c->n_segs - 1];
        int m = s->segx[c->n_segs - 1].mount0;
        if (g->type == SC_SIM_SEG_REMOUNT || g->type == SC_SIM_SEG_GAP) {
            m = g->mount;
        }
        M = U->M[m];
        sim_mat_mul(k->ch.P, M, C);
        for (i = 0; i < 3; i++) {
            ws[i] = k->ch.ws[i];
            wsdot[i] = k->ch.wsdot[i];
        }
        return;
    }
    {
        const sc_sim_segx_t *x = &s->segx[k->seg];
        const sc_sim_segment_t *g = &c->seg[k->seg];
        M = U->M[x->mount0];
        if (g->type == SC_SIM_SEG_REMOUNT && x->remount >= 0 && g->duration > 0.0) {
            const sc_sim_tumble_t *tb = &U->tumble[x->remount];
            const double tau = (k->t < x->t0 ? 0.0 : k->t) - x->t0, D = g->duration;
            const sim_jet_t b = bump4(tau, D);
            sim_chain_t ch = k->ch;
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
                acc[i] = c->lift * b.dd * tb->lift_dir[i];
            }
            return;
        }
        sim_mat_mul(k->ch.P, M, C);
        for (i = 0; i < 3; i++) {
            ws[i] = k->ch.ws[i];
            wsdot[i] = k->ch.wsdot[i];
        }
    }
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
        tt->mount = s->segx[s->cfg.n_segs - 1].mount0;
        if (g->type == SC_SIM_SEG_REMOUNT || g->type == SC_SIM_SEG_GAP) {
            tt->mount = g->mount;
        }
    } else {
        const sc_sim_segment_t *g = &s->cfg.seg[k.seg];
        tt->seg = k.seg;
        tt->seg_type = g->type;
        tt->phase = sc_sim_phase_name(g->type);
        tt->mount = s->segx[k.seg].mount0;
        if (g->type == SC_SIM_SEG_REMOUNT || g->type == SC_SIM_SEG_GAP) {
            tt->mount = g->mount;
        }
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
                st |= sc_sim_plan_remount(cfg, mounts[c->axis], o->t_remount, o->remount_gap);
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

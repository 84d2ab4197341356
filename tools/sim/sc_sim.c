/*
 * sc_sim.c - configuration, truth drawing, the sensor model and the
 * streaming of IMU and temperature samples of the truth simulator.
 */
#include <math.h>
#include <string.h>
#include "sim_internal.h"

/* ------------------------------------------------------------ parameters */

static const char *const k_names[SC_SIM_NP] = {
    "att.x", "att.y", "att.z",
    "acc.bias.x", "acc.bias.y", "acc.bias.z",
    "acc.gamma.xx", "acc.gamma.yx", "acc.gamma.yy", "acc.gamma.zx", "acc.gamma.zy", "acc.gamma.zz",
    "gyro.bias.x", "gyro.bias.y", "gyro.bias.z",
    "gyro.theta.xx", "gyro.theta.xy", "gyro.theta.xz",
    "gyro.theta.yx", "gyro.theta.yy", "gyro.theta.yz",
    "gyro.theta.zx", "gyro.theta.zy", "gyro.theta.zz",
    "acc.bias_tc.x", "acc.bias_tc.y", "acc.bias_tc.z",
    "acc.scale_tc.x", "acc.scale_tc.y", "acc.scale_tc.z",
    "gyro.bias_tc.x", "gyro.bias_tc.y", "gyro.bias_tc.z",
    "gyro.scale_tc.x", "gyro.scale_tc.y", "gyro.scale_tc.z",
    "gyro.bias_tdot.x", "gyro.bias_tdot.y", "gyro.bias_tdot.z",
    "lever.x", "lever.y", "lever.z",
    "gyro.gsens.xx", "gyro.gsens.xy", "gyro.gsens.xz",
    "gyro.gsens.yx", "gyro.gsens.yy", "gyro.gsens.yz",
    "gyro.gsens.zx", "gyro.gsens.zy", "gyro.gsens.zz",
};

const char *sc_sim_param_name(int i)
{
    if (i < 0 || i >= SC_SIM_NP) {
        return NULL;
    }
    return k_names[i];
}

int sc_sim_param_index(const char *name)
{
    int i;
    if (name == NULL) {
        return -1;
    }
    for (i = 0; i < SC_SIM_NP; i++) {
        if (strcmp(k_names[i], name) == 0) {
            return i;
        }
    }
    return -1;
}

void sc_sim_params_from_states(const double x[SC_N_STATES], double p[SC_SIM_NP])
{
    int i;
    for (i = 0; i < SC_SIM_NP; i++) {
        p[i] = 0.0;
    }
    for (i = 0; i < SC_N_STATES; i++) {
        const int j = sc_sim_param_index(sc_state_info(i)->name);
        if (j >= SC_SIM_P_ACC_BIAS) {
            p[j] = x[i];
        }
    }
}

void sc_sim_params_to_states(const double p[SC_SIM_NP], double x[SC_N_STATES])
{
    int i;
    for (i = 0; i < SC_N_STATES; i++) {
        const int j = sc_sim_param_index(sc_state_info(i)->name);
        x[i] = (j >= SC_SIM_P_ACC_BIAS) ? p[j] : 0.0;
    }
}

double sc_sim_param_sigma(int i, sc_grade_t grade)
{
    const sc_state_info_t *info;
    int j;
    if (i < SC_SIM_P_ACC_BIAS || i >= SC_SIM_NP || (int)grade < 0 || grade >= SC_GRADE_COUNT) {
        return 0.0;
    }
    /* the library's table when it has the state (names agree) */
    j = sc_state_index(k_names[i]);
    info = sc_state_info(j);
    if (info != NULL) {
        /* through float, so that SC_REAL=float and double builds draw the
         * very same truth */
        return (double)(float)sc_state_sigma0(j, grade) * (double)(float)info->unit->si_per_unit;
    }
    if (i < SC_SIM_P_GYRO_GSENS) {
        return 0.5; /* lever arm, m */
    }
    return (grade == SC_GRADE_NAV ? 1.0 : grade == SC_GRADE_MEMS ? 10.0 : 100.0) * SC_SIM_DEGH / SC_SIM_G0;
}

void sc_sim_sensor_model(const double p[SC_SIM_NP], const double f[3], const double w[3],
                         const double dT[SC_SIM_N_TEMP], const double dTdt[SC_SIM_N_TEMP],
                         double f_out[3], double w_out[3])
{
    const double *G = &p[SC_SIM_P_ACC_GAMMA];
    const double *Th = &p[SC_SIM_P_GYRO_THETA];
    const double *Gs = &p[SC_SIM_P_GYRO_GSENS];
    int i;
    /* Gamma lower triangular: xx, yx, yy, zx, zy, zz */
    f_out[0] = f[0] + G[0] * f[0];
    f_out[1] = f[1] + G[1] * f[0] + G[2] * f[1];
    f_out[2] = f[2] + G[3] * f[0] + G[4] * f[1] + G[5] * f[2];
    for (i = 0; i < 3; i++) {
        f_out[i] += p[SC_SIM_P_ACC_SCALE_TC + i] * dT[i] * f[i] + p[SC_SIM_P_ACC_BIAS + i] +
                    p[SC_SIM_P_ACC_BIAS_TC + i] * dT[i];
        w_out[i] = w[i] + Th[3 * i] * w[0] + Th[3 * i + 1] * w[1] + Th[3 * i + 2] * w[2] +
                   p[SC_SIM_P_GYRO_SCALE_TC + i] * dT[3 + i] * w[i] + p[SC_SIM_P_GYRO_BIAS + i] +
                   p[SC_SIM_P_GYRO_BIAS_TC + i] * dT[3 + i] +
                   p[SC_SIM_P_GYRO_BIAS_TDOT + i] * dTdt[3 + i] +
                   Gs[3 * i] * f[0] + Gs[3 * i + 1] * f[1] + Gs[3 * i + 2] * f[2];
    }
}

/* --------------------------------------------------------- configuration */

void sc_sim_config_default(sc_sim_config_t *cfg)
{
    int u;
    memset(cfg, 0, sizeof *cfg);
    cfg->seed = 1;
    cfg->n_units = 1;
    for (u = 0; u < SC_SIM_MAX_UNITS; u++) {
        cfg->unit_id[u] = u + 1;
    }
    cfg->utime0 = 0;
    cfg->sample_rate = 100.0;
    cfg->dtheta_lsb = 1e-7;
    cfg->dv_lsb = 1e-6;
    cfg->quant_carry = 1;
    cfg->n_sub = 2;
    cfg->gyro_range = 400.0 * SC_SIM_DEG;
    cfg->acc_range = 30.0 * SC_SIM_G0;
    cfg->latitude = 55.75 * SC_SIM_DEG;
    cfg->gravity = 9.8155;
    cfg->earth_rate = 7.292115e-5;
    cfg->t_ref = 25.0;
    cfg->axis_azimuth = 30.0 * SC_SIM_DEG;
    cfg->axis_tilt = 0.3 * SC_SIM_DEG;
    cfg->axis1_dir[0] = cfg->axis1_dir[1] = cfg->axis1_dir[2] = 1.0 / sqrt(3.0);
    cfg->naxes = 1;
    cfg->accel_time = 2.0;
    cfg->rate_ripple = 0.005;
    cfg->ripple_freq = 0.37;
    cfg->wobble = 5.0 / 3600.0 * SC_SIM_DEG;
    cfg->initial_mount = SC_SIM_MOUNT_X;
    sc_sim_plan_three_cycles(cfg, NULL);
    cfg->grade = SC_GRADE_NAV;
    cfg->truth_mode = SC_SIM_TRUTH_DRAW;
    cfg->lever_sigma = 0.5;
    cfg->mount_sigma = 1.0 * SC_SIM_DEG;
    cfg->tumble_amp = 20.0 * SC_SIM_DEG;
    cfg->lift = 0.0;
    cfg->gyro_arw = -1.0;
    cfg->acc_vrw = -1.0;
    cfg->gyro_bi_tau = 600.0;
    cfg->acc_bi_tau = 600.0;
    sc_sim_temp_self_heating(&cfg->temp);
    cfg->temp_rate = 10.0;
    cfg->temp_lsb = 1.0 / 256.0;
    cfg->temp_noise = 0.005;
    cfg->unit_temp_offset_sigma = 0.2;
    cfg->unit_temp_gain_sigma = 0.02;
    cfg->unit_temp_delay_sigma = 10.0;
    cfg->temp_dead_from = 0.0;
}

void sc_sim_config_ideal(sc_sim_config_t *cfg)
{
    cfg->noise_free = 1;
    cfg->dtheta_lsb = 1e-9;
    cfg->dv_lsb = 1e-10;
}

static int temp_cfg_valid(const sc_sim_temp_cfg_t *t)
{
    int i;
    switch (t->kind) {
    case SC_SIM_TEMP_CONSTANT:
    case SC_SIM_TEMP_RAMP:
        return 1;
    case SC_SIM_TEMP_SELF_HEATING:
        if (t->n_exp < 0 || t->n_exp > SC_SIM_N_EXP) {
            return 0;
        }
        for (i = 0; i < t->n_exp; i++) {
            if (!(t->tau[i] > 0.0)) {
                return 0;
            }
        }
        return 1;
    case SC_SIM_TEMP_CHAMBER:
        return t->air_hi > t->air_lo && t->up_rate > 0.0 && t->down_rate > 0.0 &&
               t->t0 <= t->air_hi && t->t0 >= t->air_lo;
    case SC_SIM_TEMP_SINGLE_EXP:
        return t->exp_tau > 0.0;
    case SC_SIM_TEMP_TABLE:
        return t->table_n >= 2 && t->table_t != NULL && t->table_T != NULL;
    default:
        return 0;
    }
}

/* -------------------------------------------------------------- init */

static void random_unit_vector(sc_sim_rng_t *r, double v[3])
{
    do {
        v[0] = sc_sim_rng_gauss(r);
        v[1] = sc_sim_rng_gauss(r);
        v[2] = sc_sim_rng_gauss(r);
    } while (sim_norm(v) < 1e-6);
    sim_normalize(v);
}

/* nominal mounting k: columns = instrument x, y, z in ENU (table basis t) */
void sim_nominal_mount(const double tb[9], int k, double M[9])
{
    /* columns of tb as signed basis indices: +1 = t1, -1 = -t1, ... */
    static const int cols[SC_SIM_N_MOUNTS][3] = {
        {1, 2, 3}, {3, 1, 2}, {2, 3, 1}, {-1, 3, 2}, {2, -1, 3}, {3, 2, -1},
    };
    int i, j;
    for (j = 0; j < 3; j++) {
        const int c = cols[k][j];
        const int idx = (c > 0 ? c : -c) - 1;
        const double sg = c > 0 ? 1.0 : -1.0;
        for (i = 0; i < 3; i++) {
            M[3 * i + j] = sg * tb[3 * i + idx];
        }
    }
}

/* Shortest rotation (unit axis e, angle theta in [0, pi]) of D. */
static void shortest_rotation(const double D[9], double e[3], double *theta)
{
    double q[4], sn;
    int i;
    sc_sim_dcm_to_quat(D, q);
    if (q[0] < 0.0) {
        for (i = 0; i < 4; i++) {
            q[i] = -q[i];
        }
    }
    sn = sqrt(q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    *theta = 2.0 * atan2(sn, q[0]);
    if (sn > 0.0) {
        for (i = 0; i < 3; i++) {
            e[i] = q[i + 1] / sn;
        }
    } else {
        e[0] = 1.0;
        e[1] = e[2] = 0.0;
        *theta = 0.0;
    }
}

/* G of every segment start: POSE moves end at the nominal pose, MOUNT moves
 * exactly in the new mounting (G = I after it), spins about the nominal
 * instrument axis; a REMOUNT / GAP leaves G = I. */
static void init_unit_hand(sc_sim_t *s, sc_sim_unit_t *U)
{
    const sc_sim_config_t *c = &s->cfg;
    double G[9];
    int k, i;
    sim_mat_identity(G);
    for (k = 0; k < c->n_segs; k++) {
        const sc_sim_segment_t *g = &c->seg[k];
        const int m0 = s->segx[k].mount0;
        sc_sim_hand_t *H = &U->hand[k];
        for (i = 0; i < 9; i++) {
            H->G0[i] = G[i];
        }
        H->theta = 0.0;
        H->e[0] = 1.0;
        H->e[1] = H->e[2] = 0.0;
        H->spin[0] = 1.0;
        H->spin[1] = H->spin[2] = 0.0;
        if (g->type == SC_SIM_SEG_REMOUNT || g->type == SC_SIM_SEG_GAP) {
            sim_mat_identity(G);
        } else if (g->type == SC_SIM_SEG_HAND && g->hand_kind == SC_SIM_HAND_SPIN) {
            double Mn[9], a[3], R[9], G2[9];
            const double ta = g->accel_time > 0.0 ? g->accel_time : c->accel_time;
            const double tt = ta > 0.5 * g->duration ? 0.5 * g->duration : ta;
            double ax[3] = {0.0, 0.0, 0.0};
            ax[g->axis] = 1.0;
            sim_nominal_mount(s->tb, m0, Mn);
            sim_mat_vec(Mn, ax, a);
            sim_mat_vec(G, a, H->spin);
            sim_normalize(H->spin);
            sim_rot(H->spin, g->rate * (g->duration - tt), R);
            sim_mat_mul(R, G, G2);
            for (i = 0; i < 9; i++) {
                G[i] = G2[i];
            }
        } else if (g->type == SC_SIM_SEG_HAND) {
            double Ge[9], Gt[9], D[9];
            if (g->hand_kind == SC_SIM_HAND_MOUNT) {
                double Mt[9];
                sim_mat_transpose(U->M[m0], Mt);
                sim_mat_mul(U->M[g->mount], Mt, Ge);
            } else {
                sim_kin_t kin;
                double P0t[9], R[9], Mn[9], Mnt[9], T1[9];
                sim_table_kin(s, s->segx[k].t0, &kin);
                sim_mat_transpose(kin.ch.P, P0t);
                sc_sim_rotvec_to_dcm(g->pose, R);
                sim_nominal_mount(s->tb, m0, Mn);
                sim_mat_transpose(Mn, Mnt);
                sim_mat_mul(P0t, R, T1);
                sim_mat_mul(T1, Mnt, Ge);
            }
            sim_mat_transpose(G, Gt);
            sim_mat_mul(Ge, Gt, D);
            shortest_rotation(D, H->e, &H->theta);
            if (g->hand_kind == SC_SIM_HAND_MOUNT) {
                sim_mat_identity(G);
            } else {
                /* the chain's own end, Rot(e, theta) G0 (continuous to rounding) */
                double R[9], G2[9];
                sim_rot(H->e, H->theta, R);
                sim_mat_mul(R, G, G2);
                for (i = 0; i < 9; i++) {
                    G[i] = G2[i];
                }
            }
        }
    }
    for (i = 0; i < 9; i++) {
        U->hand[c->n_segs].G0[i] = G[i];
    }
    s->cur_seg = 0;
}

void sc_sim_nominal_attitude(const sc_sim_config_t *cfg, int mount, double C[9])
{
    const double up[3] = {0.0, 0.0, 1.0};
    double a0[3], t2[3], t3[3], tb[9];
    int i;
    a0[0] = cos(cfg->axis_tilt) * sin(cfg->axis_azimuth);
    a0[1] = cos(cfg->axis_tilt) * cos(cfg->axis_azimuth);
    a0[2] = sin(cfg->axis_tilt);
    sim_cross(up, a0, t2);
    sim_normalize(t2);
    sim_cross(a0, t2, t3);
    for (i = 0; i < 3; i++) {
        tb[3 * i] = a0[i];
        tb[3 * i + 1] = t2[i];
        tb[3 * i + 2] = t3[i];
    }
    sim_nominal_mount(tb, mount < 0 || mount >= SC_SIM_N_MOUNTS ? 0 : mount, C);
}

static void init_unit(sc_sim_t *s, int u)
{
    const sc_sim_config_t *c = &s->cfg;
    sc_sim_unit_t *U = &s->unit[u];
    sc_sim_rng_t r;
    double z[SC_SIM_NP];
    int i, k;

    memset(U, 0, sizeof *U);
    U->unit_id = c->unit_id[u];

    /* truth: always draw the whole vector, so options do not shift draws */
    sc_sim_rng_seed(&r, sim_stream_seed(c->seed, u, SIM_STREAM_TRUTH));
    for (i = 0; i < SC_SIM_NP; i++) {
        z[i] = sc_sim_rng_gauss(&r);
    }
    for (i = 0; i < SC_SIM_NP; i++) {
        double v = 0.0;
        if (c->truth_mode == SC_SIM_TRUTH_DRAW) {
            const double sg = (i >= SC_SIM_P_LEVER && i < SC_SIM_P_GYRO_GSENS)
                                  ? c->lever_sigma
                                  : sc_sim_param_sigma(i, c->grade);
            v = sg * z[i];
        } else if (c->truth_mode == SC_SIM_TRUTH_GIVEN) {
            v = c->truth[u][i];
        }
        if (i < SC_SIM_P_ACC_BIAS) {
            v = 0.0;
        }
        if (!c->with_lever && i >= SC_SIM_P_LEVER && i < SC_SIM_P_GYRO_GSENS) {
            v = 0.0;
        }
        if (!c->with_gsens && i >= SC_SIM_P_GYRO_GSENS) {
            v = 0.0;
        }
        U->p[i] = v;
    }
    for (i = 0; i < 3; i++) {
        U->lever[i] = U->p[SC_SIM_P_LEVER + i];
    }

    /* mountings */
    sc_sim_rng_seed(&r, sim_stream_seed(c->seed, u, SIM_STREAM_MOUNT));
    for (k = 0; k < SC_SIM_N_MOUNTS; k++) {
        double Mn[9], E[9], e[3];
        for (i = 0; i < 3; i++) {
            e[i] = c->mount_sigma * sc_sim_rng_gauss(&r);
        }
        if (c->mount_given) {
            for (i = 0; i < 3; i++) {
                e[i] = c->mount_err[u][k][i];
            }
        }
        sim_nominal_mount(s->tb, k, Mn);
        sc_sim_rotvec_to_dcm(e, E);
        sim_mat_mul(E, Mn, U->M[k]);
    }

    /* tumbles of the re-mounts */
    sc_sim_rng_seed(&r, sim_stream_seed(c->seed, u, SIM_STREAM_TUMBLE));
    for (k = 0; k < c->n_segs; k++) {
        const sc_sim_segx_t *x = &s->segx[k];
        sc_sim_tumble_t *tb;
        double Mt[9], Dm[9], phi[3], th;
        if (x->remount < 0) {
            continue;
        }
        tb = &U->tumble[x->remount];
        random_unit_vector(&r, tb->e1);
        random_unit_vector(&r, tb->e2);
        tb->a1 = c->tumble_amp * (0.5 + 0.5 * sc_sim_rng_uniform(&r));
        tb->a2 = c->tumble_amp * (0.5 + 0.5 * sc_sim_rng_uniform(&r));
        tb->n1 = (double)(1 + (int)(sc_sim_rng_u64(&r) & 1u));
        tb->n2 = (double)(1 + (int)(sc_sim_rng_u64(&r) & 1u));
        tb->p1 = 2.0 * SC_SIM_PI * sc_sim_rng_uniform(&r);
        tb->p2 = 2.0 * SC_SIM_PI * sc_sim_rng_uniform(&r);
        random_unit_vector(&r, tb->lift_dir);
        /* the table part above the mount is fixed during a re-mount, so the
         * tumble Q must end at M_new M_old^T (table coordinates) */
        sim_mat_transpose(U->M[x->mount0], Mt);
        sim_mat_mul(U->M[c->seg[k].mount], Mt, Dm);
        sc_sim_dcm_to_rotvec(Dm, phi);
        th = sim_norm(phi);
        tb->theta = th;
        if (th > 0.0) {
            for (i = 0; i < 3; i++) {
                tb->e[i] = phi[i] / th;
            }
        } else {
            tb->e[0] = 1.0;
        }
    }

    /* hand states: the hand rotation G at every segment start */
    if (s->hand_plan) {
        init_unit_hand(s, U);
    }

    /* per-unit temperature departures (unit 0 follows the profile) */
    sc_sim_rng_seed(&r, sim_stream_seed(c->seed, u, SIM_STREAM_UNIT_TEMP));
    {
        /* gain <= 1 and a delay >= 0 keep |dT/dt| within the profile's range */
        const double zo = sc_sim_rng_gauss(&r), zg = sc_sim_rng_gauss(&r);
        const double zd = sc_sim_rng_gauss(&r);
        U->temp_off = (u == 0) ? 0.0 : c->unit_temp_offset_sigma * zo;
        U->temp_gain = (u == 0) ? 1.0 : 1.0 - c->unit_temp_gain_sigma * fabs(zg);
        U->temp_delay = (u == 0) ? 0.0 : c->unit_temp_delay_sigma * fabs(zd);
    }

    sc_sim_rng_seed(&U->rng_imu, sim_stream_seed(c->seed, u, SIM_STREAM_IMU));
    sc_sim_rng_seed(&U->rng_temp, sim_stream_seed(c->seed, u, SIM_STREAM_TEMP));
    sc_sim_rng_seed(&U->rng_fault, sim_stream_seed(c->seed, u, SIM_STREAM_FAULT));
    if (!c->noise_free) {
        for (i = 0; i < 3; i++) {
            U->gm_g[i] = c->gyro_bi_sigma > 0.0 ? c->gyro_bi_sigma * sc_sim_rng_gauss(&U->rng_imu) : 0.0;
            U->gm_a[i] = c->acc_bi_sigma > 0.0 ? c->acc_bi_sigma * sc_sim_rng_gauss(&U->rng_imu) : 0.0;
        }
    }
}

sc_status_t sc_sim_init(sc_sim_t *s, const sc_sim_config_t *cfg)
{
    const double up[3] = {0.0, 0.0, 1.0};
    double t2[3], t3[3], a1[3];
    sc_grade_noise_t gn;
    sc_status_t st;
    int u, i;
    if (s == NULL || cfg == NULL) {
        return SC_E_ARG;
    }
    memset(s, 0, sizeof *s);
    if (cfg->n_units < 1 || cfg->n_units > SC_SIM_MAX_UNITS || !(cfg->sample_rate > 0.0) ||
        !(cfg->dtheta_lsb > 0.0) || !(cfg->dv_lsb > 0.0) || cfg->n_sub < 1 || cfg->n_sub > 64 ||
        !(cfg->temp_rate > 0.0) || !(cfg->temp_lsb > 0.0) || cfg->naxes < 1 || cfg->naxes > 2 ||
        (int)cfg->grade < 0 || cfg->grade >= SC_GRADE_COUNT || !temp_cfg_valid(&cfg->temp) ||
        !(cfg->gyro_range > 0.0) || !(cfg->acc_range > 0.0) || cfg->temp_noise < 0.0) {
        return SC_E_ARG;
    }
    s->cfg = *cfg;
    s->dt = 1.0 / cfg->sample_rate;

    /* frames */
    s->u[0] = 0.0;
    s->u[1] = cfg->earth_rate * cos(cfg->latitude);
    s->u[2] = cfg->earth_rate * sin(cfg->latitude);
    s->a0[0] = cos(cfg->axis_tilt) * sin(cfg->axis_azimuth);
    s->a0[1] = cos(cfg->axis_tilt) * cos(cfg->axis_azimuth);
    s->a0[2] = sin(cfg->axis_tilt);
    sim_cross(up, s->a0, t2);
    sim_normalize(t2);
    sim_cross(s->a0, t2, t3);
    for (i = 0; i < 3; i++) {
        s->tb[3 * i] = s->a0[i];
        s->tb[3 * i + 1] = t2[i];
        s->tb[3 * i + 2] = t3[i];
        s->wob_axis[i] = t2[i];
    }
    for (i = 0; i < 3; i++) {
        a1[i] = cfg->axis1_dir[i];
    }
    if (sim_norm(a1) < 1e-12) {
        return SC_E_ARG;
    }
    sim_normalize(a1);
    sim_mat_vec(s->tb, a1, s->a1);

    st = sim_plan_prepare(s);
    if (st != SC_OK) {
        return st;
    }
    for (u = 0; u < cfg->n_units; u++) {
        init_unit(s, u);
    }

    if (sc_grade_noise(cfg->grade, &gn) != SC_OK) {
        return SC_E_ARG;
    }
    s->arw = cfg->gyro_arw >= 0.0 ? cfg->gyro_arw : (double)(float)gn.gyro_arw;
    s->vrw = cfg->acc_vrw >= 0.0 ? cfg->acc_vrw : (double)(float)gn.acc_vrw;
    if (cfg->noise_free) {
        s->arw = 0.0;
        s->vrw = 0.0;
    }

    s->k_next = 1;
    s->m_next = 0;
    s->n_imu = (int64_t)floor(s->total * cfg->sample_rate + 1e-6);
    s->n_temp = (int64_t)floor(s->total * cfg->temp_rate + 1e-6);
    s->q_head = 0;
    s->q_len = 0;
    s->initialised = 1;
    return SC_OK;
}

double sc_sim_duration(const sc_sim_t *s)
{
    return s->total;
}

int64_t sc_sim_n_imu(const sc_sim_t *s)
{
    return s->n_imu;
}

const double *sc_sim_truth_params(const sc_sim_t *s, int unit)
{
    if (s == NULL || unit < 0 || unit >= s->cfg.n_units) {
        return NULL;
    }
    return s->unit[unit].p;
}

double sc_sim_param_now(const sc_sim_t *s, int unit, int i)
{
    const sc_sim_unit_t *U = &s->unit[unit];
    double v = U->p[i];
    if (i >= SC_SIM_P_GYRO_BIAS && i < SC_SIM_P_GYRO_BIAS + 3) {
        v += U->gm_g[i - SC_SIM_P_GYRO_BIAS];
    } else if (i >= SC_SIM_P_ACC_BIAS && i < SC_SIM_P_ACC_BIAS + 3) {
        v += U->gm_a[i - SC_SIM_P_ACC_BIAS];
    }
    return v;
}

int sc_sim_truth_list(const sc_sim_t *s, int unit, const char **names, double *values, int max)
{
    int i, n = 0;
    if (s == NULL || unit < 0 || unit >= s->cfg.n_units) {
        return SC_E_ARG;
    }
    for (i = SC_SIM_P_ACC_BIAS; i < SC_SIM_NP; i++) {
        if (i >= SC_SIM_P_LEVER && i < SC_SIM_P_GYRO_GSENS && !s->cfg.with_lever) {
            continue;
        }
        if (i >= SC_SIM_P_GYRO_GSENS && !s->cfg.with_gsens) {
            continue;
        }
        if (n >= max) {
            return SC_E_DIM;
        }
        if (names != NULL) {
            names[n] = k_names[i];
        }
        if (values != NULL) {
            values[n] = sc_sim_param_now(s, unit, i);
        }
        n++;
    }
    return n;
}

sc_status_t sc_sim_lever(const sc_sim_t *s, int unit, double r[3])
{
    if (s == NULL || r == NULL || unit < 0 || unit >= s->cfg.n_units) {
        return SC_E_ARG;
    }
    r[0] = s->unit[unit].lever[0];
    r[1] = s->unit[unit].lever[1];
    r[2] = s->unit[unit].lever[2];
    return SC_OK;
}

/* ---------------------------------------------------------- truth at t */

static void unit_temp(const sc_sim_t *s, int u, sc_sim_temp_cursor_t *cur, double t,
                      double T[SC_SIM_N_TEMP], double dT[SC_SIM_N_TEMP])
{
    const sc_sim_unit_t *U = &s->unit[u];
    const double t0 = s->cfg.temp.t0;
    int i;
    sc_sim_temp_eval(&s->cfg.temp, cur, t - U->temp_delay, T, dT);
    if (U->temp_off != 0.0 || U->temp_gain != 1.0) {
        for (i = 0; i < SC_SIM_N_TEMP; i++) {
            T[i] = t0 + U->temp_off + U->temp_gain * (T[i] - t0);
            dT[i] *= U->temp_gain;
        }
    }
}

sc_status_t sc_sim_truth_at(sc_sim_t *s, int unit, double t, sc_sim_truth_t *tr)
{
    sim_kin_t k;
    double ws[3], wsdot[3], acc[3];
    sc_status_t st;
    if (s == NULL || tr == NULL || !s->initialised || unit < 0 || unit >= s->cfg.n_units) {
        return SC_E_ARG;
    }
    memset(tr, 0, sizeof *tr);
    tr->t = t;
    st = sc_sim_table_at(s, t, &tr->table);
    if (st != SC_OK) {
        return st;
    }
    sim_table_kin(s, t, &k);
    sim_unit_kin_full(s, unit, &k, tr->C, ws, wsdot, tr->pos, tr->vel, acc);
    tr->acc[0] = acc[0];
    tr->acc[1] = acc[1];
    tr->acc[2] = acc[2];
    sc_sim_dcm_to_quat(tr->C, tr->q);
    sim_unit_fw(s, unit, tr->C, ws, wsdot, acc, tr->f, tr->w, tr->w_rel, tr->wdot_rel);
    unit_temp(s, unit, NULL, t, tr->T, tr->dTdt);
    return SC_OK;
}

/* ------------------------------------------------------------ streaming */

static int in_gap(const sc_sim_t *s, double ta, double tb)
{
    int k;
    for (k = 0; k < s->cfg.n_segs; k++) {
        const sc_sim_segx_t *x = &s->segx[k];
        if (s->cfg.seg[k].type == SC_SIM_SEG_GAP && ta < x->t1 && tb > x->t0) {
            return 1;
        }
    }
    return 0;
}

static void push_event(sc_sim_t *s, sc_sim_event_t *ev)
{
    sc_sim_fault_action_t a = SC_SIM_FAULT_PASS;
    int n = 1, i;
    if (s->cfg.fault_cb != NULL) {
        a = s->cfg.fault_cb(s->cfg.fault_user, ev);
    }
    if (a == SC_SIM_FAULT_DROP) {
        return;
    }
    if (a == SC_SIM_FAULT_DUPLICATE) {
        n = 2;
    }
    for (i = 0; i < n && s->q_len < (int)(sizeof s->queue / sizeof s->queue[0]); i++) {
        s->queue[(s->q_head + s->q_len) % (int)(sizeof s->queue / sizeof s->queue[0])] = *ev;
        s->q_len++;
    }
}

static int32_t quantise(double x, double lsb, double *rem, int carry, int *sat)
{
    double v = x + (carry ? *rem : 0.0);
    double c = floor(v / lsb + 0.5);
    if (c > 2147483647.0) {
        c = 2147483647.0;
        *sat = 1;
        *rem = 0.0;
        return (int32_t)c;
    }
    if (c < -2147483648.0) {
        c = -2147483648.0;
        *sat = 1;
        *rem = 0.0;
        return (int32_t)c;
    }
    *rem = carry ? v - c * lsb : 0.0;
    return (int32_t)c;
}

/* Gauss-Legendre 3-point nodes and weights on [-1, 1] */
static const double k_gl_x[3] = {-0.7745966692414834, 0.0, 0.7745966692414834};
static const double k_gl_w[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};

static void imu_tick(sc_sim_t *s, int64_t k)
{
    const sc_sim_config_t *c = &s->cfg;
    const int nu = c->n_units;
    const double ta = (double)(k - 1) / c->sample_rate, tb = (double)k / c->sample_rate;
    const double tm = 0.5 * (ta + tb), dt = tb - ta;
    double brk[SC_SIM_MAX_SEGS + 2];
    double Tm[SC_SIM_MAX_UNITS][SC_SIM_N_TEMP], dTm[SC_SIM_MAX_UNITS][SC_SIM_N_TEMP];
    double ith[SC_SIM_MAX_UNITS][3], idv[SC_SIM_MAX_UNITS][3];
    double tth[SC_SIM_MAX_UNITS][3], tdv[SC_SIM_MAX_UNITS][3];
    int nb = 0, b, j, q, u, i;
    sim_kin_t kin;

    if (in_gap(s, ta, tb)) {
        for (u = 0; u < nu; u++) {
            for (i = 0; i < 3; i++) {
                s->unit[u].rem_th[i] = 0.0;
                s->unit[u].rem_dv[i] = 0.0;
            }
        }
        return;
    }
    /* break points: the sample ends and the segment boundaries inside */
    brk[nb++] = ta;
    for (j = 0; j < c->n_segs; j++) {
        const double t1 = s->segx[j].t1;
        if (t1 > ta && t1 < tb) {
            brk[nb++] = t1;
        }
    }
    brk[nb++] = tb;

    for (u = 0; u < nu; u++) {
        unit_temp(s, u, &s->unit[u].tcur, tm, Tm[u], dTm[u]);
        for (i = 0; i < 3; i++) {
            ith[u][i] = idv[u][i] = tth[u][i] = tdv[u][i] = 0.0;
        }
    }
    for (b = 0; b + 1 < nb; b++) {
        const double h = (brk[b + 1] - brk[b]) / (double)c->n_sub;
        for (j = 0; j < c->n_sub; j++) {
            const double cmid = brk[b] + ((double)j + 0.5) * h;
            for (q = 0; q < 3; q++) {
                const double tn = cmid + 0.5 * h * k_gl_x[q];
                const double wq = 0.5 * h * k_gl_w[q];
                sim_table_kin(s, tn, &kin);
                for (u = 0; u < nu; u++) {
                    double C[9], ws[3], wsd[3], acc[3], f[3], w[3], wr[3], wd[3];
                    double dT[SC_SIM_N_TEMP], fo[3], wo[3];
                    sim_unit_kin(s, u, &kin, C, ws, wsd, acc);
                    sim_unit_fw(s, u, C, ws, wsd, acc, f, w, wr, wd);
                    for (i = 0; i < SC_SIM_N_TEMP; i++) {
                        dT[i] = Tm[u][i] + dTm[u][i] * (tn - tm) - c->t_ref;
                    }
                    sc_sim_sensor_model(s->unit[u].p, f, w, dT, dTm[u], fo, wo);
                    for (i = 0; i < 3; i++) {
                        ith[u][i] += wq * wo[i];
                        idv[u][i] += wq * fo[i];
                        tth[u][i] += wq * w[i];
                        tdv[u][i] += wq * f[i];
                    }
                }
            }
        }
    }

    sim_table_kin(s, tb, &kin);
    for (u = 0; u < nu; u++) {
        sc_sim_unit_t *U = &s->unit[u];
        sc_sim_event_t ev;
        sc_sim_imu_t *m = &ev.imu;
        double ws[3], wsd[3], acc[3];
        int satg = 0, sata = 0;
        memset(&ev, 0, sizeof ev);
        ev.type = SC_SIM_EV_IMU;
        ev.unit = u;
        sim_unit_kin(s, u, &kin, m->C, ws, wsd, acc);
        if (s->arw > 0.0) {
            for (i = 0; i < 3; i++) {
                ith[u][i] += s->arw * sqrt(dt) * sc_sim_rng_gauss(&U->rng_imu);
            }
        }
        if (s->vrw > 0.0) {
            for (i = 0; i < 3; i++) {
                idv[u][i] += s->vrw * sqrt(dt) * sc_sim_rng_gauss(&U->rng_imu);
            }
        }
        if (!c->noise_free && c->gyro_bi_sigma > 0.0 && c->gyro_bi_tau > 0.0) {
            const double ph = exp(-dt / c->gyro_bi_tau);
            for (i = 0; i < 3; i++) {
                ith[u][i] += U->gm_g[i] * dt;
                U->gm_g[i] = ph * U->gm_g[i] +
                             c->gyro_bi_sigma * sqrt(1.0 - ph * ph) * sc_sim_rng_gauss(&U->rng_imu);
            }
        }
        if (!c->noise_free && c->acc_bi_sigma > 0.0 && c->acc_bi_tau > 0.0) {
            const double ph = exp(-dt / c->acc_bi_tau);
            for (i = 0; i < 3; i++) {
                idv[u][i] += U->gm_a[i] * dt;
                U->gm_a[i] = ph * U->gm_a[i] +
                             c->acc_bi_sigma * sqrt(1.0 - ph * ph) * sc_sim_rng_gauss(&U->rng_imu);
            }
        }
        for (i = 0; i < 3; i++) {
            if (fabs(ith[u][i]) > c->gyro_range * dt) {
                ith[u][i] = ith[u][i] > 0.0 ? c->gyro_range * dt : -c->gyro_range * dt;
                satg = 1;
            }
            if (fabs(idv[u][i]) > c->acc_range * dt) {
                idv[u][i] = idv[u][i] > 0.0 ? c->acc_range * dt : -c->acc_range * dt;
                sata = 1;
            }
            m->dtheta_si[i] = ith[u][i];
            m->dv_si[i] = idv[u][i];
            m->dtheta_true[i] = tth[u][i];
            m->dv_true[i] = tdv[u][i];
            m->dtheta[i] = quantise(ith[u][i], c->dtheta_lsb, &U->rem_th[i], c->quant_carry, &satg);
            m->dv[i] = quantise(idv[u][i], c->dv_lsb, &U->rem_dv[i], c->quant_carry, &sata);
        }
        m->utime = c->utime0 + (int64_t)floor((double)k * 1e6 / c->sample_rate + 0.5);
        m->unit_id = U->unit_id;
        m->seq = (int32_t)(k - 1);
        m->status = (satg ? SC_SIM_ST_GYRO_SAT : 0) | (sata ? SC_SIM_ST_ACC_SAT : 0);
        m->index = k;
        m->t = tb;
        m->dt = dt;
        if (c->imu_drop_prob > 0.0 && sc_sim_rng_uniform(&U->rng_fault) < c->imu_drop_prob) {
            continue;
        }
        push_event(s, &ev);
    }
}

static int16_t temp_counts(double T, double lsb)
{
    double c = floor(T / lsb + 0.5);
    if (c > 32767.0) {
        c = 32767.0;
    } else if (c < -32768.0) {
        c = -32768.0;
    }
    return (int16_t)c;
}

static void temp_tick(sc_sim_t *s, int64_t m)
{
    const sc_sim_config_t *c = &s->cfg;
    const double t = (double)m / c->temp_rate;
    int u, i;
    if (in_gap(s, t, t)) {
        return;
    }
    for (u = 0; u < c->n_units; u++) {
        sc_sim_unit_t *U = &s->unit[u];
        sc_sim_event_t ev;
        sc_sim_temp_t *r = &ev.temp;
        memset(&ev, 0, sizeof ev);
        ev.type = SC_SIM_EV_TEMP;
        ev.unit = u;
        unit_temp(s, u, &U->tcur, t, r->T, r->dTdt);
        for (i = 0; i < SC_SIM_N_TEMP; i++) {
            double v = r->T[i];
            int16_t cnt;
            if (!c->noise_free && c->temp_noise > 0.0) {
                v += c->temp_noise * sc_sim_rng_gauss(&U->rng_temp);
            }
            cnt = temp_counts(v, c->temp_lsb);
            if ((c->temp_dead_mask >> i) & 1u && t >= c->temp_dead_from) {
                cnt = 0;
                r->status |= (int32_t)(1 << i);
            }
            if (i < 3) {
                r->accel[i] = cnt;
            } else {
                r->gyro[i - 3] = cnt;
            }
        }
        r->utime = c->utime0 + (int64_t)floor((double)m * 1e6 / c->temp_rate + 0.5);
        r->unit_id = U->unit_id;
        r->seq = (int32_t)m;
        r->index = m;
        r->t = t;
        push_event(s, &ev);
    }
}

int sc_sim_next(sc_sim_t *s, sc_sim_event_t *ev)
{
    const int qn = (int)(sizeof s->queue / sizeof s->queue[0]);
    if (s == NULL || ev == NULL || !s->initialised) {
        return SC_E_ARG;
    }
    while (s->q_len == 0) {
        const int imu_left = s->k_next <= s->n_imu;
        const int temp_left = s->m_next <= s->n_temp;
        if (!imu_left && !temp_left) {
            return 0;
        }
        /* time order; IMU first at equal times (compare in exact integers:
         * k / fs <= m / ft  <=>  k ft <= m fs) */
        if (imu_left && (!temp_left || (double)s->k_next * s->cfg.temp_rate <=
                                           (double)s->m_next * s->cfg.sample_rate)) {
            imu_tick(s, s->k_next);
            s->k_next++;
        } else {
            temp_tick(s, s->m_next);
            s->m_next++;
        }
    }
    *ev = s->queue[s->q_head];
    s->q_head = (s->q_head + 1) % qn;
    s->q_len--;
    return 1;
}

/* covan_ref.c - the model-level reference (see covan_ref.h). Written from
 * MODEL.md only: nothing here calls lib/src/sc_model.c or the library's
 * state table; the simulator (tools/sim) supplies the trajectory. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "covan_ref.h"

#define NP COVAN_REF_NP
#define NMAX (3 + 2 + NP + 3)
#define MRAD 1e-3
#define MG 9.80665e-3
#define UGC 9.80665e-6
#define PPM 1e-6
#define DEGH 4.84813681109536e-6 /* rad/s per deg/h */
#define DEG_SQRTH 2.908882086657216e-4 /* rad/sqrt(s) per deg/sqrt(h) */

/* MODEL.md's parameters in its order, units and nominal a priori sigmas */
static const struct {
    const char *name, *unit;
    double si; /* SI per engineering unit */
    double s0[2];
} k_par[NP] = {
    {"acc.bias.x", "mg", MG, {1, 10}},          {"acc.bias.y", "mg", MG, {1, 10}},
    {"acc.bias.z", "mg", MG, {1, 10}},          {"acc.gamma.xx", "ppm", PPM, {300, 3000}},
    {"acc.gamma.yx", "ppm", PPM, {300, 3000}},  {"acc.gamma.yy", "ppm", PPM, {300, 3000}},
    {"acc.gamma.zx", "ppm", PPM, {300, 3000}},  {"acc.gamma.zy", "ppm", PPM, {300, 3000}},
    {"acc.gamma.zz", "ppm", PPM, {300, 3000}},  {"gyro.bias.x", "deg/h", DEGH, {1, 50}},
    {"gyro.bias.y", "deg/h", DEGH, {1, 50}},    {"gyro.bias.z", "deg/h", DEGH, {1, 50}},
    {"gyro.theta.xx", "ppm", PPM, {300, 3000}}, {"gyro.theta.xy", "ppm", PPM, {300, 3000}},
    {"gyro.theta.xz", "ppm", PPM, {300, 3000}}, {"gyro.theta.yx", "ppm", PPM, {300, 3000}},
    {"gyro.theta.yy", "ppm", PPM, {300, 3000}}, {"gyro.theta.yz", "ppm", PPM, {300, 3000}},
    {"gyro.theta.zx", "ppm", PPM, {300, 3000}}, {"gyro.theta.zy", "ppm", PPM, {300, 3000}},
    {"gyro.theta.zz", "ppm", PPM, {300, 3000}}, {"acc.bias_tc.x", "ug/C", UGC, {20, 100}},
    {"acc.bias_tc.y", "ug/C", UGC, {20, 100}},  {"acc.bias_tc.z", "ug/C", UGC, {20, 100}},
    {"acc.scale_tc.x", "ppm/C", PPM, {20, 100}}, {"acc.scale_tc.y", "ppm/C", PPM, {20, 100}},
    {"acc.scale_tc.z", "ppm/C", PPM, {20, 100}}, {"gyro.bias_tc.x", "deg/h/C", DEGH, {0.1, 1}},
    {"gyro.bias_tc.y", "deg/h/C", DEGH, {0.1, 1}}, {"gyro.bias_tc.z", "deg/h/C", DEGH, {0.1, 1}},
    {"gyro.scale_tc.x", "ppm/C", PPM, {10, 100}}, {"gyro.scale_tc.y", "ppm/C", PPM, {10, 100}},
    {"gyro.scale_tc.z", "ppm/C", PPM, {10, 100}},
    {"gyro.bias_tdot.x", "deg/h/(C/s)", DEGH, {30, 30}},
    {"gyro.bias_tdot.y", "deg/h/(C/s)", DEGH, {30, 30}},
    {"gyro.bias_tdot.z", "deg/h/(C/s)", DEGH, {30, 30}},
};
/* parameter offsets in MODEL.md's order */
enum { P_AB = 0, P_AG = 3, P_GB = 9, P_GT = 12, P_ABT = 21, P_AST = 24, P_GBT = 27,
       P_GST = 30, P_GBD = 33 };
static const int k_gam_row[6] = {0, 1, 1, 2, 2, 2}, k_gam_col[6] = {0, 0, 1, 0, 1, 2};
/* MODEL.md's noise densities (nominal grades) */
static const double k_arw[2] = {0.005 * DEG_SQRTH, 0.15 * DEG_SQRTH};  /* rad/sqrt(s) */
static const double k_vrw[2] = {20.0 * UGC, 60.0 * UGC};            /* m/s^2/sqrt(Hz) */

const char *covan_ref_name(int k) { return (unsigned)k < NP ? k_par[k].name : "?"; }
const char *covan_ref_unit(int k) { return (unsigned)k < NP ? k_par[k].unit : "?"; }
double covan_ref_sigma0(int k, sc_grade_t g)
{
    return (unsigned)k < NP && (unsigned)g < 2u ? k_par[k].s0[g] : -1.0;
}

void covan_ref_opts_default(covan_ref_opts_t *r)
{
    memset(r, 0, sizeof *r);
    r->t_start = -1.0;
    r->n_meas = 3;
    r->xbar = 1;
    r->r_scale = 1.0;
}

void covan_ref_out_free(covan_ref_out_t *out)
{
    free(out->t);
    free(out->sigma);
    memset(out, 0, sizeof *out);
}

/* the state layout of one run */
typedef struct {
    int n, iE, iP, iB, ne;
} layout_t;

/* ring of temperature messages (true T and dT/dt) for the delayed rate */
#define RING 512
typedef struct {
    int n, head;
    double t[RING], T[RING][6], D[RING][6];
} tring_t;

static void ring_push(tring_t *r, double t, const double T[6], const double D[6])
{
    r->head = (r->head + 1) % RING;
    r->t[r->head] = t;
    memcpy(r->T[r->head], T, sizeof r->T[0]);
    memcpy(r->D[r->head], D, sizeof r->D[0]);
    if (r->n < RING) {
        r->n++;
    }
}

/* T and dT/dt at time t (T extrapolated linearly from the last message at or
 * before t; dT/dt linearly interpolated between messages) */
static void ring_at(const tring_t *r, double t, double T[6], double D[6])
{
    int k = r->head, m = 0, i;
    if (r->n == 0) {
        memset(T, 0, 6 * sizeof T[0]);
        memset(D, 0, 6 * sizeof D[0]);
        return;
    }
    while (m + 1 < r->n && r->t[k] > t) {
        k = (k + RING - 1) % RING;
        m++;
    }
    for (i = 0; i < 6; i++) {
        T[i] = r->T[k][i] + r->D[k][i] * (t - r->t[k]);
        D[i] = r->D[k][i];
    }
    if (m > 0 && r->t[k] <= t) {
        const int k1 = (k + 1) % RING;
        const double w = (t - r->t[k]) / (r->t[k1] - r->t[k]);
        for (i = 0; i < 6; i++) {
            D[i] = (1.0 - w) * r->D[k][i] + w * r->D[k1][i];
        }
    }
}

/* Joseph-form scalar update, evaluated as the two rank-one products it is:
 * A = (I - K h) P = P - K (P h)^T, P' = A (I - K h)^T + r K K^T
 *   = A - (A h) K^T + r K K^T; O(n^2), symmetrised. */
static void joseph(int n, double *P, const double *h, double r, double *ph, double *ah,
                   double *K)
{
    double s = r;
    int i, j;
    for (i = 0; i < n; i++) {
        double a = 0.0;
        for (j = 0; j < n; j++) {
            a += P[i * n + j] * h[j];
        }
        ph[i] = a;
    }
    for (i = 0; i < n; i++) {
        s += h[i] * ph[i];
    }
    for (i = 0; i < n; i++) {
        K[i] = ph[i] / s;
    }
    for (i = 0; i < n; i++) {
        for (j = 0; j < n; j++) {
            P[i * n + j] -= K[i] * ph[j];
        }
    }
    for (i = 0; i < n; i++) {
        double a = 0.0;
        for (j = 0; j < n; j++) {
            a += P[i * n + j] * h[j];
        }
        ah[i] = a;
    }
    for (i = 0; i < n; i++) {
        for (j = 0; j < n; j++) {
            P[i * n + j] += -ah[i] * K[j] + r * K[i] * K[j];
        }
    }
    for (i = 0; i < n; i++) {
        for (j = 0; j < i; j++) {
            const double m = 0.5 * (P[i * n + j] + P[j * n + i]);
            P[i * n + j] = P[j * n + i] = m;
        }
    }
}

/* P <- Phi P Phi^T + Qe, Phi the identity but for rows S = {0,1,2, iB..iB+2},
 * which are R[6][n]; Qe (6 x 6) on S x S. */
static void time_update(const layout_t *L, double *P, double R[6][NMAX], double Qe[6][6],
                        double *M)
{
    const int n = L->n;
    int S[6], s, i, j, k;
    for (s = 0; s < 3; s++) {
        S[s] = s;
        S[3 + s] = L->iB + s;
    }
    memcpy(M, P, sizeof(double) * (size_t)(n * n));
    for (s = 0; s < 6; s++) {
        for (j = 0; j < n; j++) {
            double a = 0.0;
            for (k = 0; k < n; k++) {
                a += R[s][k] * P[k * n + j];
            }
            M[S[s] * n + j] = a;
        }
    }
    memcpy(P, M, sizeof(double) * (size_t)(n * n));
    for (i = 0; i < n; i++) {
        for (s = 0; s < 6; s++) {
            double a = 0.0;
            for (k = 0; k < n; k++) {
                a += M[i * n + k] * R[s][k];
            }
            P[i * n + S[s]] = a;
        }
    }
    for (s = 0; s < 6; s++) {
        for (i = 0; i < 6; i++) {
            P[S[s] * n + S[i]] += Qe[s][i];
        }
    }
    for (i = 0; i < n; i++) {
        for (j = 0; j < i; j++) {
            const double m = 0.5 * (P[i * n + j] + P[j * n + i]);
            P[i * n + j] = P[j * n + i] = m;
        }
    }
}

static void record(covan_ref_out_t *out, const layout_t *L, const double *P, double t)
{
    int k;
    if (out->n == out->cap) {
        const int cap = out->cap ? 2 * out->cap : 512;
        double *nt = realloc(out->t, sizeof(double) * (size_t)cap);
        double *ns;
        if (nt == NULL) {
            return;
        }
        out->t = nt;
        ns = realloc(out->sigma, sizeof(double) * (size_t)cap * NP);
        if (ns == NULL) {
            return;
        }
        out->sigma = ns;
        out->cap = cap;
    }
    out->t[out->n] = t;
    for (k = 0; k < NP; k++) {
        const double v = P[(L->iP + k) * L->n + L->iP + k];
        out->sigma[out->n * NP + k] = v > 0.0 ? sqrt(v) : -1.0;
    }
    out->n++;
}

int covan_ref_run(const covan_opts_t *o, const covan_ref_opts_t *ro, covan_ref_out_t *out)
{
    sc_sim_config_t *scfg = malloc(sizeof *scfg);
    sc_sim_t *sim = malloc(sizeof *sim);
    tring_t *ring = calloc(1, sizeof *ring);
    double *P = NULL, *M = NULL;
    double R[6][NMAX], Qe[6][6], Hs[3][NMAX];
    double ph[NMAX], ah[NMAX], K[NMAX], h[NMAX];
    double C0[9], u[3], g, t_ref, arw, vrw, lsb_dv, T_int = 0.0, next_rec, t = 0.0;
    double t_start, period, rs;
    sc_config_t cc;
    sc_sim_event_t ev;
    layout_t L;
    struct timespec w0, w1;
    int grade, have_C0 = 0, mag_done = 0, n_in = 0, n_per, rc, i, j, k, s;
    memset(out, 0, sizeof *out);
    if (scfg == NULL || sim == NULL || ring == NULL || covan_configure(o, scfg, &cc) != 0
        || sc_sim_init(sim, scfg) != SC_OK) {
        free(scfg);
        free(sim);
        free(ring);
        return -1;
    }
    /* the dense reference has the nav and mems grades' tables only */
    if (o->grade != SC_GRADE_NAV && o->grade != SC_GRADE_MEMS) {
        free(scfg);
        free(sim);
        free(ring);
        return -1;
    }
    grade = o->grade == SC_GRADE_MEMS ? 1 : 0;
    L.ne = ro->earth_states ? 2 : 0;
    L.iE = 3;
    L.iP = 3 + L.ne;
    L.iB = L.iP + NP;
    L.n = L.iB + 3;
    P = calloc((size_t)(L.n * L.n), sizeof *P);
    M = calloc((size_t)(L.n * L.n), sizeof *M);
    if (P == NULL || M == NULL) {
        free(P);
        free(M);
        free(scfg);
        free(sim);
        free(ring);
        return -1;
    }
    g = scfg->gravity;
    t_ref = scfg->t_ref;
    u[0] = 0.0;
    u[1] = scfg->earth_rate * cos(scfg->latitude);
    u[2] = scfg->earth_rate * sin(scfg->latitude);
    arw = k_arw[grade];
    vrw = k_vrw[grade];
    lsb_dv = scfg->dv_lsb;
    t_start = ro->t_start >= 0.0 ? ro->t_start : 10.0;
    period = ro->period_s > 0.0 ? ro->period_s : 0.1;
    rs = ro->r_scale > 0.0 ? ro->r_scale : 1.0;
    n_per = (int)floor(period * scfg->sample_rate + 0.5);
    if (n_per < 1) {
        n_per = 1;
    }
    /* a priori */
    {
        const double st = ro->sigma_tilt_mrad > 0.0 ? ro->sigma_tilt_mrad : (grade ? 30.0 : 5.0);
        double sa;
        if (ro->earth_states) {
            sa = ro->sigma_az_earth_mrad > 0.0 ? ro->sigma_az_earth_mrad : 0.01;
        } else {
            sa = ro->sigma_az_mrad > 0.0 ? ro->sigma_az_mrad : (grade ? 1000.0 : 100.0);
        }
        P[0] = P[L.n + 1] = st * st;
        P[2 * L.n + 2] = sa * sa;
        for (i = 0; i < L.ne; i++) {
            const double se = ro->sigma_earth_degh > 0.0 ? ro->sigma_earth_degh : 6.0;
            P[(L.iE + i) * L.n + L.iE + i] = se * se;
        }
        for (k = 0; k < NP; k++) {
            out->sigma0[k] = k_par[k].s0[grade];
            P[(L.iP + k) * L.n + L.iP + k] = out->sigma0[k] * out->sigma0[k];
        }
    }
    memset(R, 0, sizeof R);
    memset(Qe, 0, sizeof Qe);
    memset(Hs, 0, sizeof Hs);
    for (i = 0; i < 3; i++) {
        R[i][i] = 1.0;
    }
    next_rec = t_start;
    clock_gettime(CLOCK_MONOTONIC, &w0);
    while ((rc = sc_sim_next(sim, &ev)) == 1) {
        double Cm[9], Tm[6], Dm[6], Dd[6], A[9], hh, dummy[6];
        const double *dth, *dv;
        if (ev.type != SC_SIM_EV_IMU) {
            ring_push(ring, ev.temp.t, ev.temp.T, ev.temp.dTdt);
            continue;
        }
        t = ev.imu.t;
        if (o->duration > 0.0 && t > o->duration) {
            break;
        }
        if (!have_C0 || t - ev.imu.dt < t_start) {
            memcpy(C0, ev.imu.C, sizeof C0);
            have_C0 = 1;
            continue;
        }
        hh = ev.imu.dt;
        dth = ev.imu.dtheta_true;
        dv = ev.imu.dv_true;
        for (i = 0; i < 9; i++) {
            Cm[i] = 0.5 * (C0[i] + ev.imu.C[i]);
        }
        memcpy(C0, ev.imu.C, sizeof C0);
        ring_at(ring, t - 0.5 * hh, Tm, Dm);
        if (ro->tdot_delay_s > 0.0) {
            ring_at(ring, t - 0.5 * hh - ro->tdot_delay_s, dummy, Dd);
            memcpy(Dm, Dd, sizeof Dm);
        }
        /* A = I - hh [u x] */
        A[0] = 1.0;            A[1] = hh * u[2];      A[2] = -hh * u[1];
        A[3] = -hh * u[2];     A[4] = 1.0;            A[5] = hh * u[0];
        A[6] = hh * u[1];      A[7] = -hh * u[0];     A[8] = 1.0;
        {
            /* B: what this sample adds to x (mrad) per unit of each state */
            double B[3][NMAX], xo[3][NMAX];
            const double f = 1.0 / MRAD;
            memset(B, 0, sizeof B);
            for (i = 0; i < 3; i++) { /* instrument axis i: column i of C */
                const double dTg = Tm[3 + i] - t_ref;
                for (s = 0; s < 3; s++) {
                    const double c = Cm[s * 3 + i] * f;
                    B[s][L.iP + P_GB + i] = c * hh * DEGH;
                    for (j = 0; j < 3; j++) {
                        B[s][L.iP + P_GT + 3 * i + j] = c * dth[j] * PPM;
                    }
                    B[s][L.iP + P_GBT + i] = c * dTg * hh * DEGH;
                    B[s][L.iP + P_GST + i] = c * dTg * dth[i] * PPM;
                    B[s][L.iP + P_GBD + i] = c * Dm[3 + i] * hh * DEGH;
                }
            }
            for (i = 0; i < L.ne; i++) {
                B[i][L.iE + i] = hh * DEGH * f;
            }
            /* the interval's measurement sums (mg per unit), before 1/T */
            for (i = 0; i < 3; i++) {
                const double dTa = Tm[i] - t_ref;
                for (s = 0; s < 3; s++) {
                    const double c = Cm[s * 3 + i] / MG;
                    Hs[s][L.iP + P_AB + i] += c * hh * MG;
                    Hs[s][L.iP + P_ABT + i] += c * dTa * hh * UGC;
                    Hs[s][L.iP + P_AST + i] += c * dTa * dv[i] * PPM;
                }
            }
            for (k = 0; k < 6; k++) {
                const int r = k_gam_row[k], cl = k_gam_col[k];
                for (s = 0; s < 3; s++) {
                    Hs[s][L.iP + P_AG + k] += Cm[s * 3 + r] / MG * dv[cl] * PPM;
                }
            }
            /* compose: x rows <- A x rows + B; xbar rows += hh/2T (old + new) */
            memcpy(xo, R, sizeof xo);
            for (s = 0; s < 3; s++) {
                for (k = 0; k < L.n; k++) {
                    R[s][k] = A[s * 3] * xo[0][k] + A[s * 3 + 1] * xo[1][k]
                              + A[s * 3 + 2] * xo[2][k] + B[s][k];
                }
            }
            {
                const double wgt = 0.5 * hh / period;
                double Lm[6][6], T1[6][6];
                int a, b, c;
                for (s = 0; s < 3; s++) {
                    for (k = 0; k < L.n; k++) {
                        R[3 + s][k] += wgt * (xo[s][k] + R[s][k]);
                    }
                }
                /* the noise of the interval: e = (e_x, e_xbar) */
                memset(Lm, 0, sizeof Lm);
                for (a = 0; a < 3; a++) {
                    for (b = 0; b < 3; b++) {
                        Lm[a][b] = A[a * 3 + b];
                        Lm[3 + a][b] = wgt * ((a == b ? 1.0 : 0.0) + A[a * 3 + b]);
                    }
                    Lm[3 + a][3 + a] = 1.0;
                }
                for (a = 0; a < 6; a++) {
                    for (b = 0; b < 6; b++) {
                        double v = 0.0;
                        for (c = 0; c < 6; c++) {
                            v += Lm[a][c] * Qe[c][b];
                        }
                        T1[a][b] = v;
                    }
                }
                for (a = 0; a < 6; a++) {
                    for (b = 0; b < 6; b++) {
                        double v = 0.0;
                        for (c = 0; c < 6; c++) {
                            v += T1[a][c] * Lm[b][c];
                        }
                        Qe[a][b] = v;
                    }
                }
                {
                    const double q = arw * arw * hh / (MRAD * MRAD);
                    for (a = 0; a < 3; a++) {
                        Qe[a][a] += q;
                        Qe[a][3 + a] += q * wgt;
                        Qe[3 + a][a] += q * wgt;
                        Qe[3 + a][3 + a] += q * wgt * wgt;
                    }
                }
            }
        }
        T_int += hh;
        if (++n_in < n_per) {
            continue;
        }
        /* end of a measurement interval */
        time_update(&L, P, R, Qe, M);
        {
            const double r = rs * (vrw * vrw / T_int + lsb_dv * lsb_dv / (6.0 * T_int * T_int))
                             / (MG * MG);
            const double gx = g * MRAD / MG;
            const int ix = ro->xbar ? L.iB : 0;
            for (s = 0; s < ro->n_meas && s < 3; s++) {
                for (k = 0; k < L.n; k++) {
                    h[k] = Hs[s][k] / T_int;
                }
                /* x x f_ref = (g x_N, -g x_E, 0) */
                if (s == 0) {
                    h[ix + 1] = gx;
                } else if (s == 1) {
                    h[ix + 0] = -gx;
                }
                joseph(L.n, P, h, r, ph, ah, K);
                out->n_updates++;
            }
        }
        if (L.ne == 2 && ro->earth_mag_t > 0.0 && t >= ro->earth_mag_t && !mag_done) {
            /* u_h + du_h has the known magnitude: linearised about the true
             * u_h = (0, Omega cos phi), the constraint is du_N = 0 */
            memset(h, 0, sizeof h);
            h[L.iE + 1] = 1.0;
            joseph(L.n, P, h, 1e-12, ph, ah, K);
            mag_done = 1;
        }
        /* next interval: x rows identity, xbar rows zero (reset), no noise */
        memset(R, 0, sizeof R);
        memset(Qe, 0, sizeof Qe);
        memset(Hs, 0, sizeof Hs);
        for (i = 0; i < 3; i++) {
            R[i][i] = 1.0;
        }
        /* xbar restarts: its rows and columns in P are those of the new
         * interval's integral, zero */
        for (i = 0; i < 3; i++) {
            for (k = 0; k < L.n; k++) {
                P[(L.iB + i) * L.n + k] = P[k * L.n + L.iB + i] = 0.0;
            }
        }
        n_in = 0;
        T_int = 0.0;
        if (t >= next_rec) {
            record(out, &L, P, t);
            next_rec += o->every_s > 0.0 ? o->every_s : 10.0;
        }
    }
    record(out, &L, P, t);
    clock_gettime(CLOCK_MONOTONIC, &w1);
    out->wall_s = (double)(w1.tv_sec - w0.tv_sec) + 1e-9 * (double)(w1.tv_nsec - w0.tv_nsec);
    for (k = 0; k < NP; k++) {
        out->final[k] = out->sigma[(out->n - 1) * NP + k];
    }
    free(P);
    free(M);
    free(scfg);
    free(sim);
    free(ring);
    return rc < 0 ? -1 : 0;
}

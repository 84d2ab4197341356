/*
 * sim_internal.h - helpers shared by the simulator's sources (not API).
 */
#ifndef SIM_INTERNAL_H
#define SIM_INTERNAL_H

#include "sc_sim.h"

/* A value with its first two time derivatives. */
typedef struct {
    double v, d, dd;
} sim_jet_t;

static inline sim_jet_t sim_jet(double v, double d, double dd)
{
    sim_jet_t j;
    j.v = v;
    j.d = d;
    j.dd = dd;
    return j;
}

static inline sim_jet_t sim_jet_add(sim_jet_t a, sim_jet_t b)
{
    return sim_jet(a.v + b.v, a.d + b.d, a.dd + b.dd);
}

static inline sim_jet_t sim_jet_scale(sim_jet_t a, double k)
{
    return sim_jet(k * a.v, k * a.d, k * a.dd);
}

static inline sim_jet_t sim_jet_mul(sim_jet_t a, sim_jet_t b)
{
    return sim_jet(a.v * b.v, a.d * b.v + a.v * b.d, a.dd * b.v + 2.0 * a.d * b.d + a.v * b.dd);
}

sim_jet_t sim_jet_sin(sim_jet_t a);

/* 3-vectors and flat row-major 3x3 matrices (double). */
void sim_cross(const double a[3], const double b[3], double out[3]);
double sim_dot(const double a[3], const double b[3]);
double sim_norm(const double a[3]);
void sim_normalize(double a[3]);
void sim_mat_mul(const double A[9], const double B[9], double out[9]);
void sim_mat_vec(const double A[9], const double x[3], double out[3]);
void sim_mat_tvec(const double A[9], const double x[3], double out[3]);
void sim_mat_transpose(const double A[9], double out[9]);
void sim_mat_identity(double A[9]);
/* Rotation by angle about unit axis a (Rodrigues). */
void sim_rot(const double a[3], double angle, double R[9]);

/* Kinematic chain: C = P * M with P = R_1(alpha_1) ... R_n(alpha_n), each
 * about an axis fixed in its parent. Accumulates the spatial (ENU) rate of
 * P and its derivative. */
typedef struct {
    double P[9];
    double ws[3];
    double wsdot[3];
} sim_chain_t;

void sim_chain_init(sim_chain_t *c);
void sim_chain_push(sim_chain_t *c, const double axis[3], sim_jet_t angle);

/* Table part of the kinematics at time t (common to all units). */
typedef struct {
    double t;
    int seg;            /* segment index, s->cfg.n_segs after the end */
    sim_chain_t ch;     /* wobble, axis 0, axis 1 */
    double angle[2], rate[2], accel[2];
} sim_kin_t;

void sim_table_kin(sc_sim_t *s, double t, sim_kin_t *k);
/* Unit part: C instrument -> ENU, spatial rate relative to the Earth and
 * its derivative (ENU), and the translational acceleration (ENU). */
void sim_unit_kin(const sc_sim_t *s, int unit, const sim_kin_t *k, double C[9],
                  double ws[3], double wsdot[3], double acc[3]);
/* The same with the translation of the unit (ENU: position from t = 0,
 * velocity, acceleration). */
void sim_unit_kin_full(const sc_sim_t *s, int unit, const sim_kin_t *k, double C[9],
                       double ws[3], double wsdot[3], double pos[3], double vel[3],
                       double acc[3]);
/* Nominal mounting k (instrument -> ENU, table at zero) for table basis tb. */
void sim_nominal_mount(const double tb[9], int k, double M[9]);
/* True f and absolute w (instrument) from the unit kinematics. */
void sim_unit_fw(const sc_sim_t *s, int unit, const double C[9], const double ws[3],
                 const double wsdot[3], const double acc[3], double f[3], double w[3],
                 double w_rel[3], double wdot_rel[3]);
/* Segment containing t (cursor in s), n_segs after the end. */
int sim_find_seg(sc_sim_t *s, double t);
/* Precompute the plan (segx, total); SC_E_ARG on a bad plan. */
sc_status_t sim_plan_prepare(sc_sim_t *s);

/* stream purposes */
enum {
    SIM_STREAM_TRUTH = 1, SIM_STREAM_MOUNT, SIM_STREAM_LEVER, SIM_STREAM_TUMBLE,
    SIM_STREAM_UNIT_TEMP, SIM_STREAM_IMU, SIM_STREAM_TEMP, SIM_STREAM_FAULT,
    SIM_STREAM_HAND
};

/* seeds of the per-purpose streams */
uint64_t sim_stream_seed(uint64_t seed, int unit, int purpose);

#endif /* SIM_INTERNAL_H */

/*
 * sim_math.c - double vector, matrix, rotation and jet helpers of the
 * simulator, and the kinematic chain (spatial rate and its derivative of a
 * product of rotations about fixed axes).
 */
#include <math.h>
#include "sim_internal.h"

sim_jet_t sim_jet_sin(sim_jet_t a)
{
    const double s = sin(a.v), c = cos(a.v);
    return sim_jet(s, c * a.d, c * a.dd - s * a.d * a.d);
}

void sim_cross(const double a[3], const double b[3], double out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

double sim_dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

double sim_norm(const double a[3])
{
    return sqrt(sim_dot(a, a));
}

void sim_normalize(double a[3])
{
    const double n = sim_norm(a);
    if (n > 0.0) {
        a[0] /= n;
        a[1] /= n;
        a[2] /= n;
    }
}

void sim_mat_mul(const double A[9], const double B[9], double out[9])
{
    int i, j;
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            out[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
        }
    }
}

void sim_mat_vec(const double A[9], const double x[3], double out[3])
{
    out[0] = A[0] * x[0] + A[1] * x[1] + A[2] * x[2];
    out[1] = A[3] * x[0] + A[4] * x[1] + A[5] * x[2];
    out[2] = A[6] * x[0] + A[7] * x[1] + A[8] * x[2];
}

void sim_mat_tvec(const double A[9], const double x[3], double out[3])
{
    out[0] = A[0] * x[0] + A[3] * x[1] + A[6] * x[2];
    out[1] = A[1] * x[0] + A[4] * x[1] + A[7] * x[2];
    out[2] = A[2] * x[0] + A[5] * x[1] + A[8] * x[2];
}

void sim_mat_transpose(const double A[9], double out[9])
{
    int i, j;
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            out[3 * j + i] = A[3 * i + j];
        }
    }
}

void sim_mat_identity(double A[9])
{
    int i;
    for (i = 0; i < 9; i++) {
        A[i] = (i % 4 == 0) ? 1.0 : 0.0;
    }
}

void sim_rot(const double a[3], double angle, double R[9])
{
    const double c = cos(angle), s = sin(angle), k = 1.0 - c;
    R[0] = c + k * a[0] * a[0];
    R[1] = k * a[0] * a[1] - s * a[2];
    R[2] = k * a[0] * a[2] + s * a[1];
    R[3] = k * a[1] * a[0] + s * a[2];
    R[4] = c + k * a[1] * a[1];
    R[5] = k * a[1] * a[2] - s * a[0];
    R[6] = k * a[2] * a[0] - s * a[1];
    R[7] = k * a[2] * a[1] + s * a[0];
    R[8] = c + k * a[2] * a[2];
}

void sc_sim_rotvec_to_dcm(const double phi[3], double C[9])
{
    const double n = sim_norm(phi);
    double a[3];
    if (n < 1e-300) {
        sim_mat_identity(C);
        return;
    }
    a[0] = phi[0] / n;
    a[1] = phi[1] / n;
    a[2] = phi[2] / n;
    sim_rot(a, n, C);
}

void sc_sim_dcm_to_quat(const double C[9], double q[4])
{
    /* Shepperd: pivot on the largest of w^2, x^2, y^2, z^2 */
    const double tr = C[0] + C[4] + C[8];
    double n;
    int i;
    if (tr >= C[0] && tr >= C[4] && tr >= C[8]) {
        const double w = 0.5 * sqrt(1.0 + tr);
        q[0] = w;
        q[1] = (C[7] - C[5]) / (4.0 * w);
        q[2] = (C[2] - C[6]) / (4.0 * w);
        q[3] = (C[3] - C[1]) / (4.0 * w);
    } else if (C[0] >= C[4] && C[0] >= C[8]) {
        const double x = 0.5 * sqrt(1.0 + C[0] - C[4] - C[8]);
        q[0] = (C[7] - C[5]) / (4.0 * x);
        q[1] = x;
        q[2] = (C[1] + C[3]) / (4.0 * x);
        q[3] = (C[2] + C[6]) / (4.0 * x);
    } else if (C[4] >= C[8]) {
        const double y = 0.5 * sqrt(1.0 - C[0] + C[4] - C[8]);
        q[0] = (C[2] - C[6]) / (4.0 * y);
        q[1] = (C[1] + C[3]) / (4.0 * y);
        q[2] = y;
        q[3] = (C[5] + C[7]) / (4.0 * y);
    } else {
        const double z = 0.5 * sqrt(1.0 - C[0] - C[4] + C[8]);
        q[0] = (C[3] - C[1]) / (4.0 * z);
        q[1] = (C[2] + C[6]) / (4.0 * z);
        q[2] = (C[5] + C[7]) / (4.0 * z);
        q[3] = z;
    }
    if (q[0] < 0.0) {
        for (i = 0; i < 4; i++) {
            q[i] = -q[i];
        }
    }
    n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (i = 0; i < 4; i++) {
        q[i] /= n;
    }
}

void sc_sim_quat_to_dcm(const double q[4], double C[9])
{
    const double w = q[0], x = q[1], y = q[2], z = q[3];
    C[0] = 1.0 - 2.0 * (y * y + z * z);
    C[1] = 2.0 * (x * y - w * z);
    C[2] = 2.0 * (x * z + w * y);
    C[3] = 2.0 * (x * y + w * z);
    C[4] = 1.0 - 2.0 * (x * x + z * z);
    C[5] = 2.0 * (y * z - w * x);
    C[6] = 2.0 * (x * z - w * y);
    C[7] = 2.0 * (y * z + w * x);
    C[8] = 1.0 - 2.0 * (x * x + y * y);
}

void sc_sim_dcm_to_rotvec(const double C[9], double phi[3])
{
    double q[4], s, ang;
    sc_sim_dcm_to_quat(C, q);
    s = sqrt(q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (s < 1e-300) {
        phi[0] = phi[1] = phi[2] = 0.0;
        return;
    }
    ang = 2.0 * atan2(s, q[0]);
    phi[0] = q[1] / s * ang;
    phi[1] = q[2] / s * ang;
    phi[2] = q[3] / s * ang;
}

void sim_chain_init(sim_chain_t *c)
{
    sim_mat_identity(c->P);
    c->ws[0] = c->ws[1] = c->ws[2] = 0.0;
    c->wsdot[0] = c->wsdot[1] = c->wsdot[2] = 0.0;
}

/* P <- P R(axis, alpha). With a = P axis (the axis in ENU):
 *   ws    <- ws + alpha' a
 *   wsdot <- wsdot + alpha'' a + ws_old x (alpha' a)   (d/dt a = ws_old x a) */
void sim_chain_push(sim_chain_t *c, const double axis[3], sim_jet_t angle)
{
    double a[3], wa[3], cr[3], R[9], P2[9];
    int i;
    if (angle.v == 0.0 && angle.d == 0.0 && angle.dd == 0.0) {
        return;
    }
    sim_mat_vec(c->P, axis, a);
    for (i = 0; i < 3; i++) {
        wa[i] = angle.d * a[i];
    }
    sim_cross(c->ws, wa, cr);
    for (i = 0; i < 3; i++) {
        c->wsdot[i] += angle.dd * a[i] + cr[i];
        c->ws[i] += wa[i];
    }
    sim_rot(axis, angle.v, R);
    sim_mat_mul(c->P, R, P2);
    for (i = 0; i < 9; i++) {
        c->P[i] = P2[i];
    }
}

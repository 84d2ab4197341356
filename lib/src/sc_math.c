/* sc_math.c - small fixed-size vector, matrix and quaternion helpers. */
#include "sc_math.h"
#include "sc_attr.h"

SC_COLD const char *sc_status_str(sc_status_t s)
{
    switch (s) {
    case SC_OK: return "SC_OK";
    case SC_E_ARG: return "SC_E_ARG";
    case SC_E_DIM: return "SC_E_DIM";
    case SC_E_NOT_POSDEF: return "SC_E_NOT_POSDEF";
    case SC_E_NAN: return "SC_E_NAN";
    case SC_E_STATE: return "SC_E_STATE";
    case SC_E_REJECTED: return "SC_E_REJECTED";
    case SC_E_FORMAT: return "SC_E_FORMAT";
    case SC_E_CRC: return "SC_E_CRC";
    case SC_E_IO: return "SC_E_IO";
    default: return "SC_E_UNKNOWN";
    }
}

void sc_vec3_cross(const sc_real_t a[3], const sc_real_t b[3], sc_real_t out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

sc_real_t sc_vec3_dot(const sc_real_t a[3], const sc_real_t b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

SC_SMALL sc_real_t sc_vec3_norm(const sc_real_t a[3])
{
    return sc_sqrt(sc_vec3_dot(a, a));
}

void sc_mat3_mul_vec(const sc_real_t A[9], const sc_real_t x[3], sc_real_t out[3])
{
    int i;
    for (i = 0; i < 3; i++) {
        out[i] = A[3 * i + 0] * x[0] + A[3 * i + 1] * x[1] + A[3 * i + 2] * x[2];
    }
}


SC_SMALL void sc_mat3_mul(const sc_real_t A[9], const sc_real_t B[9], sc_real_t out[9])
{
    int i, j;
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            out[3 * i + j] = A[3 * i + 0] * B[0 + j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
        }
    }
}

void sc_mat3_skew(const sc_real_t a[3], sc_real_t out[9])
{
    out[0] = SC_R(0.0); out[1] = -a[2];      out[2] = a[1];
    out[3] = a[2];      out[4] = SC_R(0.0);  out[5] = -a[0];
    out[6] = -a[1];     out[7] = a[0];       out[8] = SC_R(0.0);
}

SC_SMALL void sc_quat_mul(const sc_real_t p[4], const sc_real_t q[4], sc_real_t out[4])
{
    out[0] = p[0] * q[0] - p[1] * q[1] - p[2] * q[2] - p[3] * q[3];
    out[1] = p[0] * q[1] + p[1] * q[0] + p[2] * q[3] - p[3] * q[2];
    out[2] = p[0] * q[2] - p[1] * q[3] + p[2] * q[0] + p[3] * q[1];
    out[3] = p[0] * q[3] + p[1] * q[2] - p[2] * q[1] + p[3] * q[0];
}

SC_SMALL sc_status_t sc_quat_normalize(sc_real_t q[4])
{
    sc_real_t n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    sc_real_t inv;
    int i;
    if (!sc_isfinite(n2) || !(n2 > SC_R(0.0))) {
        return SC_E_NAN;
    }
    inv = SC_R(1.0) / sc_sqrt(n2);
    for (i = 0; i < 4; i++) {
        q[i] *= inv;
    }
    return SC_OK;
}

SC_SMALL void sc_quat_to_dcm(const sc_real_t q[4], sc_real_t C[9])
{
    const sc_real_t w = q[0], x = q[1], y = q[2], z = q[3];
    C[0] = w * w + x * x - y * y - z * z;
    C[1] = SC_R(2.0) * (x * y - w * z);
    C[2] = SC_R(2.0) * (x * z + w * y);
    C[3] = SC_R(2.0) * (x * y + w * z);
    C[4] = w * w - x * x + y * y - z * z;
    C[5] = SC_R(2.0) * (y * z - w * x);
    C[6] = SC_R(2.0) * (x * z - w * y);
    C[7] = SC_R(2.0) * (y * z + w * x);
    C[8] = w * w - x * x - y * y + z * z;
}

SC_COLD void sc_quat_from_rotvec(const sc_real_t phi[3], sc_real_t q[4])
{
    sc_real_t a2 = sc_vec3_dot(phi, phi);
    sc_real_t a = sc_sqrt(a2);
    sc_real_t c, s; /* s = sin(a/2)/a */
    if (a < SC_R(1e-3)) {
        /* Taylor series, error below 1e-16 relative for a < 1e-3 */
        c = SC_R(1.0) - a2 / SC_R(8.0) + a2 * a2 / SC_R(384.0);
        s = SC_R(0.5) - a2 / SC_R(48.0) + a2 * a2 / SC_R(3840.0);
    } else {
        c = sc_cos(SC_R(0.5) * a);
        s = sc_sin(SC_R(0.5) * a) / a;
    }
    q[0] = c;
    q[1] = s * phi[0];
    q[2] = s * phi[1];
    q[3] = s * phi[2];
}

void sc_quat_rotate(const sc_real_t q[4], const sc_real_t v[3], sc_real_t out[3])
{
    sc_real_t C[9];
    sc_quat_to_dcm(q, C);
    sc_mat3_mul_vec(C, v, out);
}

SC_COLD sc_status_t sc_quat_from_dcm(const sc_real_t C[9], sc_real_t q[4])
{
    const sc_real_t tr = C[0] + C[4] + C[8];
    sc_real_t s;
    int i;
    for (i = 0; i < 9; i++) {
        if (!sc_isfinite(C[i])) {
            return SC_E_NAN;
        }
    }
    /* Shepperd: divide by the largest of 4 q_k^2 (k = 0: 1 + tr, else
     * 1 + C_kk - the other two diagonal terms); the other components from
     * the off-diagonal terms 4 q_k q_j of pair (k, j): C[ia] -+ C[ib] */
    {
        static const uint8_t ia[6] = {7, 2, 3, 1, 2, 5}, ib[6] = {5, 6, 1, 3, 6, 7};
        int k = 0;
        if (!(tr >= C[0] && tr >= C[4] && tr >= C[8])) {
            k = C[0] >= C[4] && C[0] >= C[8] ? 1 : C[4] >= C[8] ? 2 : 3;
        }
        s = k == 0 ? SC_R(1.0) + tr
                   : SC_R(1.0) + C[4 * (k - 1)] - C[k == 1 ? 4 : 0] - C[k == 3 ? 4 : 8];
        s = sc_sqrt(s) * SC_R(2.0);
        for (i = 0; i < 4; i++) {
            const int a = i < k ? i : k, b = i < k ? k : i, p = a == 0 ? b - 1 : a + b;
            q[i] = i == k ? SC_R(0.25) * s
                          : (p < 3 ? C[ia[p]] - C[ib[p]] : C[ia[p]] + C[ib[p]]) / s;
        }
    }
    if (q[0] < SC_R(0.0)) {
        for (i = 0; i < 4; i++) {
            q[i] = -q[i];
        }
    }
    return sc_quat_normalize(q);
}

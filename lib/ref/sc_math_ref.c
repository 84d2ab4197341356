/* sc_math_ref.c - small-matrix helpers only the tests use (host library
 * and test images; not in the firmware library). */
#include "sc_math.h"

void sc_mat3_tmul_vec(const sc_real_t A[9], const sc_real_t x[3], sc_real_t out[3])
{
    int i;
    for (i = 0; i < 3; i++) {
        out[i] = A[0 + i] * x[0] + A[3 + i] * x[1] + A[6 + i] * x[2];
    }
}

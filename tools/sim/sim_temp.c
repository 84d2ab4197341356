/*
 * sim_temp.c - temperature profiles of the six sensors (accel x, y, z, gyro
 * x, y, z), each with its exact time derivative:
 *   constant; self-heating (several exponentials, per-sensor gain, lag and
 *   delay: the lag makes dT/dt start from 0); chamber (piecewise-linear air
 *   temperature followed through a first-order lag, solved exactly piece by
 *   piece); the degenerate single exponential and ramp; a user table
 *   interpolated by monotone cubic Hermite (PCHIP), C1, whose derivative is
 *   the interpolant's.
 */
#include <math.h>
#include <string.h>
#include "sim_internal.h"

void sc_sim_temp_constant(sc_sim_temp_cfg_t *t, double t0)
{
    memset(t, 0, sizeof *t);
    t->kind = SC_SIM_TEMP_CONSTANT;
    t->t0 = t0;
}

void sc_sim_temp_self_heating(sc_sim_temp_cfg_t *t)
{
    static const double gain[6] = {1.00, 0.96, 1.04, 1.08, 0.94, 1.02};
    static const double lag[6] = {30.0, 45.0, 60.0, 20.0, 35.0, 50.0};
    static const double delay[6] = {0.0, 5.0, 10.0, 0.0, 3.0, 8.0};
    static const double off[6] = {0.0, 0.15, -0.10, 0.30, 0.20, -0.05};
    memset(t, 0, sizeof *t);
    t->kind = SC_SIM_TEMP_SELF_HEATING;
    t->t0 = 22.0;
    t->n_exp = 3;
    t->amp[0] = 2.5;
    t->tau[0] = 200.0;
    t->amp[1] = 5.0;
    t->tau[1] = 900.0;
    t->amp[2] = 6.0;
    t->tau[2] = 3000.0;
    memcpy(t->gain, gain, sizeof gain);
    memcpy(t->lag, lag, sizeof lag);
    memcpy(t->delay, delay, sizeof delay);
    memcpy(t->offset, off, sizeof off);
}

void sc_sim_temp_chamber(sc_sim_temp_cfg_t *t)
{
    static const double lag[6] = {150.0, 180.0, 210.0, 120.0, 160.0, 240.0};
    static const double off[6] = {0.0, 0.05, -0.05, 0.10, 0.08, -0.03};
    memset(t, 0, sizeof *t);
    t->kind = SC_SIM_TEMP_CHAMBER;
    t->t0 = 25.0;
    t->air_lo = 15.0;
    t->air_hi = 35.0;
    t->up_rate = 0.02;
    t->down_rate = 0.02;
    memcpy(t->chamber_lag, lag, sizeof lag);
    memcpy(t->offset, off, sizeof off);
}

void sc_sim_temp_single_exp(sc_sim_temp_cfg_t *t)
{
    memset(t, 0, sizeof *t);
    t->kind = SC_SIM_TEMP_SINGLE_EXP;
    t->t0 = 22.0;
    t->exp_amp = 10.0;
    t->exp_tau = 600.0;
}

void sc_sim_temp_ramp(sc_sim_temp_cfg_t *t, double rate)
{
    memset(t, 0, sizeof *t);
    t->kind = SC_SIM_TEMP_RAMP;
    t->t0 = 20.0;
    t->ramp_rate = rate;
}

sc_status_t sc_sim_temp_table(sc_sim_temp_cfg_t *t, int n, const double *time,
                              const double (*temps)[SC_SIM_N_TEMP])
{
    int k;
    if (t == NULL || time == NULL || temps == NULL || n < 2) {
        return SC_E_ARG;
    }
    for (k = 1; k < n; k++) {
        if (!(time[k] > time[k - 1])) {
            return SC_E_ARG;
        }
    }
    memset(t, 0, sizeof *t);
    t->kind = SC_SIM_TEMP_TABLE;
    t->table_n = n;
    t->table_t = time;
    t->table_T = temps;
    t->t0 = temps[0][0];
    return SC_OK;
}

/* Unit step of an exponential approach (1 - e^-t/tau) seen through a
 * first-order lag: value and derivative, t > 0. */
static void lagged_exp(double t, double tau, double lag, double *y, double *yd)
{
    const double et = exp(-t / tau);
    if (lag <= 0.0) {
        *y = 1.0 - et;
        *yd = et / tau;
    } else if (fabs(tau - lag) < 1e-9 * tau) {
        *y = 1.0 - (1.0 + t / tau) * et;
        *yd = t / (tau * tau) * et;
    } else {
        const double el = exp(-t / lag);
        *y = 1.0 - (tau * et - lag * el) / (tau - lag);
        *yd = (et - el) / (tau - lag);
    }
}

static void chamber_reset(const sc_sim_temp_cfg_t *t, sc_sim_temp_cursor_t *c)
{
    int i;
    c->k = 0;
    c->tk = 0.0;
    c->ak = t->t0;
    c->bk = (t->t0 < t->air_hi) ? t->up_rate : -t->down_rate;
    for (i = 0; i < SC_SIM_N_TEMP; i++) {
        c->yk[i] = t->t0;
    }
}

/* lag solution on a piece: air = a + b s, y(0) = y0 */
static void chamber_piece(double a, double b, double y0, double lag, double s, double *y,
                          double *yd)
{
    if (lag <= 0.0) {
        *y = a + b * s;
        *yd = b;
    } else {
        const double e = exp(-s / lag);
        const double c = y0 - a + b * lag;
        *y = a + b * (s - lag) + c * e;
        *yd = b - c * e / lag;
    }
}

static void chamber_eval(const sc_sim_temp_cfg_t *t, sc_sim_temp_cursor_t *c, double time,
                         double T[SC_SIM_N_TEMP], double dT[SC_SIM_N_TEMP])
{
    int i;
    if (time < c->tk || c->bk == 0.0) {
        chamber_reset(t, c);
    }
    for (;;) {
        const double target = (c->bk > 0.0) ? t->air_hi : t->air_lo;
        const double te = c->tk + (target - c->ak) / c->bk;
        double yd;
        if (time < te) {
            break;
        }
        for (i = 0; i < SC_SIM_N_TEMP; i++) {
            chamber_piece(c->ak, c->bk, c->yk[i], t->chamber_lag[i], te - c->tk, &c->yk[i], &yd);
        }
        c->tk = te;
        c->ak = target;
        c->bk = (c->bk > 0.0) ? -t->down_rate : t->up_rate;
        c->k++;
    }
    for (i = 0; i < SC_SIM_N_TEMP; i++) {
        chamber_piece(c->ak, c->bk, c->yk[i], t->chamber_lag[i], time - c->tk, &T[i], &dT[i]);
        T[i] += t->offset[i];
    }
}

static double pchip_end_slope(double h0, double h1, double d0, double d1)
{
    double d = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
    if ((d > 0.0) != (d0 > 0.0) || d0 == 0.0) {
        d = 0.0;
    } else if (((d0 > 0.0) != (d1 > 0.0)) && fabs(d) > 3.0 * fabs(d0)) {
        d = 3.0 * d0;
    }
    return d;
}

/* Fritsch-Carlson node slope of sensor i at node j */
static double pchip_slope(const sc_sim_temp_cfg_t *t, int i, int j)
{
    const double *x = t->table_t;
    const int n = t->table_n;
    double h0, h1, d0, d1;
    if (n == 2) {
        return (t->table_T[1][i] - t->table_T[0][i]) / (x[1] - x[0]);
    }
    if (j == 0) {
        h0 = x[1] - x[0];
        h1 = x[2] - x[1];
        d0 = (t->table_T[1][i] - t->table_T[0][i]) / h0;
        d1 = (t->table_T[2][i] - t->table_T[1][i]) / h1;
        return pchip_end_slope(h0, h1, d0, d1);
    }
    if (j == n - 1) {
        h0 = x[n - 1] - x[n - 2];
        h1 = x[n - 2] - x[n - 3];
        d0 = (t->table_T[n - 1][i] - t->table_T[n - 2][i]) / h0;
        d1 = (t->table_T[n - 2][i] - t->table_T[n - 3][i]) / h1;
        return pchip_end_slope(h0, h1, d0, d1);
    }
    h0 = x[j] - x[j - 1];
    h1 = x[j + 1] - x[j];
    d0 = (t->table_T[j][i] - t->table_T[j - 1][i]) / h0;
    d1 = (t->table_T[j + 1][i] - t->table_T[j][i]) / h1;
    if (d0 * d1 <= 0.0) {
        return 0.0;
    }
    {
        const double w1 = 2.0 * h1 + h0, w2 = h1 + 2.0 * h0;
        return (w1 + w2) / (w1 / d0 + w2 / d1);
    }
}

static void table_eval(const sc_sim_temp_cfg_t *t, sc_sim_temp_cursor_t *c, double time,
                       double T[SC_SIM_N_TEMP], double dT[SC_SIM_N_TEMP])
{
    const double *x = t->table_t;
    const int n = t->table_n;
    int i, k;
    double h, s, s2, s3;
    if (time <= x[0] || time >= x[n - 1]) {
        const int r = (time <= x[0]) ? 0 : n - 1;
        for (i = 0; i < SC_SIM_N_TEMP; i++) {
            T[i] = t->table_T[r][i] + t->offset[i];
            dT[i] = 0.0;
        }
        return;
    }
    k = c->k;
    if (k < 0 || k > n - 2) {
        k = 0;
    }
    while (k > 0 && time < x[k]) {
        k--;
    }
    while (k < n - 2 && time >= x[k + 1]) {
        k++;
    }
    c->k = k;
    h = x[k + 1] - x[k];
    s = (time - x[k]) / h;
    s2 = s * s;
    s3 = s2 * s;
    for (i = 0; i < SC_SIM_N_TEMP; i++) {
        const double y0 = t->table_T[k][i], y1 = t->table_T[k + 1][i];
        const double m0 = pchip_slope(t, i, k), m1 = pchip_slope(t, i, k + 1);
        T[i] = (2.0 * s3 - 3.0 * s2 + 1.0) * y0 + (s3 - 2.0 * s2 + s) * h * m0 +
               (-2.0 * s3 + 3.0 * s2) * y1 + (s3 - s2) * h * m1 + t->offset[i];
        dT[i] = (6.0 * s2 - 6.0 * s) * (y0 - y1) / h + (3.0 * s2 - 4.0 * s + 1.0) * m0 +
                (3.0 * s2 - 2.0 * s) * m1;
    }
}

void sc_sim_temp_eval(const sc_sim_temp_cfg_t *t, sc_sim_temp_cursor_t *cur, double time,
                      double T[SC_SIM_N_TEMP], double dTdt[SC_SIM_N_TEMP])
{
    sc_sim_temp_cursor_t local;
    int i, j;
    if (cur == NULL) {
        memset(&local, 0, sizeof local);
        cur = &local;
    }
    if (time < 0.0) {
        /* before the start: the initial state, at rest */
        sc_sim_temp_eval(t, cur, 0.0, T, dTdt);
        for (i = 0; i < SC_SIM_N_TEMP; i++) {
            dTdt[i] = 0.0;
        }
        return;
    }
    switch (t->kind) {
    case SC_SIM_TEMP_SELF_HEATING:
        for (i = 0; i < SC_SIM_N_TEMP; i++) {
            const double te = time - t->delay[i];
            T[i] = t->t0 + t->offset[i];
            dTdt[i] = 0.0;
            if (te <= 0.0) {
                continue;
            }
            for (j = 0; j < t->n_exp && j < SC_SIM_N_EXP; j++) {
                double y, yd;
                lagged_exp(te, t->tau[j], t->lag[i], &y, &yd);
                T[i] += t->gain[i] * t->amp[j] * y;
                dTdt[i] += t->gain[i] * t->amp[j] * yd;
            }
        }
        break;
    case SC_SIM_TEMP_CHAMBER:
        chamber_eval(t, cur, time, T, dTdt);
        break;
    case SC_SIM_TEMP_SINGLE_EXP: {
        const double e = exp(-time / t->exp_tau);
        for (i = 0; i < SC_SIM_N_TEMP; i++) {
            T[i] = t->t0 + t->offset[i] + t->exp_amp * (1.0 - e);
            dTdt[i] = t->exp_amp * e / t->exp_tau;
        }
        break;
    }
    case SC_SIM_TEMP_RAMP:
        for (i = 0; i < SC_SIM_N_TEMP; i++) {
            T[i] = t->t0 + t->offset[i] + t->ramp_rate * time;
            dTdt[i] = t->ramp_rate;
        }
        break;
    case SC_SIM_TEMP_TABLE:
        table_eval(t, cur, time, T, dTdt);
        break;
    case SC_SIM_TEMP_CONSTANT:
    default:
        for (i = 0; i < SC_SIM_N_TEMP; i++) {
            T[i] = t->t0 + t->offset[i];
            dTdt[i] = 0.0;
        }
        break;
    }
}

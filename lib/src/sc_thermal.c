/*
 * sc_thermal.c - per-channel temperature and temperature-rate estimation
 * (2-state constant-rate Kalman filter), sample checks and substitution.
 * The header explains the estimator, its tuning and its measured numbers.
 */
#include <string.h>
#include "sc_math.h"
#include "sc_thermal_priv.h"
#include "sc_attr.h"

/* channel flags */
#define F_LIVE 0x01u        /* has an estimate */
#define F_STUCK 0x02u       /* declared stuck */
#define F_HAVE_COUNT 0x04u  /* last_counts holds a plausible count */
#define F_EVER 0x08u        /* has had an estimate (a new one is a restart) */
/* instance flags */
#define G_STARTED 0x01u     /* t_us holds a message time */
#define G_DITHER 0x02u      /* noise_c >= lsb_c / 2: the count must move */

#define GAP_US_MAX 60000000
#define COUNT_MIN (-32767)  /* -32768 and 32767 are full scale: rejected */
#define COUNT_MAX 32766

static uint8_t u8(unsigned v)
{
    return (uint8_t)(v & 0xFFu);
}

static int32_t sat_add(int32_t a, int32_t b_nonneg)
{
    return (a > INT32_MAX - b_nonneg) ? INT32_MAX : a + b_nonneg;
}


SC_COLD sc_status_t sc_thermal_config_default(sc_thermal_config_t *cfg)
{
    if (cfg == NULL) {
        return SC_E_ARG;
    }
    cfg->lsb_c = SC_R(1.0) / SC_R(256.0);
    cfg->noise_c = SC_R(0.005);
    cfg->rate_sigma_valid_c_s = SC_R(1e-3);
    cfg->min_c = SC_R(-60.0);
    cfg->max_c = SC_R(130.0);
    cfg->gap_us = 2000000;
    cfg->stuck_us = 10000000;
    {
        /* sc_thermal_tune_for_lag(cfg, 4 s, 100 ms), the same arithmetic */
        const sc_real_t dt = (sc_real_t)100000 * US_TO_S, w0 = SQRT2 / SC_R(4.0), w2 = w0 * w0;
        cfg->rate_psd = w2 * w2 * meas_var(cfg->lsb_c, cfg->noise_c) * dt;
    }
    return SC_OK;
}

SC_COLD sc_status_t sc_thermal_consts(const sc_thermal_config_t *cfg, sc_thermal_consts_t *k)
{
    sc_real_t vmin, vmax;
    if (cfg == NULL || k == NULL) {
        return SC_E_ARG;
    }
    if (!noise_ok(cfg->lsb_c, cfg->noise_c) || !sc_isfinite(cfg->rate_psd) ||
        !(cfg->rate_psd > SC_R(0.0)) || !sc_isfinite(cfg->rate_sigma_valid_c_s) ||
        !(cfg->rate_sigma_valid_c_s > SC_R(0.0)) || !sc_isfinite(cfg->min_c) ||
        !sc_isfinite(cfg->max_c) || !(cfg->min_c < cfg->max_c) || cfg->gap_us <= 0 ||
        cfg->gap_us > GAP_US_MAX || cfg->stuck_us <= 0) {
        return SC_E_ARG;
    }
    /* plausible counts: the ceiling of min/lsb to the floor of max/lsb,
     * clamped to the int16 range without its full-scale codes; none left
     * (the limits outside that range, or no count between them) refuses */
    vmin = -sc_floor(-cfg->min_c / cfg->lsb_c);
    vmax = sc_floor(cfg->max_c / cfg->lsb_c);
    if (vmin < (sc_real_t)COUNT_MIN) {
        vmin = (sc_real_t)COUNT_MIN;
    }
    if (vmax > (sc_real_t)COUNT_MAX) {
        vmax = (sc_real_t)COUNT_MAX;
    }
    if (vmin > vmax) {
        return SC_E_ARG;
    }
    (void)memset(k, 0, sizeof *k);
    k->lsb_c = cfg->lsb_c;
    k->r_c2 = meas_var(cfg->lsb_c, cfg->noise_c);
    k->q = cfg->rate_psd;
    k->p22_valid = cfg->rate_sigma_valid_c_s * cfg->rate_sigma_valid_c_s;
    k->gap_us = cfg->gap_us;
    k->stuck_us = cfg->stuck_us;
    k->min_counts = (int16_t)(int32_t)vmin;
    k->max_counts = (int16_t)(int32_t)vmax;
    return SC_OK;
}

SC_COLD sc_status_t sc_thermal_init(sc_thermal_t *th, const sc_thermal_config_t *cfg)
{
    sc_thermal_config_t def;
    sc_thermal_consts_t k;
    if (th == NULL) {
        return SC_E_ARG;
    }
    if (cfg == NULL) {
        (void)sc_thermal_config_default(&def);
        cfg = &def;
    }
    if (sc_thermal_consts(cfg, &k) != SC_OK) {
        return SC_E_ARG;
    }
    (void)memset(th, 0, sizeof *th);
    th->k = k;
    th->flags = u8(cfg->noise_c >= SC_R(0.5) * cfg->lsb_c ? G_DITHER : 0u);
    return SC_OK;
}

/* Time update by dt seconds of the constant-rate model (exact discrete
 * process noise of a white d2T/dt2 with PSD q). */
static void predict(sc_thermal_channel_t *c, sc_real_t q, sc_real_t dt)
{
    const sc_real_t qdt = q * dt;
    const sc_real_t p11 = c->p11, p12 = c->p12, p22 = c->p22;
    c->t_rel_c += c->rate_c_s * dt;
    c->p11 = p11 + dt * (SC_R(2.0) * p12 + dt * p22) + qdt * dt * dt / SC_R(3.0);
    c->p12 = p12 + dt * p22 + SC_R(0.5) * qdt * dt;
    c->p22 = p22 + qdt;
}

/* Measurement update with z = the current count (t_rel = 0 by definition
 * of the origin), variance r. The covariance is written in a form that
 * stays positive semi-definite under round-off. */
static void measure(sc_thermal_channel_t *c, sc_real_t r)
{
    const sc_real_t p11 = c->p11, p12 = c->p12, p22 = c->p22;
    const sc_real_t inv_s = SC_R(1.0) / (p11 + r);
    const sc_real_t innov = -c->t_rel_c;
    sc_real_t det = p11 * p22 - p12 * p12;
    if (det < SC_R(0.0)) {
        det = SC_R(0.0);
    }
    c->t_rel_c += p11 * inv_s * innov;
    c->rate_c_s += p12 * inv_s * innov;
    c->p11 = p11 * r * inv_s;
    c->p12 = p12 * r * inv_s;
    c->p22 = (det + p22 * r) * inv_s;
}

static void start(sc_thermal_t *th, sc_thermal_channel_t *c)
{
    if ((c->flags & F_EVER) != 0u) {
        th->stats.reinits++;
    }
    c->t_rel_c = SC_R(0.0);
    c->rate_c_s = SC_R(0.0);
    c->p11 = th->k.r_c2;
    c->p12 = SC_R(0.0);
    c->p22 = SC_THERMAL_RATE_SIGMA0 * SC_THERMAL_RATE_SIGMA0;
    c->age_us = 0;
    c->flags = u8(c->flags | F_LIVE | F_EVER);
}

static int must_move(const sc_thermal_t *th, const sc_thermal_channel_t *c)
{
    sc_real_t moved;
    if ((th->flags & G_DITHER) != 0u) {
        return 1;
    }
    moved = sc_fabs(c->run_rate_c_s) * (sc_real_t)c->run_us * US_TO_S;
    return moved >= SC_R(2.0) * th->k.lsb_c;
}

SC_COLD sc_status_t sc_thermal_update(sc_thermal_t *th, int64_t utime_us,
                              const int16_t counts[SC_THERMAL_NCH],
                              uint32_t invalid_mask)
{
    int32_t dt_us = 0;
    int used = 0;
    int i;
    if (th == NULL || counts == NULL) {
        return SC_E_ARG;
    }
    if ((th->flags & G_STARTED) != 0u) {
        int64_t d;
        d = sc_time_diff_us(utime_us, th->t_us); /* saturated: still > gap */
        if (utime_us <= th->t_us) {
            th->stats.rej_time++;
            return SC_E_REJECTED;
        }
        if (d > (int64_t)th->k.gap_us) {
            th->stats.gaps++;
            for (i = 0; i < SC_THERMAL_NCH; i++) {
                th->ch[i].flags = u8(th->ch[i].flags & ~F_LIVE);
                th->ch[i].run_us = 0;
            }
        } else {
            dt_us = (int32_t)d;
        }
    }
    th->flags = u8(th->flags | G_STARTED);
    th->t_us = utime_us;
    th->stats.messages++;

    for (i = 0; i < SC_THERMAL_NCH; i++) {
        sc_thermal_channel_t *c = &th->ch[i];
        const int16_t n = counts[i];
        if ((c->flags & F_LIVE) && dt_us > 0) {
            predict(c, th->k.q, (sc_real_t)dt_us * US_TO_S);
            c->age_us = sat_add(c->age_us, dt_us);
            if (c->age_us > th->k.gap_us) {
                c->flags = u8(c->flags & ~F_LIVE); /* outage: restart later */
            }
        }
        if ((invalid_mask & (1u << (unsigned)i)) != 0u) {
            th->stats.rej_flagged++;
            continue;
        }
        if (n == INT16_MIN || n == INT16_MAX || n < th->k.min_counts || n > th->k.max_counts) {
            th->stats.rej_absurd++;
            continue;
        }
        if ((c->flags & F_HAVE_COUNT) && n == c->last_counts) {
            c->run_us = sat_add(c->run_us, dt_us);
        } else {
            if ((c->flags & F_LIVE) != 0u) {
                /* move the origin of T to the new count (exact integer) */
                c->t_rel_c -= (sc_real_t)((int32_t)n - (int32_t)c->last_counts) * th->k.lsb_c;
            }
            c->last_counts = n;
            c->run_us = 0;
            c->run_rate_c_s = (c->flags & F_LIVE) ? c->rate_c_s : SC_R(0.0);
            c->flags = u8((c->flags | F_HAVE_COUNT) & ~F_STUCK);
        }
        if (!(c->flags & F_STUCK) && c->run_us >= th->k.stuck_us && must_move(th, c)) {
            c->flags = u8((c->flags | F_STUCK) & ~F_LIVE);
            th->stats.stuck_events++;
        }
        if ((c->flags & F_STUCK) != 0u) {
            th->stats.rej_stuck++;
            continue;
        }
        if ((c->flags & F_LIVE) != 0u) {
            measure(c, th->k.r_c2);
            c->age_us = 0;
        } else {
            start(th, c);
        }
        th->stats.accepted++;
        used++;
    }
    return used > 0 ? SC_OK : SC_E_REJECTED;
}

SC_COLD sc_status_t sc_thermal_query(const sc_thermal_t *th, int64_t t_us, sc_thermal_out_t *out)
{
    sc_real_t sum_kind[2] = {SC_R(0.0), SC_R(0.0)};
    sc_real_t sum_rate_kind[2] = {SC_R(0.0), SC_R(0.0)};
    int n_kind[2] = {0, 0};
    sc_real_t dtq;
    int64_t d;
    int i;
    if (th == NULL || out == NULL) {
        return SC_E_ARG;
    }
    (void)memset(out, 0, sizeof *out);
    for (i = 0; i < SC_THERMAL_NCH; i++) {
        if ((th->ch[i].flags & F_STUCK) != 0u) {
            out->stuck = u8(out->stuck | (1u << (unsigned)i));
        }
        if ((th->ch[i].flags & F_EVER) != 0u) {
            out->ever = u8(out->ever | (1u << (unsigned)i));
        }
    }
    if (!(th->flags & G_STARTED)) {
        return SC_E_STATE;
    }
    d = sc_time_diff_us(t_us, th->t_us); /* saturated: refused below */
    if (d > (int64_t)th->k.gap_us || d < -(int64_t)th->k.gap_us) {
        return SC_E_STATE;
    }
    dtq = (sc_real_t)(int32_t)d * US_TO_S;
    for (i = 0; i < SC_THERMAL_NCH; i++) {
        const sc_thermal_channel_t *c = &th->ch[i];
        const int kind = i < 3 ? 0 : 1;
        if ((c->flags & (F_LIVE | F_STUCK)) != F_LIVE || !(c->p22 <= th->k.p22_valid) ||
            (int64_t)c->age_us + d > (int64_t)th->k.gap_us) {
            continue;
        }
        out->temp_c[i] = (sc_real_t)c->last_counts * th->k.lsb_c + c->t_rel_c + c->rate_c_s * dtq;
        out->rate_c_s[i] = c->rate_c_s;
        out->valid = u8(out->valid | (1u << (unsigned)i));
        sum_kind[kind] += out->temp_c[i];
        sum_rate_kind[kind] += out->rate_c_s[i];
        n_kind[kind]++;
    }
    if (out->valid == 0u) {
        return SC_E_STATE;
    }
    for (i = 0; i < SC_THERMAL_NCH; i++) {
        const int kind = i < 3 ? 0 : 1;
        sc_real_t st, sr;
        int n;
        if ((out->valid & (1u << (unsigned)i)) != 0u) {
            continue;
        }
        if (n_kind[kind] > 0) {
            st = sum_kind[kind];
            sr = sum_rate_kind[kind];
            n = n_kind[kind];
        } else {
            st = sum_kind[0] + sum_kind[1];
            sr = sum_rate_kind[0] + sum_rate_kind[1];
            n = n_kind[0] + n_kind[1];
        }
        out->temp_c[i] = st / (sc_real_t)n;
        out->rate_c_s[i] = sr / (sc_real_t)n;
        out->substituted = u8(out->substituted | (1u << (unsigned)i));
    }
    return SC_OK;
}

SC_COLD sc_status_t sc_thermal_get_stats(const sc_thermal_t *th, sc_thermal_stats_t *out)
{
    if (th == NULL || out == NULL) {
        return SC_E_ARG;
    }
    *out = th->stats;
    return SC_OK;
}


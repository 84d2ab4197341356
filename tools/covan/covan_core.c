/* covan_core.c - see covan_core.h. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <math.h>
#include "covan_core.h"

void covan_opts_default(covan_opts_t *o)
{
    memset(o, 0, sizeof *o);
    o->grade = SC_GRADE_NAV;
    o->profile = COVAN_PROF_SELF_HEATING;
    o->plan = COVAN_PLAN_THREE_CYCLES;
    sc_sim_plan_opts_default(&o->po);
    o->fast_axis_change = -1;
    o->table_axes = 1;
    o->n_cycles = 0;
    o->duration = 0.0;
    o->ramp_rate = 0.005;
    o->sample_rate = 100.0;
    o->n_sub = 1;
    o->every_s = 10.0;
    o->temp_noise = -1.0;
}

int covan_is_temp_coeff(int param)
{
    const int k = param + SC_N_NAV;
    return k >= SC_X_ACC_BIAS_TC && k < SC_X_GYRO_BIAS_TDOT + 3;
}

static const char *prof_names[] = {"self-heating", "chamber", "constant", "single-exp", "ramp", "table"};

const char *covan_profile_name(covan_profile_t p)
{
    return (unsigned)p < 6u ? prof_names[p] : "?";
}

int covan_parse_profile(const char *s, covan_profile_t *p)
{
    int i;
    for (i = 0; i < 5; i++) {
        if (strcmp(s, prof_names[i]) == 0) {
            *p = (covan_profile_t)i;
            return 0;
        }
    }
    return -1;
}

int covan_read_table(const char *path, covan_opts_t *o)
{
    FILE *f = fopen(path, "r");
    char line[1024];
    int n = 0, cap = 0;
    double *t = NULL;
    double (*T)[SC_SIM_N_TEMP] = NULL;
    if (f == NULL) {
        return -1;
    }
    while (fgets(line, sizeof line, f) != NULL) {
        double v[7];
        if (line[0] == '#' || sscanf(line, "%lf,%lf,%lf,%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2],
                                     &v[3], &v[4], &v[5], &v[6]) != 7) {
            continue;
        }
        if (n == cap) {
            cap = cap ? 2 * cap : 256;
            t = realloc(t, (size_t)cap * sizeof *t);
            T = realloc(T, (size_t)cap * sizeof *T);
            if (t == NULL || T == NULL) {
                fclose(f);
                return -1;
            }
        }
        t[n] = v[0];
        memcpy(T[n], &v[1], sizeof T[n]);
        n++;
    }
    fclose(f);
    if (n < 2) {
        free(t);
        free(T);
        return -1;
    }
    o->profile = COVAN_PROF_TABLE;
    o->table_n = n;
    o->table_t = t;
    o->table_T = T;
    return 0;
}

int covan_parse_plan(const char *s, covan_plan_t *p)
{
    if (strcmp(s, "three-cycles") == 0) {
        *p = COVAN_PLAN_THREE_CYCLES;
    } else if (strcmp(s, "multi-axis") == 0) {
        *p = COVAN_PLAN_MULTI_AXIS;
    } else if (strcmp(s, "custom") == 0) {
        *p = COVAN_PLAN_CUSTOM;
    } else {
        return -1;
    }
    return 0;
}

/* The custom plan of o into s (see covan_core.h). */
static int build_custom(sc_sim_config_t *s, const covan_opts_t *o)
{
    return sc_sim_plan_cycles(s, &o->po, o->table_axes, o->cyc, o->n_cycles) == SC_OK ? 0 : -1;
}

int covan_parse_cycles(const char *str, covan_opts_t *o)
{
    const int n = sc_sim_parse_cycles(str, o->po.t_pause, o->cyc, COVAN_MAX_CYCLES);
    if (n < 1) {
        return -1;
    }
    o->n_cycles = n;
    o->plan = COVAN_PLAN_CUSTOM;
    return 0;
}

void covan_format_cycles(const covan_opts_t *o, char *buf, size_t n)
{
    size_t k = 0;
    int i;
    buf[0] = '\0';
    for (i = 0; i < o->n_cycles && k < n; i++) {
        const covan_cycle_t *c = &o->cyc[i];
        int w;
        if (c->t_wait > 0.0) {
            w = snprintf(buf + k, n - k, "%s%c:%g:%g:%g", i ? "," : "", "xyz"[c->axis],
                         c->t_rotate, c->t_pause, c->t_wait);
        } else {
            w = snprintf(buf + k, n - k, "%s%c:%g:%g", i ? "," : "", "xyz"[c->axis],
                         c->t_rotate, c->t_pause);
        }
        if (w < 0) {
            return;
        }
        k += (size_t)w;
    }
}

void covan_format_plan_args(const covan_opts_t *o, char *buf, size_t n)
{
    const sc_sim_plan_opts_t *p = &o->po;
    if (o->plan == COVAN_PLAN_CUSTOM) {
        char cyc[1024];
        covan_format_cycles(o, cyc, sizeof cyc);
        if (o->table_axes == 1) {
            snprintf(buf, n, "--plan custom --table one-axis --rate %g --t-initial %g --t-remount %g --cycles %s",
                     p->rate / SC_SIM_DEG, p->t_initial, p->t_remount, cyc);
        } else {
            snprintf(buf, n, "--plan custom --table two-axis --rate %g --t-initial %g --t-reorient %g --cycles %s",
                     p->rate / SC_SIM_DEG, p->t_initial, p->t_reorient, cyc);
        }
    } else if (o->plan == COVAN_PLAN_THREE_CYCLES) {
        snprintf(buf, n, "--plan three-cycles --rate %g --t-initial %g --t-pause %g --t-rotate %g --t-remount %g",
                 p->rate / SC_SIM_DEG, p->t_initial, p->t_pause, p->t_rotate, p->t_remount);
    } else {
        snprintf(buf, n, "--plan multi-axis --rate %g --t-initial %g --t-pause-multi %g --t-rotate-multi %g --t-reorient %g --blocks %d%s",
                 p->rate / SC_SIM_DEG, p->t_initial, p->t_pause_multi, p->t_rotate_multi,
                 p->t_reorient, p->n_blocks,
                 o->fast_axis_change == 0 ? " --fast-axis-change 0" : "");
    }
}

int covan_write_sigmas(const char *path, const covan_out_t *out)
{
    FILE *f = fopen(path, "w");
    int k;
    if (f == NULL) {
        return -1;
    }
    fprintf(f, "# final sigmas, engineering units (covan --write-sigmas)\n");
    for (k = 0; k < SC_N_PARAMS; k++) {
        fprintf(f, "%s %.9g\n", sc_state_info(SC_N_NAV + k)->name, out->sigma[k]);
    }
    return fclose(f) == 0 ? 0 : -1;
}

int covan_read_sigmas(const char *path, double s[SC_N_PARAMS])
{
    FILE *f = fopen(path, "r");
    char line[256], name[128];
    int k, n = 0;
    double v;
    if (f == NULL) {
        return -1;
    }
    for (k = 0; k < SC_N_PARAMS; k++) {
        s[k] = -1.0;
    }
    while (fgets(line, sizeof line, f) != NULL) {
        if (line[0] == '#' || sscanf(line, "%127s %lf", name, &v) != 2) {
            continue;
        }
        k = sc_state_index(name) - SC_N_NAV;
        if (k < 0 || k >= SC_N_PARAMS || !(v > 0.0)) {
            fclose(f);
            return -1;
        }
        s[k] = v;
        n++;
    }
    fclose(f);
    return n > 0 ? 0 : -1;
}

static int profile_of(const char *v, void *dst, char *why, size_t n)
{
    snprintf(why, n, "self-heating|chamber|constant|single-exp|ramp, not '%s'", v);
    return covan_parse_profile(v, (covan_profile_t *)dst);
}

static int plan_of(const char *v, void *dst, char *why, size_t n)
{
    snprintf(why, n, "three-cycles|multi-axis|custom, not '%s'", v);
    return covan_parse_plan(v, (covan_plan_t *)dst);
}

static int cycles_of(const char *v, void *dst, char *why, size_t n)
{
    snprintf(why, n, "A:R[:P[:W]],... with A = x|y|z, at most %d cycles, not '%s'",
             COVAN_MAX_CYCLES, v);
    return covan_parse_cycles(v, (covan_opts_t *)dst);
}

static int table_of(const char *v, void *dst, char *why, size_t n)
{
    snprintf(why, n, "cannot read the temperature table %s", v);
    return covan_read_table(v, (covan_opts_t *)dst);
}

#define S_MAX 1e6 /* the longest plan segment, s */

void covan_opt_rows(covan_opts_t *o, sch_opt_t t[COVAN_N_OPTS])
{
    static const int axes[] = {1, 2};
    const sch_opt_t rows[] = {
        {SCH_OPT("--grade", SCH_OPT_CALL, 0, 0, &o->grade, "nav|mems",
                 "a priori sigmas and noise densities (nav)"), .fn = sch_opts_grade},
        {SCH_OPT("--profile", SCH_OPT_CALL, 0, 0, &o->profile, "P",
                 "self-heating|chamber|constant|single-exp|ramp"), .fn = profile_of},
        {SCH_OPT("--ramp-rate", SCH_OPT_REAL, -1, 1, &o->ramp_rate, "C/s",
                 "ramp profile rate (0.005)")},
        {SCH_OPT("--temp-csv", SCH_OPT_CALL, 0, 0, o, "FILE",
                 "user profile: lines time,T_ax,T_ay,T_az,T_gx,T_gy,T_gz\n"
                 "(s, C; PCHIP between rows, held outside)"), .fn = table_of},
        {SCH_OPT("--plan", SCH_OPT_CALL, 0, 0, &o->plan, "three-cycles|multi-axis|custom",
                 "the plan (three-cycles)"),
         .fn = plan_of},
        {SCH_OPT("--rate", SCH_OPT_REAL, 0.01, 1000, &o->po.rate, "DEG/S", "rotation rate (10)"),
         .scale = SC_SIM_DEG},
        {SCH_OPT("--t-initial", SCH_OPT_REAL, 0, S_MAX, &o->po.t_initial, "S",
                 "initial static period")},
        {SCH_OPT("--t-pause", SCH_OPT_REAL, 0, S_MAX, &o->po.t_pause, "S", "three-cycles pauses")},
        {SCH_OPT("--t-rotate", SCH_OPT_REAL, 0, S_MAX, &o->po.t_rotate, "S",
                 "three-cycles rotations")},
        {SCH_OPT("--t-remount", SCH_OPT_REAL, 0, S_MAX, &o->po.t_remount, "S", "re-mounts")},
        {SCH_OPT("--t-rotate-multi", SCH_OPT_REAL, 0, S_MAX, &o->po.t_rotate_multi, "S",
                 "multi-axis rotations")},
        {SCH_OPT("--t-pause-multi", SCH_OPT_REAL, 0, S_MAX, &o->po.t_pause_multi, "S",
                 "multi-axis pauses")},
        {SCH_OPT("--t-reorient", SCH_OPT_REAL, 0, S_MAX, &o->po.t_reorient, "S",
                 "multi-axis and two-axis table: axis changes")},
        {SCH_OPT("--blocks", SCH_OPT_INT, 1, 1000, &o->po.n_blocks, "N", "multi-axis blocks")},
        {SCH_OPT("--fast-axis-change", SCH_OPT_INT, 0, 1, &o->fast_axis_change, "0|1",
                 "multi-axis: 1 = short rotations, N blocks (default);\n"
                 "0 = one block of long rotations, same total length")},
        {SCH_OPT("--cycles", SCH_OPT_CALL, 0, 0, o, "A:R[:P[:W]],...",
                 "custom plan (implies --plan custom): cycles in this\n"
                 "order, axis A = x|y|z along the table axis (repeats\n"
                 "allowed), rotations of R s each way, pauses P s\n"
                 "(default --t-pause), an extra wait W s before the cycle"), .fn = cycles_of},
        {SCH_OPT("--table", SCH_OPT_CHOICE, 0, 0, &o->table_axes, "one-axis|two-axis",
                 "custom plan: axis changes by re-mount (--t-remount)\n"
                 "or by the second table axis (--t-reorient)"),
         .choices = "one-axis|two-axis", .values = axes},
        {SCH_OPT("--duration", SCH_OPT_REAL, 0, 1e7, &o->duration, "S",
                 "stop at S seconds (default 0: end of plan)")},
        {SCH_OPT("--sample-rate", SCH_OPT_REAL, 1, 10000, &o->sample_rate, "HZ", "IMU rate (100)")},
        {SCH_OPT("--every", SCH_OPT_REAL, 1e-3, 1e9, &o->every_s, "S", "record interval (10)")},
        {SCH_OPT("--temp-noise", SCH_OPT_REAL, 0, 10, &o->temp_noise, "C",
                 "temperature sensor noise (default 0; constant profile 0.005)")},
        {SCH_OPT_END},
    };
    sch_opts_copy(t, COVAN_N_OPTS, rows, sizeof rows);
}

void covan_opts_usage(FILE *f)
{
    covan_opts_t o;
    sch_opt_t t[COVAN_N_OPTS];
    const sch_opt_t *const tabs[] = {t, NULL};
    covan_opt_rows(&o, t);
    sch_opts_usage(f, tabs, COVAN_USAGE_COL);
}

int covan_parse_opt(covan_opts_t *o, int argc, char **argv, int *i)
{
    sch_opt_t t[COVAN_N_OPTS];
    const sch_opt_t *const tabs[] = {t, NULL};
    char err[300];
    int rc;
    covan_opt_rows(o, t);
    rc = sch_opts_one(tabs, argc, argv, i, err, sizeof err);
    if (rc < 0) {
        fprintf(stderr, "covan: %s\n", err);
    }
    return rc;
}

int covan_configure(const covan_opts_t *o, sc_sim_config_t *s, sc_config_t *c)
{
    sc_sim_plan_opts_t po = o->po;
    sc_sim_config_default(s);
    sc_sim_config_ideal(s);
    s->truth_mode = SC_SIM_TRUTH_ZERO;
    s->grade = o->grade;
    s->sample_rate = o->sample_rate;
    s->n_sub = o->n_sub;
    switch (o->profile) {
    case COVAN_PROF_SELF_HEATING: sc_sim_temp_self_heating(&s->temp); break;
    case COVAN_PROF_CHAMBER: sc_sim_temp_chamber(&s->temp); break;
    case COVAN_PROF_CONSTANT: sc_sim_temp_constant(&s->temp, 25.0); break;
    case COVAN_PROF_SINGLE_EXP: sc_sim_temp_single_exp(&s->temp); break;
    case COVAN_PROF_RAMP: sc_sim_temp_ramp(&s->temp, o->ramp_rate); break;
    case COVAN_PROF_TABLE:
        if (sc_sim_temp_table(&s->temp, o->table_n, o->table_t,
                              (const double (*)[SC_SIM_N_TEMP])o->table_T) != SC_OK) {
            return -1;
        }
        break;
    default: return -1;
    }
    {
        /* A noise-free constant temperature never moves a count, and the
         * library's thermal module then flags every channel as stuck: no
         * temperature, no measurement at all. A real sensor's noise dithers
         * the counts, so the constant profile gets the nominal sensor noise
         * (the IMU stays noise-free; the covariance barely depends on it). */
        const double tn = o->temp_noise >= 0.0 ? o->temp_noise
                          : (o->profile == COVAN_PROF_CONSTANT ? 0.005 : 0.0);
        if (tn > 0.0) {
            s->noise_free = 0;
            s->gyro_arw = 0.0;
            s->acc_vrw = 0.0;
            s->gyro_bi_sigma = 0.0;
            s->acc_bi_sigma = 0.0;
            s->temp_noise = tn;
        }
    }
    if (o->plan == COVAN_PLAN_CUSTOM) {
        if (build_custom(s, o) != 0) {
            return -1;
        }
    } else if (o->plan == COVAN_PLAN_THREE_CYCLES) {
        if (sc_sim_plan_three_cycles(s, &po) != SC_OK) {
            return -1;
        }
    } else {
        if (o->fast_axis_change == 0) {
            /* slow cycles on the same table, same total length: one block,
             * each rotation as long as the fast plan's time per axis allows */
            const double per_axis = (double)po.n_blocks
                                    * (2.0 * po.t_rotate_multi + 2.0 * po.t_pause_multi
                                       + po.t_reorient);
            po.t_rotate_multi = (per_axis - 2.0 * po.t_pause_multi - po.t_reorient) / 2.0;
            po.n_blocks = 1;
        }
        if (sc_sim_plan_multi_axis(s, &po) != SC_OK) {
            return -1;
        }
    }
    if (sc_config_default(c, o->grade) != SC_OK) {
        return -1;
    }
    /* the stream's own description, as imu_config_t would carry it */
    c->sample_rate_hz = (sc_real_t)s->sample_rate;
    c->dtheta_lsb = (sc_real_t)s->dtheta_lsb;
    c->dtheta_lsb_lo = (sc_real_t)(s->dtheta_lsb - (double)c->dtheta_lsb);
    c->dv_lsb = (sc_real_t)s->dv_lsb;
    c->temp_lsb_c = (sc_real_t)s->temp_lsb;
    c->latitude_rad = (sc_real_t)s->latitude;
    c->gravity = (sc_real_t)s->gravity;
    c->t_ref_c = (sc_real_t)s->t_ref;
    /* The filter's R keeps the grade's noise densities (cfg defaults): the
     * data are noise-free, the covariance is that of the real experiment
     * (the quantisation term of R uses the ideal stream's LSB, negligible
     * against the velocity random walk either way). */
    if (o->cfg_hook != NULL) {
        o->cfg_hook(c, o->cfg_user);
    }
    return 0;
}

static void record(covan_out_t *out, sc_sim_t *sim, const sc_calib_t *cal, double t,
                   const double T[6], const double dT[6])
{
    covan_rec_t *r;
    sc_sim_table_t tt;
    sc_real_t var[SC_N_STATES];
    int i;
    if (out->n == out->cap) {
        int cap = out->cap ? 2 * out->cap : 1024;
        covan_rec_t *nr = realloc(out->rec, (size_t)cap * sizeof *nr);
        if (nr == NULL) {
            return;
        }
        out->rec = nr;
        out->cap = cap;
    }
    r = &out->rec[out->n++];
    r->t = t;
    for (i = 0; i < COVAN_NT; i++) {
        r->T[i] = T[i];
        r->dTdt[i] = dT[i];
    }
    r->rate_deg_s[0] = r->rate_deg_s[1] = 0.0;
    if (sc_sim_table_at(sim, t, &tt) == SC_OK) {
        r->rate_deg_s[0] = tt.rate[0] / SC_SIM_DEG;
        r->rate_deg_s[1] = tt.naxes > 1 ? tt.rate[1] / SC_SIM_DEG : 0.0;
    }
    if (sc_ud_variances(&sc_inspect(cal)->ud, var) != SC_OK) {
        for (i = 0; i < SC_N_STATES; i++) {
            var[i] = (sc_real_t)-1;
        }
    }
    for (i = 0; i < SC_N_PARAMS; i++) {
        const double v = (double)var[SC_N_NAV + i];
        r->sigma[i] = v >= 0.0 ? sqrt(v) : -1.0;
    }
}

int covan_run(const covan_opts_t *o, covan_out_t *out, covan_hook_t hook, void *user)
{
    sc_sim_config_t *scfg = malloc(sizeof *scfg);
    sc_sim_t *sim = malloc(sizeof *sim);
    sc_calib_t *cal = malloc(sizeof *cal);
    sc_config_t cc;
    sc_sim_event_t ev;
    double T[6] = {0}, dT[6] = {0}, next_rec = 0.0, t = 0.0;
    struct timespec w0, w1;
    int i, rc = 0;
    memset(out, 0, sizeof *out);
    if (scfg == NULL || sim == NULL || cal == NULL || covan_configure(o, scfg, &cc) != 0
        || sc_sim_init(sim, scfg) != SC_OK || sc_init(cal, &cc) != SC_OK) {
        free(scfg);
        free(sim);
        free(cal);
        return -1;
    }
    out->plan_s = sc_sim_duration(sim);
    for (i = 0; i < SC_N_PARAMS; i++) {
        out->sigma0[i] = (double)cc.sigma0[SC_N_NAV + i];
    }
    clock_gettime(CLOCK_MONOTONIC, &w0);
    while ((rc = sc_sim_next(sim, &ev)) == 1) {
        if (ev.type == SC_SIM_EV_IMU) {
            t = ev.imu.t;
            if (o->duration > 0.0 && t > o->duration) {
                break;
            }
            (void)sc_push_imu(cal, ev.imu.utime, ev.imu.seq, ev.imu.dtheta, ev.imu.dv,
                              (uint32_t)ev.imu.status);
            if (sc_pending(cal)) {
                if (hook) {
                    hook(user, cal, 0);
                }
                (void)sc_step(cal);
                if (hook) {
                    hook(user, cal, 1);
                }
            }
            if (t >= next_rec) {
                record(out, sim, cal, t, T, dT);
                next_rec += o->every_s;
            }
        } else {
            const int16_t tc[6] = {ev.temp.accel[0], ev.temp.accel[1], ev.temp.accel[2],
                                   ev.temp.gyro[0], ev.temp.gyro[1], ev.temp.gyro[2]};
            for (i = 0; i < 6; i++) {
                T[i] = ev.temp.T[i];
                dT[i] = ev.temp.dTdt[i];
            }
            (void)sc_push_temperature(cal, ev.temp.utime, tc, (uint32_t)ev.temp.status);
        }
    }
    record(out, sim, cal, t, T, dT);
    clock_gettime(CLOCK_MONOTONIC, &w1);
    out->wall_s = (double)(w1.tv_sec - w0.tv_sec) + 1e-9 * (double)(w1.tv_nsec - w0.tv_nsec);
    out->sim_s = t;
    for (i = 0; i < SC_N_PARAMS; i++) {
        out->sigma[i] = out->rec[out->n - 1].sigma[i];
    }
    out->cnt = sc_inspect(cal)->cnt;
    {
        sc_real_t *P = malloc(sizeof(sc_real_t) * SC_N_STATES * SC_N_STATES);
        int j;
        if (P != NULL && sc_ud_to_cov(&sc_inspect(cal)->ud, P) == SC_OK) {
            for (i = 0; i < SC_N_PARAMS; i++) {
                const int a = SC_N_NAV + i;
                out->corr_with[i] = -1;
                out->corr[i] = 0.0;
                for (j = 0; j < SC_N_PARAMS; j++) {
                    const int b = SC_N_NAV + j;
                    double r;
                    if (j == i) {
                        continue;
                    }
                    r = (double)P[a * SC_N_STATES + b]
                        / sqrt((double)P[a * SC_N_STATES + a] * (double)P[b * SC_N_STATES + b]);
                    if (out->corr_with[i] < 0 || fabs(r) > fabs(out->corr[i])) {
                        out->corr_with[i] = j;
                        out->corr[i] = r;
                    }
                }
            }
        }
        free(P);
    }
    free(scfg);
    free(sim);
    free(cal);
    return rc < 0 ? -1 : 0;
}

void covan_out_free(covan_out_t *out)
{
    free(out->rec);
    out->rec = NULL;
    out->n = out->cap = 0;
}

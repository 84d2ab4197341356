/* covan_ref - the library's covariance (covan) against the model-level
 * reference (covan_ref.h) on the same trajectory, parameter by parameter
 * and at checkpoints. Options: covan's plan/profile options, and
 *   --ref-earth 0|1        reference: azimuth linearised (0) or the library's
 *                          two horizontal Earth-rate states (1)
 *   --ref-az MRAD          reference a priori azimuth (linearised)
 *   --ref-2meas            reference uses the horizontal components only
 *   --ref-no-xbar          reference measurement at the interval's end
 *   --ref-rscale K         reference R times K
 *   --ref-tdot-delay S     reference dT/dt regressor delayed by S
 *   --ref-earth-sigma DEGH reference a priori of the Earth-rate states (--ref-earth 1)
 *   --ref-earth-mag T      --ref-earth 1: the known magnitude as one exact constraint at T s
 *   --lib-earth-sigma DEGH library a priori of earth.e/earth.n
 *   --lib-gate CHI2        library gate (0: none)
 *   --checkpoints "t1,t2"  sigma histories at these times (default: plan quarters)
 *   --only NAME[,NAME]     checkpoint rows for these parameters (default: gyro.bias family) */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "covan_ref.h"

static double g_lib_earth = -1.0, g_lib_gate = -1.0;

static void hook(sc_config_t *c, void *user)
{
    (void)user;
    if (g_lib_earth > 0.0) {
        c->sigma0[SC_X_EARTH] = c->sigma0[SC_X_EARTH + 1] = (sc_real_t)g_lib_earth;
    }
    if (g_lib_gate >= 0.0) {
        c->gate_chi2 = (sc_real_t)g_lib_gate;
    }
}

static int lib_index(const char *name)
{
    return sc_state_index(name) - SC_N_NAV;
}

/* the library's record nearest to time t */
static const covan_rec_t *lib_at(const covan_out_t *o, double t)
{
    int i, b = 0;
    for (i = 0; i < o->n; i++) {
        if (fabs(o->rec[i].t - t) < fabs(o->rec[b].t - t)) {
            b = i;
        }
    }
    return &o->rec[b];
}

static int ref_at(const covan_ref_out_t *o, double t)
{
    int i, b = 0;
    for (i = 0; i < o->n; i++) {
        if (fabs(o->t[i] - t) < fabs(o->t[b] - t)) {
            b = i;
        }
    }
    return b;
}

int main(int argc, char **argv)
{
    covan_opts_t o;
    covan_ref_opts_t r;
    covan_out_t lo;
    covan_ref_out_t ro;
    const char *cps = NULL, *only = "gyro.bias.x,gyro.bias.y,gyro.bias.z,gyro.bias_tc.z,gyro.bias_tdot.x";
    double cp[32];
    int ncp = 0, i, k, rc;
    covan_opts_default(&o);
    covan_ref_opts_default(&r);
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
#define ARG(name) (strcmp(a, name) == 0 && v != NULL && (++i, 1))
        if ((rc = covan_parse_opt(&o, argc, argv, &i)) != 0) {
            if (rc < 0) {
                return 2;
            }
        } else if (ARG("--ref-earth")) {
            r.earth_states = atoi(v);
        } else if (ARG("--ref-az")) {
            r.sigma_az_mrad = atof(v);
        } else if (strcmp(a, "--ref-2meas") == 0) {
            r.n_meas = 2;
        } else if (strcmp(a, "--ref-no-xbar") == 0) {
            r.xbar = 0;
        } else if (ARG("--ref-rscale")) {
            r.r_scale = atof(v);
        } else if (ARG("--ref-tdot-delay")) {
            r.tdot_delay_s = atof(v);
        } else if (ARG("--ref-earth-mag")) {
            r.earth_mag_t = atof(v);
        } else if (ARG("--ref-earth-sigma")) {
            r.sigma_earth_degh = atof(v);
        } else if (ARG("--lib-earth-sigma")) {
            g_lib_earth = atof(v);
        } else if (ARG("--lib-gate")) {
            g_lib_gate = atof(v);
        } else if (ARG("--checkpoints")) {
            cps = v;
        } else if (ARG("--only")) {
            only = v;
        } else {
            fprintf(stderr, "covan_ref: unknown or incomplete option %s\n", a);
            return 2;
        }
#undef ARG
    }
    o.cfg_hook = hook;
    if (covan_run(&o, &lo, NULL, NULL) != 0) {
        fprintf(stderr, "covan_ref: library run failed\n");
        return 1;
    }
    if (covan_ref_run(&o, &r, &ro) != 0) {
        fprintf(stderr, "covan_ref: reference run failed\n");
        return 1;
    }
    printf("%-18s %10s %10s %9s %9s %7s  %s\n", "parameter", "lib sigma", "ref sigma", "lib s0/s",
           "ref s0/s", "ratio", "unit");
    for (k = 0; k < COVAN_REF_NP; k++) {
        const int j = lib_index(covan_ref_name(k));
        if (j < 0) {
            continue;
        }
        printf("%-18s %10.4g %10.4g %9.2f %9.2f %7.3f  %s%s\n", covan_ref_name(k), lo.sigma[j],
               ro.final[k], lo.sigma0[j] / lo.sigma[j], ro.sigma0[k] / ro.final[k],
               lo.sigma[j] / ro.final[k], covan_ref_unit(k),
               fabs(lo.sigma0[j] / ro.sigma0[k] - 1.0) > 1e-6 ? "  (a priori differ!)" : "");
    }
    if (cps != NULL) {
        char buf[512], *tok, *save = NULL;
        snprintf(buf, sizeof buf, "%s", cps);
        for (tok = strtok_r(buf, ",", &save); tok && ncp < 32; tok = strtok_r(NULL, ",", &save)) {
            cp[ncp++] = atof(tok);
        }
    } else {
        for (ncp = 0; ncp < 8; ncp++) {
            cp[ncp] = lo.sim_s * (ncp + 1) / 8.0;
        }
    }
    printf("\nsigma ratio lib/ref over time\n%-18s", "t (s)");
    for (i = 0; i < ncp; i++) {
        printf(" %7.0f", cp[i]);
    }
    printf("\n");
    {
        char buf[512], *tok, *save = NULL;
        snprintf(buf, sizeof buf, "%s", only);
        for (tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
            const int j = lib_index(tok);
            int kr = -1;
            for (k = 0; k < COVAN_REF_NP; k++) {
                if (strcmp(covan_ref_name(k), tok) == 0) {
                    kr = k;
                }
            }
            if (j < 0 || kr < 0) {
                continue;
            }
            printf("%-18s", tok);
            for (i = 0; i < ncp; i++) {
                const covan_rec_t *lr = lib_at(&lo, cp[i]);
                const int ri = ref_at(&ro, cp[i]);
                printf(" %7.3f", lr->sigma[j] / ro.sigma[ri * COVAN_REF_NP + kr]);
            }
            printf("\n");
        }
    }
    printf("\nlibrary %.2f s wall, reference %.2f s wall (%ld scalar updates)\n", lo.wall_s,
           ro.wall_s, ro.n_updates);
    covan_out_free(&lo);
    covan_ref_out_free(&ro);
    return 0;
}

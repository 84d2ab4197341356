/* covan - covariance analysis of a calibration experiment with the library's
 * own filter (tools/covan/covan_core.h). See `covan --help`. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include "covan_core.h"

static void usage(void)
{
    puts("usage: covan [options]\n"
         "  --grade nav|mems            a priori sigmas and noise densities (nav)\n"
         "  --profile P                 self-heating|chamber|constant|single-exp|ramp\n"
         "  --ramp-rate C/s             ramp profile rate (0.005)\n"
         "  --temp-csv FILE             user profile: lines time,T_ax,T_ay,T_az,T_gx,T_gy,T_gz\n"
         "                              (s, C; PCHIP between rows, held outside)\n"
         "  --plan three-cycles|multi-axis\n"
         "  --rate DEG/S                rotation rate (10)\n"
         "  --t-initial S --t-pause S --t-rotate S --t-remount S   three-cycles durations\n"
         "  --t-rotate-multi S --t-pause-multi S --t-reorient S --blocks N   multi-axis\n"
         "  --fast-axis-change 0|1      multi-axis: 1 = short rotations, N blocks (default);\n"
         "                              0 = one block of long rotations, same total length\n"
         "  --duration S                stop at S seconds (default: end of plan)\n"
         "  --sample-rate HZ            IMU rate (100)\n"
         "  --every S                   record interval (10)\n"
         "  --temp-noise C              temperature sensor noise (default 0; constant profile 0.005)\n"
         "  --csv FILE                  time series: t, T[6], dT/dt[6], table rates, sigmas\n"
         "  --md                        final table as Markdown\n"
         "  --print-plan                list the plan's segments (operator / generator form)\n"
         "  --quiet                     no table (speed line only)");
}

static double num(const char *s)
{
    char *e;
    double v = strtod(s, &e);
    if (e == s || *e != '\0') {
        fprintf(stderr, "covan: bad number '%s'\n", s);
        exit(2);
    }
    return v;
}

int main(int argc, char **argv)
{
    covan_opts_t o;
    covan_out_t out;
    const char *csv = NULL;
    int md = 0, quiet = 0, print_plan = 0, i, k;
    covan_opts_default(&o);
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
#define ARG(name) (strcmp(a, name) == 0 && v != NULL && (++i, 1))
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage();
            return 0;
        } else if (strcmp(a, "--md") == 0) {
            md = 1;
        } else if (strcmp(a, "--quiet") == 0) {
            quiet = 1;
        } else if (strcmp(a, "--print-plan") == 0) {
            print_plan = 1;
        } else if (ARG("--grade")) {
            if (strcmp(v, "nav") == 0) {
                o.grade = SC_GRADE_NAV;
            } else if (strcmp(v, "mems") == 0) {
                o.grade = SC_GRADE_MEMS;
            } else {
                fprintf(stderr, "covan: unknown grade %s\n", v);
                return 2;
            }
        } else if (ARG("--profile")) {
            if (covan_parse_profile(v, &o.profile) != 0) {
                fprintf(stderr, "covan: unknown profile %s\n", v);
                return 2;
            }
        } else if (ARG("--plan")) {
            if (covan_parse_plan(v, &o.plan) != 0) {
                fprintf(stderr, "covan: unknown plan %s\n", v);
                return 2;
            }
        } else if (ARG("--temp-csv")) {
            if (covan_read_table(v, &o) != 0) {
                fprintf(stderr, "covan: cannot read temperature table %s\n", v);
                return 2;
            }
        } else if (ARG("--ramp-rate")) {
            o.ramp_rate = num(v);
        } else if (ARG("--rate")) {
            o.po.rate = num(v) * SC_SIM_DEG;
        } else if (ARG("--t-initial")) {
            o.po.t_initial = num(v);
        } else if (ARG("--t-pause")) {
            o.po.t_pause = num(v);
        } else if (ARG("--t-rotate")) {
            o.po.t_rotate = num(v);
        } else if (ARG("--t-remount")) {
            o.po.t_remount = num(v);
        } else if (ARG("--t-rotate-multi")) {
            o.po.t_rotate_multi = num(v);
        } else if (ARG("--t-pause-multi")) {
            o.po.t_pause_multi = num(v);
        } else if (ARG("--t-reorient")) {
            o.po.t_reorient = num(v);
        } else if (ARG("--blocks")) {
            o.po.n_blocks = (int)num(v);
        } else if (ARG("--fast-axis-change")) {
            o.fast_axis_change = (int)num(v);
        } else if (ARG("--duration")) {
            o.duration = num(v);
        } else if (ARG("--sample-rate")) {
            o.sample_rate = num(v);
        } else if (ARG("--temp-noise")) {
            o.temp_noise = num(v);
        } else if (ARG("--every")) {
            o.every_s = num(v);
        } else if (ARG("--csv")) {
            csv = v;
        } else {
            fprintf(stderr, "covan: unknown or incomplete option %s (--help)\n", a);
            return 2;
        }
#undef ARG
    }
    if (print_plan) {
        /* the plan in a form an operator (and sc_gen's segment list) can follow */
        static sc_sim_config_t s;
        sc_config_t c;
        static const char *mn[] = {"+x", "+y", "+z", "-x", "-y", "-z"};
        double t0 = 0.0;
        if (covan_configure(&o, &s, &c) != 0) {
            fprintf(stderr, "covan: invalid plan\n");
            return 1;
        }
        printf("plan: %d segments, %.0f s; initial mounting: instrument x along table axis 0\n",
               s.n_segs, sc_sim_plan_duration(&s));
        for (i = 0; i < s.n_segs; i++) {
            const sc_sim_segment_t *g = &s.seg[i];
            printf("%3d  t=%7.0f s  %-8s %6.0f s", i + 1, t0, sc_sim_phase_name(g->type),
                   g->duration);
            if (g->type == SC_SIM_SEG_ROTATE) {
                printf("  axis %d at %+.1f deg/s", g->axis, g->rate / SC_SIM_DEG);
            } else if (g->type == SC_SIM_SEG_MOVE) {
                printf("  axis %d by %+.1f deg", g->axis, g->angle / SC_SIM_DEG);
            } else if (g->type == SC_SIM_SEG_REMOUNT || g->type == SC_SIM_SEG_GAP) {
                printf("  re-mount: instrument %s along table axis 0",
                       (unsigned)g->mount < 6u ? mn[g->mount] : "?");
            }
            printf("\n");
            t0 += g->duration;
        }
    }
    if (covan_run(&o, &out, NULL, NULL) != 0) {
        fprintf(stderr, "covan: run failed (invalid plan or configuration)\n");
        return 1;
    }
    if (csv != NULL) {
        FILE *f = fopen(csv, "w");
        if (f == NULL) {
            perror(csv);
            return 1;
        }
        fprintf(f, "t");
        for (k = 0; k < 6; k++) {
            fprintf(f, ",T%d", k);
        }
        for (k = 0; k < 6; k++) {
            fprintf(f, ",dTdt%d", k);
        }
        fprintf(f, ",rate0,rate1");
        for (k = 0; k < SC_N_PARAMS; k++) {
            fprintf(f, ",%s", sc_state_info(SC_N_NAV + k)->name);
        }
        fprintf(f, "\n");
        for (i = 0; i < out.n; i++) {
            const covan_rec_t *r = &out.rec[i];
            fprintf(f, "%.3f", r->t);
            for (k = 0; k < 6; k++) {
                fprintf(f, ",%.5f", r->T[k]);
            }
            for (k = 0; k < 6; k++) {
                fprintf(f, ",%.6g", r->dTdt[k]);
            }
            fprintf(f, ",%.6g,%.6g", r->rate_deg_s[0], r->rate_deg_s[1]);
            for (k = 0; k < SC_N_PARAMS; k++) {
                fprintf(f, ",%.8g", r->sigma[k]);
            }
            fprintf(f, "\n");
        }
        fclose(f);
    }
    if (!quiet) {
        int worst = -1, worst_tc = -1, n_tc = 0, n_ok = 0;
        if (md) {
            printf("| parameter | sigma | sigma0 | sigma0/sigma | unit | >= 10x | most correlated with |\n"
                   "|---|---:|---:|---:|---|:---:|---|\n");
        } else {
            printf("%-20s %12s %12s %10s  %-14s %-7s %s\n", "parameter", "sigma", "sigma0",
                   "s0/sigma", "unit", "tc>=10x", "most correlated with");
        }
        for (k = 0; k < SC_N_PARAMS; k++) {
            const sc_state_info_t *inf = sc_state_info(SC_N_NAV + k);
            const double ratio = out.sigma0[k] / out.sigma[k];
            const int tc = covan_is_temp_coeff(k);
            const char *flag = tc ? (ratio >= 10.0 ? "yes" : "NO") : "";
            if (worst < 0 || ratio < out.sigma0[worst] / out.sigma[worst]) {
                worst = k;
            }
            if (tc) {
                n_tc++;
                n_ok += ratio >= 10.0;
                if (worst_tc < 0 || ratio < out.sigma0[worst_tc] / out.sigma[worst_tc]) {
                    worst_tc = k;
                }
            }
            if (md) {
                printf("| %s | %.4g | %.4g | %.1f | %s | %s | %s (%+.2f) |\n", inf->name,
                       out.sigma[k], out.sigma0[k], ratio, inf->eng_unit, flag,
                       out.corr_with[k] >= 0 ? sc_state_info(SC_N_NAV + out.corr_with[k])->name
                                             : "-",
                       out.corr[k]);
            } else {
                printf("%-20s %12.4g %12.4g %10.2f  %-14s %-7s %s (%+.2f)\n", inf->name,
                       out.sigma[k], out.sigma0[k], ratio, inf->eng_unit, flag,
                       out.corr_with[k] >= 0 ? sc_state_info(SC_N_NAV + out.corr_with[k])->name
                                             : "-",
                       out.corr[k]);
            }
        }
        printf("%stemperature coefficients >= 10x: %d of %d; limiting parameter: %s "
               "(ratio %.2f); worst temperature coefficient: %s (%.2f)\n",
               md ? "\n" : "", n_ok, n_tc, sc_state_info(SC_N_NAV + worst)->name,
               out.sigma0[worst] / out.sigma[worst],
               sc_state_info(SC_N_NAV + worst_tc)->name,
               out.sigma0[worst_tc] / out.sigma[worst_tc]);
        printf("%scycles %u, measurements used %u, rejected %u, deferred %u, numeric %u\n",
               md ? "\n" : "", out.cnt.cycles, out.cnt.meas_used, out.cnt.meas_rejected,
               out.cnt.meas_deferred, out.cnt.numeric_errors);
    }
    printf("%ssimulated %.1f s (plan %.1f s) in %.3f s wall: %.2f simulated h per s\n",
           md ? "\n" : "", out.sim_s, out.plan_s, out.wall_s,
           out.sim_s / 3600.0 / (out.wall_s > 0 ? out.wall_s : 1e-9));
    covan_out_free(&out);
    return 0;
}

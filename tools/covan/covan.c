/* covan - covariance analysis of a calibration experiment with the library's
 * own filter (tools/covan/covan_core.h). See `covan --help`. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include "covan_opt.h"

static void usage(void)
{
    puts("usage: covan [options]");
    covan_opts_usage(stdout);
    puts("  --csv FILE                  time series: t, T[6], dT/dt[6], table rates, sigmas\n"
         "  --write-sigmas FILE         final sigmas, one \"name sigma\" line per parameter\n"
         "                              (engineering units; a target for covan_opt)\n"
         "  --md                        final table as Markdown\n"
         "  --print-plan                list the plan's segments (operator / generator form)\n"
         "  --quiet                     no table (speed line only)");
}

int main(int argc, char **argv)
{
    covan_opts_t o;
    covan_out_t out;
    const char *csv = NULL;
    const char *sig_file = NULL;
    int md = 0, quiet = 0, print_plan = 0, i, k, rc;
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
        } else if ((rc = covan_parse_opt(&o, argc, argv, &i)) != 0) {
            if (rc < 0) {
                return 2;
            }
        } else if (ARG("--write-sigmas")) {
            sig_file = v;
        } else if (ARG("--csv")) {
            csv = v;
        } else {
            fprintf(stderr, "covan: unknown or incomplete option %s (--help)\n", a);
            return 2;
        }
#undef ARG
    }
    if (print_plan && covan_print_plan(stdout, &o) != 0) {
        /* the plan in a form an operator (and sc_gen's segment list) can follow */
        fprintf(stderr, "covan: invalid plan\n");
        return 1;
    }
    if (covan_run(&o, &out, NULL, NULL) != 0) {
        fprintf(stderr, "covan: run failed (invalid plan or configuration)\n");
        return 1;
    }
    if (sig_file != NULL && covan_write_sigmas(sig_file, &out) != 0) {
        perror(sig_file);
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

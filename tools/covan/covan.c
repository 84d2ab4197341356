/* covan - covariance analysis of a calibration experiment with the library's
 * own filter (tools/covan/covan_core.h). See `covan --help`. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include "covan_opt.h"

typedef struct {
    const char *csv, *sig_file;
    int md, quiet, print_plan;
} covan_cli_t;

#define PATH_CHARS 4096.0

/* The time series: t, T[6], dT/dt[6], table rates, sigmas. */
static int write_csv(const char *path, const covan_out_t *out)
{
    FILE *f = fopen(path, "w");
    int i, k;
    if (f == NULL) {
        perror(path);
        return -1;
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
    for (i = 0; i < out->n; i++) {
        const covan_rec_t *r = &out->rec[i];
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
    return 0;
}

static double ratio_of(const covan_out_t *out, int k)
{
    return out->sigma0[k] / out->sigma[k];
}

/* The final table (text or Markdown) and its summary lines. */
static void print_table(const covan_out_t *out, int md)
{
    int worst = -1, worst_tc = -1, n_tc = 0, n_ok = 0, k;
    if (md) {
        printf("| parameter | sigma | sigma0 | sigma0/sigma | unit | >= 10x | most correlated with |\n"
               "|---|---:|---:|---:|---|:---:|---|\n");
    } else {
        printf("%-20s %12s %12s %10s  %-14s %-7s %s\n", "parameter", "sigma", "sigma0",
               "s0/sigma", "unit", "tc>=10x", "most correlated with");
    }
    for (k = 0; k < SC_N_PARAMS; k++) {
        const sc_state_info_t *inf = sc_state_info(SC_N_NAV + k);
        const double ratio = ratio_of(out, k);
        const int tc = covan_is_temp_coeff(k);
        const char *flag = tc ? (ratio >= 10.0 ? "yes" : "NO") : "";
        const char *corr =
            out->corr_with[k] >= 0 ? sc_state_info(SC_N_NAV + out->corr_with[k])->name : "-";
        if (worst < 0 || ratio < ratio_of(out, worst)) {
            worst = k;
        }
        n_tc += tc;
        n_ok += tc && ratio >= 10.0;
        if (tc && (worst_tc < 0 || ratio < ratio_of(out, worst_tc))) {
            worst_tc = k;
        }
        printf(md ? "| %s | %.4g | %.4g | %.1f | %s | %s | %s (%+.2f) |\n"
                  : "%-20s %12.4g %12.4g %10.2f  %-14s %-7s %s (%+.2f)\n",
               inf->name, out->sigma[k], out->sigma0[k], ratio, inf->unit->eng_unit, flag, corr,
               out->corr[k]);
    }
    printf("%stemperature coefficients >= 10x: %d of %d; limiting parameter: %s "
           "(ratio %.2f); worst temperature coefficient: %s (%.2f)\n",
           md ? "\n" : "", n_ok, n_tc, sc_state_info(SC_N_NAV + worst)->name,
           ratio_of(out, worst), sc_state_info(SC_N_NAV + worst_tc)->name,
           ratio_of(out, worst_tc));
    printf("%scycles %u, measurements used %u, rejected %u, deferred %u, numeric %u\n",
           md ? "\n" : "", out->cnt.cycles, out->cnt.meas_used, out->cnt.meas_rejected,
           out->cnt.meas_deferred, out->cnt.numeric_errors);
}

int main(int argc, char **argv)
{
    covan_opts_t o;
    covan_out_t out;
    covan_cli_t c = {NULL, NULL, 0, 0, 0};
    sch_opt_t plan[COVAN_N_OPTS];
    const sch_opt_t own[] = {
        {SCH_OPT("--csv", SCH_OPT_STRING, 1, PATH_CHARS, &c.csv, "FILE",
                 "time series: t, T[6], dT/dt[6], table rates, sigmas")},
        {SCH_OPT("--write-sigmas", SCH_OPT_STRING, 1, PATH_CHARS, &c.sig_file, "FILE",
                 "final sigmas, one \"name sigma\" line per parameter\n"
                 "(engineering units; a target for covan_opt)")},
        {SCH_OPT("--md", SCH_OPT_SET, 0, 0, &c.md, NULL, "final table as Markdown")},
        {SCH_OPT("--print-plan", SCH_OPT_SET, 0, 0, &c.print_plan, NULL,
                 "list the plan's segments (operator / generator form)")},
        {SCH_OPT("--quiet", SCH_OPT_SET, 0, 0, &c.quiet, NULL, "no table (speed line only)")},
        {SCH_OPT_END},
    };
    const sch_opt_t *const tabs[] = {plan, own, NULL};
    int rc;
    covan_opts_default(&o);
    covan_opt_rows(&o, plan);
    rc = sch_opts_cli("covan", "usage: covan [options]\n"
                      "Numbers in [min, max] are the ranges the options accept.",
                      COVAN_USAGE_COL, tabs, argc, argv, NULL, 0, NULL);
    if (rc != SCH_OPTS_OK) {
        return rc == SCH_OPTS_HELP ? 0 : 2;
    }
    if (c.print_plan && covan_print_plan(stdout, &o) != 0) {
        /* the plan in a form an operator (and sc_gen's segment list) can follow */
        fprintf(stderr, "covan: invalid plan\n");
        return 1;
    }
    if (covan_run(&o, &out, NULL, NULL) != 0) {
        fprintf(stderr, "covan: run failed (invalid plan or configuration)\n");
        return 1;
    }
    if (c.sig_file != NULL && covan_write_sigmas(c.sig_file, &out) != 0) {
        perror(c.sig_file);
        return 1;
    }
    if (c.csv != NULL && write_csv(c.csv, &out) != 0) {
        return 1;
    }
    if (!c.quiet) {
        print_table(&out, c.md);
    }
    printf("%ssimulated %.1f s (plan %.1f s) in %.3f s wall: %.2f simulated h per s\n",
           c.md ? "\n" : "", out.sim_s, out.plan_s, out.wall_s,
           out.sim_s / 3600.0 / (out.wall_s > 0 ? out.wall_s : 1e-9));
    covan_out_free(&out);
    return 0;
}

/* covan_mc - consistency of the covariance tool against a Monte Carlo of
 * real runs: host_sim --out JSON files (one per generator seed, the same
 * plan and profile) against covan's sigmas for that plan.
 *
 *   covan_mc [covan plan options] [--md] [--label TEXT] RUN.json ...
 *
 * Per parameter: RMS over the runs of (estimate - truth), covan's final
 * sigma, their ratio, and the 95 % band of that ratio for N runs if covan's
 * sigma is right and the errors are Gaussian with mean 0:
 * sqrt(chi2_{N,0.025} / N) .. sqrt(chi2_{N,0.975} / N). Also the mean error
 * over covan's sigma (band +-1.96 / sqrt(N)) and the mean of host_sim's own
 * final sigma over covan's. Per group (acc.bias, acc.gamma, ...): how many
 * parameters are inside the band, and the pooled ratio. tools/covan/
 * montecarlo.sh runs the generator and host_sim (make montecarlo). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "covan_core.h"

#define NP SC_N_PARAMS

/* ---- chi-square quantiles: regularised lower incomplete gamma P(a, x) */
static double gamma_p(double a, double x)
{
    double gln, sum, del, ap, b, c, d, h, an;
    int n;
    if (x <= 0.0) {
        return 0.0;
    }
    gln = lgamma(a);
    if (x < a + 1.0) { /* series */
        ap = a;
        sum = del = 1.0 / a;
        for (n = 0; n < 1000; n++) {
            ap += 1.0;
            del *= x / ap;
            sum += del;
            if (fabs(del) < fabs(sum) * 1e-15) {
                break;
            }
        }
        return sum * exp(-x + a * log(x) - gln);
    }
    /* continued fraction for Q (Lentz) */
    b = x + 1.0 - a;
    c = 1.0 / 1e-300;
    d = 1.0 / b;
    h = d;
    for (n = 1; n < 1000; n++) {
        an = -n * (n - a);
        b += 2.0;
        d = an * d + b;
        if (fabs(d) < 1e-300) {
            d = 1e-300;
        }
        c = b + an / c;
        if (fabs(c) < 1e-300) {
            c = 1e-300;
        }
        d = 1.0 / d;
        del = d * c;
        h *= del;
        if (fabs(del - 1.0) < 1e-15) {
            break;
        }
    }
    return 1.0 - exp(-x + a * log(x) - gln) * h;
}

/* x with P(chi2_k <= x) = p */
static double chi2_quantile(double k, double p)
{
    double lo = 0.0, hi = k + 20.0 * sqrt(2.0 * k) + 50.0;
    int it;
    for (it = 0; it < 200; it++) {
        const double m = 0.5 * (lo + hi);
        if (gamma_p(0.5 * k, 0.5 * m) < p) {
            lo = m;
        } else {
            hi = m;
        }
    }
    return 0.5 * (lo + hi);
}

/* P(X >= k), X ~ Binomial(n, p) */
static double binom_tail(int n, double p, int k)
{
    double s = 0.0;
    int j;
    for (j = k; j <= n; j++) {
        s += exp(lgamma(n + 1.0) - lgamma(j + 1.0) - lgamma(n - j + 1.0) + j * log(p)
                 + (n - j) * log1p(-p));
    }
    return s > 1.0 ? 1.0 : s;
}

/* ---- host_sim --out JSON (INTERFACES.md): the first unit's parameters */
static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    char *b;
    long n;
    if (f == NULL) {
        return NULL;
    }
    if (fseek(f, 0, SEEK_END) != 0 || (n = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) != 0) {
        fclose(f);
        return NULL;
    }
    b = malloc((size_t)n + 1);
    if (b != NULL && fread(b, 1, (size_t)n, f) != (size_t)n) {
        free(b);
        b = NULL;
    }
    if (b != NULL) {
        b[n] = '\0';
    }
    fclose(f);
    return b;
}

/* number after "key": inside [p, end); 0 if found */
static int key_num(const char *p, const char *end, const char *key, double *v)
{
    char pat[64];
    const char *q;
    snprintf(pat, sizeof pat, "\"%s\"", key);
    for (q = strstr(p, pat); q != NULL && q < end; q = strstr(q + 1, pat)) {
        const char *r = q + strlen(pat);
        char *e;
        while (*r == ' ' || *r == '\t' || *r == '\n' || *r == '\r') {
            r++;
        }
        if (*r != ':') {
            continue;
        }
        *v = strtod(r + 1, &e);
        return e == r + 1 ? -1 : 0;
    }
    return -1;
}

typedef struct {
    double est, sig, sig0, truth; /* SI */
    int have;
} jpar_t;

static int read_run(const char *path, jpar_t par[NP])
{
    char *b = slurp(path), *p;
    int n = 0, k;
    if (b == NULL) {
        return -1;
    }
    memset(par, 0, NP * sizeof *par);
    p = strstr(b, "\"parameters\"");
    while (p != NULL && (p = strstr(p, "\"name\"")) != NULL) {
        char name[96];
        const char *q = strchr(p + 6, '"'), *end;
        size_t l;
        if (q == NULL) {
            break;
        }
        q++;
        end = strchr(q, '"');
        if (end == NULL || (l = (size_t)(end - q)) >= sizeof name) {
            break;
        }
        memcpy(name, q, l);
        name[l] = '\0';
        p = (char *)end;
        end = strchr(p, '}');
        if (end == NULL) {
            break;
        }
        k = sc_state_index(name) - SC_N_NAV;
        if (k >= 0 && k < NP && !par[k].have) {
            jpar_t *j = &par[k];
            if (key_num(p, end, "estimate", &j->est) == 0 && key_num(p, end, "sigma", &j->sig) == 0
                && key_num(p, end, "sigma0", &j->sig0) == 0
                && key_num(p, end, "truth", &j->truth) == 0) {
                j->have = 1;
                n++;
            }
        } else if (k >= 0 && k < NP) {
            break; /* the next unit */
        }
    }
    free(b);
    return n;
}

static void group_of(const char *name, char *g, size_t n)
{
    const char *d = strrchr(name, '.');
    size_t l = d ? (size_t)(d - name) : strlen(name);
    if (l >= n) {
        l = n - 1;
    }
    memcpy(g, name, l);
    g[l] = '\0';
}

/* The runs' errors, per parameter (SI units over covan's engineering ones). */
typedef struct {
    double s2[NP], sum[NP], fsig[NP];
    int cnt[NP];
    int nrun;
} mc_acc_t;

static int accumulate(char **files, int nfiles, const covan_out_t *out, mc_acc_t *m)
{
    double si[NP];
    int i, k;
    for (k = 0; k < NP; k++) {
        si[k] = (double)sc_state_info(SC_N_NAV + k)->unit->si_per_unit;
    }
    for (i = 0; i < nfiles; i++) {
        jpar_t par[NP];
        if (read_run(files[i], par) <= 0) {
            fprintf(stderr, "covan_mc: %s: no parameters with estimate, sigma and truth\n",
                    files[i]);
            return 1;
        }
        for (k = 0; k < NP; k++) {
            double e;
            if (!par[k].have) {
                continue;
            }
            e = (par[k].est - par[k].truth) / si[k];
            m->s2[k] += e * e;
            m->sum[k] += e;
            m->fsig[k] += par[k].sig / si[k];
            m->cnt[k]++;
            if (fabs(par[k].sig0 / si[k] - out->sigma0[k]) > 1e-6 * out->sigma0[k]) {
                fprintf(stderr, "covan_mc: %s: %s a priori sigma differs from covan's "
                        "(another grade?)\n", files[i], sc_state_info(SC_N_NAV + k)->name);
                return 1;
            }
        }
        m->nrun++;
    }
    return 0;
}

/* The summary over the parameters and their groups (acc.bias, ...). */
typedef struct {
    char gname[32][48];
    int gn, gin[32], gtot[32];
    double gs2[32];
    int n_in, n_hi, n_lo, n_p, n_bias;
    double pooled, hs_dev, lo, hi, bias_b;
    char outl[4096];
    size_t ol;
} mc_sum_t;

static void add_outside(mc_sum_t *u, const char *name, double r)
{
    int w = snprintf(u->outl + u->ol, sizeof u->outl - u->ol, "%s%s %.2f", u->ol ? ", " : "",
                     name, r);
    if (w > 0 && (size_t)w < sizeof u->outl - u->ol) {
        u->ol += (size_t)w;
    }
}

static void add_to_group(mc_sum_t *u, const char *name, int in, double r)
{
    char g[48];
    int j;
    group_of(name, g, sizeof g);
    for (j = 0; j < u->gn && strcmp(u->gname[j], g) != 0; j++) {
    }
    if (j == u->gn && u->gn < 32) {
        strcpy(u->gname[u->gn++], g);
    }
    u->gtot[j]++;
    u->gin[j] += in;
    u->gs2[j] += r * r;
}

/* One parameter's row, and its share of the summary. */
static void param_row(mc_sum_t *u, const mc_acc_t *m, const covan_out_t *out, int k, int md)
{
    const char *name = sc_state_info(SC_N_NAV + k)->name;
    const char *unit = sc_state_info(SC_N_NAV + k)->unit->eng_unit;
    const double rms = sqrt(m->s2[k] / m->cnt[k]);
    const double r = rms / out->sigma[k];
    const double mb = m->sum[k] / m->cnt[k] / out->sigma[k];
    const double fr = m->fsig[k] / m->cnt[k] / out->sigma[k];
    const int high = r > u->hi, low = r < u->lo, in = !high && !low;
    const int biased = fabs(mb) > u->bias_b;
    u->n_p++;
    u->n_in += in;
    u->n_hi += high;
    u->n_lo += low;
    u->n_bias += biased;
    u->pooled += r * r;
    u->hs_dev = fmax(u->hs_dev, fabs(fr - 1.0));
    if (!in) {
        add_outside(u, name, r);
    }
    add_to_group(u, name, in, r);
    if (md) {
        printf("| %s | %.4g %s | %.4g | %.3f | %s | %+.3f%s | %.4f |\n", name, out->sigma[k], unit,
               rms, r, high ? "**high**" : (low ? "**low**" : "in"), mb, biased ? " (!)" : "", fr);
    } else {
        printf("%-18s %12.4g %12.4g %7.3f %-9s %+9.3f %9.4f  %s\n", name, out->sigma[k], rms, r,
               high ? "HIGH" : (low ? "LOW" : "in"), mb, fr, unit);
    }
}

/* pooled ratio of a group of k parameters: its band if their errors were
 * independent (N k degrees of freedom; they are correlated, so the real
 * band is wider) */
static void group_table(const mc_sum_t *u, int nrun, int md)
{
    int i;
    if (md) {
        printf("\n| group | parameters inside the band | pooled ratio | band if independent |\n|---|---:|---:|:---:|\n");
    } else {
        printf("\n%-16s %8s %8s  %s\n", "group", "inside", "pooled", "band(indep)");
    }
    for (i = 0; i < u->gn; i++) {
        const double dof = (double)nrun * u->gtot[i];
        const double glo = sqrt(chi2_quantile(dof, 0.025) / dof);
        const double ghi = sqrt(chi2_quantile(dof, 0.975) / dof);
        const double pr = sqrt(u->gs2[i] / u->gtot[i]);
        const int off = pr < glo || pr > ghi;
        if (md) {
            printf("| %s | %d of %d | %.3f%s | [%.3f, %.3f] |\n", u->gname[i], u->gin[i],
                   u->gtot[i], pr, off ? " (!)" : "", glo, ghi);
        } else {
            printf("%-16s %4d of %d %8.3f%s  [%.3f, %.3f]\n", u->gname[i], u->gin[i], u->gtot[i],
                   pr, off ? " !" : "  ", glo, ghi);
        }
    }
}

static void report(const mc_acc_t *m, const covan_out_t *out, const char *label, int md)
{
    static mc_sum_t u;
    const int nrun = m->nrun;
    int k;
    memset(&u, 0, sizeof u);
    /* the band for N runs */
    u.lo = sqrt(chi2_quantile(nrun, 0.025) / nrun);
    u.hi = sqrt(chi2_quantile(nrun, 0.975) / nrun);
    u.bias_b = 1.959964 / sqrt((double)nrun);
    printf("%s%s%d runs; 95 %% band of RMS(error)/sigma for %d runs: [%.3f, %.3f] "
           "(sqrt(chi2_{N,0.025}/N) .. sqrt(chi2_{N,0.975}/N)); mean(error)/sigma band +-%.3f\n",
           label, *label ? ": " : "", nrun, nrun, u.lo, u.hi, u.bias_b);
    if (md) {
        printf("\n| parameter | covan sigma | RMS(error) | ratio | band | mean error / sigma | host_sim sigma / covan sigma |\n"
               "|---|---:|---:|---:|:---:|---:|---:|\n");
    } else {
        printf("%-18s %12s %12s %7s %-9s %9s %9s  %s\n", "parameter", "covan_sigma", "rms_error",
               "ratio", "band", "mean/sig", "hs/covan", "unit");
    }
    for (k = 0; k < NP; k++) {
        if (m->cnt[k] == nrun) {
            param_row(&u, m, out, k, md);
        }
    }
    group_table(&u, nrun, md);
    printf("\nSUMMARY runs %d params %d inside %d high %d low %d band %.3f %.3f "
           "pooled %.3f mean_flagged %d p_outside %.3g hs_sigma_dev %.4f\n",
           nrun, u.n_p, u.n_in, u.n_hi, u.n_lo, u.lo, u.hi, sqrt(u.pooled / u.n_p), u.n_bias,
           binom_tail(u.n_p, 0.05, u.n_p - u.n_in), u.hs_dev);
    printf("OUTSIDE %s\n", u.ol ? u.outl : "-");
}

int main(int argc, char **argv)
{
    covan_opts_t o;
    covan_out_t out;
    const char *label = "";
    int md = 0, rc, nfiles = 0;
    char **files = calloc((size_t)argc, sizeof *files);
    static mc_acc_t m;
    sch_opt_t plan[COVAN_N_OPTS];
    const sch_opt_t own[] = {
        {SCH_OPT("--md", SCH_OPT_SET, 0, 0, &md, NULL, "tables as Markdown")},
        {SCH_OPT("--label", SCH_OPT_STRING, 0, 200, &label, "TEXT",
                 "prefix of the first line")},
        {SCH_OPT_END},
    };
    const sch_opt_t *const tabs[] = {plan, own, NULL};
    covan_opts_default(&o);
    o.every_s = 1e9;
    covan_opt_rows(&o, plan);
    rc = sch_opts_cli("covan_mc",
                      "usage: covan_mc [covan plan options] [--md] [--label TEXT] RUN.json ...\n"
                      "  RUN.json: host_sim --out files of runs of one plan and profile (sc_gen seeds);\n"
                      "  the plan options must describe the same plan (covan --help)",
                      COVAN_USAGE_COL, tabs, argc, argv, files, argc, &nfiles);
    if (rc != SCH_OPTS_OK) {
        return rc == SCH_OPTS_HELP ? 0 : 2;
    }
    if (nfiles < 2) {
        fprintf(stderr, "covan_mc: at least two run files needed\n");
        return 2;
    }
    if (covan_run(&o, &out, NULL, NULL) != 0) {
        fprintf(stderr, "covan_mc: covariance run failed\n");
        return 1;
    }
    if (accumulate(files, nfiles, &out, &m) != 0) {
        return 1;
    }
    report(&m, &out, label, md);
    covan_out_free(&out);
    free(files);
    return 0;
}

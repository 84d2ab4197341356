/* ht_util.c - support of the host tests (ht_util.h). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>
#include "ht_util.h"
#include "ht_strict_json.h"

static char g_dir[256];

static void cleanup(void)
{
    if (g_dir[0] != 0 && getenv("HOST_TEST_KEEP") == NULL) {
        char cmd[300];
        snprintf(cmd, sizeof cmd, "rm -rf '%s'", g_dir);
        if (system(cmd) != 0) {
            fprintf(stderr, "could not remove %s\n", g_dir);
        }
    }
}

const char *ht_dir(void)
{
    if (g_dir[0] == 0) {
        const char *tmp = getenv("TMPDIR");
        snprintf(g_dir, sizeof g_dir, "%s/selfcal-host-XXXXXX",
                 tmp != NULL && tmp[0] != 0 ? tmp : "/tmp");
        if (mkdtemp(g_dir) == NULL) {
            perror("mkdtemp");
            exit(1);
        }
        atexit(cleanup);
        if (getenv("HOST_TEST_KEEP") != NULL) {
            printf("    (files kept in %s)\n", g_dir);
        }
    }
    return g_dir;
}

const char *ht_path(const char *name)
{
    static char buf[8][384];
    static int k;
    char *p = buf[k++ & 7];
    snprintf(p, sizeof buf[0], "%s/%s", ht_dir(), name);
    return p;
}

int ht_sh(const char *fmt, ...)
{
    char cmd[4096];
    va_list ap;
    int st;
    va_start(ap, fmt);
    vsnprintf(cmd, sizeof cmd, fmt, ap);
    va_end(ap);
    fflush(stdout);
    st = system(cmd);
    if (st == -1 || !WIFEXITED(st)) {
        printf("    command did not exit normally: %s\n", cmd);
        return -1;
    }
    return WEXITSTATUS(st);
}

int ht_sh_bounded(int seconds, const char *fmt, ...)
{
    char cmd[3000], q[3900];
    va_list ap;
    size_t i, o = 0;
    int rc;
    va_start(ap, fmt);
    vsnprintf(cmd, sizeof cmd, fmt, ap);
    va_end(ap);
    /* sh -c '...': the command may start with VAR=value words */
    for (i = 0; cmd[i] != 0 && o + 5 < sizeof q; i++) {
        if (cmd[i] == '\'') {
            memcpy(q + o, "'\\''", 4);
            o += 4;
        } else {
            q[o++] = cmd[i];
        }
    }
    q[o] = 0;
    rc = ht_sh("timeout -s KILL %d sh -c '%s'", seconds, q);
    if (rc == 137 || rc == 124) {
        printf("    FAILED: ran past its limit of %d s and was killed: %s\n", seconds, cmd);
    }
    return rc;
}

char *ht_slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    char *buf = NULL;
    long n;
    if (f == NULL) {
        return NULL;
    }
    if (fseek(f, 0, SEEK_END) == 0 && (n = ftell(f)) >= 0 && fseek(f, 0, SEEK_SET) == 0) {
        buf = malloc((size_t)n + 1);
        if (buf != NULL && fread(buf, 1, (size_t)n, f) == (size_t)n) {
            buf[n] = 0;
            if (len != NULL) {
                *len = (size_t)n;
            }
        } else {
            free(buf);
            buf = NULL;
        }
    }
    fclose(f);
    return buf;
}

int ht_same_file(const char *a, const char *b)
{
    size_t na = 0, nb = 0;
    char *x = ht_slurp(a, &na), *y = ht_slurp(b, &nb);
    const int same = x != NULL && y != NULL && na == nb && memcmp(x, y, na) == 0;
    free(x);
    free(y);
    return same;
}

static int load_unit(const hj_t *u, ht_unit_t *out)
{
    const hj_t *ps = hj_get(u, "parameters");
    int i;
    memset(out, 0, sizeof *out);
    out->json = u;
    if (ps == NULL || ps->type != HJ_ARR || ps->n > HT_MAX_PARAMS || hj_get(u, "unit_id") == NULL ||
        hj_get(u, "t_ref") == NULL || hj_get(u, "samples") == NULL ||
        hj_get(u, "lost_samples") == NULL || hj_get(u, "rejected_samples") == NULL ||
        hj_get(u, "duration_s") == NULL) {
        return -1;
    }
    out->unit_id = (int)hj_num(u, "unit_id", -1);
    out->t_ref = hj_num(u, "t_ref", NAN);
    out->samples = (long)hj_num(u, "samples", -1);
    out->lost_samples = (long)hj_num(u, "lost_samples", -1);
    out->rejected_samples = (long)hj_num(u, "rejected_samples", -1);
    out->duration_s = hj_num(u, "duration_s", NAN);
    out->n = ps->n;
    for (i = 0; i < ps->n; i++) {
        const hj_t *p = hj_at(ps, i);
        ht_param_t *q = &out->p[i];
        q->name = hj_str(p, "name");
        if (q->name == NULL || hj_str(p, "unit") == NULL || hj_get(p, "estimate") == NULL ||
            hj_get(p, "sigma") == NULL || hj_get(p, "sigma0") == NULL) {
            return -1;
        }
        q->estimate = hj_num(p, "estimate", NAN);
        q->sigma = hj_num(p, "sigma", NAN);
        q->sigma0 = hj_num(p, "sigma0", NAN);
        q->has_truth = hj_get(p, "truth") != NULL;
        q->truth = hj_num(p, "truth", NAN);
    }
    return 0;
}

int ht_load_result(const char *path, ht_result_t *r)
{
    size_t len = 0;
    char *text = ht_slurp(path, &len);
    const hj_t *units;
    char why[256];
    int i;
    memset(r, 0, sizeof *r);
    if (text == NULL) {
        printf("    no result file %s\n", path);
        return -1;
    }
    /* every result file the tests read is checked strictly first (issue 13) */
    if (ht_json_strict(text, len, why, sizeof why) != 0) {
        printf("    %s: not strict RFC 8259 JSON / UTF-8: %s\n", path, why);
        free(text);
        return -1;
    }
    r->doc = hj_parse(text);
    free(text);
    units = hj_get(r->doc, "units");
    if (units == NULL || units->type != HJ_ARR || units->n > HT_MAX_UNITS) {
        printf("    %s: not a result (no \"units\" array)\n", path);
        return -1;
    }
    r->input = hj_get(r->doc, "input");
    r->n = units->n;
    for (i = 0; i < units->n; i++) {
        if (load_unit(hj_at(units, i), &r->unit[i]) != 0) {
            printf("    %s: unit %d lacks a key of INTERFACES.md\n", path, i);
            return -1;
        }
    }
    return 0;
}

void ht_free_result(ht_result_t *r)
{
    hj_free(r->doc);
    memset(r, 0, sizeof *r);
}

double ht_worst_z(const ht_unit_t *u, double *ss, int *n, const char **worst)
{
    double w = -1.0;
    int i;
    for (i = 0; i < u->n; i++) {
        const ht_param_t *p = &u->p[i];
        double z;
        if (!p->has_truth) {
            continue;
        }
        z = fabs(p->estimate - p->truth) / p->sigma;
        if (ss != NULL) {
            *ss += z * z;
        }
        if (n != NULL) {
            (*n)++;
        }
        if (!(z <= w)) { /* NaN counts as worst */
            w = z;
            if (worst != NULL) {
                *worst = p->name;
            }
        }
    }
    return w;
}

void ht_print_unit(const char *label, const ht_unit_t *u, double above)
{
    double ss = 0.0;
    int n = 0, i;
    const char *worst = "-";
    const double w = ht_worst_z(u, &ss, &n, &worst);
    printf("    %s unit %d: %ld samples, %ld lost, RMS |err|/sigma %.2f, worst %.2f (%s)\n", label,
           u->unit_id, u->samples, u->lost_samples, n > 0 ? sqrt(ss / n) : 0.0, w, worst);
    for (i = 0; i < u->n; i++) {
        const ht_param_t *p = &u->p[i];
        if (p->has_truth && fabs(p->estimate - p->truth) / p->sigma > above) {
            printf("      %-18s error/sigma %7.2f  sigma/sigma0 %.3g\n", p->name,
                   (p->estimate - p->truth) / p->sigma, p->sigma / p->sigma0);
        }
    }
}

/* rest_fit: a recording's rests, without a filter: a calibration's
 * consistency on them, or a batch least-squares calibration from them - the
 * cross-checks of docs/FERRARIS.md.
 *
 *   rest_fit CSV RATE_HZ --check NAME=FILE... [--list-rests]
 *   rest_fit CSV RATE_HZ [--gravity G] [--hold-acc TSV [--free NAME,...]]
 *
 * CSV: columns gyr_x gyr_y gyr_z (deg/s) and acc_x acc_y acc_z (m/s^2) by
 * name, a fixed rate. A rest: 0.1 s blocks with the mean rate below 8.5
 * deg/s, each block's mean specific force within 0.1 m/s^2 of its run's
 * first, at least 1.5 s. The link between consecutive rests: the gravity
 * direction the gyro rates carry from the middle of one to the middle of
 * the next, against the one measured there.
 *
 * --check applies each calibration (FILE: "none", host_sim's result JSON, or
 * a TSV "name value" in selfcal's names, SI; missing parameters are 0) to
 * both sensors, finds the rests in the calibrated data and prints two lines
 * per calibration: each link's angle in degrees (RMS, max, each), and the
 * calibrated |f| at the rests (every rest sees the same gravity: the
 * accelerometers alone). --list-rests also lists the rests.
 *
 * Without --check it fits the 21 parameters of the consumer model without
 * temperature (selfcal's names, INTERFACES.md: raw = (I + Gamma) f + b,
 * Gamma lower triangular; raw = (I + Theta) w + b), the rests found in the
 * raw data, as the Gauss-Newton minimum of
 *   - at every rest, the calibrated |f| against gravity G (sigma 0.1 mg; G
 *     defaults to sc_import's, normal gravity at 45 deg, 9.8062 m/s^2);
 *   - every link's angle (sigma 0.1 deg);
 *   - the consumer grade's a priori sigmas about zero (50 mg, 3 %, 2 deg/s),
 *     the prior selfcal starts from.
 * No residual asks a rest's mean rate to be zero: a hand-held rest turns
 * slowly (tenths of a deg/s), and the links integrate that turning; the gyro
 * biases are seen through the links. The residual weights are a choice, not
 * a noise model: the sigmas printed are scaled by the square root of the
 * reduced chi-square of the data residuals when that exceeds 1. --hold-acc
 * fixes the accelerometer's nine at the values of a "name value" TSV (the
 * peer's calibration, say) and fits the gyro's twelve alone: the best any
 * gyro calibration does with that accelerometer calibration; --free then
 * fits the accelerometer parameters it names too (which of the held values
 * the data reject). Prints "name value sigma" lines (SI: a TSV --check
 * reads) and '#' lines with the residuals.
 *
 * Shares no code with the library on purpose: it checks the library's
 * results. Exit 0, or 2 on bad usage or input. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define NP 21
#define MAX_RESTS 256
#define DEG (3.14159265358979323846 / 180.0)

static const char *const names[NP] = {
    "acc.bias.x", "acc.bias.y", "acc.bias.z",
    "acc.gamma.xx", "acc.gamma.yx", "acc.gamma.yy", "acc.gamma.zx", "acc.gamma.zy", "acc.gamma.zz",
    "gyro.bias.x", "gyro.bias.y", "gyro.bias.z",
    "gyro.theta.xx", "gyro.theta.xy", "gyro.theta.xz", "gyro.theta.yx", "gyro.theta.yy",
    "gyro.theta.yz", "gyro.theta.zx", "gyro.theta.zy", "gyro.theta.zz",
};
#define N_ACC 9

static const double SIG_F = 0.1e-3 * 9.80665, SIG_LINK = 0.1 * DEG;

typedef struct {
    size_t n;
    double *w, *f;      /* 3 per sample: rad/s, m/s^2; raw, or calibrated by --check */
    double *w0, *f0;    /* --check: the raw samples */
    double dt, gravity;
    size_t r0[MAX_RESTS], r1[MAX_RESTS]; /* rest k: samples [r0, r1) */
    double fm[MAX_RESTS][3]; /* raw mean specific force over each rest */
    size_t nr;
    int hold_acc;
    unsigned free_mask;  /* held parameters fitted all the same (--free) */
    double held[NP];
} fit_t;

static int die(const char *what, const char *detail)
{
    fprintf(stderr, "rest_fit: %s%s%s\n", what, detail ? ": " : "", detail ? detail : "");
    return 2;
}

/* M x = b for a 3x3 (row-major) by Cramer's rule; 0 if singular */
static int solve3(const double M[9], const double b[3], double x[3])
{
    double d = M[0] * (M[4] * M[8] - M[5] * M[7]) - M[1] * (M[3] * M[8] - M[5] * M[6])
             + M[2] * (M[3] * M[7] - M[4] * M[6]);
    double I[9];
    int i;
    if (!(fabs(d) > 1e-12)) return 0;
    I[0] = M[4] * M[8] - M[5] * M[7]; I[1] = M[2] * M[7] - M[1] * M[8]; I[2] = M[1] * M[5] - M[2] * M[4];
    I[3] = M[5] * M[6] - M[3] * M[8]; I[4] = M[0] * M[8] - M[2] * M[6]; I[5] = M[2] * M[3] - M[0] * M[5];
    I[6] = M[3] * M[7] - M[4] * M[6]; I[7] = M[1] * M[6] - M[0] * M[7]; I[8] = M[0] * M[4] - M[1] * M[3];
    for (i = 0; i < 3; i++) x[i] = (I[3 * i] * b[0] + I[3 * i + 1] * b[1] + I[3 * i + 2] * b[2]) / d;
    return 1;
}

static void acc_matrix(const double p[NP], double G[9])
{
    G[0] = 1 + p[3]; G[1] = 0;        G[2] = 0;
    G[3] = p[4];     G[4] = 1 + p[5]; G[5] = 0;
    G[6] = p[6];     G[7] = p[7];     G[8] = 1 + p[8];
}

static void gyro_matrix(const double p[NP], double T[9])
{
    int i;
    for (i = 0; i < 9; i++) T[i] = p[12 + i] + (i % 4 == 0 ? 1.0 : 0.0);
}

static void calib(const double M[9], const double bias[3], const double raw[3], double out[3])
{
    double d[3];
    d[0] = raw[0] - bias[0]; d[1] = raw[1] - bias[1]; d[2] = raw[2] - bias[2];
    if (!solve3(M, d, out)) out[0] = out[1] = out[2] = NAN;
}

/* q <- q * exp(theta / 2), Hamilton, scalar first */
static void qstep(double q[4], const double t[3])
{
    double a = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
    double c = cos(a / 2), s = a > 1e-12 ? sin(a / 2) / a : 0.5;
    double p[4], n[4], m;
    p[0] = c; p[1] = s * t[0]; p[2] = s * t[1]; p[3] = s * t[2];
    n[0] = q[0] * p[0] - q[1] * p[1] - q[2] * p[2] - q[3] * p[3];
    n[1] = q[0] * p[1] + q[1] * p[0] + q[2] * p[3] - q[3] * p[2];
    n[2] = q[0] * p[2] - q[1] * p[3] + q[2] * p[0] + q[3] * p[1];
    n[3] = q[0] * p[3] + q[1] * p[2] - q[2] * p[1] + q[3] * p[0];
    m = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2] + n[3] * n[3]);
    q[0] = n[0] / m; q[1] = n[1] / m; q[2] = n[2] / m; q[3] = n[3] / m;
}

static size_t n_resid(const fit_t *F) { return F->nr + 3 * (F->nr - 1) + NP; }

/* the weighted residuals at p; the data part first, the prior last.
 * links[k], fspread: the link angles (deg) and the |f| values, if not NULL */
static void residuals(const fit_t *F, const double p[NP], double *r, double *links, double *fmag)
{
    static const double sig0[NP] = {
        0.49, 0.49, 0.49, 0.03, 0.03, 0.03, 0.03, 0.03, 0.03,
        2 * DEG, 2 * DEG, 2 * DEG, 0.03, 0.03, 0.03, 0.03, 0.03, 0.03, 0.03, 0.03, 0.03,
    };
    double G[9], T[9], fc[MAX_RESTS][3];
    size_t k, j, m = 0;
    int i;
    acc_matrix(p, G);
    gyro_matrix(p, T);
    for (k = 0; k < F->nr; k++) {
        double mag;
        calib(G, p, F->fm[k], fc[k]);
        mag = sqrt(fc[k][0] * fc[k][0] + fc[k][1] * fc[k][1] + fc[k][2] * fc[k][2]);
        if (fmag) fmag[k] = mag;
        r[m++] = (mag - F->gravity) / SIG_F;
    }
    for (k = 0; k + 1 < F->nr; k++) {
        double q[4] = {1, 0, 0, 0}, C[9], pr[3], a[3], b[3], x[3], na, nb, s;
        size_t from = (F->r0[k] + F->r1[k]) / 2, to = (F->r0[k + 1] + F->r1[k + 1]) / 2;
        for (j = from; j < to; j++) {
            double wc[3], t[3];
            calib(T, p + 9, F->w + 3 * j, wc);
            for (i = 0; i < 3; i++) t[i] = wc[i] * F->dt;
            qstep(q, t);
        }
        /* f_next = C(q)^T f_this */
        C[0] = q[0] * q[0] + q[1] * q[1] - q[2] * q[2] - q[3] * q[3];
        C[1] = 2 * (q[1] * q[2] - q[0] * q[3]); C[2] = 2 * (q[1] * q[3] + q[0] * q[2]);
        C[3] = 2 * (q[1] * q[2] + q[0] * q[3]);
        C[4] = q[0] * q[0] - q[1] * q[1] + q[2] * q[2] - q[3] * q[3];
        C[5] = 2 * (q[2] * q[3] - q[0] * q[1]); C[6] = 2 * (q[1] * q[3] - q[0] * q[2]);
        C[7] = 2 * (q[2] * q[3] + q[0] * q[1]);
        C[8] = q[0] * q[0] - q[1] * q[1] - q[2] * q[2] + q[3] * q[3];
        for (i = 0; i < 3; i++) pr[i] = C[i] * fc[k][0] + C[3 + i] * fc[k][1] + C[6 + i] * fc[k][2];
        na = sqrt(pr[0] * pr[0] + pr[1] * pr[1] + pr[2] * pr[2]);
        nb = sqrt(fc[k + 1][0] * fc[k + 1][0] + fc[k + 1][1] * fc[k + 1][1] + fc[k + 1][2] * fc[k + 1][2]);
        for (i = 0; i < 3; i++) { a[i] = pr[i] / na; b[i] = fc[k + 1][i] / nb; }
        x[0] = a[1] * b[2] - a[2] * b[1]; x[1] = a[2] * b[0] - a[0] * b[2]; x[2] = a[0] * b[1] - a[1] * b[0];
        s = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
        if (links) links[k] = atan2(s, a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) / DEG;
        for (i = 0; i < 3; i++) r[m++] = x[i] / SIG_LINK;
    }
    for (i = 0; i < NP; i++) r[m++] = p[i] / sig0[i];
}

static int held(const fit_t *F, int i)
{
    return F->hold_acc && i < N_ACC && !(F->free_mask & (1u << i));
}

/* --free NAME,...: accelerometer parameter names; 2 for another */
static int parse_free(fit_t *F, char *list)
{
    char *tok;
    int i;
    for (tok = strtok(list, ","); tok != NULL; tok = strtok(NULL, ",")) {
        for (i = 0; i < N_ACC && strcmp(tok, names[i]) != 0; i++) {
        }
        if (i == N_ACC) {
            return die("--free: not an accelerometer parameter", tok);
        }
        F->free_mask |= 1u << i;
    }
    return 0;
}

/* Cholesky of the n x n A in place (lower); 0 if not positive definite */
static int chol(double *A, int n)
{
    int i, j, k;
    for (j = 0; j < n; j++) {
        double d = A[j * n + j];
        for (k = 0; k < j; k++) d -= A[j * n + k] * A[j * n + k];
        if (!(d > 0)) return 0;
        A[j * n + j] = sqrt(d);
        for (i = j + 1; i < n; i++) {
            double s = A[i * n + j];
            for (k = 0; k < j; k++) s -= A[i * n + k] * A[j * n + k];
            A[i * n + j] = s / A[j * n + j];
        }
    }
    return 1;
}

static void chol_solve(const double *L, int n, double *x)
{
    int i, k;
    for (i = 0; i < n; i++) {
        for (k = 0; k < i; k++) x[i] -= L[i * n + k] * x[k];
        x[i] /= L[i * n + i];
    }
    for (i = n - 1; i >= 0; i--) {
        for (k = i + 1; k < n; k++) x[i] -= L[k * n + i] * x[k];
        x[i] /= L[i * n + i];
    }
}

static int read_csv(fit_t *F, const char *path)
{
    static const char *const cols[6] = {"gyr_x", "gyr_y", "gyr_z", "acc_x", "acc_y", "acc_z"};
    FILE *fp = fopen(path, "r");
    char line[4096];
    int idx[6] = {-1, -1, -1, -1, -1, -1}, c, i;
    size_t cap = 0, lineno = 1;
    if (!fp) return die(path, strerror(errno));
    if (!fgets(line, sizeof line, fp)) { fclose(fp); return die(path, "empty"); }
    {
        char *tok = strtok(line, ",\r\n");
        for (c = 0; tok; c++, tok = strtok(NULL, ",\r\n"))
            for (i = 0; i < 6; i++)
                if (strcmp(tok, cols[i]) == 0) idx[i] = c;
    }
    for (i = 0; i < 6; i++)
        if (idx[i] < 0) { fclose(fp); return die(path, "needs columns gyr_x gyr_y gyr_z acc_x acc_y acc_z"); }
    while (fgets(line, sizeof line, fp)) {
        double v[64];
        char *s = line, *e;
        int got = 0; /* fields 0 .. got - 1 parsed */
        lineno++;
        for (c = 0; c < 64; c++) {
            v[c] = strtod(s, &e);
            if (e == s) break;
            got = c + 1;
            s = e;
            if (*s == ',') s++;
            else break;
        }
        for (i = 0; i < 6; i++)
            if (idx[i] >= got || !isfinite(v[idx[i]])) {
                fclose(fp);
                fprintf(stderr, "rest_fit: %s:%zu: a column is missing or not a number\n", path, lineno);
                return 2;
            }
        if (F->n == cap) {
            double *w2, *f2;
            cap = cap ? 2 * cap : 4096;
            w2 = realloc(F->w, 3 * cap * sizeof *F->w);
            F->w = w2 ? w2 : F->w;
            f2 = realloc(F->f, 3 * cap * sizeof *F->f);
            F->f = f2 ? f2 : F->f;
            if (!w2 || !f2) { fclose(fp); return die("out of memory", NULL); }
        }
        for (i = 0; i < 3; i++) {
            F->w[3 * F->n + (size_t)i] = v[idx[i]] * DEG;
            F->f[3 * F->n + (size_t)i] = v[idx[3 + i]];
        }
        F->n++;
    }
    fclose(fp);
    return 0;
}

/* the rests of F->w, F->f (see the top) */
static void find_rests(fit_t *F)
{
    const size_t B = 10;
    size_t s, j, run = 0, st = 0;
    double ref[3] = {0, 0, 0};
    int i;
    F->nr = 0;
    for (s = 0; s + B <= F->n; s += B) {
        double w[3] = {0, 0, 0}, f[3] = {0, 0, 0};
        int slow, still;
        for (j = s; j < s + B; j++)
            for (i = 0; i < 3; i++) { w[i] += F->w[3 * j + (size_t)i] / (double)B; f[i] += F->f[3 * j + (size_t)i] / (double)B; }
        slow = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) < 8.5 * DEG;
        still = slow && (run == 0 || sqrt((f[0] - ref[0]) * (f[0] - ref[0]) + (f[1] - ref[1]) * (f[1] - ref[1])
                                          + (f[2] - ref[2]) * (f[2] - ref[2])) < 0.1);
        if (still) {
            if (run == 0) { st = s; memcpy(ref, f, sizeof ref); }
            run++;
        } else {
            if (run >= 15 && F->nr < MAX_RESTS) { F->r0[F->nr] = st; F->r1[F->nr] = st + run * B; F->nr++; }
            run = 0;
            if (slow) { run = 1; st = s; memcpy(ref, f, sizeof ref); }
        }
    }
    if (run >= 15 && F->nr < MAX_RESTS) { F->r0[F->nr] = st; F->r1[F->nr] = st + run * B; F->nr++; }
    for (s = 0; s < F->nr; s++) {
        double nn = (double)(F->r1[s] - F->r0[s]);
        for (i = 0; i < 3; i++) {
            F->fm[s][i] = 0;
            for (j = F->r0[s]; j < F->r1[s]; j++) F->fm[s][i] += F->f[3 * j + (size_t)i] / nn;
        }
    }
}

/* The 21 values of a calibration file into p (0 where absent), which ones in
 * *got (bit i: names[i]): a TSV "name value", or host_sim's result JSON (a
 * line with "name": "..." and "estimate": ...). */
static int read_params(const char *path, double p[NP], unsigned *got)
{
    FILE *fp = fopen(path, "r");
    char line[1024], name[128];
    double v;
    int i;
    if (!fp) return die(path, strerror(errno));
    *got = 0;
    for (i = 0; i < NP; i++) p[i] = 0;
    while (fgets(line, sizeof line, fp)) {
        const char *n = strstr(line, "\"name\": \""), *e = strstr(line, "\"estimate\": ");
        if (n && e) {
            if (sscanf(n + 9, "%127[^\"]", name) != 1 || sscanf(e + 12, "%lf", &v) != 1) continue;
        } else if (line[0] == '#' || sscanf(line, "%127s %lf", name, &v) != 2) {
            continue;
        }
        for (i = 0; i < NP; i++)
            if (strcmp(name, names[i]) == 0) { p[i] = v; *got |= 1u << i; }
    }
    fclose(fp);
    return 0;
}

static int read_hold(fit_t *F, const char *path)
{
    unsigned got;
    int st = read_params(path, F->held, &got);
    if (st != 0) return st;
    if ((got & ((1u << N_ACC) - 1)) != (1u << N_ACC) - 1)
        return die(path, "needs all nine acc.bias and acc.gamma values");
    F->hold_acc = 1;
    return 0;
}

/* --check NAME=FILE: F->w, F->f := the raw samples calibrated by FILE's
 * values; the rests and links found in them; two lines printed (three and
 * more with list). */
static int check(fit_t *F, const char *spec, int list)
{
    const char *eq = strchr(spec, '=');
    double p[NP] = {0}, zero[NP] = {0}, G[9], T[9], *r, links[MAX_RESTS], fmag[MAX_RESTS];
    double lr = 0, lmax = 0, fm = 0, fs = 0;
    unsigned got = 0;
    char name[64];
    size_t j, k;
    int st;
    if (eq == NULL || eq == spec || (size_t)(eq - spec) >= sizeof name)
        return die("--check needs NAME=FILE", spec);
    memcpy(name, spec, (size_t)(eq - spec));
    name[eq - spec] = 0;
    if (strcmp(eq + 1, "none") != 0 && (st = read_params(eq + 1, p, &got)) != 0) return st;
    acc_matrix(p, G);
    gyro_matrix(p, T);
    for (j = 0; j < F->n; j++) {
        calib(T, p + 9, F->w0 + 3 * j, F->w + 3 * j);
        calib(G, p, F->f0 + 3 * j, F->f + 3 * j);
    }
    find_rests(F);
    if (F->nr < 2) return die("fewer than 2 rests found with the calibration", spec);
    r = malloc(n_resid(F) * sizeof *r);
    if (r == NULL) return die("out of memory", NULL);
    residuals(F, zero, r, links, fmag); /* the data are calibrated already */
    free(r);
    for (k = 0; k + 1 < F->nr; k++) {
        lr += links[k] * links[k];
        lmax = links[k] > lmax ? links[k] : lmax;
    }
    printf("%-8s %zu motions between %zu rests: RMS %.3f deg, max %.3f deg; each:", name, F->nr - 1,
           F->nr, sqrt(lr / (double)(F->nr - 1)), lmax);
    for (k = 0; k + 1 < F->nr; k++) printf(" %.2f", links[k]);
    printf("\n");
    for (k = 0; k < F->nr; k++) {
        if (list)
            printf("rest %zu: t %.1f..%.1f s, f %.3f %.3f %.3f\n", k + 1, (double)F->r0[k] * F->dt,
                   (double)F->r1[k] * F->dt, F->fm[k][0], F->fm[k][1], F->fm[k][2]);
        fm += fmag[k] / (double)F->nr;
    }
    for (k = 0; k < F->nr; k++) fs += (fmag[k] - fm) * (fmag[k] - fm) / (double)F->nr;
    printf("%-8s |f| at the %zu rests: mean %.5f m/s^2, spread (std) %.3f mg; each, mg from the mean:",
           name, F->nr, fm, sqrt(fs) / 9.80665e-3);
    for (k = 0; k < F->nr; k++) printf(" %+.2f", (fmag[k] - fm) / 9.80665e-3);
    printf("\n");
    return 0;
}

int main(int argc, char **argv)
{
    static fit_t F;
    double p[NP] = {0}, *r, *r2, *J, A[NP * NP], g[NP], *links, fmag[MAX_RESTS];
    size_t m, k, nd;
    int a, i, j, it, free_idx[NP], nf = 0, st = 0, checks = 0, list = 0;
    char *end;
    if (argc < 3)
        return die("usage: rest_fit CSV RATE_HZ --check NAME=FILE... [--list-rests] | "
                   "rest_fit CSV RATE_HZ [--gravity G] [--hold-acc TSV [--free NAME,...]]", NULL);
    F.gravity = 9.806199; /* sc_import's default: normal gravity at 45 deg */
    F.dt = strtod(argv[2], &end);
    if (*end || !(F.dt > 0)) return die("RATE_HZ must be a positive number", argv[2]);
    F.dt = 1.0 / F.dt;
    for (a = 3; a < argc; a++) {
        if (strcmp(argv[a], "--gravity") == 0 && a + 1 < argc) {
            F.gravity = strtod(argv[++a], &end);
            if (*end || !(F.gravity > 1 && F.gravity < 20)) return die("--gravity: 1..20 m/s^2", argv[a]);
        } else if (strcmp(argv[a], "--hold-acc") == 0 && a + 1 < argc) {
            if ((st = read_hold(&F, argv[++a])) != 0) return st;
        } else if (strcmp(argv[a], "--free") == 0 && a + 1 < argc) {
            if ((st = parse_free(&F, argv[++a])) != 0) return st;
        } else if (strcmp(argv[a], "--check") == 0 && a + 1 < argc) {
            checks++;
            a++;
        } else if (strcmp(argv[a], "--list-rests") == 0) {
            list = 1;
        } else
            return die("unknown argument", argv[a]);
    }
    if (F.free_mask && !F.hold_acc) return die("--free needs --hold-acc", NULL);
    if (checks > 0 && F.hold_acc) return die("--check takes no --hold-acc", NULL);
    if (checks > 0) {
        if ((st = read_csv(&F, argv[1])) != 0) goto done_check;
        F.w0 = F.w;
        F.f0 = F.f;
        F.w = malloc(3 * F.n * sizeof *F.w);
        F.f = malloc(3 * F.n * sizeof *F.f);
        if (!F.w || !F.f) {
            st = die("out of memory", NULL);
            goto done_check;
        }
        for (a = 3; a < argc && st == 0; a++)
            if (strcmp(argv[a], "--check") == 0) st = check(&F, argv[++a], list);
done_check:
        free(F.w); free(F.f); free(F.w0); free(F.f0);
        return st;
    }
    if (list) return die("--list-rests goes with --check", NULL);
    if ((st = read_csv(&F, argv[1])) != 0 || (find_rests(&F), F.nr < 3)) {
        free(F.w);
        free(F.f);
        return st != 0 ? st : die("fewer than 3 rests found", argv[1]);
    }
    for (i = 0; i < NP; i++) {
        if (held(&F, i)) p[i] = F.held[i];
        else free_idx[nf++] = i;
    }
    m = n_resid(&F);
    nd = m - NP;
    r = malloc(m * sizeof *r); r2 = malloc(m * sizeof *r2);
    J = malloc(m * NP * sizeof *J); links = malloc(F.nr * sizeof *links);
    if (!r || !r2 || !J || !links) {
        st = die("out of memory", NULL);
        goto done;
    }
    for (it = 0; it < 20; it++) {
        double step = 0;
        residuals(&F, p, r, NULL, NULL);
        for (j = 0; j < nf; j++) {
            double h = 1e-7, keep = p[free_idx[j]];
            p[free_idx[j]] = keep + h;
            residuals(&F, p, r2, NULL, NULL);
            p[free_idx[j]] = keep;
            for (k = 0; k < m; k++) J[k * NP + (size_t)j] = (r2[k] - r[k]) / h;
        }
        for (i = 0; i < nf; i++) {
            g[i] = 0;
            for (k = 0; k < m; k++) g[i] -= J[k * NP + (size_t)i] * r[k];
            for (j = 0; j < nf; j++) {
                double s = 0;
                for (k = 0; k < m; k++) s += J[k * NP + (size_t)i] * J[k * NP + (size_t)j];
                A[i * nf + j] = s;
            }
        }
        if (!chol(A, nf)) {
            st = die("the normal equations are singular", NULL);
            goto done;
        }
        chol_solve(A, nf, g);
        for (i = 0; i < nf; i++) { p[free_idx[i]] += g[i]; step = fmax(step, fabs(g[i])); }
        if (step < 1e-10) break;
    }
    /* covariance: (J^T J)^-1 at the minimum, column by column */
    {
        double chi2 = 0, chi2_f = 0, scale, lr = 0, fm = 0, fs = 0, cov[NP], dof;
        residuals(&F, p, r, links, fmag);
        for (k = 0; k < nd; k++) chi2 += r[k] * r[k];
        for (k = 0; k < F.nr; k++) chi2_f += r[k] * r[k];
        /* degrees of freedom: a link's cross product has two (it is
         * perpendicular to the measured direction) */
        dof = (double)(F.nr + 2 * (F.nr - 1)) - (double)nf;
        scale = dof > 0 && chi2 / dof > 1 ? sqrt(chi2 / dof) : 1;
        for (k = 0; k + 1 < F.nr; k++) lr += links[k] * links[k];
        for (k = 0; k < F.nr; k++) fm += fmag[k] / (double)F.nr;
        for (k = 0; k < F.nr; k++) fs += (fmag[k] - fm) * (fmag[k] - fm) / (double)F.nr;
        printf("# rest_fit: %zu rests, %zu links, %s; data chi2/dof %.2f (|f| %.1f, links %.1f; "
               "sigmas below scaled by %.2f)\n", F.nr, F.nr - 1,
               !F.hold_acc ? "all 21 fitted" : F.free_mask ? "accelerometer held but --free, gyro fitted"
                                                           : "accelerometer held, gyro fitted",
               dof > 0 ? chi2 / dof : 0.0, chi2_f, chi2 - chi2_f, scale);
        printf("# links RMS %.3f deg; |f| spread (std) %.3f mg; each link:", sqrt(lr / (double)(F.nr - 1)),
               sqrt(fs) / 9.80665e-3);
        for (k = 0; k + 1 < F.nr; k++) printf(" %.2f", links[k]);
        printf("\n# name\tvalue\tsigma\n");
        for (i = 0, j = 0; i < NP; i++) {
            if (held(&F, i)) { printf("%s\t%.6g\theld\n", names[i], p[i]); continue; }
            memset(cov, 0, sizeof cov);
            cov[j] = 1;
            chol_solve(A, nf, cov);
            printf("%s\t%.6g\t%.3g\n", names[i], p[i], sqrt(cov[j]) * scale);
            j++;
        }
    }
done:
    free(r); free(r2); free(J); free(links); free(F.w); free(F.f);
    return st;
}

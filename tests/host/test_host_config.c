/* test_host_config.c - host_sim's a priori model from a configuration file
 * (--config, host_sim/hs_config.h): a good file sets exactly what it says
 * over the grade's defaults; every refusal names FILE:LINE and why; the
 * command line refuses bad files (status 2); end to end, a file that fixes
 * one group and one that tightens sigma0 show in the JSON and the
 * calibration stays within 4 sigma of the truth. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "ht_util.h"
#include "hs_config.h"
#include "sc_params.h"

#define DEGH 4.84813681109536e-6
#define MG 9.80665e-3

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
}

/* a priori sigma of a state, SI */
static double sigma_si(const sc_config_t *c, const char *name)
{
    const int i = sc_state_index(name);
    assert_true(i >= SC_N_NAV);
    return (double)c->sigma0[i] * (double)sc_state_info(i)->unit->si_per_unit;
}

static double p0_si(const sc_config_t *c, const char *name)
{
    const int i = sc_state_index(name);
    assert_true(i >= SC_N_NAV);
    return (double)c->p0[i] * (double)sc_state_info(i)->unit->si_per_unit;
}

static int close_rel(double a, double b, double tol)
{
    return fabs(a - b) <= tol * fmax(fabs(a), fabs(b));
}

static void test_good_file_sets_what_it_says(void **state)
{
    hs_config_t hc;
    sc_config_t d;
    char err[1024];
    int i;
    (void)state;
    write_file(ht_path("good.cfg"),
               "# a priori model of a better-than-nominal unit\n"
               "\n"
               "grade nav\n"
               "sigma0 acc.bias.* 0.002      # m/s^2, the whole group\n"
               "sigma0 acc.bias.z 0.001      # later lines win\n"
               "sigma0 gyro.theta.xy 1e-4\r\n"
               "p0 gyro.bias.x 2e-6\n"
               "estimate gyro.bias_tdot no\n"
               "estimate acc.scale_tc.* no\n"
               "estimate acc.scale_tc yes\n"
               "gyro_arw 2e-6\n"
               "acc_vrw 3e-4\n"
               "t_ref 20.5\n"
               "filter_period_us 200000\n"
               "gate_chi2 16\n"
               "align_s 20\n"
               "max_bridge 3\n"
               "gyrocompass no\n");
    assert_int_equal(hs_config_load(ht_path("good.cfg"), SC_GRADE_NAV, 0, &hc, err, sizeof err),
                     0);
    assert_int_equal(sc_config_default(&d, SC_GRADE_NAV), SC_OK);
    assert_int_equal(hc.grade_line, 3);
    assert_int_equal(hc.lines, 18);
    assert_true(close_rel(sigma_si(&hc.cfg, "acc.bias.x"), 0.002, 1e-6));
    assert_true(close_rel(sigma_si(&hc.cfg, "acc.bias.y"), 0.002, 1e-6));
    assert_true(close_rel(sigma_si(&hc.cfg, "acc.bias.z"), 0.001, 1e-6));
    assert_true(close_rel(sigma_si(&hc.cfg, "gyro.theta.xy"), 1e-4, 1e-6));
    assert_true(close_rel(p0_si(&hc.cfg, "gyro.bias.x"), 2e-6, 1e-6));
    assert_int_equal(hc.cfg.groups, SC_GROUP_ALL & ~SC_GROUP_GYRO_BIAS_TDOT);
    assert_true(close_rel((double)hc.cfg.gyro_arw, 2e-6, 1e-6));
    assert_true(close_rel((double)hc.cfg.acc_vrw, 3e-4, 1e-6));
    assert_true((double)hc.cfg.t_ref_c == 20.5);
    assert_int_equal(hc.cfg.filter_period_us, 200000);
    assert_true((double)hc.cfg.gate_chi2 == 16.0);
    assert_int_equal(hc.cfg.align_s, 20);
    assert_int_equal(hc.cfg.max_bridge, 3);
    assert_int_equal(hc.cfg.gyrocompass, 0);
    /* everything else is the grade's default */
    for (i = 0; i < SC_N_STATES; i++) {
        const char *nm = sc_state_info(i)->name;
        if (strncmp(nm, "acc.bias.", 9) != 0 && strcmp(nm, "gyro.theta.xy") != 0) {
            assert_true(hc.cfg.sigma0[i] == d.sigma0[i]);
        }
        if (strcmp(nm, "gyro.bias.x") != 0) {
            assert_true(hc.cfg.p0[i] == 0);
        }
    }
    assert_true(hc.cfg.dtheta_lsb == d.dtheta_lsb && hc.cfg.gravity == d.gravity);
}

static void test_grade_is_the_base(void **state)
{
    hs_config_t hc;
    sc_config_t m;
    char err[1024];
    (void)state;
    assert_int_equal(sc_config_default(&m, SC_GRADE_MEMS), SC_OK);
    write_file(ht_path("mems.cfg"), "grade mems\nsigma0 gyro.bias.y 1e-4\n");
    assert_int_equal(hs_config_load(ht_path("mems.cfg"), SC_GRADE_NAV, 0, &hc, err, sizeof err),
                     0);
    assert_int_equal(hc.cfg.grade, SC_GRADE_MEMS);
    assert_true(hc.cfg.sigma0[SC_X_GYRO_BIAS] == m.sigma0[SC_X_GYRO_BIAS]);
    assert_true(hc.cfg.gyro_arw == m.gyro_arw && hc.cfg.gyrocompass == m.gyrocompass);
    assert_true(close_rel(sigma_si(&hc.cfg, "gyro.bias.y"), 1e-4, 1e-6));
    /* without a grade line the caller's grade (--grade) is the base */
    write_file(ht_path("nograde.cfg"), "t_ref 30\n");
    assert_int_equal(
        hs_config_load(ht_path("nograde.cfg"), SC_GRADE_MEMS, 1, &hc, err, sizeof err), 0);
    assert_int_equal(hc.cfg.grade, SC_GRADE_MEMS);
    assert_int_equal(hc.grade_line, 0);
    assert_true(hc.cfg.sigma0[SC_X_ACC_BIAS] == m.sigma0[SC_X_ACC_BIAS]);
    /* an empty file is the grade's defaults */
    write_file(ht_path("empty.cfg"), "# nothing\n\n");
    assert_int_equal(hs_config_load(ht_path("empty.cfg"), SC_GRADE_MEMS, 0, &hc, err, sizeof err),
                     0);
    assert_int_equal(memcmp(&hc.cfg, &m, sizeof m), 0);
}

static void test_every_refusal_names_file_and_line(void **state)
{
    static const struct {
        const char *text;
        int line;
        const char *want;
    } bad[] = {
        {"gyro_arw 1e-6\nfoo 1\n", 2, "unknown key 'foo'"},
        {"sigma0 acc.bias.x -0.001\n", 1, "negative sigma"},
        {"sigma0 acc.bias.* -1e-3\n", 1, "negative sigma"},
        {"sigma0 acc.bias.x 0\n", 1, "zero sigma"},
        {"sigma0 acc.bias.x 1e-3x\n", 1, "not a finite number: '1e-3x'"},
        {"sigma0 acc.bias.x nan\n", 1, "not a finite number"},
        {"sigma0 acc.bias.x inf\n", 1, "not a finite number"},
        {"sigma0 acc.bias.x 1e999\n", 1, "not a finite number"},
        {"sigma0 acc.bias.x\n", 1, "a name (or GROUP.*) and a value"},
        {"sigma0 acc.bias.x 1 2\n", 1, "a name (or GROUP.*) and a value"},
        {"sigma0 acc.bias.w 1e-3\n", 1, "unknown parameter 'acc.bias.w'"},
        {"sigma0 acc.foo.* 1e-3\n", 1, "unknown parameter 'acc.foo.*'"},
        {"sigma0 att.x 1e-3\n", 1, "unknown parameter 'att.x'"},
#if !SC_WITH_LEVER
        {"sigma0 lever.x 0.1\n", 1, "not a parameter of this build"},
#endif
        {"p0 gyro.bias.x abc\n", 1, "not a finite number: 'abc'"},
        {"estimate gyro.bias_tdot maybe\n", 1, "yes or no, not 'maybe'"},
        {"estimate gyro.bias_tdo no\n", 1, "unknown group 'gyro.bias_tdo'"},
        {"estimate lever no\n", 1, "not a group of this build"},
        {"estimate gyro.bias_tdot\n", 1, "'estimate GROUP yes|no'"},
        {"gyro_arw -1e-6\n", 1, "a noise density > 0"},
        {"acc_vrw 0\n", 1, "a noise density > 0"},
        {"acc_vrw 1e-4 m/s\n", 1, "exactly one value"},
        {"t_ref warm\n", 1, "t_ref: not a finite number"},
        {"filter_period_us 0.1\n", 1, "filter_period_us: not an integer"},
        {"filter_period_us 500\n", 1, "the library refuses the configuration"},
        {"align_s 0\n", 1, "the library refuses the configuration"},
        {"max_bridge 1000\n", 1, "the library refuses the configuration"},
        {"max_bridge -1\n", 1, "the library refuses the configuration"},
        {"gate_chi2 -1\n", 1, "the library refuses the configuration"},
        {"gyrocompass 1\n", 1, "gyrocompass: yes or no"},
        {"grade tactical\n", 1, "grade: nav, mems or consumer, not 'tactical'"},
        {"motion car\n", 1, "motion: table or hand, not 'car'"},
        {"t_ref 25\ngrade mems\n", 2, "grade must be the first key"},
        {"grade nav\ngrade nav\n", 2, "grade given twice (first on line 1)"},
        {"\n# LSBs\ndtheta_lsb 1e-7\n", 3, "come from each unit's imu_config_t only"},
        {"dv_lsb 1e-6\n", 1, "imu_config_t"},
        {"sample_rate_hz 200\n", 1, "imu_config_t"},
        {"temp_lsb 0.004\n", 1, "imu_config_t"},
        {"latitude 0.9\n", 1, "imu_config_t"},
        {"gravity 9.81\n", 1, "imu_config_t"},
        {"gyro_bi 0.01\n", 1, "give gyro_bias_rw (rad/s/sqrt(s))"},
        {"gyro_bias_rw -1\n", 1, "gyro_bias_rw: a random walk >= 0, not -1"},
        {"acc_bias_rw 2\n", 1, "the library refuses the configuration"},
        {"acc_bi 0.01\n", 1, "a Gauss-Markov sigma s with time constant tau is about s sqrt(2/tau)"},
        {"a b c d e\n", 1, "too many words"},
    };
    char err[1024], prefix[512];
    size_t i;
    (void)state;
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        hs_config_t hc;
        write_file(ht_path("bad.cfg"), bad[i].text);
        err[0] = 0;
        assert_int_equal(
            hs_config_load(ht_path("bad.cfg"), SC_GRADE_NAV, 0, &hc, err, sizeof err), -1);
        snprintf(prefix, sizeof prefix, "%s:%d: ", ht_path("bad.cfg"), bad[i].line);
        if (strncmp(err, prefix, strlen(prefix)) != 0 || strstr(err, bad[i].want) == NULL) {
            printf("    case %d: expected '%s' ... '%s', got: %s\n", (int)i, prefix, bad[i].want,
                   err);
        }
        assert_int_equal(strncmp(err, prefix, strlen(prefix)), 0);
        assert_non_null(strstr(err, bad[i].want));
    }
    /* --grade and a grade line that disagree */
    {
        hs_config_t hc;
        write_file(ht_path("bad.cfg"), "grade mems\n");
        assert_int_equal(hs_config_load(ht_path("bad.cfg"), SC_GRADE_NAV, 1, &hc, err, sizeof err),
                         -1);
        assert_non_null(strstr(err, "bad.cfg:1: grade mems disagrees with --grade nav"));
        assert_int_equal(
            hs_config_load(ht_path("no-such.cfg"), SC_GRADE_NAV, 0, &hc, err, sizeof err), -1);
        assert_non_null(strstr(err, "cannot open"));
    }
}

/* host_sim's first stderr line and status for these options. */
static int host_sim_says(const char *opts, char *line, size_t n)
{
    FILE *f;
    const int st = ht_sh("%s --log %s %s --quiet 2>%s >/dev/null", HT_HOST_SIM,
                         ht_path("short.lcmlog"), opts, ht_path("hs_err.txt"));
    line[0] = 0;
    f = fopen(ht_path("hs_err.txt"), "r");
    assert_non_null(f);
    if (fgets(line, (int)n, f) == NULL) {
        line[0] = 0;
    }
    fclose(f);
    return st;
}

static void test_host_sim_command_line(void **state)
{
    char opts[1024], line[1024];
    ht_result_t r;
    (void)state;
    assert_int_equal(ht_sh("%s --log %s --duration 120 --quiet", HT_GEN, ht_path("short.lcmlog")),
                     0);
    write_file(ht_path("cli_bad.cfg"), "grade nav\n\nsigma0 gyro.bias.z -1\n");
    snprintf(opts, sizeof opts, "--config %s", ht_path("cli_bad.cfg"));
    assert_int_equal(host_sim_says(opts, line, sizeof line), 2);
    assert_non_null(strstr(line, "cli_bad.cfg:3: sigma0 gyro.bias.z: negative sigma"));
    snprintf(opts, sizeof opts, "--config %s", ht_path("absent.cfg"));
    assert_int_equal(host_sim_says(opts, line, sizeof line), 2);
    assert_non_null(strstr(line, "absent.cfg"));
    write_file(ht_path("cli_mems.cfg"), "grade mems\n");
    snprintf(opts, sizeof opts, "--grade nav --config %s", ht_path("cli_mems.cfg"));
    assert_int_equal(host_sim_says(opts, line, sizeof line), 2);
    assert_non_null(strstr(line, "disagrees with --grade nav"));
    /* the file's grade is the run's (JSON "grade", sigma0) */
    snprintf(opts, sizeof opts, "--config %s --out %s", ht_path("cli_mems.cfg"),
             ht_path("cli.json"));
    assert_int_equal(host_sim_says(opts, line, sizeof line), 0);
    assert_int_equal(ht_load_result(ht_path("cli.json"), &r), 0);
    assert_string_equal(hj_str(r.unit[0].json, "grade"), "mems");
    assert_true(close_rel(r.unit[0].p[0].sigma0, 10.0 * MG, 1e-6)); /* acc.bias.x, mems */
    ht_free_result(&r);
}

/* ---- end to end ---------------------------------------------------------- */

/* The truth of `seed` with every parameter whose name starts with prefix[k]
 * multiplied by scale[k], as a text truth file. */
static void scaled_truth(int seed, const char *path, int n, const char *const *prefix,
                         const double *scale)
{
    FILE *in, *out;
    char line[256];
    assert_int_equal(ht_sh("%s --log %s --seed %d --duration 60 --write-truth %s --quiet", HT_GEN,
                           ht_path("drawn.lcmlog"), seed, ht_path("drawn.txt")),
                     0);
    in = fopen(ht_path("drawn.txt"), "r");
    out = fopen(path, "w");
    assert_non_null(in);
    assert_non_null(out);
    while (fgets(line, sizeof line, in) != NULL) {
        char name[64];
        double v;
        int k;
        if (line[0] == '#' || sscanf(line, "%63s %lf", name, &v) != 2 ||
            strcmp(name, "t_ref") == 0) {
            fputs(line, out);
            continue;
        }
        for (k = 0; k < n; k++) {
            if (strncmp(name, prefix[k], strlen(prefix[k])) == 0) {
                v *= scale[k];
            }
        }
        fprintf(out, "%s %.17g\n", name, v);
    }
    fclose(in);
    assert_int_equal(fclose(out), 0);
}

static void calibrate(const char *log, const char *cfg, const char *json, ht_result_t *r)
{
    char opts[600] = "";
    if (cfg != NULL) {
        snprintf(opts, sizeof opts, "--config %s", cfg);
    }
    assert_int_equal(ht_sh("%s --log %s %s --out %s --quiet 2>/dev/null", HT_HOST_SIM, log, opts,
                           json),
                     0);
    assert_int_equal(ht_load_result(json, r), 0);
    assert_int_equal(r->n, 1);
    assert_int_equal(r->unit[0].samples, 222000);
}

static const ht_param_t *param(const ht_unit_t *u, const char *name)
{
    int i;
    for (i = 0; i < u->n; i++) {
        if (strcmp(u->p[i].name, name) == 0) {
            return &u->p[i];
        }
    }
    fail_msg("no parameter %s", name);
    return NULL;
}

/* Largest |error|/sigma over the parameters not starting with skip (NULL: all). */
static double worst_z(const ht_unit_t *u, const char *skip, double *rms, int *count)
{
    double w = 0.0, ss = 0.0;
    int i, n = 0;
    for (i = 0; i < u->n; i++) {
        const ht_param_t *p = &u->p[i];
        double z;
        if (skip != NULL && strncmp(p->name, skip, strlen(skip)) == 0) {
            continue;
        }
        assert_true(p->has_truth);
        z = fabs(p->estimate - p->truth) / p->sigma;
        if (z > 3.0) {
            printf("    %-18s error/sigma %.2f\n", p->name, z);
        }
        w = fmax(w, z);
        ss += z * z;
        n++;
    }
    *rms = sqrt(ss / n);
    *count = n;
    return w;
}

static void test_fixed_group_end_to_end(void **state)
{
    const char *const prefix[] = {"gyro.bias_tdot."};
    const double zero[] = {0.0};
    const char *const axes[] = {"x", "y", "z"};
    ht_result_t fixed, free_run;
    double rms, w, ratio_min = 1e9, ratio_max = 0.0;
    int n, k;
    (void)state;
    /* a unit without a Shupe term, known to be so */
    scaled_truth(2, ht_path("notdot.txt"), 1, prefix, zero);
    assert_int_equal(ht_sh("%s --log %s --seed 2 --truth %s --quiet", HT_GEN,
                           ht_path("notdot.lcmlog"), ht_path("notdot.txt")),
                     0);
    write_file(ht_path("notdot.cfg"), "estimate gyro.bias_tdot no   # held at p0 = 0\n");
    calibrate(ht_path("notdot.lcmlog"), ht_path("notdot.cfg"), ht_path("fixed.json"), &fixed);
    calibrate(ht_path("notdot.lcmlog"), NULL, ht_path("free.json"), &free_run);
    for (k = 0; k < 3; k++) {
        char nm[64];
        const ht_param_t *p;
        snprintf(nm, sizeof nm, "gyro.bias_tdot.%s", axes[k]);
        p = param(&fixed.unit[0], nm);
        assert_true(p->estimate == 0.0);                  /* held */
        assert_true(p->truth == 0.0);
        assert_true(p->sigma <= 1e-5 * p->sigma0);        /* not estimated */
        assert_true(close_rel(p->sigma0, 30.0 * DEGH, 1e-6)); /* sigma0 as configured */
        assert_true(param(&free_run.unit[0], nm)->sigma > 0.01 * p->sigma0);
        /* knowing tdot sharpens the gyro bias */
        snprintf(nm, sizeof nm, "gyro.bias.%s", axes[k]);
        {
            const double r = param(&fixed.unit[0], nm)->sigma / param(&free_run.unit[0], nm)->sigma;
            ratio_min = fmin(ratio_min, r);
            ratio_max = fmax(ratio_max, r);
            assert_true(r <= 1.0 + 1e-9);
        }
    }
    w = worst_z(&fixed.unit[0], "gyro.bias_tdot.", &rms, &n);
    printf("    gyro.bias_tdot fixed: %d estimated parameters, RMS |error|/sigma %.2f, worst %.2f; "
           "gyro.bias sigma fixed/estimated %.3f..%.3f\n",
           n, rms, w, ratio_min, ratio_max);
    assert_int_equal(n, 33);
    assert_true(w < 4.0);
    w = worst_z(&free_run.unit[0], NULL, &rms, &n);
    printf("    same log, default model: RMS %.2f, worst %.2f\n", rms, w);
    assert_true(w < 4.0);
    ht_free_result(&fixed);
    ht_free_result(&free_run);
}

static void test_tightened_sigma0_end_to_end(void **state)
{
    /* a unit better than nominal: acc.bias 0.2 mg-ish, Shupe 5 deg/h/(C/s)
     * (drawn as the nominal ones, scaled), and a model that knows it */
    const double acc_s0 = 0.002, tdot_s0 = 5.0 * DEGH;
    const char *const prefix[] = {"acc.bias.", "gyro.bias_tdot."};
    const double scale[] = {acc_s0 / (1.0 * MG), tdot_s0 / (30.0 * DEGH)};
    const char *const axes[] = {"x", "y", "z"};
    ht_result_t tight, nominal;
    double rms, w, r_tdot_min = 1e9, r_tdot_max = 0.0;
    char cfg[256];
    int n, k;
    (void)state;
    scaled_truth(3, ht_path("good_unit.txt"), 2, prefix, scale);
    assert_int_equal(ht_sh("%s --log %s --seed 3 --truth %s --quiet", HT_GEN,
                           ht_path("good_unit.lcmlog"), ht_path("good_unit.txt")),
                     0);
    snprintf(cfg, sizeof cfg, "grade nav\nsigma0 acc.bias.* %.17g\nsigma0 gyro.bias_tdot.* %.17g\n",
             acc_s0, tdot_s0);
    write_file(ht_path("tight.cfg"), cfg);
    calibrate(ht_path("good_unit.lcmlog"), ht_path("tight.cfg"), ht_path("tight.json"), &tight);
    calibrate(ht_path("good_unit.lcmlog"), NULL, ht_path("nominal.json"), &nominal);
    for (k = 0; k < 3; k++) {
        char nm[64];
        const ht_param_t *p;
        snprintf(nm, sizeof nm, "acc.bias.%s", axes[k]);
        p = param(&tight.unit[0], nm);
        assert_true(close_rel(p->sigma0, acc_s0, 1e-6));
        assert_true(p->sigma < p->sigma0);
        assert_true(close_rel(param(&nominal.unit[0], nm)->sigma0, 1.0 * MG, 1e-6));
        snprintf(nm, sizeof nm, "gyro.bias_tdot.%s", axes[k]);
        p = param(&tight.unit[0], nm);
        assert_true(close_rel(p->sigma0, tdot_s0, 1e-6));
        assert_true(p->sigma < p->sigma0);
        {
            const double r = p->sigma / param(&nominal.unit[0], nm)->sigma;
            r_tdot_min = fmin(r_tdot_min, r);
            r_tdot_max = fmax(r_tdot_max, r);
            assert_true(r < 1.0);
        }
    }
    /* the rest of the model is the grade's */
    assert_true(close_rel(param(&tight.unit[0], "gyro.bias.x")->sigma0, 1.0 * DEGH, 1e-6));
    w = worst_z(&tight.unit[0], NULL, &rms, &n);
    printf("    tightened sigma0: %d parameters, RMS |error|/sigma %.2f, worst %.2f; "
           "gyro.bias_tdot sigma tightened/nominal %.3f..%.3f\n",
           n, rms, w, r_tdot_min, r_tdot_max);
    assert_int_equal(n, 36);
    assert_true(w < 4.0);
    w = worst_z(&nominal.unit[0], NULL, &rms, &n);
    printf("    same log, nominal model: RMS %.2f, worst %.2f\n", rms, w);
    ht_free_result(&tight);
    ht_free_result(&nominal);
}

/* Bias instability end to end: sc_gen's Gauss-Markov biases (--gyro-bi 5
 * deg/h, --acc-bi 0.2 mg, 600 s) on the mems grade; host_sim with the random
 * walk that matches them over the run (sigma sqrt(2 / 600 s)) is consistent
 * against the final truth (the biases as they are at the end). */
static void test_bias_instability_end_to_end(void **state)
{
    ht_result_t walk, none;
    double rms, w, rms0, w0;
    int n;
    (void)state;
    assert_int_equal(ht_sh("%s --log %s --grade mems --seed 4 --gyro-bi 5 --acc-bi 0.2 --quiet", HT_GEN,
                           ht_path("bi.lcmlog")),
                     0);
    write_file(ht_path("bi.cfg"), "grade mems\n"
                                  "gyro_bias_rw 1.3996e-6   # 5 deg/h sqrt(2 / 600 s)\n"
                                  "acc_bias_rw 1.1324e-4    # 0.2 mg sqrt(2 / 600 s)\n");
    calibrate(ht_path("bi.lcmlog"), ht_path("bi.cfg"), ht_path("bi.json"), &walk);
    write_file(ht_path("bi0.cfg"), "grade mems\n");
    calibrate(ht_path("bi.lcmlog"), ht_path("bi0.cfg"), ht_path("bi0.json"), &none);
    w = worst_z(&walk.unit[0], NULL, &rms, &n);
    w0 = worst_z(&none.unit[0], NULL, &rms0, &n);
    printf("    wandering biases: with the random walk RMS |error|/sigma %.2f, worst %.2f; "
           "without %.2f, worst %.2f\n", rms, w, rms0, w0);
    assert_true(rms >= 0.7 && rms <= 1.3);
    assert_true(w < 4.0);
    assert_true(w0 > w);
    ht_free_result(&walk);
    ht_free_result(&none);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_good_file_sets_what_it_says),
        cmocka_unit_test(test_grade_is_the_base),
        cmocka_unit_test(test_every_refusal_names_file_and_line),
        cmocka_unit_test(test_host_sim_command_line),
        cmocka_unit_test(test_fixed_group_end_to_end),
        cmocka_unit_test(test_tightened_sigma0_end_to_end),
        cmocka_unit_test(test_bias_instability_end_to_end),
    };
    return cmocka_run_group_tests_name("host: host_sim --config (a priori model from a file)",
                                       tests, NULL, NULL);
}

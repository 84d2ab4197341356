/* test_host_truthfile.c - sc_gen's truth from a file (--truth) and to a file
 * (--write-truth): the text form round-trips exactly (and a log generated
 * from the written truth is byte-identical to the drawn one), host_sim's
 * result JSON replays as truth ("truth" if present, else "estimate", unit
 * k from unit_id k), the published SELFCAL_TRUTH is exactly the file's, and
 * bad files are refused with FILE:LINE and a reason. */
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

#define SHORT "--duration 300"
#define MAXP 64

typedef struct {
    int n;
    char name[MAXP][64];
    double v[MAXP];
} kv_t;

/* The parameter lines of a text truth file (section `unit` of `unit_id`,
 * or the whole file for unit_id 0); also its t_ref if asked. */
static void read_text(const char *path, int unit_id, kv_t *kv, double *t_ref)
{
    FILE *f = fopen(path, "r");
    char line[256];
    int cur = 0;
    assert_non_null(f);
    kv->n = 0;
    while (fgets(line, sizeof line, f) != NULL) {
        char name[64];
        double v;
        if (line[0] == '#' || sscanf(line, "%63s %lf", name, &v) != 2) {
            continue;
        }
        if (strcmp(name, "unit") == 0) {
            cur = (int)v;
        } else if (strcmp(name, "t_ref") == 0) {
            if (t_ref != NULL) {
                *t_ref = v;
            }
        } else if (unit_id == 0 || cur == unit_id) {
            assert_true(kv->n < MAXP);
            snprintf(kv->name[kv->n], sizeof kv->name[0], "%s", name);
            kv->v[kv->n++] = v;
        }
    }
    fclose(f);
}

static double kv_get(const kv_t *kv, const char *name, int *found)
{
    int i;
    for (i = 0; i < kv->n; i++) {
        if (strcmp(kv->name[i], name) == 0) {
            *found = 1;
            return kv->v[i];
        }
    }
    *found = 0;
    return 0.0;
}

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
}

/* Every parameter of the unit has a truth equal (exactly) to the file's
 * value, 0 for parameters the file does not list. Returns the count. */
static int truth_equals(const ht_unit_t *u, const kv_t *kv)
{
    int i, listed = 0;
    for (i = 0; i < u->n; i++) {
        int found;
        const double want = kv_get(kv, u->p[i].name, &found);
        assert_true(u->p[i].has_truth);
        if (u->p[i].truth != want) {
            printf("    %s: truth %.17g, file %.17g\n", u->p[i].name, u->p[i].truth, want);
        }
        assert_true(u->p[i].truth == want);
        listed += found;
    }
    return listed;
}

static void host_sim(const char *log, const char *json, ht_result_t *r)
{
    assert_int_equal(ht_sh("%s --log %s --out %s --quiet 2>/dev/null", HT_HOST_SIM, log, json),
                     0);
    assert_int_equal(ht_load_result(json, r), 0);
}

static void test_write_truth_then_truth_is_the_same_run(void **state)
{
    kv_t a, b;
    ht_result_t r;
    double t_ref = 0.0;
    int i;
    (void)state;
    assert_int_equal(ht_sh("%s --log %s --seed 3 " SHORT " --write-truth %s --quiet", HT_GEN,
                           ht_path("drawn.lcmlog"), ht_path("t1.txt")),
                     0);
    assert_int_equal(ht_sh("%s --log %s --seed 3 " SHORT " --truth %s --write-truth %s --quiet",
                           HT_GEN, ht_path("given.lcmlog"), ht_path("t1.txt"), ht_path("t2.txt")),
                     0);
    /* same truth, same seed: the very same bytes (the truth draw is not
     * consumed differently, and SELFCAL_TRUTH carries the same doubles) */
    assert_true(ht_same_file(ht_path("drawn.lcmlog"), ht_path("given.lcmlog")));
    read_text(ht_path("t1.txt"), 0, &a, &t_ref);
    read_text(ht_path("t2.txt"), 0, &b, NULL);
    assert_int_equal(a.n, 36);
    assert_int_equal(b.n, 36);
    assert_true(t_ref == 25.0);
    for (i = 0; i < a.n; i++) {
        assert_string_equal(a.name[i], b.name[i]);
        assert_true(a.v[i] == b.v[i]);
    }
    host_sim(ht_path("given.lcmlog"), ht_path("given.json"), &r);
    assert_int_equal(r.n, 1);
    assert_int_equal(truth_equals(&r.unit[0], &a), 36);
    ht_free_result(&r);
}

static void test_text_truth_unlisted_are_zero_and_t_ref(void **state)
{
    kv_t kv, w;
    ht_result_t r;
    double t_ref = 0.0;
    int found;
    (void)state;
    write_file(ht_path("few.txt"), "# a hand-made truth\n"
                                   "\n"
                                   "t_ref 20.5\n"
                                   "acc.bias.x   0.00125      # m/s^2\n"
                                   "gyro.bias.z -2.5e-6\r\n"
                                   "  gyro.theta.xy 1e-4\n"
                                   "gyro.bias_tdot.y 3.3e-5\n");
    assert_int_equal(ht_sh("%s --log %s " SHORT " --truth %s --write-truth %s --quiet", HT_GEN,
                           ht_path("few.lcmlog"), ht_path("few.txt"), ht_path("few_w.txt")),
                     0);
    read_text(ht_path("few.txt"), 0, &kv, NULL);
    read_text(ht_path("few_w.txt"), 0, &w, &t_ref);
    assert_true(t_ref == 20.5); /* the simulator's t_ref follows the file */
    assert_int_equal(w.n, 36);
    assert_true(kv_get(&w, "gyro.theta.xy", &found) == 1e-4 && found);
    assert_true(kv_get(&w, "acc.gamma.zz", &found) == 0.0 && found);
    host_sim(ht_path("few.lcmlog"), ht_path("few.json"), &r);
    assert_int_equal(truth_equals(&r.unit[0], &kv), 4);
    ht_free_result(&r);
}

static void test_json_result_replays_as_truth(void **state)
{
    kv_t a, w;
    ht_result_t r, r2;
    int i;
    (void)state;
    /* a calibration result with truth (host_sim --out): the truth is used */
    assert_int_equal(ht_sh("%s --log %s --seed 4 " SHORT " --write-truth %s --quiet", HT_GEN,
                           ht_path("j.lcmlog"), ht_path("j.txt")),
                     0);
    host_sim(ht_path("j.lcmlog"), ht_path("j.json"), &r);
    assert_int_equal(ht_sh("%s --log %s --seed 8 " SHORT " --truth %s --write-truth %s --quiet",
                           HT_GEN, ht_path("j2.lcmlog"), ht_path("j.json"), ht_path("j2.txt")),
                     0);
    read_text(ht_path("j.txt"), 0, &a, NULL);
    read_text(ht_path("j2.txt"), 0, &w, NULL);
    assert_int_equal(w.n, 36);
    for (i = 0; i < 36; i++) {
        assert_true(a.v[i] == w.v[i]);
    }
    /* the same result without truth keys (a real unit's): the estimates */
    {
        char *text, *p;
        size_t len;
        text = ht_slurp(ht_path("j.json"), &len);
        assert_non_null(text);
        while ((p = strstr(text, ", \"truth\":")) != NULL) { /* drop every truth member */
            char *end = strchr(p, '}');
            memmove(p, end, strlen(end) + 1);
        }
        write_file(ht_path("est.json"), text);
        free(text);
    }
    assert_int_equal(ht_sh("%s --log %s " SHORT " --truth %s --quiet", HT_GEN,
                           ht_path("est.lcmlog"), ht_path("est.json")),
                     0);
    host_sim(ht_path("est.lcmlog"), ht_path("est_out.json"), &r2);
    for (i = 0; i < r2.unit[0].n; i++) {
        assert_string_equal(r2.unit[0].p[i].name, r.unit[0].p[i].name);
        assert_true(r2.unit[0].p[i].truth == r.unit[0].p[i].estimate);
    }
    ht_free_result(&r);
    ht_free_result(&r2);
}

static void test_json_units_by_unit_id(void **state)
{
    ht_result_t r;
    kv_t k1, k2;
    FILE *err;
    char line[512];
    int found = 0;
    (void)state;
    /* unit 2 first, unit 1 second: matched by unit_id, not by position;
     * a parameter with both keys takes "truth" */
    write_file(ht_path("two.json"),
               "{\"units\": [\n"
               " {\"unit_id\": 2, \"t_ref\": 25.0, \"parameters\": [\n"
               "   {\"name\": \"acc.bias.y\", \"estimate\": 0.002},\n"
               "   {\"name\": \"gyro.bias.x\", \"estimate\": 9.0, \"truth\": 1e-6}]},\n"
               " {\"unit_id\": 1, \"parameters\": [\n"
               "   {\"name\": \"acc.bias.y\", \"unit\": \"m/s^2\", \"estimate\": -0.001,"
               " \"sigma\": 1e-5, \"sigma0\": 0.0098}]}],\n"
               " \"input\": {\"messages\": 5}, \"real\": \"double\"}\n");
    assert_int_equal(ht_sh("%s --log %s --units 2 " SHORT " --truth %s --write-truth %s --quiet",
                           HT_GEN, ht_path("two.lcmlog"), ht_path("two.json"),
                           ht_path("two.txt")),
                     0);
    read_text(ht_path("two.txt"), 1, &k1, NULL);
    read_text(ht_path("two.txt"), 2, &k2, NULL);
    assert_int_equal(k1.n, 36);
    assert_int_equal(k2.n, 36);
    assert_true(kv_get(&k1, "acc.bias.y", &found) == -0.001);
    assert_true(kv_get(&k2, "acc.bias.y", &found) == 0.002);
    assert_true(kv_get(&k2, "gyro.bias.x", &found) == 1e-6);
    assert_true(kv_get(&k1, "gyro.bias.x", &found) == 0.0);
    host_sim(ht_path("two.lcmlog"), ht_path("two_out.json"), &r);
    assert_int_equal(r.n, 2);
    assert_int_equal(truth_equals(&r.unit[0], &k1), 36);
    assert_int_equal(truth_equals(&r.unit[1], &k2), 36);
    ht_free_result(&r);
    /* a third unit has no entry: a clear error */
    assert_int_equal(ht_sh("%s --log %s --units 3 " SHORT " --truth %s 2>%s", HT_GEN,
                           ht_path("x.lcmlog"), ht_path("two.json"), ht_path("err.txt")),
                     2);
    err = fopen(ht_path("err.txt"), "r");
    assert_non_null(err);
    assert_non_null(fgets(line, sizeof line, err));
    fclose(err);
    printf("    %s", line);
    assert_non_null(strstr(line, "no truth for unit_id 3"));
    assert_non_null(strstr(line, "unit_id 2, 1"));
}

static void test_text_truth_for_several_units(void **state)
{
    kv_t k1, k3, s1, s2;
    int i, found;
    (void)state;
    /* no `unit` lines: one truth for every unit */
    write_file(ht_path("one.txt"), "acc.bias.x 0.001\ngyro.bias.y 2e-6\n");
    assert_int_equal(ht_sh("%s --log %s --units 3 " SHORT " --truth %s --write-truth %s --quiet",
                           HT_GEN, ht_path("u3.lcmlog"), ht_path("one.txt"), ht_path("u3.txt")),
                     0);
    read_text(ht_path("u3.txt"), 1, &k1, NULL);
    read_text(ht_path("u3.txt"), 3, &k3, NULL);
    assert_int_equal(k1.n, 36);
    assert_int_equal(k3.n, 36);
    for (i = 0; i < 36; i++) {
        assert_true(k1.v[i] == k3.v[i]);
    }
    assert_true(kv_get(&k3, "acc.bias.x", &found) == 0.001);
    /* the written sections read back unit by unit */
    assert_int_equal(ht_sh("%s --log %s --units 3 --seed 5 " SHORT " --write-truth %s --quiet",
                           HT_GEN, ht_path("s.lcmlog"), ht_path("s.txt")),
                     0);
    assert_int_equal(ht_sh("%s --log %s --units 3 --seed 6 " SHORT
                           " --truth %s --write-truth %s --quiet",
                           HT_GEN, ht_path("s2.lcmlog"), ht_path("s.txt"), ht_path("s2.txt")),
                     0);
    for (i = 1; i <= 3; i++) {
        int j;
        read_text(ht_path("s.txt"), i, &s1, NULL);
        read_text(ht_path("s2.txt"), i, &s2, NULL);
        assert_int_equal(s1.n, 36);
        for (j = 0; j < 36; j++) {
            assert_true(s1.v[j] == s2.v[j]);
        }
    }
}

/* sc_gen --truth FILE exits with `status` and says `want` on its first line. */
static void refused(const char *file, const char *content, const char *extra, int status,
                    const char *want)
{
    char line[1024] = "";
    FILE *f;
    if (content != NULL) {
        write_file(ht_path(file), content);
    }
    assert_int_equal(ht_sh("%s --log %s " SHORT " %s --truth %s 2>%s", HT_GEN,
                           ht_path("never.lcmlog"), extra, ht_path(file), ht_path("err.txt")),
                     status);
    f = fopen(ht_path("err.txt"), "r");
    assert_non_null(f);
    if (fgets(line, sizeof line, f) == NULL) {
        line[0] = 0;
    }
    fclose(f);
    if (strstr(line, want) == NULL) {
        printf("    expected '%s' in: %s", want, line);
    }
    assert_non_null(strstr(line, want));
}

static void test_bad_truth_files_are_refused_with_the_line(void **state)
{
    static const struct {
        const char *content, *want;
    } text[] = {
        {"acc.bias.x 1e-3\nfoo.bar 2\n", "b.txt:2: unknown parameter 'foo.bar'"},
        {"# c\n\nacc.bias.x 1e-3x\n", "b.txt:3: acc.bias.x: not a finite number: '1e-3x'"},
        {"acc.bias.x nan\n", "b.txt:1: acc.bias.x: not a finite number"},
        {"acc.bias.x 1e999\n", "b.txt:1: acc.bias.x: not a finite number"},
        {"acc.bias.x\n", "b.txt:1: expected 'name value'"},
        {"acc.bias.x 1 2\n", "b.txt:1: expected 'name value'"},
        {"acc.bias.x 1e-3\nacc.bias.x 2e-3\n", "b.txt:2: acc.bias.x given twice (first on line 1)"},
        {"att.x 0.1\n", "b.txt:1: unknown parameter 'att.x'"},
        {"unit 1\nacc.bias.x 1\nunit 1\n", "b.txt:3: unit_id 1 given twice"},
        {"acc.bias.x 1\nunit 1\n", "b.txt:2: 'unit' after parameters that belong to no unit"},
        {"unit one\n", "b.txt:1: unit: not an integer unit_id"},
        {"t_ref 20\nt_ref 21\n", "b.txt:2: t_ref given twice"},
        {"acc.bias.x 0\nlever.y 0.25\n", "b.txt:2: lever.y is 0.25 m, but lever arms are off"},
    };
    static const struct {
        const char *content, *want;
    } json[] = {
        {"{\"units\": [{\"unit_id\": 1, \"parameters\": [\n{\"name\": \"acc.bias.x\", "
         "\"estimate\": 1e-3},\n]}]}",
         "b.json:3: expected a value (not valid JSON)"},
        {"{\"units\": [{\"unit_id\": 1, \"parameters\": [\n{\"name\": \"acc.biass.x\", "
         "\"estimate\": 1e-3}]}]}",
         "b.json:2: unknown parameter 'acc.biass.x'"},
        {"{\"units\": [{\"unit_id\": 1, \"parameters\": [\n{\"name\": \"acc.bias.x\", "
         "\"estimate\": null}]}]}",
         "b.json:2: acc.bias.x: \"estimate\" is not a finite number"},
        {"{\"units\": [{\"unit_id\": 1, \"parameters\": [\n{\"name\": \"acc.bias.x\"}]}]}",
         "b.json:2: acc.bias.x has neither \"truth\" nor \"estimate\""},
        {"{\"units\": [{\"parameters\": []}]}", "b.json:1: a unit without an integer \"unit_id\""},
        {"{\"units\": []}", "b.json:1: \"units\" is empty"},
        {"{\"result\": 1}", "b.json:1: no \"units\" array"},
        {"{\"units\": [{\"unit_id\": 1, \"parameters\": []},\n {\"unit_id\": 2, \"t_ref\": 20, "
         "\"parameters\": []}]}",
         "t_ref 20 differs from"},
    };
    size_t i;
    (void)state;
    for (i = 0; i < sizeof text / sizeof text[0]; i++) {
        refused("b.txt", text[i].content, "", 2, text[i].want);
    }
    for (i = 0; i < sizeof json / sizeof json[0]; i++) {
        refused("b.json", json[i].content, i + 1 == sizeof json / sizeof json[0] ? "--units 2" : "",
                2, json[i].want);
    }
    refused("missing.txt", NULL, "", 2, "missing.txt: cannot open");
    /* with --lever the lever arm of the file is used */
    write_file(ht_path("lever.txt"), "lever.y 0.25\n");
    assert_int_equal(ht_sh("%s --log %s " SHORT " --lever --truth %s --quiet", HT_GEN,
                           ht_path("lever.lcmlog"), ht_path("lever.txt")),
                     0);
    /* --write-truth to a place that cannot be written: status 1 */
    assert_int_equal(ht_sh("%s --log %s " SHORT " --write-truth %s/no/such/dir/t.txt 2>/dev/null",
                           HT_GEN, ht_path("never.lcmlog"), ht_dir()),
                     1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_write_truth_then_truth_is_the_same_run),
        cmocka_unit_test(test_text_truth_unlisted_are_zero_and_t_ref),
        cmocka_unit_test(test_json_result_replays_as_truth),
        cmocka_unit_test(test_json_units_by_unit_id),
        cmocka_unit_test(test_text_truth_for_several_units),
        cmocka_unit_test(test_bad_truth_files_are_refused_with_the_line),
    };
    return cmocka_run_group_tests_name("host: sc_gen truth files (--truth, --write-truth)", tests,
                                       NULL, NULL);
}

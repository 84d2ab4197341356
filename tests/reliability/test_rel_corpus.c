/* test_rel_corpus.c - the committed fuzz corpus (fuzz/corpus/<harness>/) as
 * a regression test: every file is run through its harness, built as a
 * plain program (-DFUZZ_REPLAY) with the normal compiler and flags of the
 * build (double, float, SAN=1). A harness invariant that fails is reported
 * with the file name; a crash is a failed suite. The corpus directory is
 * fuzz/corpus relative to the working directory (the repository root under
 * `make test`) or $SC_FUZZ_CORPUS.
 * A crash found by fuzzing is fixed and its input added to the corpus
 * (fuzz/corpus/wire/hs_units-seq_gap-int32max-overflow: F5 in
 * docs/RELIABILITY.md). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int fuzz_intake_one(const uint8_t *data, size_t size);
int fuzz_checkpoint_one(const uint8_t *data, size_t size);
int fuzz_config_one(const uint8_t *data, size_t size);
int fuzz_wire_one(const uint8_t *data, size_t size);
int fuzz_log_one(const uint8_t *data, size_t size);

static int g_failures;
static const char *g_current;

void fuzz_fail(const char *file, int line, const char *what);
void fuzz_fail(const char *file, int line, const char *what)
{
    g_failures++;
    printf("    %s: %s:%d: invariant violated: %s\n", g_current ? g_current : "?", file, line,
           what);
}

static int cmp_names(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Runs every file of <root>/<name>; returns the number of files. */
static int replay_dir(const char *root, const char *name, int (*entry)(const uint8_t *, size_t))
{
    char dir[512], path[1024];
    char *names[4096];
    int n = 0, i;
    DIR *d;
    struct dirent *e;
    snprintf(dir, sizeof dir, "%s/%s", root, name);
    d = opendir(dir);
    assert_non_null(d);
    while ((e = readdir(d)) != NULL && n < 4096) {
        if (e->d_name[0] != '.') {
            names[n++] = strdup(e->d_name);
        }
    }
    closedir(d);
    qsort(names, (size_t)n, sizeof names[0], cmp_names);
    g_failures = 0;
    for (i = 0; i < n; i++) {
        FILE *f;
        long len;
        uint8_t *buf;
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        f = fopen(path, "rb");
        assert_non_null(f);
        fseek(f, 0, SEEK_END);
        len = ftell(f);
        fseek(f, 0, SEEK_SET);
        buf = malloc(len > 0 ? (size_t)len : 1u);
        assert_non_null(buf);
        assert_int_equal(fread(buf, 1, (size_t)len, f), (size_t)len);
        fclose(f);
        g_current = path;
        (void)entry(buf, (size_t)len);
        free(buf);
        free(names[i]);
    }
    g_current = NULL;
    printf("    %s: %d files replayed, %d invariant failures\n", dir, n, g_failures);
    assert_int_equal(g_failures, 0);
    return n;
}

static int replay(const char *name, int (*entry)(const uint8_t *, size_t))
{
    const char *root = getenv("SC_FUZZ_CORPUS");
    return replay_dir(root ? root : "fuzz/corpus", name, entry);
}

static void test_fuzz_corpus_intake(void **state)
{
    (void)state;
    assert_true(replay("intake", fuzz_intake_one) > 0);
}

static void test_fuzz_corpus_checkpoint(void **state)
{
    (void)state;
    assert_true(replay("checkpoint", fuzz_checkpoint_one) > 0);
}

static void test_fuzz_corpus_config(void **state)
{
    (void)state;
    assert_true(replay("config", fuzz_config_one) > 0);
}

static void test_fuzz_corpus_wire(void **state)
{
    (void)state;
    assert_true(replay("wire", fuzz_wire_one) > 0);
}

static void test_fuzz_corpus_log(void **state)
{
    (void)state;
    assert_true(replay("log", fuzz_log_one) > 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fuzz_corpus_intake),
        cmocka_unit_test(test_fuzz_corpus_checkpoint),
        cmocka_unit_test(test_fuzz_corpus_config),
        cmocka_unit_test(test_fuzz_corpus_wire),
        cmocka_unit_test(test_fuzz_corpus_log),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* test_host_opts.c - the host tools' command-line parser (port/host/
 * sch_opts.h): every kind of option, its range and its message, the
 * optional value, positional arguments, --help, unknown options, and the
 * usage lines. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>
#include <string.h>
#include "sc_params.h"
#include "sch_opts.h"

typedef struct {
    int flag, on, n, choice, seen;
    int64_t big;
    double x;
    const char *s, *url;
    sc_grade_t grade;
} cli_t;

static int even(const char *v, void *dst, char *why, size_t n)
{
    if (strlen(v) % 2 != 0) {
        snprintf(why, n, "an even number of characters, not '%s'", v);
        return -1;
    }
    *(const char **)dst = v;
    return 0;
}

static const int vals[] = {10, 20};
static cli_t c;
static sch_opt_t t[16];
static const sch_opt_t *const tabs[] = {t, NULL};
static char err[300];

static void init(void)
{
    const sch_opt_t rows[] = {
        {SCH_OPT("--flag", SCH_OPT_SET, 0, 0, &c.flag, NULL, "a flag")},
        {SCH_OPT("--no-on", SCH_OPT_CLEAR, 0, 0, &c.on, NULL, "clears on")},
        {SCH_OPT("--n", SCH_OPT_INT, 1, 8, &c.n, "N", "an int"), .seen = &c.seen},
        {SCH_OPT("--big", SCH_OPT_I64, 0, 9.2e18, &c.big, "N", "a large int")},
        {SCH_OPT("--x", SCH_OPT_REAL, -1, 2, &c.x, "X", "a real\non two lines"), .scale = 10},
        {SCH_OPT("--s", SCH_OPT_STRING, 1, 4, &c.s, "S", "a short string")},
        {SCH_OPT("--lcm", SCH_OPT_OPTSTRING, 1, 100, &c.url, "[URL]", "optional value")},
        {SCH_OPT("--pick", SCH_OPT_CHOICE, 0, 0, &c.choice, "a|b", "a word"), .choices = "a|b",
         .values = vals},
        {SCH_OPT("--even", SCH_OPT_CALL, 0, 0, &c.s, "E", "a callback"), .fn = even},
        {SCH_OPT("--grade", SCH_OPT_CALL, 0, 0, &c.grade, "G", "a grade"), .fn = sch_opts_grade},
        {SCH_OPT_END},
    };
    memset(&c, 0, sizeof c);
    c.on = 1;
    c.grade = SC_GRADE_NAV;
    sch_opts_copy(t, sizeof t / sizeof t[0], rows, sizeof rows);
    err[0] = '\0';
}

static int parse(const char *line, char **pos, int *npos)
{
    static char buf[512];
    static char *argv[32];
    int argc = 1;
    char *p;
    argv[0] = "tool";
    snprintf(buf, sizeof buf, "%s", line);
    for (p = strtok(buf, " "); p != NULL && argc < 31; p = strtok(NULL, " ")) {
        argv[argc++] = p;
    }
    return sch_opts_parse(tabs, argc, argv, pos, 4, npos, err, sizeof err);
}

static void test_values_in_range(void **state)
{
    (void)state;
    init();
    assert_int_equal(parse("--flag --no-on --n 8 --big 9000000000 --x -1 --s abcd --pick b "
                           "--grade mems", NULL, NULL), SCH_OPTS_OK);
    assert_int_equal(c.flag, 1);
    assert_int_equal(c.on, 0);
    assert_int_equal(c.n, 8);
    assert_int_equal(c.seen, 1);
    assert_true(c.big == 9000000000LL);
    assert_true(c.x == -10.0); /* scaled */
    assert_string_equal(c.s, "abcd");
    assert_int_equal(c.choice, 20);
    assert_int_equal(c.grade, SC_GRADE_MEMS);
}

static void test_refusals_say_why(void **state)
{
    static const struct {
        const char *line, *msg;
    } bad[] = {
        {"--n 9", "--n: an integer from 1 to 8, not '9'"},
        {"--n 1.5", "--n: an integer from 1 to 8, not '1.5'"},
        {"--x 2.5", "--x: a number from -1 to 2, not '2.5'"},
        {"--x nan", "--x: a number from -1 to 2, not 'nan'"},
        {"--big -1", "--big: an integer from 0 to 9200000000000000000, not '-1'"},
        {"--s abcde", "--s: 1 to 4 characters, not 5"},
        {"--pick c", "--pick: one of a|b, not 'c'"},
        {"--even abc", "--even: an even number of characters, not 'abc'"},
        {"--grade x", "--grade: nav, mems or consumer, not 'x'"},
        {"--n", "--n: needs a value: N"},
        {"--bogus 1", "--bogus: unknown option"},
    };
    size_t k;
    (void)state;
    for (k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        init();
        assert_int_equal(parse(bad[k].line, NULL, NULL), SCH_OPTS_ERROR);
        assert_string_equal(err, bad[k].msg);
    }
    init();
    assert_int_equal(parse("file", NULL, NULL), SCH_OPTS_ERROR);
    assert_string_equal(err, "file: unexpected argument");
}

static void test_optional_value_positional_help(void **state)
{
    char *pos[4];
    int npos = -1;
    (void)state;
    init();
    assert_int_equal(parse("--lcm --flag", NULL, NULL), SCH_OPTS_OK);
    assert_null(c.url);
    assert_int_equal(c.flag, 1);
    init();
    assert_int_equal(parse("--lcm udpm://x a b", pos, &npos), SCH_OPTS_OK);
    assert_string_equal(c.url, "udpm://x");
    assert_int_equal(npos, 2);
    assert_string_equal(pos[1], "b");
    init();
    assert_int_equal(parse("a b c d e", pos, &npos), SCH_OPTS_ERROR); /* at most 4 */
    init();
    assert_int_equal(parse("--n 2 -h --n 99", NULL, NULL), SCH_OPTS_HELP);
}

static void test_one_and_usage(void **state)
{
    char *argv[] = {"tool", "--n", "3", "--other"};
    char out[4096];
    int i = 1;
    FILE *f;
    size_t got;
    (void)state;
    init();
    assert_int_equal(sch_opts_one(tabs, 4, argv, &i, err, sizeof err), 1);
    assert_int_equal(i, 2); /* past the value */
    i = 3;
    assert_int_equal(sch_opts_one(tabs, 4, argv, &i, err, sizeof err), 0);
    f = tmpfile();
    assert_non_null(f);
    sch_opts_usage(f, tabs, 16);
    rewind(f);
    got = fread(out, 1, sizeof out - 1, f);
    fclose(f);
    out[got] = '\0';
    assert_non_null(strstr(out, "  --n N         an int [1, 8]\n"));
    assert_non_null(strstr(out, "  --x X         a real\n                on two lines [-1, 2]\n"));
    assert_non_null(strstr(out, "  --flag        a flag\n"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_values_in_range),
        cmocka_unit_test(test_refusals_say_why),
        cmocka_unit_test(test_optional_value_positional_help),
        cmocka_unit_test(test_one_and_usage),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

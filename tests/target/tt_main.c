/*
 * tt_main.c - the target test firmware: library unit checks, the persistent
 * record on the emulated flash (with power cuts), and the end-to-end
 * calibration against the host float32 build; ends with "N passed, N
 * failed" and exits (semihosting) with 0 only if nothing failed.
 *
 * Command line (semihosting): tt_main.elf [DIR]  DIR holds e2e_stream.bin
 * and e2e_ref.bin (default build/target).
 */
#include "tt.h"

int tt_checks_failed;
static int tests_passed, tests_failed;

int tt_check_(int ok, const char *expr, const char *file, int line)
{
    if (!ok) {
        tt_checks_failed++;
        sc_m4_printf("    check failed: %s (%s:%d)\n", expr, file, line);
    }
    return ok;
}

int tt_eq_(long long a, long long b, const char *ea, const char *eb, const char *file, int line)
{
    if (a != b) {
        tt_checks_failed++;
        sc_m4_printf("    check failed: %s == %s: %lld != %lld (%s:%d)\n", ea, eb, a, b, file,
                     line);
        return 0;
    }
    return 1;
}

int tt_near_(float a, float b, float tol, const char *ea, const char *eb, const char *file,
             int line)
{
    const float d = a - b;
    if (!(d <= tol && -d <= tol)) {
        tt_checks_failed++;
        sc_m4_printf("    check failed: |%s - %s| <= %s: %s vs %s (%s:%d)\n", ea, eb, tt_f(tol),
                     tt_f(a), tt_f(b), file, line);
        return 0;
    }
    return 1;
}

char *tt_f(float v)
{
    static char ring[8][20];
    static unsigned k;
    char *b = ring[k++ & 7u];
    return sc_m4_fmt_real(b, sizeof ring[0], v, 6);
}

void tt_run(const char *name, void (*fn)(void))
{
    tt_checks_failed = 0;
    sc_m4_printf("[ RUN      ] %s\n", name);
    fn();
    if (tt_checks_failed == 0) {
        tests_passed++;
        sc_m4_printf("[       OK ] %s\n", name);
    } else {
        tests_failed++;
        sc_m4_printf("[  FAILED  ] %s (%d checks)\n", name, tt_checks_failed);
    }
}

int tt_summary(void)
{
    sc_m4_printf("%d passed, %d failed\n", tests_passed, tests_failed);
    return tests_failed;
}

int main(void)
{
    static char cmd[256];
    const char *dir = "build/target";
    char *p;
    sc_m4_systick_start(0);
    /* argv[0] is the image, argv[1] the directory of the e2e files */
    if (sc_m4_semi_cmdline(cmd, sizeof cmd) == 0) {
        p = strchr(cmd, ' ');
        if (p != NULL) {
            while (*p == ' ') {
                *p++ = '\0';
            }
            if (*p != '\0') {
                dir = p;
                p = strchr(p, ' ');
                if (p != NULL) {
                    *p = '\0';
                }
            }
        }
    }
    sc_m4_printf("selfcal target tests (Cortex-M4F, float32, %s)\n", SC_REAL_NAME);
    tt_unit_tests();
    tt_store_tests();
    tt_e2e_tests(dir);
    return tt_summary() == 0 ? 0 : 1;
}

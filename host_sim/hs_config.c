/* hs_config.c - host_sim's configuration file (hs_config.h). */
#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include "sch_text.h"
#include "hs_config.h"

#define MAX_LINE 1024
/* a configuration is a few dozen lines: anything larger is not one */
#define MAX_FILE_BYTES (1L << 20)
#define MAX_WORDS 4
#define WHY 512

/* The estimable groups (sc_calib.h SC_GROUP_*) by their INTERFACES.md prefix. */
static const struct {
    const char *name;
    uint32_t bit;
} k_groups[] = {
    {"acc.bias", SC_GROUP_ACC_BIAS},
    {"acc.gamma", SC_GROUP_ACC_GAMMA},
    {"gyro.bias", SC_GROUP_GYRO_BIAS},
    {"gyro.theta", SC_GROUP_GYRO_THETA},
    {"acc.bias_tc", SC_GROUP_ACC_BIAS_TC},
    {"acc.scale_tc", SC_GROUP_ACC_SCALE_TC},
    {"gyro.bias_tc", SC_GROUP_GYRO_BIAS_TC},
    {"gyro.scale_tc", SC_GROUP_GYRO_SCALE_TC},
    {"gyro.bias_tdot", SC_GROUP_GYRO_BIAS_TDOT},
#if SC_WITH_GSENS
    {"gyro.gsens", SC_GROUP_GYRO_GSENS},
#endif
#if SC_WITH_LEVER
    {"lever", SC_GROUP_LEVER},
#endif
};
#define N_GROUPS ((int)(sizeof k_groups / sizeof k_groups[0]))

/* Keys of the stream (imu_config_t) and of what the model lacks: refused
 * with an explanation rather than as unknown. */
static const char *const k_stream_keys[] = {
    "sample_rate", "sample_rate_hz", "rate", "imu_rate", "dtheta_lsb", "dtheta_lsb_lo",
    "dv_lsb", "temp_lsb", "temp_lsb_c", "latitude", "latitude_rad", "gravity", "g",
};
static const char *const k_bi_keys[] = {
    "gyro_bi", "acc_bi", "gyro_bias_instability", "acc_bias_instability", "gyro_bi_sigma",
    "acc_bi_sigma",
};

static const char *const k_keys[] = {
    "grade", "sigma0", "p0", "estimate", "gyro_arw", "acc_vrw", "t_ref", "filter_period_us",
    "gate_chi2", "align_s", "max_bridge", "gyrocompass", "motion", "gyro_bias_rw", "acc_bias_rw",
};
#define KNOWN_KEYS                                                                            \
    "grade, sigma0, p0, estimate, gyro_arw, acc_vrw, t_ref, filter_period_us, gate_chi2, "    \
    "align_s, max_bridge, gyrocompass, motion, gyro_bias_rw, acc_bias_rw"

static int in_list(const char *s, const char *const *list, size_t count)
{
    size_t i;
    for (i = 0; i < count; i++) {
        if (strcmp(s, list[i]) == 0) {
            return 1;
        }
    }
    return 0;
}

static int yes_no(const char *s, int *out)
{
    if (strcmp(s, "yes") == 0) {
        *out = 1;
        return 0;
    }
    if (strcmp(s, "no") == 0) {
        *out = 0;
        return 0;
    }
    return -1;
}

static int group_of(const char *name, uint32_t *bit)
{
    char g[64];
    const size_t len = strlen(name);
    int i;
    /* "gyro.bias_tdot" or "gyro.bias_tdot.*" */
    if (len >= sizeof g) {
        return -1;
    }
    memcpy(g, name, len + 1);
    if (len > 2 && strcmp(g + len - 2, ".*") == 0) {
        g[len - 2] = 0;
    }
    for (i = 0; i < N_GROUPS; i++) {
        if (strcmp(g, k_groups[i].name) == 0) {
            *bit = k_groups[i].bit;
            return 0;
        }
    }
    return -1;
}

static void unknown_name(const char *name, char *why)
{
    if (strncmp(name, "lever.", 6) == 0 || strncmp(name, "gyro.gsens.", 11) == 0) {
        snprintf(why, WHY,
                 "'%s': not a parameter of this build (lever.* needs a library built with "
                 "SC_WITH_LEVER=1, gyro.gsens.* with SC_WITH_GSENS=1)",
                 name);
    } else {
        snprintf(why, WHY,
                 "unknown parameter '%s' (INTERFACES.md names such as acc.bias.x, "
                 "gyro.theta.xy, or a group such as acc.bias.*)",
                 name);
    }
}

/* sigma0 / p0 NAME|GROUP.* VALUE */
static int per_parameter(sc_config_t *c, const char *key, const char *name, const char *val,
                         char *why)
{
    const int is_sigma = strcmp(key, "sigma0") == 0;
    const size_t len = strlen(name);
    const int wild = len > 2 && strcmp(name + len - 2, ".*") == 0;
    double v;
    int i, matched = 0;
    if (sch_text_real(val, &v) != 0) {
        snprintf(why, WHY, "%s %s: not a finite number: '%s'", key, name, val);
        return -1;
    }
    if (is_sigma && v < 0.0) {
        snprintf(why, WHY, "sigma0 %s: negative sigma %s", name, val);
        return -1;
    }
    if (is_sigma && v == 0.0) {
        snprintf(why, WHY,
                 "sigma0 %s: zero sigma (the library needs sigma0 > 0; to hold a group at its "
                 "p0 use 'estimate GROUP no')",
                 name);
        return -1;
    }
    for (i = SC_N_NAV; i < SC_N_STATES; i++) {
        const sc_state_info_t *info = sc_state_info(i);
        const int hit = wild ? strncmp(info->name, name, len - 1) == 0
                             : strcmp(info->name, name) == 0;
        sc_real_t r;
        if (!hit) {
            continue;
        }
        r = (sc_real_t)(v / (double)info->unit->si_per_unit);
        if (!isfinite((double)r) || (is_sigma && !(r > 0))) {
            snprintf(why, WHY, "%s %s: %s is out of range for this build's %s", key, name, val,
                     SC_REAL_NAME);
            return -1;
        }
        if (is_sigma) {
            c->sigma0[i] = r;
        } else {
            c->p0[i] = r;
        }
        matched++;
    }
    if (matched == 0) {
        unknown_name(name, why);
        return -1;
    }
    return 0;
}

/* One line's words; 0, or -1 with the reason in why. */
static int apply(hs_config_t *hc, char **w, int nw, int line, sc_grade_t base, int grade_given,
                 int first_key, char *why)
{
    sc_config_t *c = &hc->cfg;
    const char *k = w[0];
    const int want = strcmp(k, "sigma0") == 0 || strcmp(k, "p0") == 0 ||
                     strcmp(k, "estimate") == 0 ? 3 : 2;
    double v = 0.0;
    long l = 0;
    int b = 0;
    if (in_list(k, k_stream_keys, sizeof k_stream_keys / sizeof k_stream_keys[0])) {
        snprintf(why, WHY,
                 "'%s' is a property of the sensor stream: the LSBs, rate, latitude and gravity "
                 "come from each unit's imu_config_t only (INTERFACES.md), never from a file "
                 "that could disagree with the stream",
                 k);
        return -1;
    }
    if (in_list(k, k_bi_keys, sizeof k_bi_keys / sizeof k_bi_keys[0])) {
        snprintf(why, WHY,
                 "'%s': the library models bias instability as a random walk: give "
                 "gyro_bias_rw (rad/s/sqrt(s)) or acc_bias_rw ((m/s^2)/sqrt(s)); a "
                 "Gauss-Markov sigma s with time constant tau is about s sqrt(2/tau)",
                 k);
        return -1;
    }
    if (!in_list(k, k_keys, sizeof k_keys / sizeof k_keys[0])) {
        snprintf(why, WHY, "unknown key '%s' (known: " KNOWN_KEYS ")", k);
        return -1;
    }
    if (nw != want) {
        snprintf(why, WHY, "%s: expected %s", k,
                 want == 3 ? (strcmp(k, "estimate") == 0 ? "'estimate GROUP yes|no'"
                                                         : "a name (or GROUP.*) and a value")
                           : "exactly one value");
        return -1;
    }
    if (strcmp(k, "grade") == 0) {
        sc_grade_t g;
        if (hc->grade_line != 0) {
            snprintf(why, WHY, "grade given twice (first on line %d)", hc->grade_line);
            return -1;
        }
        if (!first_key) {
            snprintf(why, WHY, "grade must be the first key (it is the base the other lines "
                               "modify)");
            return -1;
        }
        if (sch_text_grade(w[1], &g) != 0) {
            snprintf(why, WHY, "grade: nav, mems or consumer, not '%s'", w[1]);
            return -1;
        }
        if (grade_given && g != base) {
            snprintf(why, WHY, "grade %s disagrees with --grade %s", w[1],
                     sch_text_grade_name(base));
            return -1;
        }
        hc->grade_line = line;
        return sc_config_default(c, g) == SC_OK ? 0 : -1;
    }
    if (strcmp(k, "sigma0") == 0 || strcmp(k, "p0") == 0) {
        return per_parameter(c, k, w[1], w[2], why);
    }
    if (strcmp(k, "estimate") == 0) {
        uint32_t bit;
        if (group_of(w[1], &bit) != 0) {
            if (strncmp(w[1], "lever", 5) == 0 || strncmp(w[1], "gyro.gsens", 10) == 0) {
                snprintf(why, WHY, "estimate %s: not a group of this build (lever needs a "
                                   "library built with SC_WITH_LEVER=1, gyro.gsens with "
                                   "SC_WITH_GSENS=1)",
                         w[1]);
            } else {
                snprintf(why, WHY, "estimate: unknown group '%s' (acc.bias, acc.gamma, "
                                   "gyro.bias, gyro.theta, acc.bias_tc, acc.scale_tc, "
                                   "gyro.bias_tc, gyro.scale_tc, gyro.bias_tdot)",
                         w[1]);
            }
            return -1;
        }
        if (yes_no(w[2], &b) != 0) {
            snprintf(why, WHY, "estimate %s: yes or no, not '%s'", w[1], w[2]);
            return -1;
        }
        c->groups = b ? (c->groups | bit) : (c->groups & ~bit);
        return 0;
    }
    if (strcmp(k, "gyrocompass") == 0) {
        if (yes_no(w[1], &b) != 0) {
            snprintf(why, WHY, "gyrocompass: yes or no, not '%s'", w[1]);
            return -1;
        }
        c->gyrocompass = (int16_t)b;
        return 0;
    }
    if (strcmp(k, "motion") == 0) {
        if (sch_text_motion(w[1], &c->motion) != 0) {
            snprintf(why, WHY, "motion: table or hand, not '%s'", w[1]);
            return -1;
        }
        return 0;
    }
    if (strcmp(k, "filter_period_us") == 0 || strcmp(k, "align_s") == 0 ||
        strcmp(k, "max_bridge") == 0) {
        if (sch_text_long(w[1], INT32_MIN, INT32_MAX, &l) != 0) {
            snprintf(why, WHY, "%s: not an integer: '%s'", k, w[1]);
            return -1;
        }
        if (strcmp(k, "filter_period_us") == 0) {
            c->filter_period_us = (int32_t)l;
        } else if (strcmp(k, "align_s") == 0) {
            c->align_s = (int32_t)l;
        } else {
            c->max_bridge = (int32_t)l;
        }
        return 0;
    }
    if (sch_text_real(w[1], &v) != 0) {
        snprintf(why, WHY, "%s: not a finite number: '%s'", k, w[1]);
        return -1;
    }
    if (strcmp(k, "t_ref") == 0) {
        c->t_ref_c = (sc_real_t)v;
        return 0;
    }
    if (strcmp(k, "gyro_bias_rw") == 0 || strcmp(k, "acc_bias_rw") == 0) {
        if (!(v >= 0.0)) {
            snprintf(why, WHY, "%s: a random walk >= 0, not %s", k, w[1]);
            return -1;
        }
        if (k[0] == 'g') {
            c->gyro_bias_rw = (sc_real_t)v;
        } else {
            c->acc_bias_rw = (sc_real_t)v;
        }
        return 0;
    }
    if (!(v > 0.0) && strcmp(k, "gate_chi2") != 0) {
        snprintf(why, WHY, "%s: a noise density > 0, not %s", k, w[1]);
        return -1;
    }
    if (strcmp(k, "gyro_arw") == 0) {
        c->gyro_arw = (sc_real_t)v;
    } else if (strcmp(k, "acc_vrw") == 0) {
        c->acc_vrw = (sc_real_t)v;
    } else {
        c->gate_chi2 = (sc_real_t)v;
    }
    return 0;
}

int hs_config_load(const char *path, sc_grade_t grade, int grade_given, hs_config_t *c,
                   char *err, size_t n)
{
    FILE *f;
    sc_calib_t *scratch;
    char buf[MAX_LINE + 1], why[WHY];
    int line = 0, first_key = 1, rc = 0;
    long total = 0;
    memset(c, 0, sizeof *c);
    if (sc_config_default(&c->cfg, grade) != SC_OK) {
        snprintf(err, n, "%s: bad base grade", path);
        return -1;
    }
    f = sch_text_open_regular(path);
    if (f == NULL) {
        const int e = errno;
        snprintf(err, n, "--config: cannot open '%s': %s", path,
                 e == EISDIR ? "a directory, not a regular file"
                 : e == EINVAL ? "not a regular file (a device, pipe or socket)"
                               : strerror(e));
        return -1;
    }
    {
        struct stat st;
        if (fstat(fileno(f), &st) == 0 && st.st_size > MAX_FILE_BYTES) {
            snprintf(err, n, "--config: '%s' is larger than %ld bytes", path, MAX_FILE_BYTES);
            fclose(f);
            return -1;
        }
    }
    scratch = malloc(sizeof *scratch);
    if (scratch == NULL) {
        fclose(f);
        snprintf(err, n, "%s: out of memory", path);
        return -1;
    }
    for (;;) {
        char *w[MAX_WORDS];
        size_t len = 0;
        int nw, ch = 0, nul = -1;
        sc_status_t st;
        /* one line, read byte by byte: a NUL byte is an error at its line,
         * never the silent end of the line; bounded by MAX_FILE_BYTES */
        while (len < MAX_LINE && (ch = getc(f)) != EOF) {
            if (ch == 0 && nul < 0) {
                nul = (int)len;
            }
            buf[len++] = (char)ch;
            if (ch == '\n') {
                break;
            }
        }
        buf[len] = 0;
        total += (long)len;
        if (len == 0) {
            break;
        }
        if (total > MAX_FILE_BYTES) {
            snprintf(err, n, "%s:%d: the file grew past %ld bytes", path, line + 1,
                     MAX_FILE_BYTES);
            rc = -1;
            break;
        }
        line++;
        if (nul >= 0) {
            snprintf(err, n, "%s:%d: a NUL byte at column %d: not a text line", path, line,
                     nul + 1);
            rc = -1;
            break;
        }
        if (len == MAX_LINE && buf[len - 1] != '\n' && (ch = getc(f)) != EOF) {
            snprintf(err, n, "%s:%d: line longer than %d characters", path, line, MAX_LINE - 1);
            rc = -1;
            break;
        }
        nw = sch_text_words(buf, w, MAX_WORDS);
        if (nw == 0) {
            continue;
        }
        if (nw > MAX_WORDS) {
            snprintf(err, n, "%s:%d: too many words", path, line);
            rc = -1;
            break;
        }
        why[0] = 0;
        if (apply(c, w, nw, line, grade, grade_given, first_key, why) != 0) {
            snprintf(err, n, "%s:%d: %s", path, line, why);
            rc = -1;
            break;
        }
        first_key = 0;
        /* what the library accepts, with the grade's default stream */
        st = sc_init(scratch, &c->cfg);
        if (st != SC_OK) {
            snprintf(err, n,
                     "%s:%d: the library refuses the configuration from this line on (sc_init: "
                     "%s; it needs filter_period_us >= 1000, align_s >= 1, max_bridge 0..%d, "
                     "gate_chi2 >= 0, finite t_ref)",
                     path, line, sc_status_str(st), SC_MAX_BRIDGE);
            rc = -1;
        }
    }
    if (rc == 0 && ferror(f)) {
        snprintf(err, n, "%s: read error", path);
        rc = -1;
    }
    c->lines = line;
    free(scratch);
    fclose(f);
    return rc;
}

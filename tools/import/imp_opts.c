/* imp_opts.c - sc_import's command line (imp_opts.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "sch_text.h"
#include "imp_opts.h"

void imp_opts_default(imp_opts_t *o)
{
    memset(o, 0, sizeof *o);
    o->format = -1;
    o->header = -1;
    o->time_scale = 1.0;
    o->gyro_unit = IMP_U_RADS;
    o->acc_unit = IMP_U_MS2;
    o->g0 = IMP_G0;
    o->temp_lsb = 1.0 / 256.0;
    o->temp_rate_hz = 10.0;
    o->unit_id = 1;
    o->latitude_rad = 45.0 * IMP_DEG;
    o->max_gap = 5.0;
    o->max_line = 65536;
    o->max_bytes = 4LL << 30;
}

void imp_opts_usage(FILE *f)
{
    fputs(
        "usage: sc_import IN.csv OUT.lcmlog --gyro X,Y,Z --acc X,Y,Z (--rate HZ | --time COL) [options]\n"
        "A recording (CSV, or columns separated by blanks; '#' lines are comments) -> an LCM\n"
        "log of INTERFACES.md (imu_config_t at the start and every second, imu_raw_t per row,\n"
        "temperature_t if there are temperature columns, control_t \"end\") for host_sim --log.\n"
        "A column is a header name or a 1-based index.\n"
        "  --in FILE, --out FILE   the same as the two positional arguments\n"
        "  --format auto|csv|ws    (default auto: CSV if the first line has a comma)\n"
        "  --header auto|yes|no    (default auto: the first line is a header if a field of\n"
        "                          it is not a number)\n"
        "  --gyro X,Y,Z            gyro columns; --gyro-unit rad/s|deg/s|counts (default rad/s)\n"
        "  --acc X,Y,Z             accelerometer columns; --acc-unit m/s^2|g|counts (default m/s^2)\n"
        "  --gyro-lsb Vunit        counts: one count, e.g. 0.06103515625deg/s or 1.0653e-3rad/s\n"
        "  --acc-lsb Vunit         counts: one count, e.g. 4.8828125e-4g or 4.790039e-3m/s^2\n"
        "  --gyro-zero C, --acc-zero C   counts: zero offset subtracted first (default 0)\n"
        "  --g M/S^2               one g for --acc-unit g and g LSBs (default 9.80665)\n"
        "  --rate HZ               fixed sample rate [1, 100000]; with --time: the nominal rate\n"
        "                          (default then: the median of the first 100 intervals)\n"
        "  --time COL              time stamps (end of each sample); --time-unit s|ms|us|ns\n"
        "  --max-gap N             a time step over N nominal periods is a gap (default 5)\n"
        "  --temp COL | --temp AX,AY,AZ,GX,GY,GZ   temperatures, deg C (one for all sensors\n"
        "                          or one per sensor); default: none\n"
        "  --temp-rate HZ          temperature_t rate, the mean of the rows (default 10)\n"
        "  --temp-lsb C            deg C per count (default 1/256)\n"
        "  --dtheta-lsb RAD        angle increment LSB (default 1e-8, raised x10 until\n"
        "                          2000 deg/s fits int32), --dv-lsb M/S (default 1e-7; 16 g)\n"
        "  --passthrough           counts in, the same counts out (both sensors counts, --rate):\n"
        "                          dtheta_lsb = gyro LSB / rate, dv_lsb = acc LSB / rate\n"
        "  --unit-id N             [0, 2147483647] (default 1); --name TEXT (default: IN's name)\n"
        "  --latitude DEG          [-90, 90] (default 45)\n"
        "  --gravity M/S^2         [9.7, 9.9] (default: normal gravity at the latitude)\n"
        "  --utime0 US             utime of the start of the first sample (default 0)\n"
        "  --skip-bad              skip bad rows (counted; each leaves a gap in seq) instead of\n"
        "                          stopping at the first with a file:line error\n"
        "  --max-line BYTES        longest line [64, 1048576] (default 65536)\n"
        "  --max-bytes BYTES       largest input [1, 2^40] (default 4 GiB)\n"
        "  --quiet                 no summary on stderr\n",
        f);
}

static int in_range(const char *v, double lo, double hi, double *out)
{
    return sch_text_real(v, out) == 0 && *out >= lo && *out <= hi ? 0 : -1;
}

double imp_default_dtheta_lsb(double rate_hz)
{
    double lsb = 1e-8;
    while (2000.0 * IMP_DEG * 2.0 / rate_hz / lsb > 2147483647.0) {
        lsb *= 10.0;
    }
    return lsb;
}

double imp_default_dv_lsb(double rate_hz)
{
    double lsb = 1e-7;
    while (16.0 * IMP_G0 * 2.0 / rate_hz / lsb > 2147483647.0) {
        lsb *= 10.0;
    }
    return lsb;
}

static int is_integer(double v)
{
    return floor(v) == v;
}

/* The checks between options, after all are read. */
static int check(imp_opts_t *o, char *err, size_t n)
{
    if (o->in_path == NULL || o->out_path == NULL) {
        snprintf(err, n, "give the input and the output file");
        return -1;
    }
    if (o->gyro_cols == NULL || o->acc_cols == NULL) {
        snprintf(err, n, "--gyro X,Y,Z and --acc X,Y,Z are needed");
        return -1;
    }
    if (o->time_col == NULL && o->rate_hz == 0.0) {
        snprintf(err, n, "give --rate HZ (fixed rate) or --time COL (time stamps)");
        return -1;
    }
    if ((o->gyro_unit == IMP_U_COUNTS) != (o->gyro_lsb_si > 0.0)) {
        snprintf(err, n, "--gyro-lsb goes with --gyro-unit counts, and counts need it");
        return -1;
    }
    if ((o->acc_unit == IMP_U_COUNTS) != (o->acc_lsb_si > 0.0)) {
        snprintf(err, n, "--acc-lsb goes with --acc-unit counts, and counts need it");
        return -1;
    }
    if ((o->gyro_zero != 0.0 && o->gyro_unit != IMP_U_COUNTS) ||
        (o->acc_zero != 0.0 && o->acc_unit != IMP_U_COUNTS)) {
        snprintf(err, n, "a zero offset (--gyro-zero, --acc-zero) is for counts only");
        return -1;
    }
    if (o->passthrough) {
        if (o->gyro_unit != IMP_U_COUNTS || o->acc_unit != IMP_U_COUNTS) {
            snprintf(err, n, "--passthrough needs --gyro-unit counts and --acc-unit counts");
            return -1;
        }
        if (o->time_col != NULL || o->rate_hz == 0.0) {
            snprintf(err, n, "--passthrough needs a fixed --rate (and no --time): "
                             "the counts are increments over one nominal period");
            return -1;
        }
        if (!is_integer(o->gyro_zero) || !is_integer(o->acc_zero)) {
            snprintf(err, n, "--passthrough needs integer zero offsets");
            return -1;
        }
        if (o->have_dtheta_lsb || o->have_dv_lsb) {
            snprintf(err, n, "--passthrough derives the LSBs: no --dtheta-lsb / --dv-lsb");
            return -1;
        }
    }
    if (!o->have_gravity) {
        o->gravity = imp_normal_gravity(o->latitude_rad);
    }
    if (o->name[0] == 0) {
        const char *b = strrchr(o->in_path, '/');
        snprintf(o->name, sizeof o->name, "sc_import %s", b != NULL ? b + 1 : o->in_path);
    }
    return 0;
}

int imp_opts_parse(int argc, char **argv, imp_opts_t *o, char *err, size_t n)
{
    int i, npos = 0;
    double d;
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            imp_opts_usage(stdout);
            return 1;
        } else if (strncmp(a, "--", 2) != 0) {
            if (npos == 0 && o->in_path == NULL) {
                o->in_path = a;
            } else if (npos <= 1 && o->out_path == NULL) {
                o->out_path = a;
            } else {
                snprintf(err, n, "one input and one output file only: '%s'", a);
                return -1;
            }
            npos++;
        } else if (strcmp(a, "--skip-bad") == 0) {
            o->skip_bad = 1;
        } else if (strcmp(a, "--passthrough") == 0) {
            o->passthrough = 1;
        } else if (strcmp(a, "--quiet") == 0) {
            o->quiet = 1;
        } else if (v == NULL) {
            snprintf(err, n, "unknown option or missing value: %s", a);
            return -1;
        } else {
            i++;
            if (strcmp(a, "--in") == 0) {
                o->in_path = v;
            } else if (strcmp(a, "--out") == 0) {
                o->out_path = v;
            } else if (strcmp(a, "--format") == 0) {
                if (strcmp(v, "auto") == 0) {
                    o->format = -1;
                } else if (strcmp(v, "csv") == 0) {
                    o->format = 1;
                } else if (strcmp(v, "ws") == 0) {
                    o->format = 0;
                } else {
                    snprintf(err, n, "--format: auto, csv or ws, not '%s'", v);
                    return -1;
                }
            } else if (strcmp(a, "--header") == 0) {
                if (strcmp(v, "auto") == 0) {
                    o->header = -1;
                } else if (strcmp(v, "yes") == 0) {
                    o->header = 1;
                } else if (strcmp(v, "no") == 0) {
                    o->header = 0;
                } else {
                    snprintf(err, n, "--header: auto, yes or no, not '%s'", v);
                    return -1;
                }
            } else if (strcmp(a, "--gyro") == 0) {
                o->gyro_cols = v;
            } else if (strcmp(a, "--acc") == 0) {
                o->acc_cols = v;
            } else if (strcmp(a, "--time") == 0) {
                o->time_col = v;
            } else if (strcmp(a, "--temp") == 0) {
                o->temp_cols = v;
            } else if (strcmp(a, "--time-unit") == 0) {
                static const struct {
                    const char *s;
                    double scale;
                } tu[] = {{"s", 1.0}, {"ms", 1e-3}, {"us", 1e-6}, {"ns", 1e-9}};
                size_t k;
                for (k = 0; k < 4 && strcmp(v, tu[k].s) != 0; k++) {
                }
                if (k == 4) {
                    snprintf(err, n, "--time-unit: s, ms, us or ns, not '%s'", v);
                    return -1;
                }
                o->time_scale = tu[k].scale;
            } else if (strcmp(a, "--rate") == 0) {
                if (in_range(v, 1.0, 100000.0, &o->rate_hz) != 0) {
                    snprintf(err, n, "--rate: Hz in [1, 100000], not '%s'", v);
                    return -1;
                }
            } else if (strcmp(a, "--gyro-unit") == 0) {
                if (imp_unit_parse(v, IMP_GYRO, 1, &o->gyro_unit) != 0) {
                    snprintf(err, n, "--gyro-unit: rad/s, deg/s or counts, not '%s'", v);
                    return -1;
                }
            } else if (strcmp(a, "--acc-unit") == 0) {
                if (imp_unit_parse(v, IMP_ACC, 1, &o->acc_unit) != 0) {
                    snprintf(err, n, "--acc-unit: m/s^2, g or counts, not '%s'", v);
                    return -1;
                }
            } else if (strcmp(a, "--gyro-lsb") == 0) {
                if (imp_lsb_parse(v, IMP_GYRO, 1.0, &o->gyro_lsb_si) != 0 ||
                    !(o->gyro_lsb_si <= 1.0)) {
                    snprintf(err, n, "--gyro-lsb: a value > 0 with rad/s or deg/s glued on "
                                     "(e.g. 0.06103515625deg/s), at most 1 rad/s, not '%s'", v);
                    return -1;
                }
            } else if (strcmp(a, "--acc-lsb") == 0) {
                /* g is applied below, when --g is known: keep the text */
                double tmp;
                if (imp_lsb_parse(v, IMP_ACC, IMP_G0, &tmp) != 0 || !(tmp <= 10.0)) {
                    snprintf(err, n, "--acc-lsb: a value > 0 with m/s^2 or g glued on "
                                     "(e.g. 4.8828125e-4g), at most 10 m/s^2, not '%s'", v);
                    return -1;
                }
                o->acc_lsb_si = tmp;
                o->acc_lsb_text = v;
            } else if (strcmp(a, "--gyro-zero") == 0) {
                if (in_range(v, -1e9, 1e9, &o->gyro_zero) != 0) {
                    snprintf(err, n, "--gyro-zero: counts in [-1e9, 1e9], not '%s'", v);
                    return -1;
                }
            } else if (strcmp(a, "--acc-zero") == 0) {
                if (in_range(v, -1e9, 1e9, &o->acc_zero) != 0) {
                    snprintf(err, n, "--acc-zero: counts in [-1e9, 1e9], not '%s'", v);
                    return -1;
                }
            } else if (strcmp(a, "--g") == 0) {
                if (in_range(v, 9.7, 9.9, &o->g0) != 0) {
                    snprintf(err, n, "--g: m/s^2 in [9.7, 9.9], not '%s'", v);
                    return -1;
                }
            } else if (strcmp(a, "--dtheta-lsb") == 0) {
                if (in_range(v, 1e-12, 1e-2, &o->dtheta_lsb) != 0) {
                    snprintf(err, n, "--dtheta-lsb: rad in [1e-12, 1e-2], not '%s'", v);
                    return -1;
                }
                o->have_dtheta_lsb = 1;
            } else if (strcmp(a, "--dv-lsb") == 0) {
                if (in_range(v, 1e-12, 1e-1, &o->dv_lsb) != 0) {
                    snprintf(err, n, "--dv-lsb: m/s in [1e-12, 0.1], not '%s'", v);
                    return -1;
                }
                o->have_dv_lsb = 1;
            } else if (strcmp(a, "--temp-lsb") == 0) {
                if (in_range(v, 1e-4, 1.0, &o->temp_lsb) != 0) {
                    snprintf(err, n, "--temp-lsb: deg C in [1e-4, 1], not '%s'", v);
                    return -1;
                }
            } else if (strcmp(a, "--temp-rate") == 0) {
                if (in_range(v, 0.01, 100000.0, &o->temp_rate_hz) != 0) {
                    snprintf(err, n, "--temp-rate: Hz in [0.01, 100000], not '%s'", v);
                    return -1;
                }
            } else if (strcmp(a, "--unit-id") == 0) {
                long l;
                if (sch_text_long(v, 0, 2147483647L, &l) != 0) {
                    snprintf(err, n, "--unit-id: an integer in [0, 2147483647], not '%s'", v);
                    return -1;
                }
                o->unit_id = (int32_t)l;
            } else if (strcmp(a, "--name") == 0) {
                if (strlen(v) >= IMP_NAME_MAX) {
                    snprintf(err, n, "--name: at most %d bytes", IMP_NAME_MAX - 1);
                    return -1;
                }
                strcpy(o->name, v);
            } else if (strcmp(a, "--latitude") == 0) {
                if (in_range(v, -90.0, 90.0, &d) != 0) {
                    snprintf(err, n, "--latitude: degrees in [-90, 90], not '%s'", v);
                    return -1;
                }
                o->latitude_rad = d * IMP_DEG;
            } else if (strcmp(a, "--gravity") == 0) {
                if (in_range(v, 9.7, 9.9, &o->gravity) != 0) {
                    snprintf(err, n, "--gravity: m/s^2 in [9.7, 9.9], not '%s'", v);
                    return -1;
                }
                o->have_gravity = 1;
            } else if (strcmp(a, "--utime0") == 0) {
                if (in_range(v, 0.0, 4e18, &d) != 0 || !is_integer(d)) {
                    snprintf(err, n, "--utime0: microseconds, an integer in [0, 4e18], not '%s'", v);
                    return -1;
                }
                o->utime0 = (int64_t)d;
            } else if (strcmp(a, "--max-gap") == 0) {
                if (in_range(v, 1.5, 1e6, &o->max_gap) != 0) {
                    snprintf(err, n, "--max-gap: nominal periods in [1.5, 1e6], not '%s'", v);
                    return -1;
                }
            } else if (strcmp(a, "--max-line") == 0) {
                long l;
                if (sch_text_long(v, 64, 1048576L, &l) != 0) {
                    snprintf(err, n, "--max-line: bytes in [64, 1048576], not '%s'", v);
                    return -1;
                }
                o->max_line = l;
            } else if (strcmp(a, "--max-bytes") == 0) {
                if (in_range(v, 1.0, 1099511627776.0, &d) != 0 || !is_integer(d)) {
                    snprintf(err, n, "--max-bytes: an integer in [1, 2^40], not '%s'", v);
                    return -1;
                }
                o->max_bytes = (long long)d;
            } else {
                snprintf(err, n, "unknown option: %s", a);
                return -1;
            }
        }
    }
    if (o->acc_lsb_text != NULL) {
        /* now that --g is known */
        (void)imp_lsb_parse(o->acc_lsb_text, IMP_ACC, o->g0, &o->acc_lsb_si);
    }
    return check(o, err, n);
}

/*
 * imp_main.c - sc_import: a user's recording (CSV or blank-separated text)
 * -> an LCM log of INTERFACES.md's messages that host_sim --log reads.
 * `sc_import --help` lists the options; docs/HOST.md has a worked example.
 *
 * Per row: rates * the sample period -> increments -> counts of the LSBs
 * written into imu_config_t, each axis carrying its rounding remainder.
 * seq is the row's index among the data rows, so a skipped row (--skip-bad)
 * is a gap in seq, which host_sim counts as a lost sample.
 */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>
#include "imp_core.h"
#include "imp_opts.h"
#include "sch_channels.h"
#include "sch_transport.h"
#include "selfcal_control_t.h"
#include "selfcal_imu_config_t.h"
#include "selfcal_imu_raw_t.h"
#include "selfcal_temperature_t.h"

#define MAX_FIELDS 1024
#define RATE_ROWS 101 /* rows buffered to find the nominal rate from time stamps */

/* Why a row was bad. */
enum {
    BAD_LONG = 0,
    BAD_SHORT,
    BAD_NUMBER,
    BAD_NONFINITE,
    BAD_COUNT,
    BAD_BACKWARDS,
    BAD_DUPLICATE,
    BAD_N
};
static const char *const bad_name[BAD_N] = {
    "too long", "short", "not a number", "NaN/inf", "not an integer count",
    "time backwards", "duplicate time"};

typedef struct {
    long line;       /* line number in the file */
    long row;        /* index among the data rows: seq */
    long double t;   /* time stamp, the column's own unit */
    double w[3], f[3]; /* SI (rad/s, m/s^2), or counts less zero (--passthrough) */
    double temp[6];  /* deg C */
} row_t;

typedef struct {
    const imp_opts_t *o;
    FILE *in;
    sch_transport_t *t;
    uint8_t buf[8192];
    char *line;
    char *header_copy;
    /* columns */
    int csv;
    int col_g[3], col_a[3], col_t, col_temp[6], n_temp, need;
    imp_conv_t cg, ca;
    /* the stream */
    int stream_ready;
    double rate, period;
    double dtheta_lsb, dv_lsb;
    imp_quant_t qg[3], qa[3];
    int64_t temp_period_us;
    /* state */
    long long bytes;
    long lineno, rows;
    int have_last_t;
    long double last_t;          /* last valid row's time (parse order) */
    char last_t_text[48];        /* as written, for messages */
    long last_t_line;
    int started;
    long double t_first, t_prev;
    long row_prev;
    double p_first;
    long long seq_offset;        /* samples marked lost for time gaps */
    int64_t next_cfg, next_temp, last_utime;
    double tsum[6];
    int tn;
    int32_t tseq;
    row_t pend[RATE_ROWS];
    int npend;
    /* counters */
    long written, skipped, bad[BAD_N], gaps;
    long long gap_lost;
    long sat_g, sat_a, temp_range, cfg_msgs, temp_msgs;
} imp_t;

static int error_at(const imp_t *m, long line, const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "%s:%ld: ", m->o->in_path, line);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    return -1;
}

/* A bad row: the error (returns -1), or with --skip-bad counted (returns 1). */
static int bad_row(imp_t *m, int why, const char *fmt, ...)
{
    va_list ap;
    if (m->o->skip_bad) {
        m->bad[why]++;
        if (++m->skipped <= 10 && !m->o->quiet) { /* the first few, then the count */
            fprintf(stderr, "%s:%ld: skipped: ", m->o->in_path, m->lineno);
            va_start(ap, fmt);
            vfprintf(stderr, fmt, ap);
            va_end(ap);
            fputs(m->skipped == 10 ? " (further skipped rows are only counted)\n" : "\n",
                  stderr);
        }
        return 1;
    }
    fprintf(stderr, "%s:%ld: ", m->o->in_path, m->lineno);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputs(" (--skip-bad skips such rows)\n", stderr);
    return -1;
}

/* ---- output --------------------------------------------------------------- */

static int publish(imp_t *m, const char *ch, int len, int64_t utime)
{
    if (len < 0 || sch_publish(m->t, ch, m->buf, len, utime) != 0) {
        fprintf(stderr, "sc_import: %s: writing failed\n", m->o->out_path);
        return -1;
    }
    return 0;
}

static int emit_config(imp_t *m, int64_t utime)
{
    selfcal_imu_config_t c;
    memset(&c, 0, sizeof c);
    c.utime = utime;
    c.unit_id = m->o->unit_id;
    c.sample_rate_hz = m->rate;
    c.dtheta_lsb = m->dtheta_lsb;
    c.dv_lsb = m->dv_lsb;
    c.temp_lsb = m->o->temp_lsb;
    c.latitude = m->o->latitude_rad;
    c.gravity = m->o->gravity;
    c.name = (char *)m->o->name;
    m->cfg_msgs++;
    return publish(m, SCH_CH_IMU_CONFIG,
                   selfcal_imu_config_t_encode(m->buf, 0, (int)sizeof m->buf, &c), utime);
}

static int emit_temperature(imp_t *m, int64_t utime)
{
    selfcal_temperature_t r;
    int i;
    memset(&r, 0, sizeof r);
    r.utime = utime;
    r.unit_id = m->o->unit_id;
    r.seq = m->tseq++;
    for (i = 0; i < 6; i++) {
        const double c = floor(m->tsum[i] / m->tn / m->o->temp_lsb + 0.5);
        int16_t v = 0;
        if (c >= -32768.0 && c <= 32767.0) {
            v = (int16_t)c;
        } else {
            r.status |= 1 << i;
            m->temp_range++;
        }
        if (i < 3) {
            r.accel[i] = v;
        } else {
            r.gyro[i - 3] = v;
        }
        m->tsum[i] = 0.0;
    }
    m->tn = 0;
    m->temp_msgs++;
    return publish(m, SCH_CH_TEMPERATURE,
                   selfcal_temperature_t_encode(m->buf, 0, (int)sizeof m->buf, &r), utime);
}

/* The stream description, once the rate is known; the first imu_config_t. */
static int start_stream(imp_t *m, double rate)
{
    const imp_opts_t *o = m->o;
    int i;
    m->rate = rate;
    m->period = 1.0 / rate;
    if (o->passthrough) {
        m->dtheta_lsb = o->gyro_lsb_si / rate;
        m->dv_lsb = o->acc_lsb_si / rate;
    } else {
        m->dtheta_lsb = o->have_dtheta_lsb ? o->dtheta_lsb : imp_default_dtheta_lsb(rate);
        m->dv_lsb = o->have_dv_lsb ? o->dv_lsb : imp_default_dv_lsb(rate);
    }
    for (i = 0; i < 3; i++) {
        m->qg[i].lsb = m->dtheta_lsb;
        m->qa[i].lsb = m->dv_lsb;
        m->qg[i].rem = m->qa[i].rem = 0.0;
    }
    m->temp_period_us = (int64_t)floor(1e6 / fmin(o->temp_rate_hz, rate) + 0.5);
    m->next_temp = o->utime0;
    m->next_cfg = o->utime0 + 1000000;
    m->stream_ready = 1;
    return emit_config(m, o->utime0);
}

static int32_t count_of(double v, int *sat)
{
    if (v > 2147483647.0) {
        *sat = 1;
        return INT32_MAX;
    }
    if (v < -2147483647.0) {
        *sat = 1;
        return -INT32_MAX;
    }
    return (int32_t)v;
}

/* One valid row -> imu_raw_t (and config / temperature when due). */
static int emit_row(imp_t *m, const row_t *r)
{
    const imp_opts_t *o = m->o;
    selfcal_imu_raw_t s;
    double P;
    int64_t utime;
    int i, sg = 0, sa = 0;
    if (o->time_col == NULL) {
        P = m->period;
        utime = o->utime0 + (int64_t)floor((double)(r->row + 1) * 1e6 / m->rate + 0.5);
    } else if (!m->started) {
        P = m->period;
        m->t_first = r->t;
        m->p_first = P;
        utime = o->utime0 + (int64_t)floor(P * 1e6 + 0.5);
    } else {
        const double dt = (double)((r->t - m->t_prev) * (long double)o->time_scale);
        const long missing = r->row - m->row_prev - 1; /* skipped rows in between */
        P = dt / (double)(missing + 1);
        if (P > o->max_gap * m->period) {
            long long extra;
            if (!o->skip_bad) {
                return error_at(m, r->line,
                                "time step of %.6g s, %.1f nominal periods (over --max-gap %g): "
                                "samples missing from the recording? (--skip-bad marks them lost)",
                                dt, dt / m->period, o->max_gap);
            }
            extra = (long long)floor(dt / m->period + 0.5) - 1 - missing;
            if (extra > 0) {
                m->seq_offset += extra;
                m->gap_lost += extra;
            }
            m->gaps++;
            P = m->period;
        }
        utime = o->utime0 +
                (int64_t)floorl(((r->t - m->t_first) * (long double)o->time_scale + m->p_first) *
                                    1e6L +
                                0.5L);
    }
    m->started = 1;
    m->t_prev = r->t;
    m->row_prev = r->row;
    if (utime >= m->next_cfg) {
        while (m->next_cfg <= utime) {
            m->next_cfg += 1000000;
        }
        if (emit_config(m, utime) != 0) {
            return -1;
        }
    }
    memset(&s, 0, sizeof s);
    s.utime = utime;
    s.unit_id = o->unit_id;
    s.seq = (int32_t)(uint32_t)((unsigned long long)(r->row + m->seq_offset) & 0xffffffffu);
    for (i = 0; i < 3; i++) {
        if (o->passthrough) {
            s.dtheta[i] = count_of(r->w[i], &sg);
            s.dv[i] = count_of(r->f[i], &sa);
        } else {
            s.dtheta[i] = imp_quant(&m->qg[i], r->w[i] * P, &sg);
            s.dv[i] = imp_quant(&m->qa[i], r->f[i] * P, &sa);
        }
    }
    s.status = (sg ? 1 : 0) | (sa ? 2 : 0);
    m->sat_g += sg;
    m->sat_a += sa;
    if (publish(m, SCH_CH_IMU_RAW, selfcal_imu_raw_t_encode(m->buf, 0, (int)sizeof m->buf, &s),
                utime) != 0) {
        return -1;
    }
    m->written++;
    m->last_utime = utime;
    if (m->n_temp > 0) {
        for (i = 0; i < 6; i++) {
            m->tsum[i] += r->temp[i];
        }
        m->tn++;
        if (utime >= m->next_temp) {
            while (m->next_temp <= utime) {
                m->next_temp += m->temp_period_us;
            }
            return emit_temperature(m, utime);
        }
    }
    return 0;
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* Time stamps without --rate: the nominal rate is the median of the first
 * intervals (per row, across skipped rows); then the buffered rows go out. */
static int flush_pending(imp_t *m)
{
    double iv[RATE_ROWS];
    int k, n = 0;
    if (!m->stream_ready) {
        double rate;
        for (k = 1; k < m->npend; k++) {
            iv[n++] = (double)((m->pend[k].t - m->pend[k - 1].t) * (long double)m->o->time_scale) /
                      (double)(m->pend[k].row - m->pend[k - 1].row);
        }
        if (n == 0) {
            fprintf(stderr, "%s: one data row: its sample period is unknown (give --rate)\n",
                    m->o->in_path);
            return -1;
        }
        qsort(iv, (size_t)n, sizeof iv[0], cmp_double);
        rate = 1.0 / iv[n / 2];
        if (!(rate >= 1.0 && rate <= 100000.0)) {
            fprintf(stderr, "%s: the time stamps say %.6g Hz, outside [1, 100000] Hz "
                            "(check --time-unit, or give --rate)\n",
                    m->o->in_path, rate);
            return -1;
        }
        if (start_stream(m, rate) != 0) {
            return -1;
        }
    }
    for (k = 0; k < m->npend; k++) {
        if (emit_row(m, &m->pend[k]) != 0) {
            return -1;
        }
    }
    m->npend = 0;
    return 0;
}

/* ---- input ---------------------------------------------------------------- */

/* One line into m->line: 1, 0 at the end, 2 longer than --max-line (with
 * --skip-bad the rest of it is read and dropped, else reading stops there),
 * -1 on a NUL byte (not a text file: /dev/zero ends at its first byte), an
 * input over --max-bytes, or a read error. Nothing reads without bound. */
static int read_line(imp_t *m)
{
    const long cap = m->o->max_line;
    long len = 0;
    int c, any = 0;
    while ((c = getc(m->in)) != EOF) {
        any = 1;
        if (++m->bytes > m->o->max_bytes) {
            fprintf(stderr, "%s:%ld: the input is larger than --max-bytes %lld\n",
                    m->o->in_path, m->lineno + 1, m->o->max_bytes);
            return -1;
        }
        if (c == '\n') {
            break;
        }
        if (c == 0) {
            fprintf(stderr, "%s:%ld: a NUL byte: not a text file\n", m->o->in_path,
                    m->lineno + 1);
            return -1;
        }
        if (len < cap) {
            m->line[len] = (char)c;
        }
        len++;
        if (len > cap && !m->o->skip_bad) {
            break;
        }
    }
    if (ferror(m->in)) {
        fprintf(stderr, "%s: read error: %s\n", m->o->in_path, strerror(errno));
        return -1;
    }
    if (!any) {
        return 0;
    }
    m->lineno++;
    m->line[len < cap ? len : cap] = 0;
    return len > cap ? 2 : 1;
}

static int blank_or_comment(const char *s)
{
    while (*s == ' ' || *s == '\t' || *s == '\r') {
        s++;
    }
    return *s == 0 || *s == '#';
}

static int resolve(imp_t *m, const char *what, const char *spec, char *const *names, int n,
                   int *col)
{
    *col = imp_column(spec, names, n, MAX_FIELDS);
    if (*col == -1) {
        fprintf(stderr, "%s:%ld: %s column '%s' is not in the header\n", m->o->in_path,
                m->lineno, what, spec);
        return -1;
    }
    if (*col == -2) {
        fprintf(stderr, "%s: %s column '%s': %s\n", m->o->in_path, what, spec,
                names == NULL ? "no header: give 1-based indices"
                              : "an index must be in [1, 1024]");
        return -1;
    }
    if (*col + 1 > m->need) {
        m->need = *col + 1;
    }
    return 0;
}

static int resolve_list(imp_t *m, const char *what, const char *list, int k, char *const *names,
                        int n, int *cols)
{
    char buf[1024], *items[6];
    int i;
    if (imp_list(list, buf, sizeof buf, items, k) != 0) {
        fprintf(stderr, "sc_import: %s: %d comma-separated columns, not '%s'\n", what, k, list);
        return -1;
    }
    for (i = 0; i < k; i++) {
        if (resolve(m, what, items[i], names, n, &cols[i]) != 0) {
            return -1;
        }
    }
    return 0;
}

/* The first line that is not blank or a comment: format, header, columns.
 * Returns 1 if it is a header (consumed), 0 if it is data, -1 on error. */
static int first_line(imp_t *m)
{
    const imp_opts_t *o = m->o;
    char *f[MAX_FIELDS + 1];
    int n, i, header = o->header;
    char *const *names = NULL;
    m->csv = o->format >= 0 ? o->format : strchr(m->line, ',') != NULL;
    m->header_copy = malloc(strlen(m->line) + 1);
    if (m->header_copy == NULL) {
        return error_at(m, m->lineno, "out of memory");
    }
    strcpy(m->header_copy, m->line);
    n = imp_split(m->header_copy, m->csv, f, MAX_FIELDS);
    if (n > MAX_FIELDS) {
        return error_at(m, m->lineno, "more than %d fields", MAX_FIELDS);
    }
    if (header < 0) {
        header = 0;
        for (i = 0; i < n; i++) {
            double v;
            if (imp_number(f[i], &v) == -1) {
                header = 1;
            }
        }
    }
    if (header) {
        names = f;
    }
    if (resolve_list(m, "--gyro", o->gyro_cols, 3, names, n, m->col_g) != 0 ||
        resolve_list(m, "--acc", o->acc_cols, 3, names, n, m->col_a) != 0) {
        return -1;
    }
    if (o->time_col != NULL && resolve(m, "--time", o->time_col, names, n, &m->col_t) != 0) {
        return -1;
    }
    if (o->temp_cols != NULL) {
        m->n_temp = strchr(o->temp_cols, ',') != NULL ? 6 : 1;
        if (resolve_list(m, "--temp", o->temp_cols, m->n_temp, names, n, m->col_temp) != 0) {
            fprintf(stderr, "sc_import: --temp: one column for all sensors, or six "
                            "(accel x y z, gyro x y z)\n");
            return -1;
        }
    }
    return header;
}

/* Field k of the row as a number: 0, or the bad-row result. */
static int field(imp_t *m, char **f, int k, const char *what, double *v)
{
    const int r = imp_number(f[k], v);
    if (r == -1) {
        return bad_row(m, BAD_NUMBER, "%s (column %d): not a number: '%.40s'", what, k + 1, f[k]);
    }
    if (r == -2) {
        return bad_row(m, BAD_NONFINITE, "%s (column %d): not finite: '%.40s'", what, k + 1,
                       f[k]);
    }
    return 0;
}

/* A data line -> a row (0), skipped (1), or fatal (-1). */
static int parse_row(imp_t *m, row_t *r)
{
    const imp_opts_t *o = m->o;
    char *f[MAX_FIELDS + 1];
    static const char *const gname[3] = {"gyro x", "gyro y", "gyro z"};
    static const char *const aname[3] = {"acc x", "acc y", "acc z"};
    int n, i, rc;
    n = imp_split(m->line, m->csv, f, MAX_FIELDS);
    if (n < m->need) {
        return bad_row(m, BAD_SHORT, "short row: %d field(s), column %d is needed", n, m->need);
    }
    r->line = m->lineno;
    for (i = 0; i < 3; i++) {
        double g, a;
        if ((rc = field(m, f, m->col_g[i], gname[i], &g)) != 0 ||
            (rc = field(m, f, m->col_a[i], aname[i], &a)) != 0) {
            return rc;
        }
        if (o->passthrough) {
            if (floor(g) != g || floor(a) != a) {
                return bad_row(m, BAD_COUNT, "%s: --passthrough needs integer counts",
                               floor(g) != g ? gname[i] : aname[i]);
            }
            r->w[i] = g - o->gyro_zero;
            r->f[i] = a - o->acc_zero;
        } else {
            r->w[i] = imp_to_si(&m->cg, g);
            r->f[i] = imp_to_si(&m->ca, a);
        }
    }
    for (i = 0; i < m->n_temp; i++) {
        if ((rc = field(m, f, m->col_temp[i], "temperature", &r->temp[i])) != 0) {
            return rc;
        }
    }
    for (i = m->n_temp; m->n_temp == 1 && i < 6; i++) {
        r->temp[i] = r->temp[0];
    }
    if (o->time_col != NULL) {
        const int t = imp_number_l(f[m->col_t], &r->t);
        if (t == -1) {
            return bad_row(m, BAD_NUMBER, "time (column %d): not a number: '%.40s'", m->col_t + 1,
                           f[m->col_t]);
        }
        if (t == -2) {
            return bad_row(m, BAD_NONFINITE, "time (column %d): not finite: '%.40s'",
                           m->col_t + 1, f[m->col_t]);
        }
        if (m->have_last_t && r->t < m->last_t) {
            return bad_row(m, BAD_BACKWARDS, "time goes backwards: %.40s after %s (line %ld)",
                           f[m->col_t], m->last_t_text, m->last_t_line);
        }
        if (m->have_last_t && r->t == m->last_t) {
            return bad_row(m, BAD_DUPLICATE, "duplicate time %.40s (line %ld)", f[m->col_t],
                           m->last_t_line);
        }
        m->have_last_t = 1;
        m->last_t = r->t;
        m->last_t_line = m->lineno;
        snprintf(m->last_t_text, sizeof m->last_t_text, "%.40s", f[m->col_t]);
    }
    return 0;
}

/* Reads the whole input; 0 or -1. */
static int run(imp_t *m)
{
    const imp_opts_t *o = m->o;
    int seen_first = 0;
    for (;;) {
        row_t r;
        int rc = read_line(m), k;
        if (rc < 0) {
            return -1;
        }
        if (rc == 0) {
            break;
        }
        if (rc == 1 && blank_or_comment(m->line)) {
            continue;
        }
        if (rc == 1 && !seen_first) {
            seen_first = 1;
            if (memcmp(m->line, "\xef\xbb\xbf", 3) == 0) { /* a UTF-8 byte order mark */
                memmove(m->line, m->line + 3, strlen(m->line + 3) + 1);
            }
            k = first_line(m);
            if (k < 0) {
                return -1;
            }
            if (k == 1) {
                continue;
            }
        }
        r.row = m->rows++;
        if (rc == 2) {
            k = bad_row(m, BAD_LONG, "longer than --max-line %ld bytes", o->max_line);
        } else {
            k = parse_row(m, &r);
        }
        if (k < 0) {
            return -1;
        }
        if (k > 0) {
            continue;
        }
        if (!m->stream_ready && o->rate_hz > 0.0 && start_stream(m, o->rate_hz) != 0) {
            return -1;
        }
        if (!m->stream_ready) {
            m->pend[m->npend++] = r;
            if (m->npend == RATE_ROWS && flush_pending(m) != 0) {
                return -1;
            }
        } else if (emit_row(m, &r) != 0) {
            return -1;
        }
    }
    if (m->npend > 0 && flush_pending(m) != 0) {
        return -1;
    }
    if (m->written == 0) {
        fprintf(stderr, "%s: no data row%s\n", o->in_path,
                m->skipped > 0 ? " that was not skipped" : "");
        return -1;
    }
    if (m->n_temp > 0 && m->tn > 0 && emit_temperature(m, m->last_utime) != 0) {
        return -1;
    }
    {
        selfcal_control_t c;
        memset(&c, 0, sizeof c);
        c.utime = m->last_utime;
        c.unit_id = -1; /* as sc_gen: the log is over for every unit in it */
        c.command = (char *)"end";
        return publish(m, SCH_CH_CONTROL,
                       selfcal_control_t_encode(m->buf, 0, (int)sizeof m->buf, &c),
                       m->last_utime);
    }
}

static void summary(const imp_t *m, double wall)
{
    const imp_opts_t *o = m->o;
    int i;
    fprintf(stderr,
            "sc_import: %s: %ld lines, %ld data rows read, %ld samples written, %ld skipped",
            o->in_path, m->lineno, m->rows, m->written, m->skipped);
    for (i = 0; i < BAD_N; i++) {
        if (m->bad[i] > 0) {
            fprintf(stderr, ", %s %ld", bad_name[i], m->bad[i]);
        }
    }
    fprintf(stderr, "; %ld time gaps (%lld samples marked lost)\n", m->gaps, m->gap_lost);
    fprintf(stderr,
            "sc_import: %s: unit %d, %.6g Hz, %.3f s of data, dtheta_lsb %.6g rad, dv_lsb "
            "%.6g m/s, %ld imu_config_t, %ld temperature_t, 1 control_t end; saturated "
            "samples: gyro %ld, acc %ld; temperatures out of range %ld; %.3f s\n",
            o->out_path, (int)o->unit_id, m->rate, (double)(m->last_utime - o->utime0) * 1e-6,
            m->dtheta_lsb, m->dv_lsb, m->cfg_msgs, m->temp_msgs, m->sat_g, m->sat_a,
            m->temp_range, wall);
}

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv)
{
    imp_opts_t o;
    imp_t *m;
    char err[512];
    struct stat st;
    double t0 = now();
    int rc;
    imp_opts_default(&o);
    rc = imp_opts_parse(argc, argv, &o, err, sizeof err);
    if (rc != 0) {
        if (rc < 0) {
            fprintf(stderr, "sc_import: %s (--help lists the options)\n", err);
        }
        return rc < 0 ? 2 : 0;
    }
    m = calloc(1, sizeof *m);
    if (m == NULL || (m->line = malloc((size_t)o.max_line + 1)) == NULL) {
        fprintf(stderr, "sc_import: out of memory\n");
        return 1;
    }
    m->o = &o;
    m->cg.unit = o.gyro_unit;
    m->cg.scale = o.gyro_unit == IMP_U_COUNTS ? o.gyro_lsb_si : imp_unit_si(o.gyro_unit, o.g0);
    m->cg.zero = o.gyro_zero;
    m->ca.unit = o.acc_unit;
    m->ca.scale = o.acc_unit == IMP_U_COUNTS ? o.acc_lsb_si : imp_unit_si(o.acc_unit, o.g0);
    m->ca.zero = o.acc_zero;
    m->in = strcmp(o.in_path, "-") == 0 ? stdin : fopen(o.in_path, "rb");
    if (m->in == NULL) {
        fprintf(stderr, "sc_import: %s: cannot open: %s\n", o.in_path, strerror(errno));
        return 1;
    }
    if (fstat(fileno(m->in), &st) == 0 && S_ISREG(st.st_mode) &&
        (long long)st.st_size > o.max_bytes) {
        fprintf(stderr, "sc_import: %s: %lld bytes, larger than --max-bytes %lld\n", o.in_path,
                (long long)st.st_size, o.max_bytes);
        return 1;
    }
    {
        struct stat so;
        if (stat(o.out_path, &so) == 0 && fstat(fileno(m->in), &st) == 0 &&
            so.st_dev == st.st_dev && so.st_ino == st.st_ino) {
            fprintf(stderr, "sc_import: %s is the input: not overwriting it\n", o.out_path);
            return 1;
        }
    }
    m->t = sch_open_log(o.out_path, 1, err, sizeof err);
    if (m->t == NULL) {
        fprintf(stderr, "sc_import: %s\n", err);
        return 1;
    }
    rc = run(m);
    sch_close(m->t);
    if (rc != 0) {
        unlink(o.out_path); /* no half log */
        fprintf(stderr, "sc_import: stopped; %s not written\n", o.out_path);
    } else if (!o.quiet) {
        summary(m, now() - t0);
    }
    if (m->in != stdin) {
        fclose(m->in);
    }
    free(m->header_copy);
    free(m->line);
    free(m);
    return rc != 0 ? 1 : 0;
}

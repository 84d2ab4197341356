/* imp_core.c - units, quantiser, fields and columns of sc_import (imp_core.h). */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "imp_core.h"

static const struct {
    const char *name;
    imp_unit_t unit;
    imp_sensor_t sensor;
} units[] = {
    {"m/s^2", IMP_U_MS2, IMP_ACC},  {"g", IMP_U_G, IMP_ACC},
    {"rad/s", IMP_U_RADS, IMP_GYRO}, {"deg/s", IMP_U_DEGS, IMP_GYRO},
};

int imp_unit_parse(const char *s, imp_sensor_t sensor, int counts_ok, imp_unit_t *u)
{
    size_t i;
    if (counts_ok && strcmp(s, "counts") == 0) {
        *u = IMP_U_COUNTS;
        return 0;
    }
    for (i = 0; i < sizeof units / sizeof units[0]; i++) {
        if (units[i].sensor == sensor && strcmp(s, units[i].name) == 0) {
            *u = units[i].unit;
            return 0;
        }
    }
    return -1;
}

const char *imp_unit_name(imp_unit_t u)
{
    size_t i;
    for (i = 0; i < sizeof units / sizeof units[0]; i++) {
        if (units[i].unit == u) {
            return units[i].name;
        }
    }
    return "counts";
}

double imp_unit_si(imp_unit_t u, double g0)
{
    switch (u) {
    case IMP_U_G:
        return g0;
    case IMP_U_DEGS:
        return IMP_DEG;
    default:
        return 1.0;
    }
}

int imp_lsb_parse(const char *s, imp_sensor_t sensor, double g0, double *out)
{
    char *end;
    double v;
    imp_unit_t u;
    errno = 0;
    v = strtod(s, &end);
    if (errno != 0 || end == s || !isfinite(v) || !(v > 0.0) ||
        imp_unit_parse(end, sensor, 0, &u) != 0) {
        return -1;
    }
    *out = v * imp_unit_si(u, g0);
    return isfinite(*out) && *out > 0.0 ? 0 : -1;
}

int32_t imp_quant(imp_quant_t *q, double x, int *sat)
{
    const double v = x / q->lsb + q->rem;
    double c = floor(v + 0.5);
    if (!(c <= 2147483647.0) || !(c >= -2147483647.0)) { /* NaN too */
        c = v > 0.0 ? 2147483647.0 : -2147483647.0;
        q->rem = 0.0;
        *sat = 1;
        return (int32_t)c;
    }
    q->rem = v - c;
    return (int32_t)c;
}

static char *trim(char *s)
{
    char *e;
    while (*s == ' ' || *s == '\t' || *s == '\r') {
        s++;
    }
    e = s + strlen(s);
    while (e > s && (e[-1] == ' ' || e[-1] == '\t' || e[-1] == '\r')) {
        *--e = 0;
    }
    if (e - s >= 2 && s[0] == '"' && e[-1] == '"') {
        e[-1] = 0;
        s++;
    }
    return s;
}

int imp_split(char *line, int csv, char **f, int max)
{
    int k = 0;
    char *s = line;
    if (csv) {
        for (;;) {
            char *c = strchr(s, ',');
            if (c != NULL) {
                *c = 0;
            }
            if (k == max) {
                return max + 1;
            }
            f[k++] = trim(s);
            if (c == NULL) {
                return k;
            }
            s = c + 1;
        }
    }
    for (;;) {
        while (*s == ' ' || *s == '\t' || *s == '\r') {
            s++;
        }
        if (*s == 0) {
            return k;
        }
        if (k == max) {
            return max + 1;
        }
        f[k++] = s;
        while (*s != 0 && *s != ' ' && *s != '\t' && *s != '\r') {
            s++;
        }
        if (*s != 0) {
            *s++ = 0;
        }
    }
}

int imp_column(const char *spec, char *const *names, int n, int n_max)
{
    const char *p = spec;
    int i;
    if (*p != 0) {
        while (isdigit((unsigned char)*p)) {
            p++;
        }
        if (*p == 0) { /* an index */
            char *end;
            long v;
            errno = 0;
            v = strtol(spec, &end, 10);
            return errno == 0 && v >= 1 && v <= n_max ? (int)(v - 1) : -2;
        }
    }
    if (names == NULL) {
        return -2;
    }
    for (i = 0; i < n; i++) {
        if (strcmp(names[i], spec) == 0) {
            return i;
        }
    }
    return -1;
}

int imp_list(const char *s, char *buf, int buflen, char **items, int n)
{
    int k;
    if ((int)strlen(s) >= buflen) {
        return -1;
    }
    strcpy(buf, s);
    k = imp_split(buf, 1, items, n);
    if (k != n) {
        return -1;
    }
    for (k = 0; k < n; k++) {
        if (items[k][0] == 0) {
            return -1;
        }
    }
    return 0;
}

int imp_number(const char *s, double *out)
{
    char *end;
    errno = 0;
    *out = strtod(s, &end);
    if (end == s || *end != 0) {
        return -1;
    }
    if (!isfinite(*out) || (errno == ERANGE && fabs(*out) > 1.0)) {
        return -2;
    }
    return 0;
}

int imp_number_l(const char *s, long double *out)
{
    char *end;
    errno = 0;
    *out = strtold(s, &end);
    if (end == s || *end != 0) {
        return -1;
    }
    if (!isfinite(*out) || (errno == ERANGE && fabsl(*out) > 1.0L)) {
        return -2;
    }
    return 0;
}

double imp_normal_gravity(double lat_rad)
{
    /* WGS84: gamma = gamma_e (1 + k sin^2) / sqrt(1 - e^2 sin^2) */
    const double s2 = sin(lat_rad) * sin(lat_rad);
    return 9.7803253359 * (1.0 + 0.00193185265241 * s2) / sqrt(1.0 - 0.00669437999013 * s2);
}

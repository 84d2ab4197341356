/*
 * imp_core.h - the pieces of sc_import (a user's text recording -> an LCM
 * log of INTERFACES.md) that do not touch files: units, the quantiser that
 * carries its rounding remainder, splitting a line into fields, and finding
 * a column by header name or index. Everything here is tested directly by
 * tests/host/test_host_import.c.
 */
#ifndef IMP_CORE_H
#define IMP_CORE_H

#include <stdint.h>

#define IMP_PI 3.14159265358979323846
#define IMP_DEG (IMP_PI / 180.0)
#define IMP_G0 9.80665 /* standard gravity: the default value of one `g` */

/* The unit of a sensor's columns. */
typedef enum {
    IMP_U_MS2 = 0, /* m/s^2 (accelerometer) */
    IMP_U_G,       /* g, times the --g value (accelerometer) */
    IMP_U_RADS,    /* rad/s (gyro) */
    IMP_U_DEGS,    /* deg/s (gyro) */
    IMP_U_COUNTS   /* raw counts: (value - zero) * lsb, lsb in one of the above */
} imp_unit_t;

typedef enum { IMP_GYRO = 0, IMP_ACC = 1 } imp_sensor_t;

/* "m/s^2", "g" (acc) or "rad/s", "deg/s" (gyro), and "counts" (both, if
 * counts_ok): 0, or -1 for a unit that is not this sensor's. */
int imp_unit_parse(const char *s, imp_sensor_t sensor, int counts_ok, imp_unit_t *u);
const char *imp_unit_name(imp_unit_t u);

/* SI value (rad/s, m/s^2) of one unit u (not counts); g0 is one g. */
double imp_unit_si(imp_unit_t u, double g0);

/* A value with a unit glued on, "0.061035deg/s" or "4.8828125e-4g": the
 * LSB of raw counts. The number must be finite and > 0; out is SI. */
int imp_lsb_parse(const char *s, imp_sensor_t sensor, double g0, double *out);

/* Conversion of one sensor's column values to SI. */
typedef struct {
    imp_unit_t unit;
    double scale; /* SI per unit, or SI per count */
    double zero;  /* counts subtracted first (counts only, else 0) */
} imp_conv_t;

static inline double imp_to_si(const imp_conv_t *c, double v)
{
    return (v - c->zero) * c->scale;
}

/* The quantiser of one axis: count = round(x / lsb + remainder), the
 * remainder (in counts, |r| <= 0.5) carried to the next sample, so the sum
 * of counts times lsb stays within half an LSB of the integral however long
 * the file. A count beyond int32 is clamped (*sat set), and the remainder
 * is then reset (the clamped part is lost, and said so by the status). */
typedef struct {
    double lsb;
    double rem;
} imp_quant_t;

int32_t imp_quant(imp_quant_t *q, double x, int *sat);

/* Splits line (modified in place) into at most max fields: csv = 1 on
 * commas (each field trimmed of blanks, and of one pair of double quotes),
 * csv = 0 on runs of blanks. Returns the count, or max + 1 if there are
 * more. A CSV line "a,,b" has an empty second field. */
int imp_split(char *line, int csv, char **f, int max);

/* Column of a spec: an index "1".."N" (1-based) or a name found among the
 * header's n names. Returns the 0-based column, -1 if not found, -2 if it
 * is an index out of [1, n_max] or a name with no header. */
int imp_column(const char *spec, char *const *names, int n, int n_max);

/* Splits a comma-separated list of specs ("gyr_x,gyr_y,gyr_z") into
 * exactly n items (copied into buf, pointed to by items): 0 or -1. */
int imp_list(const char *s, char *buf, int buflen, char **items, int n);

/* The whole string as a finite number ("nan", "inf", "1e999" refused):
 * 0, -1 not a number, -2 NaN or infinite. */
int imp_number(const char *s, double *out);

/* The same in long double (time stamps: ns since 1970 keep their digits). */
int imp_number_l(const char *s, long double *out);

/* Normal gravity at sea level, m/s^2 (WGS84 Somigliana), latitude in rad. */
double imp_normal_gravity(double lat_rad);

#endif /* IMP_CORE_H */

/*
 * hs_config.h - host_sim's a priori model from a configuration file
 * (host_sim --config FILE; INTERFACES.md "--grade mems (or a configuration
 * file) selects another"; format in docs/HOST.md).
 *
 * Text, one `key value...` per line, `#` comments, later lines win:
 *   grade nav|mems                 the base (first key, at most once)
 *   sigma0 NAME VALUE              a priori sigma, SI (> 0); NAME is an
 *   sigma0 GROUP.* VALUE           INTERFACES.md parameter name or a group
 *   p0 NAME|GROUP.* VALUE          a priori value, SI (a fixed group is held there)
 *   estimate GROUP yes|no          estimate the group, or hold it at p0
 *   gyro_arw V                     rad/sqrt(s)     (sc_config_t's names, units)
 *   acc_vrw V                      (m/s)/sqrt(s)
 *   t_ref C                        reference temperature of the temperature terms
 *   filter_period_us US            filter period (integer microseconds)
 *   gate_chi2 V, align_s S, max_bridge N, gyrocompass yes|no
 * Refused, with FILE:LINE and a reason: unknown keys, names and groups,
 * malformed or non-finite numbers, negative or zero sigmas, anything the
 * library's sc_init refuses (checked after every line), and the stream's
 * own properties (LSBs, rate, latitude, gravity: imu_config_t only) and bias
 * instability (not in the library's model), each with an explanation.
 */
#ifndef HS_CONFIG_H
#define HS_CONFIG_H

#include <stddef.h>
#include "sc_calib.h"

typedef struct {
    sc_config_t cfg;          /* the a priori model (the stream fields are
                                 replaced by each unit's imu_config_t) */
    int lines;                /* lines read */
    int grade_line;           /* line of `grade` (0: the base given by the caller) */
} hs_config_t;

/* Reads path over the defaults of `grade` (a `grade` line in the file
 * replaces them; if grade_given, it must agree). 0, or -1 with
 * "FILE:LINE: reason" (or "FILE: reason") in err. */
int hs_config_load(const char *path, sc_grade_t grade, int grade_given, hs_config_t *c,
                   char *err, size_t n);

#endif /* HS_CONFIG_H */

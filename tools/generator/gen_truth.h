/*
 * gen_truth.h - the generator's truth from a file (sc_gen --truth FILE)
 * and to a file (sc_gen --write-truth FILE), docs/HOST.md "Truth files".
 *
 * Two forms are read, told apart by the first non-blank character ('{' or
 * '[': JSON):
 *   - host_sim's result JSON (--out, INTERFACES.md): per unit its unit_id,
 *     t_ref and parameters; each parameter's "truth" if present, else its
 *     "estimate" (so a real unit's calibration can be replayed as truth);
 *   - text: `name value` per line (INTERFACES.md names, SI), `#` comments,
 *     optional `t_ref C` and `unit ID` lines (a `unit` line starts that
 *     unit's section; a file without them describes one truth for every
 *     unit). Parameters not listed are zero; an unknown name, a malformed
 *     or non-finite number, a name given twice or extra words are errors
 *     with the line number.
 * --write-truth writes the text form, which --truth reads back exactly
 * (17 significant digits).
 */
#ifndef GEN_TRUTH_H
#define GEN_TRUTH_H

#include <stddef.h>
#include <stdint.h>
#include "sc_sim.h"

/* truth sets one file may hold (host_sim writes at most 8 units) */
#define GEN_TRUTH_MAX_SETS 16

typedef struct {
    int32_t unit_id;
    int have_id;              /* 0: text without `unit` lines (every unit) */
    int line;                 /* where the set starts */
    int have_t_ref;           /* line that gave t_ref (0: none) */
    double t_ref;             /* C */
    double p[SC_SIM_NP];      /* SI, sim order (attitude 0) */
    int line_of[SC_SIM_NP];   /* line that gave each parameter (0: not given) */
} gen_truth_set_t;

typedef struct {
    int json;                 /* read from the JSON form */
    int n;
    gen_truth_set_t set[GEN_TRUTH_MAX_SETS];
} gen_truth_file_t;

/* Reads a truth file. 0, or -1 with "FILE:LINE: reason" in err. */
int gen_truth_read(const char *path, gen_truth_file_t *t, char *err, size_t n);

/* Sets cfg's truth (truth_mode GIVEN) for units 0..n_units-1 from the
 * file: a file with one set and no unit_id serves every unit; otherwise
 * unit k takes the set with its unit_id (with a single unit, a file with a
 * single set is taken whatever its unit_id). Also t_ref (every selected
 * set must agree), and the g-sensitive drift when a set gives it. Lever
 * arms in the file need cfg->with_lever (--lever). 0, or -1 (err). */
int gen_truth_apply(const gen_truth_file_t *t, const char *path, sc_sim_config_t *cfg,
                    char *err, size_t n);

/* Writes the truth the simulator uses, in the text form: t_ref, then per
 * unit (a `unit ID` line when there are several) every published
 * parameter. 0, or -1 (err). */
int gen_truth_write(const char *path, const sc_sim_t *sim, const char *comment, char *err,
                    size_t n);

#endif /* GEN_TRUTH_H */

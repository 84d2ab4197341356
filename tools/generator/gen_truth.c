/* gen_truth.c - truth files of the generator (gen_truth.h). */
#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "sch_text.h"
#include "gen_json.h"
#include "gen_truth.h"

#define MAX_FILE_BYTES (16L * 1024 * 1024)
#define MAX_LINE 1024

static int parse_id(const char *s, int32_t *out)
{
    long v;
    if (sch_text_long(s, INT32_MIN, INT32_MAX, &v) != 0) {
        return -1;
    }
    *out = (int32_t)v;
    return 0;
}

static int unknown_param(const char *path, int line, const char *name, char *err, size_t n)
{
    snprintf(err, n,
             "%s:%d: unknown parameter '%s' (INTERFACES.md names: acc.bias.x, acc.gamma.yx, "
             "gyro.theta.xy, gyro.bias_tdot.z, lever.x, ...)",
             path, line, name);
    return -1;
}

/* A parameter of a set; 0, or -1 with the reason in err. */
static int set_param(gen_truth_set_t *s, const char *path, int line, const char *name, double v,
                     char *err, size_t n)
{
    const int i = sc_sim_param_index(name);
    if (i < SC_SIM_P_ACC_BIAS) {
        return unknown_param(path, line, name, err, n);
    }
    if (s->line_of[i] != 0) {
        snprintf(err, n, "%s:%d: %s given twice (first on line %d)", path, line, name,
                 s->line_of[i]);
        return -1;
    }
    s->p[i] = v;
    s->line_of[i] = line;
    return 0;
}

static gen_truth_set_t *new_set(gen_truth_file_t *t, const char *path, int line, char *err,
                                size_t n)
{
    gen_truth_set_t *s;
    if (t->n >= GEN_TRUTH_MAX_SETS) {
        snprintf(err, n, "%s:%d: more than %d units", path, line, GEN_TRUTH_MAX_SETS);
        return NULL;
    }
    s = &t->set[t->n++];
    memset(s, 0, sizeof *s);
    s->line = line;
    return s;
}

static int unique_id(const gen_truth_file_t *t, int32_t id, const char *path, int line,
                     char *err, size_t n)
{
    int k;
    for (k = 0; k < t->n; k++) {
        if (t->set[k].have_id && t->set[k].unit_id == id) {
            snprintf(err, n, "%s:%d: unit_id %d given twice (first on line %d)", path, line,
                     (int)id, t->set[k].line);
            return -1;
        }
    }
    return 0;
}

/* ------------------------------------------------------------- text form */

static int read_text(char *text, const char *path, gen_truth_file_t *t, char *err, size_t n)
{
    gen_truth_set_t *cur = NULL;
    double file_t_ref = 0.0;
    int file_t_ref_line = 0, line = 0, k;
    char *p = text;
    while (*p != 0) {
        char *eol = strchr(p, '\n');
        char *w[3];
        size_t len = eol != NULL ? (size_t)(eol - p) : strlen(p);
        int nw;
        double v;
        line++;
        if (len >= MAX_LINE) {
            snprintf(err, n, "%s:%d: line longer than %d characters", path, line, MAX_LINE - 1);
            return -1;
        }
        p[len] = 0;
        nw = sch_text_words(p, w, 3);
        p += len + (eol != NULL);
        if (nw == 0) {
            continue;
        }
        if (nw != 2) {
            snprintf(err, n, "%s:%d: expected 'name value' (two words), found %s", path, line,
                     nw < 2 ? "one" : "more");
            return -1;
        }
        if (strcmp(w[0], "unit") == 0) {
            int32_t id;
            if (cur != NULL && !cur->have_id) {
                snprintf(err, n,
                         "%s:%d: 'unit' after parameters that belong to no unit (line %d): "
                         "give every parameter after a 'unit ID' line, or use no 'unit' lines",
                         path, line, cur->line);
                return -1;
            }
            if (parse_id(w[1], &id) != 0) {
                snprintf(err, n, "%s:%d: unit: not an integer unit_id: '%s'", path, line, w[1]);
                return -1;
            }
            if (unique_id(t, id, path, line, err, n) != 0 ||
                (cur = new_set(t, path, line, err, n)) == NULL) {
                return -1;
            }
            cur->have_id = 1;
            cur->unit_id = id;
            continue;
        }
        if (strcmp(w[0], "t_ref") != 0 && sc_sim_param_index(w[0]) < SC_SIM_P_ACC_BIAS) {
            return unknown_param(path, line, w[0], err, n);
        }
        if (sch_text_real(w[1], &v) != 0) {
            snprintf(err, n, "%s:%d: %s: not a finite number: '%s'", path, line, w[0], w[1]);
            return -1;
        }
        if (strcmp(w[0], "t_ref") == 0) {
            /* inside a unit's section: that unit's; otherwise the file's */
            int *where = cur != NULL && cur->have_id ? &cur->have_t_ref : &file_t_ref_line;
            if (*where != 0) {
                snprintf(err, n, "%s:%d: t_ref given twice (first on line %d)", path, line,
                         *where);
                return -1;
            }
            *where = line;
            if (cur != NULL && cur->have_id) {
                cur->t_ref = v;
            } else {
                file_t_ref = v;
            }
            continue;
        }
        if (cur == NULL && (cur = new_set(t, path, line, err, n)) == NULL) {
            return -1;
        }
        if (set_param(cur, path, line, w[0], v, err, n) != 0) {
            return -1;
        }
    }
    if (t->n == 0 && new_set(t, path, 1, err, n) == NULL) { /* empty: a perfect sensor */
        return -1;
    }
    for (k = 0; k < t->n; k++) {
        if (!t->set[k].have_t_ref && file_t_ref_line != 0) {
            t->set[k].have_t_ref = file_t_ref_line;
            t->set[k].t_ref = file_t_ref;
        }
    }
    return 0;
}

/* ------------------------------------------------------------- JSON form */

static int json_unit(const gj_t *u, const char *path, gen_truth_file_t *t, char *err, size_t n)
{
    const gj_t *id = gj_get(u, "unit_id"), *tr = gj_get(u, "t_ref");
    const gj_t *ps = gj_get(u, "parameters");
    gen_truth_set_t *s;
    int i;
    if (u->type != GJ_OBJ) {
        snprintf(err, n, "%s:%d: an entry of \"units\" is not an object", path, u->line);
        return -1;
    }
    if (id == NULL || id->type != GJ_NUM || id->num != floor(id->num) || id->num < INT32_MIN ||
        id->num > INT32_MAX) {
        snprintf(err, n, "%s:%d: a unit without an integer \"unit_id\"", path, u->line);
        return -1;
    }
    if (ps == NULL || ps->type != GJ_ARR) {
        snprintf(err, n, "%s:%d: unit_id %d: no \"parameters\" array", path, u->line,
                 (int)id->num);
        return -1;
    }
    if (unique_id(t, (int32_t)id->num, path, u->line, err, n) != 0 ||
        (s = new_set(t, path, u->line, err, n)) == NULL) {
        return -1;
    }
    s->have_id = 1;
    s->unit_id = (int32_t)id->num;
    if (tr != NULL) {
        if (tr->type != GJ_NUM || !isfinite(tr->num)) {
            snprintf(err, n, "%s:%d: unit_id %d: \"t_ref\" is not a finite number", path,
                     tr->line, (int)s->unit_id);
            return -1;
        }
        s->have_t_ref = tr->line;
        s->t_ref = tr->num;
    }
    for (i = 0; i < ps->n; i++) {
        const gj_t *e = &ps->items[i];
        const gj_t *name = gj_get(e, "name"), *v = gj_get(e, "truth");
        const char *which = "truth";
        if (v == NULL) {
            v = gj_get(e, "estimate");
            which = "estimate";
        }
        if (e->type != GJ_OBJ || name == NULL || name->type != GJ_STR) {
            snprintf(err, n, "%s:%d: a parameter without a \"name\"", path, e->line);
            return -1;
        }
        if (v == NULL) {
            snprintf(err, n, "%s:%d: %s has neither \"truth\" nor \"estimate\"", path, e->line,
                     name->str);
            return -1;
        }
        if (v->type != GJ_NUM || !isfinite(v->num)) {
            snprintf(err, n, "%s:%d: %s: \"%s\" is not a finite number", path, v->line,
                     name->str, which);
            return -1;
        }
        if (set_param(s, path, e->line, name->str, v->num, err, n) != 0) {
            return -1;
        }
    }
    return 0;
}

static int read_json(const char *text, const char *path, gen_truth_file_t *t, char *err,
                     size_t n)
{
    char why[256];
    gj_t *doc = gj_parse(text, why, sizeof why);
    const gj_t *units;
    int i, rc = 0;
    t->json = 1;
    if (doc == NULL) {
        /* why is "line L: reason" */
        snprintf(err, n, "%s:%s (not valid JSON)", path,
                 strncmp(why, "line ", 5) == 0 ? why + 5 : why);
        return -1;
    }
    units = gj_get(doc, "units");
    if (units == NULL || units->type != GJ_ARR) {
        snprintf(err, n, "%s:%d: no \"units\" array (host_sim's --out result is expected)", path,
                 doc->line);
        rc = -1;
    } else if (units->n == 0) {
        snprintf(err, n, "%s:%d: \"units\" is empty", path, units->line);
        rc = -1;
    }
    for (i = 0; rc == 0 && i < units->n; i++) {
        rc = json_unit(&units->items[i], path, t, err, n);
    }
    gj_free(doc);
    return rc;
}

int gen_truth_read(const char *path, gen_truth_file_t *t, char *err, size_t n)
{
    char *text = sch_text_slurp(path, (size_t)MAX_FILE_BYTES, err, n);
    const char *p = text;
    int rc;
    memset(t, 0, sizeof *t);
    if (text == NULL) {
        return -1;
    }
    while (*p != 0 && isspace((unsigned char)*p)) {
        p++;
    }
    rc = *p == '{' || *p == '[' ? read_json(text, path, t, err, n)
                                : read_text(text, path, t, err, n);
    free(text);
    return rc;
}

/* ------------------------------------------------------------- applying */

static const gen_truth_set_t *set_for(const gen_truth_file_t *t, int32_t id, int n_units)
{
    int k;
    if (t->n == 1 && (!t->set[0].have_id || n_units == 1)) {
        return &t->set[0];
    }
    for (k = 0; k < t->n; k++) {
        if (t->set[k].have_id && t->set[k].unit_id == id) {
            return &t->set[k];
        }
    }
    return NULL;
}

static void list_ids(const gen_truth_file_t *t, char *s, size_t n)
{
    size_t len = 0;
    int k;
    s[0] = 0;
    for (k = 0; k < t->n && len < n; k++) {
        const int w = snprintf(s + len, n - len, "%s%d", k > 0 ? ", " : "", (int)t->set[k].unit_id);
        len += w > 0 ? (size_t)w : 0;
    }
}

int gen_truth_apply(const gen_truth_file_t *t, const char *path, sc_sim_config_t *cfg,
                    char *err, size_t n)
{
    const gen_truth_set_t *first = NULL;
    const double base_t_ref = cfg->t_ref;
    double first_t_ref = base_t_ref;
    int u, i;
    for (u = 0; u < cfg->n_units; u++) {
        const gen_truth_set_t *s = set_for(t, cfg->unit_id[u], cfg->n_units);
        if (s == NULL) {
            char ids[128];
            list_ids(t, ids, sizeof ids);
            snprintf(err, n,
                     "%s: no truth for unit_id %d (the file has unit_id %s; --units %d takes "
                     "unit_id 1..%d)",
                     path, (int)cfg->unit_id[u], ids, cfg->n_units, cfg->n_units);
            return -1;
        }
        for (i = 0; i < SC_SIM_NP; i++) {
            const double v = i < SC_SIM_P_ACC_BIAS ? 0.0 : s->p[i];
            if (v != 0.0 && i >= SC_SIM_P_LEVER && i < SC_SIM_P_GYRO_GSENS && !cfg->with_lever) {
                snprintf(err, n,
                         "%s:%d: %s is %g m, but lever arms are off: give --lever to simulate "
                         "them (or set it to 0)",
                         path, s->line_of[i], sc_sim_param_name(i), v);
                return -1;
            }
            if (v != 0.0 && i >= SC_SIM_P_GYRO_GSENS) {
                cfg->with_gsens = 1; /* published with the truth, see docs/HOST.md */
            }
            cfg->truth[u][i] = v;
        }
        {
            /* a set without t_ref has the simulator's default */
            const double tr = s->have_t_ref ? s->t_ref : base_t_ref;
            if (first == NULL) {
                first = s;
                first_t_ref = tr;
            } else if (tr != first_t_ref) {
                snprintf(err, n,
                         "%s:%d: unit_id %d: t_ref %g differs from unit_id %d's %g: the "
                         "simulated units share one reference temperature",
                         path, s->have_t_ref ? s->have_t_ref : s->line, (int)cfg->unit_id[u], tr,
                         (int)first->unit_id, first_t_ref);
                return -1;
            }
        }
    }
    cfg->t_ref = first_t_ref;
    cfg->truth_mode = SC_SIM_TRUTH_GIVEN;
    return 0;
}

/* ------------------------------------------------------------- writing */

int gen_truth_write(const char *path, const sc_sim_t *sim, const char *comment, char *err,
                    size_t n)
{
    FILE *f = fopen(path, "w");
    int u, i, bad = 0;
    if (f == NULL) {
        snprintf(err, n, "--write-truth: cannot create '%s': %s", path, strerror(errno));
        return -1;
    }
    fputs("# ", f);
    for (; comment != NULL && *comment != 0; comment++) { /* one line, whatever the path */
        fputc(*comment == '\n' || *comment == '\r' ? ' ' : *comment, f);
    }
    fputs("\n# sensor error truth, SI (INTERFACES.md names); sc_gen --truth reads it\n", f);
    fprintf(f, "t_ref %.17g\n", sim->cfg.t_ref);
    for (u = 0; u < sim->cfg.n_units && !bad; u++) {
        const char *names[SC_SIM_NP];
        double values[SC_SIM_NP];
        const int np = sc_sim_truth_list(sim, u, names, values, SC_SIM_NP);
        if (np < 0) {
            bad = 1;
            break;
        }
        if (sim->cfg.n_units > 1) {
            fprintf(f, "\nunit %d\n", (int)sim->unit[u].unit_id);
        }
        for (i = 0; i < np; i++) {
            fprintf(f, "%-18s %.17g\n", names[i], values[i]);
        }
    }
    if (fclose(f) != 0 || bad) {
        snprintf(err, n, "--write-truth: writing '%s' failed", path);
        return -1;
    }
    return 0;
}

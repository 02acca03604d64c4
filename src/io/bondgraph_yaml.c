/* bondgraph_yaml.c - the bond-graph file: YAML into a pt_bg_graph, outputs and options.
 *
 * Top-level keys (docs/bondgraph.md, "The file"): name, description, elements (a mapping
 * NAME: {type: Se|Sf|I|C|R|TF|GY|0|1, parameters}), bonds (a list of [from, to]), outputs (a
 * list of "ELEMENT.e|f|p|q") and simulation (t_end_s, dt_out_s, rel_tol, abs_tol). The YAML is
 * loaded through the vehicle reader's loader (the same bounds and syntax messages). Elements are
 * added to the graph as they are read, so an error of the core's check (a negative resistance)
 * is placed at the element; the doc keeps the place of every element, bond and output for the
 * errors found later (causality, structure, outputs).
 */
#define _POSIX_C_SOURCE 200809L
#include "io_internal.h"
#include "pt/pt_alloc.h"
#include "pt/pt_bondgraph_io.h"
#include "pt/pt_io.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

#define OUT_LEN 96
#define PATH_LEN 160

typedef struct place {
    int line, column;
} place;

struct pt_bg_doc {
    pt_bg_graph *graph;
    char file[PT_DIAG_FILE_MAX];
    char base_dir[PT_DIAG_FILE_MAX]; /* the file's directory: CSV tables are relative to it */
    char name[128];
    pt_bg_sim_opts sim;
    int dt_given;
    place elements_at, *el_at, *bond_at, *out_at;
    char (*outputs)[OUT_LEN];
    int n_outputs, n_el_at, n_bond_at;
};

typedef struct reader {
    pt_bg_doc *doc;
    yaml_document_t *ydoc;
    pt_diag *diag;
    int drivers; /* sources, and storage elements with a non-zero initial value */
} reader;

static const char *text_of(const yaml_node_t *n) { return (const char *)n->data.scalar.value; }
static yaml_node_t *node_at(const reader *r, int id) { return yaml_document_get_node(r->ydoc, id); }
static place place_of(const yaml_node_t *n) { return (place){(int)n->start_mark.line + 1, (int)n->start_mark.column + 1}; }

static pt_status bad(const reader *r, const yaml_node_t *n, pt_status st, const char *field, const char *reason,
                     const char *got, const char *expected)
{
    return pti_yaml_fail(r->doc->file, n, st, field, reason, got, expected, r->diag);
}

static int is_text(const yaml_node_t *n)
{
    return n && n->type == YAML_SCALAR_NODE && !pti_yaml_is_null(n) && !pti_yaml_has_nul(n);
}

/* "did you mean 'X'?" for the closest of n candidates within a few edits, else otherwise */
static void hint_closest(const reader *r, const char *word, const char *const *cand, int n, const char *otherwise)
{
    if (!r->diag) return;
    size_t len = strlen(word);
    int limit = len <= 4 ? 1 : len <= 8 ? 2 : 3, best = limit + 1;
    const char *pick = NULL;
    for (int i = 0; i < n; i++) {
        int d = pt_edit_distance(word, cand[i]);
        if (d < best) best = d, pick = cand[i];
    }
    char hint[PT_DIAG_TEXT_MAX];
    if (pick)
        snprintf(hint, sizeof hint, "did you mean '%s'?", pick);
    else
        snprintf(hint, sizeof hint, "%s", otherwise ? otherwise : "");
    pt_diag_set_hint(r->diag, hint);
}

static yaml_node_t *value_of(const reader *r, const yaml_node_t *map, const char *key, yaml_node_t **key_node)
{
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; p++) {
        yaml_node_t *k = node_at(r, p->key);
        if (is_text(k) && strcmp(text_of(k), key) == 0) {
            if (key_node) *key_node = k;
            return node_at(r, p->value);
        }
    }
    return NULL;
}

/* every key of map plain text, given once, and in allowed (n_allowed names) */
static pt_status only_keys(const reader *r, const yaml_node_t *map, const char *field, const char *const *allowed,
                           int n_allowed)
{
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; p++) {
        yaml_node_t *k = node_at(r, p->key);
        if (!k || !node_at(r, p->value)) return bad(r, map, PT_ERR_PARSE, field, "malformed mapping", NULL, NULL);
        if (!is_text(k)) return bad(r, k, PT_ERR_TYPE, field, "a key must be plain text", pti_yaml_node_kind(k), NULL);
        char path[PATH_LEN];
        snprintf(path, sizeof path, "%s%s%s", field, field[0] ? "." : "", text_of(k));
        for (yaml_node_pair_t *q = map->data.mapping.pairs.start; q < p; q++)
            if (strcmp(text_of(node_at(r, q->key)), text_of(k)) == 0)
                return bad(r, k, PT_ERR_PARSE, path, "duplicate key", NULL, "each key once");
        int known = 0;
        for (int i = 0; i < n_allowed; i++) known |= strcmp(allowed[i], text_of(k)) == 0;
        if (allowed && !known) {
            pt_status st = bad(r, k, PT_ERR_UNKNOWN_KEY, path, "unknown key", NULL, NULL);
            char list[PT_DIAG_TEXT_MAX];
            size_t len = (size_t)snprintf(list, sizeof list, "the keys here are");
            for (int i = 0; i < n_allowed && len < sizeof list; i++)
                len += (size_t)snprintf(list + len, sizeof list - len, "%s %s", i ? "," : "", allowed[i]);
            hint_closest(r, text_of(k), allowed, n_allowed, list);
            return st;
        }
    }
    return PT_OK;
}

static pt_status want(const reader *r, const yaml_node_t *n, yaml_node_type_t type, const char *field,
                      const char *expected)
{
    if (n->type == type) return PT_OK;
    const char *got = n->type == YAML_SCALAR_NODE && !pti_yaml_is_null(n) ? text_of(n) : pti_yaml_node_kind(n);
    return bad(r, n, pti_yaml_is_null(n) ? PT_ERR_MISSING : PT_ERR_TYPE, field,
               type == YAML_MAPPING_NODE ? "expected a mapping" : "expected a list", got, expected);
}

static pt_status copy_text(const reader *r, const yaml_node_t *n, const char *field, char *buf, size_t cap)
{
    if (!is_text(n)) {
        const char *got = n->type == YAML_SCALAR_NODE && !pti_yaml_is_null(n) ? "text with a NUL" : pti_yaml_node_kind(n);
        return bad(r, n, pti_yaml_is_null(n) ? PT_ERR_MISSING : PT_ERR_TYPE, field, "expected text", got, NULL);
    }
    if (n->data.scalar.length >= cap) return bad(r, n, PT_ERR_SIZE, field, "text too long", NULL, "shorter text");
    snprintf(buf, cap, "%s", text_of(n));
    return PT_OK;
}

static int find_el(const pt_bg_doc *d, const char *name) { return pt_bg_graph_find(d->graph, name); }

/* ---- elements --------------------------------------------------------------------------- */

static const char *const type_names[] = {"Se", "Sf", "I", "C", "R", "TF", "GY", "MTF", "MGY", "0", "1"};
#define N_TYPES ((int)(sizeof type_names / sizeof type_names[0]))

/* the keys of each kind besides type */
static const char *const source_keys[] = {"type", "input", "value", "signal"};
static const char *const i_keys[] = {"type", "inertia", "initial"};
static const char *const r_keys[] = {"type", "resistance", "law", "friction", "v_reg", "coefficient", "points", "file"};
static const char *const c_keys[] = {"type", "compliance", "stiffness", "initial", "law", "cubic", "points", "file"};
static const char *const tf_keys[] = {"type", "modulus"};
static const char *const j_keys[] = {"type"};

static const char *const signal_keys[] = {"type",      "offset",   "start_s",   "height",    "duration_s",
                                          "amplitude", "freq_hz",  "phase_rad", "width_pct", "period_s",
                                          "points",    "file",     "extrapolation"};
static const char *const signal_types[] = {"constant", "step", "ramp", "sine", "pulse", "table"};
static const pt_signal_kind signal_kinds[] = {PT_SIGNAL_CONSTANT, PT_SIGNAL_STEP, PT_SIGNAL_RAMP, PT_SIGNAL_SINE,
                                              PT_SIGNAL_PULSE,    PT_SIGNAL_TABLE};
#define N_SIGNAL_TYPES ((int)(sizeof signal_types / sizeof signal_types[0]))

/* ---- tables: [[x, y], ...] in the file or a two-column CSV beside it --------------------- */

/* a table's points: *block (allocated, x then y) and *count, checked finite and strictly
 * increasing; xname is the message when they do not ("times must increase from row to row") */
static pt_status read_points(const reader *r, const yaml_node_t *n, const char *field, const char *xname,
                             double **block, int *count)
{
    pt_status st = want(r, n, YAML_SEQUENCE_NODE, field, "a list of [x, y] rows");
    if (st != PT_OK) return st;
    int rows = (int)(n->data.sequence.items.top - n->data.sequence.items.start);
    if (rows < 2 || rows > PT_BG_LAW_POINTS_MAX) {
        st = bad(r, n, PT_ERR_SIZE, field, "a table has 2 to 4096 rows", NULL, "2..4096 rows");
        if (r->diag) r->diag->has_got = 1, r->diag->got_value = rows;
        return st;
    }
    double *b = pt_malloc(2 * (size_t)rows * sizeof *b);
    if (!b) return pt_diag_fail(r->diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    for (int i = 0; i < rows && st == PT_OK; i++) {
        yaml_node_t *row = node_at(r, n->data.sequence.items.start[i]);
        char path[PATH_LEN + 16];
        snprintf(path, sizeof path, "%s[%d]", field, i);
        if (row->type != YAML_SEQUENCE_NODE || row->data.sequence.items.top - row->data.sequence.items.start != 2) {
            st = bad(r, row, PT_ERR_TYPE, path, "expected a row of two numbers", NULL, "[x, y]");
            break;
        }
        yaml_node_t *xn = node_at(r, row->data.sequence.items.start[0]);
        st = pti_yaml_number(r->doc->file, xn, path, &b[i], r->diag);
        if (st == PT_OK)
            st = pti_yaml_number(r->doc->file, node_at(r, row->data.sequence.items.start[1]), path, &b[rows + i], r->diag);
        if (st == PT_OK && i > 0 && !(b[i] > b[i - 1]))
            st = bad(r, xn, PT_ERR_NOT_MONOTONIC, path, xname, text_of(xn), "> the previous row's");
    }
    if (st != PT_OK) {
        pt_free(b);
        return st;
    }
    *block = b;
    *count = rows;
    return PT_OK;
}

/* a table from a CSV file (a header row, two numeric columns), relative to the graph file */
static pt_status read_table_csv(const reader *r, const yaml_node_t *n, const char *field, const char *xname,
                                double **block, int *count)
{
    char rel[PT_DIAG_FILE_MAX], path[2 * PT_DIAG_FILE_MAX + 2];
    pt_status st = copy_text(r, n, field, rel, sizeof rel);
    if (st != PT_OK) return st;
    pti_path_join(path, sizeof path, r->doc->base_dir, rel);
    pt_csv *csv = NULL;
    pt_diag sub;
    pt_diag_clear(&sub);
    if ((st = pt_csv_load(path, &csv, &sub)) != PT_OK) {
        if (st == PT_ERR_NO_MEMORY) return pt_diag_fail(r->diag, st, "", NULL, NULL);
        return bad(r, n, st, field, "cannot use the table file", rel, "a CSV with two columns");
    }
    const char *why = csv->ncols != 2 ? "a table file has two columns" : csv->nrows < 2 ? "a table file needs 2 rows" : NULL;
    int at = -1;
    for (int i = 0; !why && i < csv->nrows; i++) {
        if (!isfinite(pt_csv_at(csv, i, 0)) || !isfinite(pt_csv_at(csv, i, 1))) why = "expected finite numbers", at = i;
        else if (i > 0 && !(pt_csv_at(csv, i, 0) > pt_csv_at(csv, i - 1, 0))) why = xname, at = i;
    }
    double *b = NULL;
    if (!why && !(b = pt_malloc(2 * (size_t)csv->nrows * sizeof *b))) {
        pt_csv_destroy(csv);
        return pt_diag_fail(r->diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    }
    if (why) {
        pt_diag_fail(r->diag, why == xname ? PT_ERR_NOT_MONOTONIC : PT_ERR_PARSE, field, why, NULL);
        if (r->diag) {
            snprintf(r->diag->file, sizeof r->diag->file, "%s", path);
            r->diag->line = at >= 0 ? csv->row_line[at] : csv->header_line;
            r->diag->column = at >= 0 ? pt_csv_cell_column(csv, at, 0) : 1;
        }
        pt_csv_destroy(csv);
        return why == xname ? PT_ERR_NOT_MONOTONIC : PT_ERR_PARSE;
    }
    for (int i = 0; i < csv->nrows; i++) b[i] = pt_csv_at(csv, i, 0), b[csv->nrows + i] = pt_csv_at(csv, i, 1);
    *count = csv->nrows;
    *block = b;
    pt_csv_destroy(csv);
    return PT_OK;
}

/* the table of map (key points or file, one of them) into *block and *count */
static pt_status read_table(const reader *r, const yaml_node_t *map, const yaml_node_t *at, const char *field,
                            const char *xname, double **block, int *count)
{
    yaml_node_t *pk = NULL, *fk = NULL;
    yaml_node_t *pv = value_of(r, map, "points", &pk), *fv = value_of(r, map, "file", &fk);
    char path[PATH_LEN + 8];
    if (pv && fv) {
        snprintf(path, sizeof path, "%s.file", field);
        return bad(r, fk, PT_ERR_INVALID_ARG, path, "a table takes points or a file, not both", NULL, "points or file");
    }
    if (!pv && !fv) {
        snprintf(path, sizeof path, "%s.points", field);
        pt_status st = bad(r, at, PT_ERR_MISSING, path, "a table needs points or a file", NULL, NULL);
        if (r->diag) pt_diag_set_hint(r->diag, "add 'points: [[x0, y0], [x1, y1], ...]' or 'file: NAME.csv'");
        return st;
    }
    snprintf(path, sizeof path, "%s.%s", field, pv ? "points" : "file");
    return pv ? read_points(r, pv, path, xname, block, count) : read_table_csv(r, fv, path, xname, block, count);
}

/* a signal; a table's points go to *block (the caller frees it once the element is added) */
static pt_status read_signal(const reader *r, const yaml_node_t *n, const char *field, pt_signal_def *sig,
                             double **block)
{
    pt_status st = want(r, n, YAML_MAPPING_NODE, field, "{type: constant|step|ramp|sine|pulse|table, ...}");
    if (st == PT_OK) st = only_keys(r, n, field, signal_keys, (int)(sizeof signal_keys / sizeof signal_keys[0]));
    if (st != PT_OK) return st;
    char path[PATH_LEN];
    snprintf(path, sizeof path, "%s.type", field);
    yaml_node_t *tv = value_of(r, n, "type", NULL);
    if (!tv)
        return bad(r, n, PT_ERR_MISSING, path, "a signal needs a type", NULL, "constant|step|ramp|sine|pulse|table");
    char type[16];
    if ((st = copy_text(r, tv, path, type, sizeof type)) != PT_OK) return st;
    int t = -1;
    for (int i = 0; i < N_SIGNAL_TYPES; i++)
        if (strcmp(signal_types[i], type) == 0) t = i;
    if (t < 0) {
        st = bad(r, tv, PT_ERR_UNKNOWN_KEY, path, "unknown signal type", type, NULL);
        hint_closest(r, type, signal_types, N_SIGNAL_TYPES, "the types are constant, step, ramp, sine, pulse, table");
        return st;
    }
    *sig = pt_signal_def_default(signal_kinds[t]);
    double *targets[] = {&sig->offset,    &sig->start_s,   &sig->height,    &sig->duration_s, &sig->amplitude,
                         &sig->freq_hz,   &sig->phase_rad, &sig->width_pct, &sig->period_s};
    for (int i = 1; i < 10; i++) {
        yaml_node_t *v = value_of(r, n, signal_keys[i], NULL);
        if (!v) continue;
        snprintf(path, sizeof path, "%s.%s", field, signal_keys[i]);
        if ((st = pti_yaml_number(r->doc->file, v, path, targets[i - 1], r->diag)) != PT_OK) return st;
    }
    int is_table = signal_kinds[t] == PT_SIGNAL_TABLE;
    for (int i = 10; i < 13; i++) {
        yaml_node_t *kn = NULL;
        if (!is_table && value_of(r, n, signal_keys[i], &kn)) {
            snprintf(path, sizeof path, "%s.%s", field, signal_keys[i]);
            return bad(r, kn, PT_ERR_INVALID_ARG, path, "only a table signal has this key", type, "type: table");
        }
    }
    if (!is_table) return PT_OK;
    if ((st = read_table(r, n, n, field, "times must increase from row to row", block, &sig->n_points)) != PT_OK) return st;
    sig->table_t_s = *block;
    sig->table_y = *block + sig->n_points;
    yaml_node_t *ev = value_of(r, n, "extrapolation", NULL);
    if (ev) {
        static const char *const extrap[] = {"hold", "linear", "periodic"};
        char word[16];
        snprintf(path, sizeof path, "%s.extrapolation", field);
        if ((st = copy_text(r, ev, path, word, sizeof word)) != PT_OK) return st;
        int e = -1;
        for (int i = 0; i < 3; i++)
            if (strcmp(extrap[i], word) == 0) e = i;
        if (e < 0) {
            st = bad(r, ev, PT_ERR_UNKNOWN_KEY, path, "unknown extrapolation", word, NULL);
            hint_closest(r, word, extrap, 3, "hold, linear or periodic");
            return st;
        }
        sig->extrapolation = (pt_signal_extrap)e;
    }
    return PT_OK;
}

/* the element's place for an error the core reports: at the key it names, else at the name */
static pt_status place_core_error(const reader *r, pt_status st, const yaml_node_t *map, const yaml_node_t *kn,
                                  const char *name)
{
    pt_diag *d = r->diag;
    if (!d || st == PT_ERR_NO_MEMORY) return st;
    const char *dot = strncmp(d->field, name, strlen(name)) == 0 ? strchr(d->field, '.') : NULL;
    const yaml_node_t *at = dot ? value_of(r, map, dot + 1, NULL) : NULL;
    if (!at && dot && strcmp(dot + 1, "inertia") && strcmp(dot + 1, "modulus")) at = value_of(r, map, "signal", NULL);
    char field[PATH_LEN + PT_DIAG_FIELD_MAX];
    size_t nl = strlen(name);
    int named = strncmp(d->field, name, nl) == 0 && (d->field[nl] == '.' || d->field[nl] == '\0');
    snprintf(field, sizeof field, "elements.%s", named ? d->field : name);
    snprintf(d->field, sizeof d->field, "%s", field);
    snprintf(d->file, sizeof d->file, "%s", r->doc->file);
    place p = place_of(at ? at : kn);
    d->line = p.line;
    d->column = p.column;
    return st;
}

static pt_status read_law_and_modulus(reader *r, const yaml_node_t *kn, const yaml_node_t *n, const char *field,
                                      int mtype, pt_bg_element_def *def, double **law_block, double **mod_block);
static pt_status read_element_rest(reader *r, const yaml_node_t *kn, const yaml_node_t *n, const char *field,
                                   const char *name, pt_bg_element_def *dp, double **sig_block);

static pt_status read_element(reader *r, const yaml_node_t *kn, const yaml_node_t *n)
{
    char name[PT_BG_NAME_MAX], field[PATH_LEN], path[PATH_LEN];
    pt_status st = copy_text(r, kn, "elements", name, sizeof name);
    if (st != PT_OK) return st;
    snprintf(field, sizeof field, "elements.%s", name);
    if ((st = want(r, n, YAML_MAPPING_NODE, field, "{type: Se|Sf|I|C|R|TF|GY|0|1, ...}")) != PT_OK) return st;
    snprintf(path, sizeof path, "%s.type", field);
    yaml_node_t *tv = value_of(r, n, "type", NULL);
    if (!tv) {
        st = bad(r, kn, PT_ERR_MISSING, path, "an element needs a type", NULL, NULL);
        if (r->diag) pt_diag_set_hint(r->diag, "add 'type: Se|Sf|I|C|R|TF|GY|0|1'");
        return st;
    }
    char type[16];
    if ((st = copy_text(r, tv, path, type, sizeof type)) != PT_OK) return st;
    pt_bg_kind kind;
    int mtype = strcmp(type, "MTF") == 0 ? 1 : strcmp(type, "MGY") == 0 ? 2 : 0; /* modulated by type */
    if (mtype) {
        kind = mtype == 1 ? PT_BG_TF : PT_BG_GY;
    } else if (pt_bg_kind_from_name(type, &kind) != PT_OK) {
        st = bad(r, tv, PT_ERR_UNKNOWN_KEY, path, "unknown element type", type, NULL);
        hint_closest(r, type, type_names, N_TYPES, "the types are Se, Sf, I, C, R, TF, GY, MTF, MGY, 0, 1");
        return st;
    }
    static const struct {
        const char *const *keys;
        int n;
    } keysets[PT_BG_KIND_COUNT_] = {{source_keys, 4}, {source_keys, 4}, {i_keys, 3}, {c_keys, 8}, {r_keys, 8},
                                    {tf_keys, 2},     {tf_keys, 2},     {j_keys, 1}, {j_keys, 1}};
    if ((st = only_keys(r, n, field, keysets[kind].keys, keysets[kind].n)) != PT_OK) return st;
    pt_bg_element_def def = pt_bg_element_def_default(kind);
    def.name = name;
    double *law_block = NULL, *sig_block = NULL, *mod_block = NULL;
    st = read_law_and_modulus(r, kn, n, field, mtype, &def, &law_block, &mod_block);
    if (st == PT_OK) st = read_element_rest(r, kn, n, field, name, &def, &sig_block);
    pt_free(law_block);
    pt_free(sig_block);
    pt_free(mod_block);
    return st;
}

/* the keys of each law besides law (and resistance / compliance) */
static const struct {
    const char *key;
    pt_bg_law_kind law;
} law_keys[] = {{"friction", PT_BG_LAW_COULOMB}, {"v_reg", PT_BG_LAW_COULOMB}, {"coefficient", PT_BG_LAW_QUADRATIC},
                {"cubic", PT_BG_LAW_CUBIC},      {"points", PT_BG_LAW_TABLE}, {"file", PT_BG_LAW_TABLE}};

/* an R's or C's law (law: NAME and its keys) and a TF's or GY's modulus when it is a signal */
static pt_status read_law_and_modulus(reader *r, const yaml_node_t *kn, const yaml_node_t *n, const char *field,
                                      int mtype, pt_bg_element_def *def, double **law_block, double **mod_block)
{
    char path[PATH_LEN];
    pt_status st = PT_OK;
    if (def->kind == PT_BG_TF || def->kind == PT_BG_GY) {
        yaml_node_t *mv = value_of(r, n, "modulus", NULL);
        snprintf(path, sizeof path, "%s.modulus", field);
        if (mtype && (!mv || mv->type != YAML_MAPPING_NODE)) {
            st = bad(r, mv ? mv : kn, mv ? PT_ERR_TYPE : PT_ERR_MISSING, path,
                     mtype == 1 ? "an MTF's modulus is a signal" : "an MGY's modulus is a signal",
                     mv ? (mv->type == YAML_SCALAR_NODE ? text_of(mv) : pti_yaml_node_kind(mv)) : NULL,
                     "{type: step|ramp|sine|pulse|table, ...}");
            if (r->diag) pt_diag_set_hint(r->diag, "give 'modulus: {type: ramp, ...}', or use a TF/GY for a constant modulus");
            return st;
        }
        if (mv && mv->type == YAML_MAPPING_NODE) {
            def->modulated = 1;
            if ((st = read_signal(r, mv, path, &def->modulus, mod_block)) != PT_OK) return st;
        }
        return PT_OK;
    }
    if (def->kind != PT_BG_R && def->kind != PT_BG_C) return PT_OK;
    yaml_node_t *lk = NULL, *lv = value_of(r, n, "law", &lk);
    if (lv) {
        char word[16];
        snprintf(path, sizeof path, "%s.law", field);
        if ((st = copy_text(r, lv, path, word, sizeof word)) != PT_OK) return st;
        static const char *const r_laws[] = {"linear", "coulomb", "quadratic", "table"};
        static const char *const c_laws[] = {"linear", "cubic", "table"};
        int is_r = def->kind == PT_BG_R;
        int known = pt_bg_law_from_name(word, &def->law.kind) == PT_OK;
        for (int i = 0; known && i < (is_r ? 4 : 3); i++) known += strcmp(word, is_r ? r_laws[i] : c_laws[i]) == 0;
        if (known < 2) {
            st = bad(r, lv, PT_ERR_UNKNOWN_KEY, path, is_r ? "unknown law of an R" : "unknown law of a C", word, NULL);
            hint_closest(r, word, is_r ? r_laws : c_laws, is_r ? 4 : 3,
                         is_r ? "the laws of an R are linear, coulomb, quadratic, table"
                              : "the laws of a C are linear, cubic, table");
            return st;
        }
    }
    pt_bg_law *law = &def->law;
    for (size_t i = 0; i < sizeof law_keys / sizeof law_keys[0]; i++) {
        yaml_node_t *k = NULL, *v = value_of(r, n, law_keys[i].key, &k);
        if (!v) continue;
        snprintf(path, sizeof path, "%s.%s", field, law_keys[i].key);
        if (law->kind != law_keys[i].law) {
            char why[64];
            snprintf(why, sizeof why, "only a %s law has this key", pt_bg_law_name(law_keys[i].law));
            st = bad(r, k, PT_ERR_INVALID_ARG, path, why, NULL, NULL);
            if (r->diag) {
                char hint[64];
                snprintf(hint, sizeof hint, "add 'law: %s'", pt_bg_law_name(law_keys[i].law));
                pt_diag_set_hint(r->diag, hint);
            }
            return st;
        }
        if (law->kind == PT_BG_LAW_TABLE) continue;
        double *target = strcmp(law_keys[i].key, "v_reg") == 0 ? &law->b : &law->a;
        if ((st = pti_yaml_number(r->doc->file, v, path, target, r->diag)) != PT_OK) return st;
    }
    static const char *const needed[PT_BG_LAW_COUNT_] = {NULL, "friction", "coefficient", "cubic", NULL};
    if (needed[law->kind] && !value_of(r, n, needed[law->kind], NULL)) {
        snprintf(path, sizeof path, "%s.%s", field, needed[law->kind]);
        return bad(r, lv, PT_ERR_MISSING, path, "required key of this law missing", NULL, NULL);
    }
    if (law->kind == PT_BG_LAW_COULOMB && !value_of(r, n, "v_reg", NULL)) law->b = 1e-3;
    if (law->kind == PT_BG_LAW_TABLE) {
        if ((st = read_table(r, n, lv, field, def->kind == PT_BG_R ? "flows must increase from row to row" : "displacements must increase from row to row", law_block,
                             &law->n_points)) != PT_OK)
            return st;
        law->v = *law_block;
        law->e = *law_block + law->n_points;
    }
    if (def->kind == PT_BG_R && law->kind != PT_BG_LAW_LINEAR) def->parameter = 0.0; /* resistance: optional */
    return PT_OK;
}

/* the parameter, the initial value and a source's input of an element, then adds it */
static pt_status read_element_rest(reader *r, const yaml_node_t *kn, const yaml_node_t *n, const char *field,
                                   const char *name, pt_bg_element_def *dp, double **sig_block)
{
    pt_bg_doc *d = r->doc;
    pt_bg_element_def def = *dp;
    pt_bg_kind kind = def.kind;
    char path[PATH_LEN];
    pt_status st;
    /* the parameter: one key per kind (C: compliance or stiffness) */
    static const char *const param_keys[PT_BG_KIND_COUNT_] = {NULL, NULL, "inertia", "compliance", "resistance",
                                                              "modulus", "modulus", NULL, NULL};
    /* optional: a nonlinear R's linear part, a table C's compliance, a modulated TF's modulus */
    int optional = (kind == PT_BG_R && def.law.kind != PT_BG_LAW_LINEAR) ||
                   (kind == PT_BG_C && def.law.kind == PT_BG_LAW_TABLE) || def.modulated;
    if (param_keys[kind] && !(def.modulated)) {
        yaml_node_t *sk = NULL, *pk = NULL;
        yaml_node_t *pv = value_of(r, n, param_keys[kind], &pk);
        yaml_node_t *sv = kind == PT_BG_C ? value_of(r, n, "stiffness", &sk) : NULL;
        if (pv && sv)
            return bad(r, sk, PT_ERR_INVALID_ARG, field, "give compliance or stiffness, not both", NULL,
                       "one of them");
        if (!pv && !sv && optional) {
            /* keep the default */
        } else if (!pv && !sv) {
            snprintf(path, sizeof path, "%s.%s", field, param_keys[kind]);
            st = bad(r, kn, PT_ERR_MISSING, path, "required key missing", NULL, NULL);
            if (r->diag) {
                char hint[PT_DIAG_TEXT_MAX];
                snprintf(hint, sizeof hint, "add '%s: VALUE'%s", param_keys[kind],
                         kind == PT_BG_C ? " (or 'stiffness: VALUE')" : "");
                pt_diag_set_hint(r->diag, hint);
            }
            return st;
        }
        snprintf(path, sizeof path, "%s.%s", field, pv ? param_keys[kind] : "stiffness");
        if ((pv || sv) && (st = pti_yaml_number(d->file, pv ? pv : sv, path, &def.parameter, r->diag)) != PT_OK)
            return st;
        if (sv) {
            if (!(def.parameter > 0.0))
                return bad(r, sv, PT_ERR_OUT_OF_RANGE, path, "must be positive", text_of(sv), "> 0");
            def.parameter = 1.0 / def.parameter;
        }
    }
    yaml_node_t *v;
    if ((v = value_of(r, n, "initial", NULL))) {
        snprintf(path, sizeof path, "%s.initial", field);
        if ((st = pti_yaml_number(d->file, v, path, &def.initial, r->diag)) != PT_OK) return st;
    }
    char input_name[PT_BG_NAME_MAX];
    if ((v = value_of(r, n, "input", NULL))) {
        snprintf(path, sizeof path, "%s.input", field);
        if ((st = copy_text(r, v, path, input_name, sizeof input_name)) != PT_OK) return st;
        def.input_name = input_name;
    }
    yaml_node_t *vk = NULL, *sk = NULL;
    yaml_node_t *vv = value_of(r, n, "value", &vk), *sv = value_of(r, n, "signal", &sk);
    if (vv && sv) return bad(r, sk, PT_ERR_INVALID_ARG, field, "give value or signal, not both", NULL, "one of them");
    if (vv) {
        snprintf(path, sizeof path, "%s.value", field);
        if ((st = pti_yaml_number(d->file, vv, path, &def.input.offset, r->diag)) != PT_OK) return st;
    }
    if (sv) {
        snprintf(path, sizeof path, "%s.signal", field);
        if ((st = read_signal(r, sv, path, &def.input, sig_block)) != PT_OK) return st;
    }
    if (find_el(d, name) >= 0) return bad(r, kn, PT_ERR_INVALID_ARG, field, "duplicate element name", name, NULL);
    st = pt_bg_add_element(d->graph, &def, NULL, r->diag);
    if (st != PT_OK) return place_core_error(r, st, n, kn, name);
    d->el_at[d->n_el_at++] = place_of(kn);
    if (def.kind == PT_BG_SE || def.kind == PT_BG_SF || def.initial != 0.0) r->drivers++;
    return PT_OK;
}

/* ---- bonds and outputs ------------------------------------------------------------------ */

static pt_status bond_end(reader *r, const yaml_node_t *n, const char *field, int *element)
{
    char name[PT_BG_NAME_MAX];
    pt_status st = copy_text(r, n, field, name, sizeof name);
    if (st != PT_OK) return st;
    *element = find_el(r->doc, name);
    if (*element >= 0) return PT_OK;
    st = bad(r, n, PT_ERR_INVALID_ARG, field, "names no element", name, NULL);
    const pt_bg_graph *g = r->doc->graph;
    int ne = pt_bg_graph_element_count(g);
    const char **cand = pt_malloc((size_t)(ne > 0 ? ne : 1) * sizeof *cand);
    if (!cand) return pt_diag_fail(r->diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    for (int i = 0; i < ne; i++) cand[i] = r->doc->graph ? pt_bg_graph_element_name(g, i) : "";
    hint_closest(r, name, cand, ne, "a bond joins two elements listed under elements");
    pt_free(cand);
    return st;
}

static pt_status read_bonds(reader *r, const yaml_node_t *n)
{
    pt_status st = want(r, n, YAML_SEQUENCE_NODE, "bonds", "a list of [from, to]");
    if (st != PT_OK) return st;
    int count = (int)(n->data.sequence.items.top - n->data.sequence.items.start);
    pt_bg_doc *d = r->doc;
    d->bond_at = pt_malloc((size_t)(count > 0 ? count : 1) * sizeof *d->bond_at);
    if (!d->bond_at) return pt_diag_fail(r->diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    for (int i = 0; i < count; i++) {
        yaml_node_t *b = node_at(r, n->data.sequence.items.start[i]);
        char field[PATH_LEN];
        snprintf(field, sizeof field, "bonds[%d]", i);
        if ((st = want(r, b, YAML_SEQUENCE_NODE, field, "[from, to]")) != PT_OK) return st;
        if (b->data.sequence.items.top - b->data.sequence.items.start != 2)
            return bad(r, b, PT_ERR_SIZE, field, "a bond has two ends", NULL, "[from, to]");
        int from, to;
        if ((st = bond_end(r, node_at(r, b->data.sequence.items.start[0]), field, &from)) != PT_OK) return st;
        if ((st = bond_end(r, node_at(r, b->data.sequence.items.start[1]), field, &to)) != PT_OK) return st;
        st = pt_bg_add_bond(d->graph, from, to, NULL, r->diag);
        if (st != PT_OK) {
            if (r->diag && st != PT_ERR_NO_MEMORY) {
                snprintf(r->diag->field, sizeof r->diag->field, "%s", field);
                snprintf(r->diag->file, sizeof r->diag->file, "%s", d->file);
                place p = place_of(b);
                r->diag->line = p.line, r->diag->column = p.column;
            }
            return st;
        }
        d->bond_at[d->n_bond_at++] = place_of(b);
    }
    return PT_OK;
}

static pt_status add_output(reader *r, const char *name, place at)
{
    pt_bg_doc *d = r->doc;
    void *o = pt_realloc(d->outputs, (size_t)(d->n_outputs + 1) * sizeof *d->outputs);
    if (!o) return pt_diag_fail(r->diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    d->outputs = o;
    void *a = pt_realloc(d->out_at, (size_t)(d->n_outputs + 1) * sizeof *d->out_at);
    if (!a) return pt_diag_fail(r->diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    d->out_at = a;
    snprintf(d->outputs[d->n_outputs], OUT_LEN, "%s", name);
    d->out_at[d->n_outputs++] = at;
    return PT_OK;
}

static pt_status read_outputs(reader *r, const yaml_node_t *n)
{
    pt_status st = want(r, n, YAML_SEQUENCE_NODE, "outputs", "a list of ELEMENT.e|f|p|q");
    int count = st == PT_OK ? (int)(n->data.sequence.items.top - n->data.sequence.items.start) : 0;
    for (int i = 0; i < count && st == PT_OK; i++) {
        yaml_node_t *o = node_at(r, n->data.sequence.items.start[i]);
        char field[PATH_LEN], name[OUT_LEN];
        snprintf(field, sizeof field, "outputs[%d]", i);
        st = copy_text(r, o, field, name, sizeof name);
        if (st == PT_OK) st = add_output(r, name, place_of(o));
    }
    return st;
}

static pt_status read_simulation(reader *r, const yaml_node_t *n)
{
    static const char *const keys[] = {"t_end_s", "dt_out_s", "rel_tol", "abs_tol"};
    pt_status st = want(r, n, YAML_MAPPING_NODE, "simulation", "{t_end_s: T, ...}");
    if (st == PT_OK) st = only_keys(r, n, "simulation", keys, 4);
    pt_bg_sim_opts *s = &r->doc->sim;
    double *targets[] = {&s->t_end_s, &s->dt_out_s, &s->rel_tol, &s->abs_tol};
    for (int i = 0; i < 4 && st == PT_OK; i++) {
        yaml_node_t *v = value_of(r, n, keys[i], NULL);
        if (!v) continue;
        char path[PATH_LEN];
        snprintf(path, sizeof path, "simulation.%s", keys[i]);
        st = pti_yaml_number(r->doc->file, v, path, targets[i], r->diag);
        if (st == PT_OK && !(*targets[i] > 0.0)) st = bad(r, v, PT_ERR_OUT_OF_RANGE, path, "must be positive", text_of(v), "> 0");
        if (i == 1) r->doc->dt_given = 1;
    }
    return st;
}

static pt_status read_root(reader *r, const yaml_node_t *root)
{
    static const char *const keys[] = {"name", "description", "elements", "bonds", "outputs", "simulation"};
    pt_status st = only_keys(r, root, "", keys, 6);
    if (st != PT_OK) return st;
    pt_bg_doc *d = r->doc;
    yaml_node_t *v, *k = NULL;
    if ((v = value_of(r, root, "name", NULL)) && (st = copy_text(r, v, "name", d->name, sizeof d->name)) != PT_OK)
        return st;
    if ((v = value_of(r, root, "description", NULL)) && !pti_yaml_is_null(v) && !is_text(v))
        return bad(r, v, PT_ERR_TYPE, "description", "expected text", pti_yaml_node_kind(v), NULL);
    if (!(v = value_of(r, root, "elements", &k))) {
        st = bad(r, root, PT_ERR_MISSING, "elements", "required key missing", NULL, NULL);
        if (r->diag) pt_diag_set_hint(r->diag, "add 'elements:' with NAME: {type: ..., ...}");
        return st;
    }
    d->elements_at = place_of(k);
    if ((st = want(r, v, YAML_MAPPING_NODE, "elements", "NAME: {type: ..., ...}")) != PT_OK) return st;
    const yaml_node_t *elements_key = k ? k : v;
    if ((st = only_keys(r, v, "elements", NULL, 0)) != PT_OK) return st;
    int count = (int)(v->data.mapping.pairs.top - v->data.mapping.pairs.start);
    d->el_at = pt_malloc((size_t)(count > 0 ? count : 1) * sizeof *d->el_at);
    if (!d->el_at) return pt_diag_fail(r->diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    for (yaml_node_pair_t *p = v->data.mapping.pairs.start; p < v->data.mapping.pairs.top; p++)
        if ((st = read_element(r, node_at(r, p->key), node_at(r, p->value))) != PT_OK) return st;
    if (!(v = value_of(r, root, "bonds", NULL))) {
        st = bad(r, root, PT_ERR_MISSING, "bonds", "required key missing", NULL, NULL);
        if (r->diag) pt_diag_set_hint(r->diag, "add 'bonds:' with a list of [from, to]");
        return st;
    }
    if ((st = read_bonds(r, v)) != PT_OK) return st;
    /* nothing drives a graph without a source and with every storage element at rest: each of its
     * responses is zero */
    if (!r->drivers) {
        st = bad(r, elements_key, PT_ERR_INVALID_ARG, "elements", "the graph has no source (Se or Sf) and no initial state",
                 NULL, "a source, or an I or C with a non-zero initial value");
        if (r->diag) pt_diag_set_hint(r->diag, "for the free motion alone (natural frequencies), give one storage element an initial value");
        return st;
    }
    if ((v = value_of(r, root, "simulation", NULL)) && (st = read_simulation(r, v)) != PT_OK) return st;
    if ((v = value_of(r, root, "outputs", NULL))) return read_outputs(r, v);
    /* the defaults: the flow of every I, the effort of every C */
    for (int i = 0; i < pt_bg_graph_element_count(d->graph) && st == PT_OK; i++) {
        pt_bg_kind kind = pt_bg_graph_element_kind(d->graph, i);
        if (kind != PT_BG_I && kind != PT_BG_C) continue;
        char name[OUT_LEN];
        snprintf(name, sizeof name, "%s.%s", pt_bg_graph_element_name(d->graph, i), kind == PT_BG_I ? "f" : "e");
        st = add_output(r, name, d->el_at[i]);
    }
    return st;
}

/* ---- the doc ---------------------------------------------------------------------------- */

/* parses with CSV tables relative to dir ("" the current directory) */
static pt_status bg_parse_in(const char *data, size_t size, const char *source, const char *dir, pt_bg_doc **out,
                             pt_diag *diag)
{
    *out = NULL;
    pt_bg_doc *d = pt_calloc(1, sizeof *d);
    if (!d) return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    snprintf(d->file, sizeof d->file, "%s", source ? source : "<memory>");
    snprintf(d->base_dir, sizeof d->base_dir, "%s", dir ? dir : "");
    d->sim = pt_bg_sim_opts_default();
    pt_status st = pt_bg_graph_create(&d->graph, diag);
    yaml_document_t ydoc;
    int loaded = 0;
    if (st == PT_OK) st = pti_yaml_load(data, size, d->file, &ydoc, &loaded, diag);
    if (st == PT_OK) {
        reader r = {d, &ydoc, diag, 0};
        yaml_node_t *root = yaml_document_get_root_node(&ydoc);
        if (!root || pti_yaml_is_null(root))
            st = bad(&r, NULL, PT_ERR_PARSE, "", "empty file: no bond graph", NULL, "a mapping with elements and bonds");
        else if (root->type != YAML_MAPPING_NODE)
            st = bad(&r, root, PT_ERR_TYPE, "", "the file must be a mapping", pti_yaml_node_kind(root),
                     "elements:, bonds:, ...");
        else
            st = read_root(&r, root);
    }
    if (loaded) yaml_document_delete(&ydoc);
    if (st != PT_OK) {
        pt_bg_doc_destroy(d);
        return st;
    }
    if (!d->dt_given) d->sim.dt_out_s = d->sim.t_end_s / 500.0;
    if (!d->name[0]) {
        const char *slash = strrchr(d->file, '/');
        snprintf(d->name, sizeof d->name, "%s", slash ? slash + 1 : d->file);
    }
    *out = d;
    return PT_OK;
}

pt_status pt_io_bg_parse(const char *data, size_t size, const char *source, pt_bg_doc **out, pt_diag *diag)
{
    return bg_parse_in(data, size, source, "", out, diag);
}

pt_status pt_io_bg_load(const char *path, pt_bg_doc **out, pt_diag *diag)
{
    *out = NULL;
    char *data, dir[PT_DIAG_FILE_MAX];
    size_t size;
    pt_status st = pti_yaml_read(path, &data, &size, dir, sizeof dir, diag);
    if (st != PT_OK) return st;
    st = bg_parse_in(data, size, path, dir, out, diag);
    pt_free(data);
    return st;
}

void pt_bg_doc_destroy(pt_bg_doc *doc)
{
    if (!doc) return;
    pt_bg_graph_destroy(doc->graph);
    pt_free(doc->el_at);
    pt_free(doc->bond_at);
    pt_free(doc->out_at);
    pt_free(doc->outputs);
    pt_free(doc);
}

const pt_bg_graph *pt_bg_doc_graph(const pt_bg_doc *doc) { return doc->graph; }
const char *pt_bg_doc_name(const pt_bg_doc *doc) { return doc->name; }
pt_bg_sim_opts pt_bg_doc_sim_opts(const pt_bg_doc *doc) { return doc->sim; }
int pt_bg_doc_has_dt_out(const pt_bg_doc *doc) { return doc->dt_given; }
int pt_bg_doc_output_count(const pt_bg_doc *doc) { return doc->n_outputs; }

const char *pt_bg_doc_output_name(const pt_bg_doc *doc, int index)
{
    return index >= 0 && index < doc->n_outputs ? doc->outputs[index] : NULL;
}

static void put_place(const pt_bg_doc *doc, pt_diag *diag, place p, const char *prefix)
{
    if (prefix) {
        char field[PT_DIAG_FIELD_MAX + 16];
        snprintf(field, sizeof field, "%s%s", prefix, diag->field);
        snprintf(diag->field, sizeof diag->field, "%s", field);
    }
    snprintf(diag->file, sizeof diag->file, "%s", doc->file);
    diag->line = p.line;
    diag->column = p.column;
}

void pt_bg_doc_locate(const pt_bg_doc *doc, pt_diag *diag)
{
    if (!diag || diag->file[0] || diag->status == PT_ERR_NO_MEMORY) return;
    if (strncmp(diag->field, "bonds[", 6) == 0) {
        int b = atoi(diag->field + 6);
        if (b >= 0 && b < doc->n_bond_at) put_place(doc, diag, doc->bond_at[b], NULL);
        return;
    }
    char name[PT_BG_NAME_MAX];
    size_t len = strcspn(diag->field, ".[");
    snprintf(name, sizeof name, "%.*s", (int)(len < sizeof name ? len : sizeof name - 1), diag->field);
    int e = find_el(doc, name);
    put_place(doc, diag, e >= 0 && e < doc->n_el_at ? doc->el_at[e] : doc->elements_at, e >= 0 ? "elements." : NULL);
}

pt_status pt_bg_doc_model(const pt_bg_doc *doc, pt_bg_model **out, pt_diag *diag)
{
    pt_diag tmp;
    pt_diag_clear(&tmp);
    pt_status st = pt_bg_model_create(doc->graph, out, &tmp);
    if (st != PT_OK) {
        pt_bg_doc_locate(doc, &tmp);
        if (diag) *diag = tmp;
    }
    return st;
}

pt_status pt_bg_doc_outputs(const pt_bg_doc *doc, const pt_bg_model *model, pt_bg_output *outs, pt_diag *diag)
{
    for (int i = 0; i < doc->n_outputs; i++) {
        pt_status st = pt_bg_model_output(model, doc->outputs[i], &outs[i], diag);
        if (st != PT_OK) {
            if (diag) {
                char field[PT_DIAG_FIELD_MAX];
                snprintf(field, sizeof field, "outputs[%d]", i);
                snprintf(diag->field, sizeof diag->field, "%s", field);
                pt_diag_set_got_text(diag, doc->outputs[i]);
                put_place(doc, diag, doc->out_at[i], NULL);
            }
            return st;
        }
    }
    return PT_OK;
}

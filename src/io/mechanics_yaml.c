/* mechanics_yaml.c - the mechanics model file: YAML into a pt_mech_net, options and outputs.
 *
 * The file (docs/mechanics.md, "The model file") has the top-level keys name, description,
 * simulation, signals, elements, connections, initial and outputs. The reader loads the YAML
 * through the vehicle reader's loader (the same bounds and syntax messages), then builds the
 * network in a fixed order whatever the order of the keys in the file: signals (each may name
 * only signals above it), elements (an `input:` that is a number adds a constant signal named
 * ELEMENT.input), connections, initial values, outputs. Every call into the core's builder is
 * made while the node that caused it is at hand, so an error the core finds (a negative
 * stiffness, a flange connected to itself) is reported at that node: the core names the item
 * and the key as the file spells them ("J2.inertia_kgm2"), and locate_core finds the key's value
 * in the item's mapping. The doc keeps each element's place for the errors found later, at
 * model create or during a simulation, whose field starts with the element's name.
 *
 * Element keys are one table (ekeys): which kinds and domain a key belongs to, how it is read
 * (a number, a [[speed, value], ...] table or a single value for a one-row table, an input, a
 * boolean) and the def member it fills. What the table cannot say (mu or mu_table, both end
 * stops or none, the planetary's ratio or its teeth, the Stribeck law or a table) is checked
 * after it, in read_element.
 */
#define _POSIX_C_SOURCE 200809L
#include "io_internal.h"
#include "pt/pt_alloc.h"
#include "pt/pt_mechanics.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

#define NAME_LEN 64       /* element and signal names: at most 63 characters */
#define OUT_NAME_LEN 96   /* "element.quantity" */
#define FIELD_LEN 160

typedef struct mech_element {
    char name[NAME_LEN];
    pt_mech_kind kind;
    pt_mech_domain domain;
    int line, column; /* the element's key in the file */
} mech_element;

typedef struct mech_signal {
    char name[NAME_LEN];
} mech_signal;

enum { SIM_T_END = 1, SIM_DT_OUT = 2, SIM_REL_TOL = 4, SIM_ABS_TOL = 8, SIM_METHOD = 16 };

struct pt_mech_doc {
    pt_mech_net *net;
    char file[PT_DIAG_FILE_MAX];
    char base_dir[PT_DIAG_FILE_MAX];
    char name[128];
    pt_mech_sim_opts sim;
    unsigned sim_given;
    int elements_line, elements_column;
    mech_element *elements;
    int n_elements, cap_elements;
    mech_signal *signals;
    int n_signals, cap_signals;
    pt_mech_output *outputs;
    char (*output_names)[OUT_NAME_LEN];
    int n_outputs, cap_outputs, cap_names;
    char **files; /* the table files read */
    int n_files, cap_files;
};

typedef struct reader {
    pt_mech_doc *doc;
    yaml_document_t *ydoc;
    const char *source;
    pt_diag *diag;
} reader;

/* ---- small helpers --------------------------------------------------------------------- */

static const char *text_of(const yaml_node_t *n) { return (const char *)n->data.scalar.value; }

static yaml_node_t *node_of(const reader *r, int id) { return yaml_document_get_node(r->ydoc, id); }

static pt_status fail(const reader *r, const yaml_node_t *n, pt_status st, const char *field, const char *reason,
                      const char *got, const char *expected)
{
    return pti_yaml_fail(r->source, n, st, field, reason, got, expected, r->diag);
}

static pt_status no_memory(const reader *r) { return pt_diag_fail(r->diag, PT_ERR_NO_MEMORY, "", NULL, NULL); }

static void set_hint(const reader *r, const char *hint)
{
    if (r->diag && hint && hint[0]) pt_diag_set_hint(r->diag, hint);
}

/* what a node is, for "got ..." */
static const char *got_of(const yaml_node_t *n)
{
    return n->type == YAML_SCALAR_NODE && !pti_yaml_is_null(n) ? text_of(n) : pti_yaml_node_kind(n);
}

static int is_plain_text(const yaml_node_t *n)
{
    return n->type == YAML_SCALAR_NODE && !pti_yaml_is_null(n) && !pti_yaml_has_nul(n);
}

/* [A-Za-z_][A-Za-z0-9_]*, as the core wants element names */
static int is_identifier(const char *s)
{
    if (!((*s >= 'A' && *s <= 'Z') || (*s >= 'a' && *s <= 'z') || *s == '_')) return 0;
    for (s++; *s; s++)
        if (!((*s >= 'A' && *s <= 'Z') || (*s >= 'a' && *s <= 'z') || (*s >= '0' && *s <= '9') || *s == '_')) return 0;
    return 1;
}

/* the closest candidate within a few edits, as "did you mean 'X'?" */
typedef struct suggestion {
    const char *word;
    int best;
    const char *best_word;
} suggestion;

static suggestion suggest_begin(const char *word) { return (suggestion){word, 1000, NULL}; }

static void suggest_try(suggestion *s, const char *cand)
{
    size_t n = strlen(s->word);
    int limit = n <= 4 ? 1 : n <= 8 ? 2 : 3;
    int d = pt_edit_distance(s->word, cand);
    if (d <= limit && d < s->best) {
        s->best = d;
        s->best_word = cand;
    }
}

static void suggest_end(const reader *r, const suggestion *s, const char *otherwise)
{
    if (!r->diag) return;
    char hint[PT_DIAG_TEXT_MAX];
    if (s->best_word)
        snprintf(hint, sizeof hint, "did you mean '%s'?", s->best_word);
    else
        snprintf(hint, sizeof hint, "%s", otherwise ? otherwise : "");
    set_hint(r, hint);
}

/* "did you mean" among the names of the elements (or the signals) so far, for the first len bytes
 * of word */
static void suggest_name(const reader *r, const char *word, size_t len, int signals, const char *otherwise)
{
    char w[OUT_NAME_LEN];
    snprintf(w, sizeof w, "%.*s", (int)(len < sizeof w ? len : sizeof w - 1), word);
    suggestion sg = suggest_begin(w);
    const pt_mech_doc *d = r->doc;
    for (int i = 0; i < (signals ? d->n_signals : d->n_elements); i++)
        suggest_try(&sg, signals ? d->signals[i].name : d->elements[i].name);
    suggest_end(r, &sg, otherwise);
}

/* A mapping's keys: plain text, each once, each one of allowed (NULL-terminated). */
static pt_status check_keys(const reader *r, const yaml_node_t *map, const char *field, const char *const *allowed,
                            const char *what)
{
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; p++) {
        yaml_node_t *kn = node_of(r, p->key);
        if (!kn || !node_of(r, p->value)) return fail(r, map, PT_ERR_PARSE, field, "malformed mapping", NULL, NULL);
        if (!is_plain_text(kn))
            return fail(r, kn, PT_ERR_TYPE, field, "a key must be plain text", pti_yaml_node_kind(kn), "a key name");
        const char *key = text_of(kn);
        char path[FIELD_LEN];
        snprintf(path, sizeof path, "%s%s%s", field, field[0] ? "." : "", key);
        for (yaml_node_pair_t *q = map->data.mapping.pairs.start; q < p; q++) {
            yaml_node_t *qk = node_of(r, q->key);
            if (qk && qk->type == YAML_SCALAR_NODE && strcmp(text_of(qk), key) == 0) {
                pt_status st = fail(r, kn, PT_ERR_PARSE, path, "duplicate key", NULL, "each key once");
                if (r->diag) {
                    char hint[64];
                    snprintf(hint, sizeof hint, "first given at line %d", (int)qk->start_mark.line + 1);
                    set_hint(r, hint);
                }
                return st;
            }
        }
        if (!allowed) continue;
        int known = 0;
        for (int i = 0; allowed[i] && !known; i++) known = strcmp(allowed[i], key) == 0;
        if (known) continue;
        pt_status st = fail(r, kn, PT_ERR_UNKNOWN_KEY, path, "unknown key", NULL, NULL);
        suggestion s = suggest_begin(key);
        for (int i = 0; allowed[i]; i++) suggest_try(&s, allowed[i]);
        char list[PT_DIAG_TEXT_MAX];
        size_t len = (size_t)snprintf(list, sizeof list, "%s takes", what);
        for (int i = 0; allowed[i] && len < sizeof list; i++)
            len += (size_t)snprintf(list + len, sizeof list - len, "%s %s", i ? "," : "", allowed[i]);
        suggest_end(r, &s, list);
        return st;
    }
    return PT_OK;
}

/* the value of key in a mapping, or NULL */
static yaml_node_t *find_value(const reader *r, const yaml_node_t *map, const char *key, yaml_node_t **key_node)
{
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; p++) {
        yaml_node_t *kn = node_of(r, p->key);
        if (kn && kn->type == YAML_SCALAR_NODE && strcmp(text_of(kn), key) == 0) {
            if (key_node) *key_node = kn;
            return node_of(r, p->value);
        }
    }
    return NULL;
}

static pt_status expect_mapping(const reader *r, const yaml_node_t *n, const char *field, const char *expected)
{
    if (n->type == YAML_MAPPING_NODE) return PT_OK;
    return fail(r, n, pti_yaml_is_null(n) ? PT_ERR_MISSING : PT_ERR_TYPE, field, "expected a mapping", got_of(n), expected);
}

static pt_status expect_list(const reader *r, const yaml_node_t *n, const char *field, const char *expected)
{
    if (n->type == YAML_SEQUENCE_NODE) return PT_OK;
    return fail(r, n, pti_yaml_is_null(n) ? PT_ERR_MISSING : PT_ERR_TYPE, field, "expected a list", got_of(n), expected);
}

static int list_len(const yaml_node_t *n) { return (int)(n->data.sequence.items.top - n->data.sequence.items.start); }

static yaml_node_t *list_item(const reader *r, const yaml_node_t *n, int i)
{
    return node_of(r, n->data.sequence.items.start[i]);
}

/* text of a plain scalar, copied into buf (at most cap - 1 bytes) */
static pt_status text_at(const reader *r, const yaml_node_t *n, const char *field, char *buf, size_t cap,
                         const char *expected)
{
    if (!is_plain_text(n)) {
        if (n->type == YAML_SCALAR_NODE && pti_yaml_has_nul(n))
            return fail(r, n, PT_ERR_PARSE, field, "text may not contain a NUL character (\\0)", NULL, NULL);
        return fail(r, n, pti_yaml_is_null(n) ? PT_ERR_MISSING : PT_ERR_TYPE, field, "expected text", got_of(n), expected);
    }
    if (n->data.scalar.length >= cap) {
        pt_status st = fail(r, n, PT_ERR_SIZE, field, "text too long", NULL, NULL);
        if (r->diag) {
            r->diag->has_got = 1;
            r->diag->got_value = (double)n->data.scalar.length;
            r->diag->expected = cap == NAME_LEN ? "at most 63 characters" : "shorter text";
        }
        return st;
    }
    snprintf(buf, cap, "%s", text_of(n));
    return PT_OK;
}

/* a name of the file: an identifier of at most 63 characters */
static pt_status name_at(const reader *r, const yaml_node_t *n, const char *field, char *buf)
{
    pt_status st = text_at(r, n, field, buf, NAME_LEN, "a name");
    if (st != PT_OK) return st;
    if (!is_identifier(buf))
        return fail(r, n, PT_ERR_INVALID_ARG, field, "not a valid name", buf, "letters, digits and _, not starting with a digit");
    return PT_OK;
}

/* the number of key in map; *given 0 when absent (then *out is left alone) */
static pt_status number_key(const reader *r, const yaml_node_t *map, const char *field, const char *key, double *out,
                            int *given)
{
    yaml_node_t *v = find_value(r, map, key, NULL);
    if (given) *given = v != NULL;
    if (!v) return PT_OK;
    char path[FIELD_LEN];
    snprintf(path, sizeof path, "%s.%s", field, key);
    return pti_yaml_number(r->source, v, path, out, r->diag);
}

/* Points the error in r->diag at node: the file's field path replaces the core's, the reason
 * and the offending value are kept. */
static pt_status relocate(const reader *r, pt_status st, const yaml_node_t *n, const char *field)
{
    pt_diag *d = r->diag;
    if (!d) return st;
    if (st == PT_ERR_NO_MEMORY) return st;
    snprintf(d->field, sizeof d->field, "%s", field);
    snprintf(d->file, sizeof d->file, "%s", r->source);
    d->line = n ? (int)n->start_mark.line + 1 : 1;
    d->column = n ? (int)n->start_mark.column + 1 : 1;
    return st;
}

/* Points an error of the core's builder at the file. The core names the element's or signal's
 * key as the file spells it, after the name: "J2.inertia_kgm2", "clutch3.mu_table[2]",
 * "tab.points[1]". The place is that key's value in the item's mapping (row i of a list, and in
 * a [x, y] row the x for an error about speeds or times), else the item's name; the field
 * becomes "section.NAME.KEY[i]". */
static pt_status locate_core(const reader *r, pt_status st, const yaml_node_t *map, const yaml_node_t *kn,
                             const char *section, const char *name)
{
    pt_diag *d = r->diag;
    if (!d || st == PT_ERR_NO_MEMORY) return st;
    size_t nl = strlen(name);
    const char *rest = d->field;
    if (strncmp(rest, name, nl) == 0 && (rest[nl] == '.' || rest[nl] == '\0')) rest += nl + (rest[nl] == '.');
    char key[64];
    size_t kl = strcspn(rest, "[");
    snprintf(key, sizeof key, "%.*s", (int)(kl < sizeof key ? kl : sizeof key - 1), rest);
    int row = rest[kl] == '[' ? atoi(rest + kl + 1) : -1;
    /* the core names the table form; the file may have given the one-row number or a file */
    static const char *const alias[][2] = {{"mu_table", "mu"}, {"tau_table_nm", "tau_nm"}, {"f_table_n", "f_n"},
                                           {"points", "file"}};
    const yaml_node_t *node = key[0] ? find_value(r, map, key, NULL) : NULL;
    for (size_t i = 0; !node && key[0] && i < sizeof alias / sizeof alias[0]; i++) {
        if (strcmp(alias[i][0], key) != 0 || !(node = find_value(r, map, alias[i][1], NULL))) continue;
        rest = alias[i][1]; /* the file's key; a number or a file has no rows */
        row = -1;
    }
    if (node && row >= 0 && node->type == YAML_SEQUENCE_NODE && row < list_len(node)) {
        node = list_item(r, node, row);
        int x = d->reason && (strstr(d->reason, "speed") || strstr(d->reason, "time"));
        if (node->type == YAML_SEQUENCE_NODE && list_len(node) == 2) node = list_item(r, node, x ? 0 : 1);
    }
    char field[FIELD_LEN + PT_DIAG_FIELD_MAX];
    snprintf(field, sizeof field, "%s.%s%s%s", section, name, rest[0] ? "." : "", rest);
    return relocate(r, st, node ? node : kn, field);
}

/* grows an array of elem bytes to hold one more; 0 when out of memory */
static int grow(void **items, int n, int *cap, size_t elem)
{
    if (n < *cap) return 1;
    int c = *cap ? *cap * 2 : 16;
    void *p = pt_realloc(*items, (size_t)c * elem);
    if (!p) return 0;
    *items = p;
    *cap = c;
    return 1;
}

/* ---- simulation ------------------------------------------------------------------------ */

static pt_status read_simulation(reader *r, const yaml_node_t *n)
{
    static const char *const keys[] = {"t_end_s", "dt_out_s", "rel_tol", "abs_tol", "method", NULL};
    if (pti_yaml_is_null(n)) return PT_OK;
    pt_status st = expect_mapping(r, n, "simulation", "t_end_s:, dt_out_s:, ...");
    if (st == PT_OK) st = check_keys(r, n, "simulation", keys, "simulation");
    if (st != PT_OK) return st;
    pt_mech_sim_opts *o = &r->doc->sim;
    struct {
        const char *key;
        double *target;
        unsigned flag;
    } nums[] = {{"t_end_s", &o->t_end_s, SIM_T_END},
                {"dt_out_s", &o->dt_out_s, SIM_DT_OUT},
                {"rel_tol", &o->rel_tol, SIM_REL_TOL},
                {"abs_tol", &o->abs_tol, SIM_ABS_TOL}};
    for (size_t i = 0; i < sizeof nums / sizeof nums[0]; i++) {
        int given;
        double v = 0.0;
        st = number_key(r, n, "simulation", nums[i].key, &v, &given);
        if (st != PT_OK) return st;
        if (!given) continue;
        if (!(v > 0.0)) {
            char path[FIELD_LEN];
            snprintf(path, sizeof path, "simulation.%s", nums[i].key);
            st = fail(r, find_value(r, n, nums[i].key, NULL), PT_ERR_OUT_OF_RANGE, path, "must be positive", NULL, "> 0");
            if (r->diag) {
                r->diag->has_got = 1;
                r->diag->got_value = v;
            }
            return st;
        }
        *nums[i].target = v;
        r->doc->sim_given |= nums[i].flag;
    }
    yaml_node_t *m = find_value(r, n, "method", NULL);
    if (m) {
        char word[16];
        st = text_at(r, m, "simulation.method", word, sizeof word, "dp5, cvode or bdf");
        if (st == PT_ERR_SIZE) st = fail(r, m, PT_ERR_INVALID_ARG, "simulation.method", "unknown method", text_of(m), "dp5|cvode|bdf");
        if (st != PT_OK) return st;
        if (strcmp(word, "cvode") == 0)
            o->method = PT_ODE_ADAMS_FIXED_POINT;
        else if (strcmp(word, "bdf") == 0)
            o->method = PT_ODE_BDF;
        else if (strcmp(word, "dp5") == 0)
            o->method = PT_ODE_DP5;
        else
            return fail(r, m, PT_ERR_INVALID_ARG, "simulation.method", "unknown method", word, "dp5|cvode|bdf");
        r->doc->sim_given |= SIM_METHOD;
    }
    return PT_OK;
}

/* ---- signals --------------------------------------------------------------------------- */

static const struct {
    const char *name;
    pt_signal_kind kind;
    const char *keys[6]; /* besides type, offset and start_s */
} signal_types[] = {
    {"constant", PT_SIGNAL_CONSTANT, {"value", NULL}},
    {"step", PT_SIGNAL_STEP, {"height", NULL}},
    {"ramp", PT_SIGNAL_RAMP, {"height", "duration_s", NULL}},
    {"sine", PT_SIGNAL_SINE, {"amplitude", "freq_hz", "phase_rad", NULL}},
    {"pulse", PT_SIGNAL_PULSE, {"amplitude", "width_pct", "period_s", NULL}},
    {"table", PT_SIGNAL_TABLE, {"points", "file", "extrapolation", NULL}},
    {"sum", PT_SIGNAL_SUM, {"terms", NULL}},
    {"product", PT_SIGNAL_PRODUCT, {"terms", NULL}},
};
#define N_SIGNAL_TYPES ((int)(sizeof signal_types / sizeof signal_types[0]))

static int find_signal(const pt_mech_doc *d, const char *name)
{
    for (int i = 0; i < d->n_signals; i++)
        if (strcmp(d->signals[i].name, name) == 0) return i;
    return -1;
}

/* adds a signal to the net and its name to the doc; *index receives its index */
static pt_status add_signal(reader *r, const pt_signal_def *def, const char *name, int *index)
{
    pt_mech_doc *d = r->doc;
    if (!grow((void **)&d->signals, d->n_signals, &d->cap_signals, sizeof *d->signals)) return no_memory(r);
    pt_status st = pt_mech_add_signal(d->net, def, index, r->diag);
    if (st != PT_OK) return st;
    snprintf(d->signals[d->n_signals].name, NAME_LEN, "%s", name);
    d->n_signals++;
    return PT_OK;
}

/* the number of rows of a table n (at field): min_rows..max_rows, else PT_ERR_SIZE expecting text */
static pt_status check_row_count(const reader *r, const yaml_node_t *n, const char *field, int min_rows, int max_rows,
                                 const char *expected)
{
    int count = list_len(n);
    if (count >= min_rows && count <= max_rows) return PT_OK;
    pt_status st = fail(r, n, PT_ERR_SIZE, field, count < min_rows ? "too few rows" : "too many rows", NULL, expected);
    if (r->diag) {
        r->diag->has_got = 1;
        r->diag->got_value = count;
    }
    return st;
}

/* row i of table n: a list of width numbers; *row_out the row, path its field */
static pt_status table_row(const reader *r, const yaml_node_t *n, const char *field, int i, int width, const char *what,
                           const char *expected, yaml_node_t **row_out, char *path, size_t path_size)
{
    yaml_node_t *row = list_item(r, n, i);
    snprintf(path, path_size, "%s[%d]", field, i);
    *row_out = row;
    if (row->type != YAML_SEQUENCE_NODE || list_len(row) != width)
        return fail(r, row, PT_ERR_TYPE, path, what, row->type == YAML_SEQUENCE_NODE ? "a list of another length" : got_of(row),
                    expected);
    return PT_OK;
}

/* table points from [[t, y], ...] into t and y (n rows, checked: numbers, t increasing) */
static pt_status read_points(const reader *r, const yaml_node_t *n, const char *field, int min_rows, int max_rows,
                             double *t, double *y, int *rows, int speed_table)
{
    pt_status st = expect_list(r, n, field, speed_table ? "a list of [speed, value] rows" : "a list of [t, y] rows");
    if (st != PT_OK) return st;
    st = check_row_count(r, n, field, min_rows, max_rows,
                         min_rows > 1 ? "at least 2 rows" : max_rows == PT_MECH_MAX_TABLE ? "1 to 64 rows" : "at least 1 row");
    if (st != PT_OK) return st;
    int count = list_len(n);
    for (int i = 0; i < count; i++) {
        yaml_node_t *row;
        char path[FIELD_LEN];
        st = table_row(r, n, field, i, 2, "expected a row of two numbers", speed_table ? "[speed, value]" : "[t, y]", &row,
                       path, sizeof path);
        if (st != PT_OK) return st;
        char ipath[FIELD_LEN + 8];
        snprintf(ipath, sizeof ipath, "%s[0]", path);
        if ((st = pti_yaml_number(r->source, list_item(r, row, 0), ipath, &t[i], r->diag)) != PT_OK) return st;
        snprintf(ipath, sizeof ipath, "%s[1]", path);
        if ((st = pti_yaml_number(r->source, list_item(r, row, 1), ipath, &y[i], r->diag)) != PT_OK) return st;
        snprintf(ipath, sizeof ipath, "%s[0]", path);
        if (speed_table && i == 0 && t[0] < 0.0) {
            st = fail(r, list_item(r, row, 0), PT_ERR_OUT_OF_RANGE, ipath, "speeds of a table start at 0 or above",
                      NULL, ">= 0");
            if (r->diag) {
                r->diag->has_got = 1;
                r->diag->got_value = t[0];
            }
            return st;
        }
        if (i > 0 && !(t[i] > t[i - 1])) {
            st = fail(r, list_item(r, row, 0), PT_ERR_NOT_MONOTONIC, ipath,
                      speed_table ? "speeds must increase from row to row" : "times must increase from row to row", NULL,
                      "> the previous row's");
            if (r->diag) {
                r->diag->has_got = 1;
                r->diag->got_value = t[i];
            }
            return st;
        }
    }
    *rows = count;
    return PT_OK;
}

/* a torque converter's characteristic: 2 to 64 rows [speed_ratio, capacity factor in
 * rad/s / sqrt(N m), torque_ratio] (their values are checked by the core) */
static pt_status read_converter_rows(const reader *r, const yaml_node_t *n, const char *field, pt_mech_element_def *def)
{
    pt_status st = expect_list(r, n, field, "a list of [speed_ratio, capacity_factor, torque_ratio] rows");
    if (st != PT_OK) return st;
    if ((st = check_row_count(r, n, field, 2, PT_MECH_MAX_TABLE, "2 to 64 rows")) != PT_OK) return st;
    int count = list_len(n);
    for (int i = 0; i < count; i++) {
        yaml_node_t *row;
        char path[FIELD_LEN];
        st = table_row(r, n, field, i, 3, "expected a row of three numbers", "[speed_ratio, capacity_factor, torque_ratio]",
                       &row, path, sizeof path);
        if (st != PT_OK) return st;
        double *dst[3] = {&def->table_speed[i], &def->table_value[i], &def->table_torque_ratio[i]};
        for (int c = 0; c < 3; c++) {
            char ipath[FIELD_LEN + 8];
            snprintf(ipath, sizeof ipath, "%s[%d]", path, c);
            if ((st = pti_yaml_number(r->source, list_item(r, row, c), ipath, dst[c], r->diag)) != PT_OK) return st;
        }
    }
    def->n_table = count;
    return PT_OK;
}

/* a table signal's CSV file: a header row, two numeric columns (time_s, value) */
static pt_status read_table_file(reader *r, const yaml_node_t *n, const char *field, pt_signal_def *def, double **block)
{
    char rel[PT_DIAG_FILE_MAX];
    pt_status st = text_at(r, n, field, rel, sizeof rel, "a CSV file path");
    if (st != PT_OK) return st;
    char path[2 * PT_DIAG_FILE_MAX + 2];
    pti_path_join(path, sizeof path, r->doc->base_dir, rel);
    pt_csv *csv = NULL;
    pt_diag sub;
    pt_diag_clear(&sub);
    st = pt_csv_load(path, &csv, &sub);
    if (st != PT_OK) {
        if (st == PT_ERR_IO) {
            /* the file itself is missing or unreadable: point at the key in the model file */
            char why[PT_DIAG_TEXT_MAX];
            snprintf(why, sizeof why, "'%s': %s%s%s", rel, sub.reason ? sub.reason : "cannot read", sub.got_text[0] ? ": " : "",
                     sub.got_text);
            return fail(r, n, PT_ERR_IO, field, "cannot use the table file", why, NULL);
        }
        if (r->diag) *r->diag = sub;
        return st;
    }
    const char *why = NULL;
    int bad_row = -1, bad_col = 0;
    if (csv->ncols != 2)
        why = "a table file has two columns (time_s, value)";
    else if (csv->nrows < 2)
        why = "a table file needs at least 2 rows";
    for (int i = 0; !why && i < csv->nrows; i++) {
        for (int c = 0; c < 2 && !why; c++) {
            if (!isfinite(pt_csv_at(csv, i, c))) {
                why = "expected a finite number";
                bad_row = i;
                bad_col = c;
            }
        }
        if (!why && i > 0 && !(pt_csv_at(csv, i, 0) > pt_csv_at(csv, i - 1, 0))) {
            why = "times must increase from row to row";
            bad_row = i;
        }
    }
    if (why) {
        pt_diag_fail(r->diag, bad_row >= 0 && bad_col == 0 && csv->nrows >= 2 && csv->ncols == 2 && isfinite(pt_csv_at(csv, bad_row, 0))
                                  ? PT_ERR_NOT_MONOTONIC
                                  : PT_ERR_PARSE,
                     bad_row >= 0 ? (bad_col == 0 ? "time_s" : "value") : "", why, NULL);
        if (r->diag) {
            snprintf(r->diag->file, sizeof r->diag->file, "%s", path);
            r->diag->line = bad_row >= 0 ? csv->row_line[bad_row] : csv->header_line;
            r->diag->column = bad_row >= 0 ? pt_csv_cell_column(csv, bad_row, bad_col) : 1;
            char hint[PT_DIAG_TEXT_MAX];
            snprintf(hint, sizeof hint, "in the table given by %s", field);
            set_hint(r, hint);
        }
        st = r->diag ? r->diag->status : PT_ERR_PARSE;
        pt_csv_destroy(csv);
        return st;
    }
    pt_mech_doc *d = r->doc;
    size_t pl = strlen(path) + 1;
    char *kept = NULL;
    double *b = NULL;
    if (grow((void **)&d->files, d->n_files, &d->cap_files, sizeof *d->files) && (kept = pt_malloc(pl)))
        b = pt_malloc((size_t)csv->nrows * 2 * sizeof *b);
    if (!b) {
        pt_free(kept);
        pt_csv_destroy(csv);
        return no_memory(r);
    }
    memcpy(kept, path, pl);
    d->files[d->n_files++] = kept;
    for (int i = 0; i < csv->nrows; i++) {
        b[i] = pt_csv_at(csv, i, 0);
        b[csv->nrows + i] = pt_csv_at(csv, i, 1);
    }
    def->table_t_s = b;
    def->table_y = b + csv->nrows;
    def->n_points = csv->nrows;
    *block = b;
    pt_csv_destroy(csv);
    return PT_OK;
}

static pt_status read_signal(reader *r, const yaml_node_t *signals, const yaml_node_t *kn, const yaml_node_t *n)
{
    char name[NAME_LEN];
    pt_status st = name_at(r, kn, "signals", name);
    if (st != PT_OK) return st;
    char field[FIELD_LEN];
    snprintf(field, sizeof field, "signals.%s", name);
    if ((st = expect_mapping(r, n, field, "{type: ..., ...}")) != PT_OK) return st;
    yaml_node_t *tn = find_value(r, n, "type", NULL);
    char path[FIELD_LEN];
    snprintf(path, sizeof path, "%s.type", field);
    if (!tn) {
        st = fail(r, kn, PT_ERR_MISSING, path, "a signal needs a type", NULL, NULL);
        set_hint(r, "add 'type: constant|step|ramp|sine|pulse|table|sum|product'");
        return st;
    }
    char type[16];
    st = text_at(r, tn, path, type, sizeof type, "a signal type");
    if (st != PT_OK && st != PT_ERR_SIZE) return st;
    int t = -1;
    for (int i = 0; st == PT_OK && i < N_SIGNAL_TYPES; i++)
        if (strcmp(signal_types[i].name, type) == 0) t = i;
    if (t < 0) {
        st = fail(r, tn, PT_ERR_UNKNOWN_KEY, path, "unknown signal type", text_of(tn), NULL);
        suggestion s = suggest_begin(text_of(tn));
        for (int i = 0; i < N_SIGNAL_TYPES; i++) suggest_try(&s, signal_types[i].name);
        suggest_end(r, &s, "the types are constant, step, ramp, sine, pulse, table, sum, product");
        return st;
    }
    const char *keys[10] = {"type", "offset", "start_s"};
    int nk = 3;
    for (int i = 0; signal_types[t].keys[i]; i++) keys[nk++] = signal_types[t].keys[i];
    keys[nk] = NULL;
    char what[48];
    snprintf(what, sizeof what, "a %s signal", type);
    if ((st = check_keys(r, n, field, keys, what)) != PT_OK) return st;

    pt_signal_def def = pt_signal_def_default(signal_types[t].kind);
    struct {
        const char *key;
        double *target;
    } nums[] = {{"offset", &def.offset},       {"start_s", &def.start_s},     {"value", &def.offset},
                {"height", &def.height},       {"duration_s", &def.duration_s}, {"amplitude", &def.amplitude},
                {"freq_hz", &def.freq_hz},     {"phase_rad", &def.phase_rad}, {"width_pct", &def.width_pct},
                {"period_s", &def.period_s}};
    for (size_t i = 0; i < sizeof nums / sizeof nums[0]; i++)
        if ((st = number_key(r, n, field, nums[i].key, nums[i].target, NULL)) != PT_OK) return st;
    yaml_node_t *value_key = NULL;
    if (find_value(r, n, "value", &value_key) && find_value(r, n, "offset", NULL)) {
        snprintf(path, sizeof path, "%s.value", field);
        return fail(r, value_key, PT_ERR_INVALID_ARG, path, "a constant's value is its offset: give one of them", NULL,
                    "value or offset");
    }
    double *block = NULL;
    if (signal_types[t].kind == PT_SIGNAL_TABLE) {
        yaml_node_t *pk = NULL, *fk = NULL;
        yaml_node_t *pv = find_value(r, n, "points", &pk), *fv = find_value(r, n, "file", &fk);
        if (pv && fv) {
            snprintf(path, sizeof path, "%s.file", field);
            return fail(r, fk, PT_ERR_INVALID_ARG, path, "a table takes points or a file, not both", NULL, "points or file");
        }
        if (!pv && !fv) {
            snprintf(path, sizeof path, "%s.points", field);
            st = fail(r, kn, PT_ERR_MISSING, path, "a table signal needs points or a file", NULL, NULL);
            set_hint(r, "add 'points: [[t0, y0], [t1, y1], ...]' or 'file: NAME.csv'");
            return st;
        }
        if (pv) {
            snprintf(path, sizeof path, "%s.points", field);
            if ((st = expect_list(r, pv, path, "a list of [t, y] rows")) != PT_OK) return st;
            int count = list_len(pv);
            block = pt_malloc((size_t)(count > 0 ? count : 1) * 2 * sizeof *block);
            if (!block) return no_memory(r);
            int rows = 0;
            st = read_points(r, pv, path, 2, count > 2 ? count : 2, block, block + count, &rows, 0);
            def.table_t_s = block;
            def.table_y = block + count;
            def.n_points = rows;
        } else {
            snprintf(path, sizeof path, "%s.file", field);
            st = read_table_file(r, fv, path, &def, &block);
        }
        yaml_node_t *ev = find_value(r, n, "extrapolation", NULL);
        if (st == PT_OK && ev) {
            snprintf(path, sizeof path, "%s.extrapolation", field);
            char word[16];
            st = text_at(r, ev, path, word, sizeof word, "hold|linear|periodic");
            if (st == PT_OK || st == PT_ERR_SIZE) {
                if (st == PT_OK && strcmp(word, "hold") == 0)
                    def.extrapolation = PT_EXTRAP_HOLD;
                else if (st == PT_OK && strcmp(word, "linear") == 0)
                    def.extrapolation = PT_EXTRAP_LINEAR;
                else if (st == PT_OK && strcmp(word, "periodic") == 0)
                    def.extrapolation = PT_EXTRAP_PERIODIC;
                else
                    st = fail(r, ev, PT_ERR_INVALID_ARG, path, "unknown extrapolation", text_of(ev), "hold|linear|periodic");
            }
        }
    }
    if (signal_types[t].kind == PT_SIGNAL_SUM || signal_types[t].kind == PT_SIGNAL_PRODUCT) {
        yaml_node_t *tv = find_value(r, n, "terms", NULL);
        snprintf(path, sizeof path, "%s.terms", field);
        if (!tv) {
            st = fail(r, kn, PT_ERR_MISSING, path, "a sum or product needs its terms", NULL, NULL);
            set_hint(r, "add 'terms: [SIGNAL, ...]' naming signals defined above");
            return st;
        }
        if ((st = expect_list(r, tv, path, "a list of signal names")) != PT_OK) return st;
        int count = list_len(tv);
        if (count < 1 || count > PT_SIGNAL_MAX_TERMS) {
            st = fail(r, tv, PT_ERR_SIZE, path, count < 1 ? "no terms" : "too many terms", NULL, "1 to 8 signal names");
            if (r->diag) {
                r->diag->has_got = 1;
                r->diag->got_value = count;
            }
            return st;
        }
        for (int i = 0; i < count; i++) {
            yaml_node_t *item = list_item(r, tv, i);
            char ipath[FIELD_LEN + 8];
            snprintf(ipath, sizeof ipath, "%s[%d]", path, i);
            char term[NAME_LEN];
            if ((st = text_at(r, item, ipath, term, sizeof term, "a signal name")) != PT_OK) return st;
            int idx = find_signal(r->doc, term);
            if (idx >= 0) {
                def.terms[i] = idx;
                continue;
            }
            /* a signal further down, or none at all */
            if (find_value(r, signals, term, NULL)) {
                st = fail(r, item, PT_ERR_INVALID_ARG, ipath, "names a signal defined below this one", term,
                          "a signal defined above");
                set_hint(r, "terms name signals defined earlier in 'signals': move it up");
                return st;
            }
            st = fail(r, item, PT_ERR_UNKNOWN_KEY, ipath, "unknown signal", term, NULL);
            suggest_name(r, term, strlen(term), 1, "terms name signals defined above in 'signals'");
            return st;
        }
        def.n_terms = count;
    }
    if (st == PT_OK) {
        int index;
        def.name = name;
        st = add_signal(r, &def, name, &index);
        if (st != PT_OK) st = locate_core(r, st, n, kn, "signals", name);
    }
    pt_free(block);
    return st;
}

/* ---- elements -------------------------------------------------------------------------- */

typedef enum ekey_type {
    EK_NUM,      /* a number into a double member */
    EK_TABLE,    /* [[speed, value], ...] into table_speed / table_value */
    EK_TABLE1,   /* a number: the one-row table [[0, value]] */
    EK_INPUT,    /* a signal name or a number (a constant signal) into signal */
    EK_BOOL,     /* true / false into an int member */
    EK_LOCAL,    /* a number read by read_element itself (the planetary's teeth) */
    EK_CONVERTER /* [[speed_ratio, K, TR], ...] into table_speed / table_value / table_torque_ratio */
} ekey_type;

typedef struct ekey {
    unsigned kinds; /* bit (1 << kind) of each kind that takes the key */
    int domain;     /* PT_MECH_ROTATIONAL, PT_MECH_TRANSLATIONAL, or -1 for both */
    const char *key;
    ekey_type type;
    size_t offset; /* of the member in pt_mech_element_def */
    int required;
} ekey;

#define KB(k) (1u << (k))
#define OFF(m) offsetof(pt_mech_element_def, m)
#define ROT PT_MECH_ROTATIONAL
#define TRA PT_MECH_TRANSLATIONAL
#define K_COULOMB (KB(PT_MECH_CLUTCH) | KB(PT_MECH_BRAKE) | KB(PT_MECH_ONE_WAY_CLUTCH))
#define K_SPRING (KB(PT_MECH_SPRING) | KB(PT_MECH_SPRING_DAMPER) | KB(PT_MECH_ELASTO_BACKLASH))
#define K_DAMPER (KB(PT_MECH_DAMPER) | KB(PT_MECH_SPRING_DAMPER) | KB(PT_MECH_ELASTO_BACKLASH))
#define K_BEARING KB(PT_MECH_BEARING_FRICTION)
#define K_SOURCE (KB(PT_MECH_TORQUE_SOURCE) | KB(PT_MECH_SPEED_SOURCE))

static const ekey ekeys[] = {
    {KB(PT_MECH_INERTIA), -1, "inertia_kgm2", EK_NUM, OFF(inertia_kgm2), 1},
    {KB(PT_MECH_MASS), -1, "mass_kg", EK_NUM, OFF(mass_kg), 1},
    {KB(PT_MECH_MASS), -1, "s_min_m", EK_NUM, OFF(s_min_m), 0},
    {KB(PT_MECH_MASS), -1, "s_max_m", EK_NUM, OFF(s_max_m), 0},
    {K_SPRING, ROT, "stiffness_nm_per_rad", EK_NUM, OFF(stiffness), 1},
    {K_SPRING, TRA, "stiffness_n_per_m", EK_NUM, OFF(stiffness), 1},
    {K_DAMPER, ROT, "damping_nms_per_rad", EK_NUM, OFF(damping), 1},
    {K_DAMPER, TRA, "damping_ns_per_m", EK_NUM, OFF(damping), 1},
    {KB(PT_MECH_ELASTO_BACKLASH), ROT, "backlash_rad", EK_NUM, OFF(backlash), 1},
    {KB(PT_MECH_ELASTO_BACKLASH), TRA, "backlash_m", EK_NUM, OFF(backlash), 1},
    {K_COULOMB, -1, "fn_max_n", EK_NUM, OFF(fn_max_n), 1},
    {K_COULOMB, ROT, "cgeo_m", EK_NUM, OFF(cgeo), 0},
    {K_COULOMB, TRA, "cgeo", EK_NUM, OFF(cgeo), 0},
    {K_COULOMB | K_BEARING, -1, "peak", EK_NUM, OFF(peak), 0},
    {K_COULOMB, -1, "mu", EK_TABLE1, 0, 0},
    {K_COULOMB, -1, "mu_table", EK_TABLE, 0, 0},
    {K_COULOMB, -1, "input", EK_INPUT, OFF(signal), 0},
    {K_BEARING, ROT, "tau_nm", EK_TABLE1, 0, 0},
    {K_BEARING, ROT, "tau_table_nm", EK_TABLE, 0, 0},
    {K_BEARING, TRA, "f_n", EK_TABLE1, 0, 0},
    {K_BEARING, TRA, "f_table_n", EK_TABLE, 0, 0},
    {K_BEARING, TRA, "f_coulomb_n", EK_NUM, OFF(f_coulomb), 0},
    {K_BEARING, TRA, "f_stribeck_n", EK_NUM, OFF(f_stribeck), 0},
    {K_BEARING, TRA, "fexp_s_per_m", EK_NUM, OFF(fexp), 0},
    {K_BEARING, TRA, "f_prop_ns_per_m", EK_NUM, OFF(f_prop), 0},
    {KB(PT_MECH_IDEAL_GEAR) | KB(PT_MECH_LOSSY_GEAR), -1, "ratio", EK_NUM, OFF(ratio), 1},
    {KB(PT_MECH_LOSSY_GEAR), -1, "eta1", EK_NUM, OFF(eta1), 0},
    {KB(PT_MECH_LOSSY_GEAR), -1, "eta2", EK_NUM, OFF(eta2), 0},
    {KB(PT_MECH_LOSSY_GEAR), -1, "tau_bf1_nm", EK_NUM, OFF(tau_bf1_nm), 0},
    {KB(PT_MECH_LOSSY_GEAR), -1, "tau_bf2_nm", EK_NUM, OFF(tau_bf2_nm), 0},
    {KB(PT_MECH_PLANETARY), -1, "ratio", EK_NUM, OFF(ratio), 0},
    {KB(PT_MECH_PLANETARY), -1, "ring_teeth", EK_LOCAL, 0, 0},
    {KB(PT_MECH_PLANETARY), -1, "sun_teeth", EK_LOCAL, 0, 0},
    {KB(PT_MECH_ROLLING_WHEEL), -1, "radius_m", EK_NUM, OFF(radius_m), 1},
    {K_SOURCE, -1, "input", EK_INPUT, OFF(signal), 1},
    {KB(PT_MECH_TORQUE_SOURCE), -1, "speed_table", EK_TABLE, 0, 0},
    {KB(PT_MECH_QUADRATIC_LOAD), ROT, "tau_nominal_nm", EK_NUM, OFF(tau_nominal), 1},
    {KB(PT_MECH_QUADRATIC_LOAD), TRA, "f_nominal_n", EK_NUM, OFF(tau_nominal), 1},
    {KB(PT_MECH_QUADRATIC_LOAD), ROT, "w_nominal_radps", EK_NUM, OFF(w_nominal), 1},
    {KB(PT_MECH_QUADRATIC_LOAD), TRA, "v_nominal_mps", EK_NUM, OFF(w_nominal), 1},
    {KB(PT_MECH_QUADRATIC_LOAD), -1, "odd", EK_BOOL, OFF(odd_law), 0},
    {KB(PT_MECH_FIXED), ROT, "phi_rad", EK_NUM, OFF(fixed_position), 0},
    {KB(PT_MECH_FIXED), TRA, "s_m", EK_NUM, OFF(fixed_position), 0},
    {KB(PT_MECH_TORQUE_CONVERTER), -1, "characteristic", EK_CONVERTER, 0, 1},
};
#define N_EKEYS ((int)(sizeof ekeys / sizeof ekeys[0]))

static int ekey_applies(const ekey *k, pt_mech_kind kind, pt_mech_domain domain)
{
    return (k->kinds & KB(kind)) && (k->domain < 0 || k->domain == (int)domain);
}

static int find_element(const pt_mech_doc *d, const char *name, size_t len)
{
    for (int i = 0; i < d->n_elements; i++)
        if (strlen(d->elements[i].name) == len && strncmp(d->elements[i].name, name, len) == 0) return i;
    return -1;
}

/* members into the def through memcpy at the table's offsets (no pointer casts) */
static void put_double(pt_mech_element_def *def, size_t offset, double v) { memcpy((char *)def + offset, &v, sizeof v); }
static void put_int(pt_mech_element_def *def, size_t offset, int v) { memcpy((char *)def + offset, &v, sizeof v); }

/* an element's input: a signal name, or a number that becomes the constant signal NAME.input */
static pt_status read_input(reader *r, const yaml_node_t *v, const char *path, const char *element, int *signal)
{
    double x;
    if (v->type == YAML_SCALAR_NODE && v->data.scalar.style == YAML_PLAIN_SCALAR_STYLE && !pti_yaml_is_null(v) &&
        pti_yaml_number(r->source, v, path, &x, NULL) == PT_OK) {
        pt_signal_def def = pt_signal_def_default(PT_SIGNAL_CONSTANT);
        def.offset = x;
        char name[NAME_LEN + 8];
        snprintf(name, sizeof name, "%s.input", element);
        if (strlen(name) < NAME_LEN) def.name = name; /* the core's names are shorter than 64 */
        pt_status st = add_signal(r, &def, name, signal);
        return st == PT_OK || st == PT_ERR_NO_MEMORY ? st : relocate(r, st, v, path);
    }
    char name[NAME_LEN];
    pt_status st = text_at(r, v, path, name, sizeof name, "a signal name or a number");
    if (st != PT_OK) return st;
    *signal = find_signal(r->doc, name);
    if (*signal >= 0) return PT_OK;
    st = fail(r, v, PT_ERR_UNKNOWN_KEY, path, "unknown signal", name, NULL);
    suggest_name(r, name, strlen(name), 1, "an input is a signal of 'signals' or a number");
    return st;
}

static pt_status read_bool(const reader *r, const yaml_node_t *v, const char *path, int *out)
{
    if (v->type == YAML_SCALAR_NODE && v->data.scalar.style == YAML_PLAIN_SCALAR_STYLE) {
        const char *s = text_of(v);
        if (strcmp(s, "true") == 0 || strcmp(s, "True") == 0 || strcmp(s, "TRUE") == 0) {
            *out = 1;
            return PT_OK;
        }
        if (strcmp(s, "false") == 0 || strcmp(s, "False") == 0 || strcmp(s, "FALSE") == 0) {
            *out = 0;
            return PT_OK;
        }
    }
    return fail(r, v, PT_ERR_TYPE, path, "expected true or false", got_of(v), "true|false");
}

/* the type names of the file, for suggestions: every (kind, domain) the core names */
static void suggest_types(const reader *r, const char *word)
{
    suggestion s = suggest_begin(word);
    for (int k = 0; k < PT_MECH_KIND_COUNT_; k++) {
        for (int d = 0; d < 2; d++) {
            const char *name = pt_mech_kind_name((pt_mech_kind)k, (pt_mech_domain)d);
            pt_mech_kind kk;
            pt_mech_domain dd;
            if (name && pt_mech_kind_from_name(name, &kk, &dd) == PT_OK) suggest_try(&s, name);
        }
    }
    suggest_end(r, &s, "docs/mechanics.md lists the element types");
}

static pt_status read_element(reader *r, const yaml_node_t *kn, const yaml_node_t *n)
{
    pt_mech_doc *d = r->doc;
    char name[NAME_LEN];
    pt_status st = name_at(r, kn, "elements", name);
    if (st != PT_OK) return st;
    char field[FIELD_LEN], path[FIELD_LEN + 32];
    snprintf(field, sizeof field, "elements.%s", name);
    if ((st = expect_mapping(r, n, field, "{type: ..., ...}")) != PT_OK) return st;
    snprintf(path, sizeof path, "%s.type", field);
    yaml_node_t *tn = find_value(r, n, "type", NULL);
    if (!tn) {
        st = fail(r, kn, PT_ERR_MISSING, path, "an element needs a type", NULL, NULL);
        set_hint(r, "add 'type: inertia' (or another element type)");
        return st;
    }
    char type[48];
    st = text_at(r, tn, path, type, sizeof type, "an element type");
    pt_mech_kind kind = PT_MECH_INERTIA;
    pt_mech_domain domain = PT_MECH_ROTATIONAL;
    if (st == PT_ERR_SIZE || (st == PT_OK && pt_mech_kind_from_name(type, &kind, &domain) != PT_OK)) {
        st = fail(r, tn, PT_ERR_UNKNOWN_KEY, path, "unknown element type", text_of(tn), NULL);
        suggest_types(r, text_of(tn));
        return st;
    }
    if (st != PT_OK) return st;

    /* the keys this type takes */
    const char *allowed[24];
    int na = 0;
    allowed[na++] = "type";
    for (int i = 0; i < N_EKEYS; i++) {
        if (!ekey_applies(&ekeys[i], kind, domain)) continue;
        int dup = 0;
        for (int j = 0; j < na; j++) dup |= strcmp(allowed[j], ekeys[i].key) == 0;
        if (!dup && na < 23) allowed[na++] = ekeys[i].key;
    }
    allowed[na] = NULL;
    char what[80];
    snprintf(what, sizeof what, "type %s", type);
    if ((st = check_keys(r, n, field, allowed, what)) != PT_OK) return st;

    pt_mech_element_def def = pt_mech_element_def_default(kind);
    def.domain = domain;
    def.name = name;
    const yaml_node_t *given[N_EKEYS] = {0};
    double teeth[2] = {0.0, 0.0};
    for (int i = 0; i < N_EKEYS; i++) {
        const ekey *k = &ekeys[i];
        if (!ekey_applies(k, kind, domain)) continue;
        yaml_node_t *key_node = NULL;
        yaml_node_t *v = find_value(r, n, k->key, &key_node);
        snprintf(path, sizeof path, "%s.%s", field, k->key);
        if (!v) {
            if (!k->required) continue;
            st = fail(r, kn, PT_ERR_MISSING, path, "required key missing", NULL, NULL);
            if (r->diag) {
                char hint[PT_DIAG_TEXT_MAX];
                snprintf(hint, sizeof hint, "add '%s: VALUE' to element '%s'", k->key, name);
                set_hint(r, hint);
            }
            return st;
        }
        given[i] = v;
        switch (k->type) {
        case EK_NUM: {
            double x;
            if ((st = pti_yaml_number(r->source, v, path, &x, r->diag)) != PT_OK) return st;
            put_double(&def, k->offset, x);
            break;
        }
        case EK_LOCAL: {
            double x;
            if ((st = pti_yaml_number(r->source, v, path, &x, r->diag)) != PT_OK) return st;
            if (!(x > 0.0)) {
                st = fail(r, v, PT_ERR_OUT_OF_RANGE, path, "a number of teeth must be positive", NULL, "> 0");
                if (r->diag) {
                    r->diag->has_got = 1;
                    r->diag->got_value = x;
                }
                return st;
            }
            teeth[strcmp(k->key, "ring_teeth") == 0 ? 0 : 1] = x;
            break;
        }
        case EK_TABLE1: {
            double x;
            if ((st = pti_yaml_number(r->source, v, path, &x, r->diag)) != PT_OK) return st;
            def.n_table = 1;
            def.table_speed[0] = 0.0;
            def.table_value[0] = x;
            break;
        }
        case EK_TABLE:
            st = read_points(r, v, path, 1, PT_MECH_MAX_TABLE, def.table_speed, def.table_value, &def.n_table, 1);
            if (st != PT_OK) return st;
            break;
        case EK_CONVERTER:
            if ((st = read_converter_rows(r, v, path, &def)) != PT_OK) return st;
            break;
        case EK_INPUT: {
            int sig = -1;
            if ((st = read_input(r, v, path, name, &sig)) != PT_OK) return st;
            put_int(&def, k->offset, sig);
            break;
        }
        case EK_BOOL: {
            int b = 0;
            if ((st = read_bool(r, v, path, &b)) != PT_OK) return st;
            put_int(&def, k->offset, b);
            break;
        }
        }
    }

    /* what the table cannot say: the forms of a law exclude each other (a table or its one-row
     * number, the Stribeck law, the planetary's ratio or its teeth), and one of them is needed */
    const char *form_id[4], *form_key[4];
    int n_forms = 0, stribeck = 0;
    for (int i = 0; i < N_EKEYS; i++) {
        if (!given[i]) continue;
        const ekey *k = &ekeys[i];
        const char *id = NULL;
        if (k->type == EK_TABLE || k->type == EK_TABLE1) id = k->key;
        if (kind == PT_MECH_BEARING_FRICTION && k->type == EK_NUM && k->offset >= OFF(f_coulomb) && k->offset <= OFF(f_prop))
            id = "stribeck", stribeck = 1;
        if (kind == PT_MECH_PLANETARY) id = k->type == EK_LOCAL ? "teeth" : "ratio";
        if (!id) continue;
        int seen = 0;
        for (int j = 0; j < n_forms; j++) seen |= strcmp(form_id[j], id) == 0;
        if (!seen && n_forms < 4) {
            form_id[n_forms] = id;
            form_key[n_forms++] = k->key;
        }
    }
    if (n_forms > 1) {
        snprintf(path, sizeof path, "%s.%s", field, form_key[1]);
        st = fail(r, find_value(r, n, form_key[1], NULL), PT_ERR_INVALID_ARG, path, "give one form of the law, not two",
                  NULL, NULL);
        if (r->diag) {
            char hint[PT_DIAG_TEXT_MAX];
            snprintf(hint, sizeof hint, "'%s' and '%s' say the same thing: keep one", form_key[0], form_key[1]);
            set_hint(r, hint);
        }
        return st;
    }
    const char *need = NULL, *or_else = NULL;
    if ((KB(kind) & K_COULOMB) && !n_forms) need = "mu", or_else = "mu_table";
    if (kind == PT_MECH_BEARING_FRICTION && !n_forms)
        need = domain == ROT ? "tau_nm" : "f_n", or_else = domain == ROT ? "tau_table_nm" : "f_table_n, or the Stribeck law";
    if (kind == PT_MECH_PLANETARY && !n_forms) need = "ratio", or_else = "ring_teeth and sun_teeth";
    if (need) {
        snprintf(path, sizeof path, "%s.%s", field, need);
        st = fail(r, kn, PT_ERR_MISSING, path, "required key missing", NULL, NULL);
        if (r->diag) {
            char hint[PT_DIAG_TEXT_MAX];
            snprintf(hint, sizeof hint, "add '%s' (or %s) to element '%s'", need, or_else, name);
            set_hint(r, hint);
        }
        return st;
    }
    if (kind == PT_MECH_PLANETARY && (teeth[0] > 0.0) != (teeth[1] > 0.0)) {
        const char *missing = teeth[0] > 0.0 ? "sun_teeth" : "ring_teeth";
        snprintf(path, sizeof path, "%s.%s", field, missing);
        return fail(r, kn, PT_ERR_MISSING, path, "ring_teeth and sun_teeth go together", NULL, NULL);
    }
    if (kind == PT_MECH_PLANETARY && teeth[0] > 0.0) def.ratio = teeth[0] / teeth[1];
    if (stribeck) def.stribeck = 1;
    if (kind == PT_MECH_MASS) {
        yaml_node_t *lo = find_value(r, n, "s_min_m", NULL), *hi = find_value(r, n, "s_max_m", NULL);
        if ((lo != NULL) != (hi != NULL)) {
            snprintf(path, sizeof path, "%s.%s", field, lo ? "s_max_m" : "s_min_m");
            return fail(r, lo ? lo : hi, PT_ERR_MISSING, path, "end stops come in pairs: give s_min_m and s_max_m", NULL, NULL);
        }
        if (lo && !(def.s_min_m < def.s_max_m)) {
            snprintf(path, sizeof path, "%s.s_max_m", field);
            st = fail(r, hi, PT_ERR_OUT_OF_RANGE, path, "the upper end stop must lie above the lower one", NULL, "> s_min_m");
            if (r->diag) {
                r->diag->has_got = 1;
                r->diag->got_value = def.s_max_m;
            }
            return st;
        }
    }

    if (!grow((void **)&d->elements, d->n_elements, &d->cap_elements, sizeof *d->elements)) return no_memory(r);
    int index;
    st = pt_mech_add_element(d->net, &def, &index, r->diag);
    if (st != PT_OK) return locate_core(r, st, n, kn, "elements", name);
    mech_element *e = &d->elements[d->n_elements++];
    snprintf(e->name, sizeof e->name, "%s", name);
    e->kind = kind;
    e->domain = domain;
    e->line = (int)kn->start_mark.line + 1;
    e->column = (int)kn->start_mark.column + 1;
    return PT_OK;
}

/* ---- connections, initial values, outputs ------------------------------------------------ */

/* the flange names the file uses, for the expected text and suggestions */
static const char *const flange_names[] = {"flange", "flange_a", "flange_b", "support", "sun",
                                           "carrier", "ring",    "flange_r", "flange_t"};
#define N_FLANGE_NAMES ((int)(sizeof flange_names / sizeof flange_names[0]))

/* "element.flange" into an element and flange index */
static pt_status read_flange(reader *r, const yaml_node_t *v, const char *path, int *element, int *flange)
{
    char text[NAME_LEN + 32];
    pt_status st = text_at(r, v, path, text, sizeof text, "element.flange");
    if (st != PT_OK) return st;
    const char *dot = strchr(text, '.');
    if (!dot) return fail(r, v, PT_ERR_INVALID_ARG, path, "expected element.flange", text, "J1.flange_a");
    *element = find_element(r->doc, text, (size_t)(dot - text));
    if (*element < 0) {
        st = fail(r, v, PT_ERR_UNKNOWN_KEY, path, "unknown element", text, NULL);
        suggest_name(r, text, (size_t)(dot - text), 0, "a connection names elements of 'elements'");
        return st;
    }
    const mech_element *e = &r->doc->elements[*element];
    if (pt_mech_flange_from_name(e->kind, dot + 1, flange) == PT_OK) return PT_OK;
    st = fail(r, v, PT_ERR_UNKNOWN_KEY, path, "unknown flange", text, NULL);
    if (r->diag) {
        char list[PT_DIAG_TEXT_MAX];
        size_t len = (size_t)snprintf(list, sizeof list, "a %s has", pt_mech_kind_name(e->kind, e->domain));
        int first = 1, f;
        suggestion sg = suggest_begin(dot + 1);
        for (int i = 0; i < N_FLANGE_NAMES && len < sizeof list; i++) {
            if (pt_mech_flange_from_name(e->kind, flange_names[i], &f) != PT_OK) continue;
            if (strcmp(flange_names[i], "flange_a") == 0 && pt_mech_flange_from_name(e->kind, "flange", &f) == PT_OK) continue;
            suggest_try(&sg, flange_names[i]);
            len += (size_t)snprintf(list + len, sizeof list - len, "%s %s", first ? "" : ",", flange_names[i]);
            first = 0;
        }
        suggest_end(r, &sg, list);
    }
    return st;
}

static pt_status read_connections(reader *r, const yaml_node_t *n)
{
    pt_status st = expect_list(r, n, "connections", "a list of [element.flange, element.flange]");
    if (st != PT_OK) return st;
    for (int i = 0; i < list_len(n); i++) {
        yaml_node_t *c = list_item(r, n, i);
        char path[FIELD_LEN];
        snprintf(path, sizeof path, "connections[%d]", i);
        if (c->type != YAML_SEQUENCE_NODE || list_len(c) != 2)
            return fail(r, c, PT_ERR_TYPE, path, "a connection is a pair of flanges",
                        c->type == YAML_SEQUENCE_NODE ? "a list of another length" : got_of(c),
                        "[element.flange, element.flange]");
        int a, fa, b, fb;
        char ipath[FIELD_LEN + 8];
        snprintf(ipath, sizeof ipath, "%s[0]", path);
        if ((st = read_flange(r, list_item(r, c, 0), ipath, &a, &fa)) != PT_OK) return st;
        snprintf(ipath, sizeof ipath, "%s[1]", path);
        if ((st = read_flange(r, list_item(r, c, 1), ipath, &b, &fb)) != PT_OK) return st;
        st = pt_mech_connect(r->doc->net, a, fa, b, fb, r->diag);
        if (st != PT_OK) {
            if (r->diag && !r->diag->got_text[0])
                pt_diag_set_got_text(r->diag, text_of(list_item(r, c, 1)));
            return relocate(r, st, c, path);
        }
    }
    return PT_OK;
}

/* quantity names of the file, by domain */
static const struct {
    const char *rot, *trans;
    pt_mech_quantity q;
} initial_names[] = {{"phi", "s", PT_MECH_Q_PHI},
                     {"w", "v", PT_MECH_Q_W},
                     {"phi_rel", "s_rel", PT_MECH_Q_PHI_REL},
                     {"w_rel", "v_rel", PT_MECH_Q_W_REL}};

static pt_status read_initial(reader *r, const yaml_node_t *n)
{
    if (pti_yaml_is_null(n)) return PT_OK;
    pt_status st = expect_mapping(r, n, "initial", "element.quantity: value");
    if (st == PT_OK) st = check_keys(r, n, "initial", NULL, "initial");
    if (st != PT_OK) return st;
    for (yaml_node_pair_t *p = n->data.mapping.pairs.start; p < n->data.mapping.pairs.top; p++) {
        yaml_node_t *kn = node_of(r, p->key), *vn = node_of(r, p->value);
        const char *key = text_of(kn);
        char path[FIELD_LEN];
        snprintf(path, sizeof path, "initial.%s", key);
        const char *dot = strchr(key, '.');
        int e = dot ? find_element(r->doc, key, (size_t)(dot - key)) : -1;
        if (!dot) return fail(r, kn, PT_ERR_INVALID_ARG, path, "expected element.quantity", key, "J1.w");
        if (e < 0) {
            st = fail(r, kn, PT_ERR_UNKNOWN_KEY, path, "unknown element", key, NULL);
            suggest_name(r, key, (size_t)(dot - key), 0, NULL);
            return st;
        }
        int trans = r->doc->elements[e].domain == PT_MECH_TRANSLATIONAL;
        int q = -1;
        for (int i = 0; i < 4 && q < 0; i++)
            if (strcmp(dot + 1, trans ? initial_names[i].trans : initial_names[i].rot) == 0) q = i;
        if (q < 0) {
            st = fail(r, kn, PT_ERR_UNKNOWN_KEY, path, "unknown initial quantity", dot + 1,
                      trans ? "s, v, s_rel or v_rel" : "phi, w, phi_rel or w_rel");
            suggestion sg = suggest_begin(dot + 1);
            for (int i = 0; i < 4; i++) suggest_try(&sg, trans ? initial_names[i].trans : initial_names[i].rot);
            suggest_end(r, &sg, NULL);
            return st;
        }
        double v;
        if ((st = pti_yaml_number(r->source, vn, path, &v, r->diag)) != PT_OK) return st;
        st = pt_mech_set_initial(r->doc->net, e, initial_names[q].q, v, r->diag);
        if (st != PT_OK) return relocate(r, st, kn, path);
    }
    return PT_OK;
}

/* adds an output by name; node NULL for a default output */
static pt_status add_output(reader *r, const char *name, const yaml_node_t *node, const char *path)
{
    pt_mech_doc *d = r->doc;
    for (int i = 0; i < d->n_outputs; i++)
        if (strcmp(d->output_names[i], name) == 0)
            return fail(r, node, PT_ERR_INVALID_ARG, path, "output listed twice", name, "each output once");
    if (!grow((void **)&d->outputs, d->n_outputs, &d->cap_outputs, sizeof *d->outputs)) return no_memory(r);
    if (!grow((void **)&d->output_names, d->n_outputs, &d->cap_names, sizeof *d->output_names)) return no_memory(r);
    pt_mech_output o;
    pt_status st = pt_mech_net_output(d->net, name, &o, r->diag);
    if (st != PT_OK) {
        if (st == PT_ERR_NO_MEMORY) return st;
        st = fail(r, node, st == PT_ERR_UNKNOWN_KEY ? st : PT_ERR_INVALID_ARG, path,
                  strchr(name, '.') ? "unknown output" : "expected element.quantity", name, NULL);
        const char *dot = strchr(name, '.');
        int e = dot ? find_element(d, name, (size_t)(dot - name)) : -1;
        if (e < 0) {
            suggest_name(r, name, dot ? (size_t)(dot - name) : strlen(name), 0,
                         "an output is element.quantity: J1.w, clutch1.mode");
        } else {
            static const char *const quantities[] = {"phi",  "w",    "a",           "s",             "v",     "phi_rel",
                                                     "w_rel", "s_rel", "v_rel",     "tau",           "f",     "mode",
                                                     "startForward", "startBackward", "stuck", "tau_loss"};
            suggestion sg = suggest_begin(dot + 1);
            for (size_t i = 0; i < sizeof quantities / sizeof quantities[0]; i++) {
                char full[OUT_NAME_LEN];
                pt_mech_output tmp;
                snprintf(full, sizeof full, "%s.%s", d->elements[e].name, quantities[i]);
                if (pt_mech_net_output(d->net, full, &tmp, NULL) == PT_OK) suggest_try(&sg, quantities[i]);
            }
            char otherwise[PT_DIAG_TEXT_MAX];
            snprintf(otherwise, sizeof otherwise, "not a quantity of the %s '%s'",
                     pt_mech_kind_name(d->elements[e].kind, d->elements[e].domain), d->elements[e].name);
            suggest_end(r, &sg, otherwise);
        }
        return st;
    }
    d->outputs[d->n_outputs] = o;
    snprintf(d->output_names[d->n_outputs], OUT_NAME_LEN, "%s", name);
    d->n_outputs++;
    return PT_OK;
}

static pt_status read_outputs(reader *r, const yaml_node_t *n)
{
    pt_status st = expect_list(r, n, "outputs", "a list of element.quantity names");
    if (st != PT_OK) return st;
    for (int i = 0; i < list_len(n); i++) {
        yaml_node_t *item = list_item(r, n, i);
        char path[FIELD_LEN], name[OUT_NAME_LEN];
        snprintf(path, sizeof path, "outputs[%d]", i);
        if ((st = text_at(r, item, path, name, sizeof name, "element.quantity")) != PT_OK) return st;
        if ((st = add_output(r, name, item, path)) != PT_OK) return st;
    }
    return PT_OK;
}

/* phi and w (s and v) of every body, then the mode of every element that has modes */
static pt_status default_outputs(reader *r, const yaml_node_t *root)
{
    pt_mech_doc *d = r->doc;
    for (int pass = 0; pass < 2; pass++) {
        for (int i = 0; i < d->n_elements; i++) {
            const mech_element *e = &d->elements[i];
            const char *q[2] = {NULL, NULL};
            if (pass == 0 && e->kind == PT_MECH_INERTIA) q[0] = "phi", q[1] = "w";
            if (pass == 0 && e->kind == PT_MECH_MASS) q[0] = "s", q[1] = "v";
            if (pass == 1) {
                pt_mech_output o;
                char full[OUT_NAME_LEN];
                snprintf(full, sizeof full, "%s.mode", e->name);
                int has_mode = e->kind == PT_MECH_CLUTCH || e->kind == PT_MECH_BRAKE || e->kind == PT_MECH_BEARING_FRICTION ||
                               e->kind == PT_MECH_ONE_WAY_CLUTCH || e->kind == PT_MECH_LOSSY_GEAR ||
                               e->kind == PT_MECH_ELASTO_BACKLASH || e->kind == PT_MECH_MASS;
                /* a mass has a mode only with end stops: ask the net */
                if (has_mode && (e->kind != PT_MECH_MASS || pt_mech_net_output(d->net, full, &o, NULL) == PT_OK)) q[0] = "mode";
            }
            for (int k = 0; k < 2 && q[k]; k++) {
                char full[OUT_NAME_LEN];
                snprintf(full, sizeof full, "%s.%s", e->name, q[k]);
                pt_status st = add_output(r, full, root, "outputs");
                if (st != PT_OK) return st;
            }
        }
    }
    return PT_OK;
}

/* ---- the file ---------------------------------------------------------------------------- */

static pt_status read_root(reader *r, const yaml_node_t *root)
{
    static const char *const keys[] = {"name",    "description", "simulation", "signals",
                                       "elements", "connections", "initial",    "outputs", NULL};
    pt_status st = check_keys(r, root, "", keys, "a model file");
    if (st != PT_OK) return st;
    pt_mech_doc *d = r->doc;
    yaml_node_t *v;
    if ((v = find_value(r, root, "name", NULL)) && (st = text_at(r, v, "name", d->name, sizeof d->name, "a name")) != PT_OK)
        return st;
    if ((v = find_value(r, root, "description", NULL)) && !pti_yaml_is_null(v) && !is_plain_text(v)) {
        char none[1];
        return text_at(r, v, "description", none, sizeof none, "text"); /* the reason it is not text */
    }
    if ((v = find_value(r, root, "simulation", NULL)) && (st = read_simulation(r, v)) != PT_OK) return st;
    if ((v = find_value(r, root, "signals", NULL)) && !pti_yaml_is_null(v)) {
        if ((st = expect_mapping(r, v, "signals", "name: {type: ..., ...}")) != PT_OK) return st;
        if ((st = check_keys(r, v, "signals", NULL, "signals")) != PT_OK) return st;
        for (yaml_node_pair_t *p = v->data.mapping.pairs.start; p < v->data.mapping.pairs.top; p++)
            if ((st = read_signal(r, v, node_of(r, p->key), node_of(r, p->value))) != PT_OK) return st;
    }
    yaml_node_t *ek = NULL;
    if (!(v = find_value(r, root, "elements", &ek))) {
        st = fail(r, root, PT_ERR_MISSING, "elements", "required key missing", NULL, NULL);
        set_hint(r, "add 'elements:' with the network's elements");
        return st;
    }
    d->elements_line = (int)ek->start_mark.line + 1;
    d->elements_column = (int)ek->start_mark.column + 1;
    if ((st = expect_mapping(r, v, "elements", "name: {type: ..., ...}")) != PT_OK) return st;
    if ((st = check_keys(r, v, "elements", NULL, "elements")) != PT_OK) return st;
    for (yaml_node_pair_t *p = v->data.mapping.pairs.start; p < v->data.mapping.pairs.top; p++)
        if ((st = read_element(r, node_of(r, p->key), node_of(r, p->value))) != PT_OK) return st;
    if (!(v = find_value(r, root, "connections", NULL))) {
        st = fail(r, root, PT_ERR_MISSING, "connections", "required key missing", NULL, NULL);
        set_hint(r, "add 'connections:' with a list of [element.flange, element.flange]");
        return st;
    }
    if ((st = read_connections(r, v)) != PT_OK) return st;
    if ((v = find_value(r, root, "initial", NULL)) && (st = read_initial(r, v)) != PT_OK) return st;
    if ((v = find_value(r, root, "outputs", NULL)))
        st = read_outputs(r, v);
    else
        st = default_outputs(r, root);
    return st;
}

pt_status pt_io_mech_parse(const char *data, size_t size, const char *source, const char *base_dir, pt_mech_doc **out,
                           pt_diag *diag)
{
    *out = NULL;
    pt_mech_doc *d = pt_calloc(1, sizeof *d);
    if (!d) return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    snprintf(d->file, sizeof d->file, "%s", source ? source : "<memory>");
    snprintf(d->base_dir, sizeof d->base_dir, "%s", base_dir ? base_dir : "");
    d->sim = pt_mech_sim_opts_default();
    d->sim.t_end_s = 1.0;
    pt_status st = pt_mech_net_create(&d->net, diag);
    if (st != PT_OK) {
        pt_mech_doc_destroy(d);
        return st;
    }
    reader r = {d, NULL, d->file, diag};
    yaml_document_t ydoc;
    int loaded = 0;
    st = pti_yaml_load(data, size, d->file, &ydoc, &loaded, diag);
    if (st == PT_OK) {
        r.ydoc = &ydoc;
        yaml_node_t *root = yaml_document_get_root_node(&ydoc);
        if (!root || pti_yaml_is_null(root))
            st = fail(&r, NULL, PT_ERR_PARSE, "", "empty file: no model", NULL, "a YAML mapping with elements and connections");
        else if (root->type != YAML_MAPPING_NODE)
            st = fail(&r, root, PT_ERR_TYPE, "", "the file must be a mapping", got_of(root), "elements:, connections:, ...");
        else
            st = read_root(&r, root);
    }
    if (loaded) yaml_document_delete(&ydoc);
    if (st == PT_OK && !(d->sim_given & SIM_DT_OUT)) d->sim.dt_out_s = d->sim.t_end_s / 500.0;
    if (st == PT_OK && !d->name[0]) {
        const char *slash = strrchr(d->file, '/');
        snprintf(d->name, sizeof d->name, "%s", slash ? slash + 1 : d->file);
    }
    if (st != PT_OK) {
        pt_mech_doc_destroy(d);
        return st;
    }
    *out = d;
    return PT_OK;
}

pt_status pt_io_mech_load(const char *path, pt_mech_doc **out, pt_diag *diag)
{
    *out = NULL;
    char *data, dir[PT_DIAG_FILE_MAX];
    size_t size;
    pt_status st = pti_yaml_read(path, &data, &size, dir, sizeof dir, diag);
    if (st != PT_OK) return st;
    st = pt_io_mech_parse(data, size, path, dir, out, diag);
    pt_free(data);
    return st;
}

void pt_mech_doc_destroy(pt_mech_doc *doc)
{
    if (!doc) return;
    pt_mech_net_destroy(doc->net);
    pt_free(doc->elements);
    pt_free(doc->signals);
    pt_free(doc->outputs);
    pt_free(doc->output_names);
    for (int i = 0; i < doc->n_files; i++) pt_free(doc->files[i]);
    pt_free(doc->files);
    pt_free(doc);
}

const pt_mech_net *pt_mech_doc_net(const pt_mech_doc *doc) { return doc->net; }
const char *pt_mech_doc_name(const pt_mech_doc *doc) { return doc->name; }
pt_mech_sim_opts pt_mech_doc_sim_opts(const pt_mech_doc *doc) { return doc->sim; }

int pt_mech_doc_has_sim(const pt_mech_doc *doc, const char *key)
{
    static const struct {
        const char *key;
        unsigned flag;
    } flags[] = {{"t_end_s", SIM_T_END}, {"dt_out_s", SIM_DT_OUT}, {"rel_tol", SIM_REL_TOL}, {"abs_tol", SIM_ABS_TOL},
                 {"method", SIM_METHOD}};
    for (size_t i = 0; i < sizeof flags / sizeof flags[0]; i++)
        if (strcmp(flags[i].key, key) == 0) return (doc->sim_given & flags[i].flag) != 0;
    return 0;
}

int pt_mech_doc_output_count(const pt_mech_doc *doc) { return doc->n_outputs; }
const pt_mech_output *pt_mech_doc_outputs(const pt_mech_doc *doc) { return doc->outputs; }

const char *pt_mech_doc_output_name(const pt_mech_doc *doc, int index)
{
    return index >= 0 && index < doc->n_outputs ? doc->output_names[index] : NULL;
}

int pt_mech_doc_file_count(const pt_mech_doc *doc) { return doc->n_files; }

const char *pt_mech_doc_file(const pt_mech_doc *doc, int index)
{
    return index >= 0 && index < doc->n_files ? doc->files[index] : NULL;
}

const char *pt_mech_doc_element_name(const pt_mech_doc *doc, int element)
{
    return element >= 0 && element < doc->n_elements ? doc->elements[element].name : NULL;
}

void pt_mech_doc_locate(const pt_mech_doc *doc, pt_diag *diag)
{
    /* the integrator's failures name the time, not a place in the file */
    if (!diag || diag->file[0] || diag->status == PT_ERR_NO_MEMORY || diag->status == PT_ERR_SOLVER) return;
    size_t len = strcspn(diag->field, ".[");
    int e = find_element(doc, diag->field, len);
    if (e < 0) {
        /* no element named: the elements section as a whole */
        snprintf(diag->file, sizeof diag->file, "%s", doc->file);
        diag->line = doc->elements_line ? doc->elements_line : 1;
        diag->column = doc->elements_column ? doc->elements_column : 1;
        return;
    }
    char field[PT_DIAG_FIELD_MAX];
    snprintf(field, sizeof field, "elements.%s", diag->field);
    snprintf(diag->field, sizeof diag->field, "%s", field);
    snprintf(diag->file, sizeof diag->file, "%s", doc->file);
    diag->line = doc->elements[e].line;
    diag->column = doc->elements[e].column;
}

pt_status pt_mech_doc_model(const pt_mech_doc *doc, pt_mech_model **out, pt_diag *diag)
{
    pt_diag tmp;
    pt_diag_clear(&tmp);
    pt_status st = pt_mech_model_create(doc->net, out, &tmp);
    if (st != PT_OK) {
        pt_mech_doc_locate(doc, &tmp);
        if (diag) *diag = tmp;
    }
    return st;
}

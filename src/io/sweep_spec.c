/* sweep_spec.c - the sweep spec file (docs/sweeps.md, "The spec file").
 *
 * A mapping with vehicle (the base vehicle file), parameters (key path: a list, or a range
 * {from, to, steps | step}), design (full_factorial, or {type, n, seed}), analyses (a list of
 * {type: run | perf, name, cycle, method, shift, fuel_model}), outputs (a list of names), chunk
 * (designs per transaction) and optimize ({objective, constraints: [{output, max | min}],
 * algorithm, max_evaluations, xtol_rel}). It is loaded by the vehicle reader's YAML layer
 * (pti_yaml_load: the same bounds and syntax messages) and read here into a plain struct; what
 * needs the base vehicle (the parameter keys, the outputs an analysis produces) is checked by
 * pt_sweep_base_create, at the line and column this reader records.
 */
#include "io_internal.h"
#include "vehicle_schema.h"
#include "pt/pt_alloc.h"
#include "pt/pt_consumption.h"
#include "pt/pt_sweep.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

typedef struct spec_reader {
    pt_sweep_spec *spec;
    yaml_document_t *y;
    const char *base_dir;
    pt_diag *diag;
} spec_reader;

static const char *txt(const yaml_node_t *n) { return (const char *)n->data.scalar.value; }
static yaml_node_t *node(const spec_reader *r, int id) { return yaml_document_get_node(r->y, id); }
static int line_of(const yaml_node_t *n) { return n ? (int)n->start_mark.line + 1 : 1; }
static int col_of(const yaml_node_t *n) { return n ? (int)n->start_mark.column + 1 : 1; }

static pt_status fail(const spec_reader *r, const yaml_node_t *n, pt_status st, const char *field, const char *reason,
                      const char *got, const char *expected)
{
    return pti_yaml_fail(r->spec->source, n, st, field, reason, got, expected, r->diag);
}

static int plain_text(const yaml_node_t *n)
{
    return n && n->type == YAML_SCALAR_NODE && !pti_yaml_is_null(n) && !pti_yaml_has_nul(n);
}

/* the key k (under field) must be one of names (n of them): else "unknown key" with the
 * closest name as a hint, or the list of names */
static pt_status check_key(const spec_reader *r, const yaml_node_t *k, const char *field, const char *const *names,
                           int n)
{
    char path[PT_SWEEP_NAME_MAX * 2];
    if (!plain_text(k)) return fail(r, k, PT_ERR_TYPE, field, "a key must be plain text", pti_yaml_node_kind(k), NULL);
    snprintf(path, sizeof path, "%s%s%s", field, field[0] ? "." : "", txt(k));
    int best = 99;
    const char *pick = NULL;
    for (int i = 0; i < n; i++) {
        if (strcmp(names[i], txt(k)) == 0) return PT_OK;
        int d = pt_edit_distance(txt(k), names[i]);
        if (d < best) best = d, pick = names[i];
    }
    pt_status st = fail(r, k, PT_ERR_UNKNOWN_KEY, path, "unknown key", NULL, NULL);
    if (r->diag) {
        char hint[PT_DIAG_TEXT_MAX];
        size_t len = strlen(txt(k));
        if (pick && best <= (len <= 4 ? 1 : len <= 8 ? 2 : 3)) {
            snprintf(hint, sizeof hint, "did you mean '%s'?", pick);
        } else {
            size_t at = (size_t)snprintf(hint, sizeof hint, "the keys here are");
            for (int i = 0; i < n && at < sizeof hint; i++)
                at += (size_t)snprintf(hint + at, sizeof hint - at, "%s %s", i ? "," : "", names[i]);
        }
        pt_diag_set_hint(r->diag, hint);
    }
    return st;
}

static pt_status want_kind(const spec_reader *r, const yaml_node_t *n, yaml_node_type_t type, const char *field,
                           const char *expected)
{
    if (n->type == type && !(type == YAML_SCALAR_NODE && pti_yaml_is_null(n))) return PT_OK;
    const char *got = plain_text(n) ? txt(n) : pti_yaml_node_kind(n);
    const char *reason = type == YAML_MAPPING_NODE ? "expected a mapping"
                         : type == YAML_SEQUENCE_NODE ? "expected a list"
                                                      : "expected a value";
    return fail(r, n, pti_yaml_is_null(n) ? PT_ERR_MISSING : PT_ERR_TYPE, field, reason, got, expected);
}

static pt_status text_into(const spec_reader *r, const yaml_node_t *n, const char *field, char *buf, size_t cap)
{
    if (!plain_text(n)) return fail(r, n, PT_ERR_TYPE, field, "expected text", pti_yaml_node_kind(n), "a name");
    if (strlen(txt(n)) >= cap) return fail(r, n, PT_ERR_SIZE, field, "text too long", NULL, NULL);
    snprintf(buf, cap, "%s", txt(n));
    return PT_OK;
}

static pt_status whole_number(const spec_reader *r, const yaml_node_t *n, const char *field, double lo, double hi,
                              int *out)
{
    double v;
    pt_status st = pti_yaml_number(r->spec->source, n, field, &v, r->diag);
    if (st != PT_OK) return st;
    if (v != floor(v) || v < lo || v > hi) {
        char expected[64];
        snprintf(expected, sizeof expected, "a whole number from %.0f to %.0f", lo, hi);
        st = fail(r, n, PT_ERR_OUT_OF_RANGE, field, "out of range", txt(n), NULL);
        if (r->diag) {
            pt_diag_set_hint(r->diag, expected);
        }
        return st;
    }
    *out = (int)v;
    return PT_OK;
}

/* one of the names "a|b|c" (index into *out) */
static pt_status choice(const spec_reader *r, const yaml_node_t *n, const char *field, const char *names, int *out)
{
    if (!plain_text(n)) return fail(r, n, PT_ERR_TYPE, field, "expected one of the names", pti_yaml_node_kind(n), names);
    int idx = 0;
    size_t sl = strlen(txt(n));
    for (const char *p = names; *p; idx++) {
        const char *bar = strchr(p, '|');
        size_t len = bar ? (size_t)(bar - p) : strlen(p);
        if (len == sl && strncmp(p, txt(n), len) == 0) {
            *out = idx;
            return PT_OK;
        }
        if (!bar) break;
        p = bar + 1;
    }
    return fail(r, n, PT_ERR_INVALID_ARG, field, "unknown choice", txt(n), names);
}

/* ---- sections ---------------------------------------------------------------------------- */

static pt_status read_param(const spec_reader *r, const yaml_node_t *k, const yaml_node_t *v, pt_sweep_param *p)
{
    if (!plain_text(k)) return fail(r, k, PT_ERR_TYPE, "parameters", "a key must be plain text", pti_yaml_node_kind(k), NULL);
    char field[PT_SWEEP_NAME_MAX + 16];
    snprintf(field, sizeof field, "parameters.%s", txt(k));
    if (strlen(txt(k)) >= sizeof p->path) return fail(r, k, PT_ERR_SIZE, field, "key path too long", NULL, NULL);
    snprintf(p->path, sizeof p->path, "%s", txt(k));
    p->line = line_of(k);
    p->column = col_of(k);
    pt_status st = PT_OK;
    const key_spec *ks = NULL; /* a key of named choices takes a list of its names */
    for (int i = 0; i < pti_vehicle_key_count && !ks; i++)
        if (pti_vehicle_keys[i].type == KT_ENUM && strcmp(pti_vehicle_keys[i].path, p->path) == 0) ks = &pti_vehicle_keys[i];
    if (ks && v->type != YAML_SEQUENCE_NODE)
        return fail(r, v, PT_ERR_TYPE, field, "a key of named choices takes a list of names", plain_text(v) ? txt(v) : pti_yaml_node_kind(v),
                    ks->enum_names);
    if (v->type == YAML_SEQUENCE_NODE) {
        int n = (int)(v->data.sequence.items.top - v->data.sequence.items.start);
        if (n == 0) return fail(r, v, PT_ERR_SIZE, field, "empty list", NULL, "at least one value");
        if (n > PT_SWEEP_MAX_VALUES) return fail(r, v, PT_ERR_SIZE, field, "too many values", NULL, "at most 64");
        p->named = ks != NULL;
        for (int i = 0; i < n && st == PT_OK; i++) {
            const yaml_node_t *item = node(r, v->data.sequence.items.start[i]);
            if (!ks) {
                st = pti_yaml_number(r->spec->source, item, field, &p->values[i], r->diag);
                continue;
            }
            int idx = 0;
            st = choice(r, item, field, ks->enum_names, &idx);
            if (st == PT_OK) {
                p->values[i] = idx;
                snprintf(p->names[i], sizeof p->names[i], "%s", txt(item));
            }
        }
        p->n_values = n;
        p->from = p->values[0];
        p->to = p->values[n - 1];
        return st;
    }
    if (v->type != YAML_MAPPING_NODE)
        return fail(r, v, PT_ERR_TYPE, field, "expected a list of values or a range", plain_text(v) ? txt(v) : pti_yaml_node_kind(v),
                    "[a, b, ...] or {from: a, to: b, steps: n}");
    static const char *const keys[] = {"from", "to", "steps", "step"};
    const yaml_node_t *from = NULL, *to = NULL, *steps = NULL, *step = NULL;
    for (yaml_node_pair_t *q = v->data.mapping.pairs.start; q < v->data.mapping.pairs.top && st == PT_OK; q++) {
        yaml_node_t *qk = node(r, q->key), *qv = node(r, q->value);
        st = check_key(r, qk, field, keys, 4);
        if (st != PT_OK) return st;
        const yaml_node_t **slot = strcmp(txt(qk), "from") == 0 ? &from : strcmp(txt(qk), "to") == 0 ? &to
                                 : strcmp(txt(qk), "steps") == 0 ? &steps : &step;
        if (*slot) return fail(r, qk, PT_ERR_PARSE, field, "duplicate key", txt(qk), "each key once");
        *slot = qv;
    }
    if (!from || !to) return fail(r, v, PT_ERR_MISSING, field, from ? "a range needs to:" : "a range needs from:", NULL, "{from: a, to: b}");
    if (steps && step) return fail(r, step, PT_ERR_INVALID_ARG, field, "give steps or step, not both", NULL, NULL);
    if ((st = pti_yaml_number(r->spec->source, from, field, &p->from, r->diag)) != PT_OK) return st;
    if ((st = pti_yaml_number(r->spec->source, to, field, &p->to, r->diag)) != PT_OK) return st;
    if (steps) {
        int n = 0;
        double nv;
        if ((st = pti_yaml_number(r->spec->source, steps, field, &nv, r->diag)) != PT_OK) return st;
        if (nv != floor(nv) || nv < 1.0)
            return fail(r, steps, PT_ERR_SIZE, field, "empty range", txt(steps), "steps: a whole number >= 1");
        if (nv > PT_SWEEP_MAX_VALUES) return fail(r, steps, PT_ERR_SIZE, field, "too many steps", txt(steps), "at most 64");
        n = (int)nv;
        if (n == 1 && p->from != p->to)
            return fail(r, steps, PT_ERR_SIZE, field, "one step cannot span a range", txt(steps), "steps >= 2, or from = to");
        for (int i = 0; i < n; i++) p->values[i] = n == 1 ? p->from : p->from + (p->to - p->from) * i / (n - 1);
        p->n_values = n;
        return PT_OK;
    }
    if (step) {
        double d;
        if ((st = pti_yaml_number(r->spec->source, step, field, &d, r->diag)) != PT_OK) return st;
        if (!(d != 0.0) || (p->to - p->from) / d < 0.0)
            return fail(r, step, PT_ERR_SIZE, field, "empty range: the step does not lead from 'from' to 'to'", txt(step),
                        "a step with the sign of to - from");
        /* values from, from + step, ... up to to (a last value within 1e-9 steps of to counts) */
        double span = (p->to - p->from) / d;
        if (span > PT_SWEEP_MAX_VALUES - 1 + 1e-9) return fail(r, step, PT_ERR_SIZE, field, "too many steps", txt(step), "at most 64 values");
        int n = (int)floor(span + 1e-9) + 1;
        for (int i = 0; i < n; i++) p->values[i] = p->from + d * i;
        p->n_values = n;
        return PT_OK;
    }
    if (!(p->from < p->to))
        return fail(r, v, PT_ERR_SIZE, field, "empty range", NULL, "from < to (or give steps)");
    p->continuous = 1;
    return PT_OK;
}

static pt_status read_params(const spec_reader *r, const yaml_node_t *v)
{
    pt_status st = want_kind(r, v, YAML_MAPPING_NODE, "parameters", "key.path: [values] or {from, to, steps}");
    if (st != PT_OK) return st;
    pt_sweep_spec *s = r->spec;
    for (yaml_node_pair_t *q = v->data.mapping.pairs.start; q < v->data.mapping.pairs.top && st == PT_OK; q++) {
        if (s->n_params == PT_SWEEP_MAX_PARAMS)
            return fail(r, node(r, q->key), PT_ERR_SIZE, "parameters", "too many parameters", NULL, "at most 16");
        pt_sweep_param *p = &s->params[s->n_params];
        st = read_param(r, node(r, q->key), node(r, q->value), p);
        for (int i = 0; st == PT_OK && i < s->n_params; i++)
            if (strcmp(s->params[i].path, p->path) == 0)
                st = fail(r, node(r, q->key), PT_ERR_PARSE, "parameters", "duplicate parameter", p->path, "each key once");
        if (st == PT_OK) s->n_params++;
    }
    if (st == PT_OK && s->n_params == 0) return fail(r, v, PT_ERR_SIZE, "parameters", "no parameters", NULL, "at least one");
    return st;
}

static pt_status read_design(const spec_reader *r, const yaml_node_t *v)
{
    static const char *const kinds = "full_factorial|latin_hypercube|sobol";
    pt_sweep_spec *s = r->spec;
    int kind = 0;
    s->design_line = line_of(v);
    s->design_column = col_of(v);
    if (v->type == YAML_SCALAR_NODE) {
        pt_status st = choice(r, v, "design", kinds, &kind);
        s->design = (pt_sweep_design_kind)kind;
        if (st == PT_OK && s->design != PT_SWEEP_FULL_FACTORIAL)
            return fail(r, v, PT_ERR_MISSING, "design", "a sampled design needs n", NULL, "{type: ..., n: N}");
        return st;
    }
    pt_status st = want_kind(r, v, YAML_MAPPING_NODE, "design", "full_factorial or {type, n, seed}");
    static const char *const keys[] = {"type", "n", "seed"};
    const yaml_node_t *type = NULL, *n = NULL;
    for (yaml_node_pair_t *q = v->data.mapping.pairs.start; q < v->data.mapping.pairs.top && st == PT_OK; q++) {
        yaml_node_t *qk = node(r, q->key), *qv = node(r, q->value);
        if ((st = check_key(r, qk, "design", keys, 3)) != PT_OK) return st;
        if (strcmp(txt(qk), "type") == 0) {
            type = qv;
            st = choice(r, qv, "design.type", kinds, &kind);
        } else if (strcmp(txt(qk), "n") == 0) {
            n = qv;
            st = whole_number(r, qv, "design.n", 1, PT_SWEEP_MAX_DESIGNS, &s->n);
        } else {
            int seed = 0;
            st = whole_number(r, qv, "design.seed", 0, 2147483647.0, &seed);
            s->seed = (unsigned long)seed;
        }
    }
    if (st != PT_OK) return st;
    if (!type) return fail(r, v, PT_ERR_MISSING, "design.type", "missing", NULL, kinds);
    s->design = (pt_sweep_design_kind)kind;
    if (s->design != PT_SWEEP_FULL_FACTORIAL && !n)
        return fail(r, v, PT_ERR_MISSING, "design.n", "a sampled design needs n", NULL, "n: the number of points");
    if (s->design == PT_SWEEP_FULL_FACTORIAL && n)
        return fail(r, n, PT_ERR_INVALID_ARG, "design.n", "a full factorial design has every combination", NULL,
                    "no n");
    return PT_OK;
}

static pt_status read_analysis(const spec_reader *r, const yaml_node_t *v, int index, pt_sweep_analysis *a)
{
    char field[48];
    snprintf(field, sizeof field, "analyses[%d]", index);
    pt_status st = want_kind(r, v, YAML_MAPPING_NODE, field, "{cycle: udds} or {type: perf}");
    if (st != PT_OK) return st;
    a->line = line_of(v);
    a->column = col_of(v);
    a->method = PT_METHOD_BACKWARD;
    a->fuel_model = PT_FUEL_MODEL_MAP;
    a->shift = PT_SHIFT_DEFAULT;
    int type = 0, cycle_given = 0;
    static const char *const keys[] = {"type", "name", "cycle", "method", "shift", "fuel_model"};
    const yaml_node_t *run_only = NULL;
    for (yaml_node_pair_t *q = v->data.mapping.pairs.start; q < v->data.mapping.pairs.top && st == PT_OK; q++) {
        yaml_node_t *qk = node(r, q->key), *qv = node(r, q->value);
        if ((st = check_key(r, qk, field, keys, 6)) != PT_OK) return st;
        char sub[96];
        snprintf(sub, sizeof sub, "%s.%s", field, txt(qk));
        if (strcmp(txt(qk), "type") == 0) {
            st = choice(r, qv, sub, "run|perf", &type);
        } else if (strcmp(txt(qk), "name") == 0) {
            st = text_into(r, qv, sub, a->name, sizeof a->name);
            if (st == PT_OK && strpbrk(a->name, ". "))
                st = fail(r, qv, PT_ERR_INVALID_ARG, sub, "a name without dots or spaces", a->name, "a word such as udds_fwd");
        } else if (strcmp(txt(qk), "cycle") == 0) {
            char c[PT_DIAG_FILE_MAX];
            st = text_into(r, qv, sub, c, sizeof c);
            if (st == PT_OK) {
                if (pt_io_builtin_cycle_exists(c))
                    snprintf(a->cycle, sizeof a->cycle, "%s", c);
                else
                    pti_path_join(a->cycle, sizeof a->cycle, r->base_dir, c);
                if (!a->name[0]) {
                    const char *slash = strrchr(c, '/');
                    snprintf(a->name, sizeof a->name, "%.*s", (int)strcspn(slash ? slash + 1 : c, "."), slash ? slash + 1 : c);
                }
            }
            cycle_given = 1;
            run_only = qk;
        } else if (strcmp(txt(qk), "method") == 0) {
            st = choice(r, qv, sub, "backward|forward", &a->method);
            run_only = qk;
        } else if (strcmp(txt(qk), "fuel_model") == 0) {
            st = choice(r, qv, sub, "map|willans", &a->fuel_model);
            run_only = qk;
        } else {
            if (!plain_text(qv) || pt_shift_strategy_parse(txt(qv)) < 0)
                st = fail(r, qv, PT_ERR_INVALID_ARG, sub, "unknown shift strategy", plain_text(qv) ? txt(qv) : pti_yaml_node_kind(qv),
                          "default, speed, engine_speed, load, economy, efcc, agc");
            else
                a->shift = pt_shift_strategy_parse(txt(qv));
            run_only = qk;
        }
    }
    if (st != PT_OK) return st;
    a->kind = (pt_sweep_analysis_kind)type;
    if (a->kind == PT_SWEEP_ANALYSIS_RUN && !cycle_given)
        return fail(r, v, PT_ERR_MISSING, field, "a cycle run needs cycle:", NULL, "cycle: a built-in name or a CSV file");
    if (a->kind == PT_SWEEP_ANALYSIS_PERF && run_only)
        return fail(r, run_only, PT_ERR_INVALID_ARG, field, "a perf analysis takes no cycle options", txt(run_only), "type and name");
    if (a->kind == PT_SWEEP_ANALYSIS_PERF && !a->name[0]) snprintf(a->name, sizeof a->name, "perf");
    return PT_OK;
}

static pt_status read_analyses(const spec_reader *r, const yaml_node_t *v)
{
    pt_status st = want_kind(r, v, YAML_SEQUENCE_NODE, "analyses", "a list of {cycle: ...} or {type: perf}");
    if (st != PT_OK) return st;
    pt_sweep_spec *s = r->spec;
    int n = (int)(v->data.sequence.items.top - v->data.sequence.items.start);
    if (n == 0) return fail(r, v, PT_ERR_SIZE, "analyses", "no analyses", NULL, "at least one");
    if (n > PT_SWEEP_MAX_ANALYSES) return fail(r, v, PT_ERR_SIZE, "analyses", "too many analyses", NULL, "at most 8");
    for (int i = 0; i < n && st == PT_OK; i++) {
        yaml_node_t *item = node(r, v->data.sequence.items.start[i]);
        st = read_analysis(r, item, i, &s->analyses[i]);
        for (int j = 0; st == PT_OK && j < i; j++)
            if (strcmp(s->analyses[j].name, s->analyses[i].name) == 0)
                st = fail(r, item, PT_ERR_INVALID_ARG, "analyses", "two analyses have the same name", s->analyses[i].name,
                          "name: a different label for each");
        s->n_analyses = i + 1;
    }
    return st;
}

static pt_status read_outputs(const spec_reader *r, const yaml_node_t *v)
{
    pt_status st = want_kind(r, v, YAML_SEQUENCE_NODE, "outputs", "a list of output names");
    if (st != PT_OK) return st;
    pt_sweep_spec *s = r->spec;
    int n = (int)(v->data.sequence.items.top - v->data.sequence.items.start);
    if (n == 0) return fail(r, v, PT_ERR_SIZE, "outputs", "no outputs", NULL, "at least one");
    if (n > PT_SWEEP_MAX_OUTPUTS) return fail(r, v, PT_ERR_SIZE, "outputs", "too many outputs", NULL, "at most 32");
    for (int i = 0; i < n && st == PT_OK; i++) {
        yaml_node_t *item = node(r, v->data.sequence.items.start[i]);
        char field[32];
        snprintf(field, sizeof field, "outputs[%d]", i);
        st = text_into(r, item, field, s->outputs[i], sizeof s->outputs[i]);
        s->output_line[i] = line_of(item);
        s->output_column[i] = col_of(item);
        for (int j = 0; st == PT_OK && j < i; j++)
            if (strcmp(s->outputs[j], s->outputs[i]) == 0)
                st = fail(r, item, PT_ERR_INVALID_ARG, field, "output listed twice", s->outputs[i], "each once");
        s->n_outputs = i + 1;
    }
    return st;
}

static pt_status read_constraint(const spec_reader *r, const yaml_node_t *v, int index, pt_sweep_constraint *c)
{
    char field[64];
    snprintf(field, sizeof field, "optimize.constraints[%d]", index);
    pt_status st = want_kind(r, v, YAML_MAPPING_NODE, field, "{output: NAME, max: LIMIT} or {output: NAME, min: LIMIT}");
    if (st != PT_OK) return st;
    static const char *const keys[] = {"output", "max", "min"};
    int have_output = 0, have_limit = 0;
    c->line = line_of(v);
    c->column = col_of(v);
    for (yaml_node_pair_t *q = v->data.mapping.pairs.start; q < v->data.mapping.pairs.top && st == PT_OK; q++) {
        yaml_node_t *qk = node(r, q->key), *qv = node(r, q->value);
        if ((st = check_key(r, qk, field, keys, 3)) != PT_OK) return st;
        if (strcmp(txt(qk), "output") == 0) {
            st = text_into(r, qv, field, c->output, sizeof c->output);
            c->line = line_of(qv);
            c->column = col_of(qv);
            have_output = 1;
        } else {
            if (have_limit) return fail(r, qk, PT_ERR_INVALID_ARG, field, "give max or min, not both", NULL, "one limit per constraint");
            st = pti_yaml_number(r->spec->source, qv, field, &c->limit, r->diag);
            c->upper = strcmp(txt(qk), "max") == 0;
            have_limit = 1;
        }
    }
    if (st == PT_OK && !have_output) return fail(r, v, PT_ERR_MISSING, field, "a constraint needs output:", NULL, "output: NAME");
    if (st == PT_OK && !have_limit) return fail(r, v, PT_ERR_MISSING, field, "a constraint needs max: or min:", NULL, "max: LIMIT");
    return st;
}

static pt_status read_optimize(const spec_reader *r, const yaml_node_t *v)
{
    pt_status st = want_kind(r, v, YAML_MAPPING_NODE, "optimize", "{objective: NAME, constraints: [...]}");
    if (st != PT_OK) return st;
    pt_sweep_spec *s = r->spec;
    s->has_optimize = 1;
    static const char *const keys[] = {"objective", "constraints", "algorithm", "max_evaluations", "xtol_rel"};
    for (yaml_node_pair_t *q = v->data.mapping.pairs.start; q < v->data.mapping.pairs.top && st == PT_OK; q++) {
        yaml_node_t *qk = node(r, q->key), *qv = node(r, q->value);
        if ((st = check_key(r, qk, "optimize", keys, 5)) != PT_OK) return st;
        const char *k = txt(qk);
        if (strcmp(k, "objective") == 0) {
            st = text_into(r, qv, "optimize.objective", s->objective, sizeof s->objective);
            s->objective_line = line_of(qv);
            s->objective_column = col_of(qv);
        } else if (strcmp(k, "constraints") == 0) {
            st = want_kind(r, qv, YAML_SEQUENCE_NODE, "optimize.constraints", "a list of {output, max | min}");
            int n = st == PT_OK ? (int)(qv->data.sequence.items.top - qv->data.sequence.items.start) : 0;
            if (n > PT_SWEEP_MAX_CONSTRAINTS)
                return fail(r, qv, PT_ERR_SIZE, "optimize.constraints", "too many constraints", NULL, "at most 8");
            for (int i = 0; i < n && st == PT_OK; i++)
                st = read_constraint(r, node(r, qv->data.sequence.items.start[i]), i, &s->constraints[i]);
            s->n_constraints = n;
        } else if (strcmp(k, "algorithm") == 0) {
            int a = 0;
            st = choice(r, qv, "optimize.algorithm", "cobyla|bobyqa", &a);
            snprintf(s->algorithm, sizeof s->algorithm, "%s", a ? "bobyqa" : "cobyla");
        } else if (strcmp(k, "max_evaluations") == 0) {
            st = whole_number(r, qv, "optimize.max_evaluations", 1, 1000000, &s->max_evaluations);
        } else {
            st = pti_yaml_number(s->source, qv, "optimize.xtol_rel", &s->xtol_rel, r->diag);
            if (st == PT_OK && !(s->xtol_rel > 0.0 && s->xtol_rel < 1.0))
                st = fail(r, qv, PT_ERR_OUT_OF_RANGE, "optimize.xtol_rel", "out of range", txt(qv), "0 < xtol_rel < 1");
        }
    }
    if (st == PT_OK && !s->objective[0]) return fail(r, v, PT_ERR_MISSING, "optimize.objective", "missing", NULL, "objective: an output name");
    if (st == PT_OK && strcmp(s->algorithm, "bobyqa") == 0 && s->n_constraints > 0)
        return fail(r, v, PT_ERR_INVALID_ARG, "optimize.algorithm", "bobyqa takes no constraints", NULL, "cobyla");
    return st;
}

static pt_status read_root(const spec_reader *r, const yaml_node_t *root)
{
    static const char *const keys[] = {"vehicle", "parameters", "design", "analyses", "outputs", "chunk", "optimize", "description"};
    pt_sweep_spec *s = r->spec;
    const yaml_node_t *seen[8] = {0};
    pt_status st = PT_OK;
    for (yaml_node_pair_t *q = root->data.mapping.pairs.start; q < root->data.mapping.pairs.top && st == PT_OK; q++) {
        yaml_node_t *qk = node(r, q->key), *qv = node(r, q->value);
        if ((st = check_key(r, qk, "", keys, 8)) != PT_OK) return st;
        int which = 0;
        while (strcmp(keys[which], txt(qk)) != 0) which++;
        if (seen[which]) return fail(r, qk, PT_ERR_PARSE, txt(qk), "duplicate key", NULL, "each key once");
        seen[which] = qk;
        switch (which) {
        case 0: {
            char v[PT_DIAG_FILE_MAX];
            st = text_into(r, qv, "vehicle", v, sizeof v);
            if (st == PT_OK) pti_path_join(s->vehicle, sizeof s->vehicle, r->base_dir, v);
            s->vehicle_line = line_of(qv);
            s->vehicle_column = col_of(qv);
            break;
        }
        case 1: st = read_params(r, qv); break;
        case 2: st = read_design(r, qv); break;
        case 3: st = read_analyses(r, qv); break;
        case 4: st = read_outputs(r, qv); break;
        case 5: st = whole_number(r, qv, "chunk", 1, 1000000, &s->chunk); break;
        case 6: st = read_optimize(r, qv); break;
        default: break; /* description: free text */
        }
    }
    static const char *const required[] = {"vehicle", "parameters", "analyses", "outputs"};
    static const int required_at[] = {0, 1, 3, 4};
    for (int i = 0; st == PT_OK && i < 4; i++)
        if (!seen[required_at[i]]) st = fail(r, root, PT_ERR_MISSING, required[i], "missing", NULL, "see docs/sweeps.md");
    return st;
}

pt_status pt_sweep_spec_parse(const char *data, size_t size, const char *source, const char *base_dir,
                              pt_sweep_spec **out, pt_diag *diag)
{
    *out = NULL;
    pt_sweep_spec *s = pt_calloc(1, sizeof *s);
    if (!s) return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    snprintf(s->source, sizeof s->source, "%s", source ? source : "<memory>");
    s->design = PT_SWEEP_FULL_FACTORIAL;
    s->seed = 1;
    s->chunk = 256;
    snprintf(s->algorithm, sizeof s->algorithm, "cobyla");
    s->max_evaluations = 200;
    s->xtol_rel = 1e-6;
    s->text = pt_malloc(size + 1);
    if (!s->text) {
        pt_free(s);
        return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    }
    memcpy(s->text, data, size);
    s->text[size] = '\0';
    s->text_size = size;
    yaml_document_t ydoc;
    int loaded = 0;
    pt_status st = pti_yaml_load(data, size, s->source, &ydoc, &loaded, diag);
    if (st == PT_OK) {
        spec_reader r = {s, &ydoc, base_dir ? base_dir : "", diag};
        yaml_node_t *root = yaml_document_get_root_node(&ydoc);
        if (!root || pti_yaml_is_null(root))
            st = fail(&r, NULL, PT_ERR_PARSE, "", "empty file: no sweep", NULL, "a mapping with vehicle, parameters, analyses, outputs");
        else if (root->type != YAML_MAPPING_NODE)
            st = fail(&r, root, PT_ERR_TYPE, "", "the file must be a mapping", pti_yaml_node_kind(root),
                      "vehicle:, parameters:, analyses:, outputs:");
        else
            st = read_root(&r, root);
    }
    if (loaded) yaml_document_delete(&ydoc);
    if (st != PT_OK) {
        pt_sweep_spec_destroy(s);
        return st;
    }
    *out = s;
    return PT_OK;
}

pt_status pt_sweep_spec_load(const char *path, pt_sweep_spec **out, pt_diag *diag)
{
    *out = NULL;
    char *data, dir[PT_DIAG_FILE_MAX];
    size_t size;
    pt_status st = pti_yaml_read(path, &data, &size, dir, sizeof dir, diag);
    if (st != PT_OK) return st;
    st = pt_sweep_spec_parse(data, size, path, dir, out, diag);
    pt_free(data);
    return st;
}

void pt_sweep_spec_destroy(pt_sweep_spec *spec)
{
    if (!spec) return;
    pt_free(spec->text);
    pt_free(spec);
}

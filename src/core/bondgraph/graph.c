/* graph.c - the bond-graph builder: elements and bonds, each checked alone when added and
 * copied (names into fixed buffers). The checks of the whole graph (bonds per element, TF and
 * GY ports, causality) wait for pt_bg_model_create.
 */
#include "bg_internal.h"
#include "pt/pt_alloc.h"

#include <math.h>
#include <string.h>

static const char *const kind_names[PT_BG_KIND_COUNT_] = {"Se", "Sf", "I", "C", "R", "TF", "GY", "0", "1"};

pt_bg_element_def pt_bg_element_def_default(pt_bg_kind kind)
{
    pt_bg_element_def d;
    memset(&d, 0, sizeof d);
    d.kind = kind;
    d.parameter = 1.0;
    d.input = pt_signal_def_default(PT_SIGNAL_CONSTANT);
    d.law.kind = PT_BG_LAW_LINEAR;
    d.modulus = pt_signal_def_default(PT_SIGNAL_CONSTANT);
    return d;
}

pt_status pt_bg_kind_from_name(const char *name, pt_bg_kind *kind)
{
    int k = pti_bg_name_index(kind_names, PT_BG_KIND_COUNT_, name);
    if (k < 0) return PT_ERR_UNKNOWN_KEY;
    *kind = (pt_bg_kind)k;
    return PT_OK;
}

const char *pt_bg_kind_name(pt_bg_kind kind)
{
    return kind >= 0 && kind < PT_BG_KIND_COUNT_ ? kind_names[kind] : "?";
}

pt_status pt_bg_graph_create(pt_bg_graph **out, pt_diag *diag)
{
    if (!out) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "out", "must not be NULL", NULL);
    *out = pt_calloc(1, sizeof **out);
    return *out ? PT_OK : pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
}

void pt_bg_graph_destroy(pt_bg_graph *g)
{
    if (!g) return;
    pt_free(g->el);
    pt_free(g->from);
    pt_free(g->to);
    pt_free(g->pool);
    pt_free(g);
}

static int valid_name(const char *s)
{
    if (!s || !*s || strlen(s) >= PT_BG_NAME_MAX) return 0;
    if (!((*s >= 'A' && *s <= 'Z') || (*s >= 'a' && *s <= 'z') || *s == '_')) return 0;
    for (const char *p = s + 1; *p; p++)
        if (!((*p >= 'A' && *p <= 'Z') || (*p >= 'a' && *p <= 'z') || (*p >= '0' && *p <= '9') || *p == '_')) return 0;
    return 1;
}

int pt_bg_graph_element_count(const pt_bg_graph *g) { return g ? g->n_el : 0; }

const char *pt_bg_graph_element_name(const pt_bg_graph *g, int k) { return g->el[k].name; }
pt_bg_kind pt_bg_graph_element_kind(const pt_bg_graph *g, int k) { return g->el[k].def.kind; }

int pt_bg_graph_find(const pt_bg_graph *g, const char *name)
{
    for (int k = 0; g && name && k < g->n_el; k++)
        if (strcmp(g->el[k].name, name) == 0) return k;
    return -1;
}

static pt_status param_fail(pt_diag *diag, const pt_bg_element_def *d, const char *key, pt_status st,
                            const char *reason, const char *expected)
{
    pt_diag_fail_value(diag, st, key, reason, d->parameter, expected);
    pt_diag_prefix_field(diag, d->name);
    return st;
}

/* the file key of the parameter of a kind, for messages */
static const char *param_key(pt_bg_kind k)
{
    switch (k) {
    case PT_BG_I: return "inertia";
    case PT_BG_C: return "compliance";
    case PT_BG_R: return "resistance";
    default: return "modulus";
    }
}

static pt_status law_fail(pt_diag *diag, const pt_bg_element_def *d, pt_status st, const char *key, const char *reason,
                          double got, const char *expected)
{
    pt_diag_fail_value(diag, st, key, reason, got, expected);
    pt_diag_prefix_field(diag, d->name);
    return st;
}

/* the law of an R or C (the keys named as in the file) */
static pt_status check_law(const pt_bg_element_def *d, pt_diag *diag)
{
    const pt_bg_law *l = &d->law;
    int r = d->kind == PT_BG_R, c = d->kind == PT_BG_C;
    if (l->kind == PT_BG_LAW_LINEAR) return PT_OK;
    int fits = (r && (l->kind == PT_BG_LAW_COULOMB || l->kind == PT_BG_LAW_QUADRATIC || l->kind == PT_BG_LAW_TABLE)) ||
               (c && (l->kind == PT_BG_LAW_CUBIC || l->kind == PT_BG_LAW_TABLE));
    if (l->kind < 0 || l->kind >= PT_BG_LAW_COUNT_ || !fits) {
        pt_diag_fail(diag, PT_ERR_INVALID_ARG, "law",
                     r   ? "not a law of an R (linear, coulomb, quadratic, table)"
                     : c ? "not a law of a C (linear, cubic, table)"
                         : "only R and C elements have a law",
                     NULL);
        pt_diag_prefix_field(diag, d->name);
        if (l->kind >= 0 && l->kind < PT_BG_LAW_COUNT_) pt_diag_set_got_text(diag, pt_bg_law_name(l->kind));
        return PT_ERR_INVALID_ARG;
    }
    switch (l->kind) {
    case PT_BG_LAW_COULOMB:
        if (!isfinite(l->a) || l->a < 0.0)
            return law_fail(diag, d, PT_ERR_OUT_OF_RANGE, "friction", "must be a finite effort >= 0", l->a, ">= 0");
        if (!isfinite(l->b) || !(l->b > 0.0))
            return law_fail(diag, d, PT_ERR_OUT_OF_RANGE, "v_reg", "the regularising flow must be positive", l->b, "> 0");
        break;
    case PT_BG_LAW_QUADRATIC:
        if (!isfinite(l->a) || l->a < 0.0)
            return law_fail(diag, d, PT_ERR_OUT_OF_RANGE, "coefficient", "must be finite and >= 0", l->a, ">= 0");
        break;
    case PT_BG_LAW_CUBIC:
        if (!isfinite(l->a)) return law_fail(diag, d, PT_ERR_NOT_FINITE, "cubic", "must be finite", l->a, "finite");
        break;
    default: /* table */
        if (l->n_points < 2 || l->n_points > PT_BG_LAW_POINTS_MAX || !l->v || !l->e)
            return law_fail(diag, d, PT_ERR_SIZE, "points", "a table law has 2 to 4096 points", (double)l->n_points,
                            "2..4096");
        for (int i = 0; i < l->n_points; i++) {
            if (!isfinite(l->v[i]) || !isfinite(l->e[i])) {
                pt_diag_fail(diag, PT_ERR_NOT_FINITE, "", "must be finite", "finite");
                pt_diag_set_field_index(diag, "points", i, "");
                pt_diag_prefix_field(diag, d->name);
                return PT_ERR_NOT_FINITE;
            }
            if (i > 0 && !(l->v[i] > l->v[i - 1])) {
                pt_diag_fail_value(diag, PT_ERR_NOT_MONOTONIC, "", r ? "flows must increase from point to point"
                                                                   : "displacements must increase from point to point",
                                   l->v[i], "> the previous point's");
                pt_diag_set_field_index(diag, "points", i, "");
                pt_diag_prefix_field(diag, d->name);
                return PT_ERR_NOT_MONOTONIC;
            }
        }
    }
    return PT_OK;
}

/* a signal the element uses (a source's input, a modulus): checked; sum and product need
 * other signals, which a graph has not */
static pt_status check_signal(const pt_bg_element_def *d, const pt_signal_def *sig, const char *key, pt_diag *diag)
{
    if (sig->kind == PT_SIGNAL_SUM || sig->kind == PT_SIGNAL_PRODUCT) {
        pt_diag_fail(diag, PT_ERR_UNSUPPORTED, key,
                     "a graph's signal is constant, step, ramp, sine, pulse or table", NULL);
        pt_diag_prefix_field(diag, d->name);
        return PT_ERR_UNSUPPORTED;
    }
    return pti_signal_check(sig, 0, d->name, diag);
}

/* appends n (a, b) pairs to the pool (a then b); *off their offset. Errors: PT_ERR_NO_MEMORY. */
static pt_status pool_add(pt_bg_graph *g, const double *a, const double *b, int n, int *off, pt_diag *diag)
{
    if (g->n_pool + 2 * n > g->cap_pool) {
        int cap = g->cap_pool ? g->cap_pool : 64;
        while (cap < g->n_pool + 2 * n) cap *= 2;
        double *p = pt_realloc(g->pool, (size_t)cap * sizeof *p);
        if (!p) return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
        g->pool = p;
        g->cap_pool = cap;
    }
    *off = g->n_pool;
    memcpy(g->pool + g->n_pool, a, (size_t)n * sizeof *a);
    memcpy(g->pool + g->n_pool + n, b, (size_t)n * sizeof *b);
    g->n_pool += 2 * n;
    return PT_OK;
}

void pti_bg_repoint(pti_bg_el *e, double *pool)
{
    if (e->law_off >= 0) e->def.law.v = pool + e->law_off, e->def.law.e = pool + e->law_off + e->def.law.n_points;
    if (e->input_off >= 0)
        e->def.input.table_t_s = pool + e->input_off, e->def.input.table_y = pool + e->input_off + e->def.input.n_points;
    if (e->mod_off >= 0)
        e->def.modulus.table_t_s = pool + e->mod_off,
        e->def.modulus.table_y = pool + e->mod_off + e->def.modulus.n_points;
}

pt_status pt_bg_add_element(pt_bg_graph *g, const pt_bg_element_def *d, int *index, pt_diag *diag)
{
    if (!g || !d) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "def", "must not be NULL", NULL);
    if (d->kind < 0 || d->kind >= PT_BG_KIND_COUNT_)
        return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "kind", "unknown element kind", NULL);
    if (!valid_name(d->name)) {
        pt_diag_fail(diag, PT_ERR_INVALID_ARG, "name", "must be an identifier of at most 63 characters",
                     "[A-Za-z_][A-Za-z0-9_]*");
        if (d->name) pt_diag_set_got_text(diag, d->name);
        return PT_ERR_INVALID_ARG;
    }
    if (pt_bg_graph_find(g, d->name) >= 0) {
        pt_diag_fail(diag, PT_ERR_INVALID_ARG, d->name, "an element of this name exists", "a unique name");
        return PT_ERR_INVALID_ARG;
    }
    const char *key = param_key(d->kind);
    switch (d->kind) {
    case PT_BG_I:
    case PT_BG_C:
    case PT_BG_R:
    case PT_BG_TF:
    case PT_BG_GY:
        if (!isfinite(d->parameter)) return param_fail(diag, d, key, PT_ERR_NOT_FINITE, NULL, NULL);
        if (d->kind == PT_BG_R && d->parameter < 0.0)
            return param_fail(diag, d, key, PT_ERR_OUT_OF_RANGE, "must not be negative", ">= 0");
        if ((d->kind == PT_BG_I || d->kind == PT_BG_C) && !(d->parameter > 0.0))
            return param_fail(diag, d, key, PT_ERR_OUT_OF_RANGE, "must be positive", "> 0");
        if ((d->kind == PT_BG_TF || d->kind == PT_BG_GY) && d->parameter == 0.0)
            return param_fail(diag, d, key, PT_ERR_OUT_OF_RANGE, "must not be zero", "!= 0");
        break;
    default:
        break;
    }
    if (!isfinite(d->initial)) {
        pt_diag_fail(diag, PT_ERR_NOT_FINITE, "initial", NULL, NULL);
        pt_diag_prefix_field(diag, d->name);
        return PT_ERR_NOT_FINITE;
    }
    int is_source = d->kind == PT_BG_SE || d->kind == PT_BG_SF;
    if (d->kind == PT_BG_R || d->kind == PT_BG_C || d->law.kind != PT_BG_LAW_LINEAR) {
        pt_status st = check_law(d, diag);
        if (st != PT_OK) return st;
    }
    if (d->modulated) {
        if (d->kind != PT_BG_TF && d->kind != PT_BG_GY) {
            pt_diag_fail(diag, PT_ERR_INVALID_ARG, "modulus", "only a TF or GY is modulated", NULL);
            pt_diag_prefix_field(diag, d->name);
            return PT_ERR_INVALID_ARG;
        }
        pt_status st = check_signal(d, &d->modulus, "modulus", diag);
        if (st != PT_OK) return st;
    }
    if (is_source) {
        pt_status st = check_signal(d, &d->input, "input", diag);
        if (st != PT_OK) return st;
        if (d->input_name && !valid_name(d->input_name)) {
            pt_diag_fail(diag, PT_ERR_INVALID_ARG, "input", "must be an identifier of at most 63 characters",
                         "[A-Za-z_][A-Za-z0-9_]*");
            pt_diag_prefix_field(diag, d->name);
            pt_diag_set_got_text(diag, d->input_name);
            return PT_ERR_INVALID_ARG;
        }
    }
    if (g->n_el == g->cap_el) {
        int cap = g->cap_el ? 2 * g->cap_el : 16;
        pti_bg_el *p = pt_realloc(g->el, (size_t)cap * sizeof *p);
        if (!p) return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
        g->el = p;
        g->cap_el = cap;
    }
    int law_off = -1, input_off = -1, mod_off = -1, pool_mark = g->n_pool;
    pt_status st = PT_OK;
    if ((d->kind == PT_BG_R || d->kind == PT_BG_C) && d->law.kind == PT_BG_LAW_TABLE)
        st = pool_add(g, d->law.v, d->law.e, d->law.n_points, &law_off, diag);
    if (st == PT_OK && is_source && d->input.kind == PT_SIGNAL_TABLE)
        st = pool_add(g, d->input.table_t_s, d->input.table_y, d->input.n_points, &input_off, diag);
    if (st == PT_OK && d->modulated && d->modulus.kind == PT_SIGNAL_TABLE)
        st = pool_add(g, d->modulus.table_t_s, d->modulus.table_y, d->modulus.n_points, &mod_off, diag);
    if (st != PT_OK) {
        g->n_pool = pool_mark;
        return st;
    }
    pti_bg_el *e = &g->el[g->n_el];
    memset(e, 0, sizeof *e);
    e->def = *d;
    if (d->kind != PT_BG_R && d->kind != PT_BG_C) e->def.law = pt_bg_element_def_default(d->kind).law;
    if (d->kind != PT_BG_TF && d->kind != PT_BG_GY) e->def.modulated = 0;
    e->law_off = law_off, e->input_off = input_off, e->mod_off = mod_off;
    /* the tables live in the pool (which may move): pointers are set in the model */
    e->def.law.v = e->def.law.e = NULL;
    e->def.input.table_t_s = e->def.input.table_y = NULL;
    e->def.modulus.table_t_s = e->def.modulus.table_y = NULL;
    strcpy(e->name, d->name);
    strcpy(e->input_name, d->input_name ? d->input_name : d->name);
    e->def.name = NULL; /* re-pointed when the array is copied into a model */
    e->def.input_name = NULL;
    if (index) *index = g->n_el;
    g->n_el++;
    return PT_OK;
}

pt_status pt_bg_add_bond(pt_bg_graph *g, int from, int to, int *index, pt_diag *diag)
{
    if (!g) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "graph", "must not be NULL", NULL);
    if (from < 0 || from >= g->n_el || to < 0 || to >= g->n_el) {
        pt_diag_fail(diag, PT_ERR_INVALID_ARG, NULL, "a bond end is not an element", NULL);
        pt_diag_set_field_index(diag, "bonds", g->n_bonds, NULL);
        return PT_ERR_INVALID_ARG;
    }
    if (from == to) {
        pt_diag_fail(diag, PT_ERR_INVALID_ARG, NULL, "a bond joins two different elements", NULL);
        pt_diag_set_field_index(diag, "bonds", g->n_bonds, NULL);
        pt_diag_set_got_text(diag, g->el[from].name);
        return PT_ERR_INVALID_ARG;
    }
    if (g->n_bonds == g->cap_bonds) {
        int cap = g->cap_bonds ? 2 * g->cap_bonds : 16;
        int *f = pt_realloc(g->from, (size_t)cap * sizeof *f);
        if (!f) return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
        g->from = f;
        int *t = pt_realloc(g->to, (size_t)cap * sizeof *t);
        if (!t) return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
        g->to = t;
        g->cap_bonds = cap;
    }
    g->from[g->n_bonds] = from;
    g->to[g->n_bonds] = to;
    if (index) *index = g->n_bonds;
    g->n_bonds++;
    return PT_OK;
}

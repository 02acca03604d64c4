/* gearset_yaml.c - the gear-set file (docs/transmissions.md, "Epicyclic gear sets") and the
 * rewrite of a vehicle file's gear ratios.
 *
 * The file is a mapping with the keys name, description, shafts (a list of names), input and
 * output (shaft names), stages (name: {type: simple|double_pinion, sun_teeth, ring_teeth, sun,
 * ring, carrier}), elements (name: {type: clutch, shafts: [a, b]} or {type: brake, shaft: a})
 * and gears (name: [element, ...]). It is loaded by the vehicle reader's YAML layer (the same
 * bounds and syntax messages, pti_yaml_load) and read in that order, so every name is checked
 * against the list it refers to where it is written. The set is then validated by the core
 * (pt_gearset_validate), whose field ("stages[1].ring_teeth") is turned back into the file's
 * spelling and place by pt_gearset_doc_locate, as for the errors of a gear's solve.
 *
 * pt_io_vehicle_replace_gear_ratios finds the node of transmission.gear_ratios and replaces
 * its bytes (a flow list from '[' to ']', a block list from its key's ':' to the end of its
 * last item) by one flow list, and, when asked, every relative map-file path by the path joined
 * to a base folder (the copy may live in another folder): the rest of the file, comments
 * included, is copied as it is.
 */
#include "io_internal.h"
#include "pt/pt_alloc.h"
#include "pt/pt_gearset_io.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

#define GS_NAME_LEN 64

typedef struct gs_place {
    int line, column;
} gs_place;

struct pt_gearset_doc {
    pt_gearset_def def;
    char file[PT_DIAG_FILE_MAX];
    char name[128];
    char shafts[PT_GEARSET_MAX_SHAFTS][GS_NAME_LEN];
    char stages[PT_GEARSET_MAX_STAGES][GS_NAME_LEN];
    char elements[PT_GEARSET_MAX_ELEMENTS][GS_NAME_LEN];
    int is_brake[PT_GEARSET_MAX_ELEMENTS];
    char gears[PT_GEARSET_MAX_GEARS][GS_NAME_LEN];
    gs_place at_root, at_shafts, at_input, at_output;
    gs_place at_stage[PT_GEARSET_MAX_STAGES], at_element[PT_GEARSET_MAX_ELEMENTS], at_gear[PT_GEARSET_MAX_GEARS];
};

typedef struct gs_reader {
    pt_gearset_doc *doc;
    yaml_document_t *y;
    pt_diag *diag;
} gs_reader;

static yaml_node_t *gs_node(const gs_reader *r, int id) { return yaml_document_get_node(r->y, id); }

static gs_place place_of(const yaml_node_t *n)
{
    return (gs_place){n ? (int)n->start_mark.line + 1 : 1, n ? (int)n->start_mark.column + 1 : 1};
}

static pt_status gs_fail(const gs_reader *r, const yaml_node_t *n, pt_status st, const char *field, const char *reason,
                         const char *got, const char *expected)
{
    return pti_yaml_fail(r->doc->file, n, st, field, reason, got, expected, r->diag);
}

static const char *scalar_text(const yaml_node_t *n)
{
    return n && n->type == YAML_SCALAR_NODE && !pti_yaml_is_null(n) && !pti_yaml_has_nul(n)
               ? (const char *)n->data.scalar.value
               : NULL;
}

/* the keys of a mapping: text, each once, each among allowed */
static pt_status gs_keys(const gs_reader *r, const yaml_node_t *map, const char *field, const char *const *allowed)
{
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; p++) {
        yaml_node_t *k = gs_node(r, p->key);
        const char *key = scalar_text(k);
        if (!key) return gs_fail(r, k ? k : map, PT_ERR_TYPE, field, "a key must be plain text", NULL, "a key name");
        for (yaml_node_pair_t *q = map->data.mapping.pairs.start; q < p; q++) {
            const char *prev = scalar_text(gs_node(r, q->key));
            if (prev && strcmp(prev, key) == 0) return gs_fail(r, k, PT_ERR_PARSE, key, "duplicate key", NULL, "each key once");
        }
        if (!allowed) continue;
        int known = 0;
        for (int i = 0; allowed[i] && !known; i++) known = strcmp(allowed[i], key) == 0;
        if (!known) {
            char path[PT_DIAG_FIELD_MAX];
            snprintf(path, sizeof path, "%s%s%s", field, field[0] ? "." : "", key);
            return gs_fail(r, k, PT_ERR_UNKNOWN_KEY, path, "unknown key", NULL, NULL);
        }
    }
    return PT_OK;
}

static yaml_node_t *gs_value(const gs_reader *r, const yaml_node_t *map, const char *key)
{
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; p++) {
        const char *k = scalar_text(gs_node(r, p->key));
        if (k && strcmp(k, key) == 0) return gs_node(r, p->value);
    }
    return NULL;
}

static pt_status gs_required(const gs_reader *r, const yaml_node_t *map, const char *field, const char *key,
                             yaml_node_t **out)
{
    *out = gs_value(r, map, key);
    if (*out) return PT_OK;
    char path[PT_DIAG_FIELD_MAX];
    snprintf(path, sizeof path, "%s%s%s", field, field[0] ? "." : "", key);
    return gs_fail(r, map, PT_ERR_MISSING, path, "required key missing", NULL, NULL);
}

static pt_status gs_kind(const gs_reader *r, const yaml_node_t *n, yaml_node_type_t want, const char *field,
                         const char *expected)
{
    if (n->type == want) return PT_OK;
    const char *got = scalar_text(n) ? scalar_text(n) : pti_yaml_node_kind(n);
    return gs_fail(r, n, pti_yaml_is_null(n) ? PT_ERR_MISSING : PT_ERR_TYPE, field,
                   want == YAML_MAPPING_NODE ? "expected a mapping" : "expected a list", got, expected);
}

/* a name: plain text of at most 63 characters */
static pt_status gs_name(const gs_reader *r, const yaml_node_t *n, const char *field, char *buf)
{
    const char *t = scalar_text(n);
    if (!t) return gs_fail(r, n, PT_ERR_TYPE, field, "expected a name", pti_yaml_node_kind(n), "text");
    if (strlen(t) >= GS_NAME_LEN) return gs_fail(r, n, PT_ERR_SIZE, field, "name too long", NULL, "at most 63 characters");
    snprintf(buf, GS_NAME_LEN, "%s", t);
    return PT_OK;
}

/* the index of a name in a list of names, or an error at n listing them */
static pt_status gs_lookup(const gs_reader *r, const yaml_node_t *n, const char *field, char (*names)[GS_NAME_LEN],
                           int count, const char *what, int *out)
{
    char buf[GS_NAME_LEN];
    pt_status st = gs_name(r, n, field, buf);
    if (st != PT_OK) return st;
    for (int i = 0; i < count; i++)
        if (strcmp(names[i], buf) == 0) {
            *out = i;
            return PT_OK;
        }
    return gs_fail(r, n, PT_ERR_INVALID_ARG, field, what, buf, "a name listed in the file");
}

static pt_status gs_int(const gs_reader *r, const yaml_node_t *map, const char *field, const char *key, int *out)
{
    yaml_node_t *v;
    pt_status st = gs_required(r, map, field, key, &v);
    if (st != PT_OK) return st;
    char path[PT_DIAG_FIELD_MAX];
    snprintf(path, sizeof path, "%s.%s", field, key);
    double x;
    if ((st = pti_yaml_number(r->doc->file, v, path, &x, r->diag)) != PT_OK) return st;
    if (!(x >= 1.0 && x <= 10000.0) || x != floor(x))
        return gs_fail(r, v, PT_ERR_OUT_OF_RANGE, path, "teeth must be a positive whole number", scalar_text(v), "1 to 10000");
    *out = (int)x;
    return PT_OK;
}

static pt_status read_shafts(gs_reader *r, const yaml_node_t *root)
{
    pt_gearset_doc *d = r->doc;
    yaml_node_t *v;
    pt_status st = gs_required(r, root, "", "shafts", &v);
    if (st == PT_OK) st = gs_kind(r, v, YAML_SEQUENCE_NODE, "shafts", "[input, output, ...]");
    if (st != PT_OK) return st;
    d->at_shafts = place_of(v);
    int n = (int)(v->data.sequence.items.top - v->data.sequence.items.start);
    if (n < 2 || n > PT_GEARSET_MAX_SHAFTS)
        return gs_fail(r, v, PT_ERR_SIZE, "shafts", "shaft count out of range", NULL, "2 to 16 shafts");
    for (int i = 0; i < n; i++) {
        yaml_node_t *it = gs_node(r, v->data.sequence.items.start[i]);
        char field[32];
        snprintf(field, sizeof field, "shafts[%d]", i);
        if ((st = gs_name(r, it, field, d->shafts[i])) != PT_OK) return st;
        for (int j = 0; j < i; j++)
            if (strcmp(d->shafts[j], d->shafts[i]) == 0)
                return gs_fail(r, it, PT_ERR_INVALID_ARG, field, "shaft listed twice", d->shafts[i], "each name once");
    }
    d->def.n_shafts = n;
    const char *which[2] = {"input", "output"};
    int *target[2] = {&d->def.input_shaft, &d->def.output_shaft};
    gs_place *at[2] = {&d->at_input, &d->at_output};
    for (int k = 0; k < 2; k++) {
        if ((st = gs_required(r, root, "", which[k], &v)) != PT_OK) return st;
        *at[k] = place_of(v);
        if ((st = gs_lookup(r, v, which[k], d->shafts, n, "no such shaft", target[k])) != PT_OK) return st;
    }
    return PT_OK;
}

static pt_status read_stages(gs_reader *r, const yaml_node_t *root)
{
    static const char *const keys[] = {"type", "sun_teeth", "ring_teeth", "sun", "ring", "carrier", "efficiency", NULL};
    pt_gearset_doc *d = r->doc;
    yaml_node_t *v;
    pt_status st = gs_required(r, root, "", "stages", &v);
    if (st == PT_OK) st = gs_kind(r, v, YAML_MAPPING_NODE, "stages", "name: {type: simple, sun_teeth: ..., ...}");
    if (st == PT_OK) st = gs_keys(r, v, "stages", NULL);
    if (st != PT_OK) return st;
    int n = (int)(v->data.mapping.pairs.top - v->data.mapping.pairs.start);
    if (n < 1 || n > PT_GEARSET_MAX_STAGES) return gs_fail(r, v, PT_ERR_SIZE, "stages", "stage count out of range", NULL, "1 to 8");
    for (int i = 0; i < n; i++) {
        yaml_node_t *kn = gs_node(r, v->data.mapping.pairs.start[i].key), *sv = gs_node(r, v->data.mapping.pairs.start[i].value);
        if ((st = gs_name(r, kn, "stages", d->stages[i])) != PT_OK) return st;
        d->at_stage[i] = place_of(kn);
        char field[PT_DIAG_FIELD_MAX];
        snprintf(field, sizeof field, "stages.%s", d->stages[i]);
        if ((st = gs_kind(r, sv, YAML_MAPPING_NODE, field, "{type: simple, sun_teeth: ..., ...}")) != PT_OK) return st;
        if ((st = gs_keys(r, sv, field, keys)) != PT_OK) return st;
        pt_gearset_stage *s = &d->def.stages[i];
        yaml_node_t *t = gs_value(r, sv, "type");
        const char *ts = t ? scalar_text(t) : "simple";
        if (ts && strcmp(ts, "simple") == 0) s->kind = PT_STAGE_SIMPLE;
        else if (ts && strcmp(ts, "double_pinion") == 0) s->kind = PT_STAGE_DOUBLE_PINION;
        else {
            char f2[PT_DIAG_FIELD_MAX + 8];
            snprintf(f2, sizeof f2, "%s.type", field);
            return gs_fail(r, t, PT_ERR_INVALID_ARG, f2, "unknown stage type", ts, "simple or double_pinion");
        }
        if ((st = gs_int(r, sv, field, "sun_teeth", &s->sun_teeth)) != PT_OK) return st;
        if ((st = gs_int(r, sv, field, "ring_teeth", &s->ring_teeth)) != PT_OK) return st;
        yaml_node_t *ev = gs_value(r, sv, "efficiency");
        s->efficiency = 1.0;
        if (ev) {
            char f2[PT_DIAG_FIELD_MAX + 12];
            snprintf(f2, sizeof f2, "%s.efficiency", field);
            if ((st = pti_yaml_number(r->doc->file, ev, f2, &s->efficiency, r->diag)) != PT_OK) return st;
            if (!(s->efficiency > 0.0 && s->efficiency <= 1.0))
                return gs_fail(r, ev, PT_ERR_OUT_OF_RANGE, f2, "the basic efficiency is out of range", scalar_text(ev),
                               "> 0 and <= 1");
        }
        for (int j = 0; j < 3; j++) {
            yaml_node_t *mv;
            const char *mk = pt_planet_member_name(j);
            if ((st = gs_required(r, sv, field, mk, &mv)) != PT_OK) return st;
            char f2[PT_DIAG_FIELD_MAX + 8];
            snprintf(f2, sizeof f2, "%s.%s", field, mk);
            if ((st = gs_lookup(r, mv, f2, d->shafts, d->def.n_shafts, "no such shaft", &s->shaft[j])) != PT_OK) return st;
        }
    }
    d->def.n_stages = n;
    return PT_OK;
}

static pt_status read_elements(gs_reader *r, const yaml_node_t *root)
{
    static const char *const keys[] = {"type", "shafts", "shaft", NULL};
    pt_gearset_doc *d = r->doc;
    yaml_node_t *v = gs_value(r, root, "elements");
    if (!v || pti_yaml_is_null(v)) return PT_OK;
    pt_status st = gs_kind(r, v, YAML_MAPPING_NODE, "elements", "name: {type: clutch, shafts: [a, b]}");
    if (st == PT_OK) st = gs_keys(r, v, "elements", NULL);
    if (st != PT_OK) return st;
    int n = (int)(v->data.mapping.pairs.top - v->data.mapping.pairs.start);
    if (n > PT_GEARSET_MAX_ELEMENTS) return gs_fail(r, v, PT_ERR_SIZE, "elements", "too many elements", NULL, "at most 16");
    for (int i = 0; i < n; i++) {
        yaml_node_t *kn = gs_node(r, v->data.mapping.pairs.start[i].key), *ev = gs_node(r, v->data.mapping.pairs.start[i].value);
        if ((st = gs_name(r, kn, "elements", d->elements[i])) != PT_OK) return st;
        d->at_element[i] = place_of(kn);
        char field[PT_DIAG_FIELD_MAX], f2[PT_DIAG_FIELD_MAX + 8];
        snprintf(field, sizeof field, "elements.%s", d->elements[i]);
        if ((st = gs_kind(r, ev, YAML_MAPPING_NODE, field, "{type: clutch, shafts: [a, b]} or {type: brake, shaft: a}")) != PT_OK)
            return st;
        if ((st = gs_keys(r, ev, field, keys)) != PT_OK) return st;
        yaml_node_t *t;
        if ((st = gs_required(r, ev, field, "type", &t)) != PT_OK) return st;
        const char *ts = scalar_text(t);
        snprintf(f2, sizeof f2, "%s.type", field);
        pt_gearset_element *e = &d->def.elements[i];
        if (ts && strcmp(ts, "brake") == 0) {
            d->is_brake[i] = 1;
            yaml_node_t *sv;
            if ((st = gs_required(r, ev, field, "shaft", &sv)) != PT_OK) return st;
            snprintf(f2, sizeof f2, "%s.shaft", field);
            if ((st = gs_lookup(r, sv, f2, d->shafts, d->def.n_shafts, "no such shaft", &e->shaft_a)) != PT_OK) return st;
            e->shaft_b = -1;
        } else if (ts && strcmp(ts, "clutch") == 0) {
            yaml_node_t *sv;
            if ((st = gs_required(r, ev, field, "shafts", &sv)) != PT_OK) return st;
            snprintf(f2, sizeof f2, "%s.shafts", field);
            if ((st = gs_kind(r, sv, YAML_SEQUENCE_NODE, f2, "[a, b]")) != PT_OK) return st;
            if (sv->data.sequence.items.top - sv->data.sequence.items.start != 2)
                return gs_fail(r, sv, PT_ERR_SIZE, f2, "a clutch joins two shafts", NULL, "[a, b]");
            int *ends[2] = {&e->shaft_a, &e->shaft_b};
            for (int j = 0; j < 2; j++)
                if ((st = gs_lookup(r, gs_node(r, sv->data.sequence.items.start[j]), f2, d->shafts, d->def.n_shafts,
                                    "no such shaft", ends[j])) != PT_OK)
                    return st;
        } else {
            return gs_fail(r, t, PT_ERR_INVALID_ARG, f2, "unknown element type", ts, "clutch or brake");
        }
    }
    d->def.n_elements = n;
    return PT_OK;
}

static pt_status read_gears(gs_reader *r, const yaml_node_t *root)
{
    pt_gearset_doc *d = r->doc;
    yaml_node_t *v;
    pt_status st = gs_required(r, root, "", "gears", &v);
    if (st == PT_OK) st = gs_kind(r, v, YAML_MAPPING_NODE, "gears", "name: [element, ...]");
    if (st == PT_OK) st = gs_keys(r, v, "gears", NULL);
    if (st != PT_OK) return st;
    int n = (int)(v->data.mapping.pairs.top - v->data.mapping.pairs.start);
    if (n < 1 || n > PT_GEARSET_MAX_GEARS) return gs_fail(r, v, PT_ERR_SIZE, "gears", "gear count out of range", NULL, "1 to 16");
    for (int g = 0; g < n; g++) {
        yaml_node_t *kn = gs_node(r, v->data.mapping.pairs.start[g].key), *gv = gs_node(r, v->data.mapping.pairs.start[g].value);
        if ((st = gs_name(r, kn, "gears", d->gears[g])) != PT_OK) return st;
        d->at_gear[g] = place_of(kn);
        char field[PT_DIAG_FIELD_MAX];
        snprintf(field, sizeof field, "gears.%s", d->gears[g]);
        if ((st = gs_kind(r, gv, YAML_SEQUENCE_NODE, field, "[element, ...]")) != PT_OK) return st;
        int m = (int)(gv->data.sequence.items.top - gv->data.sequence.items.start);
        for (int j = 0; j < m; j++) {
            int e;
            yaml_node_t *it = gs_node(r, gv->data.sequence.items.start[j]);
            if ((st = gs_lookup(r, it, field, d->elements, d->def.n_elements, "no such clutch or brake", &e)) != PT_OK) return st;
            if (d->def.engaged[g] & (1u << e))
                return gs_fail(r, it, PT_ERR_INVALID_ARG, field, "element listed twice", d->elements[e], "each once");
            d->def.engaged[g] |= 1u << e;
        }
    }
    d->def.n_gears = n;
    return PT_OK;
}

static pt_status read_root(gs_reader *r, const yaml_node_t *root)
{
    static const char *const keys[] = {"name", "description", "shafts", "input", "output",
                                       "stages", "elements", "gears", NULL};
    pt_status st = gs_keys(r, root, "", keys);
    if (st != PT_OK) return st;
    yaml_node_t *v = gs_value(r, root, "name");
    if (v) {
        const char *t = scalar_text(v);
        if (!t) return gs_fail(r, v, PT_ERR_TYPE, "name", "expected text", pti_yaml_node_kind(v), "a name");
        snprintf(r->doc->name, sizeof r->doc->name, "%s", t);
    }
    if ((st = read_shafts(r, root)) != PT_OK) return st;
    if ((st = read_stages(r, root)) != PT_OK) return st;
    if ((st = read_elements(r, root)) != PT_OK) return st;
    return read_gears(r, root);
}

pt_status pt_io_gearset_parse(const char *data, size_t size, const char *source, pt_gearset_doc **out, pt_diag *diag)
{
    *out = NULL;
    pt_gearset_doc *d = pt_calloc(1, sizeof *d);
    if (!d) return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    snprintf(d->file, sizeof d->file, "%s", source ? source : "<memory>");
    yaml_document_t ydoc;
    int loaded = 0;
    gs_reader r = {d, &ydoc, diag};
    pt_status st = pti_yaml_load(data, size, d->file, &ydoc, &loaded, diag);
    if (st == PT_OK) {
        yaml_node_t *root = yaml_document_get_root_node(&ydoc);
        if (!root || pti_yaml_is_null(root))
            st = gs_fail(&r, NULL, PT_ERR_PARSE, "", "empty file: no gear set", NULL, "a mapping with shafts, stages, gears");
        else if (root->type != YAML_MAPPING_NODE)
            st = gs_fail(&r, root, PT_ERR_TYPE, "", "the file must be a mapping", pti_yaml_node_kind(root), "shafts:, stages:, ...");
        else {
            d->at_root = place_of(root);
            st = read_root(&r, root);
        }
    }
    if (loaded) yaml_document_delete(&ydoc);
    if (st == PT_OK && (st = pt_gearset_validate(&d->def, diag)) != PT_OK) pt_gearset_doc_locate(d, diag);
    if (st != PT_OK) {
        pt_gearset_doc_destroy(d);
        return st;
    }
    if (!d->name[0]) {
        const char *slash = strrchr(d->file, '/');
        snprintf(d->name, sizeof d->name, "%s", slash ? slash + 1 : d->file);
    }
    *out = d;
    return PT_OK;
}

pt_status pt_io_gearset_load(const char *path, pt_gearset_doc **out, pt_diag *diag)
{
    *out = NULL;
    char *data, dir[PT_DIAG_FILE_MAX];
    size_t size;
    pt_status st = pti_yaml_read(path, &data, &size, dir, sizeof dir, diag);
    if (st != PT_OK) return st;
    st = pt_io_gearset_parse(data, size, path, out, diag);
    pt_free(data);
    return st;
}

void pt_gearset_doc_destroy(pt_gearset_doc *doc) { pt_free(doc); }

const pt_gearset_def *pt_gearset_doc_def(const pt_gearset_doc *doc) { return &doc->def; }
const char *pt_gearset_doc_name(const pt_gearset_doc *doc) { return doc->name; }

const char *pt_gearset_doc_shaft(const pt_gearset_doc *doc, int i)
{
    return i >= 0 && i < doc->def.n_shafts ? doc->shafts[i] : "";
}

const char *pt_gearset_doc_stage(const pt_gearset_doc *doc, int i)
{
    return i >= 0 && i < doc->def.n_stages ? doc->stages[i] : "";
}

const char *pt_gearset_doc_element(const pt_gearset_doc *doc, int i)
{
    return i >= 0 && i < doc->def.n_elements ? doc->elements[i] : "";
}

int pt_gearset_doc_element_is_brake(const pt_gearset_doc *doc, int i)
{
    return i >= 0 && i < doc->def.n_elements && doc->is_brake[i];
}

const char *pt_gearset_doc_gear(const pt_gearset_doc *doc, int g) { return g >= 0 && g < doc->def.n_gears ? doc->gears[g] : ""; }

int pt_gearset_doc_find_gear(const pt_gearset_doc *doc, const char *name)
{
    for (int g = 0; name && g < doc->def.n_gears; g++)
        if (strcmp(doc->gears[g], name) == 0) return g;
    return -1;
}

void pt_gearset_doc_locate(const pt_gearset_doc *doc, pt_diag *diag)
{
    if (!diag || diag->status == PT_ERR_NO_MEMORY) return;
    static const struct {
        const char *prefix, *section;
    } lists[] = {{"stages[", "stages"}, {"elements[", "elements"}, {"gears[", "gears"}};
    const gs_place *at = &doc->at_root;
    char field[PT_DIAG_FIELD_MAX];
    snprintf(field, sizeof field, "%s", diag->field);
    for (int k = 0; k < 3; k++) {
        size_t pl = strlen(lists[k].prefix);
        if (strncmp(diag->field, lists[k].prefix, pl) != 0) continue;
        int i = atoi(diag->field + pl);
        const char *rest = strchr(diag->field, ']');
        rest = rest ? rest + 1 : "";
        int count = k == 0 ? doc->def.n_stages : k == 1 ? doc->def.n_elements : doc->def.n_gears;
        if (i < 0 || i >= count) break; /* not an item of the file: keep the core's field */
        const char *name = k == 0 ? doc->stages[i] : k == 1 ? doc->elements[i] : doc->gears[i];
        at = k == 0 ? &doc->at_stage[i] : k == 1 ? &doc->at_element[i] : &doc->at_gear[i];
        snprintf(field, sizeof field, "%s.%s%s", lists[k].section, name, rest);
    }
    if (strcmp(diag->field, "input") == 0) at = &doc->at_input;
    if (strcmp(diag->field, "output") == 0) at = &doc->at_output;
    if (strcmp(diag->field, "shafts") == 0) at = &doc->at_shafts;
    snprintf(diag->field, sizeof diag->field, "%s", field);
    snprintf(diag->file, sizeof diag->file, "%s", doc->file);
    diag->line = at->line;
    diag->column = at->column;
}

/* ---- the vehicle file's gear ratios ------------------------------------------------------ */

typedef struct gs_span {
    size_t begin, end; /* bytes replaced */
    const yaml_node_t *node;
    int kind;          /* 0: the ratio list, 1: a file path */
    int block;         /* the ratio list was a block list */
} gs_span;

/* the file-path values of the vehicle's sections (keys "file" and "*_file"), relative ones only */
static int collect_files(const gs_reader *r, const yaml_node_t *map, gs_span *spans, int n, int cap)
{
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; p++) {
        const char *k = scalar_text(gs_node(r, p->key));
        yaml_node_t *v = gs_node(r, p->value);
        if (!k || !v) continue;
        if (v->type == YAML_MAPPING_NODE) {
            n = collect_files(r, v, spans, n, cap);
            continue;
        }
        size_t kl = strlen(k);
        const char *t = scalar_text(v);
        int is_file = strcmp(k, "file") == 0 || (kl > 5 && strcmp(k + kl - 5, "_file") == 0);
        if (is_file && t && t[0] != '/' && n < cap) spans[n++] = (gs_span){v->start_mark.index, v->end_mark.index, v, 1, 0};
    }
    return n;
}

pt_status pt_io_vehicle_replace_gear_ratios(const char *data, size_t size, const char *source, const double *ratios,
                                            int n, const char *files_base_dir, pt_strbuf *out, pt_diag *diag)
{
    yaml_document_t ydoc;
    int loaded = 0;
    pt_status st = pti_yaml_load(data, size, source, &ydoc, &loaded, diag);
    if (st != PT_OK) return st;
    pt_gearset_doc *none = pt_calloc(1, sizeof *none);
    if (!none) {
        if (loaded) yaml_document_delete(&ydoc);
        return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    }
    snprintf(none->file, sizeof none->file, "%s", source);
    gs_reader r = {none, &ydoc, diag};
    enum { MAX_SPANS = 64 };
    gs_span spans[MAX_SPANS];
    int ns = 0;
    yaml_node_t *root = yaml_document_get_root_node(&ydoc), *tr = NULL, *gr = NULL, *key = NULL;
    if (root && root->type == YAML_MAPPING_NODE) tr = gs_value(&r, root, "transmission");
    for (yaml_node_pair_t *p = tr && tr->type == YAML_MAPPING_NODE ? tr->data.mapping.pairs.start : NULL;
         p && p < tr->data.mapping.pairs.top; p++) {
        const char *k = scalar_text(gs_node(&r, p->key));
        if (k && strcmp(k, "gear_ratios") == 0) key = gs_node(&r, p->key), gr = gs_node(&r, p->value);
    }
    if (!gr || gr->type != YAML_SEQUENCE_NODE) {
        st = gs_fail(&r, gr ? gr : tr ? tr : root, PT_ERR_MISSING, "transmission.gear_ratios",
                     "no list of gear ratios to replace", NULL, "transmission: {gear_ratios: [...]}");
    } else {
        /* a flow list: its own bytes; a block list: from the end of its key (the ':' and the
         * items on the lines below), ending before the line break of its last item */
        int block = gr->data.sequence.style == YAML_BLOCK_SEQUENCE_STYLE;
        size_t b = block ? key->end_mark.index : gr->start_mark.index, e = gr->end_mark.index;
        while (e > b && (data[e - 1] == '\n' || data[e - 1] == '\r' || data[e - 1] == ' ')) e--;
        spans[ns++] = (gs_span){b, e, gr, 0, block};
        if (files_base_dir) ns = collect_files(&r, root, spans, ns, MAX_SPANS);
        /* in file order (insertion sort: a few spans) */
        for (int i = 1; i < ns; i++)
            for (int j = i; j > 0 && spans[j].begin < spans[j - 1].begin; j--) {
                gs_span t = spans[j];
                spans[j] = spans[j - 1];
                spans[j - 1] = t;
            }
        size_t at = 0;
        for (int i = 0; i < ns; i++) {
            pt_strbuf_printf(out, "%.*s", (int)(spans[i].begin - at), data + at);
            if (spans[i].kind == 0) {
                pt_strbuf_append(out, spans[i].block ? ": [" : "[");
                for (int k = 0; k < n; k++) pt_strbuf_printf(out, "%s%.6g", k ? ", " : "", ratios[k]);
                pt_strbuf_append(out, "]");
            } else {
                /* the path joined to the base, as a double-quoted YAML string */
                char path[2 * PT_DIAG_FILE_MAX];
                pti_path_join(path, sizeof path, files_base_dir, scalar_text(spans[i].node));
                pt_strbuf_append(out, "\"");
                for (const char *c = path; *c; c++) pt_strbuf_printf(out, "%s%c", *c == '"' || *c == '\\' ? "\\" : "", *c);
                pt_strbuf_append(out, "\"");
            }
            at = spans[i].end;
        }
        pt_strbuf_printf(out, "%.*s", (int)(size - at), data + at);
        if (out->failed) st = pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    }
    pt_free(none);
    if (loaded) yaml_document_delete(&ydoc);
    return st;
}

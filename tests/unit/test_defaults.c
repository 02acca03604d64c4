/* Every documented default is the default loaded: for each key of the format (the schema the
 * def tables generate, the rows `ptsim format` prints), a vehicle file without that key loads to
 * exactly the table's default converted to SI, and the default text the reference prints reads
 * back to the same number. The C defaults (pt_vehicle_def_default) agree with the table, and a
 * FASTSim section that gives only what has no default (the component sizes) builds a valid model
 * that covers the cycle.
 *
 * Each file is a small valid vehicle (one per section that needs more than the native keys: the
 * FASTSim section as a conventional and as a battery-electric vehicle) written in memory; a key
 * the file gives is dropped before loading. Comparisons are exact: the loader and the defaults
 * compute dflt x scale the same way, with no tolerance to hide a wrong default.
 */
#define _POSIX_C_SOURCE 200809L
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pt/pt_fastsim.h"
#include "pt/pt_io.h"
#include "vehicle_schema.h"

/* one key of a test file: its path and its YAML value */
typedef struct entry {
    const char *path;
    const char *value;
} entry;

/* a conventional car: the keys that have no default */
static const entry native[] = {
    {"vehicle.mass_kg", "1250"},
    {"vehicle.frontal_area_m2", "2.1"},
    {"vehicle.drag_coefficient", "0.31"},
    {"tyres.rolling_radius_m", "0.30"},
    {"engine.full_load_torque", "{speed_rpm: [1000, 3000, 6000], torque_nm: [120, 160, 130]}"},
    {"transmission.gear_ratios", "[3.5, 2.1, 1.4, 1.0, 0.8]"},
    {"transmission.final_drive_ratio", "4.1"},
    {NULL, NULL}};

/* FASTSim sections with only the component sizes (the 2016 Corolla and Leaf rows of FASTSim's
 * database); every other FASTSim key takes its default */
static const entry fastsim_conv[] = {
    {"fastsim.powertrain", "conv"}, {"fastsim.fs_max_kw", "2000"}, {"fastsim.fs_kwh", "441"},
    {"fastsim.fc_max_kw", "98"},    {NULL, NULL}};
static const entry fastsim_bev[] = {
    {"fastsim.powertrain", "bev"}, {"fastsim.mc_max_kw", "80"}, {"fastsim.ess_max_kw", "86"},
    {"fastsim.ess_max_kwh", "24"}, {NULL, NULL}};

/* 1 when key (a row's path) is the entry's path or lies inside it */
static int covers(const char *entry_path, const char *key)
{
    size_t n = strlen(entry_path);
    return strncmp(entry_path, key, n) == 0 && (key[n] == '\0' || key[n] == '.');
}

/* the file text: the native keys and the extra section's, one mapping per section, without the
 * entry that gives key drop (NULL: all) */
static void make_file(char *text, size_t cap, const entry *extra, const char *drop)
{
    /* grouped by section: a section given twice is an error */
    static const char *const sections[] = {"vehicle", "tyres", "engine", "transmission", "fastsim", NULL};
    text[0] = '\0';
    for (int s = 0; sections[s]; s++) {
        int opened = 0;
        const entry *lists[2] = {native, extra};
        for (int l = 0; l < 2; l++) {
            for (const entry *e = lists[l]; e && e->path; e++) {
                const char *dot = strchr(e->path, '.');
                if ((size_t)(dot - e->path) != strlen(sections[s]) || strncmp(e->path, sections[s], strlen(sections[s])))
                    continue;
                if (drop && covers(e->path, drop)) continue;
                size_t n = strlen(text);
                if (!opened) {
                    n += (size_t)snprintf(text + n, cap - n, "%s:\n", sections[s]);
                    opened = 1;
                }
                snprintf(text + n, cap - n, "  %s: %s\n", dot + 1, e->value);
            }
        }
    }
}

static int in_list(const entry *list, const char *key)
{
    for (const entry *e = list; e && e->path; e++)
        if (covers(e->path, key)) return 1;
    return 0;
}

static pt_vehicle_doc *load(const char *text)
{
    pt_vehicle_doc *doc = NULL;
    pt_diag diag;
    pt_diag_clear(&diag);
    pt_status st = pt_io_vehicle_parse(text, strlen(text), "defaults.yaml", NULL, NULL, &doc, &diag);
    if (st != PT_OK) {
        char line[PT_DIAG_TEXT_MAX * 2];
        pt_io_format_diag(&diag, line, sizeof line);
        print_error("%s\n", line);
    }
    return st == PT_OK ? doc : NULL;
}

/* rows that have a default to check (the loader reports a required key missing instead) */
static int has_default(const key_spec *k)
{
    if (k->dkind == PT_REQUIRED || k->dkind == PT_REQUIRED_UNLESS_ROAD_LOAD) return 0;
    return k->type != KT_FILE && k->type != KT_IGNORED && k->type != KT_STR;
}

/* compares the member of def the row names with the row's default; 0 when equal */
static int differs(const key_spec *k, const pt_vehicle_def *def, char *why, size_t cap)
{
    const char *base = (const char *)def;
    double got;
    int n;
    switch (k->type) {
    case KT_NUM:
        memcpy(&got, base + k->offset, sizeof got);
        if (got == k->dflt * k->scale) return 0;
        snprintf(why, cap, "loads %.17g (SI), the table says %.17g x %.17g", got, k->dflt, k->scale);
        return 1;
    case KT_INT:
    case KT_ENUM:
        memcpy(&n, base + k->offset, sizeof n);
        if (n == (int)k->dflt) return 0;
        snprintf(why, cap, "loads %d, the table says %d", n, (int)k->dflt);
        return 1;
    case KT_NUM_LIST:
    case KT_INT_LIST:
        memcpy(&n, base + k->count_offset, sizeof n);
        if (n == 0) return 0;
        snprintf(why, cap, "loads %d values, the default is none", n);
        return 1;
    case KT_CURVE_X:
    case KT_CURVE_Y:
        memcpy(&n, base + k->offset + offsetof(pt_curve, n), sizeof n);
        if (n == 0) return 0;
        snprintf(why, cap, "loads a curve of %d points, the default is none", n);
        return 1;
    default:
        return 0;
    }
}

/* a file without the key loads to the table's default, in every file the key's section has */
static void test_file_without_key_loads_default(void **state)
{
    (void)state;
    int checked = 0, wrong = 0;
    for (int i = 0; i < pti_vehicle_key_count; i++) {
        const key_spec *k = &pti_vehicle_keys[i];
        if (!has_default(k)) continue;
        const entry *extras[3] = {NULL, NULL, NULL};
        if (strncmp(k->path, "fastsim.", 8) == 0) {
            extras[0] = fastsim_conv;
            extras[1] = fastsim_bev;
        }
        for (int x = 0; x == 0 || (x < 2 && extras[x]); x++) {
            /* a key without a default that the file needs (the engine curve) stays */
            if ((in_list(native, k->path) || in_list(extras[x], k->path)) && k->dkind == PT_NO_DEFAULT) continue;
            char text[4096];
            make_file(text, sizeof text, extras[x], k->path);
            pt_vehicle_doc *doc = load(text);
            checked++;
            if (!doc) {
                print_error("%s: a file without it does not load\n", k->path);
                wrong++;
                continue;
            }
            char why[256];
            if (differs(k, pt_vehicle_doc_def(doc), why, sizeof why)) {
                print_error("%s (%s file): %s\n", k->path, extras[x] == fastsim_bev ? "bev" : "conv", why);
                wrong++;
            }
            pt_vehicle_doc_destroy(doc);
        }
    }
    assert_true(checked > 150); /* every key with a default, FASTSim's twice */
    assert_int_equal(wrong, 0);
}

/* the default `ptsim format` prints reads back to the default loaded */
static void test_printed_default_is_loaded_default(void **state)
{
    (void)state;
    int wrong = 0;
    for (int i = 0; i < pti_vehicle_key_count; i++) {
        const key_spec *k = &pti_vehicle_keys[i];
        if (k->dkind != PT_DEFAULT || !has_default(k)) continue;
        char text[160];
        pti_vehicle_key_default_text(k, text, sizeof text);
        if (k->type == KT_ENUM) {
            /* the name printed is the one at the default's index */
            char want[64];
            const char *p = k->enum_names;
            for (int j = 0; j < (int)k->dflt && p; j++) p = strchr(p, '|') ? strchr(p, '|') + 1 : NULL;
            assert_non_null(p);
            snprintf(want, sizeof want, "%.*s", (int)strcspn(p, "|"), p);
            if (strncmp(text, want, strlen(want)) != 0) {
                print_error("%s: prints '%s', the default is '%s'\n", k->path, text, want);
                wrong++;
            }
            continue;
        }
        char *end;
        double v = strtod(text, &end);
        if (end == text || v * k->scale != k->dflt * k->scale) {
            print_error("%s: prints '%s', loads %.17g %s\n", k->path, text, k->dflt, k->unit);
            wrong++;
        }
    }
    assert_int_equal(wrong, 0);
}

/* the C defaults are the table's */
static void test_c_defaults_match_table(void **state)
{
    (void)state;
    pt_vehicle_def d = pt_vehicle_def_default();
    int wrong = 0;
    for (int i = 0; i < pti_vehicle_key_count; i++) {
        const key_spec *k = &pti_vehicle_keys[i];
        char why[256];
        if (has_default(k) && differs(k, &d, why, sizeof why)) {
            print_error("pt_vehicle_def_default: %s %s\n", k->path, why);
            wrong++;
        }
    }
    pt_fastsim_def f = pt_fastsim_def_default();
    assert_memory_equal(&f, &d.fastsim, sizeof f);
    pt_engine_def e = pt_engine_def_default();
    assert_memory_equal(&e, &d.engine, sizeof e);
    assert_int_equal(wrong, 0);
}

/* a FASTSim section of component sizes only builds a model that covers UDDS: the defaults are a
 * usable FASTSim vehicle (a drive-axle share or regen limit of 0 would not be) */
static void run_fastsim(const entry *extra, int bev)
{
    char text[4096];
    make_file(text, sizeof text, extra, NULL);
    pt_vehicle_doc *doc = load(text);
    assert_non_null(doc);
    const pt_vehicle_def *def = pt_vehicle_doc_def(doc);
    pt_fastsim_body body;
    pt_fastsim_body_from_vehicle(def, &body);
    pt_fastsim *m = NULL;
    pt_diag diag;
    pt_diag_clear(&diag);
    pt_status st = pt_fastsim_create(&def->fastsim, &body, &m, &diag);
    if (st != PT_OK) print_error("%s: %s\n", diag.field, diag.reason ? diag.reason : "");
    assert_int_equal(st, PT_OK);
    pt_series *udds = NULL;
    assert_int_equal(pt_io_cycle_load("udds", &udds, NULL), PT_OK);
    pt_fastsim_result r;
    assert_int_equal(pt_fastsim_run(m, udds, (double)NAN, NULL, NULL, &r), PT_OK);
    /* FASTSim's own trace-miss rule: distance within 0.1 %, speed within 1 m/s */
    assert_false(r.trace_miss);
    assert_true(r.distance_m > 11e3);
    if (bev) {
        assert_true(r.battery_kwh_per_mi > 0.0);
        assert_true(r.regen_j > 0.0); /* max_regen > 0: braking energy comes back */
    } else {
        assert_true(r.mpgge > 0.0);
    }
    pt_series_destroy(udds);
    pt_fastsim_destroy(m);
    pt_vehicle_doc_destroy(doc);
}

static void test_fastsim_defaults_make_a_vehicle(void **state)
{
    (void)state;
    run_fastsim(fastsim_conv, 0);
    run_fastsim(fastsim_bev, 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_file_without_key_loads_default),
        cmocka_unit_test(test_printed_default_is_loaded_default),
        cmocka_unit_test(test_c_defaults_match_table),
        cmocka_unit_test(test_fastsim_defaults_make_a_vehicle),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

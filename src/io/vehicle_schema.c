/* vehicle_schema.c - the table of keys of the YAML vehicle format, generated from the def tables.
 *
 * Each section's rows come from its def's X-macro list (pt_def.h explains the columns); the
 * section prefix and the def member the section lands in are set around each list. Units in key
 * names are the file's units; scale converts them to the SI member of the def (rpm -> rad/s,
 * deg -> rad, g/s -> kg/s, kW -> W, EPA lbf units -> N). Required keys are checked by the loader
 * so a missing one is reported as missing rather than as zero.
 */
#include "vehicle_schema.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pt/pt_io.h"
#include "pt/pt_units.h"
#include "pt/pt_vehicle.h"

#define OFF(member) offsetof(pt_vehicle_def, member)
#define COUNT_OF(member, type) (int)(sizeof(((pt_vehicle_def *)0)->member) / sizeof(type))
#define REQ_OF(dkind) ((dkind) == PT_REQUIRED ? 1 : (dkind) == PT_REQUIRED_UNLESS_ROAD_LOAD ? 2 : 0)

/* One key_spec per table row; SEC is the section's path prefix, SECTION its member in
 * pt_vehicle_def, MEANING decorates the meaning (the generator's rows). */
#define ROW(kind, member, key, unit, scale, dflt, dkind, dtext, range, aux, meaning)                             \
    ROW_##kind(SEC key, member, unit, scale, dflt, dkind, dtext, range, aux, MEANING(meaning)),
#define ROW_NUM(path, m, unit, scale, dflt, dk, dt, range, aux, mean)                                            \
    {path, KT_NUM, OFF(SECTION.m), 0, 0, scale, NULL, FL_NONE, REQ_OF(dk), mean, unit, range, dflt, dk, dt}
#define ROW_INT(path, m, unit, scale, dflt, dk, dt, range, aux, mean)                                            \
    {path, KT_INT, OFF(SECTION.m), 0, 0, 1.0, NULL, FL_NONE, REQ_OF(dk), mean, unit, range, dflt, dk, dt}
#define ROW_ENUM(path, m, unit, scale, dflt, dk, dt, range, aux, mean)                                           \
    {path, KT_ENUM, OFF(SECTION.m), 0, 0, 1.0, aux, FL_NONE, REQ_OF(dk), mean, unit, range, dflt, dk, dt}
#define ROW_NLIST(path, m, unit, scale, dflt, dk, dt, range, aux, mean)                                          \
    {path, KT_NUM_LIST, OFF(SECTION.m), OFF(SECTION.aux), COUNT_OF(SECTION.m, double), scale, NULL, FL_NONE,    \
     REQ_OF(dk), mean, unit, range, dflt, dk, dt}
#define ROW_ILIST(path, m, unit, scale, dflt, dk, dt, range, aux, mean)                                          \
    {path, KT_INT_LIST, OFF(SECTION.m), OFF(SECTION.aux), COUNT_OF(SECTION.m, int), 1.0, NULL, FL_NONE,         \
     REQ_OF(dk), mean, unit, range, dflt, dk, dt}
#define ROW_CURVE_X(path, m, unit, scale, dflt, dk, dt, range, aux, mean)                                        \
    {path, KT_CURVE_X, OFF(SECTION.m), 0, PT_MAX_CURVE, scale, NULL, FL_NONE, REQ_OF(dk), mean, unit, range, dflt, dk, dt}
#define ROW_CURVE_Y(path, m, unit, scale, dflt, dk, dt, range, aux, mean)                                        \
    {path, KT_CURVE_Y, OFF(SECTION.m), 0, PT_MAX_CURVE, scale, NULL, FL_NONE, REQ_OF(dk), mean, unit, range, dflt, dk, dt}
#define ROW_FILE(path, m, unit, scale, dflt, dk, dt, range, aux, mean)                                           \
    {path, KT_FILE, OFF(SECTION), 0, 0, 1.0, NULL, FL_##aux, 0, mean, unit, range, dflt, dk, dt}
#define MEANING(m) m

const char *const pti_vehicle_sections[] = {
    "environment", "vehicle", "vehicle.rolling_resistance", "vehicle.road_load", "tyres", "engine",
    "engine.full_load_torque", "engine.closed_throttle_torque", "fuel", "transmission", "transmission.clutch",
    "transmission.clutch.spring", "transmission.converter", "transmission.shift",
    "driveline", "motor", "battery", "hybrid", "hybrid.generator", "hybrid.controller", "fastsim", NULL};

const key_spec pti_vehicle_keys[] = {
    {"name", KT_STR, OFF(name), 0, 0, 1.0, NULL, FL_NONE, 0, "vehicle name", "text", "", 0.0, PT_DERIVED,
     "the file name"},
    {"description", KT_IGNORED, 0, 0, 0, 1.0, NULL, FL_NONE, 0, "free text, ignored", "", "", 0.0, PT_NO_DEFAULT, ""},
    {"sources", KT_IGNORED, 0, 0, 0, 1.0, NULL, FL_NONE, 0, "where the figures come from, free text, ignored", "", "",
     0.0, PT_NO_DEFAULT, ""},

#define SEC "environment."
#define SECTION environment
    PT_ENVIRONMENT_DEF_FIELDS(ROW)
#undef SEC
#undef SECTION
#define SEC "vehicle."
#define SECTION body
    PT_BODY_DEF_FIELDS(ROW)
#undef SEC
#undef SECTION
#define SEC "tyres."
#define SECTION tyres
    PT_TYRE_DEF_FIELDS(ROW)
#undef SEC
#undef SECTION
#define SEC "engine."
#define SECTION engine
    PT_ENGINE_DEF_FIELDS(ROW)
#undef SEC
#undef SECTION
#define SEC "fuel."
#define SECTION fuel
    PT_FUEL_DEF_FIELDS(ROW)
#undef SEC
#undef SECTION
#define SEC "transmission."
#define SECTION transmission
    PT_TRANSMISSION_DEF_FIELDS(ROW)
#undef SEC
#undef SECTION
#define SEC "driveline."
#define SECTION driveline
    PT_DRIVELINE_DEF_FIELDS(ROW)
#undef SEC
#undef SECTION
#define SEC "motor."
#define SECTION motor
    PT_MOTOR_DEF_FIELDS(ROW, ROW)
#undef SEC
#undef SECTION
#define SEC "battery."
#define SECTION battery
    PT_BATTERY_DEF_FIELDS(ROW)
#undef SEC
#undef SECTION
#define SEC "hybrid."
#define SECTION hybrid
    PT_HYBRID_DEF_FIELDS(ROW)
#undef SEC
#undef SECTION
#define SEC "hybrid.generator."
#define SECTION hybrid.generator
#undef MEANING
#define MEANING(m) "generator (MG1): " m
    PT_MOTOR_DEF_FIELDS(ROW, PT_DEF_SKIP)
#undef MEANING
#define MEANING(m) m
#undef SEC
#undef SECTION
#define SEC "hybrid.controller."
#define SECTION hybrid.controller
    PT_HYBRID_CONTROLLER_DEF_FIELDS(ROW)
#undef SEC
#undef SECTION
    /* FASTSim's 1-s model (pt_fastsim.h, docs/fastsim.md) */
#define SEC "fastsim."
#define SECTION fastsim
    PT_FASTSIM_DEF_FIELDS(ROW)
#undef SEC
#undef SECTION
};

const int pti_vehicle_key_count = (int)(sizeof pti_vehicle_keys / sizeof pti_vehicle_keys[0]);

/* the shortest %g form that reads back as v; whole numbers without an exponent */
static void shortest(double v, char *buf, size_t cap)
{
    if (v == (double)(long long)v && fabs(v) < 1e15) {
        snprintf(buf, cap, "%lld", (long long)v);
        return;
    }
    for (int p = 1; p <= 17; p++) {
        snprintf(buf, cap, "%.*g", p, v);
        if (strtod(buf, NULL) == v) return;
    }
}

/* the idx-th name of "a|b|c" */
static void enum_name(const char *names, int idx, char *buf, size_t cap)
{
    const char *p = names;
    for (int i = 0; i < idx && p; i++) {
        p = strchr(p, '|');
        if (p) p++;
    }
    if (!p) {
        snprintf(buf, cap, "%d", idx);
        return;
    }
    size_t n = strcspn(p, "|");
    snprintf(buf, cap, "%.*s", (int)n, p);
}

void pti_vehicle_key_default_text(const key_spec *k, char *buf, size_t cap)
{
    if (k->dkind != PT_DEFAULT) {
        snprintf(buf, cap, "%s", k->dtext ? k->dtext : "-");
        return;
    }
    char num[40];
    if (k->type == KT_ENUM)
        enum_name(k->enum_names, (int)k->dflt, num, sizeof num);
    else
        shortest(k->dflt, num, sizeof num);
    if (k->dtext)
        snprintf(buf, cap, "%s (%s)", num, k->dtext);
    else
        snprintf(buf, cap, "%s", num);
}

void pti_vehicle_key_range_text(const key_spec *k, char *buf, size_t cap)
{
    if (k->type != KT_ENUM || k->range[0]) {
        snprintf(buf, cap, "%s", k->range);
        return;
    }
    size_t n = 0;
    buf[0] = '\0';
    for (const char *p = k->enum_names; *p && n + 3 < cap; p++) {
        if (*p == '|') {
            buf[n++] = ',';
            buf[n++] = ' ';
        } else {
            buf[n++] = *p;
        }
        buf[n] = '\0';
    }
}

void pti_vehicle_key_doc(const key_spec *k, char *buf, size_t cap)
{
    if (k->type == KT_IGNORED) {
        snprintf(buf, cap, "%s", k->meaning);
        return;
    }
    char dflt[160], range[160];
    pti_vehicle_key_default_text(k, dflt, sizeof dflt);
    pti_vehicle_key_range_text(k, range, sizeof range);
    /* trailing empty fields are left out (a map file has a unit, "path", and nothing else) */
    if (range[0])
        snprintf(buf, cap, "%s; %s; %s; %s", k->meaning, k->unit, dflt, range);
    else if (dflt[0])
        snprintf(buf, cap, "%s; %s; %s", k->meaning, k->unit, dflt);
    else
        snprintf(buf, cap, "%s; %s", k->meaning, k->unit);
}

int pt_io_vehicle_key_count(void) { return pti_vehicle_key_count; }

int pt_io_vehicle_key(int index, pt_vehicle_key_info *out)
{
    if (index < 0 || index >= pti_vehicle_key_count || !out) return 0;
    const key_spec *k = &pti_vehicle_keys[index];
    memset(out, 0, sizeof *out);
    out->path = k->path;
    out->meaning = k->meaning;
    out->unit = k->unit;
    pti_vehicle_key_default_text(k, out->default_text, sizeof out->default_text);
    pti_vehicle_key_range_text(k, out->range, sizeof out->range);
    pti_vehicle_key_doc(k, out->doc, sizeof out->doc);
    out->choices = k->enum_names;
    out->required = k->required != 0;
    out->has_default = k->dkind == PT_DEFAULT && k->type != KT_STR && k->type != KT_FILE && k->type != KT_IGNORED;
    out->default_value = k->dflt;
    return 1;
}

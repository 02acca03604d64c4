/* vehicle_schema.h - the keys of the YAML vehicle format, as one table.
 *
 * The rows are generated from the def tables (PT_*_DEF_FIELDS in pt_vehicle.h, pt_engine.h and
 * pt_fastsim_def.h): each key names its YAML path, its type, where it lands in pt_vehicle_def,
 * the scale from the file's unit to SI, its unit, default, allowed range and meaning, from which
 * `ptsim format` prints the reference; docs/vehicle-format.md is checked against it by a test.
 */
#ifndef PT_VEHICLE_SCHEMA_H
#define PT_VEHICLE_SCHEMA_H

#include <stddef.h>

#include "pt/pt_def.h"

typedef enum key_type {
    KT_NUM,      /* number, scaled */
    KT_INT,      /* integer */
    KT_STR,      /* text into a char[PT_NAME_MAX] */
    KT_ENUM,     /* one of enum_names ("a|b|c"), stored as int index */
    KT_NUM_LIST, /* list of numbers into double[max], count at count_offset */
    KT_INT_LIST, /* list of integers into int[max], count at count_offset */
    KT_CURVE_X,  /* x values of the pt_curve at offset (sets n) */
    KT_CURVE_Y,  /* y values of the pt_curve at offset (must match n) */
    KT_FILE,     /* path of a map file, loaded after the walk by loader into the section at offset */
    KT_IGNORED   /* accepted and unused (description, notes) */
} key_type;

/* How a map file is read; KT_FILE rows give the offset of the section's def (pt_engine_def,
 * pt_motor_def, pt_battery_def) the loader fills. */
typedef enum file_loader { FL_NONE, FL_FUEL_MAP, FL_FULL_LOAD, FL_MOTOR_MAP, FL_MOTOR_ENVELOPE, FL_BATTERY } file_loader;

typedef struct key_spec {
    const char *path;
    key_type type;
    size_t offset;
    size_t count_offset;
    int max_count;
    double scale;          /* file unit -> SI */
    const char *enum_names;
    file_loader loader;
    int required;          /* 1: always; 2: unless vehicle.road_load is given */
    const char *meaning;
    const char *unit;      /* the file's unit */
    const char *range;
    double dflt;           /* in the file's unit: a file without the key loads dflt x scale */
    pt_def_default dkind;
    const char *dtext;     /* note (PT_DEFAULT) or the default's description (otherwise) */
} key_spec;

extern const key_spec pti_vehicle_keys[];
extern const int pti_vehicle_key_count;

/* mapping sections (paths that hold other keys) */
extern const char *const pti_vehicle_sections[];

/* The default as the reference prints it: the number in the file's unit (shortest form that
 * reads back exactly; an enum's name) with its note, or the text of a derived or absent one. */
void pti_vehicle_key_default_text(const key_spec *k, char *buf, size_t cap);
/* The allowed values: the range, or an enum's names ("front, rear, all"). */
void pti_vehicle_key_range_text(const key_spec *k, char *buf, size_t cap);
/* One line: "meaning; unit; default; range". */
void pti_vehicle_key_doc(const key_spec *k, char *buf, size_t cap);

#endif

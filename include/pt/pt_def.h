/* pt_def.h - what every definition struct shares: curves and grids of points, and the form of
 * the one table per def that says, for each member, its key in the vehicle file, the file's
 * unit and its scale to SI, its default, its allowed range and its meaning.
 *
 * One table per def (MuJoCo's mjxmacro.h style). Each def header holds an X-macro list, e.g.
 * PT_ENGINE_DEF_FIELDS(X) in pt_engine.h, with one row per key:
 *
 *   X(kind, member, key, unit, scale, dflt, dkind, dtext, range, aux, meaning)
 *
 *   kind     NUM (double), INT (int), ENUM (int index into aux), NLIST / ILIST (a list of doubles
 *            / ints, its count in the member named by aux), CURVE_X / CURVE_Y (the x or y values
 *            of the pt_curve member), FILE (a map file: no member, aux names the loader).
 *   member   the member of the def (a token; `_` for FILE).
 *   key      the key within the def's section of the vehicle file ("idle_speed_rpm").
 *   unit     the unit of the value in the file ("rpm"; "-" for a pure number).
 *   scale    the file's unit in SI: member = value in the file x scale.
 *   dflt     the default, in the file's unit: a file without the key loads to dflt x scale.
 *   dkind    PT_DEFAULT: dflt is the default (dtext: NULL, or a note such as "none");
 *            PT_DERIVED: the member holds dflt and the model derives the value dtext names
 *                        ("last full-load speed");
 *            PT_NO_DEFAULT: the member holds dflt (0) until given; dtext says when it is needed;
 *            PT_REQUIRED, PT_REQUIRED_UNLESS_ROAD_LOAD: the loader reports the key missing.
 *   range    the allowed values, as text ("> 0"); validation lives in the *_def_validate
 *            functions, which name the same key.
 *   aux      ENUM: the names "a|b|c" (index = the enum value); NLIST, ILIST: the count member;
 *            FILE: the loader; otherwise `_`.
 *   meaning  one line for the format reference.
 *
 * The list generates the *_def_default functions (PT_DEF_FILL below), the schema the YAML loader
 * walks (src/io/vehicle_schema.c) and the reference `ptsim format` prints, so the default
 * printed is the default loaded. tests/unit/test_defaults.c loads a file without each key and
 * checks the member against the table.
 */
#ifndef PT_DEF_H
#define PT_DEF_H

#include "pt/pt_units.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PT_MAX_CURVE 64

/* A curve y(x) with at most PT_MAX_CURVE points; n = 0 means absent. */
typedef struct pt_curve {
    int n;
    double x[PT_MAX_CURVE];
    double y[PT_MAX_CURVE];
} pt_curve;

/* A rectangular grid z(x, y), x-major: z[i*ny + j]. Not owned by the def. */
typedef struct pt_grid {
    int nx, ny;
    const double *x;
    const double *y;
    const double *z;
} pt_grid;

/* How a table row gives its default (the dkind column). */
typedef enum pt_def_default {
    PT_DEFAULT = 0,
    PT_DERIVED = 1,
    PT_NO_DEFAULT = 2,
    PT_REQUIRED = 3,
    PT_REQUIRED_UNLESS_ROAD_LOAD = 4
} pt_def_default;

/* Sets the member of a def variable named pt_def_ to its table default (NUM: dflt x scale;
 * INT, ENUM: dflt; lists, curves and files stay empty). Used as the X of a field list. */
#define PT_DEF_FILL(kind, member, key, unit, scale, dflt, dkind, dtext, range, aux, meaning)                   \
    PT_DEF_FILL_##kind(pt_def_.member, scale, dflt)
#define PT_DEF_FILL_NUM(lv, scale, dflt) lv = (dflt) * (scale);
#define PT_DEF_FILL_INT(lv, scale, dflt) lv = (dflt);
#define PT_DEF_FILL_ENUM(lv, scale, dflt) lv = (dflt);
#define PT_DEF_FILL_NLIST(lv, scale, dflt)
#define PT_DEF_FILL_ILIST(lv, scale, dflt)
#define PT_DEF_FILL_CURVE_X(lv, scale, dflt)
#define PT_DEF_FILL_CURVE_Y(lv, scale, dflt)
#define PT_DEF_FILL_FILE(lv, scale, dflt)
/* A field-list argument that drops its row (for lists with rows not every section has). */
#define PT_DEF_SKIP(kind, member, key, unit, scale, dflt, dkind, dtext, range, aux, meaning)

/* Unit scales used by the tables (file unit -> SI). */
#define PT_DEF_RPM (PT_PI / 30.0)  /* rpm; = pt_rpm_to_radps(1) */
#define PT_DEF_DEG (PT_PI / 180.0) /* deg; = pt_deg_to_rad(1) */

#ifdef __cplusplus
}
#endif
#endif

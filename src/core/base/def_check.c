/* def_check.c - the value checks shared by the def validators (def_check.h). */
#include "def_check.h"

#include <math.h>
#include <string.h>

#include "pt/pt_table.h"

pt_status pti_need_positive(double v, const char *field, pt_diag *diag)
{
    if (!isfinite(v))
        return pt_diag_fail_value(diag, PT_ERR_NOT_FINITE, field, "must be a finite number", v, "> 0");
    if (!(v > 0.0)) return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, field, "must be positive", v, "> 0");
    return PT_OK;
}

pt_status pti_need_nonneg(double v, const char *field, pt_diag *diag)
{
    if (!isfinite(v))
        return pt_diag_fail_value(diag, PT_ERR_NOT_FINITE, field, "must be a finite number", v, ">= 0");
    if (v < 0.0) return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, field, "must not be negative", v, ">= 0");
    return PT_OK;
}

pt_status pti_need_finite(double v, const char *field, pt_diag *diag)
{
    if (!isfinite(v))
        return pt_diag_fail_value(diag, PT_ERR_NOT_FINITE, field, "must be a finite number", v, "finite");
    return PT_OK;
}

pt_status pti_need_fraction(double v, const char *field, pt_diag *diag)
{
    if (!isfinite(v) || !(v > 0.0) || v > 1.0)
        return pt_diag_fail_value(diag, isfinite(v) ? PT_ERR_OUT_OF_RANGE : PT_ERR_NOT_FINITE, field,
                                  "must be a fraction", v, "0 < value <= 1");
    return PT_OK;
}

pt_status pti_need_unit_interval(double v, const char *field, pt_diag *diag)
{
    if (!isfinite(v) || v < 0.0 || v > 1.0)
        return pt_diag_fail_value(diag, isfinite(v) ? PT_ERR_OUT_OF_RANGE : PT_ERR_NOT_FINITE, field,
                                  "must lie between 0 and 1", v, "0 <= value <= 1");
    return PT_OK;
}


pt_status pti_need_range(double v, double lo, double hi, const char *field, const char *expected, pt_diag *diag)
{
    if (!isfinite(v)) return pt_diag_fail_value(diag, PT_ERR_NOT_FINITE, field, "must be a finite number", v, expected);
    if (v < lo || v > hi) return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, field, "out of range", v, expected);
    return PT_OK;
}

pt_status pti_check_curve(const pt_curve *c, const char *name, const char *xname,
                             const char *yname, int min_points, pt_diag *diag)
{
    char field[PT_DIAG_FIELD_MAX];
    size_t n = strlen(name);
    if (n + strlen(xname) + 2 >= sizeof field || n + strlen(yname) + 2 >= sizeof field)
        return PT_ERR_INVALID_ARG;
    if (c->n < min_points || c->n > PT_MAX_CURVE) {
        memcpy(field, name, n + 1);
        return pt_diag_fail_value(diag, PT_ERR_SIZE, field, "wrong number of points", (double)c->n,
                                  min_points >= 2 ? "2 to 64 points" : "up to 64 points");
    }
    memcpy(field, name, n);
    field[n] = '.';
    strcpy(field + n + 1, xname);
    PTI_CHECK(pt_axis_validate(c->x, c->n, field, diag));
    strcpy(field + n + 1, yname);
    for (int i = 0; i < c->n; i++) {
        if (!isfinite(c->y[i])) {
            pt_diag_fail_value(diag, PT_ERR_NOT_FINITE, NULL, "must be a finite number", c->y[i], "finite");
            pt_diag_set_field_index(diag, field, i, NULL);
            return PT_ERR_NOT_FINITE;
        }
    }
    return PT_OK;
}

pt_status pti_check_curve_values(const pt_curve *c, const char *field, int allow_zero, const char *reason,
                                 const char *expected, pt_diag *diag)
{
    for (int i = 0; i < c->n; i++) {
        double y = c->y[i];
        if (allow_zero ? !(y >= 0.0) : !(y > 0.0)) {
            pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, NULL, reason, y, expected);
            pt_diag_set_field_index(diag, field, i, NULL);
            return PT_ERR_OUT_OF_RANGE;
        }
    }
    return PT_OK;
}

pt_status pti_check_grid(const pt_grid *g, const char *field, pt_diag *diag)
{
    if (g->nx == 0 && g->ny == 0) return PT_OK;
    if (g->nx < 2 || g->ny < 2 || !g->x || !g->y || !g->z)
        return pt_diag_fail(diag, PT_ERR_SIZE, field, "a map needs at least 2 x 2 points", ">= 2 x 2");
    pt_status st = pt_axis_validate(g->x, g->nx, "x", diag);
    if (st == PT_OK) st = pt_axis_validate(g->y, g->ny, "y", diag);
    if (st == PT_OK) {
        for (int k = 0; k < g->nx * g->ny; k++) {
            if (!isfinite(g->z[k])) {
                st = pt_diag_fail(diag, PT_ERR_NOT_FINITE, "z", "map value must be finite", "finite");
                break;
            }
        }
    }
    if (st != PT_OK) pt_diag_prefix_field(diag, field);
    return st;
}

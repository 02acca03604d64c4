/* table.c - 1-D and 2-D look-up tables.
 *
 * Data structure: each table owns copies of its axes and values in one allocation per array.
 * Invariant after create: n >= 2, every value finite, axes strictly increasing. The hot path
 * relies on that invariant and checks nothing but the query.
 *
 * Interval search (the inline functions of pt_table.h): the hint holds the interval i with x[i] <= q < x[i+1] found last time. The
 * next query first tests that interval and its two neighbours (the common case when a
 * simulation steps through time), then bisects. Out-of-range queries are classified before the
 * search, counted in the hint, and then clamped, extrapolated from the edge interval, or
 * answered with NaN according to the table's policy.
 */
#include "pt/pt_table.h"
#include "pt/pt_alloc.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

pt_status pt_axis_validate(const double *axis, int n, const char *name, pt_diag *diag)
{
    for (int i = 0; i < n; i++) {
        if (!isfinite(axis[i])) {
            pt_diag_fail(diag, PT_ERR_NOT_FINITE, NULL, "must be a finite number", "finite");
            pt_diag_set_field_index(diag, name, i, NULL);
            return PT_ERR_NOT_FINITE;
        }
        if (i > 0 && !(axis[i] > axis[i - 1])) {
            pt_diag_fail_value(diag, PT_ERR_NOT_MONOTONIC, NULL, "axis must be strictly increasing",
                               axis[i], "a value above the previous breakpoint");
            pt_diag_set_field_index(diag, name, i, NULL);
            return PT_ERR_NOT_MONOTONIC;
        }
    }
    return PT_OK;
}

static pt_status check_values(const double *v, int n, const char *name, pt_diag *diag)
{
    for (int i = 0; i < n; i++) {
        if (!isfinite(v[i])) {
            pt_diag_fail(diag, PT_ERR_NOT_FINITE, NULL, "must be a finite number", "finite");
            pt_diag_set_field_index(diag, name, i, NULL);
            return PT_ERR_NOT_FINITE;
        }
    }
    return PT_OK;
}

static double *copy_array(const double *src, int n)
{
    double *dst = pt_malloc((size_t)n * sizeof *dst);
    if (dst) memcpy(dst, src, (size_t)n * sizeof *dst);
    return dst;
}

pt_status pt_table1d_create(int n, const double *x, const double *y, pt_oor_policy policy,
                            pt_table1d **out, pt_diag *diag)
{
    if (!out) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "", "output pointer is NULL", NULL);
    *out = NULL;
    if (n < 2)
        return pt_diag_fail_value(diag, PT_ERR_SIZE, "x", "a table needs at least two points",
                                  (double)n, ">= 2 points");
    if (!x || !y) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "", "NULL data", NULL);
    if (policy < PT_OOR_CLAMP || policy > PT_OOR_ERROR)
        return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "policy", "unknown out-of-range policy",
                            "clamp, extrapolate or error");
    pt_status st = pt_axis_validate(x, n, "x", diag);
    if (st == PT_OK) st = check_values(y, n, "y", diag);
    if (st != PT_OK) return st;

    pt_table1d *t = pt_calloc(1, sizeof *t);
    if (!t) return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    t->n = n;
    t->policy = policy;
    t->x = copy_array(x, n);
    t->y = copy_array(y, n);
    if (!t->x || !t->y) {
        pt_table1d_destroy(t);
        return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    }
    *out = t;
    return PT_OK;
}

void pt_table1d_destroy(pt_table1d *table)
{
    if (!table) return;
    pt_free(table->x);
    pt_free(table->y);
    pt_free(table);
}

double pt_table1d_eval(const pt_table1d *t, double x, pt_table_hint *hint)
{
    pt_table_hint local = {0, 0, 0}; /* no hint: bisect from interval 0, count nothing */
    return pt_table1d_eval_hinted(t, x, hint ? hint : &local);
}

pt_status pt_table1d_eval_checked(const pt_table1d *t, double x, pt_table_hint *hint, double *out)
{
    if (isnan(x)) {
        *out = NAN;
        return PT_ERR_NOT_FINITE;
    }
    *out = pt_table1d_eval(t, x, hint);
    if (isnan(*out)) return PT_ERR_OUT_OF_RANGE;
    return PT_OK;
}

pt_status pt_table2d_create(int nx, const double *x, int ny, const double *y, const double *z,
                            pt_oor_policy policy, pt_table2d **out, pt_diag *diag)
{
    if (!out) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "", "output pointer is NULL", NULL);
    *out = NULL;
    if (nx < 2)
        return pt_diag_fail_value(diag, PT_ERR_SIZE, "x", "a table needs at least two points per axis",
                                  (double)nx, ">= 2 points");
    if (ny < 2)
        return pt_diag_fail_value(diag, PT_ERR_SIZE, "y", "a table needs at least two points per axis",
                                  (double)ny, ">= 2 points");
    if (!x || !y || !z) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "", "NULL data", NULL);
    if (policy < PT_OOR_CLAMP || policy > PT_OOR_ERROR)
        return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "policy", "unknown out-of-range policy",
                            "clamp, extrapolate or error");
    pt_status st = pt_axis_validate(x, nx, "x", diag);
    if (st == PT_OK) st = pt_axis_validate(y, ny, "y", diag);
    if (st != PT_OK) return st;
    for (int i = 0; i < nx; i++) {
        for (int j = 0; j < ny; j++) {
            if (!isfinite(z[i * ny + j])) {
                pt_diag_fail(diag, PT_ERR_NOT_FINITE, NULL, "must be a finite number", "finite");
                if (diag) {
                    char prefix[PT_DIAG_FIELD_MAX];
                    pt_diag_set_field_index(diag, "z", i, NULL);
                    memcpy(prefix, diag->field, sizeof prefix);
                    pt_diag_set_field_index(diag, prefix, j, NULL);
                }
                return PT_ERR_NOT_FINITE;
            }
        }
    }
    pt_table2d *t = pt_calloc(1, sizeof *t);
    if (!t) return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    t->nx = nx;
    t->ny = ny;
    t->policy = policy;
    t->x = copy_array(x, nx);
    t->y = copy_array(y, ny);
    t->z = copy_array(z, nx * ny);
    if (!t->x || !t->y || !t->z) {
        pt_table2d_destroy(t);
        return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    }
    *out = t;
    return PT_OK;
}

void pt_table2d_destroy(pt_table2d *table)
{
    if (!table) return;
    pt_free(table->x);
    pt_free(table->y);
    pt_free(table->z);
    pt_free(table);
}

double pt_table2d_eval(const pt_table2d *t, double x, double y, pt_table_hint *hint)
{
    pt_table_hint local = {0, 0, 0};
    return pt_table2d_eval_hinted(t, x, y, hint ? hint : &local);
}

pt_status pt_table2d_eval_checked(const pt_table2d *t, double x, double y, pt_table_hint *hint,
                                  double *out)
{
    if (isnan(x) || isnan(y)) {
        *out = NAN;
        return PT_ERR_NOT_FINITE;
    }
    *out = pt_table2d_eval(t, x, y, hint);
    if (isnan(*out)) return PT_ERR_OUT_OF_RANGE;
    return PT_OK;
}

void pt_table2d_range(const pt_table2d *t, double *min_value, double *max_value)
{
    double lo = t->z[0], hi = t->z[0];
    for (int k = 1; k < t->nx * t->ny; k++) {
        if (t->z[k] < lo) lo = t->z[k];
        if (t->z[k] > hi) hi = t->z[k];
    }
    if (min_value) *min_value = lo;
    if (max_value) *max_value = hi;
}

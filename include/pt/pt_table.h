/* pt_table.h - validated 1-D and 2-D look-up tables with per-caller hints.
 *
 * A table is created once from caller data, which it copies and validates: finite values,
 * strictly increasing axes, at least two points per axis. After creation it is immutable and
 * may be shared by any number of threads. Each caller keeps its own pt_table_hint, which
 * remembers the last interval so a slowly moving query costs O(1) (a step to the neighbouring
 * interval), and falls back to bisection, O(log n), for a jump.
 *
 * Out-of-range queries follow the table's policy:
 *   PT_OOR_CLAMP        the value at the nearest edge (the query is clamped to the axis range);
 *   PT_OOR_EXTRAPOLATE  linear extrapolation from the edge interval;
 *   PT_OOR_ERROR        NaN, and pt_table*_eval_checked returns PT_ERR_OUT_OF_RANGE.
 * Whatever the policy, the hint counts every out-of-range query in out_of_range_count, so a
 * simulation can report how often it left a map.
 */
#ifndef PT_TABLE_H
#define PT_TABLE_H

#include "pt/pt_export.h"

#include <math.h>
#include <stddef.h>

#include "pt/pt_status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum pt_oor_policy {
    PT_OOR_CLAMP = 0,
    PT_OOR_EXTRAPOLATE = 1,
    PT_OOR_ERROR = 2
} pt_oor_policy;

/* Per-caller search state. Initialise with pt_table_hint_init or zero it. */
typedef struct pt_table_hint {
    int ix;                  /* last interval on the first axis */
    int iy;                  /* last interval on the second axis (2-D only) */
    long out_of_range_count; /* queries that fell outside an axis */
} pt_table_hint;

/* Read-only after creation; members are public for inspection (plots, reports). */
typedef struct pt_table1d {
    int n;
    double *x; /* n strictly increasing breakpoints */
    double *y; /* n values */
    pt_oor_policy policy;
} pt_table1d;

typedef struct pt_table2d {
    int nx, ny;
    double *x; /* nx strictly increasing breakpoints of the first axis */
    double *y; /* ny strictly increasing breakpoints of the second axis */
    double *z; /* nx*ny values, z[i*ny + j] at (x[i], y[j]) */
    pt_oor_policy policy;
} pt_table2d;

static inline void pt_table_hint_init(pt_table_hint *hint)
{
    hint->ix = 0;
    hint->iy = 0;
    hint->out_of_range_count = 0;
}

/* Creates a 1-D table from n >= 2 points, copying x and y. *out receives the table (owned by
 * the caller, free with pt_table1d_destroy). Returns PT_ERR_SIZE (n < 2), PT_ERR_NOT_FINITE,
 * PT_ERR_NOT_MONOTONIC (the field is "x[i]" or "y[i]"), PT_ERR_INVALID_ARG, PT_ERR_NO_MEMORY. */
PT_API pt_status pt_table1d_create(int n, const double *x, const double *y, pt_oor_policy policy,
                                   pt_table1d **out, pt_diag *diag);
PT_API void pt_table1d_destroy(pt_table1d *table);

/* Linear interpolation at x. hint may be NULL (then every call bisects and nothing is counted).
 * Under PT_OOR_ERROR an out-of-range query returns NaN. */
PT_API double pt_table1d_eval(const pt_table1d *table, double x, pt_table_hint *hint);

/* As pt_table1d_eval; returns PT_ERR_OUT_OF_RANGE under PT_OOR_ERROR and PT_ERR_NOT_FINITE for a
 * NaN query, PT_OK otherwise. */
PT_API pt_status pt_table1d_eval_checked(const pt_table1d *table, double x, pt_table_hint *hint,
                                         double *out);

/* Creates a 2-D table; z is x-major: z[i*ny + j]. Same validation and errors as 1-D, with the
 * field "x[i]", "y[j]" or "z[i][j]". */
PT_API pt_status pt_table2d_create(int nx, const double *x, int ny, const double *y, const double *z,
                                   pt_oor_policy policy, pt_table2d **out, pt_diag *diag);
PT_API void pt_table2d_destroy(pt_table2d *table);

/* Bilinear interpolation at (x, y). */
PT_API double pt_table2d_eval(const pt_table2d *table, double x, double y, pt_table_hint *hint);
PT_API pt_status pt_table2d_eval_checked(const pt_table2d *table, double x, double y,
                                         pt_table_hint *hint, double *out);

/* Smallest and largest value of the table (for plots and validation). */
PT_API void pt_table2d_range(const pt_table2d *table, double *min_value, double *max_value);

/* Validates that an axis of n values is finite and strictly increasing. On failure the field
 * is name[i]. Used by every model that keeps its own breakpoints. */
PT_API pt_status pt_axis_validate(const double *axis, int n, const char *name, pt_diag *diag);

/* ---- inline evaluation -------------------------------------------------------------------
 * The implementation of pt_table1d_eval and pt_table2d_eval, exposed for hot loops that want
 * the look-up inlined (the drive-cycle loops). hint must not be NULL. Same results, bit for bit,
 * as the out-of-line functions. */
#if defined(__GNUC__)
#define PT_TABLE_INLINE static inline __attribute__((always_inline))
#else
#define PT_TABLE_INLINE static inline
#endif

/* Interval i in [0, n-2] with axis[i] <= q <= axis[i+1], for q inside the axis range: the
 * hinted interval and its neighbours first, then bisection. */
PT_TABLE_INLINE int pt_table_find_interval(const double *axis, int n, double q, int guess)
{
    int last = n - 2;
    if (guess < 0 || guess > last) guess = 0;
    if (q >= axis[guess] && q <= axis[guess + 1]) return guess;
    if (guess < last && q > axis[guess + 1] && q <= axis[guess + 2]) return guess + 1;
    if (guess > 0 && q < axis[guess] && q >= axis[guess - 1]) return guess - 1;
    int lo = 0, hi = last;
    while (lo < hi) {
        int mid = lo + (hi - lo + 1) / 2;
        if (axis[mid] <= q)
            lo = mid;
        else
            hi = mid - 1;
    }
    return lo;
}

/* Locates q on an axis: returns 0 inside, 1 outside; *i is the interval to use, *qq the query
 * to use (clamped under PT_OOR_CLAMP). */
PT_TABLE_INLINE int pt_table_locate(const double *axis, int n, double q, pt_oor_policy policy, int guess, int *i,
                                    double *qq)
{
    if (q < axis[0]) {
        *i = 0;
        *qq = policy == PT_OOR_CLAMP ? axis[0] : q;
        return 1;
    }
    if (q > axis[n - 1]) {
        *i = n - 2;
        *qq = policy == PT_OOR_CLAMP ? axis[n - 1] : q;
        return 1;
    }
    *i = pt_table_find_interval(axis, n, q, guess);
    *qq = q;
    return 0;
}

PT_TABLE_INLINE double pt_table1d_eval_hinted(const pt_table1d *t, double x, pt_table_hint *hint)
{
    if (isnan(x)) return NAN;
    int i;
    double q;
    int outside = pt_table_locate(t->x, t->n, x, t->policy, hint->ix, &i, &q);
    hint->ix = i;
    hint->out_of_range_count += outside;
    if (outside && t->policy == PT_OOR_ERROR) return NAN;
    double x0 = t->x[i], x1 = t->x[i + 1];
    double s = (q - x0) / (x1 - x0);
    return t->y[i] + s * (t->y[i + 1] - t->y[i]);
}

PT_TABLE_INLINE double pt_table2d_eval_hinted(const pt_table2d *t, double x, double y, pt_table_hint *hint)
{
    if (isnan(x) || isnan(y)) return NAN;
    int i, j;
    double qx, qy;
    int out_x = pt_table_locate(t->x, t->nx, x, t->policy, hint->ix, &i, &qx);
    int out_y = pt_table_locate(t->y, t->ny, y, t->policy, hint->iy, &j, &qy);
    hint->ix = i;
    hint->iy = j;
    hint->out_of_range_count += (out_x | out_y);
    if ((out_x | out_y) && t->policy == PT_OOR_ERROR) return NAN;
    double sx = (qx - t->x[i]) / (t->x[i + 1] - t->x[i]);
    double sy = (qy - t->y[j]) / (t->y[j + 1] - t->y[j]);
    const double *r0 = t->z + (size_t)i * (size_t)t->ny + j;
    const double *r1 = r0 + t->ny;
    double a = r0[0] + sy * (r0[1] - r0[0]);
    double b = r1[0] + sy * (r1[1] - r1[0]);
    return a + sx * (b - a);
}

#ifdef __cplusplus
}
#endif
#endif

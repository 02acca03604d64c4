/* def_check.h - the value checks every *_def_validate function shares (internal).
 *
 * Each check returns PT_OK or fails diag with the field path given, the offending value and
 * what was expected, in the one form every validation error takes.
 */
#ifndef PTI_DEF_CHECK_H
#define PTI_DEF_CHECK_H

#include "pt/pt_def.h"
#include "pt/pt_status.h"

pt_status pti_need_positive(double v, const char *field, pt_diag *diag);     /* finite, > 0 */
pt_status pti_need_nonneg(double v, const char *field, pt_diag *diag);       /* finite, >= 0 */
pt_status pti_need_finite(double v, const char *field, pt_diag *diag);
pt_status pti_need_fraction(double v, const char *field, pt_diag *diag);     /* 0 < v <= 1 */
pt_status pti_need_unit_interval(double v, const char *field, pt_diag *diag); /* 0 <= v <= 1 */
/* finite and lo <= v <= hi ("out of range", expected as given) */
pt_status pti_need_range(double v, double lo, double hi, const char *field, const char *expected, pt_diag *diag);

/* A curve: min_points..PT_MAX_CURVE points, x strictly increasing, y finite; field names
 * "<name>.<xname>[i]" and "<name>.<yname>[i]". */
pt_status pti_check_curve(const pt_curve *c, const char *name, const char *xname, const char *yname,
                          int min_points, pt_diag *diag);
/* The y values of a curve: each > 0 (allow_zero 0) or >= 0 (allow_zero 1); fails with reason and
 * expected (static strings) at "<field>[i]". */
pt_status pti_check_curve_values(const pt_curve *c, const char *field, int allow_zero, const char *reason,
                                 const char *expected, pt_diag *diag);
/* A grid: absent (0 x 0), or at least 2 x 2 with increasing axes and finite values. */
pt_status pti_check_grid(const pt_grid *g, const char *field, pt_diag *diag);

#define PTI_CHECK(expr)                                                                          \
    do {                                                                                         \
        pt_status st_ = (expr);                                                                  \
        if (st_ != PT_OK) return st_;                                                            \
    } while (0)

#endif

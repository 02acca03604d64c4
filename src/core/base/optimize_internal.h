/* optimize_internal.h - pt_golden_section as a static inline function (not installed), for the
 * callers whose objective is cheap and called in a model's inner loop (the Magic Formula peak in
 * a tyre-slip right-hand side): with the callback known at the call site the compiler inlines
 * it, so the search costs what a hand-written copy would. optimize.c's pt_golden_section is this
 * function; see pt_optimize.h for the contract. */
#ifndef PT_OPTIMIZE_INTERNAL_H
#define PT_OPTIMIZE_INTERNAL_H

#include "pt/pt_optimize.h"

static inline double pt_golden_section_(pt_scalar_fn f, void *user, int maximize, int iters, double *a_io,
                                        double *b_io, double *best_x, double *best_f)
{
    const double g = 0.6180339887498949;
    double a = *a_io, b = *b_io;
    double x1 = b - g * (b - a), x2 = a + g * (b - a);
    double f1 = f(x1, user), f2 = f(x2, user);
    for (int it = 0; it < iters; it++) {
        if (best_f) {
            /* the caller's sense of better, strictly */
            if (maximize ? f1 > *best_f : f1 < *best_f) *best_f = f1, *best_x = x1;
            if (maximize ? f2 > *best_f : f2 < *best_f) *best_f = f2, *best_x = x2;
        }
        /* keep the left part [a, x2] when x1 is better (minimum: f1 < f2; maximum: !(f1 < f2)) */
        if ((f1 < f2) != (maximize != 0)) {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - g * (b - a);
            f1 = f(x1, user);
        } else {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + g * (b - a);
            f2 = f(x2, user);
        }
    }
    *a_io = a;
    *b_io = b;
    return 0.5 * (a + b);
}

#endif

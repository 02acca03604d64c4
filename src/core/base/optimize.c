/* optimize.c - golden-section search and the forward-difference least-squares Jacobian
 * (pt_optimize.h).
 *
 * Golden section (Kiefer 1953; Press et al., Numerical Recipes, "golden section search in one
 * dimension"): with g = (sqrt 5 - 1)/2 the interior points of [a, b] are b - g (b - a) and
 * a + g (b - a); after a reduction one of them is an interior point of the new bracket, so each
 * iteration costs one evaluation and shrinks the bracket by g. The points are recomputed from
 * the bracket each time (not carried as a + b - x), so their round-off does not accumulate.
 * The Jacobian is the plain forward difference; its truncation error is O(h) and its round-off
 * O(eps |r| / h), so h ~ sqrt(eps) |p| balances the two.
 */
#include "pt/pt_optimize.h"

#include <string.h>

double pt_golden_section(pt_scalar_fn f, void *user, int maximize, int iters, double *a_io, double *b_io,
                         double *best_x, double *best_f)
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

int pt_lsq_jacobian_fd(pt_residual_fn res, void *user, int n_res, int n_par, const double *p, const double *r0,
                       const double *h, double *p_work, double *r_work, double *jac)
{
    memcpy(p_work, p, (size_t)n_par * sizeof *p);
    for (int k = 0; k < n_par; k++) {
        p_work[k] = p[k] + h[k];
        int rc = res(p_work, r_work, user);
        p_work[k] = p[k];
        if (rc != 0) return rc;
        for (int i = 0; i < n_res; i++) jac[(size_t)i * (size_t)n_par + (size_t)k] = (r_work[i] - r0[i]) / h[k];
    }
    return 0;
}

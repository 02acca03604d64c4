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
#include "optimize_internal.h"

#include <string.h>

double pt_golden_section(pt_scalar_fn f, void *user, int maximize, int iters, double *a_io, double *b_io,
                         double *best_x, double *best_f)
{
    return pt_golden_section_(f, user, maximize, iters, a_io, b_io, best_x, best_f);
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

/* pt_optimize.h - small generic numerics: a golden-section search for the extremum of a
 * unimodal function on a bracket, and the forward-difference Jacobian of a least-squares
 * residual.
 *
 * Both take the function as a callback with a user context and allocate nothing (the caller
 * passes any scratch), so they can run inside other numerics.
 */
#ifndef PT_OPTIMIZE_H
#define PT_OPTIMIZE_H

#include "pt/pt_export.h"

#ifdef __cplusplus
extern "C" {
#endif

/* f(x); pure (called in an order the search chooses). */
typedef double (*pt_scalar_fn)(double x, void *user);

/* Golden-section search for the minimum (maximize = 0) or maximum (maximize = 1) of f on the
 * bracket [*a, *b]: interior points x1 = b - g (b - a), x2 = a + g (b - a), g = (sqrt 5 - 1)/2;
 * each of the iters reductions keeps the sub-bracket on the better side (ties keep [x1, b] when
 * minimising, [a, x2] when maximising) and evaluates f once. The bracket shrinks by g per
 * iteration, so iters = ceil(ln(w0 / w) / ln(1/g)) reaches a width w from w0 (about 4.8
 * iterations per decade). On return [*a, *b] is the final bracket and the result is its
 * midpoint (not evaluated). 2 + iters evaluations.
 * best_x, best_f (both NULL or both non-NULL): on entry a point the caller knows and its value
 * (e.g. the best point of a coarse scan, or +-INFINITY); on return the better of it and the
 * interior points compared before each reduction (strictly better only: the earlier point
 * wins ties). This keeps a good point when part of the bracket is infeasible (f = +-INFINITY
 * there) and the search is not unimodal. */
PT_API double pt_golden_section(pt_scalar_fn f, void *user, int maximize, int iters, double *a, double *b,
                                double *best_x, double *best_f);

/* Residuals r (n_res values) of the parameters p; returns 0, or non-zero to stop. */
typedef int (*pt_residual_fn)(const double *p, double *r, void *user);

/* Forward-difference Jacobian of a residual at p: jac[i * n_par + k] = (r_i(p + h_k e_k) -
 * r0_i) / h_k (row-major, n_res x n_par), where r0 = r(p) is given and h (n_par steps, non-zero)
 * is the caller's choice (for instance 1e-6 (|p_k| + scale_k), about the square root of the
 * machine epsilon relative). p_work (n_par) and r_work (n_res) are scratch. n_par residual
 * calls. Returns 0 or the first non-zero return of the residual. */
PT_API int pt_lsq_jacobian_fd(pt_residual_fn res, void *user, int n_res, int n_par, const double *p, const double *r0,
                              const double *h, double *p_work, double *r_work, double *jac);

#ifdef __cplusplus
}
#endif
#endif

/* linalg.c - the dense linear algebra of the mechanics engine, on LAPACK (column-major).
 *
 * The kinematic constraints of one mode are rows A v = r (m x n). Their null space N (the free
 * motions, orthonormal columns) and pseudo-inverse A+ (a particular motion for the prescribed
 * speeds) come from one singular value decomposition A = U S V^T: the rank is the number of
 * singular values above 1e-10 of the largest (the constraint coefficients are ratios of order
 * one), N the last n - rank columns of V, A+ = V_r S_r^-1 U_r^T. A rank below m means
 * dependent constraints: an over-constrained loop. Workspace sizes are queried once.
 */
#include "mech_internal.h"
#include "pt/pt_alloc.h"

#include <lapacke.h>
#include <math.h>
#include <string.h>

_Static_assert(sizeof(lapack_int) == sizeof(int), "LAPACK with 32-bit integers");

int pti_mech_svd_lwork(int n_max, int m_max)
{
    int mm = m_max > 0 ? m_max : 1, nn = n_max > 0 ? n_max : 1;
    double q = 0.0, dummy = 0.0;
    lapack_int info = LAPACKE_dgesvd_work(LAPACK_COL_MAJOR, 'A', 'A', mm, nn, &dummy, mm, &dummy, &dummy, mm,
                                          &dummy, nn, &q, -1);
    int lw = info == 0 ? (int)q : 0;
    int alt = 5 * (mm + nn) + mm * nn;
    return lw > alt ? lw : alt;
}

int pti_mech_constraint_space(int n, int m, const double *a, double *s, double *scratch, double *work, int lwork,
                              double *null_space, double *pinv)
{
    if (m == 0) {
        memset(null_space, 0, (size_t)n * (size_t)n * sizeof *null_space);
        for (int i = 0; i < n; i++) null_space[i + (size_t)i * n] = 1.0;
        return 0;
    }
    /* scratch: A copy (m x n), U (m x m), VT (n x n) */
    double *ac = scratch, *u = ac + (size_t)m * n, *vt = u + (size_t)m * m;
    memcpy(ac, a, (size_t)m * (size_t)n * sizeof *a);
    lapack_int info = LAPACKE_dgesvd_work(LAPACK_COL_MAJOR, 'A', 'A', m, n, ac, m, s, u, m, vt, n, work, lwork);
    if (info != 0) return -1;
    int k = m < n ? m : n, rank = 0;
    double tol = 1e-10 * (k > 0 ? s[0] : 0.0);
    for (int i = 0; i < k; i++)
        if (s[i] > tol) rank++;
    /* N: rows rank..n-1 of VT, as columns */
    int d = n - rank;
    for (int j = 0; j < d; j++)
        for (int i = 0; i < n; i++) null_space[i + (size_t)j * n] = vt[(rank + j) + (size_t)i * n];
    /* A+ (n x m) = V_r S_r^-1 U_r^T */
    for (int j = 0; j < m; j++)
        for (int i = 0; i < n; i++) {
            double acc = 0.0;
            for (int r = 0; r < rank; r++) acc += vt[r + (size_t)i * n] * u[j + (size_t)r * m] / s[r];
            pinv[i + (size_t)j * n] = acc;
        }
    return rank;
}

int pti_mech_lu(int n, double *a, int *ipiv)
{
    if (n == 0) return 0;
    double amax = 0.0;
    for (size_t i = 0; i < (size_t)n * (size_t)n; i++) amax = fmax(amax, fabs(a[i]));
    lapack_int *piv = (lapack_int *)ipiv;
    lapack_int info = LAPACKE_dgetrf_work(LAPACK_COL_MAJOR, n, n, a, n, piv);
    if (info < 0) return -1;
    if (info > 0) return 1;
    for (int i = 0; i < n; i++)
        if (!(fabs(a[i + (size_t)i * n]) > 1e-12 * amax)) return 1;
    return 0;
}

/* the triangular solves of pti_mech_lu's factors by hand: the systems are small and solved at
 * every right-hand side, where a LAPACK call costs more than the arithmetic */
void pti_mech_lu_solve(int n, const double *lu, const int *ipiv, double *b)
{
    for (int i = 0; i < n; i++) {
        int p = ipiv[i] - 1;
        if (p != i) {
            double t = b[i];
            b[i] = b[p];
            b[p] = t;
        }
    }
    for (int j = 0; j < n; j++) {
        double bj = b[j];
        if (bj != 0.0)
            for (int i = j + 1; i < n; i++) b[i] -= lu[i + (size_t)j * n] * bj;
    }
    for (int j = n - 1; j >= 0; j--) {
        b[j] /= lu[j + (size_t)j * n];
        double bj = b[j];
        if (bj != 0.0)
            for (int i = 0; i < j; i++) b[i] -= lu[i + (size_t)j * n] * bj;
    }
}

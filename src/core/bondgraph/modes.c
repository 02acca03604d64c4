/* modes.c - eigenvalues with their right eigenvectors (mode shapes) of a linear model's A.
 *
 * LAPACK dgeev on the column-major copy of the row-major A (so A itself, not its transpose,
 * whose right eigenvectors would be A's left ones). dgeev stores a complex pair lambda_j,
 * lambda_j+1 = conj(lambda_j) (positive imaginary part first) as the columns v_j = vr[:, j] +
 * i vr[:, j+1] and v_j+1 = conj(v_j), each of unit 2-norm with its largest component real. The
 * order is pt_bg_eigenvalues' own (one definition of it): its sorted eigenvalues, each matched to
 * the nearest unused one of this dgeev call (the two calls agree to rounding), whose vector goes
 * to that column.
 */
#include "pt/pt_alloc.h"
#include "pt/pt_driveline.h"

#include <lapacke.h>
#include <math.h>
#include <string.h>

pt_status pt_bg_eigenvectors(int n, const double *a, double *re, double *im, double *vr_re, double *vr_im,
                             pt_diag *diag)
{
    if (n < 0 || (n > 0 && (!a || !re || !im || !vr_re || !vr_im)))
        return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "a", "needs n >= 0 and its arrays", NULL);
    if (n == 0) return PT_OK;
    size_t nn = (size_t)n;
    double q = 0.0, dummy = 0.0;
    lapack_int info =
        LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'V', n, &dummy, n, re, im, &dummy, 1, &dummy, n, &q, -1);
    int lwork = info == 0 && q >= 4.0 * n ? (int)q : 4 * n;
    double *work = pt_malloc((2 * nn * nn + 2 * nn + (size_t)lwork) * sizeof *work);
    unsigned char *used = pt_calloc(nn, 1);
    if (!work || !used) {
        pt_free(work);
        pt_free(used);
        return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    }
    double *ac = work + lwork, *vr = ac + nn * nn, *sre = vr + nn * nn, *sim = sre + nn;
    for (size_t i = 0; i < nn; i++)
        for (size_t j = 0; j < nn; j++) ac[i + j * nn] = a[i * nn + j];
    info = LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'V', n, ac, n, re, im, &dummy, 1, vr, n, work, lwork);
    pt_status st = info == 0 ? pt_bg_eigenvalues(n, a, sre, sim, diag)
                             : pt_diag_fail(diag, PT_ERR_SOLVER, "a", "the eigenvalue iteration did not converge", NULL);
    if (st == PT_OK) {
        /* each sorted eigenvalue takes the nearest unused one of this call, with its vector */
        for (size_t k = 0; k < nn; k++) {
            size_t best = nn;
            double dist = 0.0;
            for (size_t j = 0; j < nn; j++) {
                if (used[j]) continue;
                double dj = hypot(re[j] - sre[k], im[j] - sim[k]);
                if (best == nn || dj < dist) best = j, dist = dj;
            }
            used[best] = 1;
            /* a pair's columns: the real part at its first index, the imaginary part after it; the
             * second of the pair (negative imaginary part) is the conjugate */
            size_t col = im[best] < 0.0 ? best - 1 : best;
            double sign = im[best] > 0.0 ? 1.0 : (im[best] < 0.0 ? -1.0 : 0.0);
            for (size_t i = 0; i < nn; i++) {
                vr_re[i * nn + k] = vr[i + col * nn];
                vr_im[i * nn + k] = sign != 0.0 ? sign * vr[i + (col + 1) * nn] : 0.0;
            }
        }
        for (size_t k = 0; k < nn; k++) re[k] = sre[k], im[k] = sim[k];
    }
    pt_free(used);
    pt_free(work);
    return st;
}

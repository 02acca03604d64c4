/* modes.c - eigenvalues with their right eigenvectors (mode shapes) of a linear model's A.
 *
 * LAPACK dgeev on the column-major copy of the row-major A (so A itself, not its transpose,
 * whose right eigenvectors would be A's left ones). dgeev stores a complex pair lambda_j,
 * lambda_j+1 = conj(lambda_j) (positive imaginary part first) as the columns v_j = vr[:, j] +
 * i vr[:, j+1] and v_j+1 = conj(v_j), each of unit 2-norm with its largest component real. The
 * pairs (value, vector) are then sorted with the key of pt_bg_eigenvalues (modulus, then
 * imaginary part, then real part), so an index means the same eigenvalue in both.
 */
#include "pt/pt_alloc.h"
#include "pt/pt_driveline.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct eigv {
    double re, im;
    int col;  /* dgeev's column of the vector's real part */
    int sign; /* +1: imaginary part in col + 1; -1: its negative in col (the conjugate) */
} eigv;

static int by_modulus(const void *pa, const void *pb)
{
    const eigv *a = pa, *b = pb;
    double ma = hypot(a->re, a->im), mb = hypot(b->re, b->im);
    if (ma != mb) return ma < mb ? -1 : 1;
    if (a->im != b->im) return a->im < b->im ? -1 : 1;
    if (a->re != b->re) return a->re < b->re ? -1 : 1;
    return 0;
}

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
    double *work = pt_malloc((2 * nn * nn + (size_t)lwork) * sizeof *work);
    eigv *sorted = pt_malloc(nn * sizeof *sorted);
    if (!work || !sorted) {
        pt_free(work);
        pt_free(sorted);
        return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    }
    double *ac = work + lwork, *vr = ac + nn * nn;
    for (size_t i = 0; i < nn; i++)
        for (size_t j = 0; j < nn; j++) ac[i + j * nn] = a[i * nn + j];
    info = LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'V', n, ac, n, re, im, &dummy, 1, vr, n, work, lwork);
    if (info == 0) {
        for (int j = 0; j < n; j++) {
            sorted[j] = (eigv){re[j], im[j], j, 0};
            if (im[j] > 0.0 && j + 1 < n) {
                sorted[j].sign = 1;
                sorted[j + 1] = (eigv){re[j + 1], im[j + 1], j, -1};
                j++;
            }
        }
        qsort(sorted, nn, sizeof *sorted, by_modulus);
        for (size_t k = 0; k < nn; k++) {
            const eigv *e = &sorted[k];
            re[k] = e->re, im[k] = e->im;
            for (size_t i = 0; i < nn; i++) {
                vr_re[i * nn + k] = vr[i + (size_t)e->col * nn];
                vr_im[i * nn + k] = e->sign ? e->sign * vr[i + (size_t)(e->col + 1) * nn] : 0.0;
            }
        }
    }
    pt_free(sorted);
    pt_free(work);
    return info == 0 ? PT_OK : pt_diag_fail(diag, PT_ERR_SOLVER, "a", "the eigenvalue iteration did not converge", NULL);
}

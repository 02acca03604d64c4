/* lsim.c - the exact discrete-time solution of a linear model dx/dt = A x + B u whose input is
 * linear over each step, u(t + tau) = u0 + u1 tau (a step or a ramp is, between its breaks).
 *
 * With z = [x; u; u1] the system is dz/dt = M z, M = [[A, B, 0], [0, 0, I], [0, 0, 0]] (size
 * n + 2m), so z(h) = e^(M h) z(0), whose first block row is [phi, gamma0, gamma1] with
 *   phi = e^(A h),  gamma0 = int_0^h e^(A s) ds B,  gamma1 = int_0^h e^(A (h - s)) B s ds
 * (Van Loan, "Computing integrals involving the matrix exponential", 1978). e^(M h) by scaling
 * and squaring: M h / 2^s with 1-norm <= 1/4, its Taylor series to order 16 (the remainder below
 * (1/4)^17 / 17! ~ 1e-25 of the norm), then s squarings.
 */
#include "lsim_internal.h"
#include "pt/pt_alloc.h"
#include "pt/pt_driveline.h"

#include <math.h>
#include <string.h>

#define TAYLOR_ORDER 16

size_t pti_bg_discretize_ws_size(int n, int m)
{
    size_t nn = (size_t)n + 2 * (size_t)m;
    return 4 * nn * nn;
}

/* c = a b for N x N row-major */
static void matmul(size_t nn, const double *a, const double *b, double *c)
{
    for (size_t i = 0; i < nn; i++)
        for (size_t j = 0; j < nn; j++) {
            double s = 0.0;
            for (size_t k = 0; k < nn; k++) s += a[i * nn + k] * b[k * nn + j];
            c[i * nn + j] = s;
        }
}

void pti_bg_discretize_ws(int n, int m, const double *a, const double *b, double h_s, double *phi, double *gamma0,
                          double *gamma1, double *ws)
{
    size_t nx = (size_t)n, nu = (size_t)m, nn = nx + 2 * nu;
    double *mh = ws, *term = mh + nn * nn, *sum = term + nn * nn, *next = sum + nn * nn;
    memset(mh, 0, nn * nn * sizeof *mh);
    for (size_t i = 0; i < nx; i++) {
        for (size_t j = 0; j < nx; j++) mh[i * nn + j] = a[i * nx + j] * h_s;
        for (size_t j = 0; j < nu; j++) mh[i * nn + nx + j] = b[i * nu + j] * h_s;
    }
    for (size_t j = 0; j < nu; j++) mh[(nx + j) * nn + nx + nu + j] = h_s;
    /* scaling: the 1-norm of M h / 2^s at most 1/4 */
    double norm = 0.0;
    for (size_t j = 0; j < nn; j++) {
        double c = 0.0;
        for (size_t i = 0; i < nn; i++) c += fabs(mh[i * nn + j]);
        if (c > norm) norm = c;
    }
    int s = 0;
    while (norm > 0.25 && s < 1000) norm *= 0.5, s++;
    double scale = ldexp(1.0, -s);
    for (size_t k = 0; k < nn * nn; k++) mh[k] *= scale;
    /* Taylor: sum = I + X + X^2 / 2 + ... */
    memset(sum, 0, nn * nn * sizeof *sum);
    for (size_t i = 0; i < nn; i++) sum[i * nn + i] = 1.0;
    memcpy(term, sum, nn * nn * sizeof *term);
    for (int k = 1; k <= TAYLOR_ORDER; k++) {
        matmul(nn, term, mh, next); /* term = term X / k */
        for (size_t q = 0; q < nn * nn; q++) {
            term[q] = next[q] / (double)k;
            sum[q] += term[q];
        }
    }
    /* squaring: e^(M h) = (e^(M h / 2^s))^(2^s) */
    for (int k = 0; k < s; k++) {
        matmul(nn, sum, sum, next);
        memcpy(sum, next, nn * nn * sizeof *sum);
    }
    for (size_t i = 0; i < nx; i++) {
        for (size_t j = 0; j < nx; j++) phi[i * nx + j] = sum[i * nn + j];
        for (size_t j = 0; j < nu; j++) {
            gamma0[i * nu + j] = sum[i * nn + nx + j];
            gamma1[i * nu + j] = sum[i * nn + nx + nu + j];
        }
    }
}

pt_status pt_bg_discretize(int n, int m, const double *a, const double *b, double h_s, double *phi, double *gamma0,
                           double *gamma1, pt_diag *diag)
{
    if (n < 1 || m < 0 || !a || (m > 0 && (!b || !gamma0 || !gamma1)) || !phi)
        return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "a", "needs n >= 1, m >= 0 and the arrays", NULL);
    if (!(h_s >= 0.0) || !isfinite(h_s))
        return pt_diag_fail_value(diag, PT_ERR_INVALID_ARG, "h_s", "must be finite and >= 0", h_s, ">= 0");
    double *ws = pt_malloc(pti_bg_discretize_ws_size(n, m) * sizeof *ws);
    if (!ws) return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    pti_bg_discretize_ws(n, m, a, b, h_s, phi, gamma0, gamma1, ws);
    pt_free(ws);
    return PT_OK;
}

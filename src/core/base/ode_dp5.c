/* ode_dp5.c - the ODE layer's explicit method (PT_ODE_DP5): Dormand-Prince 5(4) with dense
 * output and event location, for small non-stiff systems (the performance runs).
 *
 * Method: Dormand & Prince, "A family of embedded Runge-Kutta formulae", J. Comp. Appl. Math. 6
 * (1980); step-size control and the 4th-order continuous extension as in Hairer, Norsett &
 * Wanner, Solving ODEs I (DOPRI5): err = RMS(e_i / (atol + rtol max(|y0_i|, |y1_i|))) over the
 * controlled components, h_new = h min(5, max(0.2, 0.9 err^-1/5)). Events: after each accepted
 * step the event functions are evaluated at its end; a sign change is located on the dense
 * output by the Illinois variant of regula falsi to 1e-13 of the step, and the earliest root
 * ends the advance at the point just past it (so the event cannot fire twice).
 * Why beside CVODE: with its dense Newton solver each short segment between discontinuities
 * pays Jacobian set-up and factorisation; the explicit method needs only right-hand sides, and
 * the tests show it agrees with CVODE at tight tolerances (test_perf_closed, test_ode).
 * Callbacks follow pt_ode.h: the right-hand side returns 0, > 0 (the step is retried at a
 * quarter of its size) or < 0 (stop); an event function returning non-zero stops.
 * Memory: one block of (11 n + 3 n_ev) doubles, allocated by ode.c at create.
 */
#include "ode_internal.h"

#include <math.h>
#include <string.h>

/* Dormand-Prince coefficients */
static const double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
static const double a21 = 1.0 / 5;
static const double a31 = 3.0 / 40, a32 = 9.0 / 40;
static const double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
static const double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
static const double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                    a65 = -5103.0 / 18656;
static const double a71 = 35.0 / 384, a73 = 500.0 / 1113, a74 = 125.0 / 192, a75 = -2187.0 / 6784, a76 = 11.0 / 84;
static const double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200, e6 = 22.0 / 525,
                    e7 = -1.0 / 40;
/* dense output (Hairer's DOPRI5) */
static const double d1 = -12715105075.0 / 11282082432.0, d3 = 87487479700.0 / 32700410799.0,
                    d4 = -10690763975.0 / 1880347072.0, d5 = 701980252875.0 / 199316789632.0,
                    d6 = -1453857185.0 / 822651844.0, d7 = 69997945.0 / 29380423.0;


size_t pti_dp5_doubles(int n, int n_ev) { return (size_t)n * 16 + (size_t)n_ev * 3; }

void pti_dp5_init(pt_dp5 *d, double *mem, int n, int n_ev, int n_ctrl, double rtol, double atol, pt_ode_rhs_fn rhs,
                  pt_ode_event_fn evf, void *user)
{
    memset(d, 0, sizeof *d);
    d->n = n;
    d->n_ev = n_ev;
    d->n_ctrl = n_ctrl;
    d->rtol = rtol;
    d->atol = atol;
    d->rhs = rhs;
    d->ev = evf;
    d->user = user;
    d->y = mem;
    for (int s = 0; s < 7; s++) d->k[s] = mem + (size_t)n * (size_t)(1 + s);
    d->y0 = mem + (size_t)n * 8;
    d->y1 = mem + (size_t)n * 9;
    d->tmp = mem + (size_t)n * 10;
    d->g = mem + (size_t)n * 11;
    d->gnew = d->g + n_ev;
    d->gt = d->gnew + n_ev;
    d->rc = d->gt + n_ev;
}

/* rhs call with the step-retry convention: 0 ok, > 0 retry smaller, < 0 stop */
#define DP5_RHS(tt, yy, out)                                                                       \
    do {                                                                                           \
        int rc_ = d->rhs((tt), (yy), (out), d->user);                                             \
        if (rc_ < 0) return PT_DP5_RHS_FAIL;                                                       \
        if (rc_ > 0) goto retry;                                                                   \
    } while (0)

int pti_dp5_reset(pt_dp5 *d, double t, const double *y)
{
    d->t = t;
    memcpy(d->y, y, (size_t)d->n * sizeof *y);
    if (d->rhs(t, d->y, d->k[0], d->user) != 0) return PT_DP5_RHS_FAIL;
    d->nrhs++;
    if (d->n_ev && d->ev(t, d->y, d->g, d->user) != 0) return PT_DP5_EVENT_FAIL;
    /* initial step from the derivative scale (Hairer's simple estimate) */
    double h;
    if (d->h_init > 0.0) {
        h = d->h_init;
    } else {
        double s0 = 0.0, s1 = 0.0;
        for (int i = 0; i < d->n_ctrl; i++) {
            double sc = d->atol + d->rtol * fabs(d->y[i]);
            s0 += (d->y[i] / sc) * (d->y[i] / sc);
            s1 += (d->k[0][i] / sc) * (d->k[0][i] / sc);
        }
        h = (s0 < 1e-10 || s1 < 1e-10) ? 1e-6 : 0.01 * sqrt(s0 / s1);
    }
    if (d->h_prev > 0.0 && d->h_prev < h) h = d->h_prev;
    d->h = h > 1e-6 ? h : 1e-6;
    return 0;
}

/* the dense-output coefficients of the step just accepted (before k[0] takes k[6]) */
static void keep_dense(pt_dp5 *d, double t, double h)
{
    double *const *k = d->k;
    int n = d->n;
    for (int i = 0; i < n; i++) {
        double r1 = d->y0[i], r2 = d->y1[i] - d->y0[i];
        double r3 = h * k[0][i] - r2;
        double r4 = r2 - h * k[6][i] - r3;
        double r5 = h * (d1 * k[0][i] + d3 * k[2][i] + d4 * k[3][i] + d5 * k[4][i] + d6 * k[5][i] + d7 * k[6][i]);
        d->rc[i] = r1, d->rc[n + i] = r2, d->rc[2 * n + i] = r3, d->rc[3 * n + i] = r4, d->rc[4 * n + i] = r5;
    }
    d->rc_t0 = t;
    d->rc_h = h;
}

void pti_dp5_dense(const pt_dp5 *d, double t, double *out)
{
    int n = d->n;
    double theta = d->rc_h > 0.0 ? (t - d->rc_t0) / d->rc_h : 1.0;
    for (int i = 0; i < n; i++) {
        const double *r = d->rc + i;
        out[i] = r[0] + theta * (r[n] + (1.0 - theta) * (r[2 * n] + theta * (r[3 * n] + (1.0 - theta) * r[4 * n])));
    }
}

static void dense(const pt_dp5 *d, double theta, double *out)
{
    double *const *k = d->k;
    for (int i = 0; i < d->n; i++) {
        double r1 = d->y0[i], r2 = d->y1[i] - d->y0[i];
        double r3 = d->hs * k[0][i] - r2;
        double r4 = r2 - d->hs * k[6][i] - r3;
        double r5 = d->hs * (d1 * k[0][i] + d3 * k[2][i] + d4 * k[3][i] + d5 * k[4][i] + d6 * k[5][i] +
                             d7 * k[6][i]);
        out[i] = r1 + theta * (r2 + (1.0 - theta) * (r3 + theta * (r4 + (1.0 - theta) * r5)));
    }
}

int pti_dp5_advance(pt_dp5 *d, double t_out, double *t_s, double *y, int *event, int *direction, int one_step)
{
    int n = d->n;
    double *tmp = d->tmp, *gnew = d->gnew, *y1 = d->y1;
    double *const *k = d->k;
    *event = -1;
    if (direction) *direction = 0;
    long attempts = 0;
    while (d->t < t_out) {
        if (++attempts > d->max_attempts) return PT_DP5_TOO_MANY;
        double h = d->h, h_nominal = d->h;
        if (d->h_max > 0.0 && h > d->h_max) h = d->h_max;
        if (d->hlim) {
            double hl = d->hlim(d->t, d->y, k[0], d->user);
            if (hl < h) h = hl > 1e-9 ? hl : 1e-9;
        }
        int last = 0;
        if (d->t + h >= t_out) {
            h = t_out - d->t;
            last = 1;
        }
        double t = d->t;
        const double *y0 = d->y;
        for (int i = 0; i < n; i++) tmp[i] = y0[i] + h * a21 * k[0][i];
        DP5_RHS(t + c2 * h, tmp, k[1]);
        for (int i = 0; i < n; i++) tmp[i] = y0[i] + h * (a31 * k[0][i] + a32 * k[1][i]);
        DP5_RHS(t + c3 * h, tmp, k[2]);
        for (int i = 0; i < n; i++) tmp[i] = y0[i] + h * (a41 * k[0][i] + a42 * k[1][i] + a43 * k[2][i]);
        DP5_RHS(t + c4 * h, tmp, k[3]);
        for (int i = 0; i < n; i++) tmp[i] = y0[i] + h * (a51 * k[0][i] + a52 * k[1][i] + a53 * k[2][i] + a54 * k[3][i]);
        DP5_RHS(t + c5 * h, tmp, k[4]);
        for (int i = 0; i < n; i++)
            tmp[i] = y0[i] + h * (a61 * k[0][i] + a62 * k[1][i] + a63 * k[2][i] + a64 * k[3][i] + a65 * k[4][i]);
        DP5_RHS(t + h, tmp, k[5]);
        for (int i = 0; i < n; i++)
            y1[i] = y0[i] + h * (a71 * k[0][i] + a73 * k[2][i] + a74 * k[3][i] + a75 * k[4][i] + a76 * k[5][i]);
        DP5_RHS(t + h, y1, k[6]);
        d->nrhs += 6;
        double err = 0.0;
        for (int i = 0; i < d->n_ctrl; i++) {
            double e = h * (e1 * k[0][i] + e3 * k[2][i] + e4 * k[3][i] + e5 * k[4][i] + e6 * k[5][i] + e7 * k[6][i]);
            double sc = d->atol + d->rtol * fmax(fabs(y0[i]), fabs(y1[i]));
            err += (e / sc) * (e / sc);
        }
        err = sqrt(err / d->n_ctrl);
        double fac = err > 0.0 ? 0.9 * pow(err, -0.2) : 5.0;
        fac = fac > 5.0 ? 5.0 : (fac < 0.2 ? 0.2 : fac);
        if (!(err <= 1.0)) {
            d->h = h * (fac < 1.0 ? fac : 0.5);
            if (!isfinite(err)) d->h = 0.1 * h;
            if (d->h < 1e-14 * (1.0 + fabs(t))) return PT_DP5_STEP_UNDERFLOW;
            continue;
        }
        /* accepted: keep the step for the dense output (y1 already holds its end) */
        d->steps++;
        memcpy(d->y0, y0, (size_t)n * sizeof *y0);
        d->hs = h;
        int ev_k = -1;
        double theta_ev = 2.0;
        if (d->n_ev) {
            if (d->ev(t + h, y1, gnew, d->user) != 0) return PT_DP5_EVENT_FAIL;
            for (int e = 0; e < d->n_ev; e++) {
                if (!((d->g[e] < 0.0 && gnew[e] >= 0.0) || (d->g[e] > 0.0 && gnew[e] <= 0.0))) continue;
                /* Illinois on theta in [0, 1] */
                double lo = 0.0, hi = 1.0, glo = d->g[e], ghi = gnew[e];
                int side = 0;
                for (int it = 0; it < 100 && hi - lo > 1e-13; it++) {
                    double th = (lo * ghi - hi * glo) / (ghi - glo);
                    if (!(th > lo && th < hi)) th = 0.5 * (lo + hi);
                    dense(d, th, tmp);
                    if (d->ev(t + th * h, tmp, d->gt, d->user) != 0) return PT_DP5_EVENT_FAIL;
                    double gm = d->gt[e];
                    if ((gm < 0.0) == (glo < 0.0) && gm != 0.0) {
                        lo = th, glo = gm;
                        if (side == -1) ghi *= 0.5;
                        side = -1;
                    } else {
                        hi = th, ghi = gm;
                        if (side == 1) glo *= 0.5;
                        side = 1;
                    }
                }
                if (hi < theta_ev) {
                    theta_ev = hi;
                    ev_k = e;
                }
            }
        }
        if (ev_k >= 0) {
            if (one_step) keep_dense(d, t, h);
            double te = t + theta_ev * h;
            dense(d, theta_ev, tmp);
            if (direction) *direction = d->g[ev_k] < 0.0 ? 1 : -1;
            /* restart from the root: derivative and event values there */
            d->h_prev = h;
            d->h = h * fac;
            memcpy(d->y, tmp, (size_t)n * sizeof *tmp);
            d->t = te;
            if (d->rhs(te, d->y, k[0], d->user) != 0) return PT_DP5_RHS_FAIL;
            d->nrhs++;
            if (d->ev(te, d->y, d->g, d->user) != 0) return PT_DP5_EVENT_FAIL;
            *event = ev_k;
            break;
        }
        if (one_step) keep_dense(d, t, h);
        memcpy(d->y, y1, (size_t)n * sizeof *y1);
        memcpy(k[0], k[6], (size_t)n * sizeof *y1); /* first same as last */
        if (d->n_ev) memcpy(d->g, gnew, (size_t)d->n_ev * sizeof *gnew);
        d->t = last ? t_out : t + h;
        d->h_prev = h;
        d->h = last ? fmax(h_nominal, h * fac) : h * fac;
        if (last || one_step) break;
        continue;
    retry:
        /* the right-hand side asked for a smaller step (pt_ode.h convention) */
        d->h = 0.25 * h;
        if (d->h < 1e-14 * (1.0 + fabs(t))) return PT_DP5_STEP_UNDERFLOW;
    }
    *t_s = d->t;
    memcpy(y, d->y, (size_t)n * sizeof *y);
    return 0;
}

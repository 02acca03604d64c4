/* coastdown.c - coast-down in neutral: simulation and the least-squares fit of A, B, C.
 *
 * Model (SAE J2263 / J1263 road-load form, MODELS.md 3.3): m_eff dv/dt = -(F_r + F_a + F_g), in
 * neutral so only the wheels and axle turn with the wheels (m_eff = m (1 + (I_w + I_axle +
 * I_prop n_f^2)/(m r^2))); any rolling model of the vehicle file, wind included.
 * Fit: F(v) = A + B v + C v^2 with m_eff dv/dt = -F(v). A first estimate by linear least
 * squares of -m_eff dv/dt (central differences) on (1, v, v^2) (LAPACKE dgels); then
 * Levenberg-Marquardt on the speed residual of the integrated model (classical RK4 with 8
 * sub-steps per sample interval), parameters A, B, C and the initial speed v0; each step a
 * damped linear least-squares solve on the QR factors of the Jacobian (dgeqrf once, dgels on
 * the small damped system per try). The spread is the standard error
 * sqrt(diag(s^2 (J^T J)^-1)), s^2 = SSR/(n - p), J^T J = R^T R (dpotri).
 * Splitting C into rolling f2 and aero CdA is not possible from one coast-down: CdA = 2 C / rho
 * is reported with f2 = 0, and f0 = A/(m g).
 */
#include "../vehicle/model_internal.h"
#include "pt/pt_alloc.h"
#include "pt/pt_ode.h"
#include "pt/pt_optimize.h"
#include "pt/pt_perf.h"
#include "pt/pt_units.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

pt_coastdown_opts pt_coastdown_opts_default(void)
{
    pt_coastdown_opts o = {pt_kmh_to_mps(120.0), pt_kmh_to_mps(5.0), 1, 0.0, 0.5};
    return o;
}

typedef struct cd_ctx {
    const pt_model *m;
    double meff, grade;
} cd_ctx;

static int cd_rhs(double t, const double *y, double *yd, void *user)
{
    (void)t;
    const cd_ctx *c = user;
    double fr, fa, fg, v = y[0] > 0.0 ? y[0] : 0.0;
    pt_model_road_load(c->m, v, c->grade, &fr, &fa, &fg);
    yd[0] = -(fr + fa + fg) / c->meff;
    yd[1] = v;
    return 0;
}

static int cd_event(double t, const double *y, double *g, void *user)
{
    (void)t;
    (void)user;
    g[0] = y[0] - y[2];
    return 0;
}

static int cd_rhs3(double t, const double *y, double *yd, void *user)
{
    cd_rhs(t, y, yd, user);
    yd[2] = 0.0;
    return 0;
}

pt_status pt_coastdown_simulate(const pt_model *m, const pt_coastdown_opts *opts, int max_samples, double *ts,
                                double *vs, double *xs, int *n_out, pt_diag *diag)
{
    pt_coastdown_opts o = opts ? *opts : pt_coastdown_opts_default();
    *n_out = 0;
    if (max_samples < 2) return pt_diag_fail_value(diag, PT_ERR_SIZE, "coastdown.samples", "too few samples", max_samples, ">= 2");
    if (!(o.v0_mps > 0.0) || !(o.v_end_mps >= 0.0) || o.v_end_mps >= o.v0_mps)
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "coastdown.v0_mps", "initial speed must exceed the end speed",
                                  o.v0_mps, "> end speed");
    if (!(o.sample_dt_s > 0.0))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "coastdown.sample_dt_s", "must be positive", o.sample_dt_s, "> 0");
    cd_ctx c = {m, m->def.body.mass_kg * (o.rotating_masses ? pt_model_mass_factor(m, -1) : 1.0), o.grade};
    double y[3] = {o.v0_mps, 0.0, o.v_end_mps};
    pt_ode_opts oo = pt_ode_opts_default();
    oo.rel_tol = 1e-10;
    oo.abs_tol = 1e-12;
    pt_ode *ode;
    pt_status st = pt_ode_create(3, 0.0, y, cd_rhs3, 1, cd_event, &c, &oo, &ode, diag);
    if (st != PT_OK) return st;
    int n = 0;
    ts[n] = 0.0, vs[n] = y[0], xs[n] = 0.0, n++;
    double t = 0.0;
    for (;;) {
        int evk = -1;
        st = pt_ode_advance(ode, t + o.sample_dt_s, &t, y, &evk, NULL, diag);
        if (st != PT_OK) break;
        if (n == max_samples) {
            st = pt_diag_fail_value(diag, PT_ERR_SIZE, "coastdown.samples", "the run needs more samples", max_samples, NULL);
            break;
        }
        ts[n] = t, vs[n] = y[0], xs[n] = y[1], n++;
        if (evk == 0) break;
        if (t > 1e5) {
            st = pt_diag_fail(diag, PT_ERR_INFEASIBLE, "coastdown", "the vehicle does not slow down", NULL);
            break;
        }
    }
    pt_ode_destroy(ode);
    *n_out = st == PT_OK ? n : 0;
    return st;
}

/* ---- fit ------------------------------------------------------------------------------ */

typedef struct fit_ctx {
    const double *t, *v;
    int n;
    double meff;
    int fit_b;
} fit_ctx;

static inline double cd_accel(const double *p, double v, double inv_meff)
{
    return -(p[0] + p[1] * v + p[2] * v * v) * inv_meff;
}

/* The RK4 sub-step of the integrated model: 8 sub-steps per sample interval, but no shorter than
 * this, so dense data (a 1 kHz logger) costs one step per sample and the fit stays linear in the
 * number of rows with a small constant. 1/16 s keeps 0.5 s samples at 8 sub-steps as before; the
 * RK4 error per step, ~(h/tau)^5 with the coast-down time constant tau = m/(2 C v) of tens of
 * seconds, is below 1e-14 of the speed. */
#define FIT_RK4_STEP_S 0.0625

/* the RK4 sub-step and count for a sample interval dt_s */
static double rk4_substep(double dt_s, int *sub)
{
    int k = dt_s >= 8.0 * FIT_RK4_STEP_S ? 8 : (int)ceil(dt_s / FIT_RK4_STEP_S);
    *sub = k < 1 ? 1 : k;
    return dt_s / *sub;
}

/* forced inline (gcc, clang): the Jacobian's lanes of independent RK4 chains then overlap; as a
 * call per lane and sub-step they ran one after the other (a third of the fit's time) */
#if defined(__GNUC__)
#define CD_INLINE static inline __attribute__((always_inline))
#else
#define CD_INLINE static inline
#endif

/* one classical RK4 step of m_eff dv/dt = -(A + B v + C v^2) */
CD_INLINE double rk4_step(const double *p, double v, double h, double inv_meff)
{
    double k1 = cd_accel(p, v, inv_meff), k2 = cd_accel(p, v + 0.5 * h * k1, inv_meff);
    double k3 = cd_accel(p, v + 0.5 * h * k2, inv_meff), k4 = cd_accel(p, v + h * k3, inv_meff);
    return v + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

/* model speeds at the sample times for p = (A, B, C, v0) */
static void model_speeds(const fit_ctx *c, const double *p, double *out)
{
    double v = p[3], inv_meff = 1.0 / c->meff; /* a product in the chain of four, not a division */
    out[0] = v;
    for (int i = 1; i < c->n; i++) {
        int sub;
        double h = rk4_substep(c->t[i] - c->t[i - 1], &sub);
        for (int k = 0; k < sub; k++) v = rk4_step(p, v, h, inv_meff);
        out[i] = v;
    }
}

/* speed residuals r = model - data at p; returns their sum of squares */
static double residuals(const fit_ctx *c, const double *p, double *r)
{
    model_speeds(c, p, r);
    double ss = 0.0;
    for (int i = 0; i < c->n; i++) {
        r[i] -= c->v[i];
        ss += r[i] * r[i];
    }
    return ss;
}

/* full parameter vector from the free ones (B fixed at 0 when not fitted) */
static void expand(const fit_ctx *c, const double *q, double *p)
{
    if (c->fit_b) {
        memcpy(p, q, 4 * sizeof *p);
    } else {
        p[0] = q[0], p[1] = 0.0, p[2] = q[1], p[3] = q[2];
    }
}

/* Forward-difference Jacobian of the speed residual in the free parameters q (column-major
 * n x np, column k at jac + k n = (r(q + h_k e_k) - r0) / h_k, the pt_lsq_jacobian_fd formula): the np perturbed
 * models are integrated in one pass over the rows, np independent RK4 chains side by side instead
 * of np passes each waiting on its own chain. Each lane does the operations of model_speeds. */
static void jacobian_fd(const fit_ctx *c, const double *q, int np, const double *r0, const double *h, double *jac)
{
    double pk[4][4], v[4], inv_meff = 1.0 / c->meff;
    for (int k = 0; k < np; k++) {
        double qw[4];
        memcpy(qw, q, (size_t)np * sizeof *qw);
        qw[k] = q[k] + h[k];
        expand(c, qw, pk[k]);
        v[k] = pk[k][3];
        jac[(size_t)k * (size_t)c->n] = (v[k] - c->v[0] - r0[0]) / h[k];
    }
    for (int i = 1; i < c->n; i++) {
        int sub;
        double hs = rk4_substep(c->t[i] - c->t[i - 1], &sub);
        for (int s = 0; s < sub; s++) {
            for (int k = 0; k < np; k++) v[k] = rk4_step(pk[k], v[k], hs, inv_meff);
        }
        for (int k = 0; k < np; k++) jac[(size_t)k * (size_t)c->n + (size_t)i] = (v[k] - c->v[i] - r0[i]) / h[k];
    }
}

/* the largest relative change of a parameter from q to qn */
static double max_rel_change(const double *q, const double *qn, int np)
{
    double rel = 0.0;
    for (int k = 0; k < np; k++) {
        double d = fabs(qn[k] - q[k]) / (fabs(qn[k]) + 1e-12);
        if (d > rel) rel = d;
    }
    return rel;
}

/* forward-difference steps: 1e-6 of each parameter's size (v0 on a 1 m/s scale, the force
 * coefficients on a scale from A) */
static void fd_steps(const double *q, int np, double *h)
{
    for (int k = 0; k < np; k++) h[k] = 1e-6 * (fabs(q[k]) + (k == np - 1 ? 1.0 : 1e-2 * fabs(q[0]) + 1e-3));
}

/* the n x np column-major Jacobian's column norms into cn; 0 when a column is zero or not finite */
static int column_norms(const double *jac, int n, int np, double *cn)
{
    int ok = 1;
    for (int k = 0; k < np; k++) {
        const double *col = jac + (size_t)k * (size_t)n;
        double s2 = 0.0;
        for (int i = 0; i < n; i++) s2 += col[i] * col[i];
        cn[k] = sqrt(s2);
        ok &= s2 > 0.0 && isfinite(s2);
    }
    return ok;
}

/* R (np x np, upper) of the QR factorisation J = Q R that dgeqrf left in jac, column-major into rr */
static void copy_r(const double *jac, int n, int np, double *rr)
{
    for (int k = 0; k < np; k++)
        for (int j = 0; j < np; j++) rr[k * np + j] = j <= k ? jac[(size_t)k * (size_t)n + (size_t)j] : 0.0;
}

/* reciprocal condition number of J with its columns scaled to unit norm (the coefficients' units
 * taken out): smallest over largest singular value, from R (J = Q R has R's singular values) with
 * its columns scaled by J's column norms cn; 0 when a column is zero or the SVD fails */
static double scaled_rcond(const double *rr, int np, const double *cn, int cols_ok)
{
    if (!cols_ok) return 0.0;
    double a[16], sv[4], superb[4];
    for (int k = 0; k < np; k++)
        for (int j = 0; j < np; j++) a[k * np + j] = rr[k * np + j] / cn[k];
    if (LAPACKE_dgesvd(LAPACK_COL_MAJOR, 'N', 'N', np, np, a, np, sv, NULL, 1, NULL, 1, superb) != 0) return 0.0;
    return sv[0] > 0.0 ? sv[np - 1] / sv[0] : 0.0;
}

/* the fitted road load is a drag (F > 0) at every speed of [vlo, vhi]: the ends and the
 * quadratic's extremum when it lies inside */
static int drag_over(const pt_coastdown_fit *f, double vlo, double vhi)
{
    double a = f->a_n, b = f->b_n_per_mps, c = f->c_n_per_mps2;
    double fl = a + b * vlo + c * vlo * vlo, fh = a + b * vhi + c * vhi * vhi;
    if (!(fl > 0.0 && fh > 0.0)) return 0;
    if (c != 0.0) {
        double vx = -b / (2.0 * c);
        if (vx > vlo && vx < vhi && !(a + b * vx + c * vx * vx > 0.0)) return 0;
    }
    return 1;
}

pt_status pt_coastdown_fit_data(const double *t, const double *v, int n, double meff, int fit_b, double g,
                                double rho, pt_coastdown_fit *out, pt_diag *diag)
{
    memset(out, 0, sizeof *out);
    if (n < 5) return pt_diag_fail_value(diag, PT_ERR_SIZE, "coastdown.data", "too few points", n, ">= 5");
    if (!(meff > 0.0)) return pt_diag_fail_value(diag, PT_ERR_INVALID_ARG, "coastdown.mass_kg", "mass must be positive", meff, "> 0");
    for (int i = 0; i < n; i++) {
        if (!isfinite(t[i]) || !isfinite(v[i]) || v[i] <= 0.0) {
            pt_diag_fail_value(diag, PT_ERR_INVALID_ARG, NULL, "speeds must be positive and finite", v[i], "> 0");
            pt_diag_set_field_index(diag, "coastdown.data", i, ".speed");
            return PT_ERR_INVALID_ARG;
        }
        if (i > 0 && !(t[i] > t[i - 1])) {
            pt_diag_fail_value(diag, PT_ERR_INVALID_ARG, NULL, "times must increase", t[i], "> previous time");
            pt_diag_set_field_index(diag, "coastdown.data", i, ".time_s");
            return PT_ERR_INVALID_ARG;
        }
    }
    const int np = fit_b ? 4 : 3;
    fit_ctx c = {t, v, n, meff, fit_b};
    const size_t un = (size_t)n;
    /* workspace sizes of the three LAPACK calls on n rows: the linear start's dgels, the QR of the
     * Jacobian (dgeqrf) and Q^T applied to the residual (dormqr) */
    double wq[3] = {0.0, 0.0, 0.0}, tau[4];
    LAPACKE_dgels_work(LAPACK_COL_MAJOR, 'N', n - 2, fit_b ? 3 : 2, 1, NULL, n - 2, NULL, n - 2, &wq[0], -1);
    LAPACKE_dgeqrf_work(LAPACK_COL_MAJOR, n, np, NULL, n, tau, &wq[1], -1);
    LAPACKE_dormqr_work(LAPACK_COL_MAJOR, 'L', 'T', n, 1, np, NULL, n, tau, NULL, n, &wq[2], -1);
    double wmax = fmax(fmax(wq[0], wq[1]), fmax(wq[2], 64.0));
    lapack_int nlwork = (lapack_int)wmax;
    double *work = pt_malloc((un * (size_t)np + un * 3 + (size_t)nlwork) * sizeof *work);
    if (!work) return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    double *jac = work;                 /* n x np, column-major; the QR factors after dgeqrf */
    double *r = jac + un * (size_t)np;  /* n: residuals at q */
    double *rp = r + un;                /* n: residuals at a trial step */
    double *qtr = rp + un;              /* n: Q^T (-r); the linear start's right-hand side */
    double *lwork = qtr + un;           /* LAPACK workspace */
    pt_status st = PT_OK;
    /* 1. linear start: -meff dv/dt = A + B v + C v^2 on central differences (column-major) */
    {
        int rows = n - 2;
        int cols = fit_b ? 3 : 2;
        double *a = jac, *b = qtr;
        for (int i = 1; i < n - 1; i++) {
            double dvdt = (v[i + 1] - v[i - 1]) / (t[i + 1] - t[i - 1]);
            size_t row = (size_t)(i - 1);
            a[row] = 1.0;
            if (fit_b) a[(size_t)rows + row] = v[i], a[2 * (size_t)rows + row] = v[i] * v[i];
            else a[(size_t)rows + row] = v[i] * v[i];
            b[row] = -meff * dvdt;
        }
        lapack_int info = LAPACKE_dgels_work(LAPACK_COL_MAJOR, 'N', rows, cols, 1, a, rows, b, rows, lwork, nlwork);
        if (info != 0) {
            pt_free(work);
            return pt_diag_fail(diag, PT_ERR_SOLVER, "coastdown.fit", "the linear start failed (degenerate data)", NULL);
        }
        double q0[4];
        if (fit_b) q0[0] = b[0], q0[1] = b[1], q0[2] = b[2], q0[3] = v[0];
        else q0[0] = b[0], q0[1] = b[1], q0[2] = v[0];
        /* 2. Levenberg-Marquardt on the integrated speed residual. Each step minimises
         * |J d + r|^2 + lambda |D d|^2; with J = Q R (one QR of the n rows per Jacobian) that is
         * |R d - Q^T (-r)|^2 + lambda |D d|^2 up to a constant, so each try of lambda solves a
         * 2 np x np problem instead of n + np rows (MINPACK's lmpar idea, here through dgels). */
        double q[4], p[4], lambda = 1e-3;
        memcpy(q, q0, sizeof q);
        expand(&c, q, p);
        double ss = residuals(&c, p, r);
        int it;
        for (it = 0; it < 200; it++) {
            /* forward-difference Jacobian, its column scales for the damping, its QR */
            double h[4], dcol[4];
            fd_steps(q, np, h);
            jacobian_fd(&c, q, np, r, h, jac);
            column_norms(jac, n, np, dcol);
            for (int k = 0; k < np; k++) dcol[k] = dcol[k] > 0.0 ? dcol[k] : 1.0;
            for (int i = 0; i < n; i++) qtr[i] = -r[i];
            int qr_ok = LAPACKE_dgeqrf_work(LAPACK_COL_MAJOR, n, np, jac, n, tau, lwork, nlwork) == 0 &&
                        LAPACKE_dormqr_work(LAPACK_COL_MAJOR, 'L', 'T', n, 1, np, jac, n, tau, qtr, n, lwork, nlwork) == 0;
            double rr[16];
            copy_r(jac, n, np, rr);
            int accepted = 0;
            for (int tries = 0; tries < 30 && !accepted; tries++) {
                /* A = [R; sqrt(lambda) D], b = [Q^T (-r); 0], 2 np x np column-major */
                double a2[32], b2[8], w2[64];
                int m2 = 2 * np;
                for (int k = 0; k < np; k++)
                    for (int j = 0; j < np; j++) {
                        a2[k * m2 + j] = rr[k * np + j];
                        a2[k * m2 + np + j] = j == k ? sqrt(lambda) * dcol[k] : 0.0;
                    }
                for (int j = 0; j < np; j++) b2[j] = qtr[j], b2[np + j] = 0.0;
                lapack_int info2 = qr_ok ? LAPACKE_dgels_work(LAPACK_COL_MAJOR, 'N', m2, np, 1, a2, m2, b2, m2, w2, 64) : -1;
                double qn[4], pn[4];
                for (int k = 0; k < np; k++) qn[k] = q[k] + (info2 == 0 ? b2[k] : 0.0);
                expand(&c, qn, pn);
                double ssn = residuals(&c, pn, rp);
                if (info2 == 0 && ssn <= ss) {
                    double rel = max_rel_change(q, qn, np);
                    memcpy(q, qn, sizeof q);
                    memcpy(r, rp, un * sizeof *r);
                    double dss = ss - ssn;
                    ss = ssn;
                    lambda = lambda * 0.3 > 1e-12 ? lambda * 0.3 : 1e-12;
                    accepted = 1;
                    if (rel < 1e-12 || dss <= 1e-15 * (ss + 1e-300)) it = 1000;
                } else {
                    /* a rejected step that moves no parameter, or changes the sum of squares by
                     * less than its rounding (the RK4 sums of n rows), has converged: raising
                     * lambda further would only repeat the n-row integration */
                    if (info2 == 0 && (max_rel_change(q, qn, np) < 1e-12 || fabs(ssn - ss) <= 1e-10 * ss)) {
                        accepted = 1;
                        it = 1000;
                    }
                    lambda *= 10.0;
                }
            }
            if (!accepted) break;
        }
        if (st == PT_OK) {
            out->iterations = it >= 1000 ? 0 : it;
            expand(&c, q, p);
            out->a_n = p[0];
            out->b_n_per_mps = p[1];
            out->c_n_per_mps2 = p[2];
            out->rms_residual_mps = sqrt(ss / n);
            /* spread: s^2 (J^T J)^-1 at the solution, J^T J = R^T R (dpotri on R); the scaled
             * condition number from R too */
            double h[4], cn[4], rr[16];
            fd_steps(q, np, h);
            jacobian_fd(&c, q, np, r, h, jac);
            int cols_ok = column_norms(jac, n, np, cn);
            int qr_ok = LAPACKE_dgeqrf_work(LAPACK_COL_MAJOR, n, np, jac, n, tau, lwork, nlwork) == 0;
            copy_r(jac, n, np, rr);
            double s2 = n > np ? ss / (n - np) : 0.0;
            double inv[16];
            memcpy(inv, rr, sizeof inv);
            if (qr_ok && LAPACKE_dpotri(LAPACK_COL_MAJOR, 'U', np, inv, np) == 0) {
                double sd[4] = {0.0, 0.0, 0.0, 0.0}; /* np is 3 or 4 */
                for (int k = 0; k < np; k++) sd[k] = sqrt(fabs(inv[k * np + k]) * s2);
                out->sd_a_n = sd[0];
                if (fit_b) {
                    out->sd_b_n_per_mps = sd[1];
                    out->sd_c_n_per_mps2 = sd[2];
                } else {
                    out->sd_c_n_per_mps2 = sd[1];
                }
            } else {
                out->sd_a_n = out->sd_b_n_per_mps = out->sd_c_n_per_mps2 = NAN;
            }
            out->f0 = g > 0.0 ? out->a_n / (meff * g) : 0.0;
            out->f2_s2_per_m2 = 0.0;
            out->cda_m2 = rho > 0.0 ? 2.0 * out->c_n_per_mps2 / rho : 0.0;
            /* what the data can say: the coefficients identified, the road load a drag */
            out->rcond = qr_ok ? scaled_rcond(rr, np, cn, cols_ok) : 0.0;
            double vlo = v[0], vhi = v[0];
            for (int i = 1; i < n; i++) {
                if (v[i] < vlo) vlo = v[i];
                if (v[i] > vhi) vhi = v[i];
            }
            if (!(out->rcond >= PT_COASTDOWN_MIN_RCOND))
                st = pt_diag_fail_value(diag, PT_ERR_INFEASIBLE, "coastdown.fit",
                                        "the data cannot identify the coefficients (a constant speed, or a speed range "
                                        "too narrow); reciprocal condition number",
                                        out->rcond, ">= 1e-9");
            else if (!drag_over(out, vlo, vhi))
                st = pt_diag_fail(diag, PT_ERR_INFEASIBLE, "coastdown.fit",
                                  "the fitted road load is not a drag over the measured speeds (the trace does "
                                  "not slow down as a coast-down does)",
                                  NULL);
        }
    }
    pt_free(work);
    return st;
}

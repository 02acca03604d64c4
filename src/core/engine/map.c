/* map.c - quasi-steady engine torque: the MT part-throttle formula and its least-squares fit,
 * torque maps from long-form tables, peak torque and power, engine flexibility, the full-load
 * curve from the cycle model, friction mean effective pressure and net power.
 *
 * MT formula (MODELS.md 2.7, the book's exact form is unknown; this is the documented
 * substitute): F(w, th) = [1 + exp(A - B th)]^(-C w^D), T = T_ct + (T_wot - T_ct) F, with th the
 * throttle in % and w in rad/s. B > 0 and C w^D > 0 make F rise with throttle; D > 0 makes a
 * partly closed throttle cost more torque at high speed. Inverse in closed form:
 * th = (A - ln(expm1(-ln F / (C w^D)))) / B.
 * Fit: least squares over (A, B, ln C, D) by NLopt BOBYQA inside bounds.
 * Mean effective pressure (Heywood ch. 2): T = mep V_d / (2 pi n_R), n_R = 2 for four strokes.
 * Friction: fmep = a + b w + c w^2 (the defaults are the Barnes-Moss SI correlation quoted by
 * Heywood ch. 13, fmep[bar] = 0.97 + 0.15 (N/1000) + 0.05 (N/1000)^2, N in rpm).
 * Net power: indicated = brake (gross) + friction; net = gross - accessories, accessories
 * P = P_0 + T_acc w; mechanical efficiency = gross / indicated.
 * Flexibility (Mashadi & Crolla ch. 2): torque flexibility T_max / T(P_max), speed flexibility
 * w(P_max) / w(T_max).
 */
#include "pt/pt_engine.h"
#include "pt/pt_alloc.h"
#include "pt/pt_units.h"

#include <float.h>
#include <math.h>
#include <nlopt.h>
#include <stdlib.h>
#include <string.h>

/* log(1 + exp(x)) without overflow */
static double softplus(double x) { return x > 30.0 ? x : log1p(exp(x)); }

pt_mt_params pt_mt_from_def(const pt_engine_def *d)
{
    pt_mt_params p = {d->mt_a, d->mt_b_per_pct, d->mt_c, d->mt_d};
    return p;
}

double pt_mt_fraction(const pt_mt_params *mt, double w, double th)
{
    double k = mt->c * pow(fmax(w, 0.0), mt->d);
    return exp(-k * softplus(mt->a - mt->b_per_pct * th));
}

double pt_mt_torque(const pt_mt_params *mt, double twot, double tct, double w, double th)
{
    return tct + (twot - tct) * pt_mt_fraction(mt, w, th);
}

pt_status pt_mt_throttle_for_torque(const pt_mt_params *mt, double twot, double tct, double w, double tq, double *out)
{
    double f0 = pt_mt_torque(mt, twot, tct, w, 0.0), f100 = pt_mt_torque(mt, twot, tct, w, 100.0);
    if (tq <= f0) {
        *out = 0.0;
        return tq < f0 - 1e-12 * fabs(f0) ? PT_ERR_OUT_OF_RANGE : PT_OK;
    }
    if (tq >= f100) {
        *out = 100.0;
        return tq > f100 + 1e-12 * fabs(f100) ? PT_ERR_OUT_OF_RANGE : PT_OK;
    }
    double f = (tq - tct) / (twot - tct), k = mt->c * pow(fmax(w, 0.0), mt->d);
    double th = (mt->a - log(expm1(-log(f) / k))) / mt->b_per_pct;
    *out = fmin(100.0, fmax(0.0, th));
    return PT_OK;
}

pt_status pt_mt_validate(const pt_mt_params *mt, pt_diag *diag)
{
    if (!isfinite(mt->a)) return pt_diag_fail_value(diag, PT_ERR_NOT_FINITE, "engine.mt_a", "must be finite", mt->a, "finite");
    if (!isfinite(mt->b_per_pct) || !(mt->b_per_pct > 0.0))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "engine.mt_b_per_pct",
                                  "must be positive (torque rises with throttle)", mt->b_per_pct, "> 0");
    if (!isfinite(mt->c) || !(mt->c > 0.0))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "engine.mt_c", "must be positive", mt->c, "> 0");
    if (!isfinite(mt->d) || mt->d < 0.0)
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "engine.mt_d", "must not be negative", mt->d, ">= 0");
    return PT_OK;
}

typedef struct fit_ctx {
    int n, evals;
    const double *w, *th, *tq, *twot, *tct;
} fit_ctx;

static double fit_objective(unsigned nx, const double *x, double *grad, void *user)
{
    (void)nx;
    (void)grad; /* derivative-free */
    fit_ctx *c = user;
    pt_mt_params p = {x[0], x[1], exp(x[2]), x[3]};
    double sse = 0.0;
    for (int i = 0; i < c->n; i++) {
        double e = pt_mt_torque(&p, c->twot[i], c->tct ? c->tct[i] : 0.0, c->w[i], c->th[i]) - c->tq[i];
        sse += e * e;
    }
    c->evals++;
    return sse;
}

pt_status pt_mt_fit(int n, const double *w, const double *th, const double *tq, const double *twot, const double *tct,
                    const pt_mt_params *start, pt_mt_fit_result *o, pt_diag *diag)
{
    if (!w || !th || !tq || !twot || !o) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "", "NULL argument", NULL);
    if (n < 4) return pt_diag_fail_value(diag, PT_ERR_SIZE, "rows", "the MT fit needs at least 4 points", (double)n, ">= 4");
    for (int i = 0; i < n; i++) {
        if (!isfinite(w[i]) || !isfinite(th[i]) || !isfinite(tq[i]) || !isfinite(twot[i]) || (tct && !isfinite(tct[i]))) {
            pt_diag_fail(diag, PT_ERR_NOT_FINITE, NULL, "map values must be finite", "finite");
            pt_diag_set_field_index(diag, "row", i + 1, NULL);
            return PT_ERR_NOT_FINITE;
        }
    }
    pt_mt_params s0 = {5.0, 0.12, 0.05, 0.5};
    if (start) s0 = *start;
    fit_ctx c = {n, 0, w, th, tq, twot, tct};
    double lb[4] = {-20.0, 1e-4, log(1e-6), 0.0}, ub[4] = {40.0, 2.0, log(100.0), 3.0};
    double best[4] = {0}, best_f = HUGE_VAL;
    /* two starts: the given constants and a speed-independent guess; keep the better */
    const double starts[2][4] = {{s0.a, s0.b_per_pct, log(fmax(s0.c, 1e-6)), s0.d}, {5.0, 0.1, log(1.0), 0.0}};
    for (int s = 0; s < 2; s++) {
        nlopt_opt opt = nlopt_create(NLOPT_LN_BOBYQA, 4);
        if (!opt) return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
        nlopt_set_lower_bounds(opt, lb);
        nlopt_set_upper_bounds(opt, ub);
        nlopt_set_min_objective(opt, fit_objective, &c);
        nlopt_set_xtol_rel(opt, 1e-9);
        nlopt_set_ftol_rel(opt, 1e-13);
        nlopt_set_maxeval(opt, 20000);
        double x[4], f = 0.0;
        for (int k = 0; k < 4; k++) x[k] = fmin(ub[k], fmax(lb[k], starts[s][k]));
        nlopt_result r = nlopt_optimize(opt, x, &f);
        nlopt_destroy(opt);
        if (r > 0 && f < best_f) {
            best_f = f;
            memcpy(best, x, sizeof best);
        }
    }
    if (!isfinite(best_f))
        return pt_diag_fail(diag, PT_ERR_SOLVER, "", "the MT fit did not converge", NULL);
    o->params.a = best[0];
    o->params.b_per_pct = best[1];
    o->params.c = exp(best[2]);
    o->params.d = best[3];
    double mean = 0.0, sst = 0.0, mx = 0.0, tq_max = 0.0;
    for (int i = 0; i < n; i++) mean += tq[i] / n;
    for (int i = 0; i < n; i++) {
        double e = pt_mt_torque(&o->params, twot[i], tct ? tct[i] : 0.0, w[i], th[i]) - tq[i];
        mx = fmax(mx, fabs(e));
        sst += (tq[i] - mean) * (tq[i] - mean);
        tq_max = fmax(tq_max, fabs(tq[i]));
    }
    o->rms_error_nm = sqrt(best_f / n);
    o->max_error_nm = mx;
    /* R^2 = 1 - SS_res / SS_tot is undefined when the torques do not vary: SS_tot = 0, or only
     * the round-off of the mean (each deviation within 4 n eps of the largest torque; the sum
     * of n terms / n rounds to about n eps relative) */
    double dev_floor = 4.0 * n * DBL_EPSILON * tq_max;
    o->r_squared = sst > n * dev_floor * dev_floor ? 1.0 - best_f / sst : (double)NAN;
    o->evaluations = c.evals;
    return PT_OK;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static int unique_sorted(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    int m = 0;
    for (int i = 0; i < n; i++)
        if (m == 0 || v[i] > v[m - 1] + 1e-9 * fmax(1.0, fabs(v[m - 1]))) v[m++] = v[i];
    return m;
}

static int find_index(const double *v, int n, double x)
{
    int lo = 0, hi = n - 1;
    while (lo <= hi) {
        int mid = (lo + hi) / 2;
        double tol = 1e-9 * fmax(1.0, fabs(v[mid]));
        if (x < v[mid] - tol)
            hi = mid - 1;
        else if (x > v[mid] + tol)
            lo = mid + 1;
        else
            return mid;
    }
    return -1;
}

pt_status pt_grid_from_rows(int n, const double *x, const double *y, const double *z, pt_oor_policy policy,
                            pt_table2d **out, pt_diag *diag)
{
    if (!x || !y || !z || !out) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "", "NULL argument", NULL);
    *out = NULL;
    for (int i = 0; i < n; i++) {
        if (!isfinite(x[i]) || !isfinite(y[i]) || !isfinite(z[i])) {
            pt_diag_fail(diag, PT_ERR_NOT_FINITE, NULL, "map values must be finite numbers", "finite");
            pt_diag_set_field_index(diag, "row", i + 1, NULL);
            return PT_ERR_NOT_FINITE;
        }
    }
    if (n < 4) return pt_diag_fail_value(diag, PT_ERR_SIZE, "rows", "a map needs at least 2 x 2 points", (double)n, ">= 4 rows");
    double *xs = pt_malloc((size_t)n * sizeof *xs), *ys = pt_malloc((size_t)n * sizeof *ys);
    double *zz = NULL;
    pt_status st = PT_OK;
    if (!xs || !ys) {
        st = pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
        goto done;
    }
    memcpy(xs, x, (size_t)n * sizeof *xs);
    memcpy(ys, y, (size_t)n * sizeof *ys);
    int nx = unique_sorted(xs, n), ny = unique_sorted(ys, n);
    if (nx < 2 || ny < 2) {
        st = pt_diag_fail_value(diag, PT_ERR_SIZE, "rows", "a map needs at least 2 distinct values on each axis",
                                (double)(nx < ny ? nx : ny), ">= 2");
        goto done;
    }
    zz = pt_malloc((size_t)nx * (size_t)ny * sizeof *zz);
    if (!zz) {
        st = pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
        goto done;
    }
    for (int k = 0; k < nx * ny; k++) zz[k] = NAN;
    for (int i = 0; i < n; i++) {
        int ix = find_index(xs, nx, x[i]), iy = find_index(ys, ny, y[i]);
        if (!isnan(zz[ix * ny + iy])) {
            st = pt_diag_fail_value(diag, PT_ERR_INVALID_ARG, NULL, "grid point given twice", z[i], "each point once");
            pt_diag_set_field_index(diag, "row", i + 1, NULL);
            goto done;
        }
        zz[ix * ny + iy] = z[i];
    }
    for (int k = 0; k < nx * ny; k++) {
        if (isnan(zz[k])) {
            st = pt_diag_fail_value(diag, PT_ERR_MISSING, "rows", "the map is not a full grid: a point is missing",
                                    (double)(nx * ny - n), "one row for every speed x load pair");
            goto done;
        }
    }
    st = pt_table2d_create(nx, xs, ny, ys, zz, policy, out, diag);
done:
    pt_free(xs);
    pt_free(ys);
    pt_free(zz);
    return st;
}

pt_status pt_map_throttle_for_torque(const pt_table2d *m, double w, double tq, double *out)
{
    double lo = m->y[0], hi = m->y[m->ny - 1];
    double tlo = pt_table2d_eval(m, w, lo, NULL), thi = pt_table2d_eval(m, w, hi, NULL);
    if (tq <= tlo) {
        *out = lo;
        return tq < tlo ? PT_ERR_OUT_OF_RANGE : PT_OK;
    }
    if (tq >= thi) {
        *out = hi;
        return tq > thi ? PT_ERR_OUT_OF_RANGE : PT_OK;
    }
    for (int it = 0; it < 80; it++) {
        double mid = 0.5 * (lo + hi);
        if (pt_table2d_eval(m, w, mid, NULL) < tq)
            lo = mid;
        else
            hi = mid;
    }
    *out = 0.5 * (lo + hi);
    return PT_OK;
}

void pt_curve_stats_compute(int n, const double *w, const double *t, pt_curve_stats *o)
{
    memset(o, 0, sizeof *o);
    o->peak_torque_nm = -HUGE_VAL;
    o->peak_power_w = -HUGE_VAL;
    for (int i = 0; i < n; i++) {
        int sub = i < n - 1 ? 200 : 1;
        for (int j = 0; j < sub; j++) {
            double f = (double)j / sub;
            double ww = i < n - 1 ? w[i] + f * (w[i + 1] - w[i]) : w[i];
            double tt = i < n - 1 ? t[i] + f * (t[i + 1] - t[i]) : t[i];
            if (tt > o->peak_torque_nm) o->peak_torque_nm = tt, o->peak_torque_speed_radps = ww;
            if (tt * ww > o->peak_power_w) {
                o->peak_power_w = tt * ww;
                o->peak_power_speed_radps = ww;
                o->torque_at_peak_power_nm = tt;
            }
        }
    }
    o->torque_flexibility = o->torque_at_peak_power_nm > 0.0 ? o->peak_torque_nm / o->torque_at_peak_power_nm : 0.0;
    o->speed_flexibility = o->peak_torque_speed_radps > 0.0 ? o->peak_power_speed_radps / o->peak_torque_speed_radps : 0.0;
    o->flexibility = o->torque_flexibility * o->speed_flexibility;
}

double pt_engine_fmep_pa(const pt_engine_def *d, double w)
{
    return d->fmep_a_pa + d->fmep_b_pa_per_radps * w + d->fmep_c_pa_per_radps2 * w * w;
}

double pt_engine_mep_to_torque(const pt_engine *e, double mep)
{
    return mep * e->displacement_m3 / (2.0 * PT_PI * (e->strokes / 2.0));
}

double pt_engine_torque_to_mep(const pt_engine *e, double t)
{
    return t * 2.0 * PT_PI * (e->strokes / 2.0) / e->displacement_m3;
}

pt_status pt_engine_full_load_from_cycle(const pt_engine *e, int n, const double *w, double *brake, double *ind,
                                         pt_diag *diag)
{
    enum { NPTS = 720 };
    double p[NPTS], tg[NPTS];
    pt_status st = pt_engine_pressure_model(e, 1.0, NPTS, p, diag);
    if (st != PT_OK) return st;
    st = pt_engine_cylinder_torque(e, 0.0, NPTS, p, tg, NULL, NULL);
    if (st != PT_OK) return st;
    double mean = 0.0;
    for (int k = 0; k < NPTS; k++) mean += tg[k] / NPTS;
    double ti = mean * e->cylinders; /* the inertia torque has zero mean */
    for (int i = 0; i < n; i++) {
        if (ind) ind[i] = ti;
        if (brake) brake[i] = ti - pt_engine_mep_to_torque(e, pt_engine_fmep_pa(&e->def, w[i]));
    }
    return PT_OK;
}

void pt_engine_net_point(const pt_engine *e, double w, double gross, double fmep, pt_net_point *o)
{
    o->friction_torque_nm = pt_engine_mep_to_torque(e, fmep);
    o->gross_torque_nm = gross;
    o->indicated_torque_nm = gross + o->friction_torque_nm;
    o->accessory_power_w = e->def.accessory_power_w + e->def.accessory_torque_nm * w;
    o->accessory_torque_nm = w > 0.0 ? o->accessory_power_w / w : e->def.accessory_torque_nm;
    o->net_torque_nm = gross - o->accessory_torque_nm;
    o->gross_power_w = gross * w;
    o->net_power_w = o->net_torque_nm * w;
    o->mechanical_efficiency = o->indicated_torque_nm > 0.0 ? gross / o->indicated_torque_nm : 0.0;
}

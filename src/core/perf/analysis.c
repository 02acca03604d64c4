/* analysis.c - steady-state performance: top speed per gear, gradeability, start-ability, the
 * best-acceleration shift points, and the CPP power for a target time.
 *
 * Top speed in a gear: the highest v with F_t(v) = F_r + F_a (flat unless the options give a
 * constant grade), F_t at the options' throttle without the adhesion limit; when the engine
 * reaches its governor first the top speed is governor-limited (flagged).
 * Gradeability (Gillespie ch. 2, Wong ch. 3): the steepest theta with, at steady speed (a = 0),
 *   min(F_t(v), F_adh(theta)) >= F_r(theta) + F_a(v) + m g sin(theta)
 * where F_adh = mu W_driven(theta) includes the grade's weight transfer. Bisection on theta in
 * [0, 45 deg]; the per-gear figure is the maximum over the gear's speed range (scan, then a
 * golden-section refinement). Start-ability: the same at v = 0 in first gear with the clutch
 * slipping at the launch speed.
 * Best shift point: the speed where the acceleration in gear g+1 overtakes gear g (equal
 * tractive force when rotating masses are off: the crossing of the traction-diagram curves).
 */
#include "perf_internal.h"
#include "pt/pt_optimize.h"

#include <math.h>
#include <string.h>

#define MAX_GRADE_ANGLE_RAD 0.7853981633974483 /* 45 degrees = 100 % */

/* speed range in gear g for the static analyses */
static void speed_range(const pt_perf_sim *s, int g, double *v_lo, double *v_hi)
{
    double r = s->r;
    switch (s->kind) {
    case DT_GEARED: {
        double n = s->ratio[g];
        double wmax = s->src == SRC_ENGINE ? s->m->def.engine.max_speed_radps * 1.02 : s->w_shift;
        *v_lo = (s->src == SRC_ENGINE ? s->w_idle : 0.0) * r / n;
        *v_hi = wmax * r / n;
        return;
    }
    case DT_CVT:
        *v_lo = 0.0;
        *v_hi = s->m->def.engine.max_speed_radps * 1.02 * r / s->cvt_min;
        return;
    case DT_ELECTRIC:
        *v_lo = 0.0;
        *v_hi = s->w_shift * r / s->ratio[0];
        return;
    case DT_HYBRID:
        *v_lo = 0.0;
        *v_hi = s->hy.v_max_mps;
        return;
    default:
        *v_lo = 0.0;
        *v_hi = 150.0;
        return;
    }
}

static double net_force(const pt_perf_sim *s, int g, double v, double grade)
{
    ev e;
    int phase = pti_perf_static_phase(s, g, v);
    pti_perf_eval(s, 0.0, v, 0.0, phase, g, 0, &e);
    double fr, fa, fg;
    pt_model_road_load(s->m, v, grade, &fr, &fa, &fg);
    return e.f_avail - fr - fa - fg;
}

static double top_speed_gear(const pt_perf_sim *s, int g, double grade, int *engine_limited, pt_vmax_limit *limit)
{
    double lo, hi;
    speed_range(s, g, &lo, &hi);
    if (lo < 0.1) lo = 0.1;
    const int n = 24;
    double v_prev = hi, f_prev = net_force(s, g, hi, grade);
    *engine_limited = 0;
    *limit = PT_VMAX_POWER;
    if (f_prev >= 0.0) {
        /* still accelerating at the top of the range: the prime mover's speed limit where the
         * range ends there (geared, CVT, electric), else the end of the search */
        *engine_limited = 1;
        *limit = s->kind == DT_GEARED || s->kind == DT_CVT || s->kind == DT_ELECTRIC || s->kind == DT_HYBRID ? PT_VMAX_ENGINE_SPEED
                                                                                    : PT_VMAX_SEARCH_LIMIT;
        return hi;
    }
    /* walk down from the top of the range to the first speed that can still accelerate */
    for (int i = n - 1; i >= 0; i--) {
        double v = lo + (hi - lo) * i / n;
        double f = net_force(s, g, v, grade);
        if (f >= 0.0) {
            /* Illinois regula falsi on the bracket [v (net >= 0), v_prev (net < 0)] */
            double a = v, b = v_prev, fa_ = f, fb = f_prev;
            int side = 0;
            for (int k = 0; k < 80 && b - a > 1e-11 * b; k++) {
                double mid = (a * fb - b * fa_) / (fb - fa_);
                if (!(mid > a && mid < b)) mid = 0.5 * (a + b);
                double fm = net_force(s, g, mid, grade);
                if (fm >= 0.0) {
                    a = mid, fa_ = fm;
                    if (side == 1) fb *= 0.5;
                    side = 1;
                } else {
                    b = mid, fb = fm;
                    if (side == -1) fa_ *= 0.5;
                    side = -1;
                }
            }
            double vm = fabs(fa_) < fabs(fb) ? a : b;
            if (s->kind == DT_GEARED && s->src == SRC_ENGINE)
                *engine_limited = vm * s->ratio[g] / s->r > s->m->def.engine.max_speed_radps * (1.0 + 1e-9);
            if (s->kind == DT_HYBRID) *engine_limited = vm > s->hy.v_limit_mps * (1.0 + 1e-9);
            if (*engine_limited) *limit = PT_VMAX_ENGINE_SPEED;
            return vm;
        }
        v_prev = v;
        f_prev = f;
    }
    return 0.0;
}

/* largest theta in [0, th_max] with P cos(th) + Q sin(th) <= S (Q > 0): P cos + Q sin =
 * rho sin(th + phi), rho = hypot(P, Q), phi = atan2(P, Q); -1 when even th = 0 fails */
static double max_angle(double p, double q, double sv, double th_max)
{
    if (p > sv) return -1.0;
    double rho = hypot(p, q), phi = atan2(p, q);
    if (sv >= rho) return th_max;
    double th = asin(sv / rho) - phi;
    if (th < 0.0) th = 0.0;
    return th < th_max ? th : th_max;
}

/* Steady-state gradeability in closed form. Rolling resistance on a grade is k cos(th) + j
 * (k = c_r m g, (f0 + f1 v + f2 v^2) m g, or A; j = B v for the road-load model), so both the
 * power condition F >= k cos + j + F_a + W sin and the adhesion condition (load transfer at
 * a = 0, pt_axle_loads) are of the form P cos(th) + Q sin(th) <= S. */
static double grade_for_force(const pt_perf_sim *s, double f_avail, double v, int *traction_limited)
{
    const pt_body_def *b = &s->m->def.body;
    double fr, fa;
    pt_model_road_load(s->m, v, 0.0, &fr, &fa, NULL);
    double j = b->rolling_model == PT_ROLLING_ROAD_LOAD ? b->road_load_b_n_per_mps * v : 0.0;
    double k = fr - j;
    double w = s->mass * s->m->def.environment.gravity_mps2;
    double th1 = max_angle(k, w, f_avail - j - fa, MAX_GRADE_ANGLE_RAD);
    double th = th1;
    *traction_limited = 0;
    if (s->o.traction_limit) {
        double mu = b->tyre_road_friction, L = b->wheelbase_m, h = b->cg_height_m;
        double bb = b->cg_to_front_axle_m, c = L - bb, th2;
        switch (b->drive) {
        case PT_DRIVE_FRONT:
            th2 = max_angle(k - mu * w * c / L, w * (1.0 + mu * h / L), -j - fa * (1.0 + mu * h / L), MAX_GRADE_ANGLE_RAD);
            break;
        case PT_DRIVE_REAR:
            th2 = max_angle(k - mu * w * bb / L, w * (1.0 - mu * h / L), -j - fa * (1.0 - mu * h / L), MAX_GRADE_ANGLE_RAD);
            break;
        default:
            th2 = max_angle(k - mu * w, w, -j - fa, MAX_GRADE_ANGLE_RAD);
            break;
        }
        if (th2 < th) {
            th = th2;
            *traction_limited = 1;
        }
    }
    return th > 0.0 ? tan(th) : 0.0;
}

double pt_perf_gradeability_at(const pt_perf_sim *s, int g, double v, int *traction_limited)
{
    int tl = 0;
    double f = pt_perf_tractive_force_n(s, g, v, NULL);
    double gr = grade_for_force(s, f, v, &tl);
    if (traction_limited) *traction_limited = tl;
    return gr;
}

static double accel_in(const pt_perf_sim *s, int g, double v)
{
    ev e;
    int ph = pti_perf_static_phase(s, g, v); /* the launch clutch's slip aside (as before) */
    pti_perf_eval(s, 0.0, v, 0.0, ph == PH_LAUNCH ? PH_LOCKED : ph, g, 1, &e);
    return e.a;
}

pt_status pt_perf_static_analysis(const pt_perf_sim *s, pt_perf_static *out, pt_diag *diag)
{
    (void)diag;
    memset(out, 0, sizeof *out);
    double grade = s->o.grade_by_distance ? 0.0 : s->o.grade;
    int ng = s->kind == DT_GEARED ? s->n_gears : 1;
    out->n_gears = ng;
    out->v_max_gear = 0;
    for (int g = 0; g < ng; g++) {
        int el = 0;
        double vm = top_speed_gear(s, g, grade, &el, &out->v_max_limited_by[g]);
        out->v_max_gear_mps[g] = vm;
        out->v_max_engine_limited[g] = el;
        if (vm > out->v_max_mps) {
            out->v_max_mps = vm;
            out->v_max_gear = g;
        }
        /* gradeability: scan the speed range, refine around the best point */
        double lo, hi;
        speed_range(s, g, &lo, &hi);
        if (s->kind == DT_GEARED && s->src == SRC_ENGINE) hi = s->m->def.engine.max_speed_radps * s->r / s->ratio[g];
        if (hi > 120.0) hi = 120.0;
        if (lo < 0.5) lo = 0.5;
        const int n = 24;
        double best = -1.0, best_v = lo;
        int best_i = 0;
        for (int i = 0; i <= n; i++) {
            double v = lo + (hi - lo) * i / n;
            double gr = pt_perf_gradeability_at(s, g, v, NULL);
            if (gr > best) {
                best = gr;
                best_v = v;
                best_i = i;
            }
        }
        double a = lo + (hi - lo) * (best_i > 0 ? best_i - 1 : 0) / n;
        double b = lo + (hi - lo) * (best_i < n ? best_i + 1 : n) / n;
        const double gr_ = 0.6180339887498949;
        double x1 = b - gr_ * (b - a), x2 = a + gr_ * (b - a);
        double f1 = pt_perf_gradeability_at(s, g, x1, NULL), f2 = pt_perf_gradeability_at(s, g, x2, NULL);
        for (int k = 0; k < 30; k++) {
            if (f1 < f2) {
                a = x1, x1 = x2, f1 = f2, x2 = a + gr_ * (b - a);
                f2 = pt_perf_gradeability_at(s, g, x2, NULL);
            } else {
                b = x2, x2 = x1, f2 = f1, x1 = b - gr_ * (b - a);
                f1 = pt_perf_gradeability_at(s, g, x1, NULL);
            }
        }
        double vr = 0.5 * (a + b);
        int tl = 0;
        double gref = pt_perf_gradeability_at(s, g, vr, &tl);
        if (gref > best) {
            best = gref;
            best_v = vr;
        } else {
            pt_perf_gradeability_at(s, g, best_v, &tl);
        }
        out->gradeability_gear[g] = best > 0.0 ? best : 0.0;
        out->gradeability_speed_mps[g] = best_v;
        out->gradeability_traction_limited[g] = tl;
        out->gradeability_limited_by[g] = out->gradeability_gear[g] >= tan(MAX_GRADE_ANGLE_RAD) * (1.0 - 1e-9)
                                              ? PT_GRADE_SEARCH_LIMIT
                                          : tl ? PT_GRADE_TRACTION
                                               : PT_GRADE_POWER;
        if (out->gradeability_gear[g] > out->gradeability_max) out->gradeability_max = out->gradeability_gear[g];
        /* best shift point to the next gear */
        if (s->kind == DT_GEARED && g + 1 < ng) {
            double v_lo = lo, v_hi = s->w_shift * s->r / s->ratio[g];
            double v_next_min = (s->src == SRC_ENGINE ? s->w_idle * 1.5 : 0.0) * s->r / s->ratio[g + 1];
            if (v_lo < v_next_min) v_lo = v_next_min;
            out->best_shift_speed_mps[g] = 0.0;
            const int m = 40;
            double prev = accel_in(s, g, v_lo) - accel_in(s, g + 1, v_lo);
            out->best_shift_kind[g] = prev > 0.0 ? PT_BEST_SHIFT_AT_LIMIT : PT_BEST_SHIFT_AT_ONCE;
            for (int i = 1; i <= m && prev > 0.0; i++) {
                double v = v_lo + (v_hi - v_lo) * i / m;
                double d = accel_in(s, g, v) - accel_in(s, g + 1, v);
                if (d <= 0.0) {
                    double aa = v_lo + (v_hi - v_lo) * (i - 1) / m, bb = v;
                    for (int k = 0; k < 50; k++) {
                        double mid = 0.5 * (aa + bb);
                        if (accel_in(s, g, mid) - accel_in(s, g + 1, mid) > 0.0)
                            aa = mid;
                        else
                            bb = mid;
                    }
                    out->best_shift_speed_mps[g] = 0.5 * (aa + bb);
                    out->best_shift_kind[g] = PT_BEST_SHIFT_CROSSING;
                    break;
                }
                prev = d;
            }
        }
    }
    /* start-ability: first gear at rest with the clutch slipping */
    int tl = 0;
    double f0 = pt_perf_tractive_force_n(s, 0, 0.0, NULL);
    out->startability = grade_for_force(s, f0, 0.0, &tl);
    return PT_OK;
}

pt_status pt_cpp_power_for_time(const pt_model *m, const pt_perf_opts *opts, double speed_mps, double target_s,
                                double *power_w, pt_diag *diag)
{
    if (!(speed_mps > 0.0) || !(target_s > 0.0))
        return pt_diag_fail(diag, PT_ERR_OUT_OF_RANGE, "perf.target", "speed and time must be positive", "> 0");
    pt_perf_opts o = opts ? *opts : pt_perf_opts_default();
    o.mode = PT_PERF_CPP;
    o.stop_speed_mps = speed_mps;
    o.sample_dt_s = 0.0;
    o.t_max_s = 10.0 * target_s + 100.0;
    o.power_w = 1000.0;
    pt_perf_sim *s;
    pt_status st = pt_perf_sim_create(m, &o, 0, &s, diag);
    if (st != PT_OK) return st;
    /* bracket: the no-resistance closed form is a lower bound on the power */
    double me = m->def.body.mass_kg;
    double lo = me * speed_mps * speed_mps / (2.0 * target_s) / s->eta * 0.5, hi = lo * 4.0;
    pt_perf_result r;
    int bracketed = 0;
    for (int k = 0; k < 30 && !bracketed; k++) {
        s->power_w = hi;
        st = pt_perf_run(s, &r, diag);
        if (st != PT_OK) break;
        if (r.v_end_mps >= speed_mps * (1.0 - 1e-9) && r.t_end_s <= target_s) {
            bracketed = 1;
        } else {
            lo = hi;
            hi *= 2.0;
        }
    }
    if (st == PT_OK && !bracketed) {
        pt_perf_sim_destroy(s);
        return pt_diag_fail_value(diag, PT_ERR_INFEASIBLE, "perf.target_s",
                                  "no power reaches the speed in this time (adhesion-limited)", target_s, NULL);
    }
    for (int k = 0; st == PT_OK && k < 80 && hi - lo > 1e-7 * hi; k++) {
        double mid = 0.5 * (lo + hi);
        s->power_w = mid;
        st = pt_perf_run(s, &r, diag);
        if (st != PT_OK) break;
        if (r.v_end_mps >= speed_mps * (1.0 - 1e-9) && r.t_end_s <= target_s)
            hi = mid;
        else
            lo = mid;
    }
    pt_perf_sim_destroy(s);
    if (st != PT_OK) return st;
    *power_w = hi;
    return PT_OK;
}

typedef struct grade_at {
    const pt_perf_sim *s;
    int g;
} grade_at;

static double grade_at_speed(double v, void *user)
{
    const grade_at *c = user;
    return pt_perf_gradeability_at(c->s, c->g, v, NULL);
}

/* best gradeability of gear g over its speed range: a coarse scan, then golden section */
static double best_grade_in_gear(const pt_perf_sim *s, int g, int n, int iters, double *v_best, int *tl_out)
{
    double lo, hi;
    speed_range(s, g, &lo, &hi);
    if (s->kind == DT_GEARED && s->src == SRC_ENGINE) hi = s->m->def.engine.max_speed_radps * s->r / s->ratio[g];
    if (hi > 120.0) hi = 120.0;
    if (lo < 0.5) lo = 0.5;
    double best = -1.0, bv = lo;
    int bi = 0;
    for (int i = 0; i <= n; i++) {
        double v = lo + (hi - lo) * i / n;
        double gr = pt_perf_gradeability_at(s, g, v, NULL);
        if (gr > best) best = gr, bv = v, bi = i;
    }
    double a = lo + (hi - lo) * (bi > 0 ? bi - 1 : 0) / n, b = lo + (hi - lo) * (bi < n ? bi + 1 : n) / n;
    grade_at at = {s, g};
    double vr = pt_golden_section(grade_at_speed, &at, 1, iters, &a, &b, NULL, NULL);
    int tl = 0;
    double gref = pt_perf_gradeability_at(s, g, vr, &tl);
    if (gref > best) {
        best = gref, bv = vr;
    } else {
        pt_perf_gradeability_at(s, g, bv, &tl);
    }
    if (v_best) *v_best = bv;
    if (tl_out) *tl_out = tl;
    return best > 0.0 ? best : 0.0;
}

pt_status pt_perf_design_figures(const pt_perf_sim *s, double *v_max, double *grade, pt_diag *diag)
{
    (void)diag;
    double gr = s->o.grade_by_distance ? 0.0 : s->o.grade;
    int ng = s->kind == DT_GEARED ? s->n_gears : 1;
    double vm = 0.0;
    for (int g = ng >= 2 ? ng - 2 : 0; g < ng; g++) {
        int el;
        pt_vmax_limit lim;
        double v = top_speed_gear(s, g, gr, &el, &lim);
        if (v > vm) vm = v;
    }
    *v_max = vm;
    *grade = best_grade_in_gear(s, 0, 8, 16, NULL, NULL);
    return PT_OK;
}

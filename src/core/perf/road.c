/* road.c - resistive forces, axle loads and the adhesion limit.
 *
 * Rolling resistance correlations (the vehicle file's constant / polynomial / A-B-C models are in
 * vehicle/model.c; these add the published speed laws):
 *   Wong (Theory of Ground Vehicles, ch. 1):  f_r = 0.01 (1 + V/160), V in km/h
 *   Gillespie (Fundamentals of Vehicle Dynamics, ch. 4): f_r = f0 + 3.24 fs (V/100)^2.5, V in mph
 *   SAE J2452 power law: F_r = p^alpha Z^beta (a + b V + c V^2), p kPa, Z N, V km/h
 * Axle loads (Gillespie ch. 2), aero lift neglected, drag acting at the CG height h:
 *   W_f = (W c cos th - (m a + W sin th + F_a) h) / L,  W_r = W cos th - W_f
 * with b = CG-to-front, c = L - b. Adhesion limit F <= mu W_driven, solved in closed form for the
 * acceleration it produces, a = (F - R)/m_eff, since W_driven is linear in F. All-wheel drive
 * assumes an ideal torque split: F <= mu W cos th.
 */
#include "perf_internal.h"
#include "pt/pt_perf.h"
#include "pt/pt_units.h"

#include <math.h>

double pt_rolling_coefficient_wong(double v) { return 0.01 * (1.0 + pt_mps_to_kmh(fabs(v)) / 160.0); }

double pt_rolling_coefficient_gillespie(double f0, double fs, double v)
{
    return f0 + 3.24 * fs * pow(pt_mps_to_mph(fabs(v)) / 100.0, 2.5);
}

double pt_rolling_force_sae_j2452(double pressure_pa, double load_n, double alpha, double beta, double a,
                                  double b, double c, double v)
{
    double vk = pt_mps_to_kmh(fabs(v));
    return pow(pt_pa_to_kpa(pressure_pa), alpha) * pow(load_n, beta) * (a + b * vk + c * vk * vk);
}

void pt_road_forces_eval(const pt_model *m, double v, double grade, pt_road_forces *out)
{
    pt_model_road_load(m, v, grade, &out->rolling_n, &out->aero_n, &out->grade_n);
    out->total_n = out->rolling_n + out->aero_n + out->grade_n;
    out->power_w = out->total_n * v;
}

void pt_axle_loads(const pt_model *m, double a, double grade, double aero_n, double *front_n, double *rear_n)
{
    const pt_body_def *b = &m->def.body;
    double th = atan(grade), w = b->mass_kg * m->def.environment.gravity_mps2;
    double L = b->wheelbase_m, c = L - b->cg_to_front_axle_m;
    double wf = (w * c * cos(th) - (b->mass_kg * a + w * sin(th) + aero_n) * b->cg_height_m) / L;
    double wt = w * cos(th);
    if (front_n) *front_n = wf;
    if (rear_n) *rear_n = wt - wf;
}

double pt_driven_axle_load(const pt_model *m, double a, double grade, double aero_n)
{
    double f, r;
    pt_axle_loads(m, a, grade, aero_n, &f, &r);
    switch (m->def.body.drive) {
    case PT_DRIVE_FRONT: return f > 0.0 ? f : 0.0;
    case PT_DRIVE_REAR: return r > 0.0 ? r : 0.0;
    case PT_DRIVE_ALL: break;
    }
    return f + r;
}

double pt_traction_limit_n(const pt_model *m, double grade, double resist_n, double aero_n, double mass_eff_kg)
{
    double th = atan(grade);
    return pti_traction_limit_cs(m, cos(th), sin(th), resist_n, aero_n, mass_eff_kg);
}

double pti_traction_limit_cs(const pt_model *m, double cth, double sth, double resist_n, double aero_n,
                             double mass_eff_kg)
{
    const pt_body_def *b = &m->def.body;
    double mu = b->tyre_road_friction;
    double w = b->mass_kg * m->def.environment.gravity_mps2;
    if (b->drive == PT_DRIVE_ALL) return mu * w * cth;
    double L = b->wheelbase_m, h = b->cg_height_m, c = L - b->cg_to_front_axle_m, bb = b->cg_to_front_axle_m;
    double k = b->mass_kg / mass_eff_kg; /* m a = k (F - R) */
    /* front: F = mu (W c cos - (k (F - R) + W sin + Fa) h) / L
     * rear:  F = mu (W b cos + (k (F - R) + W sin + Fa) h) / L */
    double s = b->drive == PT_DRIVE_FRONT ? -1.0 : 1.0;
    double arm = b->drive == PT_DRIVE_FRONT ? c : bb;
    double num = mu * (w * arm * cth + s * (-k * resist_n + w * sth + aero_n) * h) / L;
    double den = 1.0 - s * mu * k * h / L;
    double f = den > 0.0 ? num / den : HUGE_VAL;
    return f > 0.0 ? f : 0.0;
}

/* model.c - building the immutable vehicle model and its basic queries.
 *
 * Road load (Gillespie ch. 4, Wong ch. 3): on a grade theta = atan(grade),
 *   rolling  F_r = c_r m g cos(theta)                        (constant model)
 *            F_r = (f0 + f1 v + f2 v^2) m g cos(theta)       (polynomial model)
 *   aero     F_a = 1/2 rho Cd A (v + v_wind) |v + v_wind|
 *   grade    F_g = m g sin(theta)
 * With road-load coefficients, F_r + F_a = A + B v + C v^2 (the coast-down form, flat road), and
 * only the A term is scaled by cos(theta) on a grade.
 * vehicle.rolling_resistance.model picks the form of the file; create turns the published laws
 * into the polynomial, exactly on a flat road (MODELS.md 3.2):
 *   Wong (Theory of Ground Vehicles ch. 1): f_r = 0.01 (1 + V/160), V km/h
 *            -> f0 = 0.01, f1 = 0.01 * 3.6 / 160 s/m, f2 = 0
 *   SAE J2452 power law: F_r = n p^alpha Z^beta (a + b V + c V^2), p kPa, Z = m g / n N, V km/h
 *            -> f0 = K a / (m g), f1 = 3.6 K b / (m g), f2 = 3.6^2 K c / (m g), K = n p^alpha Z^beta
 * On a grade the polynomial scales by cos(theta) where the power law would scale by
 * cos(theta)^beta (0.4 % apart at beta = 0.9 on a 30 % grade); the tyre loads are taken equal.
 * The flat-road coefficients r0 + r1 v + r2 v^2 (rolling) and c_a v^2 (aero) come from one function
 * (pti_model_road_load_split), which the cycle run's fast path and pt_model_road_load_coefficients use.
 * The mass factor is the inertia component's (components/inertia.c), the driveline's ratio and
 * efficiency the driveline component's (components/driveline.c).
 */
#include "model_internal.h"
#include "../fastsim/fastsim_curve.h"
#include "pt/pt_alloc.h"
#include "pt/pt_component.h"
#include "pt/pt_consumption.h"
#include "pt/pt_units.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static pt_status table_from_curve(const pt_curve *c, pt_oor_policy policy, pt_table1d **out,
                                  const char *field, pt_diag *diag)
{
    pt_status st = pt_table1d_create(c->n, c->x, c->y, policy, out, diag);
    if (st != PT_OK) pt_diag_prefix_field(diag, field);
    return st;
}

static pt_status table_from_grid(const pt_grid *g, pt_oor_policy policy, pt_table2d **out,
                                 const char *field, pt_diag *diag)
{
    pt_status st = pt_table2d_create(g->nx, g->x, g->ny, g->y, g->z, policy, out, diag);
    if (st != PT_OK) pt_diag_prefix_field(diag, field);
    return st;
}

static void point_grid(pt_grid *g, const pt_table2d *t)
{
    if (!t) {
        memset(g, 0, sizeof *g);
        return;
    }
    g->nx = t->nx;
    g->ny = t->ny;
    g->x = t->x;
    g->y = t->y;
    g->z = t->z;
}

#define KMH_PER_MPS 3.6

static pt_status need_unused(double v, const char *field, const char *form, pt_diag *diag)
{
    if (v == 0.0) return PT_OK;
    return pt_diag_fail_value(diag, PT_ERR_INVALID_ARG, field, "not used by this rolling-resistance model", v, form);
}

/* vehicle.rolling_resistance.model -> the polynomial (see the header comment), and the checks
 * of the keys that pt_vehicle_def_validate does not know. */
static pt_status resolve_forms(pt_vehicle_def *d, pt_diag *diag)
{
    pt_body_def *b = &d->body;
    pt_status st = PT_OK;
    if (b->rolling_form != PT_ROLLING_FORM_AS_GIVEN) {
        if (b->rolling_model == PT_ROLLING_ROAD_LOAD)
            return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "vehicle.rolling_resistance.model",
                                "road_load replaces the rolling resistance: give one of them",
                                "one rolling-resistance description");
        const char *form = b->rolling_form == PT_ROLLING_FORM_CONSTANT    ? "0 with model constant"
                           : b->rolling_form == PT_ROLLING_FORM_POWER_LAW ? "0 with model power_law"
                                                                          : "0 with model wong";
        st = need_unused(b->f0, "vehicle.rolling_resistance.f0", form, diag);
        if (st == PT_OK) st = need_unused(b->f1_s_per_m, "vehicle.rolling_resistance.f1_s_per_m", form, diag);
        if (st == PT_OK) st = need_unused(b->f2_s2_per_m2, "vehicle.rolling_resistance.f2_s2_per_m2", form, diag);
        if (st != PT_OK) return st;
    }
    double mg = b->mass_kg * d->environment.gravity_mps2;
    switch (b->rolling_form) {
    case PT_ROLLING_FORM_AS_GIVEN:
        break;
    case PT_ROLLING_FORM_CONSTANT:
        if (!(b->rolling_resistance_coefficient >= 0.0 && b->rolling_resistance_coefficient <= 0.5))
            return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "vehicle.rolling_resistance_coefficient",
                                      "out of range", b->rolling_resistance_coefficient, "0 to 0.5");
        b->rolling_model = PT_ROLLING_CONSTANT;
        break;
    case PT_ROLLING_FORM_WONG:
        b->rolling_model = PT_ROLLING_POLYNOMIAL;
        b->f0 = 0.01;
        b->f1_s_per_m = 0.01 * (KMH_PER_MPS / 160.0);
        b->f2_s2_per_m2 = 0.0;
        break;
    case PT_ROLLING_FORM_POWER_LAW: {
        int n = b->rolling_tyre_count ? b->rolling_tyre_count : 4;
        if (n < 1 || n > 32)
            return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "vehicle.rolling_resistance.tyre_count",
                                      "out of range", (double)n, "1 to 32");
        double p_kpa = b->rolling_tyre_pressure_pa / 1000.0;
        if (b->rolling_pl_alpha != 0.0 && !(p_kpa > 0.0 && isfinite(p_kpa)))
            return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "vehicle.rolling_resistance.tyre_pressure_kpa",
                                      "the power law needs the tyre pressure", p_kpa, "> 0");
        const char *names[5] = {"vehicle.rolling_resistance.alpha", "vehicle.rolling_resistance.beta",
                                "vehicle.rolling_resistance.a", "vehicle.rolling_resistance.b_h_per_km",
                                "vehicle.rolling_resistance.c_h2_per_km2"};
        double vals[5] = {b->rolling_pl_alpha, b->rolling_pl_beta, b->rolling_pl_a, b->rolling_pl_b_h_per_km,
                          b->rolling_pl_c_h2_per_km2};
        for (int i = 0; i < 5; i++)
            if (!isfinite(vals[i]) || (i == 2 && !(vals[i] > 0.0)) || (i == 4 && vals[i] < 0.0))
                return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, names[i],
                                          i == 2 ? "the power law needs its constant term" : "out of range", vals[i],
                                          i == 2 ? "> 0" : i == 4 ? ">= 0" : "finite");
        double k = n * (b->rolling_pl_alpha != 0.0 ? pow(p_kpa, b->rolling_pl_alpha) : 1.0) *
                   pow(mg / n, b->rolling_pl_beta);
        b->rolling_model = PT_ROLLING_POLYNOMIAL;
        b->f0 = k * b->rolling_pl_a / mg;
        b->f1_s_per_m = k * b->rolling_pl_b_h_per_km * KMH_PER_MPS / mg;
        b->f2_s2_per_m2 = k * b->rolling_pl_c_h2_per_km2 * (KMH_PER_MPS * KMH_PER_MPS) / mg;
        if (!isfinite(b->f0) || !isfinite(b->f1_s_per_m) || !isfinite(b->f2_s2_per_m2))
            return pt_diag_fail(diag, PT_ERR_OUT_OF_RANGE, "vehicle.rolling_resistance",
                                "the power-law constants give a non-finite force", "finite constants");
        break;
    }
    default:
        return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "vehicle.rolling_resistance.model", "unknown model", NULL);
    }
    const pt_transmission_def *t = &d->transmission;
    if (!(t->loss_torque_nm >= 0.0 && isfinite(t->loss_torque_nm)))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "transmission.loss_torque_nm", "out of range",
                                  t->loss_torque_nm, ">= 0");
    if (!(t->loss_nms_per_rad >= 0.0 && isfinite(t->loss_nms_per_rad)))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "transmission.loss_nms_per_rad", "out of range",
                                  t->loss_nms_per_rad, ">= 0");
    if (!(t->loss_fraction >= 0.0 && t->loss_fraction < 1.0))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "transmission.loss_fraction", "out of range",
                                  t->loss_fraction, "0 to < 1");
    if (d->engine.part_throttle_model != 0 && d->engine.part_throttle_model != 1)
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "engine.part_throttle_model", "unknown model",
                                  (double)d->engine.part_throttle_model, "mt or linear");
    return PT_OK;
}

/* An imported FASTSim file (a `fastsim:` section with an engine, no engine.fuel_map_file) gets
 * a fuel map synthesised from FASTSim's own engine description, so the native map-based model
 * runs it. FASTSim gives efficiency against output power alone, eta(P / P_max), on 12
 * breakpoints (pti_fastsim_fc_curve); the map holds the fuel rate
 *     m_f(w, T) = F(T w) / LHV,  F(P) = P / eta(P / P_max) with eta linear between breakpoints,
 * held at eta(1) above P_max. Below the first non-zero breakpoint x1 the fuel power runs
 * linearly from F(0) = fastsim.idle_fc_kw (FASTSim's idle fuel power) to F(x1 P_max), instead of
 * falling to zero with the output. The grid spans the full-load curve's speeds and torques from
 * 0 to its peak, SYNTH_N points each (the product T w varies smoothly on it). Returns PT_OK
 * without a map when the section cannot give one (no engine power, a curve with a non-positive
 * efficiency): the run's own check then names the missing map. */
#define SYNTH_N 25
static pt_status fuel_map_from_fastsim(pt_model *m, pt_diag *diag)
{
    const pt_fastsim_def *f = &m->def.fastsim;
    const pt_curve *fl = &m->def.engine.full_load_torque;
    if (f->powertrain == PT_FASTSIM_NONE || f->powertrain == PT_FASTSIM_BEV || !(f->fc_max_w > 0.0) || fl->n < 2)
        return PT_OK;
    if ((f->n_fc_eff && f->n_fc_eff != PT_FASTSIM_FC_POINTS) ||
        (f->n_fc_pwr_out_frac && f->n_fc_pwr_out_frac != PT_FASTSIM_FC_POINTS))
        return PT_OK;
    const double *xf, *ef;
    pti_fastsim_fc_curve(f, &xf, &ef);
    for (int k = 1; k < PT_FASTSIM_FC_POINTS; k++)
        if (!(ef[k] > 0.0) || !(xf[k] > xf[k - 1])) return PT_OK;
    double lhv = pt_model_fuel_properties(m).lhv_j_per_kg, pmax = f->fc_max_w;
    double idle_w = f->idle_fc_w > 0.0 ? f->idle_fc_w : 0.0;
    double w0 = fl->x[0], w1 = fl->x[fl->n - 1], tmax = 0.0;
    for (int i = 0; i < fl->n; i++) tmax = fl->y[i] > tmax ? fl->y[i] : tmax;
    if (!(lhv > 0.0) || !(w1 > w0) || !(tmax > 0.0)) return PT_OK;
    pt_table1d *eta;
    pt_status st = pt_table1d_create(PT_FASTSIM_FC_POINTS, xf, ef, PT_OOR_CLAMP, &eta, diag);
    if (st != PT_OK) {
        pt_diag_prefix_field(diag, "fastsim.fc_eff_map");
        return st;
    }
    double x[SYNTH_N], y[SYNTH_N], z[SYNTH_N * SYNTH_N];
    double x1 = xf[1], f1 = x1 * pmax / pt_table1d_eval(eta, x1, NULL);
    for (int i = 0; i < SYNTH_N; i++) {
        x[i] = w0 + (w1 - w0) * i / (SYNTH_N - 1);
        y[i] = tmax * i / (SYNTH_N - 1);
    }
    for (int i = 0; i < SYNTH_N; i++)
        for (int j = 0; j < SYNTH_N; j++) {
            double p = x[i] * y[j], frac = p / pmax, fuel_w;
            if (frac < x1) fuel_w = idle_w + (f1 - idle_w) * frac / x1;
            else fuel_w = p / pt_table1d_eval(eta, frac, NULL); /* held at eta(1) above P_max */
            z[i * SYNTH_N + j] = fuel_w / lhv;
        }
    pt_table1d_destroy(eta);
    st = pt_table2d_create(SYNTH_N, x, SYNTH_N, y, z, PT_OOR_CLAMP, &m->fuel_map, diag);
    if (st == PT_OK) m->fuel_map_synthesised = 1;
    else pt_diag_prefix_field(diag, "fastsim.fc_eff_map");
    return st;
}

static pt_status model_create(const pt_vehicle_def *def, int road_only, pt_model **out, pt_diag *diag)
{
    if (!out) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "", "output pointer is NULL", NULL);
    *out = NULL;
    pt_status st = road_only ? pt_vehicle_def_validate_road(def, diag) : pt_vehicle_def_validate(def, diag);
    if (st != PT_OK) return st;
    pt_model *m = pt_calloc(1, sizeof *m);
    if (!m) return pt_diag_fail(diag, PT_ERR_NO_MEMORY, "", NULL, NULL);
    m->def = *def;
    pt_vehicle_def *d = &m->def;
    const pt_engine_def *e = &def->engine;
    st = resolve_forms(d, diag);
    if (st == PT_OK && e->full_load_torque.n)
        st = table_from_curve(&e->full_load_torque, PT_OOR_CLAMP, &m->full_load, "engine.full_load_torque", diag);
    if (st == PT_OK && e->closed_throttle_torque.n)
        st = table_from_curve(&e->closed_throttle_torque, PT_OOR_EXTRAPOLATE, &m->closed_throttle,
                              "engine.closed_throttle_torque", diag);
    if (st == PT_OK && e->fuel_map.nx)
        st = table_from_grid(&e->fuel_map, PT_OOR_CLAMP, &m->fuel_map, "engine.fuel_map_file", diag);
    else if (st == PT_OK && !road_only)
        st = fuel_map_from_fastsim(m, diag);
    if (st == PT_OK && def->motor.efficiency_map.nx)
        st = table_from_grid(&def->motor.efficiency_map, PT_OOR_CLAMP, &m->motor_eff, "motor.map_file", diag);
    if (st == PT_OK && def->motor.envelope_torque.n)
        st = table_from_curve(&def->motor.envelope_torque, PT_OOR_CLAMP, &m->motor_envelope,
                              "motor.envelope", diag);
    if (st == PT_OK && def->motor.envelope_regen_torque.n)
        st = table_from_curve(&def->motor.envelope_regen_torque, PT_OOR_CLAMP, &m->motor_regen_envelope,
                              "motor.envelope", diag);
    if (st == PT_OK && def->battery.ocv_v.n) {
        st = table_from_curve(&def->battery.ocv_v, PT_OOR_CLAMP, &m->ocv, "battery.ocv", diag);
        if (st == PT_OK)
            st = table_from_curve(&def->battery.r_discharge_ohm, PT_OOR_CLAMP, &m->r_dis, "battery.r_discharge", diag);
        if (st == PT_OK)
            st = table_from_curve(&def->battery.r_charge_ohm, PT_OOR_CLAMP, &m->r_chg, "battery.r_charge", diag);
    }
    const pt_motor_def *gd = &def->hybrid.generator;
    if (st == PT_OK && gd->efficiency_map.nx)
        st = table_from_grid(&gd->efficiency_map, PT_OOR_CLAMP, &m->gen_eff, "hybrid.generator.map_file", diag);
    if (st == PT_OK && gd->envelope_torque.n)
        st = table_from_curve(&gd->envelope_torque, PT_OOR_CLAMP, &m->gen_envelope, "hybrid.generator.envelope",
                              diag);
    if (st == PT_OK && gd->envelope_regen_torque.n)
        st = table_from_curve(&gd->envelope_regen_torque, PT_OOR_CLAMP, &m->gen_regen_envelope,
                              "hybrid.generator.envelope", diag);
    if (st != PT_OK) {
        pt_model_destroy(m);
        return st;
    }
    point_grid(&d->engine.fuel_map, m->fuel_map);
    point_grid(&d->motor.efficiency_map, m->motor_eff);
    point_grid(&d->hybrid.generator.efficiency_map, m->gen_eff);
    /* the machines as components: each def with the tables built from it */
    m->motor = (pti_machine){&d->motor, m->motor_envelope, m->motor_regen_envelope, m->motor_eff};
    m->generator = (pti_machine){&d->hybrid.generator, m->gen_envelope, m->gen_regen_envelope, m->gen_eff};
    if (d->engine.full_load_torque.n && d->engine.max_speed_radps == 0.0)
        d->engine.max_speed_radps = d->engine.full_load_torque.x[d->engine.full_load_torque.n - 1];
    if (d->body.cg_to_front_axle_m == 0.0) d->body.cg_to_front_axle_m = 0.5 * d->body.wheelbase_m;
    if (d->transmission.overrun_efficiency == 0.0) d->transmission.overrun_efficiency = d->transmission.efficiency;
    *out = m;
    return PT_OK;
}

pt_status pt_model_create(const pt_vehicle_def *def, pt_model **out, pt_diag *diag)
{
    return model_create(def, 0, out, diag);
}

pt_status pt_model_create_road(const pt_vehicle_def *def, pt_model **out, pt_diag *diag)
{
    return model_create(def, 1, out, diag);
}

void pt_model_destroy(pt_model *m)
{
    if (!m) return;
    pt_table1d_destroy(m->full_load);
    pt_table1d_destroy(m->closed_throttle);
    pt_table2d_destroy(m->fuel_map);
    pt_table2d_destroy(m->motor_eff);
    pt_table1d_destroy(m->motor_envelope);
    pt_table1d_destroy(m->motor_regen_envelope);
    pt_table1d_destroy(m->ocv);
    pt_table1d_destroy(m->r_dis);
    pt_table1d_destroy(m->r_chg);
    pt_table1d_destroy(m->gen_envelope);
    pt_table1d_destroy(m->gen_regen_envelope);
    pt_table2d_destroy(m->gen_eff);
    pt_free(m);
}

const pt_vehicle_def *pt_model_def(const pt_model *m) { return &m->def; }
const pt_table1d *pt_model_full_load(const pt_model *m) { return m->full_load; }
const pt_table1d *pt_model_closed_throttle(const pt_model *m) { return m->closed_throttle; }
const pt_table2d *pt_model_fuel_map(const pt_model *m) { return m->fuel_map; }
int pt_model_fuel_map_synthesised(const pt_model *m) { return m->fuel_map_synthesised; }
int pt_model_has_engine(const pt_model *m) { return m->full_load != NULL; }
int pt_model_has_motor(const pt_model *m)
{
    return m->def.motor.max_power_w > 0.0 || m->def.motor.envelope_torque.n > 0;
}
int pt_model_has_battery(const pt_model *m)
{
    return m->def.battery.capacity_ah > 0.0 || m->def.battery.ocv_v.n > 0;
}
pt_status pt_model_powertrain(const pt_model *m, pt_powertrain *out, pt_diag *diag)
{
    pt_architecture arch = m->def.hybrid.architecture;
    if (arch == PT_ARCH_SERIES || arch == PT_ARCH_PARALLEL || arch == PT_ARCH_POWER_SPLIT) {
        if (!pt_model_has_engine(m))
            return pt_diag_fail(diag, PT_ERR_MISSING, "engine", "a hybrid needs an engine", "an engine section");
        if (!pt_model_has_motor(m))
            return pt_diag_fail(diag, PT_ERR_MISSING, "motor", "a hybrid needs a traction motor", "a motor section");
        if (!pt_model_has_battery(m))
            return pt_diag_fail(diag, PT_ERR_MISSING, "battery", "a hybrid needs a battery", "a battery section");
        int gen = m->def.hybrid.generator.max_power_w > 0.0 || m->def.hybrid.generator.envelope_torque.n > 0;
        if (arch != PT_ARCH_PARALLEL && !gen)
            return pt_diag_fail(diag, PT_ERR_MISSING, "hybrid.generator",
                                "a series or power-split hybrid needs its generator (MG1)", "a hybrid.generator section");
        if (arch == PT_ARCH_POWER_SPLIT && !(m->def.hybrid.ring_teeth > 0 && m->def.hybrid.sun_teeth > 0))
            return pt_diag_fail(diag, PT_ERR_MISSING, "hybrid.ring_teeth", "a power split needs its planetary's teeth",
                                "ring_teeth and sun_teeth");
        if (out) *out = PT_POWERTRAIN_HYBRID;
        return PT_OK;
    }
    int electric = arch == PT_ARCH_BEV || !pt_model_has_engine(m);
    if (electric && !pt_model_has_motor(m))
        return pt_diag_fail(diag, PT_ERR_MISSING, "motor", "a battery-electric vehicle needs a motor", NULL);
    if (out) *out = electric ? PT_POWERTRAIN_ELECTRIC : PT_POWERTRAIN_ENGINE;
    return PT_OK;
}

int pt_model_gear_count(const pt_model *m) { return m->def.transmission.n_gears; }

void pt_model_engine_summary(const pt_model *m, pt_engine_summary *out)
{
    memset(out, 0, sizeof *out);
    if (!m->full_load) return;
    const pt_table1d *fl = m->full_load;
    out->present = 1;
    out->min_speed_radps = fl->x[0];
    out->max_speed_radps = m->def.engine.max_speed_radps;
    /* a piecewise-linear torque curve has its torque peak at a breakpoint; power T w is
     * quadratic on each segment, so its peak is at a breakpoint or at the vertex inside one */
    for (int i = 0; i < fl->n; i++) {
        if (fl->y[i] > out->peak_torque_nm) {
            out->peak_torque_nm = fl->y[i];
            out->peak_torque_speed_radps = fl->x[i];
        }
        double p = fl->y[i] * fl->x[i];
        if (p > out->peak_power_w) {
            out->peak_power_w = p;
            out->peak_power_speed_radps = fl->x[i];
        }
        if (i + 1 < fl->n) {
            double slope = (fl->y[i + 1] - fl->y[i]) / (fl->x[i + 1] - fl->x[i]);
            /* P(w) = (y_i + slope (w - x_i)) w, dP/dw = 0 at w = (slope x_i - y_i) / (2 slope) */
            if (slope < 0.0) {
                double w = (slope * fl->x[i] - fl->y[i]) / (2.0 * slope);
                if (w > fl->x[i] && w < fl->x[i + 1]) {
                    double pw = (fl->y[i] + slope * (w - fl->x[i])) * w;
                    if (pw > out->peak_power_w) {
                        out->peak_power_w = pw;
                        out->peak_power_speed_radps = w;
                    }
                }
            }
        }
    }
    const pt_table2d *fm = m->fuel_map;
    if (!fm) return;
    double best = INFINITY;
    for (int i = 0; i < fm->nx; i++) {
        double tmax = pt_table1d_eval(fl, fm->x[i], NULL);
        for (int j = 0; j < fm->ny; j++) {
            double w = fm->x[i], tq = fm->y[j];
            if (!(w > 0.0 && tq > 0.0) || tq > tmax * (1.0 + 1e-9)) continue;
            double b = fm->z[i * fm->ny + j] / (w * tq);
            if (b > 0.0 && b < best) {
                best = b;
                out->min_bsfc_kg_per_j = b;
                out->min_bsfc_speed_radps = w;
                out->min_bsfc_torque_nm = tq;
            }
        }
    }
}

/* the aerodynamic drag coefficient c_a (N s^2/m^2) of F_aero = c_a v_air |v_air|: 1/2 rho Cd A, or
 * the road-load C term (which then stands for all speed-squared resistance) */
static double aero_coefficient(const pt_vehicle_def *d)
{
    return d->body.rolling_model == PT_ROLLING_ROAD_LOAD
               ? d->body.road_load_c_n_per_mps2
               : 0.5 * d->environment.air_density_kg_m3 * d->body.drag_coefficient * d->body.frontal_area_m2;
}

void pt_model_road_load(const pt_model *m, double v, double grade, double *rolling_n, double *aero_n,
                        double *grade_n)
{
    double theta = atan(grade);
    pt_model_road_load_angle(m, v, cos(theta), sin(theta), rolling_n, aero_n, grade_n);
}

void pt_model_road_load_angle(const pt_model *m, double v, double c, double s, double *rolling_n, double *aero_n,
                              double *grade_n)
{
    const pt_vehicle_def *d = &m->def;
    double mg = d->body.mass_kg * d->environment.gravity_mps2;
    double fr = 0.0, fa = 0.0;
    double va = v + d->environment.wind_speed_mps;
    switch (d->body.rolling_model) {
    case PT_ROLLING_CONSTANT:
        fr = d->body.rolling_resistance_coefficient * mg * c;
        break;
    case PT_ROLLING_POLYNOMIAL:
        fr = (d->body.f0 + d->body.f1_s_per_m * v + d->body.f2_s2_per_m2 * v * v) * mg * c;
        break;
    case PT_ROLLING_ROAD_LOAD:
        fr = d->body.road_load_a_n * c + d->body.road_load_b_n_per_mps * v;
        break;
    }
    if (v <= 0.0 && d->body.rolling_model != PT_ROLLING_ROAD_LOAD) fr = v < 0.0 ? -fr : fr;
    fa = aero_coefficient(d) * va * fabs(va);
    if (rolling_n) *rolling_n = fr;
    if (aero_n) *aero_n = fa;
    if (grade_n) *grade_n = mg * s;
}

void pti_model_road_load_split(const pt_model *m, double *r0, double *r1, double *r2, double *ca)
{
    const pt_vehicle_def *d = &m->def;
    double mg = d->body.mass_kg * d->environment.gravity_mps2;
    double a = 0.0, b = 0.0, c = 0.0;
    switch (d->body.rolling_model) {
    case PT_ROLLING_CONSTANT:
        a = d->body.rolling_resistance_coefficient * mg;
        break;
    case PT_ROLLING_POLYNOMIAL:
        a = d->body.f0 * mg;
        b = d->body.f1_s_per_m * mg;
        c = d->body.f2_s2_per_m2 * mg;
        break;
    case PT_ROLLING_ROAD_LOAD:
        a = d->body.road_load_a_n;
        b = d->body.road_load_b_n_per_mps;
        break;
    }
    *r0 = a;
    *r1 = b;
    *r2 = c;
    *ca = aero_coefficient(d);
}

void pt_model_road_load_coefficients(const pt_model *m, double *a, double *b, double *c)
{
    double r0, r1, r2, ca;
    pti_model_road_load_split(m, &r0, &r1, &r2, &ca);
    if (a) *a = r0;
    if (b) *b = r1;
    if (c) *c = r2 + ca;
}

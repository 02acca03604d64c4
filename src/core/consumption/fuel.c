/* fuel.c - fuels, BSFC and brake efficiency, engine fuel rate (map or Willans line), the
 * efficient fuel consumption curve (EFCC), constant-speed consumption, run option defaults.
 *
 * Fuels (lower heating value, density at 15 C, tailpipe CO2 per kg):
 *   gasoline 42.6 MJ/kg, 749 kg/m^3 (the values the shipped ADVISOR engine maps state);
 *            CO2 2.37 kg/L (MODELS.md 5.3: 23.7 g/km per L/100 km) = 3.164 kg/kg;
 *   diesel   43.0 MJ/kg (ADVISOR CI files), 835 kg/m^3 (MODELS.md 5.1: 0.83-0.84 kg/L);
 *            CO2 2.65 kg/L (MODELS.md 5.3) = 3.174 kg/kg;
 *   E10      10 % ethanol by volume: ethanol 26.8 MJ/kg, 789 kg/m^3 (Heywood app. D), so density
 *            0.9 x 745 + 0.1 x 789 = 749.4 kg/m^3 with a 745 kg/m^3 blendstock, ethanol mass share
 *            0.1053, LHV 0.8947 x 42.6 + 0.1053 x 26.8 = 40.94 MJ/kg; CO2 from carbon: blendstock
 *            3.164 kg/kg, ethanol 88/46 = 1.913 kg/kg -> 3.032 kg/kg.
 * BSFC and efficiency (MODELS.md 5.1): eta_b = 1 / (bsfc LHV), bsfc in kg/J.
 *
 * Willans line (Guzzella & Sciarretta ch. 3.2; MODELS.md 5.1): P_e = e P_fuel - P_loss(w) with
 * P_loss = T_loss(w) w and T_loss = t0 + t1 w + t2 w^2. Without other data the friction torque is
 * fitted (least squares, LAPACKE dgels) to minus the engine's closed-throttle (motoring) curve,
 * which is the torque the engine absorbs with no fuel, and e defaults to 0.38 for spark and 0.44
 * for compression ignition (G&S give e of about 0.4 for SI engines; representative values).
 *
 * EFCC (MODELS.md 5.4; Mashadi et al. 2007, the optimal operating line of G&S): for each power P
 * the speed w* = argmin fuel(w, P/w) subject to P/w <= T_full(w), w in [w_idle, w_max]; searched on
 * a 400-point speed grid, then refined by golden section between the grid neighbours.
 */
#include "pt/pt_consumption.h"
#include "../vehicle/model_internal.h"
#include "pt/pt_optimize.h"

#include <lapacke.h>
#include <math.h>
#include <string.h>

pt_fuel_props pt_fuel_properties(pt_fuel_kind kind)
{
    pt_fuel_props p;
    switch (kind) {
    case PT_FUEL_DIESEL:
        p.lhv_j_per_kg = 43.0e6;
        p.density_kg_per_m3 = 835.0;
        p.co2_kg_per_kg = 2.65 / 0.835;
        break;
    case PT_FUEL_E10:
        p.lhv_j_per_kg = 40.94e6;
        p.density_kg_per_m3 = 749.4;
        p.co2_kg_per_kg = 3.032;
        break;
    case PT_FUEL_GASOLINE:
    default:
        p.lhv_j_per_kg = 42.6e6;
        p.density_kg_per_m3 = 749.0;
        p.co2_kg_per_kg = 2.37 / 0.749;
        break;
    }
    return p;
}

double pt_bsfc_to_efficiency(double b, double lhv) { return b > 0.0 && lhv > 0.0 ? 1.0 / (b * lhv) : 0.0; }
double pt_efficiency_to_bsfc(double eta, double lhv) { return eta > 0.0 && lhv > 0.0 ? 1.0 / (eta * lhv) : 0.0; }

pt_willans_def pt_willans_def_default(const pt_model *m)
{
    pt_willans_def w = {0.38, 10.0, 0.02, 0.0};
    if (!m) return w;
    if (m->def.engine.ignition == PT_IGNITION_COMPRESSION) w.efficiency = 0.44;
    const pt_table1d *ct = m->closed_throttle;
    if (ct && ct->n >= 3) {
        /* least squares t0 + t1 w + t2 w^2 = -T_ct(w) */
        double a[3 * PT_MAX_CURVE], b[PT_MAX_CURVE];
        int n = ct->n;
        for (int i = 0; i < n; i++) {
            double x = ct->x[i];
            a[i * 3 + 0] = 1.0;
            a[i * 3 + 1] = x;
            a[i * 3 + 2] = x * x;
            b[i] = -ct->y[i];
        }
        if (LAPACKE_dgels(LAPACK_ROW_MAJOR, 'N', n, 3, 1, a, 3, b, 1) == 0 && isfinite(b[0]) &&
            isfinite(b[1]) && isfinite(b[2])) {
            w.loss_torque_nm = b[0];
            w.loss_torque_nm_per_radps = b[1];
            w.loss_torque_nm_per_radps2 = b[2];
        }
    }
    return w;
}

double pt_willans_fuel_power_w(const pt_willans_def *w, double speed, double p_e)
{
    double tl = w->loss_torque_nm + (w->loss_torque_nm_per_radps + w->loss_torque_nm_per_radps2 * speed) * speed;
    double pf = (p_e + tl * speed) / w->efficiency;
    return pf > 0.0 ? pf : 0.0;
}

const char *pt_shift_strategy_name(pt_shift_strategy s)
{
    static const char *const names[PT_SHIFT_COUNT_] = {"default", "speed", "engine_speed", "load",
                                                       "economy", "efcc", "agc"};
    return (s >= 0 && s < PT_SHIFT_COUNT_) ? names[s] : "unknown";
}

int pt_shift_strategy_parse(const char *name)
{
    for (int i = 0; i < PT_SHIFT_COUNT_; i++)
        if (strcmp(name, pt_shift_strategy_name((pt_shift_strategy)i)) == 0) return i;
    return -1;
}

pt_run_opts pt_run_opts_default(void)
{
    pt_run_opts o;
    memset(&o, 0, sizeof o);
    o.method = PT_METHOD_BACKWARD;
    o.fuel_model = PT_FUEL_MODEL_MAP;
    o.willans = pt_willans_def_default(NULL);
    o.willans.efficiency = 0.0; /* filled from the model by pt_drive_create */
    o.shift = PT_SHIFT_DEFAULT;
    o.shift_hysteresis_mps = 1.5;
    o.torque_reserve = 0.1;
    o.min_dwell_s = 2.0;
    o.agc_pedal_high = 0.7;
    o.agc_pedal_rate_high_per_s = 0.5;
    o.fuel_cutoff = 1;
    o.start_stop = 0;
    o.accessory_power_w = -1.0;
    o.trace_tolerance_mps = 2.0 * 1609.344 / 3600.0;
    o.forward_dt_s = 0.1;
    o.driver_kp_per_s = 2.0;
    o.driver_ki_per_s2 = 0.2;
    o.max_brake_decel_mps2 = 9.0;
    o.regen_min_speed_mps = 1.5;
    return o;
}

double pt_engine_fuel_rate_kgps(const pt_model *m, const pt_run_opts *o, double w, double t, pt_table_hint *hint)
{
    if (t <= 0.0 && o->fuel_cutoff) return 0.0;
    if (t < 0.0) t = 0.0;
    if (o->fuel_model == PT_FUEL_MODEL_WILLANS) {
        pt_willans_def wd = o->willans;
        if (!(wd.efficiency > 0.0)) wd = pt_willans_def_default(m);
        return pt_willans_fuel_power_w(&wd, w, t * w) / pt_fuel_properties(m->def.engine.fuel).lhv_j_per_kg;
    }
    if (!m->fuel_map) return NAN;
    double f = pt_table2d_eval(m->fuel_map, w, t, hint);
    return f > 0.0 ? f : 0.0;
}

/* fuel rate along the constant-power curve; INFINITY where infeasible */
static double efcc_cost(const pt_model *m, const pt_run_opts *o, double p, double w)
{
    double t = p / w;
    double tmax = pt_table1d_eval(m->full_load, w, NULL);
    if (t > tmax * (1.0 + 1e-12)) return INFINITY;
    pt_run_opts oc = *o;
    oc.fuel_cutoff = 0;
    return pt_engine_fuel_rate_kgps(m, &oc, w, t, NULL);
}

typedef struct efcc_at {
    const pt_model *m;
    const pt_run_opts *o;
    double p;
} efcc_at;

static double efcc_cost_at(double w, void *user)
{
    const efcc_at *c = user;
    return efcc_cost(c->m, c->o, c->p, w);
}

pt_status pt_efcc_compute(const pt_model *m, const pt_run_opts *o, int n, pt_efcc *out, pt_diag *diag)
{
    if (!m || !o || !out) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "", "NULL argument", NULL);
    memset(out, 0, sizeof *out);
    if (!m->full_load) return pt_diag_fail(diag, PT_ERR_MISSING, "engine", "the EFCC needs an engine", NULL);
    if (o->fuel_model == PT_FUEL_MODEL_MAP && !m->fuel_map)
        return pt_diag_fail(diag, PT_ERR_MISSING, "engine.fuel_map_file",
                            "the map-based fuel model needs a fuel map", "a fuel_map_file");
    if (n < 2 || n > PT_EFCC_MAX)
        return pt_diag_fail_value(diag, PT_ERR_SIZE, "n", "EFCC point count out of range", n, "2 to 64");
    pt_run_opts ow = *o;
    if (ow.fuel_model == PT_FUEL_MODEL_WILLANS && !(ow.willans.efficiency > 0.0)) ow.willans = pt_willans_def_default(m);
    o = &ow;
    pt_engine_summary es;
    pt_model_engine_summary(m, &es);
    double w_lo = m->def.engine.idle_speed_radps, w_hi = m->def.engine.max_speed_radps;
    if (w_lo < m->full_load->x[0]) w_lo = m->full_load->x[0];
    enum { NG = 400 };
    out->n = n;
    for (int k = 0; k < n; k++) {
        double p = es.peak_power_w * (double)k / (double)(n - 1);
        if (k == n - 1) p *= 0.999; /* the peak itself is a single point; stay just inside */
        double best = INFINITY, bw = w_lo;
        int bj = -1;
        for (int j = 0; j <= NG; j++) {
            double w = w_lo + (w_hi - w_lo) * j / NG;
            double c = efcc_cost(m, o, p, w);
            if (c < best) {
                best = c;
                bw = w;
                bj = j;
            }
        }
        if (bj < 0) { /* no feasible speed (cannot happen below the peak power) */
            bw = es.peak_power_speed_radps;
            best = efcc_cost(m, o, p, bw);
        } else {
            /* golden section between the neighbours (clamped to the speed range) */
            double a = w_lo + (w_hi - w_lo) * (bj > 0 ? bj - 1 : 0) / NG;
            double b = w_lo + (w_hi - w_lo) * (bj < NG ? bj + 1 : NG) / NG;
            /* keep the best point evaluated: at the full-load boundary one side is infeasible */
            efcc_at at = {m, o, p};
            double wm = pt_golden_section(efcc_cost_at, &at, 0, 40, &a, &b, &bw, &best);
            double fm = efcc_cost(m, o, p, wm);
            if (fm < best) {
                best = fm;
                bw = wm;
            }
        }
        out->power_w[k] = p;
        out->speed_radps[k] = bw;
        out->torque_nm[k] = p / bw;
        out->fuel_rate_kgps[k] = best;
    }
    return PT_OK;
}

pt_status pt_constant_speed_fuel(const pt_model *m, const pt_run_opts *o, double v, int gear, double *kg_per_m,
                                 double *w_out, double *t_out)
{
    *kg_per_m = NAN;
    if (!m->full_load || gear < 0 || gear >= m->def.transmission.n_gears || !(v > 0.0))
        return PT_ERR_INVALID_ARG;
    double fr, fa, fg;
    pt_model_road_load(m, v, 0.0, &fr, &fa, &fg);
    double n = pt_model_overall_ratio(m, gear), r = m->def.tyres.rolling_radius_m;
    double eta = pt_model_driveline_efficiency(m, gear, 1);
    double w = v * n / r;
    double acc = o->accessory_power_w >= 0.0 ? o->accessory_power_w : m->def.engine.accessory_power_w;
    double t = (pti_eff_input_nm((fr + fa + fg) * v, eta, 1.0) + acc) / w; /* driveline input power over w */
    if (w_out) *w_out = w;
    if (t_out) *t_out = t;
    if (w < m->def.engine.idle_speed_radps || w > m->def.engine.max_speed_radps ||
        t > pt_table1d_eval(m->full_load, w, NULL))
        return PT_ERR_INFEASIBLE;
    if (o->fuel_model == PT_FUEL_MODEL_MAP && !m->fuel_map) return PT_ERR_MISSING;
    *kg_per_m = pt_engine_fuel_rate_kgps(m, o, w, t, NULL) / v;
    return PT_OK;
}

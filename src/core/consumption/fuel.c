/* fuel.c - the efficient fuel consumption curve (EFCC), constant-speed consumption, run option
 * defaults. The engine's fuel model (fuels, BSFC, the map or the Willans line) is the engine
 * component (src/core/components/engine.c).
 *
 * EFCC (MODELS.md 5.4; Mashadi et al. 2007, the optimal operating line of G&S): for each power P
 * the speed w* = argmin fuel(w, P/w) subject to P/w <= T_full(w), w in [w_idle, w_max]; searched on
 * a 400-point speed grid, then refined by golden section between the grid neighbours.
 */
#include "pt/pt_consumption.h"
#include "../vehicle/model_internal.h"
#include "pt/pt_optimize.h"

#include <math.h>
#include <string.h>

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

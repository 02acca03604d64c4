/* cycle.c - air-standard Otto, Diesel and dual (limited-pressure) cycles, with the pumping loop
 * of a throttled (part-load) Otto engine.
 *
 * Model (Heywood ch. 5; Cengel & Boles, Thermodynamics, ch. 9): ideal gas with constant
 * specific heats, cv = R / (gamma - 1), cp = gamma cv. State 1 inlet BDC (p1, T1), isentropic
 * compression to v2 = v1 / r, constant-volume heat addition to p3 = alpha p2, constant-pressure
 * heat addition to v4 = beta v3, isentropic expansion to v5 = v1, constant-volume heat
 * rejection. Otto is beta = 1, Diesel alpha = 1. Closed-cycle efficiency
 *     eta = 1 - (alpha beta^gamma - 1) / (r^(gamma-1) [(alpha - 1) + gamma alpha (beta - 1)]),
 * which reduces to 1 - r^(1-gamma) for Otto. A ratio left at 0 is derived from the heat input
 * q: Otto alpha = 1 + q / (cv T2); Diesel beta = 1 + q / (cp T2); dual: alpha (default 1.5)
 * then beta from the rest of q. The pumping loop (exhaust stroke at p_e, intake at p_i) costs
 * (p_e - p_i)(v1 - v2) per kg of charge (residual gas neglected); mep = work / (v1 - v2).
 */
#include "pt/pt_engine.h"

#include <math.h>
#include <stddef.h>

pt_air_cycle_def pt_air_cycle_def_default(void)
{
    pt_air_cycle_def d = {PT_AIR_OTTO, 0.0, 0.0, 0.0, 1.8e6, 100e3, 300.0, 0.0, 1.4, 287.0};
    return d;
}

pt_status pt_air_cycle_compute(const pt_air_cycle_def *d, pt_air_cycle_result *o, pt_diag *diag)
{
    if (!d || !o) return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "", "NULL argument", NULL);
    if (d->kind < PT_AIR_OTTO || d->kind > PT_AIR_DUAL)
        return pt_diag_fail(diag, PT_ERR_INVALID_ARG, "type", "unknown cycle", "otto, diesel or dual");
    const double r = d->compression_ratio, g = d->gamma, R = d->gas_constant_j_per_kgk;
    if (!isfinite(r) || !(r > 1.0 && r <= PT_AIR_CYCLE_MAX_RATIO))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "compression_ratio", "out of range", r, "1 < r <= 1000");
    if (!isfinite(g) || !(g > 1.0))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "gamma", "must exceed 1", g, "> 1");
    if (!isfinite(R) || !(R > 0.0))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "gas_constant", "must be positive", R, "> 0");
    if (!isfinite(d->inlet_pressure_pa) || !(d->inlet_pressure_pa > 0.0))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "inlet_pressure_kpa", "must be positive",
                                  d->inlet_pressure_pa / 1e3, "> 0");
    if (!isfinite(d->inlet_temperature_k) || !(d->inlet_temperature_k > 0.0))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "inlet_temperature_k", "must be positive",
                                  d->inlet_temperature_k, "> 0");
    double pe = d->exhaust_pressure_pa > 0.0 ? d->exhaust_pressure_pa : d->inlet_pressure_pa;
    if (!isfinite(pe) || d->exhaust_pressure_pa < 0.0)
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "exhaust_pressure_kpa", "must be positive",
                                  d->exhaust_pressure_pa / 1e3, "> 0");
    if (!isfinite(d->pressure_ratio) ||
        (d->pressure_ratio != 0.0 && !(d->pressure_ratio >= 1.0 && d->pressure_ratio <= PT_AIR_CYCLE_MAX_RATIO)))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "pressure_ratio", "out of range", d->pressure_ratio,
                                  "1 <= pressure_ratio <= 1000");
    if (!isfinite(d->cutoff_ratio) || (d->cutoff_ratio != 0.0 && !(d->cutoff_ratio >= 1.0 && d->cutoff_ratio <= r)))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "cutoff_ratio",
                                  "out of range (the cut-off ends before bottom dead centre: V4 <= V1)",
                                  d->cutoff_ratio, "1 <= cutoff_ratio <= compression_ratio");
    if (!isfinite(d->heat_input_j_per_kg) || d->heat_input_j_per_kg < 0.0)
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "heat_input_kj_per_kg", "must not be negative",
                                  d->heat_input_j_per_kg / 1e3, ">= 0");
    const double cv = R / (g - 1.0), cp = g * cv, q = d->heat_input_j_per_kg;
    double p1 = d->inlet_pressure_pa, t1 = d->inlet_temperature_k, v1 = R * t1 / p1;
    double v2 = v1 / r, t2 = t1 * pow(r, g - 1.0), p2 = p1 * pow(r, g);
    double alpha = 1.0, beta = 1.0;
    if (d->kind == PT_AIR_OTTO) {
        alpha = d->pressure_ratio > 0.0 ? d->pressure_ratio : 1.0 + q / (cv * t2);
        if (d->cutoff_ratio > 1.0)
            return pt_diag_fail_value(diag, PT_ERR_INVALID_ARG, "cutoff_ratio", "an Otto cycle has no cut-off",
                                      d->cutoff_ratio, "a diesel or dual cycle");
    } else if (d->kind == PT_AIR_DIESEL) {
        beta = d->cutoff_ratio > 0.0 ? d->cutoff_ratio : 1.0 + q / (cp * t2);
        if (d->pressure_ratio > 1.0)
            return pt_diag_fail_value(diag, PT_ERR_INVALID_ARG, "pressure_ratio",
                                      "a Diesel cycle has no constant-volume heat addition", d->pressure_ratio,
                                      "an otto or dual cycle");
    } else {
        alpha = d->pressure_ratio > 0.0 ? d->pressure_ratio : 1.5;
        if (d->cutoff_ratio > 0.0) {
            beta = d->cutoff_ratio;
        } else {
            double rest = q - cv * t2 * (alpha - 1.0);
            if (rest < 0.0)
                return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "heat_input_kj_per_kg",
                                          "too small for the constant-volume part of the dual cycle", q / 1e3,
                                          "more than cv T2 (pressure_ratio - 1)");
            beta = 1.0 + rest / (cp * alpha * t2);
        }
    }
    /* a ratio derived from the heat input obeys the same ranges: the heat added at constant
     * pressure ends by bottom dead centre, the constant-volume rise stays within the range */
    if (!(beta <= r))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "heat_input_kj_per_kg",
                                  "too large: the constant-pressure heat addition passes bottom dead centre", q / 1e3,
                                  "a cut-off ratio <= compression_ratio");
    if (!(alpha <= PT_AIR_CYCLE_MAX_RATIO))
        return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "heat_input_kj_per_kg",
                                  "too large: the pressure ratio exceeds 1000", q / 1e3, "a pressure ratio <= 1000");
    double v3 = v2, p3 = alpha * p2, t3 = alpha * t2;
    double p4 = p3, v4 = beta * v3, t4 = beta * t3;
    double v5 = v1, p5 = p4 * pow(v4 / v5, g), t5 = t4 * pow(v4 / v5, g - 1.0);
    double qin = cv * (t3 - t2) + cp * (t4 - t3), qout = cv * (t5 - t1);
    o->pressure_ratio = alpha;
    o->cutoff_ratio = beta;
    const double pp[5] = {p1, p2, p3, p4, p5}, tt[5] = {t1, t2, t3, t4, t5}, vv[5] = {v1, v2, v3, v4, v5};
    for (int i = 0; i < 5; i++) {
        o->p_pa[i] = pp[i];
        o->t_k[i] = tt[i];
        o->v_m3_per_kg[i] = vv[i];
    }
    /* the ranges keep every state finite for gamma up to ~100 (1000^(gamma) < DBL_MAX); a gamma
     * beyond that overflows: refused rather than reported as inf or 0 */
    for (int i = 0; i < 5; i++)
        if (!isfinite(pp[i]) || !isfinite(tt[i]) || !(pp[i] > 0.0) || !(tt[i] > 0.0))
            return pt_diag_fail_value(diag, PT_ERR_OUT_OF_RANGE, "gamma", "too large: the cycle's states overflow", g,
                                      "a gamma whose states stay finite (1 < gamma, r^gamma finite)");
    o->heat_input_j_per_kg = qin;
    o->gross_work_j_per_kg = qin - qout;
    o->pumping_work_j_per_kg = (pe - p1) * (v1 - v2);
    o->net_work_j_per_kg = o->gross_work_j_per_kg - o->pumping_work_j_per_kg;
    o->gross_efficiency = qin > 0.0 ? o->gross_work_j_per_kg / qin : 0.0;
    o->thermal_efficiency = qin > 0.0 ? o->net_work_j_per_kg / qin : 0.0;
    o->gross_mep_pa = o->gross_work_j_per_kg / (v1 - v2);
    o->pumping_mep_pa = pe - p1;
    o->mep_pa = o->gross_mep_pa - o->pumping_mep_pa;
    o->peak_pressure_pa = p3;
    o->peak_temperature_k = t4;
    return PT_OK;
}

static int put(double *v, double *p, int k, int cap, double vv, double pp)
{
    if (k < cap) {
        v[k] = vv;
        p[k] = pp;
    }
    return k + 1;
}

int pt_air_cycle_pv(const pt_air_cycle_def *d, const pt_air_cycle_result *res, int m, double *v, double *p, int cap)
{
    if (m < 2) m = 2;
    const double g = d->gamma;
    double pe = d->exhaust_pressure_pa > 0.0 ? d->exhaust_pressure_pa : d->inlet_pressure_pa;
    const double *vv = res->v_m3_per_kg, *pp = res->p_pa;
    int k = 0;
    /* isentropic compression 1 -> 2 */
    for (int i = 0; i < m; i++) {
        double x = vv[0] + (vv[1] - vv[0]) * i / (m - 1);
        k = put(v, p, k, cap, x, pp[0] * pow(vv[0] / x, g));
    }
    /* heat addition 2 -> 3 -> 4 */
    k = put(v, p, k, cap, vv[2], pp[2]);
    for (int i = 1; i < m; i++) k = put(v, p, k, cap, vv[2] + (vv[3] - vv[2]) * i / (m - 1), pp[3]);
    /* isentropic expansion 4 -> 5 */
    for (int i = 1; i < m; i++) {
        double x = vv[3] + (vv[4] - vv[3]) * i / (m - 1);
        k = put(v, p, k, cap, x, pp[3] * pow(vv[3] / x, g));
    }
    /* blowdown, exhaust stroke, intake stroke (the pumping loop) */
    k = put(v, p, k, cap, vv[0], pe);
    k = put(v, p, k, cap, vv[1], pe);
    k = put(v, p, k, cap, vv[1], pp[0]);
    k = put(v, p, k, cap, vv[0], pp[0]);
    return k < cap ? k : cap;
}

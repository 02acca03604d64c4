/* battery.c - the Rint battery pack (MODELS.md 7.4; Guzzella & Sciarretta ch. 4.5).
 *
 * V = V_oc(SOC) - R I with R = R_discharge for I > 0 and R_charge for I < 0, the pack tables as
 * loaded (modules in series multiply OCV and R, parallel strings divide R); without tables the
 * nominal voltage and the constant resistance. Terminal power P = V I = V_oc I - R I^2 gives
 * I = (V_oc - sqrt(V_oc^2 - 4 R P)) / (2 R); the matched load P_max = V_oc^2 / (4 R) is the
 * physical discharge limit. Limits: the current limit max_current_a both ways, the configured
 * max_discharge_power_w / max_charge_power_w, no discharge at or below soc_min, no charge at or
 * above soc_max (the SOC window). SOC: dSOC = -I dt / (3600 Q_Ah); the coulombic efficiency of
 * charging is 1 (the charger's wall-to-battery efficiency is battery.charger_efficiency).
 * The laws are the static inline functions of components_inline.h; these are the public entry
 * points over them (pt_electric.h).
 */
#include "components_inline.h"
#include "../vehicle/model_internal.h"
#include "pt/pt_component.h"
#include "pt/pt_electric.h"

double pt_battery_current_a(double voc, double r, double p, int *limited)
{
    return pti_battery_current_a(voc, r, p, limited);
}

void pt_battery_operating_point(double voc, double r, double p, pt_battery_point *out)
{
    out->current_a = pti_battery_current_a(voc, r, p, &out->limited);
    out->terminal_voltage_v = voc - (r > 0.0 ? r : 0.0) * out->current_a;
    if (out->current_a > 0.0)
        out->efficiency = voc > 0.0 ? out->terminal_voltage_v / voc : 0.0;
    else if (out->current_a < 0.0)
        out->efficiency = out->terminal_voltage_v > 0.0 ? voc / out->terminal_voltage_v : 0.0;
    else
        out->efficiency = 1.0;
}

double pt_battery_delta_soc(double capacity_ah, double current_a, double time_s)
{
    return -current_a * time_s / (3600.0 * capacity_ah);
}

double pt_battery_max_discharge_w(double voc, double r, double i_max)
{
    return pti_battery_max_discharge_w(voc, r, i_max);
}

double pt_battery_max_charge_w(double voc, double r, double i_max)
{
    return pti_battery_max_charge_w(voc, r, i_max);
}

void pt_battery_state(const pt_model *m, double soc, int discharging, pt_table_hint *hint, double *voc, double *r)
{
    pti_battery_state(&m->def.battery, m->ocv, m->r_dis, m->r_chg, soc, discharging, hint, voc, r);
}

double pt_battery_usable_energy_j(const pt_model *m, double lo, double hi)
{
    const pt_battery_def *b = &m->def.battery;
    double q_c = b->capacity_ah * 3600.0;
    if (!(hi > lo)) return 0.0;
    if (!m->ocv) return q_c * b->nominal_voltage_v * (hi - lo);
    /* exact integral of the piecewise-linear (edge-clamped) OCV: trapezoids between lo, the
     * breakpoints inside, and hi */
    const pt_table1d *t = m->ocv;
    double e = 0.0, x0 = lo, y0 = pt_table1d_eval(t, lo, NULL);
    for (int i = 0; i < t->n; i++) {
        if (t->x[i] <= lo) continue;
        if (t->x[i] >= hi) break;
        e += 0.5 * (y0 + t->y[i]) * (t->x[i] - x0);
        x0 = t->x[i];
        y0 = t->y[i];
    }
    e += 0.5 * (y0 + pt_table1d_eval(t, hi, NULL)) * (hi - x0);
    return q_c * e;
}

double pt_battery_discharge_limit_w(const pt_model *m, double voc, double r, double soc)
{
    return pti_battery_discharge_limit_w(&m->def.battery, voc, r, soc);
}

double pt_battery_charge_limit_w(const pt_model *m, double voc, double r, double soc)
{
    return pti_battery_may_charge(&m->def.battery, soc) ? pti_battery_charge_limit_w(&m->def.battery, voc, r) : 0.0;
}

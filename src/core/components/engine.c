/* engine.c - the engine as a torque source (MODELS.md 2.7, 3.4; the engine chapter's MT formula).
 *
 * Full load: the full-load curve T_fl(w) from the model (clamped below its first point); above
 * the engine's maximum speed (engine.max_speed_rpm, else the curve's last speed) a governor takes
 * the torque linearly to 0 over 2 % of max speed, so the force stays continuous for an integrator.
 * Closed throttle: the motoring curve T_ct(w) <= 0, 0 when the vehicle file gives none
 * (pti_engine_closed_throttle_nm). Part throttle (pluggable, pt_part_throttle_fn), the vehicle's
 * engine.part_throttle_model by default:
 *   mt (default): T = T_ct + (T_fl - T_ct) F(w, 100 u) / F(w, 100),
 *     F(w, th) = [1 + exp(A - B th)]^(-C w^D), so u = 1 gives T_fl exactly (pt_engine.h);
 *   linear: T = T_ct + u (T_fl - T_ct).
 * Overrun (pti_engine_overrun): fuelled while the accessories need more torque than the wheels
 * give; else closed throttle, not below the motoring curve, no fuel under cut-off.
 * Fuel (the map or the Willans line), idle fuel and fuel cut-off are the fuel model of the cycle
 * run (src/core/consumption/fuel.c, pt_engine_fuel_rate_kgps); the idle, clutch-open and
 * start/stop decisions of a step are the cycle run's engine path (drive.c).
 */
#include "components_inline.h"
#include "../vehicle/model_internal.h"
#include "pt/pt_engine.h"
#include "pt/pt_component.h"
#include "pt/pt_perf.h"

#define GOVERNOR_BAND 0.02

double pt_engine_full_load_nm(const pt_model *m, double w)
{
    if (!m->full_load) return 0.0;
    double wmax = m->def.engine.max_speed_radps;
    if (w <= wmax) return pt_table1d_eval(m->full_load, w, NULL);
    double t = pt_table1d_eval(m->full_load, wmax, NULL);
    double f = 1.0 - (w - wmax) / (GOVERNOR_BAND * wmax);
    return f > 0.0 ? t * f : 0.0;
}

double pt_part_throttle_linear(const pt_model *m, double w, double u, void *user)
{
    (void)user;
    double tfl = pt_engine_full_load_nm(m, w);
    double tct = pti_engine_closed_throttle_nm(m->closed_throttle, w, NULL);
    if (u >= 1.0) return tfl;
    if (u <= 0.0) return tct;
    return tct + u * (tfl - tct);
}

double pt_part_throttle_mt(const pt_model *m, double w, double u, void *user)
{
    (void)user;
    double tfl = pt_engine_full_load_nm(m, w);
    if (u >= 1.0) return tfl;
    double tct = pti_engine_closed_throttle_nm(m->closed_throttle, w, NULL);
    if (u < 0.0) u = 0.0;
    pt_mt_params mt = pt_mt_from_def(&m->def.engine);
    double wpos = w > 0.0 ? w : 0.0;
    double f = pt_mt_fraction(&mt, wpos, 100.0 * u) / pt_mt_fraction(&mt, wpos, 100.0);
    return tct + f * (tfl - tct);
}

pt_part_throttle_fn pt_part_throttle_default(const pt_model *m)
{
    return m->def.engine.part_throttle_model == PT_PART_THROTTLE_LINEAR ? pt_part_throttle_linear
                                                                        : pt_part_throttle_mt;
}

double pt_engine_closed_throttle_nm(const pt_model *m, double w)
{
    return pti_engine_closed_throttle_nm(m->closed_throttle, w, NULL);
}

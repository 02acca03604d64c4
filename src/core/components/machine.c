/* machine.c - the electric machine (MODELS.md 7.3; Guzzella & Sciarretta ch. 4.1; Ehsani ch. 4).
 *
 * One model serves the traction motor and the hybrid generator: a pti_machine is a pt_motor_def
 * with the tables the model built from it (pt_model: motor, generator).
 *   Envelope: |T| <= T_max(w), the envelope table (the data sheet's peak curve, clamped inside
 *   its range) or, without one, constant torque T_max up to the base speed P_max / T_max and
 *   constant power P_max / w above. Generating: the regenerative envelope table when given, else
 *   the motoring one.
 *   Speed limit: motor.max_speed_rpm, else the envelope table's last speed (as the engine's
 *   maximum speed defaults to its last full-load speed); no torque above it, either quadrant.
 *   Efficiency eta(w, T) covers machine and inverter: the map (bilinear, the table's clamp
 *   policy, out-of-range queries counted in the hint) or the constant motor.efficiency.
 *   Electrical power, four quadrants by the sign of T w: P_el = T w / eta motoring,
 *   P_el = T w eta generating; 0 at T w = 0 (stall losses are not modelled).
 * The laws are the static inline functions of components_inline.h; the functions here are the
 * public entry points over them (pt_electric.h, pt_perf.h).
 */
#include "components_inline.h"
#include "../vehicle/model_internal.h"
#include "pt/pt_component.h"
#include "pt/pt_electric.h"
#include "pt/pt_perf.h"

double pt_motor_envelope_torque_nm(const pt_model *m, double w, pt_table_hint *hint)
{
    return pti_machine_envelope_nm(&m->motor, w, hint);
}

double pt_motor_envelope_regen_torque_nm(const pt_model *m, double w, pt_table_hint *hint)
{
    return pti_machine_regen_envelope_nm(&m->motor, w, hint);
}

double pt_motor_electric_power_w(const pt_model *m, double w, double t, pt_table_hint *hint)
{
    return pti_machine_electric_power_w(&m->motor, w, t, hint);
}

double pt_motor_max_speed_radps(const pt_model *m) { return pti_machine_max_speed_radps(&m->motor); }

double pt_motor_max_torque_nm(const pt_model *m, double w)
{
    return pti_machine_envelope_nm(&m->motor, w, NULL);
}

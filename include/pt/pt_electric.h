/* pt_electric.h - electric machine and battery models: the public entry points of the machine and
 * battery components (src/core/components), used by perf and the cycle runs (MODELS.md 7.3,
 * 7.4; Guzzella & Sciarretta ch. 4; Ehsani ch. 6 and 10).
 *
 * Machine: torque envelope |T| <= T_max(w) (the envelope table, or min(T_max, P_max / w)) up to
 * w_max; efficiency eta(w, T) from the map (positive torque motoring, negative generating) or a
 * constant; electrical power P_el = T w / eta when motoring, T w eta when generating.
 * Battery (Rint): V = V_oc(SOC) - R(SOC, sign I) I, I > 0 discharging; terminal power P = V I.
 * The functions here are pure and allocation-free; the tables come from the pt_model.
 */
#ifndef PT_ELECTRIC_H
#define PT_ELECTRIC_H

#include "pt/pt_export.h"

#include "pt/pt_table.h"
#include "pt/pt_vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Current drawn for a terminal power p_w (> 0 discharge, < 0 charge) from a battery of open
 * circuit voltage voc_v and resistance r_ohm:
 *   discharge I = (V_oc - sqrt(V_oc^2 - 4 R P)) / (2 R), defined for P <= V_oc^2 / (4 R);
 *   charge    I = (V_oc - sqrt(V_oc^2 - 4 R P)) / (2 R) as well (P < 0, always real).
 * Returns the current in A; for a discharge power beyond V_oc^2/(4R) returns the current at the
 * maximum-power point V_oc/(2R) and sets *limited = 1 (limited may be NULL). */
PT_API double pt_battery_current_a(double voc_v, double r_ohm, double power_w, int *limited);

/* The operating point of a Rint battery at terminal power p_w (> 0 discharge, < 0 charge):
 * the current of pt_battery_current_a, the terminal voltage V = V_oc - R I, and the efficiency
 * of the transfer, terminal over internal power V / V_oc when discharging and internal over
 * terminal power V_oc / V when charging (1 at no current); limited as pt_battery_current_a. */
typedef struct pt_battery_point {
    double current_a;          /* > 0 discharging */
    double terminal_voltage_v; /* V_oc - R I */
    double efficiency;         /* 0..1 */
    int limited;               /* the discharge power was beyond V_oc^2 / (4R) */
} pt_battery_point;
PT_API void pt_battery_operating_point(double voc_v, double r_ohm, double power_w, pt_battery_point *out);

/* The change of state of charge of a pack of capacity_ah (> 0) carrying current_a (> 0
 * discharging) for time_s: dSOC = -I t / (3600 Q_Ah) (coulomb counting, coulombic efficiency 1). */
PT_API double pt_battery_delta_soc(double capacity_ah, double current_a, double time_s);

/* Largest discharge terminal power (W) within the current limit i_max_a (0 = none) and the
 * matched-load limit V_oc^2 / (4R); and the largest charge power magnitude within i_max_a
 * (0 = none) and the voltage rise V_oc + R I <= v_max_v (v_max_v = 0: none). */
PT_API double pt_battery_max_discharge_w(double voc_v, double r_ohm, double i_max_a);
PT_API double pt_battery_max_charge_w(double voc_v, double r_ohm, double i_max_a);

/* Usable energy of the model's battery between soc_lo and soc_hi: capacity x integral of
 * V_oc(SOC) dSOC (trapezoidal on the table, exact for the piecewise-linear OCV), J. */
PT_API double pt_battery_usable_energy_j(const pt_model *model, double soc_lo, double soc_hi);

/* Pack open-circuit voltage (V) and resistance (ohm; discharge for current > 0) at soc. */
PT_API void pt_battery_state(const pt_model *model, double soc, int discharging, pt_table_hint *hint, double *voc_v,
                             double *r_ohm);

/* The traction motor's maximum speed (rad/s): motor.max_speed_rpm, else the envelope table's last
 * speed; no torque above it. */
PT_API double pt_motor_max_speed_radps(const pt_model *model);

/* Maximum motoring torque (>= 0) and maximum generating torque magnitude (>= 0) of the traction
 * motor at speed |w|; 0 beyond its maximum speed (pt_motor_max_speed_radps). */
PT_API double pt_motor_envelope_torque_nm(const pt_model *model, double speed_radps, pt_table_hint *hint);
PT_API double pt_motor_envelope_regen_torque_nm(const pt_model *model, double speed_radps, pt_table_hint *hint);

/* Electrical power (W, > 0 drawn) of the traction motor at speed w >= 0 and torque T
 * (> 0 motoring, < 0 generating), with its efficiency map (bilinear, table policy, counted in
 * hint) or its constant efficiency. */
PT_API double pt_motor_electric_power_w(const pt_model *model, double speed_radps, double torque_nm, pt_table_hint *hint);

#ifdef __cplusplus
}
#endif
#endif

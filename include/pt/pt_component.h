/* pt_component.h - the powertrain components as functions of a model (the component layer).
 *
 * Each part is computed by one function that every analysis calls (perf, the cycle run, later
 * the hybrid controllers); the functions below, and those of pt_electric.h (machine, battery),
 * pt_perf.h (engine full load, part throttle) and pt_vehicle.h (overall ratio, driveline
 * efficiency, mass factor, road load), are the public entry points of that layer. All are pure
 * and allocation-free; SI units throughout.
 */
#ifndef PT_COMPONENT_H
#define PT_COMPONENT_H

#include "pt/pt_export.h"
#include "pt/pt_vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The powertrain an analysis simulates for the model: the engine path (a conventional vehicle,
 * and a vehicle with an engine whose architecture is not given: its motor is not driven), the
 * machine path (a BEV, or a vehicle without an engine) or both (a hybrid architecture: series,
 * parallel, power split; it needs an engine, a motor and a battery, PT_ERR_MISSING naming the
 * section otherwise). The one decision for every analysis (the cycle run, perf): the machine path
 * without a motor returns PT_ERR_MISSING with field "motor". out may be NULL. */
typedef enum pt_powertrain { PT_POWERTRAIN_ENGINE = 0, PT_POWERTRAIN_ELECTRIC = 1, PT_POWERTRAIN_HYBRID = 2 } pt_powertrain;
PT_API pt_status pt_model_powertrain(const pt_model *model, pt_powertrain *out, pt_diag *diag);

/* Driveline of gear (0-based; any index for a single reduction or CVT: the overall efficiency)
 * with the model's loss description: the output torque referred to the input shaft for input
 * torque t_in_nm at input speed w_in_radps (both power-flow directions: t_in < 0 overrun), and
 * the exact inverse. With transmission.loss_* set, the loss-torque model
 * T_out = T_in - (T0 + c w_in + f |T_in|); else drive T_in eta_d, overrun T_in / eta_o. */
PT_API double pt_driveline_output_nm(const pt_model *model, int gear, double t_in_nm, double w_in_radps);
PT_API double pt_driveline_input_nm(const pt_model *model, int gear, double t_out_nm, double w_in_radps);

/* Mass factor of the single-reduction electric drive: wheel side plus the motor's inertia
 * through motor.gear_ratio x final drive (Gillespie eq. 2-8). */
PT_API double pt_model_motor_mass_factor(const pt_model *model);

/* Closed-throttle (motoring) torque of the engine at speed w (<= 0; 0 without a curve). */
PT_API double pt_engine_closed_throttle_nm(const pt_model *model, double speed_radps);

/* The pack's discharge limit (W) at OCV voc_v, resistance r_ohm and soc: the matched load and the
 * current limit, within battery.max_discharge_power_w; 0 at or below soc_min. The charge limit
 * magnitude (W): the current limit within battery.max_charge_power_w; 0 at or above soc_max. */
PT_API double pt_battery_discharge_limit_w(const pt_model *model, double voc_v, double r_ohm, double soc);
PT_API double pt_battery_charge_limit_w(const pt_model *model, double voc_v, double r_ohm, double soc);

/* Clutch state of a quasi-static step: 0 locked (w_in >= w_idle), 1 slipping (below idle with a
 * driving wheel torque t_wheel_nm > 0), 2 open (below idle otherwise). */
PT_API int pt_clutch_state(double w_in_radps, double w_idle_radps, double t_wheel_nm);

/* The engine-speed shift schedule from gear (0-based) at wheel speed: one gear up or down by the
 * thresholds with hysteresis, then up while the engine would exceed max_radps (no dwell time:
 * the cycle run holds a gear for min_dwell_s before this decision). overall_ratio[n_gears]. */
PT_API int pt_shift_engine_speed(int gear, int n_gears, const double *overall_ratio, double wheel_speed_radps,
                          double upshift_radps, double downshift_radps, double max_radps);

/* Torque converter (transmission.converter.*; the def must have passed validation with a
 * characteristic). Speed ratio sr = w_turbine / w_pump; speeds >= 0.
 * pt_converter_characteristic: capacity factor K (rad/s / sqrt(N m)) and torque ratio at sr,
 *   linear between the points, held beyond the ends.
 * pt_converter_from_turbine: the steady state that passes turbine torque t_turbine_nm at turbine
 *   speed w_turbine_radps: the pump speed and torque; returns the speed ratio (drive) or the
 *   inverse ratio w_p / w_t (overrun, t_turbine_nm < 0: a fluid coupling, torque ratio 1).
 * pt_converter_match_engine: the pump speed at which the engine's torque (engine_nm(w, ctx))
 *   equals the pump's absorbed torque (w_p / K(sr))^2 at turbine speed w_turbine_radps, searched
 *   in [w_turbine / sr_last, w_max_radps]; the turbine torque TR t_pump. An engine weaker than
 *   what the converter absorbs at its last tabulated ratio sr_last drives through it at that
 *   ratio (coupled); one still stronger at w_max_radps stays there. Returns the speed ratio. */
PT_API void pt_converter_characteristic(const pt_transmission_def *t, double sr, double *k, double *torque_ratio);
PT_API double pt_converter_from_turbine(const pt_transmission_def *t, double w_turbine_radps, double t_turbine_nm,
                                        double *w_pump_radps, double *t_pump_nm);
PT_API double pt_converter_match_engine(const pt_transmission_def *t, double w_turbine_radps,
                                        double (*engine_nm)(double w_radps, void *ctx), void *ctx,
                                        double w_max_radps, double *w_pump_radps, double *t_pump_nm,
                                        double *t_turbine_nm);

#ifdef __cplusplus
}
#endif
#endif

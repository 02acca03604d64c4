/* inertia.c - reflected inertia and the mass factor (Gillespie eq. 2-8; MODELS.md 3.3).
 *
 * A rotating part of inertia I turning at n times the wheel speed adds I n^2 / r^2 to the
 * vehicle's mass: gamma = 1 + (I_wheel_side + I_input N^2) / (m r^2), where
 *   I_wheel_side = I_wheels + I_axles + I_propshaft n_f^2      (pti_wheel_side_inertia_kgm2)
 *   I_input      = I_engine + I_clutch + I_gearbox + I_gear     (a gear engaged, clutch locked)
 *                  + every electric machine's I_m n_m^2 at the transmission input
 * and N the overall ratio. A slipping clutch decouples the engine (perf's launch), neutral and a
 * shift the whole input side. Efficiency is not applied to inertia terms.
 */
#include "components_inline.h"
#include "../vehicle/model_internal.h"
#include "pt/pt_component.h"

double pt_model_mass_factor(const pt_model *m, int gear)
{
    const pt_vehicle_def *d = &m->def;
    const pt_transmission_def *t = &d->transmission;
    double ws = pti_wheel_side_inertia_kgm2(d, t->final_drive_ratio);
    if (!(gear >= 0 && gear < t->n_gears)) return pti_mass_factor(d->body.mass_kg, d->tyres.rolling_radius_m, ws, 0.0, 0.0);
    double ig = pti_gear_inertia_kgm2(t, gear) + d->engine.inertia_kgm2;
    return pti_mass_factor(d->body.mass_kg, d->tyres.rolling_radius_m, ws, ig, pt_model_overall_ratio(m, gear));
}

double pt_model_motor_mass_factor(const pt_model *m)
{
    const pt_vehicle_def *d = &m->def;
    double fd = d->transmission.final_drive_ratio;
    return pti_mass_factor(d->body.mass_kg, d->tyres.rolling_radius_m, pti_wheel_side_inertia_kgm2(d, fd),
                           d->motor.inertia_kgm2, d->motor.gear_ratio * fd);
}

/* driveline.c - torque transfer through the driveline (MODELS.md 3.5, 4.2; Gillespie ch. 2).
 *
 * A stage of ratio n (gearbox gear x final drive, a CVT ratio x final drive, or a machine's
 * single reduction x final drive) turns the input at n times the wheel speed. Two loss models,
 * both power-flow directions, each with its exact inverse (components_inline.h):
 *   efficiency: drive (T_in >= 0) T_out = T_in eta_d, overrun T_out = T_in / eta_o, torques
 *     referred to the input; per gear the gear's efficiency (transmission.gear_efficiencies),
 *     overrun scaled by the overall overrun-to-drive ratio (pt_model_driveline_efficiency);
 *   loss torque (transmission.loss_*): T_out = T_in - (T0 + c w_in + f |T_in|), 0 <= f < 1, the
 *     inverse T_in = (T_out + T0 + c w_in) / (1 -+ f) with the sign of T_out + T0 + c w_in. The
 *     loss stays at rest (w_in = 0): a loss that vanished there made the net force jump at
 *     v = 0 (perf).
 * The wheel torque follows as T_w = T_out n; the cycle run keeps the per-gear factors
 * 1 / (n eta_d) and eta_o / n (pti_drive_factor, pti_overrun_factor).
 */
#include "components_inline.h"
#include "../vehicle/model_internal.h"
#include "pt/pt_component.h"

double pt_model_overall_ratio(const pt_model *m, int gear)
{
    const pt_transmission_def *t = &m->def.transmission;
    if (gear < 0 || gear >= t->n_gears) return 0.0;
    return t->gear_ratios[gear] * t->final_drive_ratio;
}

double pt_model_driveline_efficiency(const pt_model *m, int gear, int drive)
{
    const pt_transmission_def *t = &m->def.transmission;
    double eta = t->efficiency;
    if (t->n_gear_efficiencies && gear >= 0 && gear < t->n_gear_efficiencies) eta = t->gear_efficiencies[gear];
    if (!drive) {
        /* overrun: scale a per-gear efficiency by the overrun-to-drive ratio of the overall values */
        eta *= t->overrun_efficiency / t->efficiency;
        if (eta > 1.0) eta = 1.0;
    }
    return eta;
}

pti_loss pti_model_loss(const pt_model *m)
{
    const pt_transmission_def *t = &m->def.transmission;
    return (pti_loss){t->loss_torque_nm, t->loss_nms_per_rad, t->loss_fraction};
}

double pt_driveline_output_nm(const pt_model *m, int gear, double t_in_nm, double w_in_radps)
{
    pti_loss l = pti_model_loss(m);
    if (pti_loss_active(&l)) return pti_loss_output_nm(&l, t_in_nm, w_in_radps);
    return pti_eff_output_nm(t_in_nm, pt_model_driveline_efficiency(m, gear, 1),
                             pt_model_driveline_efficiency(m, gear, 0));
}

double pt_driveline_input_nm(const pt_model *m, int gear, double t_out_nm, double w_in_radps)
{
    pti_loss l = pti_model_loss(m);
    if (pti_loss_active(&l)) return pti_loss_input_nm(&l, t_out_nm, w_in_radps);
    return pti_eff_input_nm(t_out_nm, pt_model_driveline_efficiency(m, gear, 1),
                            pt_model_driveline_efficiency(m, gear, 0));
}

/* model_internal.h - the layout of pt_model, shared by the core's domains (not installed).
 *
 * The model owns a validated copy of the def and the tables built from it. Grid pointers in the
 * copy are redirected to the model's own arrays, so nothing points outside the model. Later
 * domains (performance, consumption, hybrid) add their derived data here.
 */
#ifndef PT_MODEL_INTERNAL_H
#define PT_MODEL_INTERNAL_H

#include "pt/pt_vehicle.h"
#include "../components/components_inline.h"

struct pt_model {
    pt_vehicle_def def;
    pt_table1d *full_load;        /* engine torque_nm(speed_radps) */
    pt_table1d *closed_throttle;  /* motoring torque_nm(speed_radps), <= 0 */
    pt_table2d *fuel_map;         /* fuel_rate_kgps(speed_radps, torque_nm) */
    int fuel_map_synthesised;     /* 1: fuel_map made from the fastsim: section's efficiency curve */
    pt_table2d *motor_eff;        /* efficiency(speed_radps, torque_nm) */
    pt_table1d *motor_envelope;   /* max torque_nm(speed_radps) */
    pt_table1d *motor_regen_envelope;
    pt_table1d *ocv;              /* pack V(soc) */
    pt_table1d *r_dis, *r_chg;    /* pack ohm(soc) */
    pt_table1d *gen_envelope;     /* hybrid.generator: max torque_nm(speed_radps) */
    pt_table1d *gen_regen_envelope;
    pt_table2d *gen_eff;          /* hybrid.generator: efficiency(speed_radps, torque_nm) */
    pti_machine motor;            /* the traction motor as a component (def.motor and its tables) */
    pti_machine generator;        /* the hybrid generator (def.hybrid.generator and its tables) */
};

/* Road load on the flat in still air as F_roll = r0 + r1 v + r2 v^2 and F_aero = c_a v^2 (N, v m/s),
 * from the model's rolling-resistance form (model.c; pt_model_road_load_coefficients sums them). */
/* the model's torque-loss driveline terms (transmission.loss_*) as a component (driveline.c) */
pti_loss pti_model_loss(const pt_model *m);

void pti_model_road_load_split(const pt_model *m, double *r0_n, double *r1_n_per_mps, double *r2_n_per_mps2,
                               double *aero_n_per_mps2);

#endif

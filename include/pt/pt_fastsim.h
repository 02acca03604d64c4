/* pt_fastsim.h - a re-implementation of FASTSim's 1-s vehicle model (NREL FASTSim v1.3 /
 * fastsim-2 "SimDrive"), for conventional (Conv), hybrid (HEV, with FASTSim's charge balance),
 * plug-in hybrid (PHEV), battery-electric (BEV) and fuel-cell vehicles, and its label
 * fuel-economy procedure (EPA adjustment, 55/45 city/highway combining, the PHEV procedure).
 *
 * The model is described in ../shared/docs/FASTSIM_MODEL.md and docs/fastsim.md: a forward-
 * facing quasi-static model on the cycle's own time steps, with efficiency tables indexed by
 * the power fraction, ramp-rate limits from the previous step's achieved output, a tyre-grip
 * limit, and a damped-Newton solve for the achieved speed when the driveline cannot deliver
 * the demand (trace miss; the shortfall carries into the next step).
 *
 * Where its parameters come from: the `fastsim:` section of the vehicle file (pt_fastsim_def in
 * pt_fastsim_def.h, a member of pt_vehicle_def) holds every FASTSim parameter that has no native key; body and
 * tyre data come from the native keys (vehicle.mass_kg, vehicle.drag_coefficient,
 * vehicle.frontal_area_m2, vehicle.rolling_resistance_coefficient, vehicle.cg_height_m,
 * vehicle.wheelbase_m, vehicle.tyre_road_friction, tyres.rolling_radius_m,
 * tyres.wheels_inertia_kgm2, transmission.efficiency, environment.air_density_kg_m3,
 * environment.gravity_mps2). `ptsim import fastsim` writes both.
 *
 * Units: the def is SI like every def (W, J, s, kg). Inside the model powers are kept in kW, as
 * FASTSim keeps them, so that its fixed offsets (0.01 kW in the motor look-ups) and its
 * equality tests act exactly as in FASTSim; the results are SI again.
 *
 * Threads: a pt_fastsim is immutable after pt_fastsim_create and may be shared; each run keeps
 * its state on the caller's stack (no allocation during a run).
 */
#ifndef PT_FASTSIM_H
#define PT_FASTSIM_H

#include "pt/pt_export.h"

#include "pt/pt_fastsim_def.h"
#include "pt/pt_series.h"
#include "pt/pt_status.h"
#include "pt/pt_vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PT_FASTSIM_FC_GRID 100   /* engine table on the fixed power-fraction grid */
#define PT_FASTSIM_MC_GRID 101   /* motor table on the 1 % grid */

/* FASTSim's constants (parameters.py): these are not the SI ones on purpose. */
#define PT_FASTSIM_M_PER_MILE 1609.00
#define PT_FASTSIM_MPH_PER_MPS 2.2369
#define PT_FASTSIM_KWH_PER_GGE 33.7
#define PT_FASTSIM_CHARGER_EFF 0.86 /* params.chgEff, used by the label procedure */
#define PT_FASTSIM_MAX_EPA_ADJ 0.3  /* BEV label: adjustment capped at 30 % */

/* ---- the model --------------------------------------------------------------------------- */

typedef struct pt_fastsim pt_fastsim;

/* The body, tyre and environment figures the model takes from the native keys. */
typedef struct pt_fastsim_body {
    double mass_kg;                /* vehicle.mass_kg (FASTSim veh_kg) */
    double drag_coefficient;       /* vehicle.drag_coefficient */
    double frontal_area_m2;        /* vehicle.frontal_area_m2 */
    double rolling_resistance_coefficient; /* vehicle.rolling_resistance_coefficient */
    double cg_height_m;            /* vehicle.cg_height_m */
    double wheelbase_m;            /* vehicle.wheelbase_m */
    double tyre_road_friction;     /* vehicle.tyre_road_friction */
    double wheel_radius_m;         /* tyres.rolling_radius_m */
    double wheels_inertia_kgm2;    /* tyres.wheels_inertia_kgm2 (FASTSim: per wheel x num_wheels) */
    double trans_eff;              /* transmission.efficiency */
    double air_density_kg_m3;      /* environment.air_density_kg_m3 (FASTSim 1.2) */
    double gravity_mps2;           /* environment.gravity_mps2 (9.81) */
} pt_fastsim_body;

/* Validates and builds the model: the derived tables (engine efficiency on the 100-point grid,
 * motor efficiency on the 101-point grid, input-power array), the traction limit.
 * Errors (field paths of the vehicle file, "fastsim.fc_max_kw", "vehicle.mass_kg"):
 * PT_ERR_MISSING (no fastsim section), PT_ERR_UNSUPPORTED (a fuel cell in another powertrain
 * than hev), PT_ERR_OUT_OF_RANGE / PT_ERR_NOT_FINITE (a bad value), PT_ERR_INVALID_ARG,
 * PT_ERR_NO_MEMORY. *out is owned by the caller (pt_fastsim_destroy). */
PT_API pt_status pt_fastsim_create(const pt_fastsim_def *def, const pt_fastsim_body *body, pt_fastsim **out,
                                   pt_diag *diag);
PT_API void pt_fastsim_destroy(pt_fastsim *model);

/* Builds the body figures from a whole vehicle def. */
PT_API void pt_fastsim_body_from_vehicle(const pt_vehicle_def *vehicle, pt_fastsim_body *out);

/* The powertrain the model simulates. */
PT_API pt_fastsim_powertrain pt_fastsim_powertrain_of(const pt_fastsim *model);

/* Read-only views of the derived tables (for tests and plots). The arrays point into the model
 * and are in kW, FASTSim's internal unit (see the header comment); the scalars are SI. */
typedef struct pt_fastsim_tables {
    const double *fc_out_kw; /* PT_FASTSIM_FC_GRID engine output powers, kW */
    const double *fc_eff;    /* efficiencies on that grid */
    const double *mc_out_kw; /* PT_FASTSIM_MC_GRID motor output powers, kW */
    const double *mc_eff;    /* efficiencies on that grid (element 0 is 0) */
    const double *mc_in_kw;  /* electrical input powers, kW (element 0 is 0) */
    double max_fc_eff_w;     /* grid power of the best engine efficiency */
    double mc_max_elec_in_w; /* largest electrical input */
    double max_trac_accel_mps2; /* traction acceleration limit */
} pt_fastsim_tables;
PT_API void pt_fastsim_get_tables(const pt_fastsim *model, pt_fastsim_tables *out);

/* FASTSim's engine look-up: efficiency at output power p_w by the "floor" rule (largest grid
 * power <= p, the last element when p >= the maximum). Exposed for tests. */
PT_API double pt_fastsim_fc_eff_at(const pt_fastsim *model, double p_w);
/* FASTSim's motor look-up on the output-power grid (floor index, clamped to >= 1; the last
 * element at exactly the rated power). Exposed for tests. */
PT_API double pt_fastsim_mc_eff_at(const pt_fastsim *model, double p_w);

/* One step's values, passed to the recorder (powers in W, positive = out of the component). */
typedef struct pt_fastsim_step {
    int index;
    double time_s, dt_s;
    double speed_target_mps, speed_mps;
    int trace_met;                 /* 1 when the demand was met */
    double drag_w, accel_w, ascent_w, rolling_w, wheel_inertia_w;
    double wheel_w;                /* cyc_whl_kw_req */
    double regen_brake_w, friction_brake_w;
    double trans_out_w, trans_in_w;
    double fc_max_out_w;           /* cur_max_fc_kw_out */
    double trans_max_out_w;        /* cur_max_trans_kw_out */
    double fc_out_w, fc_in_w;      /* engine output, fuel power */
    double mc_mech_w, mc_elec_w;   /* motor mechanical output, electrical input */
    double ess_out_w;              /* battery output (after aux) */
    double ess_loss_w;
    double aux_w;
    double soc;
} pt_fastsim_step;

/* Receives every step (index 1..n-1); step 0 is the initial state and is not reported. */
typedef void (*pt_fastsim_recorder)(void *ctx, const pt_fastsim_step *step);

typedef struct pt_fastsim_result {
    pt_fastsim_powertrain powertrain;
    int steps;                     /* cycle samples */
    double duration_s;
    double distance_m;             /* sum of v_i dt_i (FASTSim dist_m) */
    double distance_mi;            /* distance / 1609.00 m */
    double target_distance_m;      /* sum of v*_i dt_i */
    double fuel_j;                 /* sum of fuel power x dt (LHV) */
    double mpgge;                  /* miles / (fuel kWh / 33.7); 0 without fuel */
    double soc_start, soc_end;
    double ess_dischg_j;           /* (soc_start - soc_end) x battery energy */
    double battery_kwh_per_mi;     /* ess_dischg / miles (DC at the battery), FASTSim's unit */
    double trace_miss_max_mps;     /* largest |v - v*| */
    int trace_miss_steps;          /* steps whose demand was not met */
    double trace_miss_dist_frac;   /* |distance - target distance| / target distance */
    int trace_miss;                /* FASTSim's flag: dist frac > 1e-3 or speed miss > 1 m/s */
    /* energy audit, J (FASTSim set_post_scalars) */
    double drag_j, ascent_j, rolling_j, friction_brake_j, trans_loss_j, mc_loss_j, ess_loss_j, aux_j,
        fc_loss_j, ke_j, wheel_inertia_j;
    double regen_j;                /* energy recovered by regen at the wheels */
    double energy_audit_error;     /* (inputs - losses) / inputs; FASTSim warns above 2e-3 */
    /* hybrids */
    int charge_balance_runs;       /* HEV with FASTSim's initial SOC: runs of the charge-balance loop
                                    * before the reported run (FASTSim hev_sim_count); else 0 */
    double soc_corrected_fuel_j;   /* HEV: fuel + the fuel worth of the SOC change, FASTSim's
                                    * estimate_soc_corrected_fuel_kJ; other powertrains: fuel_j */
    double soc_corrected_mpgge;    /* miles / (soc_corrected_fuel / 33.7 kWh); 0 without fuel */
    double soc_min;                /* lowest SOC of the run, the start included (HEV, PHEV, fuel
                                    * cell; NaN for the others) */
} pt_fastsim_result;

/* Runs the cycle. init_soc: NaN picks FASTSim's choice (Conv: mid-window; HEV: the charge balance
 * of FASTSim's sim_drive, from mid-window, repeated from the final SOC until
 * |delta SOC x E| / fuel <= ess_to_fuel_ok_error or 30 runs, then one more run; PHEV and BEV:
 * max_soc). A given init_soc outside [min_soc, max_soc] becomes max_soc, as in FASTSim.
 * recorder may be NULL. Errors: PT_ERR_INVALID_ARG (NULL pointers, a cycle with < 2 samples).
 * A trace the vehicle cannot follow is not an error: see the trace-miss figures. */
PT_API pt_status pt_fastsim_run(const pt_fastsim *model, const pt_series *cycle, double init_soc,
                                pt_fastsim_recorder recorder, void *ctx, pt_fastsim_result *out);

/* ---- label fuel economy (simdrivelabel.get_label_fe) -------------------------------------- */

typedef struct pt_fastsim_label {
    int adj_set_2017;              /* 1 when the 2017 coefficients were used (veh_year >= 2017) */
    /* conventional: mpgge; BEV: 0 */
    double lab_city_mpgge, lab_highway_mpgge, lab_combined_mpgge;
    double adj_city_mpgge, adj_highway_mpgge, adj_combined_mpgge;
    /* BEV: kWh per mile; conventional: 0 */
    double lab_city_kwh_per_mi, lab_highway_kwh_per_mi, lab_combined_kwh_per_mi; /* DC battery */
    double adj_city_kwh_per_mi, adj_highway_kwh_per_mi, adj_combined_kwh_per_mi; /* at the wall */
    double range_mi;               /* BEV: usable battery energy / adjusted combined DC kWh per mile
                                    * (FASTSim's Excel results); Conv, HEV: tank energy / 33.7 x
                                    * adjusted combined mpgge; PHEV: the charge-depleting miles plus
                                    * the tank left after them at the charge-sustaining figure */
    double range_python_mi;        /* BEV: the whole battery energy / adjusted combined DC kWh per
                                    * mile, as FASTSim's Python computes it; others: range_mi */
    /* PHEV (charge-depleting runs from max_soc, a transition run, charge-sustaining runs from
     * min_soc + 0.01, weighted by the utility factor of the charge-depleting distance) */
    double utility_factor;         /* combined (0.55 city + 0.45 highway charge-depleting miles) */
    double cd_miles;               /* combined adjusted charge-depleting distance, mi */
    double adj_cd_combined_mpgge, adj_cs_combined_mpgge;
    pt_fastsim_result city_cs, highway_cs; /* PHEV: the charge-sustaining runs */
    pt_fastsim_result city, highway; /* the two runs (PHEV: the charge-depleting ones) */
} pt_fastsim_label;

/* Runs udds and hwfet (the caller passes the cycles) and applies FASTSim's label rules
 * (PHEV: FASTSim's charge-depleting / charge-sustaining procedure with its utility-factor table,
 * docs/fastsim.md):
 * combined = 1/(0.55/city + 0.45/highway) for mpgge (0.55 city + 0.45 highway for kWh/mi),
 * adjusted = 1/(a + b/lab) with the 2008 or 2017 coefficients, BEV adjustment capped at 30 %,
 * wall energy through the 0.86 charger. Errors as pt_fastsim_run. */
PT_API pt_status pt_fastsim_label_run(const pt_fastsim *model, const pt_series *udds, const pt_series *hwfet,
                                      pt_fastsim_label *out);

/* The EPA adjustment alone: 1/(intercept + slope/lab) with the set for the model year;
 * highway = 0 for city. For tests and reports. */
PT_API double pt_fastsim_epa_adjust(double lab_mpgge, int veh_year, int highway);

#ifdef __cplusplus
}
#endif
#endif

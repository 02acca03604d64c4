/* pt_fastsim_def.h - the `fastsim:` section of a vehicle file (pt_fastsim_def, a member of
 * pt_vehicle_def) and its table of keys, units and defaults.
 *
 * The def holds every FASTSim parameter that has no native key (the model is in pt_fastsim.h).
 * It needs nothing from pt_vehicle.h, so pt_vehicle.h includes this header and pt_fastsim.h
 * includes pt_vehicle.h: no circle.
 *
 * Defaults. FASTSim itself has none: every parameter of its vehicle is required, and its
 * database gives each one. The defaults below are the ones the format reference documents; where
 * that reference used to give 0 for a ramp time or the acceleration-buffer speed, which the model
 * rejects, they are the value nearly every row of FASTSim's database uses (ramp times 1, 6 and
 * 4 s, buffer 60 mph). max_regen 0.98, drive_axle_weight_frac 0.59, ess_round_trip_eff 0.97,
 * alt_eff 1 and chg_eff 0.86 are likewise the database's common values, ess_to_fuel_ok_error
 * 0.005 is FASTSim's (the same in every row).
 */
#ifndef PT_FASTSIM_DEF_H
#define PT_FASTSIM_DEF_H

#include "pt/pt_export.h"

#include "pt/pt_def.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PT_FASTSIM_FC_POINTS 12  /* engine efficiency map points (fcPwrOutPerc) */
#define PT_FASTSIM_MC_POINTS 11  /* motor efficiency map points (mcPwrOutPerc) */

typedef enum pt_fastsim_powertrain {
    PT_FASTSIM_NONE = 0, /* no fastsim section */
    PT_FASTSIM_CONV = 1,
    PT_FASTSIM_HEV = 2,  /* also a fuel cell (fc_eff_type h2fc), as FASTSim stores it */
    PT_FASTSIM_PHEV = 3,
    PT_FASTSIM_BEV = 4
} pt_fastsim_powertrain;

typedef enum pt_fastsim_fc_type {
    PT_FASTSIM_FC_SI = 0, PT_FASTSIM_FC_ATKINSON = 1, PT_FASTSIM_FC_DIESEL = 2, PT_FASTSIM_FC_H2FC = 3,
    PT_FASTSIM_FC_HD_DIESEL = 4
} pt_fastsim_fc_type;

/* The `fastsim:` section. FASTSim names (fastsim-2 snake_case) in the comments. Efficiency maps
 * with n = 0 take FASTSim's built-ins (engine curve by fc_eff_type; motor curve blended by size).
 * Keys, units and defaults: PT_FASTSIM_DEF_FIELDS below. */
typedef struct pt_fastsim_def {
    pt_fastsim_powertrain powertrain; /* veh_pt_type; NONE: the section is absent */
    pt_fastsim_fc_type fc_eff_type;   /* fc_eff_type, picks the built-in engine curve */
    int veh_year;                     /* veh_year; picks the EPA adjustment set (< 2017: "2008") */
    /* fuel storage */
    double fs_max_w;                  /* fs_max_kw */
    double fs_secs_to_peak_s;         /* fs_secs_to_peak_pwr */
    double fs_energy_j;               /* fs_kwh (tank energy, used for range only) */
    /* fuel converter */
    double fc_max_w;                  /* fc_max_kw */
    double fc_secs_to_peak_s;         /* fc_sec_to_peak_pwr: ramp time 0 to peak */
    int n_fc_eff;
    double fc_eff[PT_FASTSIM_FC_POINTS];       /* fc_eff_map; n = 0: built-in for fc_eff_type */
    int n_fc_pwr_out_frac;
    double fc_pwr_out_frac[PT_FASTSIM_FC_POINTS]; /* fc_pwr_out_perc; n = 0: FASTSim's fixed points */
    double min_fc_time_on_s;          /* min_fc_time_on (hybrids) */
    double idle_fc_w;                 /* idle_fc_kw (hybrids) */
    /* motor */
    double mc_max_w;                  /* mc_max_kw */
    double mc_secs_to_peak_s;         /* mc_sec_to_peak_pwr */
    int n_mc_eff;
    double mc_eff[PT_FASTSIM_MC_POINTS];       /* mc_eff_map; n = 0: size-blended default */
    int n_mc_pwr_out_frac;
    double mc_pwr_out_frac[PT_FASTSIM_MC_POINTS]; /* mc_pwr_out_perc; n = 0: FASTSim's fixed points */
    /* battery */
    double ess_max_w;                 /* ess_max_kw */
    double ess_energy_j;              /* ess_max_kwh */
    double ess_round_trip_eff;        /* ess_round_trip_eff; sqrt applied each way */
    double min_soc, max_soc;          /* min_soc, max_soc */
    /* hybrid rules (kept for hybrids; not used by Conv / BEV) */
    double ess_dischg_to_fc_max_eff_frac; /* ess_dischg_to_fc_max_eff_perc */
    double ess_chg_to_fc_max_eff_frac;    /* ess_chg_to_fc_max_eff_perc */
    double max_accel_buffer_mph;          /* max_accel_buffer_mph (FASTSim's mph, 2.2369 per m/s) */
    double max_accel_buffer_frac_of_useable_soc; /* max_accel_buffer_perc_of_useable_soc */
    double frac_high_acc_buf;             /* perc_high_acc_buf */
    double mph_fc_on;                     /* mph_fc_on (FASTSim's mph) */
    double kw_demand_fc_on_w;             /* kw_demand_fc_on */
    double ess_to_fuel_ok_error;          /* ess_to_fuel_ok_error */
    /* other */
    double max_regen;                 /* max_regen: asymptote of the regen share */
    int stop_start;                   /* stop_start: 1 caps the motor's motoring power at 0 */
    int force_aux_on_fc;              /* force_aux_on_fc */
    double alt_eff;                   /* alt_eff: alternator, when the engine carries the aux load */
    double chg_eff;                   /* chg_eff: charger, wall to battery (run reports) */
    double aux_w;                     /* aux_kw */
    double drive_axle_weight_frac;    /* drive_axle_weight_frac (traction limit) */
    double veh_cg_m;                  /* veh_cg_m when it cannot be vehicle.cg_height_m (FASTSim allows
                                       * <= 0, e.g. -0.445 m for the Model S row); 0: use cg_height_m */
} pt_fastsim_def;

/* The keys of the `fastsim:` section (form: pt_def.h). Names follow fastsim-2. */
#define PT_FASTSIM_DEF_FIELDS(X)                                                                                 \
    X(ENUM, powertrain, "powertrain", "-", 1, PT_FASTSIM_NONE, PT_DEFAULT, "no fastsim section", "",             \
      "none|conv|hev|phev|bev", "FASTSim powertrain type (veh_pt_type)")                                         \
    X(ENUM, fc_eff_type, "fc_eff_type", "-", 1, PT_FASTSIM_FC_SI, PT_DEFAULT, NULL, "",                          \
      "si|atkinson|diesel|h2fc|hd_diesel", "FASTSim built-in engine curve (fc_eff_type)")                        \
    X(INT, veh_year, "veh_year", "-", 1, 0, PT_DEFAULT, NULL, ">= 0", _,                                         \
      "model year, picks the EPA label adjustment set")                                                          \
    X(NUM, fs_max_w, "fs_max_kw", "kW", 1000.0, 0, PT_DEFAULT, NULL, ">= 0", _,                                  \
      "FASTSim fuel storage peak power")                                                                         \
    X(NUM, fs_secs_to_peak_s, "fs_secs_to_peak_pwr_s", "s", 1, 1, PT_DEFAULT, NULL, "> 0 with fuel", _,          \
      "fuel storage ramp time to peak")                                                                          \
    X(NUM, fs_energy_j, "fs_kwh", "kWh", 3.6e6, 0, PT_DEFAULT, NULL, ">= 0", _, "fuel storage energy (LHV)")     \
    X(NUM, fc_max_w, "fc_max_kw", "kW", 1000.0, 0, PT_DEFAULT, NULL, ">= 0", _,                                  \
      "FASTSim fuel converter (engine) peak power")                                                              \
    X(NUM, fc_secs_to_peak_s, "fc_sec_to_peak_pwr_s", "s", 1, 6, PT_DEFAULT, NULL, "> 0 with an engine", _,      \
      "engine ramp time from 0 to peak power")                                                                   \
    X(NLIST, fc_eff, "fc_eff_map", "-", 1, 0, PT_DERIVED, "built-in for fc_eff_type", "0 to 1", n_fc_eff,        \
      "engine efficiency at fc_pwr_out_frac (12 values)")                                                        \
    X(NLIST, fc_pwr_out_frac, "fc_pwr_out_frac", "-", 1, 0, PT_DERIVED,                                          \
      "0 .005 .015 .04 .06 .1 .14 .2 .4 .6 .8 1", "increasing", n_fc_pwr_out_frac,                               \
      "engine power fractions of fc_eff_map")                                                                    \
    X(NUM, min_fc_time_on_s, "min_fc_time_on_s", "s", 1, 0, PT_DEFAULT, NULL, ">= 0", _,                         \
      "hybrid: shortest engine-on time")                                                                         \
    X(NUM, idle_fc_w, "idle_fc_kw", "kW", 1000.0, 0, PT_DEFAULT, NULL, ">= 0", _,                                \
      "hybrid: engine floor power in one forced-on state")                                                       \
    X(NUM, mc_max_w, "mc_max_kw", "kW", 1000.0, 0, PT_DEFAULT, NULL, ">= 0", _,                                  \
      "FASTSim motor peak mechanical power")                                                                     \
    X(NUM, mc_secs_to_peak_s, "mc_sec_to_peak_pwr_s", "s", 1, 4, PT_DEFAULT, NULL, "> 0 with a motor", _,        \
      "motor ramp time to peak power")                                                                           \
    X(NLIST, mc_eff, "mc_eff_map", "-", 1, 0, PT_DERIVED, "size-blended default", "0 to 1", n_mc_eff,            \
      "motor efficiency at mc_pwr_out_frac (11 values)")                                                         \
    X(NLIST, mc_pwr_out_frac, "mc_pwr_out_frac", "-", 1, 0, PT_DERIVED, "0 .02 .04 .06 .08 .1 .2 .4 .6 .8 1",    \
      "increasing", n_mc_pwr_out_frac, "motor power fractions of mc_eff_map")                                    \
    X(NUM, ess_max_w, "ess_max_kw", "kW", 1000.0, 0, PT_DEFAULT, NULL, ">= 0", _, "FASTSim battery power limit") \
    X(NUM, ess_energy_j, "ess_max_kwh", "kWh", 3.6e6, 0, PT_DEFAULT, NULL, ">= 0", _, "FASTSim battery energy")  \
    X(NUM, ess_round_trip_eff, "ess_round_trip_eff", "-", 1, 0.97, PT_DEFAULT, NULL, "0 to 1", _,                \
      "battery round-trip efficiency")                                                                           \
    X(NUM, min_soc, "min_soc", "-", 1, 0, PT_DEFAULT, NULL, "0 to 1", _, "lowest usable state of charge")        \
    X(NUM, max_soc, "max_soc", "-", 1, 1, PT_DEFAULT, NULL, "0 to 1", _, "highest usable state of charge")       \
    X(NUM, ess_dischg_to_fc_max_eff_frac, "ess_dischg_to_fc_max_eff_frac", "-", 1, 0, PT_DEFAULT, NULL,          \
      "0 to 1", _, "hybrid: share of the gap to best engine efficiency the battery discharges")                  \
    X(NUM, ess_chg_to_fc_max_eff_frac, "ess_chg_to_fc_max_eff_frac", "-", 1, 0, PT_DEFAULT, NULL, "0 to 1", _,   \
      "hybrid: share of the gap to best engine efficiency the battery charges")                                  \
    X(NUM, max_accel_buffer_mph, "max_accel_buffer_mph", "mph", 1, 60, PT_DEFAULT, NULL, "> 0 for a bev", _,     \
      "speed at which the acceleration buffer is zero (FASTSim mph, 2.2369 per m/s)")                            \
    X(NUM, max_accel_buffer_frac_of_useable_soc, "max_accel_buffer_frac_of_useable_soc", "-", 1, 0, PT_DEFAULT,  \
      NULL, "0 to 1", _, "acceleration buffer as a share of the usable SOC window")                              \
    X(NUM, frac_high_acc_buf, "frac_high_acc_buf", "-", 1, 0, PT_DEFAULT, NULL, "0 to 1", _,                     \
      "hybrid: SOC margin above min_soc to clear the engine-on flag")                                            \
    X(NUM, mph_fc_on, "mph_fc_on", "mph", 1, 0, PT_DEFAULT, NULL, ">= 0", _,                                     \
      "hybrid: speed above which the engine runs (FASTSim mph)")                                                 \
    X(NUM, kw_demand_fc_on_w, "demand_fc_on_kw", "kW", 1000.0, 0, PT_DEFAULT, NULL, ">= 0", _,                   \
      "hybrid: electric demand above which the engine runs")                                                     \
    X(NUM, ess_to_fuel_ok_error, "ess_to_fuel_ok_error", "-", 1, 0.005, PT_DEFAULT, NULL, "> 0", _,              \
      "hybrid: charge-balance tolerance")                                                                        \
    X(NUM, max_regen, "max_regen", "-", 1, 0.98, PT_DEFAULT, NULL, "0 to 1", _,                                  \
      "highest share of braking energy regen recovers")                                                          \
    X(ENUM, stop_start, "stop_start", "-", 1, 0, PT_DEFAULT, NULL, "", "false|true",                             \
      "stop/start (motor gives no traction)")                                                                    \
    X(ENUM, force_aux_on_fc, "force_aux_on_fc", "-", 1, 0, PT_DEFAULT, NULL, "", "false|true",                   \
      "accessories always on the engine")                                                                        \
    X(NUM, alt_eff, "alt_eff", "-", 1, 1, PT_DEFAULT, NULL, "0 to 1", _,                                         \
      "alternator efficiency (aux load carried by the engine)")                                                  \
    X(NUM, chg_eff, "chg_eff", "-", 1, 0.86, PT_DEFAULT, NULL, "0 to 1", _,                                      \
      "charger efficiency, wall to battery")                                                                     \
    X(NUM, aux_w, "aux_kw", "kW", 1000.0, 0, PT_DEFAULT, NULL, ">= 0", _, "constant accessory load")             \
    X(NUM, drive_axle_weight_frac, "drive_axle_weight_frac", "-", 1, 0.59, PT_DEFAULT, NULL, "0 < value <= 1",   \
      _, "share of the weight on the driven axle (traction limit)")                                              \
    X(NUM, veh_cg_m, "veh_cg_m", "m", 1, 0, PT_DEFAULT, "use vehicle.cg_height_m", "any", _,                     \
      "FASTSim centre-of-gravity height when not positive (traction limit only)")

/* A def with every default of PT_FASTSIM_DEF_FIELDS and powertrain NONE. */
PT_API pt_fastsim_def pt_fastsim_def_default(void);

#ifdef __cplusplus
}
#endif
#endif

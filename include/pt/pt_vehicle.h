/* pt_vehicle.h - the description of a vehicle (pt_vehicle_def) and the validated model built
 * from it (pt_model).
 *
 * One description answers every question: cycle runs, performance, gear-ratio studies,
 * driveline dynamics. The def is a plain struct with defaults (pt_vehicle_def_default); every
 * dimensional member carries its SI unit in its name. Arrays of a few values live inside the
 * def; 2-D maps are referenced through pt_grid pointers owned by whoever filled the def (the
 * YAML loader, or a C caller). pt_model_create validates the whole def once and copies what it
 * keeps, so the def and its arrays can be freed afterwards and the model shared across threads.
 *
 * Sections not used by an analysis may stay at their defaults: a part is "present" when its
 * defining member is set (engine: a full-load curve; motor: a maximum power or an envelope;
 * battery: a capacity or a cell table).
 */
#ifndef PT_VEHICLE_H
#define PT_VEHICLE_H

#include "pt/pt_export.h"

#include "pt/pt_def.h"
#include "pt/pt_engine.h"
#include "pt/pt_fastsim_def.h"
#include "pt/pt_status.h"
#include "pt/pt_table.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PT_MAX_GEARS 16
#define PT_MAX_CONVERTER 48 /* points of a torque converter characteristic */
#define PT_NAME_MAX 128

/* Each def below is followed by its table of keys (form: pt_def.h), which holds the defaults: the
 * *_def_default functions fill from these tables, the YAML loader reads by them and `ptsim format`
 * prints them. */

typedef struct pt_environment_def {
    double air_density_kg_m3;
    double gravity_mps2;
    double ambient_pressure_pa;
    double ambient_temperature_k;
    double wind_speed_mps;      /* along the road, positive = head wind */
} pt_environment_def;

/* The keys of the `environment:` section. */
#define PT_ENVIRONMENT_DEF_FIELDS(X)                                                                      \
    X(NUM, air_density_kg_m3, "air_density_kg_m3", "kg/m^3", 1, 1.225, PT_DEFAULT, "ISA sea level, 15 C", \
      "> 0", _, "air density")                                                                            \
    X(NUM, gravity_mps2, "gravity_mps2", "m/s^2", 1, 9.81, PT_DEFAULT, NULL, "> 0", _,                    \
      "gravitational acceleration")                                                                       \
    X(NUM, ambient_pressure_pa, "ambient_pressure_pa", "Pa", 1, 101325, PT_DEFAULT, NULL, "> 0", _,       \
      "ambient pressure")                                                                                 \
    X(NUM, ambient_temperature_k, "ambient_temperature_k", "K", 1, 298.15, PT_DEFAULT, NULL, "> 0", _,    \
      "ambient temperature")                                                                              \
    X(NUM, wind_speed_mps, "wind_speed_mps", "m/s", 1, 0, PT_DEFAULT, NULL, "any", _,                     \
      "wind along the road, positive against the vehicle")

/* Fuel properties that override the built-in values of engine.fuel (pt_fuel_properties,
 * pt_consumption.h); 0 keeps the built-in value. The CO2 per kg stays the fuel kind's. */
typedef struct pt_fuel_def {
    double lower_heating_value_j_per_kg;
    double density_kg_m3;
} pt_fuel_def;

/* The keys of the `fuel:` section. */
#define PT_FUEL_DEF_FIELDS(X)                                                                                   \
    X(NUM, lower_heating_value_j_per_kg, "lower_heating_value_j_per_kg", "J/kg", 1, 0, PT_DERIVED,             \
      "engine.fuel's value", "0 to 1.5e8 (0: engine.fuel's)", _, "lower heating value of the fuel")                                       \
    X(NUM, density_kg_m3, "density_kg_m3", "kg/m^3", 1, 0, PT_DERIVED, "engine.fuel's value",                  \
      "0 to 2000 (0: engine.fuel's)", _, "fuel density (litres of fuel from kg)")

typedef enum pt_rolling_model {
    PT_ROLLING_CONSTANT = 0,   /* F = c_r m g cos(theta) */
    PT_ROLLING_POLYNOMIAL = 1, /* F = (f0 + f1 v + f2 v^2) m g cos(theta) */
    PT_ROLLING_ROAD_LOAD = 2   /* F_RL = A + B v + C v^2 replaces rolling AND aero drag */
} pt_rolling_model;

/* vehicle.rolling_resistance.model: the form the file gives. pt_model_create turns the power
 * law and Wong's law into the polynomial f0, f1, f2 of the model's def (rolling_model becomes
 * PT_ROLLING_POLYNOMIAL), so every user of the model sees one rolling-resistance polynomial. */
typedef enum pt_rolling_form {
    PT_ROLLING_FORM_AS_GIVEN = 0,  /* "polynomial": the polynomial with the section, else constant */
    PT_ROLLING_FORM_CONSTANT = 1,  /* rolling_resistance_coefficient */
    PT_ROLLING_FORM_POWER_LAW = 2, /* SAE J2452: F = n p^alpha Z^beta (a + b V + c V^2), p kPa, Z N, V km/h */
    PT_ROLLING_FORM_WONG = 3       /* Wong: f_r = 0.01 (1 + V/160), V km/h */
} pt_rolling_form;

typedef enum pt_drive_axle { PT_DRIVE_FRONT = 0, PT_DRIVE_REAR = 1, PT_DRIVE_ALL = 2 } pt_drive_axle;

typedef struct pt_body_def {
    double mass_kg;             /* test mass, required, > 0 */
    double frontal_area_m2;     /* > 0 unless road_load is used */
    double drag_coefficient;    /* > 0 unless road_load is used */
    pt_rolling_model rolling_model;
    double rolling_resistance_coefficient; /* constant model */
    double f0, f1_s_per_m, f2_s2_per_m2;    /* polynomial model */
    double road_load_a_n, road_load_b_n_per_mps, road_load_c_n_per_mps2; /* road-load model */
    double cg_height_m;
    double wheelbase_m;
    double cg_to_front_axle_m;   /* 0: wheelbase / 2 */
    pt_drive_axle drive;
    double tyre_road_friction;   /* peak adhesion coefficient */
    pt_rolling_form rolling_form; /* vehicle.rolling_resistance.model */
    double rolling_tyre_pressure_pa; /* power law: inflation pressure p (> 0 when alpha != 0) */
    int rolling_tyre_count;          /* power law: n tyres sharing the weight, Z = m g / n; 0 = 4 */
    double rolling_pl_alpha, rolling_pl_beta; /* power law exponents of p [kPa] and Z [N] */
    double rolling_pl_a, rolling_pl_b_h_per_km, rolling_pl_c_h2_per_km2; /* a + b V + c V^2, V km/h */
} pt_body_def;

/* The keys of the `vehicle:` section. */
#define PT_BODY_DEF_FIELDS(X)                                                                                                     \
    X(NUM, mass_kg, "mass_kg", "kg", 1, 0, PT_REQUIRED, "required", "> 0", _,                                                     \
      "test mass, driver and payload included")                                                                                   \
    X(NUM, frontal_area_m2, "frontal_area_m2", "m^2", 1, 0, PT_REQUIRED_UNLESS_ROAD_LOAD,                                         \
      "required unless road_load", "> 0", _, "frontal area")                                                                      \
    X(NUM, drag_coefficient, "drag_coefficient", "-", 1, 0, PT_REQUIRED_UNLESS_ROAD_LOAD,                                         \
      "required unless road_load", "> 0 and <= 3", _, "aerodynamic drag coefficient Cd")                                                \
    X(NUM, rolling_resistance_coefficient, "rolling_resistance_coefficient", "-", 1, 0.01, PT_DEFAULT, NULL,                      \
      "0 to 0.5", _, "constant rolling resistance coefficient")                                                                   \
    X(NUM, f0, "rolling_resistance.f0", "-", 1, 0, PT_DEFAULT, NULL, ">= 0", _,                                                   \
      "speed-dependent rolling resistance, constant term")                                                                        \
    X(NUM, f1_s_per_m, "rolling_resistance.f1_s_per_m", "s/m", 1, 0, PT_DEFAULT, NULL, "any", _, "linear term")                   \
    X(NUM, f2_s2_per_m2, "rolling_resistance.f2_s2_per_m2", "s^2/m^2", 1, 0, PT_DEFAULT, NULL, ">= 0", _,                         \
      "quadratic term")                                                                                                           \
    X(NUM, road_load_a_n, "road_load.a_n", "N", 1, 0, PT_NO_DEFAULT, "-", ">= 0", _,                                              \
      "road-load A (replaces rolling and aero)")                                                                                  \
    X(NUM, road_load_b_n_per_mps, "road_load.b_n_per_mps", "N/(m/s)", 1, 0, PT_DEFAULT, NULL, "any", _,                           \
      "road-load B")                                                                                                              \
    X(NUM, road_load_c_n_per_mps2, "road_load.c_n_per_mps2", "N/(m/s)^2", 1, 0, PT_NO_DEFAULT, "-", ">= 0", _,                    \
      "road-load C")                                                                                                              \
    X(NUM, road_load_a_n, "road_load.a_lbf", "lbf", PT_N_PER_LBF, 0, PT_NO_DEFAULT, "-", ">= 0", _,                               \
      "road-load A in EPA units")                                                                                                 \
    X(NUM, road_load_b_n_per_mps, "road_load.b_lbf_per_mph", "lbf/mph", PT_N_PER_LBF / PT_MPS_PER_MPH, 0,                         \
      PT_DEFAULT, NULL, "any", _, "road-load B in EPA units")                                                                     \
    X(NUM, road_load_c_n_per_mps2, "road_load.c_lbf_per_mph2", "lbf/mph^2",                                                       \
      PT_N_PER_LBF / (PT_MPS_PER_MPH * PT_MPS_PER_MPH), 0, PT_NO_DEFAULT, "-", ">= 0", _,                                         \
      "road-load C in EPA units")                                                                                                 \
    X(NUM, cg_height_m, "cg_height_m", "m", 1, 0.5, PT_DEFAULT, NULL, "> 0", _,                                                   \
      "height of the centre of gravity")                                                                                          \
    X(NUM, wheelbase_m, "wheelbase_m", "m", 1, 2.6, PT_DEFAULT, NULL, "> 0", _, "wheelbase")                                      \
    X(NUM, cg_to_front_axle_m, "cg_to_front_axle_m", "m", 1, 0, PT_DERIVED, "wheelbase/2", "0 to wheelbase", _,                   \
      "distance from the front axle to the centre of gravity")                                                                    \
    X(ENUM, drive, "drive", "-", 1, PT_DRIVE_FRONT, PT_DEFAULT, NULL, "", "front|rear|all", "driven axle")                        \
    X(NUM, tyre_road_friction, "tyre_road_friction", "-", 1, 0.9, PT_DEFAULT, NULL, "> 0", _,                                     \
      "peak tyre-road adhesion coefficient")                                                                                      \
    X(ENUM, rolling_form, "rolling_resistance.model", "-", 1, PT_ROLLING_FORM_AS_GIVEN, PT_DEFAULT, NULL, "",                     \
      "polynomial|constant|power_law|wong",                                                                                       \
      "rolling-resistance form: polynomial (f0, f1, f2), constant (rolling_resistance_coefficient), power_law (SAE J2452), wong") \
    X(NUM, rolling_tyre_pressure_pa, "rolling_resistance.tyre_pressure_kpa", "kPa", 1000.0, 0, PT_NO_DEFAULT,                     \
      "-", "> 0 when alpha != 0", _, "power_law: tyre inflation pressure p")                                                      \
    X(INT, rolling_tyre_count, "rolling_resistance.tyre_count", "-", 1, 0, PT_DERIVED, "4", "1 to 32", _,                         \
      "power_law: tyres sharing the weight (Z = m g / n)")                                                                        \
    X(NUM, rolling_pl_alpha, "rolling_resistance.alpha", "-", 1, 0, PT_DEFAULT, NULL, "any", _,                                   \
      "power_law: pressure exponent (F = n p^alpha Z^beta (a + b V + c V^2))")                                                    \
    X(NUM, rolling_pl_beta, "rolling_resistance.beta", "-", 1, 0, PT_DEFAULT, NULL, "any", _,                                     \
      "power_law: load exponent")                                                                                                 \
    X(NUM, rolling_pl_a, "rolling_resistance.a", "-", 1, 0, PT_NO_DEFAULT, "required with power_law", "> 0", _,                   \
      "power_law: constant term (p kPa, Z N, V km/h)")                                                                            \
    X(NUM, rolling_pl_b_h_per_km, "rolling_resistance.b_h_per_km", "h/km", 1, 0, PT_DEFAULT, NULL, "any", _,                      \
      "power_law: linear term")                                                                                                   \
    X(NUM, rolling_pl_c_h2_per_km2, "rolling_resistance.c_h2_per_km2", "h^2/km^2", 1, 0, PT_DEFAULT, NULL,                        \
      ">= 0", _, "power_law: quadratic term")

typedef enum pt_slip_model { PT_SLIP_NONE = 0, PT_SLIP_LINEAR = 1, PT_SLIP_MAGIC = 2 } pt_slip_model;

typedef struct pt_tyre_def {
    double rolling_radius_m;      /* effective rolling radius, required, > 0 */
    double wheels_inertia_kgm2;   /* all wheels together */
    pt_slip_model slip_model;
    double slip_stiffness;        /* linear model: force / (normal load x slip) */
    double magic_b, magic_c, magic_e; /* Magic Formula shape (D = friction x normal load) */
} pt_tyre_def;

/* The keys of the `tyres:` section. */
#define PT_TYRE_DEF_FIELDS(X)                                                                                \
    X(NUM, rolling_radius_m, "rolling_radius_m", "m", 1, 0, PT_REQUIRED, "required", "> 0 and <= 3", _,            \
      "effective rolling radius")                                                                            \
    X(NUM, wheels_inertia_kgm2, "wheels_inertia_kgm2", "kg m^2", 1, 0, PT_DEFAULT, NULL, ">= 0", _,          \
      "inertia of all wheels together")                                                                      \
    X(ENUM, slip_model, "slip_model", "-", 1, PT_SLIP_NONE, PT_DEFAULT, NULL, "", "none|linear|magic",       \
      "longitudinal slip model")                                                                             \
    X(NUM, slip_stiffness, "slip_stiffness", "-", 1, 10, PT_DEFAULT, NULL, "> 0", _,                         \
      "linear model: force per load per unit slip")                                                          \
    X(NUM, magic_b, "magic_b", "-", 1, 10, PT_DEFAULT, NULL, "> 0", _, "Magic Formula stiffness factor B")   \
    X(NUM, magic_c, "magic_c", "-", 1, 1.9, PT_DEFAULT, NULL, "> 0", _, "Magic Formula shape factor C")      \
    X(NUM, magic_e, "magic_e", "-", 1, 0.97, PT_DEFAULT, NULL, "any", _, "Magic Formula curvature factor E")

typedef enum pt_transmission_kind {
    PT_TRANS_MANUAL = 0, PT_TRANS_AMT = 1, PT_TRANS_DCT = 2, PT_TRANS_AUTOMATIC = 3, PT_TRANS_CVT = 4
} pt_transmission_kind;

/* transmission.clutch.release_profile */
enum { PT_CLUTCH_RELEASE_LINEAR = 0, PT_CLUTCH_RELEASE_STEP = 1 };

typedef struct pt_transmission_def {
    pt_transmission_kind kind;
    int n_gears;
    double gear_ratios[PT_MAX_GEARS];     /* input / output speed, first gear first */
    double final_drive_ratio;             /* required when there are gears or a motor drives through it */
    double efficiency;                    /* overall driveline efficiency when driving */
    int n_gear_efficiencies;
    double gear_efficiencies[PT_MAX_GEARS]; /* optional per gear, overrides efficiency */
    double overrun_efficiency;            /* when the wheels drive the engine; 0 = same as efficiency */
    int n_gear_inertias;
    double gear_inertias_kgm2[PT_MAX_GEARS]; /* gearbox inertia per gear, at the input shaft */
    double gearbox_inertia_kgm2;          /* input-side inertia common to all gears */
    double clutch_inertia_kgm2;
    double shift_time_s;                  /* torque interruption per shift */
    double cvt_ratio_min, cvt_ratio_max;  /* CVT only */
    /* dry clutch (chapter 4) */
    double clutch_friction_coefficient, clutch_inner_radius_m, clutch_outer_radius_m;
    int clutch_surfaces;
    double clutch_clamp_force_n;
    double clutch_static_friction_coefficient; /* 0 = the sliding one */
    double clutch_release_time_s;         /* 0 = 1 s */
    int clutch_release_profile;           /* 0 linear, 1 step (PT_CLUTCH_RELEASE_*) */
    double clutch_release_lever_ratio;    /* bearing travel / plate lift; 0 = not given */
    double clutch_wear_allowance_m;
    /* diaphragm spring (pt_clutch.h); outer diameter 0 = no spring given */
    double clutch_spring_elastic_modulus_pa, clutch_spring_poisson_ratio;
    double clutch_spring_outer_diameter_m, clutch_spring_inner_diameter_m, clutch_spring_thickness_m;
    double clutch_spring_cone_height_m, clutch_spring_installed_deflection_m;
    /* torque-loss driveline model (pt_perf.h): replaces the efficiencies in performance runs
     * when any is > 0; T_loss = loss_torque_nm + loss_nms_per_rad w_in + loss_fraction |T| */
    double loss_torque_nm, loss_nms_per_rad, loss_fraction;
    /* torque converter (type automatic; pt_component.h): characteristic against the speed ratio
     * SR = w_turbine / w_pump, increasing from 0; capacity factor K = w_pump / sqrt(T_pump) */
    int n_converter_speed_ratios, n_converter_torque_ratios, n_converter_capacity_factors;
    double converter_speed_ratio[PT_MAX_CONVERTER];
    double converter_torque_ratio[PT_MAX_CONVERTER];
    double converter_capacity_factor[PT_MAX_CONVERTER]; /* rad/s / sqrt(N m) */
    double converter_pump_inertia_kgm2, converter_turbine_inertia_kgm2;
    double converter_lockup_speed_mps; /* the lock-up clutch closes at or above this speed; 0 never */
    int converter_lockup_gear;         /* ... in this gear (1-based) or higher */
    /* clutch-to-clutch shifts (automatic, dct): torque phase (handover) then inertia phase */
    double shift_torque_phase_s, shift_inertia_phase_s;
    double cvt_ratio_rate_per_s; /* CVT: largest change of the variator ratio per second; 0 = no limit */
} pt_transmission_def;

/* The keys of the `transmission:` section. */
#define PT_TRANSMISSION_DEF_FIELDS(X)                                                                                                                                     \
    X(ENUM, kind, "type", "-", 1, PT_TRANS_MANUAL, PT_DEFAULT, NULL, "", "manual|amt|dct|automatic|cvt",                                                                  \
      "transmission type")                                                                                                                                                \
    X(NLIST, gear_ratios, "gear_ratios", "-", 1, 0, PT_NO_DEFAULT, "required with an engine", "> 0", n_gears,                                                             \
      "gear ratios, first gear first (input/output speed)")                                                                                                               \
    X(NUM, final_drive_ratio, "final_drive_ratio", "-", 1, 0, PT_REQUIRED, "required", "> 0", _,                                                                          \
      "final drive ratio")                                                                                                                                                \
    X(NUM, efficiency, "efficiency", "-", 1, 1, PT_DEFAULT, NULL, "0 to 1", _,                                                                                            \
      "driveline efficiency when driving")                                                                                                                                \
    X(NLIST, gear_efficiencies, "gear_efficiencies", "-", 1, 0, PT_NO_DEFAULT, "-", "0 to 1",                                                                             \
      n_gear_efficiencies, "efficiency in each gear (overrides efficiency)")                                                                                              \
    X(NUM, overrun_efficiency, "overrun_efficiency", "-", 1, 0, PT_DERIVED, "same as efficiency", "0 to 1", _,                                                            \
      "efficiency when the wheels drive the engine")                                                                                                                      \
    X(NLIST, gear_inertias_kgm2, "gear_inertias_kgm2", "kg m^2", 1, 0, PT_DERIVED, "0", ">= 0",                                                                           \
      n_gear_inertias, "gearbox inertia in each gear at the input shaft")                                                                                                 \
    X(NUM, gearbox_inertia_kgm2, "gearbox_inertia_kgm2", "kg m^2", 1, 0, PT_DEFAULT, NULL, ">= 0", _,                                                                     \
      "input-side gearbox inertia common to all gears")                                                                                                                   \
    X(NUM, clutch_inertia_kgm2, "clutch_inertia_kgm2", "kg m^2", 1, 0, PT_DEFAULT, NULL, ">= 0", _,                                                                       \
      "clutch inertia")                                                                                                                                                   \
    X(NUM, shift_time_s, "shift_time_s", "s", 1, 0, PT_DEFAULT, NULL, ">= 0", _,                                                                                          \
      "torque interruption per shift")                                                                                                                                    \
    X(NUM, cvt_ratio_min, "cvt_ratio_min", "-", 1, 0, PT_NO_DEFAULT, "-", "> 0", _,                                                                                       \
      "CVT lowest ratio (overdrive end)")                                                                                                                                 \
    X(NUM, cvt_ratio_max, "cvt_ratio_max", "-", 1, 0, PT_NO_DEFAULT, "-", "> min", _,                                                                                     \
      "CVT highest ratio (launch end)")                                                                                                                                   \
    X(NUM, clutch_friction_coefficient, "clutch.friction_coefficient", "-", 1, 0, PT_DEFAULT, NULL, ">= 0", _,                                                            \
      "dry clutch friction coefficient")                                                                                                                                  \
    X(NUM, clutch_inner_radius_m, "clutch.inner_radius_m", "m", 1, 0, PT_DEFAULT, NULL, ">= 0", _,                                                                        \
      "friction lining inner radius")                                                                                                                                     \
    X(NUM, clutch_outer_radius_m, "clutch.outer_radius_m", "m", 1, 0, PT_DEFAULT, NULL, "> inner", _,                                                                     \
      "friction lining outer radius")                                                                                                                                     \
    X(INT, clutch_surfaces, "clutch.surfaces", "-", 1, 0, PT_DEFAULT, NULL, ">= 0", _, "friction surfaces")                                                               \
    X(NUM, clutch_clamp_force_n, "clutch.clamp_force_n", "N", 1, 0, PT_DEFAULT, NULL, ">= 0", _,                                                                          \
      "spring clamp force")                                                                                                                                               \
    X(NUM, clutch_static_friction_coefficient, "clutch.static_friction_coefficient", "-", 1, 0, PT_DERIVED, "same as friction_coefficient", ">= friction_coefficient", _, \
      "static (break-away) friction coefficient of the lining") \
    X(NUM, clutch_release_time_s, "clutch.release_time_s", "s", 1, 0, PT_DERIVED, "1 s", ">= 0", _, \
      "time to release the pedal at a launch (clutch engage)") \
    X(ENUM, clutch_release_profile, "clutch.release_profile", "-", 1, 0, PT_DEFAULT, NULL, "", "linear|step", \
      "clamp load against time while the pedal is released: a linear rise or a step") \
    X(NUM, clutch_release_lever_ratio, "clutch.release_lever_ratio", "-", 1, 0, PT_NO_DEFAULT, "needed for the release load", ">= 0", _, \
      "diaphragm finger lever ratio: bearing travel / plate lift (bearing load = clamp load / ratio)") \
    X(NUM, clutch_wear_allowance_m, "clutch.wear_allowance_mm", "mm", 1e-3, 0, PT_NO_DEFAULT, "needed for the worn clamp load", ">= 0 and < installed deflection", _, \
      "lining wear the spring must take up") \
    X(NUM, clutch_spring_elastic_modulus_pa, "clutch.spring.elastic_modulus_gpa", "GPa", 1e9, 206, PT_DEFAULT, NULL, "> 0", _, \
      "diaphragm spring Young's modulus") \
    X(NUM, clutch_spring_poisson_ratio, "clutch.spring.poisson_ratio", "-", 1, 0.3, PT_DEFAULT, NULL, "0 to < 0.5", _, \
      "diaphragm spring Poisson's ratio") \
    X(NUM, clutch_spring_outer_diameter_m, "clutch.spring.outer_diameter_mm", "mm", 1e-3, 0, PT_NO_DEFAULT, "needed for the spring model", "> inner", _, \
      "diaphragm spring outer diameter") \
    X(NUM, clutch_spring_inner_diameter_m, "clutch.spring.inner_diameter_mm", "mm", 1e-3, 0, PT_NO_DEFAULT, "needed for the spring model", "> 0", _, \
      "diaphragm spring inner diameter (the finger roots)") \
    X(NUM, clutch_spring_thickness_m, "clutch.spring.thickness_mm", "mm", 1e-3, 0, PT_NO_DEFAULT, "needed for the spring model", "> 0", _, \
      "diaphragm spring thickness") \
    X(NUM, clutch_spring_cone_height_m, "clutch.spring.cone_height_mm", "mm", 1e-3, 0, PT_NO_DEFAULT, "needed for the spring model", ">= 0", _, \
      "diaphragm spring free cone height") \
    X(NUM, clutch_spring_installed_deflection_m, "clutch.spring.installed_deflection_mm", "mm", 1e-3, 0, PT_NO_DEFAULT, "needed for the spring model", "> 0", _, \
      "spring deflection when clamping a new lining (the clamp load is the spring's load there)") \
    X(NUM, loss_torque_nm, "loss_torque_nm", "N m", 1, 0, PT_DEFAULT, NULL, ">= 0", _,                                                                                    \
      "torque-loss driveline model: constant loss torque at the gearbox input (replaces the efficiencies in performance and drive-cycle runs when any loss term is > 0)") \
    X(NUM, loss_nms_per_rad, "loss_nms_per_rad", "N m s/rad", 1, 0, PT_DEFAULT, NULL, ">= 0", _,                                                                          \
      "torque-loss model: loss torque per input speed")                                                                                                                   \
    X(NUM, loss_fraction, "loss_fraction", "-", 1, 0, PT_DEFAULT, NULL, "0 to < 1", _,                                                                                    \
      "torque-loss model: loss torque per unit input torque")                                                                                                             \
    X(NLIST, converter_speed_ratio, "converter.speed_ratio", "-", 1, 0, PT_NO_DEFAULT, "required with type automatic", "0 to 1, increasing from 0",                       \
      n_converter_speed_ratios, "torque converter speed ratios (turbine / pump speed) of the characteristic")                                                             \
    X(NLIST, converter_torque_ratio, "converter.torque_ratio", "-", 1, 0, PT_NO_DEFAULT, "required with type automatic", "> 0, one per speed ratio",                     \
      n_converter_torque_ratios, "torque converter torque ratio (turbine / pump torque) at each speed ratio")                                                             \
    X(NLIST, converter_capacity_factor, "converter.capacity_factor", "rpm/sqrt(N m)", PT_DEF_RPM, 0, PT_NO_DEFAULT, "required with type automatic",                     \
      "> 0, one per speed ratio", n_converter_capacity_factors, "torque converter capacity factor K = pump speed / sqrt(pump torque) at each speed ratio")               \
    X(NUM, converter_pump_inertia_kgm2, "converter.pump_inertia_kgm2", "kg m^2", 1, 0, PT_DEFAULT, NULL, ">= 0", _,                                                      \
      "pump (impeller) inertia with half the fluid, on the engine side")                                                                                                  \
    X(NUM, converter_turbine_inertia_kgm2, "converter.turbine_inertia_kgm2", "kg m^2", 1, 0, PT_DEFAULT, NULL, ">= 0", _,                                                \
      "turbine inertia with half the fluid, on the gearbox side")                                                                                                         \
    X(NUM, converter_lockup_speed_mps, "converter.lockup_speed_kmh", "km/h", PT_MPS_PER_KMH, 0, PT_NO_DEFAULT, "never locks", ">= 0", _,                                \
      "vehicle speed at or above which the lock-up clutch closes")                                                                                                        \
    X(INT, converter_lockup_gear, "converter.lockup_gear", "-", 1, 2, PT_DEFAULT, NULL, ">= 1", _,                                                                       \
      "lowest gear in which the lock-up clutch closes")                                                                                                                   \
    X(NUM, shift_torque_phase_s, "shift.torque_phase_s", "s", 1, 0.2, PT_DEFAULT, NULL, ">= 0", _,                                                                       \
      "clutch-to-clutch shift (automatic, dct): torque handover time between the clutches")                                                                              \
    X(NUM, shift_inertia_phase_s, "shift.inertia_phase_s", "s", 1, 0.3, PT_DEFAULT, NULL, "> 0", _,                                                                      \
      "clutch-to-clutch shift: inertia phase time in which the engine speed moves to the new gear")                                                                    \
    X(NUM, cvt_ratio_rate_per_s, "cvt_ratio_rate_per_s", "1/s", 1, 0, PT_DEFAULT, "no limit", ">= 0", _,                                                                  \
      "CVT: largest change of the variator ratio per second in the cycle run (0: no limit)")

typedef struct pt_driveline_def {
    double propshaft_inertia_kgm2;
    double axle_inertia_kgm2;           /* final drive and half-shafts, at the wheels */
    double clutch_stiffness_nm_per_rad; /* torsional damper; 0 = rigid */
    double clutch_damping_nms_per_rad;
    double shaft_stiffness_nm_per_rad;  /* drive shafts; 0 = rigid */
    double shaft_damping_nms_per_rad;
} pt_driveline_def;

/* The keys of the `driveline:` section. */
#define PT_DRIVELINE_DEF_FIELDS(X)                                                                              \
    X(NUM, propshaft_inertia_kgm2, "propshaft_inertia_kgm2", "kg m^2", 1, 0, PT_DEFAULT, NULL, ">= 0", _,       \
      "propeller shaft inertia")                                                                                \
    X(NUM, axle_inertia_kgm2, "axle_inertia_kgm2", "kg m^2", 1, 0, PT_DEFAULT, NULL, ">= 0", _,                 \
      "final drive and half-shaft inertia at the wheels")                                                       \
    X(NUM, clutch_stiffness_nm_per_rad, "clutch_stiffness_nm_per_rad", "N m/rad", 1, 0, PT_DEFAULT, "rigid",    \
      ">= 0", _, "clutch torsional damper stiffness")                                                           \
    X(NUM, clutch_damping_nms_per_rad, "clutch_damping_nms_per_rad", "N m s/rad", 1, 0, PT_DEFAULT, NULL,       \
      ">= 0", _, "clutch damper damping")                                                                       \
    X(NUM, shaft_stiffness_nm_per_rad, "shaft_stiffness_nm_per_rad", "N m/rad", 1, 0, PT_DEFAULT, "rigid",      \
      ">= 0", _, "drive shaft torsional stiffness")                                                             \
    X(NUM, shaft_damping_nms_per_rad, "shaft_damping_nms_per_rad", "N m s/rad", 1, 0, PT_DEFAULT, NULL, ">= 0", \
      _, "drive shaft damping")

typedef struct pt_motor_def {
    double max_power_w;               /* 0 and no envelope: no motor */
    double max_torque_nm;
    double max_speed_radps;
    pt_curve envelope_torque;          /* x speed_radps, y max motoring torque; optional */
    pt_curve envelope_regen_torque;    /* x speed_radps, y max generating torque (>= 0); optional */
    pt_grid efficiency_map;            /* x speed_radps, y torque_nm, z efficiency; optional */
    double efficiency;                 /* constant efficiency when no map */
    double inertia_kgm2;
    double gear_ratio;                 /* motor to the transmission input or wheels */
} pt_motor_def;

/* The keys of the `motor:` section. The generator (`hybrid.generator:`) has the rows marked X;
 * rows marked M are the traction motor's only. */
#define PT_MOTOR_DEF_FIELDS(X, M)                                                                           \
    X(NUM, max_power_w, "max_power_w", "W", 1, 0, PT_DEFAULT, "absent", ">= 0", _, "peak mechanical power") \
    X(NUM, max_torque_nm, "max_torque_nm", "N m", 1, 0, PT_NO_DEFAULT, "-", "> 0", _,                       \
      "peak torque (constant up to base speed)")                                                            \
    X(NUM, max_speed_radps, "max_speed_rpm", "rpm", PT_DEF_RPM, 0, PT_NO_DEFAULT, "-", "> 0", _,            \
      "maximum speed")                                                                                      \
    X(FILE, _, "map_file", "path", 1, 0, PT_NO_DEFAULT, "", "", MOTOR_MAP,                                  \
      "efficiency map CSV: speed_rpm, torque_nm, efficiency")                                               \
    X(FILE, _, "envelope_file", "path", 1, 0, PT_NO_DEFAULT, "", "", MOTOR_ENVELOPE,                        \
      "torque envelope CSV: speed_rpm, max_torque_nm [, max_regen_torque_nm]")                              \
    X(NUM, efficiency, "efficiency", "-", 1, 0.9, PT_DEFAULT, NULL, "0 to 1", _,                            \
      "constant efficiency when no map")                                                                    \
    X(NUM, inertia_kgm2, "inertia_kgm2", "kg m^2", 1, 0, PT_DEFAULT, NULL, ">= 0", _, "rotor inertia")      \
    M(NUM, gear_ratio, "gear_ratio", "-", 1, 1, PT_DEFAULT, NULL, "> 0", _,                                 \
      "reduction from the motor to its output shaft")

typedef struct pt_battery_def {
    double capacity_ah;                /* pack capacity; 0 and no table: no battery */
    double nominal_voltage_v;          /* used when no OCV table */
    double resistance_ohm;             /* used when no table */
    pt_curve ocv_v;                    /* x soc, y pack open-circuit voltage */
    pt_curve r_discharge_ohm;          /* x soc, y pack resistance when discharging */
    pt_curve r_charge_ohm;             /* x soc, y pack resistance when charging */
    int modules_series, strings_parallel; /* pack built from module tables */
    double soc_initial, soc_min, soc_max;
    double max_discharge_power_w, max_charge_power_w; /* 0 = no limit */
    double max_current_a;              /* pack current limit, both directions; 0 = no limit */
    double charger_efficiency;         /* wall to battery */
    double temperature_k;              /* cell temperature, picks the table */
} pt_battery_def;

/* The keys of the `battery:` section. */
#define PT_BATTERY_DEF_FIELDS(X)                                                                              \
    X(FILE, _, "file", "path", 1, 0, PT_NO_DEFAULT, "", "", BATTERY,                                          \
      "module table CSV (data/components/batteries format)")                                                  \
    X(NUM, temperature_k, "temperature_k", "K", 1, 298.15, PT_DEFAULT, NULL, "> 0", _,                        \
      "cell temperature, picks the nearest table")                                                            \
    X(INT, modules_series, "modules_series", "-", 1, 1, PT_DEFAULT, NULL, ">= 1", _, "modules in series")     \
    X(INT, strings_parallel, "strings_parallel", "-", 1, 1, PT_DEFAULT, NULL, ">= 1", _, "parallel strings")  \
    X(NUM, capacity_ah, "capacity_ah", "A h", 1, 0, PT_DERIVED, "from the table", "> 0", _, "pack capacity")  \
    X(NUM, nominal_voltage_v, "nominal_voltage_v", "V", 1, 0, PT_NO_DEFAULT, "-", "> 0", _,                   \
      "pack voltage when no table")                                                                           \
    X(NUM, resistance_ohm, "resistance_ohm", "ohm", 1, 0, PT_DEFAULT, NULL, ">= 0", _,                        \
      "pack resistance when no table")                                                                        \
    X(NUM, soc_initial, "soc_initial", "-", 1, 0.9, PT_DEFAULT, NULL, "0 to 1", _,                            \
      "state of charge at the start")                                                                         \
    X(NUM, soc_min, "soc_min", "-", 1, 0.1, PT_DEFAULT, NULL, "0 to 1", _, "lowest usable state of charge")   \
    X(NUM, soc_max, "soc_max", "-", 1, 0.95, PT_DEFAULT, NULL, "0 to 1", _, "highest usable state of charge") \
    X(NUM, max_discharge_power_w, "max_discharge_power_w", "W", 1, 0, PT_DEFAULT, "none", ">= 0", _,          \
      "discharge power limit")                                                                                \
    X(NUM, max_charge_power_w, "max_charge_power_w", "W", 1, 0, PT_DEFAULT, "none", ">= 0", _,                \
      "charge power limit")                                                                                   \
    X(NUM, max_current_a, "max_current_a", "A", 1, 0, PT_DEFAULT, "none", ">= 0", _,                          \
      "pack current limit, discharge and charge")                                                             \
    X(NUM, charger_efficiency, "charger_efficiency", "-", 1, 0.9, PT_DEFAULT, NULL, "0 to 1", _,              \
      "wall-to-battery efficiency")

typedef enum pt_architecture {
    PT_ARCH_CONVENTIONAL = 0, PT_ARCH_BEV = 1, PT_ARCH_SERIES = 2, PT_ARCH_PARALLEL = 3,
    PT_ARCH_POWER_SPLIT = 4
} pt_architecture;

/* Where the traction motor of a parallel hybrid sits (hybrid.motor_position): P0 belt-driven on
 * the engine's front end, P1 on the crankshaft, P2 between the disconnect clutch and the gearbox
 * input, P3 at the gearbox output, P4 on the wheels (its own axle or hub). */
typedef enum pt_motor_position {
    PT_MOTOR_P0 = 0, PT_MOTOR_P1 = 1, PT_MOTOR_P2 = 2, PT_MOTOR_P3 = 3, PT_MOTOR_P4 = 4
} pt_motor_position;

/* The energy-management controller's settings (hybrid.controller; docs/hybrids.md). */
typedef struct pt_hybrid_controller_def {
    double soc_target;                 /* charge-sustaining target of the power follower and ECMS */
    double soc_on, soc_off;            /* series thermostat: engine on below soc_on, off above soc_off */
    double electric_launch_speed_mps;  /* parallel/split: electric drive below this speed */
    double electric_power_w;           /* parallel/split: electric drive below this wheel power */
    double engine_min_power_w;         /* power follower: the engine runs at least this (0: 10 % of peak) */
    double genset_power_w;             /* series thermostat: genset power (0: the engine's best efficiency point) */
    double charge_power_w_per_soc;     /* power follower: extra engine power per unit SOC below the target */
    double soc_tolerance;              /* ECMS: |soc_end - soc_start| the equivalence search accepts */
    double aecms_s0;                   /* adaptive ECMS: initial equivalence factor (0: 1 / best engine efficiency) */
    double aecms_kp_per_soc;           /* adaptive ECMS: proportional gain on the SOC error */
    double aecms_ki_per_soc_s;         /* adaptive ECMS: integral gain on the SOC error, 1/s */
} pt_hybrid_controller_def;

#define PT_HYBRID_CONTROLLER_DEF_FIELDS(X)                                                                      \
    X(NUM, soc_target, "soc_target", "-", 1, 0.6, PT_DEFAULT, NULL, "0 to 1", _,                              \
      "charge-sustaining SOC target (power follower, ECMS)")                                                 \
    X(NUM, soc_on, "soc_on", "-", 1, 0.5, PT_DEFAULT, NULL, "0 to 1", _, "thermostat: engine on below this SOC") \
    X(NUM, soc_off, "soc_off", "-", 1, 0.7, PT_DEFAULT, NULL, "soc_on to 1", _,                               \
      "thermostat: engine off above this SOC")                                                               \
    X(NUM, electric_launch_speed_mps, "electric_launch_speed_kmh", "km/h", 1.0 / 3.6, 25, PT_DEFAULT, NULL,    \
      ">= 0", _, "electric drive below this speed (parallel, power split)")                                 \
    X(NUM, electric_power_w, "electric_power_kw", "kW", 1000, 6, PT_DEFAULT, NULL, ">= 0", _,                 \
      "electric drive below this wheel power (parallel, power split)")                                      \
    X(NUM, engine_min_power_w, "engine_min_power_kw", "kW", 1000, 0, PT_DEFAULT, "10 % of peak power", ">= 0", \
      _, "power follower: least engine power when on")                                                      \
    X(NUM, genset_power_w, "genset_power_kw", "kW", 1000, 0, PT_DEFAULT, "best-efficiency point", ">= 0", _,  \
      "series thermostat: engine-generator power when on")                                                  \
    X(NUM, charge_power_w_per_soc, "charge_power_kw_per_soc", "kW", 1000, 100, PT_DEFAULT, NULL, ">= 0", _,    \
      "power follower: extra engine power per unit SOC below the target")                                   \
    X(NUM, soc_tolerance, "soc_tolerance", "-", 1, 0.002, PT_DEFAULT, NULL, "> 0", _,                         \
      "ECMS: accepted |SOC end - SOC start| of the equivalence-factor search")                               \
    X(NUM, aecms_s0, "aecms_s0", "-", 1, 0, PT_DEFAULT, "1 / best engine efficiency", ">= 0", _,               \
      "adaptive ECMS: equivalence factor at zero SOC error")                                                \
    X(NUM, aecms_kp_per_soc, "aecms_kp", "-", 1, 20, PT_DEFAULT, NULL, ">= 0", _,                           \
      "adaptive ECMS: proportional gain on the SOC error (per unit SOC)")                                   \
    X(NUM, aecms_ki_per_soc_s, "aecms_ki", "1/s", 1, 0.05, PT_DEFAULT, NULL, ">= 0", _,                      \
      "adaptive ECMS: integral gain on the SOC error (per unit SOC and second)")

typedef struct pt_hybrid_def {
    pt_architecture architecture;      /* default: conventional with an engine, BEV without */
    int ring_teeth, sun_teeth;         /* power-split planetary */
    double mg2_reduction;              /* power split: MG2 speed / ring speed (1: MG2 on the ring) */
    pt_motor_position motor_position;  /* parallel: where the motor sits */
    double motor_ratio;                /* parallel: motor speed / speed of the shaft it drives */
    pt_motor_def generator;            /* second machine (series generator, MG1) */
    pt_hybrid_controller_def controller;
} pt_hybrid_def;

/* The keys of the `hybrid:` section; `hybrid.generator:` takes the X rows of PT_MOTOR_DEF_FIELDS. */
#define PT_HYBRID_DEF_FIELDS(X)                                                                           \
    X(ENUM, architecture, "architecture", "-", 1, PT_ARCH_CONVENTIONAL, PT_DERIVED, "from the parts", "", \
      "conventional|bev|series|parallel|power_split", "powertrain architecture")                          \
    X(INT, ring_teeth, "ring_teeth", "-", 1, 0, PT_DEFAULT, NULL, "> 0", _,                               \
      "power-split planetary ring gear teeth")                                                            \
    X(INT, sun_teeth, "sun_teeth", "-", 1, 0, PT_DEFAULT, NULL, "> 0", _,                                 \
      "power-split planetary sun gear teeth")                                                             \
    X(NUM, mg2_reduction, "mg2_reduction", "-", 1, 1, PT_DEFAULT, NULL, "> 0", _,                          \
      "power split: MG2 speed over ring speed (Gen3 reduction 58/22 = 2.636)")                            \
    X(ENUM, motor_position, "motor_position", "-", 1, PT_MOTOR_P2, PT_DEFAULT, NULL, "", "p0|p1|p2|p3|p4", \
      "parallel: where the motor sits")                                                                   \
    X(NUM, motor_ratio, "motor_ratio", "-", 1, 1, PT_DEFAULT, NULL, "> 0", _,                              \
      "parallel: motor speed over the speed of the shaft it couples to")

typedef struct pt_vehicle_def {
    char name[PT_NAME_MAX];
    pt_environment_def environment;
    pt_body_def body;
    pt_tyre_def tyres;
    pt_engine_def engine;
    pt_fuel_def fuel;                  /* the `fuel:` section */
    pt_transmission_def transmission;
    pt_driveline_def driveline;
    pt_motor_def motor;
    pt_battery_def battery;
    pt_hybrid_def hybrid;
    pt_fastsim_def fastsim;            /* the `fastsim:` section (pt_fastsim_def.h); powertrain NONE when absent */
} pt_vehicle_def;

/* A def with every table default set (each section's *_DEF_FIELDS; the fastsim section from
 * pt_fastsim_def_default, powertrain NONE) and the required members at 0 (mass, radius): fill
 * those. The engine's default and validation are in pt_engine.h. */
PT_API pt_vehicle_def pt_vehicle_def_default(void);
PT_API pt_motor_def pt_motor_def_default(void);
PT_API pt_battery_def pt_battery_def_default(void);

/* Validates a def without building a model. Errors name the field path of the YAML format
 * ("vehicle.mass_kg", "transmission.gear_ratios[2]"). */
PT_API pt_status pt_vehicle_def_validate(const pt_vehicle_def *def, pt_diag *diag);
/* As pt_vehicle_def_validate for the road alone (a glider's coast-down): every section given is
 * checked, but nothing needs to drive the vehicle (no engine, motor or final drive required). */
PT_API pt_status pt_vehicle_def_validate_road(const pt_vehicle_def *def, pt_diag *diag);

/* ------------------------------------------------------------------------------------------ */
/* The validated, immutable model. */

typedef struct pt_model pt_model;

/* Validates def and builds the model (tables, derived quantities). *out owned by the caller. */
PT_API pt_status pt_model_create(const pt_vehicle_def *def, pt_model **out, pt_diag *diag);
/* The model of a vehicle that may lack a drive (validated by pt_vehicle_def_validate_road): for
 * the analyses of the road alone (coast-down in neutral, road load). */
PT_API pt_status pt_model_create_road(const pt_vehicle_def *def, pt_model **out, pt_diag *diag);
PT_API void pt_model_destroy(pt_model *model);

/* The def the model was built from (a validated copy; grid pointers point into the model). */
PT_API const pt_vehicle_def *pt_model_def(const pt_model *model);

/* Tables built by create; NULL when the part is absent. */
PT_API const pt_table1d *pt_model_full_load(const pt_model *model);     /* torque_nm(speed_radps) */
PT_API const pt_table1d *pt_model_closed_throttle(const pt_model *model); /* torque_nm(speed_radps) */
PT_API const pt_table2d *pt_model_fuel_map(const pt_model *model);      /* fuel_rate_kgps(speed, torque) */
/* 1 when the fuel map was synthesised from the fastsim: section's engine efficiency curve (an
 * imported FASTSim file without engine.fuel_map_file), 0 for a map from a file or no map. */
PT_API int pt_model_fuel_map_synthesised(const pt_model *model);

typedef struct pt_engine_summary {
           int present;
    double peak_torque_nm, peak_torque_speed_radps;
    double peak_power_w, peak_power_speed_radps;
    double min_speed_radps, max_speed_radps;
    double min_bsfc_kg_per_j, min_bsfc_speed_radps, min_bsfc_torque_nm; /* 0 without a map */
} pt_engine_summary;

/* Peak torque and power (searched on the full-load curve at 1 rpm resolution between its
 * breakpoints, exact for a piecewise-linear curve at the breakpoints), minimum BSFC. */
PT_API void pt_model_engine_summary(const pt_model *model, pt_engine_summary *out);

/* Road-load force at speed v on a grade (rise/run), without inertia: rolling + aero + grade.
 * Aero uses the air speed v + wind. Outputs may be NULL. */
PT_API void pt_model_road_load(const pt_model *model, double speed_mps, double grade, double *rolling_n,
                               double *aero_n, double *grade_n);

/* The same with the road angle given by its cosine and sine (callers on a fixed grade avoid
 * the trigonometry in a time loop); pt_model_road_load calls this with cos/sin(atan(grade)). */
PT_API void pt_model_road_load_angle(const pt_model *model, double speed_mps, double cos_theta, double sin_theta,
                                     double *rolling_n, double *aero_n, double *grade_n);

/* Equivalent road-load coefficients A, B, C (F = A + B v + C v^2 on the flat, still air). */
PT_API void pt_model_road_load_coefficients(const pt_model *model, double *a_n, double *b_n_per_mps,
                                            double *c_n_per_mps2);

/* Overall ratio (gear x final drive) of gear index g (0-based); 0 for an invalid gear. */
PT_API double pt_model_overall_ratio(const pt_model *model, int gear);

/* Driveline efficiency of gear g for the direction of torque flow (drive = 1 when the engine
 * drives the wheels, 0 on overrun). */
PT_API double pt_model_driveline_efficiency(const pt_model *model, int gear, int drive);

/* Mass factor (1 + rotating inertia reflected to the wheels / (m r^2)) in gear g; g = -1 gives
 * neutral (wheels and axle only). */
PT_API double pt_model_mass_factor(const pt_model *model, int gear);

/* Number of gears (0 for a single fixed ratio or no transmission). */
PT_API int pt_model_gear_count(const pt_model *model);

/* 1 when the part is present. */
PT_API int pt_model_has_engine(const pt_model *model);
PT_API int pt_model_has_motor(const pt_model *model);
PT_API int pt_model_has_battery(const pt_model *model);

#ifdef __cplusplus
}
#endif
#endif

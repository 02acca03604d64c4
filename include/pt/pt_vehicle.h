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

#include "pt/pt_status.h"
#include "pt/pt_table.h"
#include "pt/pt_fastsim.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PT_MAX_GEARS 16
#define PT_MAX_CURVE 64
#define PT_MAX_CYLINDERS 16
#define PT_NAME_MAX 128

/* A curve y(x) with at most PT_MAX_CURVE points; n = 0 means absent. */
typedef struct pt_curve {
    int n;
    double x[PT_MAX_CURVE];
    double y[PT_MAX_CURVE];
} pt_curve;

/* A rectangular grid z(x, y), x-major: z[i*ny + j]. Not owned by the def. */
typedef struct pt_grid {
    int nx, ny;
    const double *x;
    const double *y;
    const double *z;
} pt_grid;

typedef struct pt_environment_def {
    double air_density_kg_m3;   /* default 1.225 (ISA sea level, 15 C) */
    double gravity_mps2;        /* default 9.81 */
    double ambient_pressure_pa; /* default 101325 */
    double ambient_temperature_k; /* default 298.15 */
    double wind_speed_mps;      /* along the road, positive = head wind; default 0 */
} pt_environment_def;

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
    double cg_height_m;          /* default 0.5 */
    double wheelbase_m;          /* default 2.6 */
    double cg_to_front_axle_m;   /* default wheelbase / 2 when 0 */
    pt_drive_axle drive;         /* default front */
    double tyre_road_friction;   /* peak adhesion coefficient, default 0.9 */
    pt_rolling_form rolling_form; /* vehicle.rolling_resistance.model, default as given */
    double rolling_tyre_pressure_pa; /* power law: inflation pressure p (> 0 when alpha != 0) */
    int rolling_tyre_count;          /* power law: n tyres sharing the weight, Z = m g / n; 0 = 4 */
    double rolling_pl_alpha, rolling_pl_beta; /* power law exponents of p [kPa] and Z [N] */
    double rolling_pl_a, rolling_pl_b_h_per_km, rolling_pl_c_h2_per_km2; /* a + b V + c V^2, V km/h */
} pt_body_def;

typedef enum pt_slip_model { PT_SLIP_NONE = 0, PT_SLIP_LINEAR = 1, PT_SLIP_MAGIC = 2 } pt_slip_model;

typedef struct pt_tyre_def {
    double rolling_radius_m;      /* effective rolling radius, required, > 0 */
    double wheels_inertia_kgm2;   /* all wheels together, default 0 */
    pt_slip_model slip_model;     /* default none */
    double slip_stiffness;        /* linear model: force / (normal load x slip), default 10 */
    double magic_b, magic_c, magic_e; /* Magic Formula shape (D = friction x normal load) */
} pt_tyre_def;

typedef enum pt_engine_layout { PT_LAYOUT_INLINE = 0, PT_LAYOUT_V = 1, PT_LAYOUT_BOXER = 2 } pt_engine_layout;
typedef enum pt_fuel_kind { PT_FUEL_GASOLINE = 0, PT_FUEL_DIESEL = 1, PT_FUEL_E10 = 2 } pt_fuel_kind;
typedef enum pt_ignition { PT_IGNITION_SPARK = 0, PT_IGNITION_COMPRESSION = 1 } pt_ignition;

typedef struct pt_engine_def {
    /* maps */
    pt_curve full_load_torque;     /* x speed_radps, y torque_nm; n = 0: no engine */
    pt_curve closed_throttle_torque; /* x speed_radps, y torque_nm (<= 0); optional */
    pt_grid fuel_map;              /* x speed_radps, y torque_nm, z fuel_rate_kgps; optional */
    pt_fuel_kind fuel;
    pt_ignition ignition;
    double idle_speed_radps;       /* default 800 rpm */
    double max_speed_radps;        /* default: last full-load speed */
    double idle_fuel_rate_kgps;    /* 0: from the map at idle speed and zero torque */
    double inertia_kgm2;           /* crank + flywheel, default 0 */
    double accessory_power_w;      /* constant accessory load, default 0 */
    /* geometry and masses (chapter 2) */
    int cylinders;                 /* 0: geometry not given */
    pt_engine_layout layout;
    double bank_angle_rad;
    int n_firing_order;
    int firing_order[PT_MAX_CYLINDERS];       /* 1-based cylinder numbers */
    int n_crank_angles;
    double crank_angles_rad[PT_MAX_CYLINDERS]; /* optional explicit crank throws */
    double bore_m, stroke_m, conrod_length_m, compression_ratio;
    double reciprocating_mass_kg;  /* per cylinder: piston, pin, rings */
    double conrod_mass_kg;
    double conrod_cg_from_big_end_m;
    double conrod_inertia_kgm2;    /* about its centre of gravity */
    int strokes;                   /* 4 or 2, default 4 */
    /* engine chapter models (include/pt/pt_engine.h; defaults in pt_engine_def_default) */
    double cylinder_spacing_m;     /* pitch along the crank; 0: 1.2 x bore */
    double combustion_start_rad;   /* Wiebe start relative to firing TDC (negative = before), -15 deg */
    double combustion_duration_rad; /* Wiebe duration, 60 deg */
    double wiebe_a, wiebe_m;       /* Wiebe efficiency and form factors, 5 and 2 */
    double polytropic_exponent;    /* compression and expansion, 1.32 */
    double heat_release_j;         /* per cylinder per cycle; 0: 2.8 kJ per litre swept at 100 kPa inlet */
    double cylinder_inlet_pressure_pa;   /* cylinder pressure at inlet BDC, 100 kPa */
    double cylinder_exhaust_pressure_pa; /* during the exhaust stroke, 105 kPa */
    double fmep_a_pa, fmep_b_pa_per_radps, fmep_c_pa_per_radps2; /* fmep = a + b w + c w^2 */
    double accessory_torque_nm;    /* speed-proportional accessory load (power = torque x speed) */
    double mt_a, mt_b_per_pct, mt_c, mt_d; /* MT part-throttle constants */
    int part_throttle_model;       /* engine.part_throttle_model: 0 mt (default), 1 linear (pt_perf.h) */
} pt_engine_def;

typedef enum pt_transmission_kind {
    PT_TRANS_MANUAL = 0, PT_TRANS_AMT = 1, PT_TRANS_DCT = 2, PT_TRANS_AUTOMATIC = 3, PT_TRANS_CVT = 4
} pt_transmission_kind;

typedef struct pt_transmission_def {
    pt_transmission_kind kind;
    int n_gears;
    double gear_ratios[PT_MAX_GEARS];     /* input / output speed, first gear first */
    double final_drive_ratio;             /* required when there are gears or a motor drives through it */
    double efficiency;                    /* overall driveline efficiency when driving, default 1 */
    int n_gear_efficiencies;
    double gear_efficiencies[PT_MAX_GEARS]; /* optional per gear, overrides efficiency */
    double overrun_efficiency;            /* when the wheels drive the engine; 0 = same as efficiency */
    int n_gear_inertias;
    double gear_inertias_kgm2[PT_MAX_GEARS]; /* gearbox inertia per gear, at the input shaft */
    double gearbox_inertia_kgm2;          /* input-side inertia common to all gears */
    double clutch_inertia_kgm2;
    double shift_time_s;                  /* torque interruption per shift, default 0 */
    double cvt_ratio_min, cvt_ratio_max;  /* CVT only */
    /* dry clutch (chapter 4) */
    double clutch_friction_coefficient, clutch_inner_radius_m, clutch_outer_radius_m;
    int clutch_surfaces;
    double clutch_clamp_force_n;
    /* torque-loss driveline model (pt_perf.h): replaces the efficiencies in performance runs
     * when any is > 0; T_loss = loss_torque_nm + loss_nms_per_rad w_in + loss_fraction |T| */
    double loss_torque_nm, loss_nms_per_rad, loss_fraction;
} pt_transmission_def;

typedef struct pt_driveline_def {
    double propshaft_inertia_kgm2;
    double axle_inertia_kgm2;           /* final drive and half-shafts, at the wheels */
    double clutch_stiffness_nm_per_rad; /* torsional damper; 0 = rigid */
    double clutch_damping_nms_per_rad;
    double shaft_stiffness_nm_per_rad;  /* drive shafts; 0 = rigid */
    double shaft_damping_nms_per_rad;
} pt_driveline_def;

typedef struct pt_motor_def {
    double max_power_w;               /* 0 and no envelope: no motor */
    double max_torque_nm;
    double max_speed_radps;
    pt_curve envelope_torque;          /* x speed_radps, y max motoring torque; optional */
    pt_curve envelope_regen_torque;    /* x speed_radps, y max generating torque (>= 0); optional */
    pt_grid efficiency_map;            /* x speed_radps, y torque_nm, z efficiency; optional */
    double efficiency;                 /* constant efficiency when no map, default 0.9 */
    double inertia_kgm2;
    double gear_ratio;                 /* motor to the transmission input or wheels, default 1 */
} pt_motor_def;

typedef struct pt_battery_def {
    double capacity_ah;                /* pack capacity; 0 and no table: no battery */
    double nominal_voltage_v;          /* used when no OCV table */
    double resistance_ohm;             /* used when no table */
    pt_curve ocv_v;                    /* x soc, y pack open-circuit voltage */
    pt_curve r_discharge_ohm;          /* x soc, y pack resistance when discharging */
    pt_curve r_charge_ohm;             /* x soc, y pack resistance when charging */
    int modules_series, strings_parallel; /* pack built from module tables, default 1 x 1 */
    double soc_initial, soc_min, soc_max;
    double max_discharge_power_w, max_charge_power_w; /* 0 = no limit */
    double max_current_a;              /* pack current limit, both directions; 0 = no limit */
    double charger_efficiency;         /* wall to battery, default 0.9 */
    double temperature_k;              /* cell temperature, default 298.15 (picks the table) */
} pt_battery_def;

typedef enum pt_architecture {
    PT_ARCH_CONVENTIONAL = 0, PT_ARCH_BEV = 1, PT_ARCH_SERIES = 2, PT_ARCH_PARALLEL = 3,
    PT_ARCH_POWER_SPLIT = 4
} pt_architecture;

typedef struct pt_hybrid_def {
    pt_architecture architecture;      /* default: conventional with an engine, BEV without */
    int ring_teeth, sun_teeth;         /* power-split planetary */
    pt_motor_def generator;            /* second machine (series generator, MG1) */
} pt_hybrid_def;

typedef struct pt_vehicle_def {
    char name[PT_NAME_MAX];
    pt_environment_def environment;
    pt_body_def body;
    pt_tyre_def tyres;
    pt_engine_def engine;
    pt_transmission_def transmission;
    pt_driveline_def driveline;
    pt_motor_def motor;
    pt_battery_def battery;
    pt_hybrid_def hybrid;
    pt_fastsim_def fastsim;            /* the `fastsim:` section (pt_fastsim.h); powertrain NONE when absent */
} pt_vehicle_def;

/* A def with every default set and the required members at 0 (mass, radius): fill those. */
PT_API pt_vehicle_def pt_vehicle_def_default(void);
PT_API pt_engine_def pt_engine_def_default(void);
PT_API pt_motor_def pt_motor_def_default(void);
PT_API pt_battery_def pt_battery_def_default(void);

/* Validates a def without building a model. Errors name the field path of the YAML format
 * ("vehicle.mass_kg", "transmission.gear_ratios[2]"). */
PT_API pt_status pt_vehicle_def_validate(const pt_vehicle_def *def, pt_diag *diag);
PT_API pt_status pt_engine_def_validate(const pt_engine_def *def, pt_diag *diag);

/* ------------------------------------------------------------------------------------------ */
/* The validated, immutable model. */

typedef struct pt_model pt_model;

/* Validates def and builds the model (tables, derived quantities). *out owned by the caller. */
PT_API pt_status pt_model_create(const pt_vehicle_def *def, pt_model **out, pt_diag *diag);
PT_API void pt_model_destroy(pt_model *model);

/* The def the model was built from (a validated copy; grid pointers point into the model). */
PT_API const pt_vehicle_def *pt_model_def(const pt_model *model);

/* Tables built by create; NULL when the part is absent. */
PT_API const pt_table1d *pt_model_full_load(const pt_model *model);     /* torque_nm(speed_radps) */
PT_API const pt_table1d *pt_model_closed_throttle(const pt_model *model); /* torque_nm(speed_radps) */
PT_API const pt_table2d *pt_model_fuel_map(const pt_model *model);      /* fuel_rate_kgps(speed, torque) */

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

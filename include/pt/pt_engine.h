/* pt_engine.h - the engine chapter (Mashadi & Crolla ch. 2; equations in docs/engine.md).
 *
 * Air-standard cycles, slider-crank kinematics, gas and inertia torque of one cylinder with the
 * two-mass connecting rod and its dynamic correction, side thrust and bearing loads, the
 * flywheel, multi-cylinder layouts and firing orders with total torque and shaking forces and
 * moments, quasi-steady torque maps with the MT part-throttle formula and its least-squares fit,
 * friction and net power, and ambient (SAE / DIN / ISO) power corrections.
 *
 * Conventions: SI throughout, angles in rad. The crank angle of a cylinder, theta, is measured
 * from its firing TDC; a four-stroke cycle runs over 0 <= theta < 4 pi (expansion, exhaust,
 * intake, compression), a two-stroke over 2 pi. Piston displacement s is measured from TDC,
 * positive toward BDC; forces along the cylinder axis are positive toward the crank. Torque is
 * positive in the direction of crank rotation (driving).
 *
 * Memory: nothing here allocates except pt_flywheel_simulate (the SUNDIALS integrator) and
 * pt_mt_fit (the NLopt optimiser), both created and freed inside the call, and pt_grid_from_rows
 * (scratch, and the pt_table2d it returns, which the caller frees).
 * Arrays are caller-owned. pt_engine is a plain struct filled by pt_engine_build, immutable
 * afterwards, and may be shared between threads.
 */
#ifndef PT_ENGINE_H
#define PT_ENGINE_H

#include "pt/pt_export.h"

#include "pt/pt_def.h"
#include "pt/pt_status.h"
#include "pt/pt_table.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- the engine def (the `engine:` section of a vehicle file) ------------------------------- */

#define PT_MAX_CYLINDERS 16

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
    double idle_speed_radps;
    double max_speed_radps;        /* default: last full-load speed */
    double idle_fuel_rate_kgps;    /* 0: from the map at idle speed and zero torque */
    double inertia_kgm2;           /* crank + flywheel */
    double accessory_power_w;      /* constant accessory load */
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
    int strokes;                   /* 4 or 2 */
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

/* The keys of the `engine:` section (form: pt_def.h). The friction defaults are the Barnes-Moss
 * SI correlation (Heywood ch. 13): fmep = 0.97 + 0.15 (N/1000) + 0.05 (N/1000)^2 bar, N in rpm. */
#define PT_ENGINE_DEF_FIELDS(X)                                                                                        \
    X(CURVE_X, full_load_torque, "full_load_torque.speed_rpm", "rpm", PT_DEF_RPM, 0, PT_NO_DEFAULT, "-",               \
      "increasing", _, "full-load curve speeds")                                                                       \
    X(CURVE_Y, full_load_torque, "full_load_torque.torque_nm", "N m", 1, 0, PT_NO_DEFAULT, "-", ">= 0", _,             \
      "full-load torque")                                                                                              \
    X(FILE, _, "full_load_torque_file", "path", 1, 0, PT_NO_DEFAULT, "", "", FULL_LOAD,                               \
      "full-load (and closed-throttle) curve CSV: speed_rpm, max_torque_nm [, closed_throttle_torque_nm]")             \
    X(CURVE_X, closed_throttle_torque, "closed_throttle_torque.speed_rpm", "rpm", PT_DEF_RPM, 0, PT_NO_DEFAULT,        \
      "-", "increasing", _, "motoring curve speeds")                                                                   \
    X(CURVE_Y, closed_throttle_torque, "closed_throttle_torque.torque_nm", "N m", 1, 0, PT_NO_DEFAULT, "-",            \
      "<= 0", _, "motoring torque")                                                                                    \
    X(FILE, _, "fuel_map_file", "path", 1, 0, PT_NO_DEFAULT, "", "", FUEL_MAP,                                        \
      "fuel map CSV: speed_rpm, torque_nm, fuel_g_per_s (or bsfc_g_per_kwh) over a full grid")                         \
    X(ENUM, fuel, "fuel", "-", 1, PT_FUEL_GASOLINE, PT_DEFAULT, NULL, "", "gasoline|diesel|e10", "fuel")               \
    X(ENUM, ignition, "ignition", "-", 1, PT_IGNITION_SPARK, PT_DEFAULT, NULL, "", "spark|compression",                \
      "ignition")                                                                                                      \
    X(NUM, idle_speed_radps, "idle_speed_rpm", "rpm", PT_DEF_RPM, 800, PT_DEFAULT, NULL, "> 0", _, "idle speed")       \
    X(NUM, max_speed_radps, "max_speed_rpm", "rpm", PT_DEF_RPM, 0, PT_DERIVED, "last full-load speed", "> 0",          \
      _, "maximum speed")                                                                                              \
    X(NUM, idle_fuel_rate_kgps, "idle_fuel_rate_gps", "g/s", 1e-3, 0, PT_DERIVED, "from the map", ">= 0", _,           \
      "fuel rate at idle")                                                                                             \
    X(NUM, inertia_kgm2, "inertia_kgm2", "kg m^2", 1, 0, PT_DEFAULT, NULL, ">= 0", _,                                  \
      "crankshaft and flywheel inertia")                                                                               \
    X(NUM, accessory_power_w, "accessory_power_w", "W", 1, 0, PT_DEFAULT, NULL, ">= 0", _,                             \
      "constant accessory load")                                                                                       \
    X(INT, cylinders, "cylinders", "-", 1, 0, PT_DEFAULT, "no geometry", "1 to 16", _, "number of cylinders")          \
    X(ENUM, layout, "layout", "-", 1, PT_LAYOUT_INLINE, PT_DEFAULT, NULL, "", "inline|v|boxer",                        \
      "cylinder layout")                                                                                               \
    X(NUM, bank_angle_rad, "bank_angle_deg", "deg", PT_DEF_DEG, 0, PT_DEFAULT, NULL, "0 to 180 for v", _,              \
      "V angle between banks")                                                                                         \
    X(ILIST, firing_order, "firing_order", "-", 1, 0, PT_DERIVED, "1..n in order", "each cylinder once",               \
      n_firing_order, "firing order, 1-based cylinder numbers")                                                        \
    X(NLIST, crank_angles_rad, "crank_angles_deg", "deg", PT_DEF_DEG, 0, PT_DERIVED, "from layout",                    \
      "one per cylinder", n_crank_angles, "crank throw angle of each cylinder")                                        \
    X(NUM, bore_m, "bore_m", "m", 1, 0, PT_NO_DEFAULT, "-", "> 0", _, "cylinder bore")                                 \
    X(NUM, stroke_m, "stroke_m", "m", 1, 0, PT_NO_DEFAULT, "-", "> 0", _, "piston stroke")                             \
    X(NUM, conrod_length_m, "conrod_length_m", "m", 1, 0, PT_NO_DEFAULT, "-", "> stroke/2", _,                         \
      "connecting rod length, centre to centre")                                                                       \
    X(NUM, compression_ratio, "compression_ratio", "-", 1, 0, PT_NO_DEFAULT, "-", "> 1", _, "compression ratio")       \
    X(NUM, reciprocating_mass_kg, "reciprocating_mass_kg", "kg", 1, 0, PT_DEFAULT, NULL, ">= 0", _,                    \
      "piston, pin and rings of one cylinder")                                                                         \
    X(NUM, conrod_mass_kg, "conrod_mass_kg", "kg", 1, 0, PT_DEFAULT, NULL, ">= 0", _, "connecting rod mass")           \
    X(NUM, conrod_cg_from_big_end_m, "conrod_cg_from_big_end_m", "m", 1, 0, PT_DEFAULT, NULL,                          \
      "0 to conrod_length_m", _, "rod centre of gravity from the big end")                                             \
    X(NUM, conrod_inertia_kgm2, "conrod_inertia_kgm2", "kg m^2", 1, 0, PT_DEFAULT, NULL, ">= 0", _,                    \
      "rod inertia about its centre of gravity")                                                                       \
    X(INT, strokes, "strokes", "-", 1, 4, PT_DEFAULT, NULL, "2 or 4", _, "strokes per cycle")                          \
    X(NUM, cylinder_spacing_m, "cylinder_spacing_m", "m", 1, 0, PT_DERIVED, "1.2 x bore", ">= 0", _,                   \
      "cylinder pitch along the crankshaft")                                                                           \
    X(NUM, combustion_start_rad, "combustion_start_deg", "deg", PT_DEF_DEG, -15, PT_DEFAULT, NULL, "-90 to 90",        \
      _, "Wiebe start of combustion from firing TDC (negative before TDC)")                                            \
    X(NUM, combustion_duration_rad, "combustion_duration_deg", "deg", PT_DEF_DEG, 60, PT_DEFAULT, NULL,                \
      "1 to 180", _, "Wiebe combustion duration")                                                                      \
    X(NUM, wiebe_a, "wiebe_a", "-", 1, 5, PT_DEFAULT, NULL, "> 0", _, "Wiebe efficiency factor a")                     \
    X(NUM, wiebe_m, "wiebe_m", "-", 1, 2, PT_DEFAULT, NULL, ">= 0", _, "Wiebe form factor m")                          \
    X(NUM, polytropic_exponent, "polytropic_exponent", "-", 1, 1.32, PT_DEFAULT, NULL, "1 to 1.67", _,                 \
      "compression and expansion exponent")                                                                            \
    X(NUM, heat_release_j, "heat_release_j", "J", 1, 0, PT_DERIVED, "2.8 kJ per litre swept at 100 kPa inlet",         \
      ">= 0", _, "heat released per cylinder per cycle")                                                               \
    X(NUM, cylinder_inlet_pressure_pa, "cylinder_inlet_pressure_pa", "Pa", 1, 100000, PT_DEFAULT, NULL, "> 0",         \
      _, "cylinder pressure during intake (at inlet BDC)")                                                             \
    X(NUM, cylinder_exhaust_pressure_pa, "cylinder_exhaust_pressure_pa", "Pa", 1, 105000, PT_DEFAULT, NULL,            \
      "> 0", _, "cylinder pressure during the exhaust stroke")                                                         \
    X(NUM, fmep_a_pa, "fmep_a_pa", "Pa", 1, 97000, PT_DEFAULT, NULL, ">= 0", _,                                        \
      "friction mep, constant term (fmep = a + b w + c w^2)")                                                          \
    X(NUM, fmep_b_pa_per_radps, "fmep_b_pa_per_radps", "Pa/(rad/s)", 1, (0.15e5 * 30.0 / (1000.0 * PT_PI)),            \
      PT_DEFAULT, NULL, "fmep >= 0 up to top speed", _, "friction mep, linear term")                                   \
    X(NUM, fmep_c_pa_per_radps2, "fmep_c_pa_per_radps2", "Pa/(rad/s)^2", 1,                                            \
      (0.05e5 * (30.0 / (1000.0 * PT_PI)) * (30.0 / (1000.0 * PT_PI))), PT_DEFAULT, NULL,                              \
      "fmep >= 0 up to top speed", _, "friction mep, quadratic term")                                                  \
    X(NUM, accessory_torque_nm, "accessory_torque_nm", "N m", 1, 0, PT_DEFAULT, NULL, ">= 0", _,                       \
      "speed-proportional accessory load (power = torque x speed)")                                                    \
    X(NUM, mt_a, "mt_a", "-", 1, 5, PT_DEFAULT, NULL, "any", _, "MT part-throttle constant A")                         \
    X(NUM, mt_b_per_pct, "mt_b_per_pct", "1/%", 1, 0.12, PT_DEFAULT, NULL, "> 0", _,                                   \
      "MT part-throttle constant B")                                                                                   \
    X(NUM, mt_c, "mt_c", "-", 1, 0.05, PT_DEFAULT, NULL, "> 0", _,                                                     \
      "MT part-throttle constant C (speed in rad/s)")                                                                  \
    X(NUM, mt_d, "mt_d", "-", 1, 0.5, PT_DEFAULT, NULL, ">= 0", _, "MT part-throttle speed exponent D")                \
    X(ENUM, part_throttle_model, "part_throttle_model", "-", 1, 0, PT_DEFAULT, NULL, "mt or linear",                   \
      "mt|linear",                                                                                                     \
      "part-throttle torque in performance runs: mt (the MT formula) or linear between closed throttle and full load")

/* An engine def with every default of PT_ENGINE_DEF_FIELDS (no curve, no geometry). */
PT_API pt_engine_def pt_engine_def_default(void);

/* Validates an engine def (the engine section of a vehicle, or an engine-only file). Errors
 * name the field path of the YAML format ("engine.idle_speed_rpm", "engine.firing_order[2]"). */
PT_API pt_status pt_engine_def_validate(const pt_engine_def *def, pt_diag *diag);


/* ---- 1. air-standard cycles (Heywood ch. 5; Cengel & Boles ch. 9) -------------------------- */

typedef enum pt_air_cycle_kind { PT_AIR_OTTO = 0, PT_AIR_DIESEL = 1, PT_AIR_DUAL = 2 } pt_air_cycle_kind;

/* the largest compression and pressure ratio pt_air_cycle_compute accepts: real engines stay
 * below 30, and up to 1000 every state is finite and the efficiency 1 - r^(1-gamma) resolvable
 * in double precision (r^(1-gamma) >= 1000^(-gamma+1) >> eps for gamma <= 5) */
#define PT_AIR_CYCLE_MAX_RATIO 1000.0

typedef struct pt_air_cycle_def {
    pt_air_cycle_kind kind;
    double compression_ratio;     /* V1 / V2, > 1 */
    double pressure_ratio;        /* p3 / p2 of the constant-volume heat addition (Otto, dual); 0: derived */
    double cutoff_ratio;          /* V4 / V3 of the constant-pressure heat addition (Diesel, dual); 0: derived */
    double heat_input_j_per_kg;   /* used for a ratio left at 0; default 1.8e6 */
    double inlet_pressure_pa;     /* p1 at inlet BDC; default 100 kPa */
    double inlet_temperature_k;   /* T1; default 300 K */
    double exhaust_pressure_pa;   /* exhaust stroke pressure; default = inlet (no pumping loop) */
    double gamma;                 /* ratio of specific heats, default 1.4 */
    double gas_constant_j_per_kgk; /* default 287 */
} pt_air_cycle_def;

PT_API pt_air_cycle_def pt_air_cycle_def_default(void);

/* States 1..5: 1 inlet BDC, 2 end of compression, 3 end of constant-volume heat addition,
 * 4 end of constant-pressure heat addition, 5 end of expansion (index 0..4). Otto has 3 = 4,
 * Diesel has 2 = 3. Specific quantities are per kg of trapped air. */
typedef struct pt_air_cycle_result {
    double pressure_ratio, cutoff_ratio; /* resolved */
    double p_pa[5], t_k[5], v_m3_per_kg[5];
    double heat_input_j_per_kg;
    double gross_work_j_per_kg;   /* closed cycle */
    double pumping_work_j_per_kg; /* (p_exhaust - p_inlet)(v1 - v2), >= 0 costs work */
    double net_work_j_per_kg;     /* gross - pumping */
    double gross_efficiency;      /* gross work / heat */
    double thermal_efficiency;    /* net work / heat */
    double gross_mep_pa, pumping_mep_pa, mep_pa; /* work / (v1 - v2); mep = gross - pumping */
    double peak_pressure_pa, peak_temperature_k;
} pt_air_cycle_result;

/* Computes the cycle. Errors (diag field = option name): PT_ERR_OUT_OF_RANGE for a compression
 * or pressure ratio outside [1, PT_AIR_CYCLE_MAX_RATIO] (r > 1), a cut-off ratio < 1 or above the
 * compression ratio (given, or derived from the heat input), non-positive pressures,
 * temperatures, gamma <= 1, a heat input that is negative, or states that overflow;
 * PT_ERR_INVALID_ARG for NULL pointers or an unknown kind. */
PT_API pt_status pt_air_cycle_compute(const pt_air_cycle_def *def, pt_air_cycle_result *out, pt_diag *diag);

/* Fills the p-V diagram (specific volume, pressure) with n_per_process points on each of the
 * compression, heat-addition and expansion processes and the pumping loop; returns the number
 * of points written (at most cap; 6 * n_per_process + 2 suffice). */
PT_API int pt_air_cycle_pv(const pt_air_cycle_def *def, const pt_air_cycle_result *res, int n_per_process,
                           double *v_m3_per_kg, double *p_pa, int cap);

/* ---- 2. slider-crank kinematics (Heywood ch. 2; MODELS.md 2.1) ----------------------------- */

typedef struct pt_kinematics {
    double position_m;        /* s from TDC, toward BDC */
    double velocity_mps;      /* ds/dt */
    double accel_mps2;        /* d2s/dt2 (constant crank speed) */
    double ds_dtheta_m;       /* m/rad */
    double d2s_dtheta2_m;     /* m/rad^2 */
    double rod_angle_rad;     /* phi, sin phi = lambda sin theta */
    double rod_angular_velocity_radps;
    double rod_angular_accel_radps2;
} pt_kinematics;

/* Exact (approximate = 0) or two-term (approximate = 1) kinematics at crank angle theta_rad
 * (from TDC) and constant crank speed omega_radps, for crank radius r and rod length l > r. */
PT_API void pt_slider_crank(double crank_radius_m, double conrod_length_m, double theta_rad, double omega_radps,
                            int approximate, pt_kinematics *out);

/* ---- the engine: geometry, masses, layout (built once from a pt_engine_def) ----------------- */

typedef struct pt_engine {
    pt_engine_def def;          /* validated copy (map pointers cleared) */
    int cylinders, strokes;
    double cycle_rad;           /* 4 pi or 2 pi */
    double crank_radius_m, conrod_length_m, lambda;
    double piston_area_m2, swept_volume_m3 /* one cylinder */, clearance_volume_m3;
    double displacement_m3;     /* all cylinders */
    /* two-mass connecting rod (MODELS.md 2.3) */
    double rod_small_end_kg;    /* m_A = m_rod l_B / l, added to the reciprocating mass */
    double rod_big_end_kg;      /* m_B = m_rod l_A / l, rotating */
    double reciprocating_kg;    /* piston group + m_A */
    double rod_inertia_correction_kgm2; /* I_G - m_rod l_A l_B (0 when no rod inertia given) */
    /* layout, per cylinder (index 0 = cylinder 1) */
    int firing_order[PT_MAX_CYLINDERS];  /* 1-based, resolved (default per layout) */
    double throw_rad[PT_MAX_CYLINDERS];  /* crank throw angle alpha_i */
    double axis_rad[PT_MAX_CYLINDERS];   /* cylinder axis angle beta_i from the vertical */
    double phase_rad[PT_MAX_CYLINDERS];  /* crank angle of firing TDC, cylinder of firing_order[0] at 0 */
    double axial_m[PT_MAX_CYLINDERS];    /* position along the crank from its middle */
    /* gas model, resolved */
    double heat_release_j;
} pt_engine;

/* Resolves the layout of def (explicit crank_angles_deg and firing_order, or the defaults of
 * its layout) into firing order, throws, axes and firing phases. Errors: PT_ERR_OUT_OF_RANGE
 * with field engine.firing_order when the firing order does not match the crank layout (two
 * cylinders would fire within a cycle out of order, or the order does not fit in one cycle). */
PT_API pt_status pt_engine_layout_resolve(const pt_engine_def *def, int *firing_order, double *throw_rad,
                                          double *axis_rad, double *phase_rad, pt_diag *diag);

/* Validation of the chapter-2 keys of an engine with geometry (called by pt_engine_def_validate):
 * the layout above and the gas, friction and MT constants. */
PT_API pt_status pt_engine_chapter_validate(const pt_engine_def *def, pt_diag *diag);

/* Fills *out from def. Errors: PT_ERR_MISSING (engine.cylinders) when def has no geometry, and
 * every error of pt_engine_def_validate. */
PT_API pt_status pt_engine_build(const pt_engine_def *def, pt_engine *out, pt_diag *diag);

/* Sets cylinders, layout, bank angle, firing order and crank throws of a named layout:
 * inline1 .. inline6, v6-60, v6-90, v8-cross, v8-flat, boxer4, boxer6.
 * Returns PT_ERR_INVALID_ARG for an unknown name. */
PT_API pt_status pt_engine_layout_preset(const char *name, pt_engine_def *def);
/* Names of the presets, NULL-terminated. */
PT_API extern const char *const pt_engine_layout_presets[];

/* ---- 3. single-cylinder pressure, forces and torque ----------------------------------------- */

/* Cylinder pressure over one cycle at theta_k = k cycle_rad / n (k = 0..n-1, theta 0 = firing
 * TDC): polytropic compression and expansion with a Wiebe heat release (Heywood ch. 9),
 * dp/dtheta = (n-1)/V dQ/dtheta - n p/V dV/dtheta, integrated by RK4 on the closed part (inlet
 * BDC to exhaust BDC); constant pressures on the exhaust and intake strokes. load scales the
 * heat release (1 = full load). Errors: PT_ERR_SIZE (n < 8), PT_ERR_INVALID_ARG. */
PT_API pt_status pt_engine_pressure_model(const pt_engine *eng, double load, int n, double *p_pa, pt_diag *diag);

/* Resamples a measured p(theta) table (angles in rad from firing TDC, strictly increasing,
 * spanning less than one cycle; treated as periodic) onto the n-point cycle grid by periodic
 * linear interpolation. Errors: PT_ERR_SIZE, PT_ERR_NOT_MONOTONIC ("crank_deg[i]"),
 * PT_ERR_NOT_FINITE, PT_ERR_OUT_OF_RANGE (negative pressure "pressure_pa[i]", span >= cycle). */
PT_API pt_status pt_engine_pressure_resample(const pt_engine *eng, int n_in, const double *theta_rad,
                                             const double *p_in_pa, int n, double *p_pa, pt_diag *diag);

typedef struct pt_cylinder_forces {
    double gas_force_n;            /* (p - p_crankcase) A, toward the crank */
    double inertia_force_n;        /* -m_rec a_p */
    double piston_force_n;         /* sum along the axis */
    double rod_force_n;            /* F / cos(phi), compression positive */
    double side_thrust_n;          /* F tan(phi), on the liner */
    double gas_torque_nm, inertia_torque_nm;
    double rod_correction_torque_nm; /* -dI alpha_rod omega_rod / omega (dynamic correction) */
    double torque_nm;              /* gas + inertia + correction */
    double crankpin_tangential_n, crankpin_radial_n; /* rod force at the pin; radial toward the axis */
    double main_bearing_n;         /* magnitude, rotating big-end mass included (no counterweight) */
    double main_bearing_x_n, main_bearing_y_n; /* horizontal, and vertical toward the head */
} pt_cylinder_forces;

/* Forces and torque of one cylinder at crank angle theta_rad (from firing TDC), constant speed
 * omega_radps, cylinder pressure p_pa; the crankcase is at PT_ENGINE_CRANKCASE_PA. */
#define PT_ENGINE_CRANKCASE_PA 100000.0
PT_API void pt_engine_cylinder_forces(const pt_engine *eng, double theta_rad, double omega_radps, double p_pa,
                                      pt_cylinder_forces *out);

/* Torque of one cylinder over the cycle grid (n points, p_pa from the two functions above):
 * gas, inertia (reciprocating masses plus the rod correction) and their sum; any output may be
 * NULL. Exact kinematics; sin/cos by rotation recurrence and one square root per point of a
 * revolution. Errors: PT_ERR_SIZE (n < 8), PT_ERR_INVALID_ARG. */
PT_API pt_status pt_engine_cylinder_torque(const pt_engine *eng, double omega_radps, int n, const double *p_pa,
                                           double *gas_nm, double *inertia_nm, double *total_nm);

/* ---- 5. multi-cylinder ---------------------------------------------------------------------- */

/* Total torque T(theta) = sum_i T1(theta - phase_i) on the cycle grid (periodic; linear
 * interpolation when a phase falls between grid points). per_cylinder (n cylinders x n, row
 * per cylinder) may be NULL. */
PT_API pt_status pt_engine_multi_torque(const pt_engine *eng, int n, const double *t1_nm, double *total_nm,
                                        double *per_cylinder_nm);

typedef struct pt_balance {
    double primary_force_n, secondary_force_n;   /* amplitudes (max over a revolution) */
    double primary_moment_nm, secondary_moment_nm; /* about the middle of the crank */
    double primary_force_ref_n;                  /* m_rec r omega^2 of one cylinder, for scale */
} pt_balance;

/* Shaking forces and moments of the reciprocating masses (rotating masses assumed balanced by
 * counterweights). Instantaneous vectors at crank angle theta (of cylinder 1's throw frame):
 * force (x horizontal, y vertical) and moment (about x, about y); any may be NULL. */
PT_API void pt_engine_shaking(const pt_engine *eng, double theta_rad, double omega_radps, double primary_n[2],
                              double secondary_n[2], double primary_nm[2], double secondary_nm[2]);
PT_API void pt_engine_balance(const pt_engine *eng, double omega_radps, pt_balance *out);

/* ---- torque statistics and flywheel (MODELS.md 2.4) ------------------------------------------ */

typedef struct pt_torque_stats {
    double mean_nm, max_nm, min_nm;
    double non_uniformity;         /* (max - min) / mean (inf when the mean is 0) */
    double energy_fluctuation_j;   /* max - min of the integral of (T - mean) over the cycle */
    double max_energy_angle_rad, min_energy_angle_rad;
} pt_torque_stats;

/* Statistics of a periodic torque sampled at n equal steps over cycle_rad. */
PT_API void pt_torque_stats_compute(int n, const double *torque_nm, double cycle_rad, pt_torque_stats *out);

/* Required inertia I = dE / (C_s omega^2) and speed ripple C_s = dE / (I omega^2). */
PT_API double pt_flywheel_required_inertia(double energy_fluctuation_j, double speed_fluctuation, double omega_radps);
PT_API double pt_flywheel_ripple(double energy_fluctuation_j, double inertia_kgm2, double omega_radps);

typedef struct pt_flywheel_sim {
    double omega_min_radps, omega_max_radps, omega_mean_radps;
    double speed_ripple;           /* (max - min) / mean over the last cycle */
    double energy_error_j;         /* |kinetic energy change - work of (T - T_load)| over the run */
    long steps;
} pt_flywheel_sim;

/* Integrates I domega/dt = T_gas(theta) + omega^2 g(theta) - T_load, dtheta/dt = omega with
 * SUNDIALS (pt_ode), from theta 0 at omega0, for `cycles` cycles; T_gas and g = T_inertia /
 * omega_ref^2 are periodic tables on the cycle grid (n points). theta_out / omega_out (n_out
 * points over the last cycle, may be NULL). Errors: PT_ERR_INVALID_ARG, PT_ERR_SOLVER. */
PT_API pt_status pt_flywheel_simulate(int n, const double *gas_nm, const double *inertia_per_omega2, double cycle_rad,
                                      double inertia_kgm2, double omega0_radps, double load_nm, int cycles, int n_out,
                                      double *theta_out, double *omega_out, pt_flywheel_sim *out, pt_diag *diag);

/* ---- 6. quasi-steady torque, maps, MT part-throttle formula ---------------------------------- */

typedef struct pt_mt_params {
    double a, b_per_pct, c, d;
} pt_mt_params;

/* The MT constants of an engine def. */
PT_API pt_mt_params pt_mt_from_def(const pt_engine_def *def);

/* MT substitute (MODELS.md 2.7, book form unknown): fraction of the full-load torque
 * F(w, th) = [1 + exp(A - B th)]^(-C w^D), th throttle in % (0..100), w in rad/s. */
PT_API double pt_mt_fraction(const pt_mt_params *mt, double omega_radps, double throttle_pct);
/* T = T_ct + (T_wot - T_ct) F; t_closed_nm may be 0 (no motoring curve). */
PT_API double pt_mt_torque(const pt_mt_params *mt, double t_wot_nm, double t_closed_nm, double omega_radps,
                           double throttle_pct);
/* Inverse in closed form: throttle (%) giving torque_nm at omega. PT_ERR_OUT_OF_RANGE when the
 * torque lies outside [T(0 %), T(100 %)] (the nearest end is written). */
PT_API pt_status pt_mt_throttle_for_torque(const pt_mt_params *mt, double t_wot_nm, double t_closed_nm, double omega_radps,
                                           double torque_nm, double *throttle_pct);
/* B > 0, C > 0, D >= 0, all finite; fields engine.mt_*. */
PT_API pt_status pt_mt_validate(const pt_mt_params *mt, pt_diag *diag);

typedef struct pt_mt_fit_result {
    pt_mt_params params;
    double rms_error_nm, max_error_nm;
    double r_squared; /* NaN when the measured torques do not vary (SS_tot = 0: undefined) */
    int evaluations;
} pt_mt_fit_result;

/* Least-squares fit of (A, B, C, D) to n measured points (speed, throttle %, torque) whose
 * full-load torque at each point's speed is t_wot_nm[i] (t_closed_nm may be NULL), with NLopt
 * (BOBYQA, bounded, from `start` or the defaults when NULL). Errors: PT_ERR_SIZE (n < 4),
 * PT_ERR_NOT_FINITE, PT_ERR_SOLVER. */
PT_API pt_status pt_mt_fit(int n, const double *omega_radps, const double *throttle_pct, const double *torque_nm,
                           const double *t_wot_nm, const double *t_closed_nm, const pt_mt_params *start,
                           pt_mt_fit_result *out, pt_diag *diag);

/* Builds a 2-D table from long-form rows (x, y, z), which must cover the full grid of their
 * distinct x and y values once each. Errors: PT_ERR_SIZE (fewer than 2 x 2), PT_ERR_MISSING
 * (a grid point absent: field "row"), PT_ERR_INVALID_ARG (a point given twice), PT_ERR_NOT_FINITE. */
PT_API pt_status pt_grid_from_rows(int n, const double *x, const double *y, const double *z, pt_oor_policy policy,
                                   pt_table2d **out, pt_diag *diag);

/* Throttle (second axis) at which a speed x throttle -> torque table gives torque_nm at
 * omega, by bisection (the table must rise with throttle). PT_ERR_OUT_OF_RANGE outside. */
PT_API pt_status pt_map_throttle_for_torque(const pt_table2d *map, double omega_radps, double torque_nm,
                                            double *throttle_pct);

typedef struct pt_curve_stats {
    double peak_torque_nm, peak_torque_speed_radps;
    double peak_power_w, peak_power_speed_radps;
    double torque_at_peak_power_nm;
    double torque_flexibility;   /* peak torque / torque at peak power */
    double speed_flexibility;    /* peak-power speed / peak-torque speed */
    double flexibility;          /* product */
} pt_curve_stats;

/* Peak torque and power of a piecewise-linear curve (searched on 200 points per interval). */
PT_API void pt_curve_stats_compute(int n, const double *omega_radps, const double *torque_nm, pt_curve_stats *out);

/* Full-load (brake) torque from the cycle model: indicated mean torque of the pressure model
 * minus friction, at each speed. indicated_nm may be NULL. */
PT_API pt_status pt_engine_full_load_from_cycle(const pt_engine *eng, int n, const double *omega_radps, double *brake_nm,
                                                double *indicated_nm, pt_diag *diag);

/* ---- 8. friction and net power (Heywood ch. 13; MODELS.md 2.6, 2.8) ------------------------- */

/* fmep = a + b w + c w^2 (defaults: Barnes-Moss SI correlation, see docs/engine.md). */
PT_API double pt_engine_fmep_pa(const pt_engine_def *def, double omega_radps);
/* Mean torque of a mean effective pressure: T = mep V_d / (2 pi n_R), n_R = strokes / 2. */
PT_API double pt_engine_mep_to_torque(const pt_engine *eng, double mep_pa);
PT_API double pt_engine_torque_to_mep(const pt_engine *eng, double torque_nm);

typedef struct pt_net_point {
    double indicated_torque_nm, friction_torque_nm, gross_torque_nm;
    double accessory_torque_nm, net_torque_nm;
    double gross_power_w, net_power_w, accessory_power_w;
    double mechanical_efficiency; /* gross / indicated */
} pt_net_point;

/* From the gross (bare-engine brake) torque at speed omega and the friction mep: indicated =
 * gross + friction; accessories = accessory_power_w + accessory_torque_nm w. */
PT_API void pt_engine_net_point(const pt_engine *eng, double omega_radps, double gross_torque_nm, double fmep_pa,
                                pt_net_point *out);

/* ---- 9. ambient correction (SAE J1349, DIN 70020, ISO 1585 / 80/1269/EEC) ------------------- */

typedef enum pt_correction_standard {
    PT_CORR_SAE_J1349 = 0,      /* current (2004 on): 1.176 (99/pd) sqrt(T/298) - 0.176 */
    PT_CORR_SAE_J1349_1990 = 1, /* JUN90: 1.18 (99/pd) sqrt(T/298) - 0.18 */
    PT_CORR_DIN_70020 = 2,      /* (101.3/p) sqrt(T/293), total pressure */
    PT_CORR_ISO_1585 = 3,       /* = 80/1269/EEC: (99/pd)^1.2 (T/298)^0.6 */
    PT_CORR_DENSITY = 4         /* plain air density: (p_ref/pd) (T/T_ref), reference in the opts */
} pt_correction_standard;

typedef struct pt_ambient {
    double pressure_pa;        /* barometric */
    double temperature_k;      /* intake air */
    double relative_humidity;  /* 0..1 */
} pt_ambient;

typedef struct pt_correction_opts {
    pt_ignition ignition;      /* compression ignition uses the diesel forms */
    int turbocharged;          /* CI only: fa = (99/pd)^0.7 (T/298)^1.5 instead of (99/pd)(T/298)^0.7 */
    double engine_factor;      /* CI only: engine factor fm (ISO 1585); 0 means 1.2 (its upper limit) */
    double reference_pressure_pa;   /* PT_CORR_DENSITY only: reference dry-air pressure, > 0 */
    double reference_temperature_k; /* PT_CORR_DENSITY only: reference temperature, > 150 K */
} pt_correction_opts;

/* Saturation vapour pressure of water over water (Magnus form, Alduchov & Eskridge 1996). */
PT_API double pt_vapour_pressure_pa(double temperature_k);
/* ISA barometric pressure at altitude (troposphere). */
PT_API double pt_isa_pressure_pa(double altitude_m);

/* Correction factor CF (corrected = CF x observed) and the dry-air pressure used. Errors
 * (PT_ERR_OUT_OF_RANGE): pressure or temperature not positive, humidity outside 0..1, vapour
 * pressure above the barometric; fields "pressure_kpa", "temperature_c", "humidity_pct";
 * PT_CORR_DENSITY: a reference not given or not positive, fields "reference_pressure_kpa",
 * "reference_temperature_c" (opts required). The density ratio holds for any ignition. */
PT_API pt_status pt_correction_factor(pt_correction_standard standard, const pt_correction_opts *opts,
                                      const pt_ambient *ambient, double *cf, double *dry_pressure_pa, pt_diag *diag);

#ifdef __cplusplus
}
#endif
#endif

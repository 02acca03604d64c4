/* vehicle_schema.c - the table of keys of the YAML vehicle format.
 *
 * Units in key names are the file's units; scale converts them to the SI member of the def
 * (rpm -> rad/s, deg -> rad, g/s -> kg/s, EPA lbf units -> N). Required keys are checked by the
 * loader so a missing one is reported as missing rather than as zero.
 */
#include "vehicle_schema.h"

#include "pt/pt_units.h"
#include "pt/pt_io.h"
#include "pt/pt_vehicle.h"

#define OFF(member) offsetof(pt_vehicle_def, member)
#define RPM (PT_PI / 30.0)
#define DEG (PT_PI / 180.0)

#define NUM(p, m, s, d) {p, KT_NUM, OFF(m), 0, 0, s, NULL, FL_NONE, 0, d}
#define REQ(p, m, s, r, d) {p, KT_NUM, OFF(m), 0, 0, s, NULL, FL_NONE, r, d}
#define INT(p, m, d) {p, KT_INT, OFF(m), 0, 0, 1.0, NULL, FL_NONE, 0, d}
#define ENUM(p, m, names, d) {p, KT_ENUM, OFF(m), 0, 0, 1.0, names, FL_NONE, 0, d}
#define NLIST(p, m, cnt, mx, s, d) {p, KT_NUM_LIST, OFF(m), OFF(cnt), mx, s, NULL, FL_NONE, 0, d}
#define ILIST(p, m, cnt, mx, d) {p, KT_INT_LIST, OFF(m), OFF(cnt), mx, 1.0, NULL, FL_NONE, 0, d}
#define CX(p, m, s, d) {p, KT_CURVE_X, OFF(m), 0, PT_MAX_CURVE, s, NULL, FL_NONE, 0, d}
#define CY(p, m, s, d) {p, KT_CURVE_Y, OFF(m), 0, PT_MAX_CURVE, s, NULL, FL_NONE, 0, d}
#define FILEK(p, loader, d) {p, KT_FILE, 0, 0, 0, 1.0, NULL, loader, 0, d}

const char *const pt_vehicle_sections[] = {
    "environment", "vehicle", "vehicle.rolling_resistance", "vehicle.road_load", "tyres", "engine",
    "engine.full_load_torque", "engine.closed_throttle_torque", "transmission", "transmission.clutch",
    "driveline", "motor", "battery", "hybrid", "hybrid.generator", "fastsim", NULL};

const key_spec pt_vehicle_keys[] = {
    {"name", KT_STR, OFF(name), 0, 0, 1.0, NULL, FL_NONE, 0, "vehicle name; text; default: the file name"},
    {"description", KT_IGNORED, 0, 0, 0, 1.0, NULL, FL_NONE, 0, "free text, ignored"},
    {"sources", KT_IGNORED, 0, 0, 0, 1.0, NULL, FL_NONE, 0, "where the figures come from; free text, ignored"},

    NUM("environment.air_density_kg_m3", environment.air_density_kg_m3, 1.0, "air density; kg/m^3; 1.225; > 0"),
    NUM("environment.gravity_mps2", environment.gravity_mps2, 1.0, "gravitational acceleration; m/s^2; 9.81; > 0"),
    NUM("environment.ambient_pressure_pa", environment.ambient_pressure_pa, 1.0, "ambient pressure; Pa; 101325; > 0"),
    NUM("environment.ambient_temperature_k", environment.ambient_temperature_k, 1.0,
        "ambient temperature; K; 298.15; > 0"),
    NUM("environment.wind_speed_mps", environment.wind_speed_mps, 1.0,
        "wind along the road, positive against the vehicle; m/s; 0; any"),

    REQ("vehicle.mass_kg", body.mass_kg, 1.0, 1, "test mass, driver and payload included; kg; required; > 0"),
    REQ("vehicle.frontal_area_m2", body.frontal_area_m2, 1.0, 2, "frontal area; m^2; required unless road_load; > 0"),
    REQ("vehicle.drag_coefficient", body.drag_coefficient, 1.0, 2,
        "aerodynamic drag coefficient Cd; -; required unless road_load; 0 to 3"),
    NUM("vehicle.rolling_resistance_coefficient", body.rolling_resistance_coefficient, 1.0,
        "constant rolling resistance coefficient; -; 0.01; 0 to 0.5"),
    NUM("vehicle.rolling_resistance.f0", body.f0, 1.0, "speed-dependent rolling resistance, constant term; -; 0; >= 0"),
    NUM("vehicle.rolling_resistance.f1_s_per_m", body.f1_s_per_m, 1.0, "linear term; s/m; 0; any"),
    NUM("vehicle.rolling_resistance.f2_s2_per_m2", body.f2_s2_per_m2, 1.0, "quadratic term; s^2/m^2; 0; >= 0"),
    NUM("vehicle.road_load.a_n", body.road_load_a_n, 1.0, "road-load A (replaces rolling and aero); N; -; >= 0"),
    NUM("vehicle.road_load.b_n_per_mps", body.road_load_b_n_per_mps, 1.0, "road-load B; N/(m/s); 0; any"),
    NUM("vehicle.road_load.c_n_per_mps2", body.road_load_c_n_per_mps2, 1.0, "road-load C; N/(m/s)^2; -; >= 0"),
    NUM("vehicle.road_load.a_lbf", body.road_load_a_n, PT_N_PER_LBF, "road-load A in EPA units; lbf; -; >= 0"),
    NUM("vehicle.road_load.b_lbf_per_mph", body.road_load_b_n_per_mps, PT_N_PER_LBF / PT_MPS_PER_MPH,
        "road-load B in EPA units; lbf/mph; 0; any"),
    NUM("vehicle.road_load.c_lbf_per_mph2", body.road_load_c_n_per_mps2,
        PT_N_PER_LBF / (PT_MPS_PER_MPH * PT_MPS_PER_MPH), "road-load C in EPA units; lbf/mph^2; -; >= 0"),
    NUM("vehicle.cg_height_m", body.cg_height_m, 1.0, "height of the centre of gravity; m; 0.5; > 0"),
    NUM("vehicle.wheelbase_m", body.wheelbase_m, 1.0, "wheelbase; m; 2.6; > 0"),
    NUM("vehicle.cg_to_front_axle_m", body.cg_to_front_axle_m, 1.0,
        "distance from the front axle to the centre of gravity; m; wheelbase/2; 0 to wheelbase"),
    ENUM("vehicle.drive", body.drive, "front|rear|all", "driven axle; front, rear or all; front"),
    NUM("vehicle.tyre_road_friction", body.tyre_road_friction, 1.0, "peak tyre-road adhesion coefficient; -; 0.9; > 0"),
    ENUM("vehicle.rolling_resistance.model", body.rolling_form, "polynomial|constant|power_law|wong",
         "rolling-resistance form: polynomial (f0, f1, f2), constant (rolling_resistance_coefficient), power_law (SAE J2452), wong; -; polynomial; one of the names"),
    NUM("vehicle.rolling_resistance.tyre_pressure_kpa", body.rolling_tyre_pressure_pa, 1000.0, "power_law: tyre inflation pressure p; kPa; -; > 0 when alpha != 0"),
    INT("vehicle.rolling_resistance.tyre_count", body.rolling_tyre_count, "power_law: tyres sharing the weight (Z = m g / n); -; 4; 1 to 32"),
    NUM("vehicle.rolling_resistance.alpha", body.rolling_pl_alpha, 1.0, "power_law: pressure exponent (F = n p^alpha Z^beta (a + b V + c V^2)); -; 0; any"),
    NUM("vehicle.rolling_resistance.beta", body.rolling_pl_beta, 1.0, "power_law: load exponent; -; 0; any"),
    NUM("vehicle.rolling_resistance.a", body.rolling_pl_a, 1.0, "power_law: constant term (p kPa, Z N, V km/h); -; required with power_law; > 0"),
    NUM("vehicle.rolling_resistance.b_h_per_km", body.rolling_pl_b_h_per_km, 1.0, "power_law: linear term; h/km; 0; any"),
    NUM("vehicle.rolling_resistance.c_h2_per_km2", body.rolling_pl_c_h2_per_km2, 1.0, "power_law: quadratic term; h^2/km^2; 0; >= 0"),

    REQ("tyres.rolling_radius_m", tyres.rolling_radius_m, 1.0, 1, "effective rolling radius; m; required; 0 to 3"),
    NUM("tyres.wheels_inertia_kgm2", tyres.wheels_inertia_kgm2, 1.0, "inertia of all wheels together; kg m^2; 0; >= 0"),
    ENUM("tyres.slip_model", tyres.slip_model, "none|linear|magic", "longitudinal slip model; none, linear, magic; none"),
    NUM("tyres.slip_stiffness", tyres.slip_stiffness, 1.0, "linear model: force per load per unit slip; -; 10; > 0"),
    NUM("tyres.magic_b", tyres.magic_b, 1.0, "Magic Formula stiffness factor B; -; 10; > 0"),
    NUM("tyres.magic_c", tyres.magic_c, 1.0, "Magic Formula shape factor C; -; 1.9; > 0"),
    NUM("tyres.magic_e", tyres.magic_e, 1.0, "Magic Formula curvature factor E; -; 0.97; any"),

    CX("engine.full_load_torque.speed_rpm", engine.full_load_torque, RPM, "full-load curve speeds; rpm; -; increasing"),
    CY("engine.full_load_torque.torque_nm", engine.full_load_torque, 1.0, "full-load torque; N m; -; >= 0"),
    FILEK("engine.full_load_torque_file", FL_FULL_LOAD,
          "full-load (and closed-throttle) curve CSV: speed_rpm, max_torque_nm [, closed_throttle_torque_nm]; path"),
    CX("engine.closed_throttle_torque.speed_rpm", engine.closed_throttle_torque, RPM, "motoring curve speeds; rpm; -; increasing"),
    CY("engine.closed_throttle_torque.torque_nm", engine.closed_throttle_torque, 1.0, "motoring torque; N m; -; <= 0"),
    FILEK("engine.fuel_map_file", FL_FUEL_MAP,
          "fuel map CSV: speed_rpm, torque_nm, fuel_g_per_s (or bsfc_g_per_kwh) over a full grid; path"),
    ENUM("engine.fuel", engine.fuel, "gasoline|diesel|e10", "fuel; gasoline, diesel, e10; gasoline"),
    ENUM("engine.ignition", engine.ignition, "spark|compression", "ignition; spark or compression; spark"),
    NUM("engine.idle_speed_rpm", engine.idle_speed_radps, RPM, "idle speed; rpm; 800; > 0"),
    NUM("engine.max_speed_rpm", engine.max_speed_radps, RPM, "maximum speed; rpm; last full-load speed; > 0"),
    NUM("engine.idle_fuel_rate_gps", engine.idle_fuel_rate_kgps, 1e-3, "fuel rate at idle; g/s; from the map; >= 0"),
    NUM("engine.inertia_kgm2", engine.inertia_kgm2, 1.0, "crankshaft and flywheel inertia; kg m^2; 0; >= 0"),
    NUM("engine.accessory_power_w", engine.accessory_power_w, 1.0, "constant accessory load; W; 0; >= 0"),
    INT("engine.cylinders", engine.cylinders, "number of cylinders; -; 0 (no geometry); 1 to 16"),
    ENUM("engine.layout", engine.layout, "inline|v|boxer", "cylinder layout; inline, v, boxer; inline"),
    NUM("engine.bank_angle_deg", engine.bank_angle_rad, DEG, "V angle between banks; deg; 0; 0 to 180 for v"),
    ILIST("engine.firing_order", engine.firing_order, engine.n_firing_order, PT_MAX_CYLINDERS,
          "firing order, 1-based cylinder numbers; -; 1..n in order; each cylinder once"),
    NLIST("engine.crank_angles_deg", engine.crank_angles_rad, engine.n_crank_angles, PT_MAX_CYLINDERS, DEG,
          "crank throw angle of each cylinder; deg; from layout; one per cylinder"),
    NUM("engine.bore_m", engine.bore_m, 1.0, "cylinder bore; m; -; > 0"),
    NUM("engine.stroke_m", engine.stroke_m, 1.0, "piston stroke; m; -; > 0"),
    NUM("engine.conrod_length_m", engine.conrod_length_m, 1.0, "connecting rod length, centre to centre; m; -; > stroke/2"),
    NUM("engine.compression_ratio", engine.compression_ratio, 1.0, "compression ratio; -; -; > 1"),
    NUM("engine.reciprocating_mass_kg", engine.reciprocating_mass_kg, 1.0,
        "piston, pin and rings of one cylinder; kg; 0; >= 0"),
    NUM("engine.conrod_mass_kg", engine.conrod_mass_kg, 1.0, "connecting rod mass; kg; 0; >= 0"),
    NUM("engine.conrod_cg_from_big_end_m", engine.conrod_cg_from_big_end_m, 1.0,
        "rod centre of gravity from the big end; m; 0; 0 to conrod_length_m"),
    NUM("engine.conrod_inertia_kgm2", engine.conrod_inertia_kgm2, 1.0, "rod inertia about its centre of gravity; kg m^2; 0; >= 0"),
    INT("engine.strokes", engine.strokes, "strokes per cycle; -; 4; 2 or 4"),
    NUM("engine.cylinder_spacing_m", engine.cylinder_spacing_m, 1.0, "cylinder pitch along the crankshaft; m; 1.2 x bore; >= 0"),
    NUM("engine.combustion_start_deg", engine.combustion_start_rad, DEG,
        "Wiebe start of combustion from firing TDC (negative before TDC); deg; -15; -90 to 90"),
    NUM("engine.combustion_duration_deg", engine.combustion_duration_rad, DEG, "Wiebe combustion duration; deg; 60; 1 to 180"),
    NUM("engine.wiebe_a", engine.wiebe_a, 1.0, "Wiebe efficiency factor a; -; 5; > 0"),
    NUM("engine.wiebe_m", engine.wiebe_m, 1.0, "Wiebe form factor m; -; 2; >= 0"),
    NUM("engine.polytropic_exponent", engine.polytropic_exponent, 1.0, "compression and expansion exponent; -; 1.32; 1 to 1.67"),
    NUM("engine.heat_release_j", engine.heat_release_j, 1.0,
        "heat released per cylinder per cycle; J; 2.8 kJ per litre swept at 100 kPa inlet; >= 0"),
    NUM("engine.cylinder_inlet_pressure_pa", engine.cylinder_inlet_pressure_pa, 1.0,
        "cylinder pressure during intake (at inlet BDC); Pa; 100000; > 0"),
    NUM("engine.cylinder_exhaust_pressure_pa", engine.cylinder_exhaust_pressure_pa, 1.0,
        "cylinder pressure during the exhaust stroke; Pa; 105000; > 0"),
    NUM("engine.fmep_a_pa", engine.fmep_a_pa, 1.0, "friction mep, constant term (fmep = a + b w + c w^2); Pa; 97000; >= 0"),
    NUM("engine.fmep_b_pa_per_radps", engine.fmep_b_pa_per_radps, 1.0, "friction mep, linear term; Pa/(rad/s); 143.2; any"),
    NUM("engine.fmep_c_pa_per_radps2", engine.fmep_c_pa_per_radps2, 1.0, "friction mep, quadratic term; Pa/(rad/s)^2; 0.456; any"),
    NUM("engine.accessory_torque_nm", engine.accessory_torque_nm, 1.0,
        "speed-proportional accessory load (power = torque x speed); N m; 0; >= 0"),
    NUM("engine.mt_a", engine.mt_a, 1.0, "MT part-throttle constant A; -; 5; any"),
    NUM("engine.mt_b_per_pct", engine.mt_b_per_pct, 1.0, "MT part-throttle constant B; 1/%; 0.12; > 0"),
    NUM("engine.mt_c", engine.mt_c, 1.0, "MT part-throttle constant C (speed in rad/s); -; 0.05; > 0"),
    NUM("engine.mt_d", engine.mt_d, 1.0, "MT part-throttle speed exponent D; -; 0.5; >= 0"),
    ENUM("engine.part_throttle_model", engine.part_throttle_model, "mt|linear",
         "part-throttle torque in performance runs: mt (the MT formula) or linear between closed throttle and full load; -; mt; mt or linear"),

    ENUM("transmission.type", transmission.kind, "manual|amt|dct|automatic|cvt",
         "transmission type; manual, amt, dct, automatic, cvt; manual"),
    NLIST("transmission.gear_ratios", transmission.gear_ratios, transmission.n_gears, PT_MAX_GEARS, 1.0,
          "gear ratios, first gear first (input/output speed); -; required with an engine; > 0"),
    REQ("transmission.final_drive_ratio", transmission.final_drive_ratio, 1.0, 1, "final drive ratio; -; required; > 0"),
    NUM("transmission.efficiency", transmission.efficiency, 1.0, "driveline efficiency when driving; -; 1; 0 to 1"),
    NLIST("transmission.gear_efficiencies", transmission.gear_efficiencies, transmission.n_gear_efficiencies,
          PT_MAX_GEARS, 1.0, "efficiency in each gear (overrides efficiency); -; -; 0 to 1"),
    NUM("transmission.overrun_efficiency", transmission.overrun_efficiency, 1.0,
        "efficiency when the wheels drive the engine; -; same as efficiency; 0 to 1"),
    NLIST("transmission.gear_inertias_kgm2", transmission.gear_inertias_kgm2, transmission.n_gear_inertias,
          PT_MAX_GEARS, 1.0, "gearbox inertia in each gear at the input shaft; kg m^2; 0; >= 0"),
    NUM("transmission.gearbox_inertia_kgm2", transmission.gearbox_inertia_kgm2, 1.0,
        "input-side gearbox inertia common to all gears; kg m^2; 0; >= 0"),
    NUM("transmission.clutch_inertia_kgm2", transmission.clutch_inertia_kgm2, 1.0, "clutch inertia; kg m^2; 0; >= 0"),
    NUM("transmission.shift_time_s", transmission.shift_time_s, 1.0, "torque interruption per shift; s; 0; >= 0"),
    NUM("transmission.cvt_ratio_min", transmission.cvt_ratio_min, 1.0, "CVT lowest ratio (overdrive end); -; -; > 0"),
    NUM("transmission.cvt_ratio_max", transmission.cvt_ratio_max, 1.0, "CVT highest ratio (launch end); -; -; > min"),
    NUM("transmission.clutch.friction_coefficient", transmission.clutch_friction_coefficient, 1.0,
        "dry clutch friction coefficient; -; 0; >= 0"),
    NUM("transmission.clutch.inner_radius_m", transmission.clutch_inner_radius_m, 1.0, "friction lining inner radius; m; 0; >= 0"),
    NUM("transmission.clutch.outer_radius_m", transmission.clutch_outer_radius_m, 1.0, "friction lining outer radius; m; 0; > inner"),
    INT("transmission.clutch.surfaces", transmission.clutch_surfaces, "friction surfaces; -; 0; >= 0"),
    NUM("transmission.clutch.clamp_force_n", transmission.clutch_clamp_force_n, 1.0, "spring clamp force; N; 0; >= 0"),
    NUM("transmission.loss_torque_nm", transmission.loss_torque_nm, 1.0, "torque-loss driveline model: constant loss torque at the gearbox input (replaces the efficiencies in performance and drive-cycle runs when any loss term is > 0); N m; 0; >= 0"),
    NUM("transmission.loss_nms_per_rad", transmission.loss_nms_per_rad, 1.0, "torque-loss model: loss torque per input speed; N m s/rad; 0; >= 0"),
    NUM("transmission.loss_fraction", transmission.loss_fraction, 1.0, "torque-loss model: loss torque per unit input torque; -; 0; 0 to < 1"),

    NUM("driveline.propshaft_inertia_kgm2", driveline.propshaft_inertia_kgm2, 1.0, "propeller shaft inertia; kg m^2; 0; >= 0"),
    NUM("driveline.axle_inertia_kgm2", driveline.axle_inertia_kgm2, 1.0,
        "final drive and half-shaft inertia at the wheels; kg m^2; 0; >= 0"),
    NUM("driveline.clutch_stiffness_nm_per_rad", driveline.clutch_stiffness_nm_per_rad, 1.0,
        "clutch torsional damper stiffness; N m/rad; 0 (rigid); >= 0"),
    NUM("driveline.clutch_damping_nms_per_rad", driveline.clutch_damping_nms_per_rad, 1.0,
        "clutch damper damping; N m s/rad; 0; >= 0"),
    NUM("driveline.shaft_stiffness_nm_per_rad", driveline.shaft_stiffness_nm_per_rad, 1.0,
        "drive shaft torsional stiffness; N m/rad; 0 (rigid); >= 0"),
    NUM("driveline.shaft_damping_nms_per_rad", driveline.shaft_damping_nms_per_rad, 1.0, "drive shaft damping; N m s/rad; 0; >= 0"),

    NUM("motor.max_power_w", motor.max_power_w, 1.0, "peak mechanical power; W; 0 (no motor); >= 0"),
    NUM("motor.max_torque_nm", motor.max_torque_nm, 1.0, "peak torque (constant up to base speed); N m; -; > 0"),
    NUM("motor.max_speed_rpm", motor.max_speed_radps, RPM, "maximum speed; rpm; -; > 0"),
    FILEK("motor.map_file", FL_MOTOR_MAP, "efficiency map CSV: speed_rpm, torque_nm, efficiency; path"),
    FILEK("motor.envelope_file", FL_MOTOR_ENVELOPE,
          "torque envelope CSV: speed_rpm, max_torque_nm [, max_regen_torque_nm]; path"),
    NUM("motor.efficiency", motor.efficiency, 1.0, "constant efficiency when no map; -; 0.9; 0 to 1"),
    NUM("motor.inertia_kgm2", motor.inertia_kgm2, 1.0, "rotor inertia; kg m^2; 0; >= 0"),
    NUM("motor.gear_ratio", motor.gear_ratio, 1.0, "reduction from the motor to its output shaft; -; 1; > 0"),

    FILEK("battery.file", FL_BATTERY, "module table CSV (data/components/batteries format); path"),
    NUM("battery.temperature_k", battery.temperature_k, 1.0, "cell temperature, picks the nearest table; K; 298.15; > 0"),
    INT("battery.modules_series", battery.modules_series, "modules in series; -; 1; >= 1"),
    INT("battery.strings_parallel", battery.strings_parallel, "parallel strings; -; 1; >= 1"),
    NUM("battery.capacity_ah", battery.capacity_ah, 1.0, "pack capacity; A h; from the table; > 0"),
    NUM("battery.nominal_voltage_v", battery.nominal_voltage_v, 1.0, "pack voltage when no table; V; -; > 0"),
    NUM("battery.resistance_ohm", battery.resistance_ohm, 1.0, "pack resistance when no table; ohm; 0; >= 0"),
    NUM("battery.soc_initial", battery.soc_initial, 1.0, "state of charge at the start; -; 0.9; 0 to 1"),
    NUM("battery.soc_min", battery.soc_min, 1.0, "lowest usable state of charge; -; 0.1; 0 to 1"),
    NUM("battery.soc_max", battery.soc_max, 1.0, "highest usable state of charge; -; 0.95; 0 to 1"),
    NUM("battery.max_discharge_power_w", battery.max_discharge_power_w, 1.0, "discharge power limit; W; 0 (none); >= 0"),
    NUM("battery.max_charge_power_w", battery.max_charge_power_w, 1.0, "charge power limit; W; 0 (none); >= 0"),
    NUM("battery.max_current_a", battery.max_current_a, 1.0, "pack current limit, discharge and charge; A; 0 (none); >= 0"),
    NUM("battery.charger_efficiency", battery.charger_efficiency, 1.0, "wall-to-battery efficiency; -; 0.9; 0 to 1"),

    ENUM("hybrid.architecture", hybrid.architecture, "conventional|bev|series|parallel|power_split",
         "powertrain architecture; conventional, bev, series, parallel, power_split; from the parts"),
    INT("hybrid.ring_teeth", hybrid.ring_teeth, "power-split planetary ring gear teeth; -; 0; > 0"),
    INT("hybrid.sun_teeth", hybrid.sun_teeth, "power-split planetary sun gear teeth; -; 0; > 0"),
    NUM("hybrid.generator.max_power_w", hybrid.generator.max_power_w, 1.0, "generator (MG1) peak power; W; 0; >= 0"),
    NUM("hybrid.generator.max_torque_nm", hybrid.generator.max_torque_nm, 1.0, "generator peak torque; N m; -; > 0"),
    NUM("hybrid.generator.max_speed_rpm", hybrid.generator.max_speed_radps, RPM, "generator maximum speed; rpm; -; > 0"),
    FILEK("hybrid.generator.map_file", FL_GEN_MAP, "generator efficiency map CSV; path"),
    FILEK("hybrid.generator.envelope_file", FL_GEN_ENVELOPE, "generator torque envelope CSV; path"),
    NUM("hybrid.generator.efficiency", hybrid.generator.efficiency, 1.0, "constant generator efficiency; -; 0.9; 0 to 1"),
    NUM("hybrid.generator.inertia_kgm2", hybrid.generator.inertia_kgm2, 1.0, "generator rotor inertia; kg m^2; 0; >= 0"),

    /* FASTSim's 1-s model (pt_fastsim.h, docs/fastsim.md); names follow fastsim-2 */
    ENUM("fastsim.powertrain", fastsim.powertrain, "none|conv|hev|phev|bev",
         "FASTSim powertrain type (veh_pt_type); none, conv, hev, phev, bev; none (no fastsim section)"),
    ENUM("fastsim.fc_eff_type", fastsim.fc_eff_type, "si|atkinson|diesel|h2fc|hd_diesel",
         "FASTSim built-in engine curve (fc_eff_type); si, atkinson, diesel, h2fc, hd_diesel; si"),
    INT("fastsim.veh_year", fastsim.veh_year, "model year, picks the EPA label adjustment set; -; 0; >= 0"),
    NUM("fastsim.fs_max_kw", fastsim.fs_max_w, 1000.0, "FASTSim fuel storage peak power; kW; 0; >= 0"),
    NUM("fastsim.fs_secs_to_peak_pwr_s", fastsim.fs_secs_to_peak_s, 1.0, "fuel storage ramp time to peak; s; 0; > 0 with fuel"),
    NUM("fastsim.fs_kwh", fastsim.fs_energy_j, 3.6e6, "fuel storage energy (LHV); kWh; 0; >= 0"),
    NUM("fastsim.fc_max_kw", fastsim.fc_max_w, 1000.0, "FASTSim fuel converter (engine) peak power; kW; 0; >= 0"),
    NUM("fastsim.fc_sec_to_peak_pwr_s", fastsim.fc_secs_to_peak_s, 1.0, "engine ramp time from 0 to peak power; s; 0; > 0 with an engine"),
    NLIST("fastsim.fc_eff_map", fastsim.fc_eff, fastsim.n_fc_eff, PT_FASTSIM_FC_POINTS, 1.0,
          "engine efficiency at fc_pwr_out_frac (12 values); -; built-in for fc_eff_type; 0 to 1"),
    NLIST("fastsim.fc_pwr_out_frac", fastsim.fc_pwr_out_frac, fastsim.n_fc_pwr_out_frac, PT_FASTSIM_FC_POINTS, 1.0,
          "engine power fractions of fc_eff_map; -; 0 .005 .015 .04 .06 .1 .14 .2 .4 .6 .8 1; increasing"),
    NUM("fastsim.min_fc_time_on_s", fastsim.min_fc_time_on_s, 1.0, "hybrid: shortest engine-on time; s; 0; >= 0"),
    NUM("fastsim.idle_fc_kw", fastsim.idle_fc_w, 1000.0, "hybrid: engine floor power in one forced-on state; kW; 0; >= 0"),
    NUM("fastsim.mc_max_kw", fastsim.mc_max_w, 1000.0, "FASTSim motor peak mechanical power; kW; 0; >= 0"),
    NUM("fastsim.mc_sec_to_peak_pwr_s", fastsim.mc_secs_to_peak_s, 1.0, "motor ramp time to peak power; s; 0; > 0 with a motor"),
    NLIST("fastsim.mc_eff_map", fastsim.mc_eff, fastsim.n_mc_eff, PT_FASTSIM_MC_POINTS, 1.0,
          "motor efficiency at mc_pwr_out_frac (11 values); -; size-blended default; 0 to 1"),
    NLIST("fastsim.mc_pwr_out_frac", fastsim.mc_pwr_out_frac, fastsim.n_mc_pwr_out_frac, PT_FASTSIM_MC_POINTS, 1.0,
          "motor power fractions of mc_eff_map; -; 0 .02 .04 .06 .08 .1 .2 .4 .6 .8 1; increasing"),
    NUM("fastsim.ess_max_kw", fastsim.ess_max_w, 1000.0, "FASTSim battery power limit; kW; 0; >= 0"),
    NUM("fastsim.ess_max_kwh", fastsim.ess_energy_j, 3.6e6, "FASTSim battery energy; kWh; 0; >= 0"),
    NUM("fastsim.ess_round_trip_eff", fastsim.ess_round_trip_eff, 1.0, "battery round-trip efficiency; -; 0.97; 0 to 1"),
    NUM("fastsim.min_soc", fastsim.min_soc, 1.0, "lowest usable state of charge; -; 0; 0 to 1"),
    NUM("fastsim.max_soc", fastsim.max_soc, 1.0, "highest usable state of charge; -; 1; 0 to 1"),
    NUM("fastsim.ess_dischg_to_fc_max_eff_frac", fastsim.ess_dischg_to_fc_max_eff_frac, 1.0,
        "hybrid: share of the gap to best engine efficiency the battery discharges; -; 0; 0 to 1"),
    NUM("fastsim.ess_chg_to_fc_max_eff_frac", fastsim.ess_chg_to_fc_max_eff_frac, 1.0,
        "hybrid: share of the gap to best engine efficiency the battery charges; -; 0; 0 to 1"),
    NUM("fastsim.max_accel_buffer_mph", fastsim.max_accel_buffer_mph, 1.0,
        "hybrid: speed at which the acceleration buffer is zero (FASTSim mph, 2.2369 per m/s); mph; 0; >= 0"),
    NUM("fastsim.max_accel_buffer_frac_of_useable_soc", fastsim.max_accel_buffer_frac_of_useable_soc, 1.0,
        "hybrid: acceleration buffer as a share of the usable SOC window; -; 0; 0 to 1"),
    NUM("fastsim.frac_high_acc_buf", fastsim.frac_high_acc_buf, 1.0, "hybrid: SOC margin above min_soc to clear the engine-on flag; -; 0; 0 to 1"),
    NUM("fastsim.mph_fc_on", fastsim.mph_fc_on, 1.0, "hybrid: speed above which the engine runs (FASTSim mph); mph; 0; >= 0"),
    NUM("fastsim.demand_fc_on_kw", fastsim.kw_demand_fc_on_w, 1000.0, "hybrid: electric demand above which the engine runs; kW; 0; >= 0"),
    NUM("fastsim.ess_to_fuel_ok_error", fastsim.ess_to_fuel_ok_error, 1.0, "hybrid: charge-balance tolerance; -; 0.005; > 0"),
    NUM("fastsim.max_regen", fastsim.max_regen, 1.0, "highest share of braking energy regen recovers; -; 0.98; 0 to 1"),
    ENUM("fastsim.stop_start", fastsim.stop_start, "false|true", "stop/start (motor gives no traction); false, true; false"),
    ENUM("fastsim.force_aux_on_fc", fastsim.force_aux_on_fc, "false|true", "accessories always on the engine; false, true; false"),
    NUM("fastsim.alt_eff", fastsim.alt_eff, 1.0, "alternator efficiency (aux load carried by the engine); -; 1; 0 to 1"),
    NUM("fastsim.chg_eff", fastsim.chg_eff, 1.0, "charger efficiency, wall to battery; -; 0.86; 0 to 1"),
    NUM("fastsim.aux_kw", fastsim.aux_w, 1000.0, "constant accessory load; kW; 0; >= 0"),
    NUM("fastsim.drive_axle_weight_frac", fastsim.drive_axle_weight_frac, 1.0,
        "share of the weight on the driven axle (traction limit); -; 0.59; 0 to 1"),
    NUM("fastsim.veh_cg_m", fastsim.veh_cg_m, 1.0,
        "FASTSim centre-of-gravity height when not positive (traction limit only); m; 0 (use vehicle.cg_height_m); any"),
};

const int pt_vehicle_key_count = (int)(sizeof pt_vehicle_keys / sizeof pt_vehicle_keys[0]);

int pt_io_vehicle_key_count(void) { return pt_vehicle_key_count; }

int pt_io_vehicle_key(int index, pt_vehicle_key_info *out)
{
    if (index < 0 || index >= pt_vehicle_key_count || !out) return 0;
    const key_spec *k = &pt_vehicle_keys[index];
    out->path = k->path;
    out->doc = k->doc;
    out->choices = k->enum_names;
    out->required = k->required != 0;
    return 1;
}

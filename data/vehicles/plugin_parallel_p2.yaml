# Plug-in parallel P2 hybrid: the parallel P2 car with a larger Li-ion pack charged from the grid,
# driven electrically while the pack is above hybrid.controller.soc_on (charge-depleting), then as
# a charge-sustaining hybrid around soc_target (the book's plug-in variant, chapter 7).
# Sources (see data/components/README.md):
#  - engine, motor, gearbox, body: data/vehicles/parallel_p2.yaml (ADVISOR FC_SI63, MC_PM49;
#    FASTSim database row 1 body), with 200 kg more for the larger pack.
#  - battery: 2013 Nissan Leaf laminate cells (ORNL HPPC data, doi:10.5281/zenodo.2580327) as
#    96 in series, one string (about 11.5 kWh); the 150 A current limit and the 40 kW charge limit
#    are representative values, not measurements.
name: Plug-in parallel P2 hybrid
description: 63 kW engine, 49 kW P2 motor, five-speed gearbox, 96s1p Leaf cells (11.5 kWh), plug-in
environment: {air_density_kg_m3: 1.225, gravity_mps2: 9.81}
vehicle:
  mass_kg: 1570
  frontal_area_m2: 2.1
  drag_coefficient: 0.31
  rolling_resistance_coefficient: 0.011
  cg_height_m: 0.52
  wheelbase_m: 2.6
  cg_to_front_axle_m: 1.05
  drive: front
  tyre_road_friction: 0.9
tyres: {rolling_radius_m: 0.30, wheels_inertia_kgm2: 3.2}
engine:
  fuel: gasoline
  full_load_torque_file: ../components/engines/saturn_1l9_sohc_si_63kw_wot.csv
  fuel_map_file: ../components/engines/saturn_1l9_sohc_si_63kw.csv
  idle_speed_rpm: 800
  max_speed_rpm: 5500
  inertia_kgm2: 0.15
  accessory_power_w: 300
transmission:
  type: manual
  gear_ratios: [3.5, 2.1, 1.4, 1.0, 0.8]
  final_drive_ratio: 4.1
  efficiency: 0.95
  gearbox_inertia_kgm2: 0.02
  clutch_inertia_kgm2: 0.02
driveline:
  axle_inertia_kgm2: 0.2
motor:
  map_file: ../components/motors/honda_evplus_pm49.csv
  envelope_file: ../components/motors/honda_evplus_pm49_envelope.csv
  max_power_w: 49000
  max_torque_nm: 274
  max_speed_rpm: 8500
  inertia_kgm2: 0.05
battery:
  file: ../components/batteries/nissan_leaf_2013_cell_33ah.csv
  modules_series: 96
  strings_parallel: 1
  soc_initial: 0.9
  soc_min: 0.15
  soc_max: 0.9
  max_current_a: 150
  max_charge_power_w: 40000
  charger_efficiency: 0.9
hybrid:
  architecture: parallel
  motor_position: p2
  motor_ratio: 1
  controller:
    soc_on: 0.25
    soc_target: 0.25
    electric_launch_speed_kmh: 130
    electric_power_kw: 45

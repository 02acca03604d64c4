# Parallel P2 hybrid compact car: a downsized engine, a motor between the disconnect clutch and
# the five-speed gearbox, a NiMH pack (the book's parallel architecture, chapter 7).
# Sources (see data/components/README.md):
#  - engine: Saturn 1.9 L SOHC I4, 63 kW, the no-enrichment map ADVISOR provides for hybrids
#    (data/components/engines/saturn_1l9_sohc_si_63kw*.csv, NREL ADVISOR FC_SI63).
#  - motor: Honda 49 kW permanent-magnet motor + controller of the EV Plus, efficiency map and
#    envelope from ADVISOR (data/components/motors/honda_evplus_pm49*.csv, MC_PM49); on the
#    gearbox input shaft at the shaft's speed (motor_ratio 1); rotor inertia 0.05 kg m^2 is a
#    representative value for a machine of this size.
#  - battery: 40 Ovonic 28 Ah NiMH HEV modules in series (240 V nominal, about 6.7 kWh), ADVISOR data
#    (data/components/batteries/ovonic_nimh_28ah_hev_module.csv, ESS_NIMH28_OVONIC); the power
#    limits of 30 kW are representative values, not measurements.
#  - body and gearbox: the compact gasoline car of data/vehicles/compact_gasoline.yaml (FASTSim
#    database row 1) with 120 kg more for the motor and the pack.
name: Parallel P2 hybrid compact car
description: 63 kW engine, 49 kW P2 motor, five-speed gearbox, 40 x 28 Ah NiMH modules
environment: {air_density_kg_m3: 1.225, gravity_mps2: 9.81}
vehicle:
  mass_kg: 1370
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
  file: ../components/batteries/ovonic_nimh_28ah_hev_module.csv
  modules_series: 40
  strings_parallel: 1
  soc_initial: 0.6
  soc_min: 0.4
  soc_max: 0.8
  max_discharge_power_w: 30000
  max_charge_power_w: 30000
hybrid:
  architecture: parallel
  motor_position: p2
  motor_ratio: 1
  controller:
    electric_launch_speed_kmh: 20

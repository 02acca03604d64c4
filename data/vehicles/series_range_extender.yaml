# Series hybrid (range extender): the compact battery-electric car with an engine-generator set
# (the book's series architecture, chapter 7).
# Sources (see data/components/README.md):
#  - traction motor, body, reduction: data/vehicles/bev_compact.yaml (UQM PowerPhase 100, ADVISOR
#    MC_PM100_UQM; FASTSim database row 19 body), with 150 kg more for the generator set.
#  - engine: 1991 Geo Metro 1.0 L I3, 41 kW, ADVISOR data (data/components/engines/geo_metro_1l0_si_41kw*.csv,
#    FC_SI41); the source warns its map was measured on irregular transient data.
#  - generator: the Honda EV Plus 49 kW PM machine + controller run as a generator, ADVISOR data
#    (data/components/motors/honda_evplus_pm49*.csv, MC_PM49), on the crankshaft (gear ratio 1).
#  - battery: 2013 Nissan Leaf laminate cells (ORNL HPPC data, doi:10.5281/zenodo.2580327) as
#    96 in series, one string (about 11.5 kWh, half the Leaf's pack); the current limit of 150 A
#    and the 40 kW charge limit are representative values, not measurements.
name: Series hybrid range extender
description: 100 kW traction motor, 41 kW engine + 49 kW generator, 96s1p Leaf cells (11.5 kWh)
environment: {air_density_kg_m3: 1.225, gravity_mps2: 9.81}
vehicle:
  mass_kg: 1650
  frontal_area_m2: 2.755
  drag_coefficient: 0.315
  rolling_resistance_coefficient: 0.008
  cg_height_m: 0.53
  wheelbase_m: 2.6
  drive: front
  tyre_road_friction: 0.9
tyres: {rolling_radius_m: 0.336, wheels_inertia_kgm2: 3.26}
engine:
  fuel: gasoline
  full_load_torque_file: ../components/engines/geo_metro_1l0_si_41kw_wot.csv
  fuel_map_file: ../components/engines/geo_metro_1l0_si_41kw.csv
  idle_speed_rpm: 1000
  max_speed_rpm: 5700
  inertia_kgm2: 0.1
transmission:
  final_drive_ratio: 3.9
  efficiency: 0.97
driveline:
  axle_inertia_kgm2: 0.1
motor:
  max_power_w: 100000
  max_torque_nm: 550
  max_speed_rpm: 4400
  map_file: ../components/motors/uqm_powerphase100_pm.csv
  envelope_file: ../components/motors/uqm_powerphase100_pm_envelope.csv
  inertia_kgm2: 0.06
battery:
  file: ../components/batteries/nissan_leaf_2013_cell_33ah.csv
  modules_series: 96
  strings_parallel: 1
  soc_initial: 0.55
  soc_min: 0.2
  soc_max: 0.9
  max_current_a: 150
  max_charge_power_w: 40000
hybrid:
  architecture: series
  generator:
    max_power_w: 49000
    max_torque_nm: 274
    max_speed_rpm: 8500
    map_file: ../components/motors/honda_evplus_pm49.csv
    envelope_file: ../components/motors/honda_evplus_pm49_envelope.csv
  controller:
    soc_on: 0.5
    soc_off: 0.6
    soc_target: 0.55

name: Bad-input driveline vehicle without a drive-shaft stiffness
vehicle:
  mass_kg: 1250
  frontal_area_m2: 2.1
  drag_coefficient: 0.31
  rolling_resistance_coefficient: 0.011
tyres: {rolling_radius_m: 0.30, wheels_inertia_kgm2: 3.2}
engine:
  full_load_torque: {speed_rpm: [1000, 3000, 6000], torque_nm: [120, 160, 130]}
  inertia_kgm2: 0.15
transmission:
  gear_ratios: [3.5, 2.1, 1.4, 1.0, 0.8]
  final_drive_ratio: 4.1
  gearbox_inertia_kgm2: 0.02
  clutch_inertia_kgm2: 0.02
driveline:
  clutch_stiffness_nm_per_rad: 800
  clutch_damping_nms_per_rad: 5

name: Bad-input battery-electric vehicle
vehicle:
  mass_kg: 1600
  frontal_area_m2: 2.7
  drag_coefficient: 0.31
  rolling_resistance_coefficient: 0.008
tyres: {rolling_radius_m: 0.33}
transmission:
  final_drive_ratio: 3.9
  efficiency: 0.97
motor: {max_power_w: 100000, max_torque_nm: 550, max_speed_rpm: 4400}
battery:
  file: maps/battery_zero_ocv.csv
  modules_series: 96
hybrid: {architecture: bev}

# A small full-factorial sweep of the compact gasoline car: mass, drag and final drive, with
# the fuel over UDDS and the 0-100 km/h time, top speed and gradeability (docs/sweeps.md).
description: compact car, mass x drag x final drive
vehicle: ../../data/vehicles/compact_gasoline.yaml
parameters:
  vehicle.mass_kg: [1150, 1250, 1350]
  vehicle.drag_coefficient: {from: 0.28, to: 0.34, steps: 3}
  transmission.final_drive_ratio: {from: 3.3, to: 4.5, step: 0.3}
design: full_factorial
analyses:
  - cycle: udds
  - type: perf
outputs: [fuel_l_per_100km, co2_g_per_km, trace_miss_steps, t_0_100_kmh_s, v_max_kmh, gradeability_pct]
chunk: 8

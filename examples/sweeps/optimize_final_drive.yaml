# The final drive of least UDDS fuel whose 0-100 km/h time stays within 11 s: a lower final
# drive saves fuel and costs acceleration, so the time constraint binds (docs/sweeps.md).
description: compact car, final drive for fuel under a 0-100 km/h limit
vehicle: ../../data/vehicles/compact_gasoline.yaml
parameters:
  transmission.final_drive_ratio: {from: 2.8, to: 4.8}
analyses:
  - cycle: udds
  - type: perf
outputs: [fuel_l_per_100km, t_0_100_kmh_s]
optimize:
  objective: fuel_l_per_100km
  constraints:
    - {output: t_0_100_kmh_s, max: 11.0}

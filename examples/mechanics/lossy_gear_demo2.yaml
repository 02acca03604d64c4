# LossyGearDemo2: LossyGearDemo1 with bearing friction on the input shaft; gear and bearing
# stick and roll together.
name: LossyGearDemo2
description: "Lossy gear combined with bearing friction on the input shaft"
simulation:
  t_end_s: 0.5
  dt_out_s: 0.0005
signals:
  drive: {type: sine, amplitude: 10, freq_hz: 1}
  load: {type: ramp, offset: -10, height: 5, duration_s: 2}
elements:
  torque1: {type: torque_source, input: drive}
  bearingFriction: {type: bearing_friction, tau_table_nm: [[0, 0.5], [1, 1]], peak: 1}
  Inertia1: {type: inertia, inertia_kgm2: 1}
  gear: {type: lossy_gear, ratio: 2, eta1: 0.5, eta2: 0.5, tau_bf1_nm: 0, tau_bf2_nm: 0}
  Inertia2: {type: inertia, inertia_kgm2: 1.5}
  torque2: {type: torque_source, input: load}
connections:
  - [torque1.flange, bearingFriction.flange_a]
  - [bearingFriction.flange_b, Inertia1.flange_a]
  - [Inertia1.flange_b, gear.flange_a]
  - [gear.flange_b, Inertia2.flange_a]
  - [Inertia2.flange_b, torque2.flange]
initial:
  Inertia2.phi: 0
  Inertia2.w: 0
outputs: [Inertia2.phi, Inertia2.w,
          bearingFriction.mode, bearingFriction.startBackward, bearingFriction.startForward,
          gear.mode]

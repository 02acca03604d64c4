# LossyGearDemo1: a lossy gear (efficiency 0.5 both ways) between two driven inertias; the gear
# rolls backward, sticks and rolls forward as the torques change.
name: LossyGearDemo1
description: "Lossy gear with direction-dependent efficiency: rolling and stuck phases"
simulation:
  t_end_s: 0.5
  dt_out_s: 0.0005
signals:
  drive: {type: sine, amplitude: 10, freq_hz: 1}
  load: {type: ramp, offset: -10, height: 5, duration_s: 2}
elements:
  torque1: {type: torque_source, input: drive}
  Inertia1: {type: inertia, inertia_kgm2: 1}
  gear: {type: lossy_gear, ratio: 2, eta1: 0.5, eta2: 0.5, tau_bf1_nm: 0, tau_bf2_nm: 0}
  Inertia2: {type: inertia, inertia_kgm2: 1.5}
  torque2: {type: torque_source, input: load}
connections:
  - [torque1.flange, Inertia1.flange_a]
  - [Inertia1.flange_b, gear.flange_a]
  - [gear.flange_b, Inertia2.flange_a]
  - [Inertia2.flange_b, torque2.flange]
initial:
  Inertia2.phi: 0
  Inertia2.w: 0
outputs: [Inertia2.phi, Inertia2.w, gear.mode]

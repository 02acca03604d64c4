# First: a motor drives a load through an ideal gear (ratio 10) and a stiff shaft; the gear
# bearing is damped against ground. Linear, no events.
name: First
description: "Motor inertia, ideal gear, spring shaft and load inertia with bearing damping"
simulation:
  t_end_s: 1
  dt_out_s: 0.0005
signals:
  drive: {type: sine, amplitude: 10, freq_hz: 5}
elements:
  torque: {type: torque_source, input: drive}
  inertia1: {type: inertia, inertia_kgm2: 0.1}
  idealGear: {type: ideal_gear, ratio: 10}
  inertia2: {type: inertia, inertia_kgm2: 2}
  spring: {type: spring, stiffness_nm_per_rad: 1e4}
  inertia3: {type: inertia, inertia_kgm2: 2}
  damper: {type: damper, damping_nms_per_rad: 10}
  fixed: {type: fixed}
connections:
  - [torque.flange, inertia1.flange_a]
  - [inertia1.flange_b, idealGear.flange_a]
  - [idealGear.flange_b, inertia2.flange_a]
  - [inertia2.flange_b, spring.flange_a]
  - [spring.flange_b, inertia3.flange_a]
  - [inertia2.flange_b, damper.flange_a]
  - [damper.flange_b, fixed.flange]
initial:
  inertia2.phi: 0
  inertia2.w: 0
  inertia3.phi: 0
  inertia3.w: 0
outputs: [damper.phi_rel, damper.w_rel, inertia3.phi, inertia3.w]

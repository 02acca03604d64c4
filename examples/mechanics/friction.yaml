# Friction: a sine-driven inertia drags two more through a slipping clutch and a spring-damper;
# at 0.5 s the drive stops and a brake on the last inertia engages. Clutch and brake stick and slip.
name: Friction
description: "Clutch and brake stick-slip in a chain with a spring-damper"
simulation:
  t_end_s: 3
  dt_out_s: 0.0005
signals:
  wave: {type: sine, amplitude: 200, freq_hz: 15.915494309189533}   # 200 sin(100 t)
  gate: {type: step, offset: 1, height: -1, start_s: 0.5}            # 1 before 0.5 s, 0 after
  drive: {type: product, terms: [wave, gate]}
  brake_u: {type: step, height: 1, start_s: 0.5}
elements:
  torque: {type: torque_source, input: drive}
  inertia3: {type: inertia, inertia_kgm2: 1}
  clutch: {type: clutch, mu: 0.5, peak: 1, cgeo_m: 1, fn_max_n: 160, input: 1}
  inertia2: {type: inertia, inertia_kgm2: 0.05}
  spring: {type: spring_damper, stiffness_nm_per_rad: 160, damping_nms_per_rad: 1}
  brake: {type: brake, mu: 0.5, peak: 1, cgeo_m: 1, fn_max_n: 1600, input: brake_u}
  inertia1: {type: inertia, inertia_kgm2: 1}
connections:
  - [torque.flange, inertia3.flange_a]
  - [inertia3.flange_b, clutch.flange_a]
  - [clutch.flange_b, inertia2.flange_a]
  - [inertia2.flange_b, spring.flange_a]
  - [spring.flange_b, brake.flange_a]
  - [brake.flange_b, inertia1.flange_a]
initial:
  inertia3.phi: 0
  inertia3.w: 100
  inertia2.phi: 0
  inertia2.w: 90
  inertia1.phi: 0
  inertia1.w: 90
outputs: [clutch.phi_rel, clutch.w_rel, inertia3.phi, inertia3.w, spring.phi_rel, spring.w_rel,
          brake.mode, brake.startBackward, brake.startForward,
          clutch.mode, clutch.startBackward, clutch.startForward]

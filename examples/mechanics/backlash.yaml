# Backlash: two pendula released at 90 degrees (no gravity), one on a spring-damper, one on an
# elasto-backlash with a pi/4 dead zone whose damping never pulls.
name: Backlash
description: "Spring-damper pendulum beside an elasto-backlash pendulum"
simulation:
  t_end_s: 1
  dt_out_s: 0.0005
elements:
  fixed: {type: fixed}
  springDamper: {type: spring_damper, stiffness_nm_per_rad: 2e4, damping_nms_per_rad: 50}
  inertia1: {type: inertia, inertia_kgm2: 5}
  elastoBacklash: {type: elasto_backlash, stiffness_nm_per_rad: 2e4, damping_nms_per_rad: 50,
                   backlash_rad: 0.7853981633974483}
  inertia2: {type: inertia, inertia_kgm2: 5}
connections:
  - [fixed.flange, springDamper.flange_a]
  - [springDamper.flange_b, inertia1.flange_a]
  - [fixed.flange, elastoBacklash.flange_a]
  - [elastoBacklash.flange_b, inertia2.flange_a]
initial:
  inertia1.phi: 1.5707963267948966
  inertia1.w: 0
  inertia2.phi: 1.5707963267948966
  inertia2.w: 0
outputs: [springDamper.phi_rel, springDamper.w_rel, elastoBacklash.phi_rel, elastoBacklash.w_rel]

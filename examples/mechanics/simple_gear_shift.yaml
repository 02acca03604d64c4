# SimpleGearShift: an engine drives a load through a planetary set whose ring is first held by a
# brake (reduction 2.5) and then locked to the sun by a clutch (direct drive): a power shift.
name: SimpleGearShift
description: "Planetary power shift: brake on the ring released while a clutch locks sun and ring"
simulation:
  t_end_s: 5
  dt_out_s: 0.005
signals:
  engine_torque: {type: step, height: 20, start_s: 0.5}
  u: {type: ramp, height: 1, duration_s: 0.1, start_s: 2.0}
  brake_u: {type: ramp, offset: 1, height: -1, duration_s: 0.1, start_s: 2.0}   # 1 - u
elements:
  engineTorque: {type: torque_source, input: engine_torque}
  engine: {type: inertia, inertia_kgm2: 1}
  planetary: {type: planetary, ring_teeth: 75, sun_teeth: 50}
  load: {type: inertia, inertia_kgm2: 10}
  loadTorque: {type: quadratic_load, tau_nominal_nm: -20, w_nominal_radps: 10.471975511966, odd: false}
  clutch: {type: clutch, mu: 0.5, peak: 1, cgeo_m: 2, fn_max_n: 100, input: u}
  brake: {type: brake, mu: 0.5, peak: 1, cgeo_m: 2, fn_max_n: 100, input: brake_u}
connections:
  - [engineTorque.flange, engine.flange_a]
  - [engine.flange_b, planetary.sun]
  - [planetary.carrier, load.flange_a]
  - [load.flange_b, loadTorque.flange]
  - [engine.flange_b, clutch.flange_a]
  - [clutch.flange_b, brake.flange_a]
  - [brake.flange_b, planetary.ring]
initial:
  load.phi: 0
  load.w: 0
  clutch.phi_rel: 0
  clutch.w_rel: 0
outputs: [clutch.phi_rel, clutch.w_rel, engine.phi, engine.w, load.phi, load.w,
          brake.mode, brake.startBackward, brake.startForward,
          clutch.mode, clutch.startBackward, clutch.startForward]

name: clutches
description: four inertias coupled by three clutches
simulation:
  t_end_s: 1.5
  dt_out_s: 0.01
signals:
  drive: {type: sine, amplitude: 10, freq_hz: 5}
  u1: {type: sine, amplitude: 1, freq_hz: 0.2, phase_rad: 1.5707963267948966}
  u2: {type: step, height: 1, start_s: 0.4}
  u3: {type: step, height: 1, start_s: 0.9}
elements:
  torque: {type: torque_source, input: drive}
  J1: {type: inertia, inertia_kgm2: 1}
  clutch1: {type: clutch, mu: 0.5, peak: 1.1, cgeo_m: 1, fn_max_n: 20, input: u1}
  J2: {type: inertia, inertia_kgm2: 1}
  clutch2: {type: clutch, mu: 0.5, peak: 1.1, cgeo_m: 1, fn_max_n: 20, input: u2}
  J3: {type: inertia, inertia_kgm2: 1}
  clutch3: {type: clutch, mu_table: [[0, 0.5], [100, 0.5]], peak: 1.1, cgeo_m: 1, fn_max_n: 20, input: u3}
  J4: {type: inertia, inertia_kgm2: 1}
connections:
  - [torque.flange, J1.flange_a]
  - [J1.flange_b, clutch1.flange_a]
  - [clutch1.flange_b, J2.flange_a]
  - [J2.flange_b, clutch2.flange_a]
  - [clutch2.flange_b, J3.flange_a]
  - [J3.flange_b, clutch3.flange_a]
  - [clutch3.flange_b, J4.flange_a]
initial:
  J1.w: 10
outputs: [J1.phi, J1.w, clutch1.w_rel, clutch2.w_rel, clutch3.w_rel, clutch1.mode, clutch2.mode, clutch3.mode]

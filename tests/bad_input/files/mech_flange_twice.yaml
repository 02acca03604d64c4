name: two inertias and a clutch
simulation: {t_end_s: 0.1}
signals:
  u: {type: step, height: 1, start_s: 0.05}
elements:
  J1: {type: inertia, inertia_kgm2: 1}
  clutch1: {type: clutch, mu: 0.5, fn_max_n: 20, input: u}
  J2: {type: inertia, inertia_kgm2: 2}
connections:
  - [J1.flange_b, clutch1.flange_a]
  - [clutch1.flange_b, J2.flange_a]
  - [J2.flange_a, clutch1.flange_b]
initial:
  J1.w: 10
outputs: [J1.w, J2.w, clutch1.mode]

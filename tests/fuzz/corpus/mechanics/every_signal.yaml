simulation: {t_end_s: 2, dt_out_s: 0.01, rel_tol: 1e-6, abs_tol: 1e-8, method: dp5}
signals:
  c: {type: constant, value: 3}
  st: {type: step, height: 1, start_s: 0.4, offset: -1}
  ra: {type: ramp, height: 1, duration_s: 0.1, start_s: 1.0}
  si: {type: sine, amplitude: 1, freq_hz: 0.2, phase_rad: 1.5707963267948966}
  pl: {type: pulse, amplitude: 1, width_pct: 50, period_s: 1.3, start_s: 0.3}
  tb: {type: table, points: [[0, 0], [1, 2], [2, 2]], extrapolation: periodic}
  su: {type: sum, terms: [c, st, ra]}
  pr: {type: product, terms: [si, pl, tb], offset: 0.5}
elements:
  src: {type: torque_source, input: su}
  J: {type: inertia, inertia_kgm2: 0.5}
  brake: {type: brake, fn_max_n: 100, mu_table: [[0, 0.5], [10, 0.4]], peak: 1.2, input: pr}
  bf: {type: bearing_friction, tau_table_nm: [[0, 0.5], [1, 1]]}
  gear: {type: lossy_gear, ratio: 2, eta1: 0.9, eta2: 0.8, tau_bf1_nm: 0.1, tau_bf2_nm: 0.1}
  J2: {type: inertia, inertia_kgm2: 1}
  sd: {type: spring_damper, stiffness_nm_per_rad: 100, damping_nms_per_rad: 1}
  eb: {type: elasto_backlash, stiffness_nm_per_rad: 1000, damping_nms_per_rad: 1, backlash_rad: 0.01}
  J3: {type: inertia, inertia_kgm2: 1}
  load: {type: quadratic_load, tau_nominal_nm: -1, w_nominal_radps: 10, odd: true}
  wheel: {type: rolling_wheel, radius_m: 0.3}
  car: {type: mass, mass_kg: 100, s_min_m: -10, s_max_m: 10}
  fr: {type: friction, f_coulomb_n: 5, f_stribeck_n: 2, fexp_s_per_m: 1, f_prop_ns_per_m: 0.1}
  pg: {type: planetary, ring_teeth: 100, sun_teeth: 50}
  ground: {type: fixed}
connections:
  - [src.flange, J.flange_a]
  - [J.flange_b, brake.flange_a]
  - [brake.flange_b, bf.flange_a]
  - [bf.flange_b, gear.flange_a]
  - [gear.flange_b, J2.flange_a]
  - [J2.flange_b, sd.flange_a]
  - [sd.flange_b, eb.flange_a]
  - [eb.flange_b, J3.flange_a]
  - [J3.flange_b, load.flange]
  - [load.support, wheel.flange_r]
  - [wheel.flange_t, car.flange_a]
  - [car.flange_b, fr.flange_a]
  - [pg.sun, ground.flange]
initial: {J.w: 1, sd.phi_rel: 0.1, car.v: 1}

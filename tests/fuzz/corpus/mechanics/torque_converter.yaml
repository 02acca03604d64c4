name: converter stall to coupling
simulation: {t_end_s: 2, dt_out_s: 0.01}
signals:
  throttle: {type: ramp, height: 1, duration_s: 0.5}
elements:
  engine_torque: {type: torque_source, input: throttle, speed_table: [[0, 150], [600, 150]]}
  engine: {type: inertia, inertia_kgm2: 0.2}
  converter: {type: torque_converter, characteristic: [[0, 15.1, 2], [0.5, 17.1, 1.43], [0.9, 23.8, 1], [1, 31.9, 1]]}
  turbine: {type: inertia, inertia_kgm2: 0.05}
  lockup: {type: clutch, fn_max_n: 400, mu: 1, input: 0}
  load: {type: quadratic_load, tau_nominal_nm: -100, w_nominal_radps: 300}
connections:
  - [engine_torque.flange, engine.flange_a]
  - [engine.flange_b, converter.flange_a]
  - [converter.flange_b, turbine.flange_a]
  - [engine.flange_b, lockup.flange_a]
  - [lockup.flange_b, turbine.flange_a]
  - [turbine.flange_b, load.flange]
initial: {engine.w: 80}
outputs: [engine.w, turbine.w, converter.tau, converter.w_rel]

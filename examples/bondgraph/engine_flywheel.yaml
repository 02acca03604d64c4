# A four-cylinder engine's crankshaft and flywheel (book chapter 2, the flywheel sizing; MODELS
# 6.1): the gas torque of a four-stroke four-cylinder pulses twice per revolution, here at
# 3000 rpm a mean of 80 N m plus a 100 N m sine at 100 Hz. It drives the crank's own inertia,
# joined by the crankshaft's torsional compliance to the flywheel, which a load at the clutch
# resists (a damper about the running speed: the load's slope dT/dw). Linear: the mean torque
# raises the speed by 80 / (b_f + b_l) = 154 rad/s with the time constant J / b = 0.32 s (the
# real mode); the firing pulsation leaves a ripple of about A / (J_total w) = 100 / (0.165 x 628)
# = 0.97 rad/s on the flywheel (the crankshaft mode at 431 Hz lies far above the firing
# frequency, so crank and flywheel turn nearly together).
name: engine with a flywheel
elements:
  Tg:  {type: Se, input: gas_torque, signal: {type: sine, amplitude: 100.0, freq_hz: 100.0, offset: 80.0}}
  Jc:  {type: I, inertia: 0.015}                   # crank, pistons and rods, kg m^2
  kcs: {type: C, stiffness: 1.0e5}                 # crankshaft, N m/rad
  ccs: {type: R, resistance: 2.0}                  # N m s/rad
  Jf:  {type: I, inertia: 0.15}                    # flywheel, kg m^2
  bf:  {type: R, resistance: 0.02}                 # friction, N m s/rad
  bl:  {type: R, resistance: 0.5}                  # the load's slope at the clutch, N m s/rad
  wc:  {type: "1"}
  tcs: {type: "0"}                                 # the crankshaft torque
  dw:  {type: "1"}
  wf:  {type: "1"}
bonds:
  - [Tg, wc]
  - [wc, Jc]
  - [wc, tcs]
  - [tcs, dw]
  - [dw, kcs]
  - [dw, ccs]
  - [tcs, wf]
  - [wf, Jf]
  - [wf, bf]
  - [wf, bl]
outputs: [Jf.f, Jc.f, kcs.e]
simulation: {t_end_s: 1.0, dt_out_s: 0.0002}

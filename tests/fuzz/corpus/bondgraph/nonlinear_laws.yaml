# A mass on a hardening spring with Coulomb friction and quadratic air drag, shaken by a sine
# force: every nonlinear law of the engine in one graph. The Coulomb law is regularised over
# v_reg = 0.05 m/s (e = F_c tanh(f / v_reg) + b f); the spring is e = k q + k3 q^3.
name: friction oscillator
elements:
  F:  {type: Se, input: force, signal: {type: sine, amplitude: 30.0, freq_hz: 1.5}}
  m:  {type: I, inertia: 2.0, initial: 0.4}
  k:  {type: C, law: cubic, stiffness: 400.0, cubic: 2.0e5, initial: 0.02}
  fr: {type: R, law: coulomb, friction: 3.0, v_reg: 0.05, resistance: 0.5}
  dr: {type: R, law: quadratic, coefficient: 4.0}
  j1: {type: "1"}
bonds:
  - [F, j1]
  - [j1, m]
  - [j1, k]
  - [j1, fr]
  - [j1, dr]
outputs: [m.f, k.e, fr.e]
simulation: {t_end_s: 4.0, dt_out_s: 0.01}

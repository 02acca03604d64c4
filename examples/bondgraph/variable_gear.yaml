# A motor driving a load through a gear whose ratio changes (a continuously variable
# transmission): a modulated transformer (MTF) whose modulus ramps from 2 to 0.5 over 2 s. The
# linear analyses use the modulus at t = 0.
name: variable gear
elements:
  T:    {type: Se, input: torque, value: 20.0}
  Jm:   {type: I, inertia: 0.05}
  bm:   {type: R, resistance: 0.01}
  wm:   {type: "1"}
  cvt:  {type: MTF, modulus: {type: ramp, offset: 2.0, height: -1.5, start_s: 1.0, duration_s: 2.0}}
  k:    {type: C, stiffness: 500.0}
  sh:   {type: "0"}
  wl:   {type: "1"}
  Jl:   {type: I, inertia: 1.5}
  bl:   {type: R, law: quadratic, coefficient: 0.02}
bonds:
  - [T, wm]
  - [wm, Jm]
  - [wm, bm]
  - [wm, cvt]
  - [cvt, sh]
  - [sh, k]
  - [sh, wl]
  - [wl, Jl]
  - [wl, bl]
outputs: [Jm.f, Jl.f, k.e]
simulation: {t_end_s: 5.0, dt_out_s: 0.01}

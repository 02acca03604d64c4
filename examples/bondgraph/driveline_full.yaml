# The compact car's full driveline (`ptsim driveline --model full`, first gear, 20 km/h): engine |
# clutch damper | gearbox | overall ratio | drive shaft | wheels and body. Five states; the
# shuffle at 3.15 Hz and the clutch damper's mode at 25.9 Hz.
name: full driveline (compact car, first gear)
elements:
  Te:     {type: Se, input: engine_torque, value: 50.0}   # N m
  Je:     {type: I, inertia: 0.15}                        # engine, kg m^2
  kc:     {type: C, stiffness: 800.0}                     # clutch damper, N m/rad
  cc:     {type: R, resistance: 5.0}                      # N m s/rad
  Jg:     {type: I, inertia: 0.04}                        # clutch disc and gearbox, kg m^2
  gear:   {type: TF, modulus: 0.069686411149825784}        # 1 / n
  ks:     {type: C, stiffness: 12000.0}                   # drive shafts, N m/rad
  cs:     {type: R, resistance: 20.0}                     # N m s/rad
  wheel:  {type: TF, modulus: 0.3}                        # the rolling radius, m
  m:      {type: I, inertia: 1287.7777777777778}          # body, wheels and axles at the body, kg
  road:   {type: R, resistance: 4.430416666666668}        # N s/m
  we:     {type: "1"}
  tc:     {type: "0"}
  dwc:    {type: "1"}
  wg:     {type: "1"}
  ts:     {type: "0"}
  dws:    {type: "1"}
  v:      {type: "1"}
bonds:
  - [Te, we]
  - [we, Je]
  - [we, tc]
  - [tc, dwc]
  - [dwc, kc]
  - [dwc, cc]
  - [tc, wg]
  - [wg, Jg]
  - [wg, gear]
  - [gear, ts]
  - [ts, dws]
  - [dws, ks]
  - [dws, cs]
  - [ts, wheel]
  - [wheel, v]
  - [v, m]
  - [v, road]
outputs: [ks.e, kc.e, Je.f, m.f]
simulation: {t_end_s: 2.0, dt_out_s: 0.001}

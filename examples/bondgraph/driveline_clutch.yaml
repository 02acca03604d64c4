# The compact car's driveline with the clutch torsional damper (`ptsim driveline --model clutch`,
# first gear, 20 km/h): the engine against everything behind the clutch (gearbox, wheels and the
# body, lumped at the body) through the damper's spring and damping. The clutch mode near 13 Hz.
name: driveline with the clutch damper (compact car, first gear)
elements:
  Te:     {type: Se, input: engine_torque, value: 50.0}   # N m
  Je:     {type: I, inertia: 0.15}                        # engine, kg m^2
  kc:     {type: C, stiffness: 800.0}                     # clutch damper, N m/rad
  cc:     {type: R, resistance: 5.0}                      # N m s/rad
  gear:   {type: TF, modulus: 0.020905923344947737}        # r / n
  m:      {type: I, inertia: 1379.298888888889}           # gearbox, wheels and body at the body, kg
  road:   {type: R, resistance: 4.430416666666668}        # N s/m
  we:     {type: "1"}
  tc:     {type: "0"}                                     # the clutch torque
  dwc:    {type: "1"}                                     # its twist rate
  v:      {type: "1"}
bonds:
  - [Te, we]
  - [we, Je]
  - [we, tc]
  - [tc, dwc]
  - [dwc, kc]
  - [dwc, cc]
  - [tc, gear]
  - [gear, v]
  - [v, m]
  - [v, road]
outputs: [kc.e, Je.f, m.f]
simulation: {t_end_s: 2.0, dt_out_s: 0.001}

# The compact car's driveline with the drive-shaft compliance (`ptsim driveline --model shaft`,
# first gear, 20 km/h): engine and gearbox (0.19 kg m^2) through the overall ratio (the TF's
# modulus 1 / n: w_wheel = w_e / n) onto the shafts at the wheels, then the body (the TF's
# modulus r: v = r w_wheel) with the wheels lumped into it. The shuffle mode at 3.2 Hz.
name: driveline with the drive shaft (compact car, first gear)
elements:
  Te:     {type: Se, input: engine_torque, value: 50.0}   # N m
  Jeg:    {type: I, inertia: 0.19}                        # engine and gearbox, kg m^2
  gear:   {type: TF, modulus: 0.069686411149825784}        # 1 / n = 1 / 14.35
  ks:     {type: C, stiffness: 12000.0}                   # drive shafts, N m/rad
  cs:     {type: R, resistance: 20.0}                     # N m s/rad
  wheel:  {type: TF, modulus: 0.3}                        # the rolling radius, m
  m:      {type: I, inertia: 1287.7777777777778}          # body, wheels and axles at the body, kg
  road:   {type: R, resistance: 4.430416666666668}        # N s/m
  we:     {type: "1"}
  ts:     {type: "0"}                                     # the shaft torque
  dws:    {type: "1"}                                     # its twist rate
  v:      {type: "1"}
bonds:
  - [Te, we]
  - [we, Jeg]
  - [we, gear]
  - [gear, ts]
  - [ts, dws]
  - [dws, ks]
  - [dws, cs]
  - [ts, wheel]
  - [wheel, v]
  - [v, m]
  - [v, road]
outputs: [ks.e, Jeg.f, m.f]
simulation: {t_end_s: 2.0, dt_out_s: 0.001}

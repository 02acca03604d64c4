# The rigid driveline of the compact car (data/vehicles/compact_gasoline.yaml) in first gear at
# 20 km/h, as `ptsim driveline --model rigid` builds it: one inertia, the vehicle's mass times the
# mass factor (engine, gearbox, wheels and axles reflected to the body), driven through the
# overall ratio n = 14.35 (the TF's modulus r / n: v = (r / n) w_e, T = (r / n) F) and resisted
# by the road load linearised at 20 km/h (dF/dv = 2 C v). One real mode, the road's time
# constant m gamma / R = 389 s (the unit and CLI tests compare the eigenvalues with the command).
name: rigid driveline (compact car, first gear)
elements:
  Te:   {type: Se, input: engine_torque, value: 50.0}     # N m, a deviation from the steady drive
  gear: {type: TF, modulus: 0.020905923344947737}          # r / n = 0.30 / 14.35
  m:    {type: I, inertia: 1722.5030555555554}            # m gamma, kg
  road: {type: R, resistance: 4.430416666666668}          # N s/m
  v:    {type: "1"}
bonds:
  - [Te, gear]
  - [gear, v]
  - [v, m]
  - [v, road]
outputs: [m.f, m.e]
simulation: {t_end_s: 2.0, dt_out_s: 0.001}

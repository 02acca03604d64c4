# OneWayClutch: a freewheel with a pulsed friction clutch in parallel between a sine-driven
# inertia and a free one; the freewheel drives forward, overruns, and the clutch drags.
name: OneWayClutch
description: "Freewheel in parallel with a pulsed clutch between two inertias"
simulation:
  t_end_s: 2
  dt_out_s: 0.0005
signals:
  drive: {type: sine, amplitude: 10, freq_hz: 3}
  u: {type: pulse, amplitude: 1, width_pct: 50, period_s: 1.3, start_s: 0.3}
elements:
  torque: {type: torque_source, input: drive}
  inertiaIn: {type: inertia, inertia_kgm2: 1}
  oneWayClutch: {type: one_way_clutch, mu: 0.5, peak: 25, cgeo_m: 1, fn_max_n: 3, input: u}
  inertiaOut: {type: inertia, inertia_kgm2: 1}
connections:
  - [torque.flange, inertiaIn.flange_a]
  - [inertiaIn.flange_b, oneWayClutch.flange_a]
  - [oneWayClutch.flange_b, inertiaOut.flange_a]
initial:
  inertiaIn.phi: 0
  inertiaIn.w: -0.5
  inertiaOut.phi: 0
  inertiaOut.w: 0
outputs: [inertiaIn.phi, inertiaIn.w, oneWayClutch.phi_rel, oneWayClutch.w_rel]

# An inertia driven at a prescribed speed (a flow source on its 1-junction): the source fixes the
# inertia's flow, so the inertia is in derivative causality and its effort would need the
# derivative of the input. It is not tied to another inertia, so the equivalent-inertia
# simplification does not apply: the causality is reported and there are no state equations.
name: flow-driven inertia
elements:
  V:  {type: Sf, input: speed, signal: {type: ramp, height: 10.0, duration_s: 1.0}}
  J:  {type: I, inertia: 0.5}
  b:  {type: R, resistance: 0.1}
  w:  {type: "1"}
bonds:
  - [V, w]
  - [w, J]
  - [w, b]

name: msd
elements:
  F:  {type: Se, input: force, value: 10}
  m:  {type: I, inertia: 2.0}
  k:  {type: C, compliance: 1e-3}
  b:  {type: R, law: colomb, friction: 2.0}
  j1: {type: "1"}
bonds:
  - [F, j1]
  - [j1, m]
  - [j1, k]
  - [j1, b]

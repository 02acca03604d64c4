elements:
  V: {type: Sf, signal: {type: table, points: [[0, 0], [1, 2], [2, 2]], extrapolation: hold}}
  k: {type: C, law: table, points: [[-1, -3], [0, 0], [1, 5]]}
  b: {type: R, law: table, points: [[-1, -1], [1, 1]]}
  j: {type: "0"}
bonds: [[V, j], [j, k], [j, b]]

loopdyn: 1
name: x
frames:
  - {id: 1, pred: 0, joint: revolute, active: true, var: q1}
bodies:
  - {frame: 1, name: b, mass: 1e308, com: [1e300, 0, 0]}

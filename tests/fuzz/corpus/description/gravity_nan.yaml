loopdyn: 1
name: x
gravity: [0, 0, .nan]
frames:
  - {id: 1, pred: 0, joint: revolute, active: true, var: q1}

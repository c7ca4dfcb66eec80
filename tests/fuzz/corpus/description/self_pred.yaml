loopdyn: 1
name: x
frames:
  - {id: 1, pred: 1, joint: revolute, active: true, var: q1}

loopdyn: 1
name: x
frames:
  - {id: 1, pred: 0, joint: revolute, active: true, var: q1}
  - {id: 2, pred: 1, joint: fixed, closes: 2}

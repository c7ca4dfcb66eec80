loopdyn: 1
name: x
frames:
  - {id: 1, pred: 0, joint: revolute, active: true, var: q1, a: atan2(0,0)}

loopdyn: 1
name: x
frames: &f
  - {id: 1, pred: 0, joint: revolute, active: true, var: q1}
bodies: *f

loopdyn: 1
name: "bom ä"
frames:
  - {id: 1, pred: 0, joint: revolute, active: true, var: q1, d: 1e-9}

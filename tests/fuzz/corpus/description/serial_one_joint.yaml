loopdyn: 1
name: one joint
gravity: [0, 0, -9.81]
frames:
  - {id: 1, pred: 0, joint: revolute, active: true, var: q1, a: 0.5}
bodies:
  - {frame: 1, name: link, mass: 2, com: [0.25, 0, 0], inertia_com: {xx: 0.01, yy: 0.05, zz: 0.05}}
reference: {q: [0]}
limits: {q1: [-3, 3]}

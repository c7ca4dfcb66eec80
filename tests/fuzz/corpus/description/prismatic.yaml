loopdyn: 1
name: slide and turn
gravity: [0, 0, -9.81]
constants: {L: 0.4, H: 2*L}
frames:
  - {id: 1, pred: 0, joint: prismatic, active: true, var: s, alpha: pi/2}
  - {id: 2, pred: 1, joint: revolute, active: true, var: q, alpha: -pi/2, d: H, offset: pi/4}
bodies:
  - {frame: 1, name: slider, mass: 10, com: [0, 0, 0]}
  - {frame: 2, name: arm, mass: 3, com: [0.2, 0, 0], inertia_com: {xx: 0.01, yy: 0.04, zz: 0.04}}
payload: {frame: 2, name: box, mass: 1, com: [0.4, 0, 0]}
reference: {q: [0.1, 0.2]}

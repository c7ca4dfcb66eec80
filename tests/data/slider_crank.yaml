# Offset slider-crank: active crank, PASSIVE prismatic slider (test model).
# A: ground pivot of the crank AB (frame 1, active angle phi), B: crank pin (frame 2 on the
# connecting rod BC, passive angle rho, offset pi as in seed Table 2.1), slider: frame 3 on the
# ground, prismatic along the horizontal line y = e (beta = alpha = pi/2 turn z3 into x0, a = e
# shifts the line along y0; passive slider position x), C: wrist pin (frame 4 on the slider,
# passive angle xi; alpha = -pi/2 turns its axis back normal to the plane). The virtual frame 5
# on the connecting rod at |BC| closes frame 4 (cut joint C).
# Loop A-B-C-slider: with phi known, C is the intersection of the circle about B (radius BC) with
# the slider line: circle-line elimination. BC = 0.7 > AB + e = 0.25, so the crank turns fully and
# the connecting rod never stands perpendicular to the line (no singular pose); the reference picks
# the slider to the right of A.
# Geometry: invented test values (not a real machine).
# Inertial data: EXAMPLE VALUES of a machine this size (not measured data).
loopdyn: 1
name: offset slider-crank
gravity: [0, -9.81, 0]          # the mechanism moves in the vertical x-y plane of frame 0
constants:
  AB: 0.2
  BC: 0.7
  e: 0.05
frames:
  - {id: 1, pred: 0, joint: revolute,  active: true,  var: phi}
  - {id: 2, pred: 1, joint: revolute,  active: false, var: rho, offset: pi, a: AB}
  - {id: 3, pred: 0, joint: prismatic, active: false, var: x, beta: pi/2, alpha: pi/2, a: e}
  - {id: 4, pred: 3, joint: revolute,  active: false, var: xi, alpha: -pi/2}
  - {id: 5, pred: 2, joint: fixed, a: BC, closes: 4}
bodies:
  - {frame: 1, name: crank AB, mass: 9, com: [0.09, 0.008, 0.015],
     inertia_com: {xx: 0.01, yy: 0.035, zz: 0.04, xy: 0.001, xz: -0.0008, yz: 0.0003}}
  - {frame: 2, name: connecting rod BC, mass: 12, com: [0.3, -0.01, 0.02],
     inertia_com: {xx: 0.015, yy: 0.5, zz: 0.505, xy: -0.003, xz: 0.002, yz: 0.0005}}
  - {frame: 3, name: slider, mass: 20, com: [0.012, -0.02, 0.01],
     inertia_com: {xx: 0.09, yy: 0.11, zz: 0.08, xy: 0.004, xz: -0.002, yz: 0.003}}
reference: {q: [1.5707963267948966], passive: {rho: 1.3548358281, x: 0.6837397166, xi: -1.7867568255}}
limits: {phi: [-3.14159, 3.14159]}

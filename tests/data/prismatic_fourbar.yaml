# Boom driven by a hydraulic cylinder: a four-bar with an ACTIVE prismatic joint (test model).
# A: ground pivot of the boom (frame 1, passive angle phi), D: ground pivot of the cylinder barrel
# (frame 2, passive angle eta; |AD| = 0.7 along x0), the piston rod slides out of the barrel along
# the cylinder axis (frame 3, active extension s, prismatic along z3 = x2: beta = alpha = pi/2
# turn z3 into the loop plane), C: rod end (frame 4, passive angle xi; alpha = -pi/2 turns its axis
# back normal to the plane). The virtual frame 5 on the boom at |AC| = 1.5 closes frame 4 (cut
# joint C). Cylinder length |DC| = L0 + s with the retracted length L0 = 1.0 (offset of frame 3).
# Loop A-D-C: one prismatic and three revolute joints, all in the vertical x-y plane of frame 0;
# with s known the rod end C is the intersection of the circles about A (radius AC) and D (radius
# L0 + s): circle-circle elimination. Over s in [0.1, 0.6] the boom angle phi runs from about 43 to
# 85 deg and the triangle A-D-C never degenerates (collinear at |DC| = 0.8 or 2.2).
# Geometry: invented test values (not a real machine).
# Inertial data: EXAMPLE VALUES of a machine this size (not measured data).
loopdyn: 1
name: boom with hydraulic cylinder
gravity: [0, -9.81, 0]          # the boom moves in the vertical x-y plane of frame 0
constants:
  AD: 0.7
  AC: 1.5
  L0: 1.0
frames:
  - {id: 1, pred: 0, joint: revolute,  active: false, var: phi}
  - {id: 2, pred: 0, joint: revolute,  active: false, var: eta, a: AD}
  - {id: 3, pred: 2, joint: prismatic, active: true,  var: s, offset: L0, beta: pi/2, alpha: pi/2}
  - {id: 4, pred: 3, joint: revolute,  active: false, var: xi, alpha: -pi/2}
  - {id: 5, pred: 1, joint: fixed, a: AC, closes: 4}
bodies:
  - {frame: 1, name: boom, mass: 140, com: [0.95, 0.06, 0.02],
     inertia_com: {xx: 1.1, yy: 42.5, zz: 42.0, xy: 0.6, xz: -0.2, yz: 0.05}}
  - {frame: 2, name: cylinder barrel, mass: 32, com: [0.48, 0.01, -0.015],
     inertia_com: {xx: 0.06, yy: 2.7, zz: 2.68, xy: 0.02, xz: -0.01, yz: 0.003}}
  - {frame: 3, name: piston rod, mass: 14, com: [0.005, -0.004, -0.45],
     inertia_com: {xx: 1.18, yy: 1.19, zz: 0.012, xy: 0.002, xz: -0.003, yz: 0.001}}
reference: {q: [0.3], passive: {phi: 1.0471975512, eta: 1.5323252994, xi: -2.0559240750}}
limits: {s: [0.1, 0.6]}

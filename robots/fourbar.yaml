# General four-bar linkage, seed section 2.5.2, Table 2.1 (Bild 2.6).
# A: ground pivot of the crank AB (active angle phi), D: ground pivot of the rocker DC,
# C: cut joint (frame 4 on the coupler BC, virtual frame 5 on the rocker DC).
# Lengths l1 = |AD| = 4.5, l2 = |AB| = 2, l3 = |BC| = 3, l4 = |DC| = 4 (Grashof: 2 + 4.5 < 3 + 4).
# Inertial data: EXAMPLE VALUES for steel links of that size (not measured data).
loopdyn: 1
name: general four-bar
gravity: [0, -9.81, 0]          # the linkage moves in the vertical x-y plane of frame 0
constants:
  AB: 2
  AD: 4.5
  BC: 3
  DC: 4
frames:
  - {id: 1, pred: 0, joint: revolute, active: true, var: phi}
  - {id: 2, pred: 1, joint: revolute, active: false, var: rho, offset: pi, a: AB}
  - {id: 3, pred: 0, joint: revolute, active: false, var: eta, a: AD}
  - {id: 4, pred: 2, joint: revolute, active: false, var: xi, a: BC}
  - {id: 5, pred: 3, joint: fixed, a: DC, closes: 4}
bodies:
  - {frame: 1, name: crank AB, mass: 40, com: [1.0, 0.02, 0.05],
     inertia_com: {xx: 0.35, yy: 13.5, zz: 13.6, xy: 0.04, xz: -0.02, yz: 0.01}}
  - {frame: 2, name: coupler BC, mass: 55, com: [1.45, -0.03, 0.08],
     inertia_com: {xx: 0.5, yy: 41.6, zz: 41.8, xy: -0.12, xz: 0.06, yz: 0.02}}
  - {frame: 3, name: rocker DC, mass: 70, com: [2.1, 0.04, -0.06],
     inertia_com: {xx: 0.7, yy: 93.8, zz: 94.1, xy: 0.2, xz: -0.1, yz: 0.03}}
reference: {q: [1.5707963267948966], passive: {rho: 2.0999374560, eta: 2.0686823675, xi: 1.5395412383}}
limits: {phi: [-3.14159, 3.14159]}

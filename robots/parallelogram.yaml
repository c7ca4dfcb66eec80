# Parallelogram linkage, seed section 2.5.1 (Bild 2.5), modelled with the MDH scheme of Table 2.1.
# A: ground pivot of the crank AB (active angle phi), D: ground pivot of the rocker DC,
# C: cut joint (frame 4 on the coupler BC, virtual frame 5 on the rocker DC closes frame 4).
# Lengths: |AB| = |DC| = 0.3 (crank and rocker), |AD| = |BC| = 0.8 (ground and coupler), so the
# opposite sides are equal: a parallelogram. In the parallel (not crossed) assembly mode chosen by
# the reference the seed's identities (2.39) hold: rho = pi - phi, xi = phi, eta = phi.
# It is a Grashof limit case (change point, l + s = p + q): at phi = 0 and phi = pi all four pivots
# are collinear and the crossed anti-parallelogram branches off; the limits keep 10 deg away from them.
# Inertial data: EXAMPLE VALUES for steel links of that size (not measured data).
loopdyn: 1
name: parallelogram
gravity: [0, -9.81, 0]          # the linkage moves in the vertical x-y plane of frame 0
constants:
  AB: 0.3
  AD: 0.8
  BC: 0.8                       # = AD
  DC: 0.3                       # = AB
frames:
  - {id: 1, pred: 0, joint: revolute, active: true, var: phi}
  - {id: 2, pred: 1, joint: revolute, active: false, var: rho, offset: pi, a: AB}
  - {id: 3, pred: 0, joint: revolute, active: false, var: eta, a: AD}
  - {id: 4, pred: 2, joint: revolute, active: false, var: xi, a: BC}
  - {id: 5, pred: 3, joint: fixed, a: DC, closes: 4}
bodies:
  - {frame: 1, name: crank AB, mass: 12, com: [0.15, 0.01, 0.02],
     inertia_com: {xx: 0.012, yy: 0.105, zz: 0.108, xy: 0.002, xz: -0.001, yz: 0.0005}}
  - {frame: 2, name: coupler BC, mass: 25, com: [0.4, -0.015, 0.03],
     inertia_com: {xx: 0.03, yy: 1.36, zz: 1.37, xy: -0.006, xz: 0.004, yz: 0.001}}
  - {frame: 3, name: rocker DC, mass: 11, com: [0.16, 0.012, -0.02],
     inertia_com: {xx: 0.011, yy: 0.095, zz: 0.098, xy: 0.0015, xz: -0.0008, yz: 0.0004}}
reference: {q: [1.5707963267948966], passive: {rho: 1.5707963, eta: 1.5707963, xi: 1.5707963}}
limits: {phi: [0.1745, 2.9671]}   # 10 to 170 deg: keeps clear of the collinear poses phi = 0, pi

# Four-bar linkage on a rotating base, seed section 3.1, Table 3.1 (Bild 3.1), modelled as printed.
# O: base origin; the base joint q1 (frame 1) carries the ground link AD of the four-bar; the crank
# AB is driven by q2 (frame 2) at A; D: pivot of the rocker DC on the base link; C: cut joint
# (frame 5 on the coupler BC, virtual frame 6 on the rocker DC closes frame 5).
# Table 3.1 puts alpha = pi/2 on frame 1 (d = |OA| along axis 1) and alpha = 0, a = 0, d = 0 on
# frame 2, so axis 2 coincides with axis 1 and the whole four-bar moves in the x1-y1 plane of
# frame 1: the "rotating base" turns the ground link AD in the plane of the linkage. With gravity
# along -z0 that axis (z1 = -y0) is horizontal, gravity lies in the linkage plane, and the model is
# planar with 2 degrees of freedom. That is the mechanism the seed's result fits: its Table 4.8
# keeps only ZZ, MX, MY of the bodies (11 parameters), i.e. planar motion with gravity in the
# plane. (A base turning about a vertical axis with the linkage in a vertical plane would need
# alpha = pi/2 on frames 2 and 4 instead, and more parameters would survive.)
# Lengths (the seed gives none; chosen to satisfy Grashof as the seed requires):
# |OA| = 0.5, |AB| = 0.3 (crank), |AD| = 1.0 (ground link on the base), |BC| = 0.9 (coupler),
# |DC| = 0.6 (rocker): l + s = 1.0 + 0.3 = 1.3 < p + q = 0.9 + 0.6 = 1.5 and the shortest link AB is
# the crank next to the ground link, so it is a crank-rocker: q2 turns fully without a singular pose.
# Inertial data: EXAMPLE VALUES for steel links of that size (not measured data).
loopdyn: 1
name: four-bar on a rotating base
gravity: [0, 0, -9.81]
constants:
  OA: 0.5
  AB: 0.3
  AD: 1.0
  BC: 0.9
  DC: 0.6
frames:
  - {id: 1, pred: 0, joint: revolute, active: true,  var: q1, alpha: pi/2, d: OA}
  - {id: 2, pred: 1, joint: revolute, active: true,  var: q2}
  - {id: 3, pred: 2, joint: revolute, active: false, var: rho, offset: pi, a: AB}
  - {id: 4, pred: 1, joint: revolute, active: false, var: eta, a: AD}
  - {id: 5, pred: 3, joint: revolute, active: false, var: xi, a: BC}
  - {id: 6, pred: 4, joint: fixed, a: DC, closes: 5}
bodies:
  - {frame: 1, name: base link AD, mass: 80, com: [0.48, 0.03, 0.06],
     inertia_com: {xx: 0.42, yy: 6.7, zz: 6.8, xy: 0.05, xz: -0.03, yz: 0.01}}
  - {frame: 2, name: crank AB, mass: 15, com: [0.14, -0.01, 0.03],
     inertia_com: {xx: 0.02, yy: 0.115, zz: 0.12, xy: 0.003, xz: -0.001, yz: 0.0005}}
  - {frame: 3, name: coupler BC, mass: 30, com: [0.44, 0.02, -0.04],
     inertia_com: {xx: 0.05, yy: 2.03, zz: 2.05, xy: -0.01, xz: 0.006, yz: 0.002}}
  - {frame: 4, name: rocker DC, mass: 22, com: [0.31, -0.015, 0.05],
     inertia_com: {xx: 0.03, yy: 0.66, zz: 0.67, xy: 0.004, xz: -0.003, yz: 0.001}}
reference: {q: [0, 1.5707963267948966], passive: {rho: 1.8896439313, eta: 1.8155019491, xi: 1.4966543446}}
limits: {q1: [-3.14159, 3.14159], q2: [-3.14159, 3.14159]}

# Lifting four-bar: a crank-rocker driven by a geared motor with friction, lifting a load on the
# rocker (the tutorial's example robot, docs/tutorial.md). Frames as seed Table 2.1.
# A: motor pivot of the crank AB (active angle phi, full turns), D: ground pivot of the rocker DC
# that carries the load, C: cut joint (frame 4 on the coupler BC, virtual frame 5 on the rocker
# closes frame 4). Lengths |AB| = 0.25, |AD| = 0.6, |BC| = 0.5, |DC| = 0.45 (Grashof crank-rocker:
# 0.25 + 0.6 < 0.5 + 0.45, the crank is the shortest link).
# Inertial, drive and load data: EXAMPLE VALUES (not measured data).
loopdyn: 1
name: lifting four-bar
gravity: [0, -9.81, 0]          # the linkage moves in the vertical x-y plane of frame 0
constants:
  AB: 0.25
  AD: 0.6
  BC: 0.5
  DC: 0.45
frames:
  - {id: 1, pred: 0, joint: revolute, active: true, var: phi}
  - {id: 2, pred: 1, joint: revolute, active: false, var: rho, offset: pi, a: AB}
  - {id: 3, pred: 0, joint: revolute, active: false, var: eta, a: AD}
  - {id: 4, pred: 2, joint: revolute, active: false, var: xi, a: BC}
  - {id: 5, pred: 3, joint: fixed, a: DC, closes: 4}
bodies:
  - {frame: 1, name: crank AB, mass: 6, com: [0.12, 0.0, 0.02],
     inertia_com: {xx: 0.004, yy: 0.035, zz: 0.036, xy: 0.0, xz: -0.0005, yz: 0.0}}
  - {frame: 2, name: coupler BC, mass: 9, com: [0.25, 0.01, 0.0],
     inertia_com: {xx: 0.006, yy: 0.19, zz: 0.19, xy: 0.001, xz: 0.0, yz: 0.0}}
  - {frame: 3, name: rocker DC, mass: 14, com: [0.22, -0.01, 0.0],
     inertia_com: {xx: 0.01, yy: 0.24, zz: 0.245, xy: -0.002, xz: 0.0, yz: 0.0}}
drives:
  - {coord: phi, gear_ratio: 80, rotor_inertia: 1.2e-4, viscous: 2.5, coulomb: 6}
payload: {frame: 3, name: load, mass: 20, com: [0.45, 0, 0]}
reference: {q: [1.5707963267948966], passive: {rho: 1.9385552, eta: 1.8718390, xi: 1.5040802}}
limits: {phi: [-3.14159, 3.14159]}

# Test fixture: the lifting four-bar (robots/lifting_fourbar.yaml) with three springs: a linear
# one from the ground to the rocker, a gas spring (exponent 1.3) on the coupler, and a linear one
# whose line passes through the crank's axis (constant length: its two parameters have zero
# regressor columns). The rocker turns about a ground axis, so 1/2 K l^2 of the first spring is
# linear in cos and sin of its angle, like the rocker's gravity potential: K's column depends on
# those of MX3, MY3 (a zero-free-length spring balances a weight exactly), and K regroups into the
# rocker's first moments; K l0 stays identifiable on its own. Spring data: EXAMPLE VALUES.
loopdyn: 1
name: lifting four-bar with springs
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
springs:
  # a coil spring from the ground below D to the middle of the rocker
  - {name: balancer, from: {frame: 0, point: [AD, -0.3, 0]}, to: {frame: 3, point: [DC/2, 0, 0]},
     law: linear, stiffness: 2000, free_length: 0.3}
  # a gas spring from the ground to the middle of the coupler (general exponent)
  - {name: hydro, from: {frame: 0, point: [0, -0.2, 0]}, to: {frame: 2, point: [BC/2, 0, 0]}, law: gas,
     force: 100, reference_length: 0.5, area: 1.0e-3, volume: 1.0e-3, exponent: 1.3}
  # its line always passes through the crank's axis: constant length, no effect (zero columns)
  - {name: axial, from: {frame: 0, point: [0, 0, 0.1]}, to: {frame: 1, point: [0.2, 0, 0.1]},
     law: linear, stiffness: 500, free_length: 0.1}
reference: {q: [1.5707963267948966], passive: {rho: 1.9385552, eta: 1.8718390, xi: 1.5040802}}
limits: {phi: [-3.14159, 3.14159]}

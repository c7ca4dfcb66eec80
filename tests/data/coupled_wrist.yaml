# Coupled wrist: the lifting four-bar of robots/lifting_fourbar.yaml (a crank-rocker, the crank phi
# driven) with a two-axis wrist at the rocker's tip C, whose motor 6 turns with joints 5 and 6:
# theta_6 = 30 (q6 + q5) up to its zero (the wrist motor's gear follows axis 5, as in many wrists
# where motor 6 sits before axis 5). Every active coordinate has a drive, so the motor side of a
# recording exists: phi a geared motor with a torque constant, q5 a motor that turns the other way
# (negative gear ratio) with its encoder zero at q5 = -pi/2, q6 the coupled motor with a torque
# constant.
#   theta = G (q1 - zero),  q1 = (phi, q5, q6),  zero = (0, -pi/2, 0),  G = [80 0 0; 0 -50 0; 0 30 30]:
#   theta_phi = 80 phi,  theta_5 = -50 (q5 + pi/2),  theta_6 = 30 (q6 + q5 + pi/2)
# Four-bar: frames as seed Table 2.1 (frame 5 closes frame 4 at C); the wrist: frame 6 turns about
# the rocker's z axis at C (q5, parallel to the loop's axes), frame 7 about the perpendicular axis
# (q6). Test fixture for motor-side recordings (tests/identification/recording_test.cpp,
# tests/cli/motor_side_test.cpp); inertial, drive and load data: EXAMPLE VALUES.
loopdyn: 1
name: coupled wrist
gravity: [0, -9.81, 0]
constants:
  AB: 0.25
  AD: 0.6
  BC: 0.5
  DC: 0.45
  W5: 0.08
  W6: 0.06
frames:
  - {id: 1, pred: 0, joint: revolute, active: true, var: phi}
  - {id: 2, pred: 1, joint: revolute, active: false, var: rho, offset: pi, a: AB}
  - {id: 3, pred: 0, joint: revolute, active: false, var: eta, a: AD}
  - {id: 4, pred: 2, joint: revolute, active: false, var: xi, a: BC}
  - {id: 5, pred: 3, joint: fixed, a: DC, closes: 4}
  - {id: 6, pred: 3, joint: revolute, active: true, var: q5, a: DC}
  - {id: 7, pred: 6, joint: revolute, active: true, var: q6, alpha: -pi/2, a: W5, d: W6}
bodies:
  - {frame: 1, name: crank AB, mass: 6, com: [0.12, 0.0, 0.02],
     inertia_com: {xx: 0.004, yy: 0.035, zz: 0.036, xy: 0.0, xz: -0.0005, yz: 0.0}}
  - {frame: 2, name: coupler BC, mass: 9, com: [0.25, 0.01, 0.0],
     inertia_com: {xx: 0.006, yy: 0.19, zz: 0.19, xy: 0.001, xz: 0.0, yz: 0.0}}
  - {frame: 3, name: rocker DC, mass: 14, com: [0.22, -0.01, 0.0],
     inertia_com: {xx: 0.01, yy: 0.24, zz: 0.245, xy: -0.002, xz: 0.0, yz: 0.0}}
  - {frame: 6, name: wrist housing, mass: 3.5, com: [0.05, 0.01, -0.02],
     inertia_com: {xx: 0.004, yy: 0.006, zz: 0.005, xy: 0.0004, xz: -0.0002, yz: 0.0001}}
  - {frame: 7, name: flange, mass: 1.8, com: [0.01, -0.015, 0.04],
     inertia_com: {xx: 0.0021, yy: 0.0024, zz: 0.0017, xy: 0.0001, xz: 0.0, yz: -0.0002}}
drives:
  - {coord: phi, gear_ratio: 80, rotor_inertia: 1.2e-4, viscous: 2.5, coulomb: 6, torque_constant: 1.1}
  - {coord: q5, gear_ratio: -50, zero: -pi/2, rotor_inertia: 2.0e-5, viscous: 0.8, coulomb: 1.5}
  - {coord: q6, gear_ratio: 30, coupling: {q5: 30}, rotor_inertia: 9.4e-6, viscous: 0.5, coulomb: 1.2,
     torque_constant: 0.45}
payload: {frame: 7, name: tool, mass: 2.5, com: [0.04, 0.02, 0.08]}
reference: {q: [1.5707963267948966, 0, 0], passive: {rho: 1.9385552, eta: 1.8718390, xi: 1.5040802}}
limits: {phi: [-3.14159, 3.14159], q5: [-2, 2], q6: [-3, 3]}

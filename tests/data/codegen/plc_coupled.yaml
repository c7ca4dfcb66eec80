# A serial 3R arm with coupled drive trains (fixture of tests/codegen/motor_torques_test.cpp; in a
# subdirectory: no loops, so not one of the per-robot fixtures that expect a passive function): the
# motor of q3 turns with q2 as well (theta3 = 30 q3 + 30 q2, a wrist-like coupling), and the q2
# gear reverses the motor direction (gear_ratio -40). Inertial data: EXAMPLE VALUES.
loopdyn: 1
name: coupled 3R
gravity: [0, 0, -9.81]
frames:
  - {id: 1, pred: 0, joint: revolute, active: true, var: q1}
  - {id: 2, pred: 1, joint: revolute, active: true, var: q2, alpha: pi/2, a: 0.1}
  - {id: 3, pred: 2, joint: revolute, active: true, var: q3, a: 0.6}
bodies:
  - {frame: 1, name: column, mass: 20, com: [0.0, 0.05, 0.1],
     inertia_com: {xx: 0.4, yy: 0.35, zz: 0.3, xy: 0.01, xz: 0.0, yz: 0.02}}
  - {frame: 2, name: upper arm, mass: 12, com: [0.3, 0.0, 0.02],
     inertia_com: {xx: 0.05, yy: 0.4, zz: 0.42, xy: 0.0, xz: 0.01, yz: 0.0}}
  - {frame: 3, name: forearm, mass: 6, com: [0.25, 0.01, 0.0],
     inertia_com: {xx: 0.02, yy: 0.15, zz: 0.16, xy: 0.002, xz: 0.0, yz: 0.001}}
drives:
  - {coord: q1, gear_ratio: 50, rotor_inertia: 2.0e-4, viscous: 8, coulomb: 12}
  - {coord: q2, gear_ratio: -40, rotor_inertia: 1.5e-4, viscous: 6, coulomb: 9}
  - {coord: q3, gear_ratio: 30, coupling: {q2: 30}, rotor_inertia: 5.0e-5, viscous: 2, coulomb: 3}
reference: {q: [0.1, 0.4, -0.6]}
limits: {q1: [-3, 3], q2: [-1.5, 1.5], q3: [-2.5, 2.5]}

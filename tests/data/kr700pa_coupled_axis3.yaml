# KUKA KR 700 PA type palletizer (robots/kr700pa.yaml: geometry, bodies, reference and limits the
# same) with drives on all four axes, where the axis-3 motor sits on the column and drives the arm
# through the parallelogram, so that it turns with axis 2: theta_3 = N3 (q3 + q2) (q3 is the arm's
# angle relative to the link arm, q2 + q3 its angle on the column). Gear ratios of a palletizer of
# this size (150-250), the axis-2 motor turning the other way (negative gear ratio), rotor inertias,
# friction and torque constants: EXAMPLE VALUES, not manufacturer data.
#   theta = G q1 (the encoder zeros at q1 = 0),  G = [220 0 0 0; 0 -240 0 0; 0 200 200 0; 0 0 0 150]
# Test fixture for motor-side recordings (tests/identification/recording_test.cpp,
# tests/cli/motor_side_test.cpp, bench/identification_bench.cpp).
loopdyn: 1
name: KR 700 PA type, coupled axis 3
gravity: [0, 0, -9.81]
constants:
  AB: 1.3
  BC: 0.8
  BE: 0.5
  BG: 1.3
  DC: 1.3
  DT2: 0.22
  EP: 1.3
  GH: 0.3
  GP: 0.5
  HW: 0.3
  OT1: 0.9
  T1A: 0.42
  T1T2: 0.48
  phi78: 0.5586
  DA: sqrt((T1A + DT2)^2 + T1T2^2)      # = 0.8 = BC: A-B-C-D is a parallelogram
  phi1: atan2(T1T2, T1A + DT2)          # angle of AD against the horizontal (phi1 = phi2)
  phi79: pi/2 - phi78
  phi410: pi/2 - phi1
frames:
  - {id: 1,  pred: 0, joint: revolute, active: true,  var: q1, d: OT1}
  - {id: 2,  pred: 1, joint: revolute, active: true,  var: q2, alpha: pi/2, a: T1A}
  - {id: 3,  pred: 2, joint: revolute, active: true,  var: q3, offset: pi, a: AB}
  - {id: 4,  pred: 3, joint: revolute, active: false, var: xi34, a: BG}
  - {id: 5,  pred: 4, joint: revolute, active: true,  var: q4, alpha: pi/2, a: GH, d: HW}
  - {id: 6,  pred: 1, joint: revolute, active: false, var: eta16, b: T1T2, alpha: pi/2, a: -DT2}
  - {id: 7,  pred: 2, joint: revolute, active: false, var: eta27, a: AB}
  - {id: 8,  pred: 7, joint: revolute, active: false, var: xi78, offset: pi, beta: -phi78, a: BE}
  - {id: 9,  pred: 7, joint: revolute, active: false, var: eta79, offset: pi, beta: phi79, a: BC}
  - {id: 10, pred: 4, joint: revolute, active: false, var: xi410, beta: phi410, a: GP}
  - {id: 11, pred: 6, joint: fixed, a: DC, closes: 9}
  - {id: 12, pred: 8, joint: fixed, beta: pi, a: -EP, closes: 10}
bodies:
  - {frame: 1, name: column, mass: 950, com: [0.12, -0.04, -0.35],
     inertia_com: {xx: 118.0, yy: 131.0, zz: 96.0, xy: -2.1, xz: 6.4, yz: 1.3}}
  - {frame: 2, name: link arm, mass: 310, com: [0.62, 0.03, 0.11],
     inertia_com: {xx: 9.8, yy: 52.4, zz: 50.1, xy: 1.2, xz: -0.7, yz: 0.25}}
  - {frame: 3, name: arm, mass: 260, com: [0.58, -0.02, -0.08],
     inertia_com: {xx: 6.2, yy: 41.5, zz: 40.3, xy: -0.9, xz: 0.4, yz: -0.15}}
  - {frame: 4, name: wrist housing, mass: 115, com: [0.14, 0.05, 0.03],
     inertia_com: {xx: 3.1, yy: 2.6, zz: 3.4, xy: 0.12, xz: -0.08, yz: 0.05}}
  - {frame: 5, name: flange, mass: 55, com: [0.01, -0.02, 0.07],
     inertia_com: {xx: 1.4, yy: 1.5, zz: 2.2, xy: 0.03, xz: 0.02, yz: -0.04}}
  - {frame: 6, name: rod DC, mass: 38, com: [0.64, 0.01, 0.04],
     inertia_com: {xx: 0.12, yy: 5.6, zz: 5.55, xy: 0.02, xz: -0.03, yz: 0.005}}
  - {frame: 7, name: rocker, mass: 62, com: [0.31, 0.12, 0.02],
     inertia_com: {xx: 1.9, yy: 2.4, zz: 3.9, xy: -0.35, xz: 0.04, yz: 0.02}}
  - {frame: 8, name: rod EP, mass: 34, com: [0.66, -0.01, 0.03],
     inertia_com: {xx: 0.1, yy: 5.0, zz: 4.95, xy: -0.02, xz: 0.02, yz: 0.004}}
drives:
  - {coord: q1, gear_ratio: 220, rotor_inertia: 4.5e-3, viscous: 60, coulomb: 90, torque_constant: 2.9}
  - {coord: q2, gear_ratio: -240, rotor_inertia: 6.2e-3, viscous: 80, coulomb: 120, torque_constant: 2.9}
  - {coord: q3, gear_ratio: 200, coupling: {q2: 200}, rotor_inertia: 3.8e-3, viscous: 55, coulomb: 85,
     torque_constant: 2.3}
  - {coord: q4, gear_ratio: 150, rotor_inertia: 1.2e-3, viscous: 15, coulomb: 25, torque_constant: 1.6}
reference:
  q: [0, pi/2, pi/2, 0]
  passive: {eta16: 1.5707963, eta27: -0.0849011, eta79: 2.2142974, xi34: 0, xi78: 2.2142974, xi410: 2.2142974}
limits: {q1: [-3.1416, 3.1416], q2: [0.7854, 1.5708], q3: [0.7854, 1.5708], q4: [-3.1416, 3.1416]}

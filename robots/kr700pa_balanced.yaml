# KUKA KR 700 PA type palletizer (seed section 3.2, Table 3.2; Bild 3.3).
# 4 active joints (q1 column, q2 link arm, q3 arm, q4 flange), 6 passive joints, 2 loops,
# 8 moving bodies. Loop A-B-C-D (frame 11 closes frame 9) and loop B-E-P-G (frame 12 closes
# frame 10) are both parallelograms: they keep the flange axis vertical.
# Geometry: the example geometry of the public HybrDyn serial-hybrid robot library (not
# manufacturer data). Table 3.2 prints phi79 = 1.0122 and phi410 = 0.9273; with those rounded
# values the flange axis is tilted about 8.5e-6 rad from vertical (robots/kr700pa_table.yaml keeps
# them, and `loopdyn check` warns). Here the two derived angles are written exactly:
# phi79 = pi/2 - phi78 (BE is perpendicular to BC on the rocker) and phi410 = pi/2 - phi1, so
# the flange axis is exactly vertical.
# Inertial data: EXAMPLE VALUES of a machine this size (not manufacturer data).
# This file: robots/kr700pa.yaml plus a gas spring on axis 2 (the weight compensation of this class
# of palletizer). How the spring was chosen: a piston of 3.0e-3 m^2 (62 mm, 109 bar at the
# reference force) with 2 l of gas, isothermal (exponent 1); the mounting points on a 5 cm grid
# (column side and link-arm side, l >= 0.5 m, stroke <= 0.45 m, at least 30 % of the gas volume
# left) and the force scale F0 by least squares: the pair that minimizes the RMS of the gravity
# torque of axis 2 (gravity and springs, empty flange) over a 17 x 9 grid of q2, q3 within their
# limits (q1 = q4 = 0). F0 rounded to 32600 N: RMS 5922 -> 706 N m, max 8874 -> 1643 N m; what
# is left depends on q3 (the arm's weight through the parallelogram), which a spring on axis 2
# cannot follow. tests/dynamics/springs_test.cpp checks that F0 is that optimum.
loopdyn: 1
name: KR 700 PA type with weight compensation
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
  phi79: pi/2 - phi78                   # Table 3.2: 1.0122
  phi410: pi/2 - phi1                   # Table 3.2: 0.9273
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
     inertia_com: {xx: 9.8, yy: 52.4, zz: 50.1, xy: 1.2, xz: -0.7, yz: 0.25},
     assume: {symmetric: true}}
  - {frame: 3, name: arm, mass: 260, com: [0.58, -0.02, -0.08],
     inertia_com: {xx: 6.2, yy: 41.5, zz: 40.3, xy: -0.9, xz: 0.4, yz: -0.15},
     assume: {symmetric: true}}
  - {frame: 4, name: wrist housing, mass: 115, com: [0.14, 0.05, 0.03],
     inertia_com: {xx: 3.1, yy: 2.6, zz: 3.4, xy: 0.12, xz: -0.08, yz: 0.05},
     assume: {point_mass: true}}
  - {frame: 5, name: flange, mass: 55, com: [0.01, -0.02, 0.07],
     inertia_com: {xx: 1.4, yy: 1.5, zz: 2.2, xy: 0.03, xz: 0.02, yz: -0.04}}
  - {frame: 6, name: rod DC, mass: 38, com: [0.64, 0.01, 0.04],
     inertia_com: {xx: 0.12, yy: 5.6, zz: 5.55, xy: 0.02, xz: -0.03, yz: 0.005},
     assume: {thin_plate: {size: [DC, 0.15], normal: z, centre: [DC/2, 0, 0]}, slender_rod: {from: [0, 0, 0], to: [DC, 0, 0]}, massless_rod: true}}
  - {frame: 7, name: rocker, mass: 62, com: [0.31, 0.12, 0.02],
     inertia_com: {xx: 1.9, yy: 2.4, zz: 3.9, xy: -0.35, xz: 0.04, yz: 0.02}}
  - {frame: 8, name: rod EP, mass: 34, com: [0.66, -0.01, 0.03],
     inertia_com: {xx: 0.1, yy: 5.0, zz: 4.95, xy: -0.02, xz: 0.02, yz: 0.004},
     assume: {thin_plate: {size: [EP, 0.15], normal: z, centre: [EP/2, 0, 0]}, slender_rod: {from: [0, 0, 0], to: [EP, 0, 0]}, massless_rod: true}}
springs:
  # hydropneumatic weight compensation of axis 2 (EXAMPLE VALUES, not manufacturer data): from the
  # column's lower rear (frame 1) to a lever on the link arm 0.2 m from the shoulder axis
  # (frame 2), 0.35 m beside the arm; 1.22..1.35 m long over the limits of q2
  - {name: balancer, from: {frame: 1, point: [-0.5, 0.35, -0.75]}, to: {frame: 2, point: [0, -0.2, -0.35]},
     law: gas, force: 32600, reference_length: 1.35, area: 3.0e-3, volume: 2.0e-3, exponent: 1.0}
reference:
  q: [0, pi/2, pi/2, 0]
  passive: {eta16: 1.5707963, eta27: -0.0849011, eta79: 2.2142974, xi34: 0, xi78: 2.2142974, xi410: 2.2142974}
limits: {q1: [-3.1416, 3.1416], q2: [0.7854, 1.5708], q3: [0.7854, 1.5708], q4: [-3.1416, 3.1416]}

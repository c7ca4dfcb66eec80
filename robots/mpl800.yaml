# Yaskawa MPL800 type palletizer (three closed loops; MDH table and numbers of docs/domain.md,
# which follow the public HybrDyn serial-hybrid robot library, models palh1m1/palh1m2).
# 4 active joints (q1 column, q2 lower arm AB, q3 upper arm BG, q4 flange), 9 passive joints,
# 3 loops, 10 moving bodies (frames 1-10). Frames 11, 12, 13 are cut-joint frames without a body;
# the virtual frames 14, 15, 16 close the loops. From the geometry (and HybrDyn's implicit
# constraints, loops 1-6-11-7-2, 2-3-12-15-9-8, 2-3-4-13-16-10-7):
#   frame 14 (D + DC on rod 6)   closes frame 11 (B + BC on rocker 7): loop A-B-C-D,
#   frame 15 (M + ML on rod 9)   closes frame 12 (B + BL on arm 3):    loop A-M-L-B,
#   frame 16 (E + EP on rod 10)  closes frame 13 (G + GP on wrist 4):  loop B-E-P-G.
# All three are parallelograms (Grashof limit case, l + s = p + q), in the parallel mode:
#   A-B-C-D: AB = DC = 1.1, BC = DA = 0.6708: the rocker 7 at B keeps its orientation (q2 drive),
#   A-M-L-B: AB = ML = 1.1, AM = BL = 0.6708: the crank 8 at A transmits q3 to the upper arm,
#   B-E-P-G: BG = EP = 1.2, BE = GP = 0.2828: the wrist 4 keeps the orientation of the rocker 7,
# so the flange axis (z of frame 5) stays exactly vertical.
# CORRECTION of docs/domain.md: it lists DC = 0.670820393249937; with that value A-B-C-D is no
# parallelogram but a non-Grashof triple rocker (sides 0.6708, 1.1, 0.6708, 0.6708), the rocker 7
# turns with q2 and the flange axis is tilted by 0.66 rad at q = 0. HybrDyn's example parameter set
# with exactly the other numbers (palh1m2 models.csv, palh1m2Bsp1) has DC = 1.1, and phi413 equals
# pi + phi1 - phi711 - phi710 to 1e-15, the angle that makes the flange vertical only when A-B-C-D
# is a parallelogram. So DC = 1.1 here (tests/data/mpl800_dc_domain.yaml keeps the domain.md value).
# Derived angles are written exactly (domain.md numbers in the comments).
# Inertial data: EXAMPLE VALUES of a machine this size (not manufacturer data).
loopdyn: 1
name: MPL800 type
gravity: [0, 0, -9.81]
constants:
  AB: 1.1
  AM: 0.670820393249937       # = 0.3*sqrt(5) = DA
  BC: 0.670820393249937       # = DA (A-B-C-D parallelogram)
  BE: 0.282842712474619       # = 0.2*sqrt(2)
  BG: 1.2
  BL: 0.670820393249937       # = AM (A-M-L-B parallelogram)
  DC: 1.1                     # = AB; domain.md: 0.670820393249937 (see header)
  EP: 1.2                     # = BG
  GH: 0.2
  GP: 0.282842712474619       # = BE
  HW: 0
  ML: 1.1                     # = AB
  OT2: 0
  T1D: 0.3
  T2A: 0.3
  T2T1: -0.3
  BT3: 0.2                    # x7 coordinate of both C and E on the rocker 7 (HybrDyn's BT3)
  DA: sqrt((T1D + T2A)^2 + T2T1^2)   # = 0.670820393249937 (not an MDH parameter)
  phi1: atan2(T2T1, T1D + T2A)       # domain.md phi1 = phi2 = -0.463647609000806: angle of D->A
  phi312: 2*pi/3                     # domain.md: 2.09439510239319
  phi710: pi/4                       # domain.md: 0.785398163397448 (= acos(BT3/BE))
  phi711: atan2(sqrt(BC^2 - BT3^2), BT3)   # = acos(BT3/BC); domain.md: 1.26805037517189
  phi413: pi + phi1 - phi711 - phi710      # GP parallel to BE, flange vertical; domain.md: 0.624496506019647
frames:
  - {id: 1,  pred: 0,  joint: revolute, active: true,  var: q1, d: OT2}
  - {id: 2,  pred: 1,  joint: revolute, active: true,  var: q2, offset: pi/2, alpha: pi/2, a: T2A}
  - {id: 3,  pred: 2,  joint: revolute, active: true,  var: q3, offset: 3*pi/2, a: AB}
  - {id: 4,  pred: 3,  joint: revolute, active: false, var: xi34, a: BG}
  - {id: 5,  pred: 4,  joint: revolute, active: true,  var: q4, alpha: pi/2, a: GH, d: HW}
  - {id: 6,  pred: 1,  joint: revolute, active: false, var: eta16, b: -T2T1, alpha: pi/2, a: -T1D}
  - {id: 7,  pred: 2,  joint: revolute, active: false, var: eta27, a: AB}
  - {id: 8,  pred: 2,  joint: revolute, active: false, var: rho28}
  - {id: 9,  pred: 8,  joint: revolute, active: false, var: rho89, offset: pi, a: AM}
  - {id: 10, pred: 7,  joint: revolute, active: false, var: xi1016, offset: pi, beta: -phi710, a: BE}
  - {id: 11, pred: 7,  joint: revolute, active: false, var: eta711, offset: pi, beta: phi711, a: BC}
  - {id: 12, pred: 3,  joint: revolute, active: false, var: rho312, offset: pi, beta: phi312, a: BL}
  - {id: 13, pred: 4,  joint: revolute, active: false, var: xi413, beta: phi413, a: GP}
  - {id: 14, pred: 6,  joint: fixed, a: DC, closes: 11}
  - {id: 15, pred: 9,  joint: fixed, a: ML, closes: 12}
  - {id: 16, pred: 10, joint: fixed, beta: pi, a: -EP, closes: 13}
bodies:
  - {frame: 1, name: column, mass: 620, com: [0.08, 0.03, -0.25],
     inertia_com: {xx: 72.0, yy: 78.0, zz: 56.0, xy: -1.6, xz: 4.2, yz: 0.9}}
  - {frame: 2, name: lower arm AB, mass: 240, com: [0.56, 0.02, 0.09],
     inertia_com: {xx: 4.4, yy: 25.6, zz: 24.1, xy: 0.8, xz: -0.5, yz: 0.2},
     assume: {symmetric: true}}
  - {frame: 3, name: upper arm BG, mass: 175, com: [0.52, -0.03, -0.06],
     inertia_com: {xx: 3.1, yy: 22.3, zz: 21.7, xy: -0.6, xz: 0.3, yz: -0.1},
     assume: {symmetric: true}}
  - {frame: 4, name: wrist housing, mass: 62, com: [0.1, 0.04, 0.02],
     inertia_com: {xx: 1.5, yy: 1.3, zz: 1.8, xy: 0.07, xz: -0.05, yz: 0.03},
     assume: {point_mass: true}}
  - {frame: 5, name: flange, mass: 38, com: [0.01, -0.015, 0.06],
     inertia_com: {xx: 0.9, yy: 1.0, zz: 1.5, xy: 0.02, xz: 0.015, yz: -0.03}}
  - {frame: 6, name: rod DC, mass: 30, com: [0.55, 0.01, 0.03],
     inertia_com: {xx: 0.08, yy: 3.05, zz: 3.02, xy: 0.015, xz: -0.02, yz: 0.004},
     assume: {thin_plate: {size: [DC, 0.15], normal: z, centre: [DC/2, 0, 0]}, slender_rod: {from: [0, 0, 0], to: [DC, 0, 0]}, massless_rod: true}}
  - {frame: 7, name: rocker BCE, mass: 42, com: [0.12, 0.08, 0.02],
     inertia_com: {xx: 1.2, yy: 1.6, zz: 2.6, xy: -0.25, xz: 0.03, yz: 0.02}}
  - {frame: 8, name: crank AM, mass: 36, com: [0.31, -0.02, 0.04],
     inertia_com: {xx: 0.1, yy: 1.35, zz: 1.3, xy: 0.03, xz: -0.01, yz: 0.005}}
  - {frame: 9, name: rod ML, mass: 28, com: [0.54, 0.01, -0.03],
     inertia_com: {xx: 0.07, yy: 2.85, zz: 2.82, xy: -0.012, xz: 0.015, yz: 0.003},
     assume: {thin_plate: {size: [ML, 0.15], normal: z, centre: [ML/2, 0, 0]}, slender_rod: {from: [0, 0, 0], to: [ML, 0, 0]}, massless_rod: true}}
  - {frame: 10, name: rod EP, mass: 25, com: [0.6, -0.01, 0.02],
     inertia_com: {xx: 0.06, yy: 3.02, zz: 3.0, xy: -0.01, xz: 0.012, yz: 0.003},
     assume: {thin_plate: {size: [EP, 0.15], normal: z, centre: [EP/2, 0, 0]}, slender_rod: {from: [0, 0, 0], to: [EP, 0, 0]}, massless_rod: true}}
reference:
  q: [0, 0, 0, 0]
  passive: {xi34: 0, eta16: 1.5707963268, eta27: -0.1609016574, rho28: 0.5235987756, rho89: 2.6179938780,
            xi1016: 2.5170961476, eta711: 2.0344439358, rho312: 2.6179938780, xi413: 2.5170961476}
limits: {q1: [-3.1416, 3.1416], q2: [-0.785, 0.262], q3: [-0.436, 0.262], q4: [-3.1416, 3.1416]}

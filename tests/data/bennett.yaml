# Bennett linkage: a spatial (overconstrained) four-bar of four revolute joints (test model).
# Frame 0 is the ground at joint 1; frames 1-4 are joints 1-4 along the loop; the links between
# consecutive axes have alternately length a = 0.5 with twist alpha1 = pi/6 and length b = 1.0
# with twist alpha2 = pi/2 (opposite links equal, all offsets d = 0), and satisfy Bennett's
# condition a / sin(alpha1) = b / sin(alpha2) exactly (b is written as that expression). The
# fixed frame 5 on frame 4 (the ground link from joint 4 back to joint 1: alpha2, b) closes
# frame 0, so frame 4 is the cut joint and carries no body; bodies 1-3 are the moving links.
# The general closure of a spatial single loop gives 6 equations for 3 passive angles; Bennett's
# geometry makes only 3 of them independent, so the mechanism moves with one degree of freedom
# (theta1 active): theta3 = -theta1, theta4 = -theta2, tan(theta1/2) tan(theta2/2) =
# sin((alpha2 + alpha1)/2) / sin((alpha2 - alpha1)/2) = sqrt(3). The joint axes are not parallel:
# a spatial loop without a circle-intersection (explicit) form; only the implicit form applies.
# Reference theta1 = pi/2: theta2 = 2 pi/3, theta3 = -pi/2, theta4 = -2 pi/3. theta1 turns fully
# (passes theta1 = 0, theta2 = pi without a singular pose).
# Geometry: invented test values (not a real machine).
# Inertial data: EXAMPLE VALUES for steel links of that size (not measured data).
loopdyn: 1
name: Bennett linkage
gravity: [0, 0, -9.81]
constants:
  a: 0.5
  alpha1: pi/6
  alpha2: pi/2
  b: a*sin(alpha2)/sin(alpha1)     # Bennett's condition; = 1.0
frames:
  - {id: 1, pred: 0, joint: revolute, active: true,  var: th1}
  - {id: 2, pred: 1, joint: revolute, active: false, var: th2, alpha: alpha1, a: a}
  - {id: 3, pred: 2, joint: revolute, active: false, var: th3, alpha: alpha2, a: b}
  - {id: 4, pred: 3, joint: revolute, active: false, var: th4, alpha: alpha1, a: a}
  - {id: 5, pred: 4, joint: fixed, alpha: alpha2, a: b, closes: 0}
bodies:
  - {frame: 1, name: link 1-2, mass: 10, com: [0.24, 0.01, 0.02],
     inertia_com: {xx: 0.015, yy: 0.22, zz: 0.215, xy: 0.002, xz: -0.001, yz: 0.0005}}
  - {frame: 2, name: link 2-3, mass: 18, com: [0.5, -0.015, 0.01],
     inertia_com: {xx: 0.03, yy: 1.52, zz: 1.51, xy: -0.004, xz: 0.003, yz: 0.001}}
  - {frame: 3, name: link 3-4, mass: 10, com: [0.26, 0.012, -0.02],
     inertia_com: {xx: 0.015, yy: 0.22, zz: 0.215, xy: 0.0015, xz: -0.001, yz: 0.0004}}
reference: {q: [1.5707963267948966], passive: {th2: 2.0943951024, th3: -1.5707963268, th4: -2.0943951024}}
limits: {th1: [-3.14159, 3.14159]}

loopdyn: 1
name: four-bar with expressions
gravity: [0, -9.81, 0]
constants:
  AB: 2
  AD: sqrt(4^2 + 1.5^2) - 0.27200451
  BC: 3
  DC: 2*AB
  phi: atan2(1, 1) - pi/4
frames:
  - {id: 1, pred: 0, joint: revolute, active: true, var: phi1, theta: phi}
  - {id: 2, pred: 1, joint: revolute, active: false, var: rho, offset: pi, a: AB}
  - {id: 3, pred: 0, joint: revolute, active: false, var: eta, a: AD}
  - {id: 4, pred: 2, joint: revolute, active: false, var: xi, a: BC}
  - {id: 5, pred: 3, joint: fixed, a: DC, closes: 4}
bodies:
  - {frame: 1, name: crank, mass: 40, com: [1.0, 0.02, 0.05]}
  - {frame: 2, name: coupler, mass: 55, com: [1.45, -0.03, 0.08]}
  - {frame: 3, name: rocker, mass: 70, com: [2.1, 0.04, -0.06]}
reference: {q: [1.5707963267948966], passive: {rho: 2.0999374560, eta: 2.0686823675, xi: 1.5395412383}}
limits: {phi1: [-3.14159, 3.14159]}

# Broken on purpose (tests/model/build_model_test.cpp): the four-bar of robots/fourbar.yaml with an
# out-of-plane offset b = 0.1 on the virtual frame 5, so C on the rocker lies 0.1 m above the
# linkage plane while C on the coupler lies in it: the loop can never close.
loopdyn: 1
name: four-bar that cannot close
constants: {AB: 2, AD: 4.5, BC: 3, DC: 4}
frames:
  - {id: 1, pred: 0, joint: revolute, active: true, var: phi}
  - {id: 2, pred: 1, joint: revolute, active: false, var: rho, offset: pi, a: AB}
  - {id: 3, pred: 0, joint: revolute, active: false, var: eta, a: AD}
  - {id: 4, pred: 2, joint: revolute, active: false, var: xi, a: BC}
  - {id: 5, pred: 3, joint: fixed, b: 0.1, a: DC, closes: 4}
reference: {q: [1.5707963267948966], passive: {rho: 2.0999374560, eta: 2.0686823675, xi: 1.5395412383}}

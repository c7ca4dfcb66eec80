# Broken on purpose (tests/io/load_model_test.cpp): the flow sequence of gravity is never closed.
loopdyn: 1
name: malformed
gravity: [0, 0, -9.81
frames:
  - {id: 1, pred: 0, joint: revolute, active: true, var: q1}

# Broken on purpose (tests/io/load_model_test.cpp): 'masss' is a typo of 'mass' in a block-style body.
loopdyn: 1
name: unknown body key
frames:
  - id: 1
    pred: 0
    joint: revolute
    active: true
    var: q1
    a: 0.5
bodies:
  - frame: 1
    name: link
    masss: 3.0
    com: [0.25, 0, 0]

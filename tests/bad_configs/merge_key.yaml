base: &b {inertia: 1.0}
network:
  inertias:
    - {<<: *b, name: a}
    - {name: b, inertia: 2.0}
  couplings:
    - {type: shaft, between: [a, b], stiffness: 1000}

network:
  inertias:
    - {name: a, inertia: 1e-20}
    - {name: b, inertia: 1e5}
  couplings:
    - {type: shaft, between: [a, b], stiffness: 1000}

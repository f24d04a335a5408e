network:
  inertias:
    - {name: a, inertia: 1.0}
    - {name: b, inertia: true}
  couplings:
    - {type: shaft, between: [a, b], stiffness: 1000}

network:
  inertias:
    - {name: a, inertia: 1.0}
    - {name: b, inertia: 2 kgm^2}
  couplings:
    - {type: shaft, between: [a, b], stiffness: 1000}

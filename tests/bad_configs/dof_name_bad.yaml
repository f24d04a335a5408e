network:
  inertias:
    - {name: a, inertia: 1.0}
    - {name: 'b c', inertia: 2.0}
  couplings:
    - {type: shaft, between: [a, 'b c'], stiffness: 1000}

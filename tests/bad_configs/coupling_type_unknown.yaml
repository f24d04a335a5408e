network:
  inertias:
    - {name: a, inertia: 1.0}
    - {name: b, inertia: 2.0}
  couplings:
    - {type: spring, between: [a, b], stiffness: 1000}

network:
  inertias:
    - {name: a, inertia: 1.0}
    - {name: b, inertia: 2.0}
  couplings:
    - {type: shaft, between: [a, b], stiffness: 1000}
checks:
  - {type: order-clearance, order: 2, rpm: [3000, 1000]}

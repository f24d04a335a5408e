network:
  inertias:
    - {name: a, inertia: 1.0}
    - {name: b, inertia: 2.0}
  couplings:
    - {type: shaft, between: [a, b], stiffness: 1000}
engine: {idle_rpm: 800 Hz}

network:
  inertias:
    - {name: a, inertia: 1.0}
    - {name: b, inertia: 2.0}
  couplings:
    - {type: mesh, between: [a, b], radii: [10 mm, 20 mm], stiffness: 1e8, rigid: true}

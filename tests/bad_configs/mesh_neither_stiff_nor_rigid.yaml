network:
  inertias:
    - {name: a, inertia: 1}
    - {name: b, inertia: 2}
  couplings:
    - {type: mesh, between: [a, b], radii: [10 mm, 20 mm]}

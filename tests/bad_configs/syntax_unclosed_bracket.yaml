network:
  inertias: [{name: a, inertia: 1}

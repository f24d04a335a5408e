# four independent problems, reported in one run
network:
  inertias:
    - {name: a, inertia: 1.0}
    - {name: b, inertia: 2.0}
  couplings:
    - {type: shaft, between: [a, b], stiffness: 1000 Nm/rad}
  roles: {engine: a, gearbox: g}
frf:
  responses: [a, c]
rattle:
  drag_torques: {o9: 0.3 N*m}

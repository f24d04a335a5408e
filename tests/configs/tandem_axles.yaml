# A tandem-axle truck driveline: the through-drive of the forward axle passes the torque on to
# the rear axle; both axles drive the same vehicle, which closes a loop. Written right (a shaft
# through-drive), the loop is consistent: one rigid-body mode. tests/test_variants_loops.py
# writes the through-drive as a 1:1 gear mesh, which counter-rotates the rear axle.
# Plausible magnitudes, not the data of one vehicle.
name: tandem_axles
network:
  inertias:
    - {name: e, inertia: 1.5 kg*m^2, label: engine and flywheel}
    - {name: g, inertia: 0.2 kg*m^2, label: gearbox output}
    - {name: p1, inertia: 0.08 kg*m^2, label: propshaft}
    - {name: a1, inertia: 0.3 kg*m^2, label: forward axle input}
    - {name: p2, inertia: 0.05 kg*m^2, label: inter-axle shaft}
    - {name: a2, inertia: 0.3 kg*m^2, label: rear axle input}
    - {name: w1, inertia: 60 kg*m^2, label: forward axle wheels}
    - {name: w2, inertia: 60 kg*m^2, label: rear axle wheels}
    - {name: v, inertia: 5000 kg*m^2, label: vehicle}
  couplings:
    - {type: shaft, name: transmission, between: [e, g], stiffness: 2.0e4 N*m/rad}
    - {type: shaft, name: propshaft, between: [g, p1], stiffness: 3.0e4 N*m/rad}
    - {type: shaft, name: through-drive, between: [p1, p2], stiffness: 5.0e4 N*m/rad}
    - {type: mesh, name: forward bevel, between: [p1, a1], radii: [40 mm, 160 mm], stiffness: 1e9 N/m}
    - {type: mesh, name: rear bevel, between: [p2, a2], radii: [40 mm, 160 mm], stiffness: 1e9 N/m}
    - {type: shaft, name: forward axle shafts, between: [a1, w1], stiffness: 6.0e4 N*m/rad}
    - {type: shaft, name: rear axle shafts, between: [a2, w2], stiffness: 6.0e4 N*m/rad}
    - {type: shaft, name: forward tyres, between: [w1, v], stiffness: 2.0e5 N*m/rad}
    - {type: shaft, name: rear tyres, between: [w2, v], stiffness: 2.0e5 N*m/rad}
  roles: {engine: e, gearbox: g, vehicle: v}

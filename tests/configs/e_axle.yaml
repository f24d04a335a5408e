# A rear e-axle (not the paper's layout): e-machine rotor, two-stage reduction with a backlash in
# both meshes (so the backlash sits in the power path, not on loose wheels), unequal half-shafts.
# Plausible magnitudes of a 150 kW class e-axle, not the data of one vehicle. Overall ratio
# (41/17)*(69/23) = 7.24. The order-24 torque ripple (0-peak) is small against the mean torque,
# so under 150 N*m neither mesh separates: the time model's linear limit.
name: e_axle
description: rear e-axle with backlash in both reduction meshes

network:
  inertias:
    - {name: rotor, inertia: 0.045 kg*m^2, label: "e-machine rotor"}
    - {name: p1, inertia: 6.0e-4 kg*m^2, label: "input pinion (17 mm)"}
    - {name: g1, inertia: 4.5e-3 kg*m^2, label: "intermediate gear (41 mm) with its shaft"}
    - {name: p2, inertia: 1.2e-3 kg*m^2, label: "intermediate pinion (23 mm)"}
    - {name: d, inertia: 4.0e-2 kg*m^2, label: "final gear (69 mm) and differential"}
    - {name: wl, inertia: 1.2 kg*m^2, label: "left wheel"}
    - {name: wr, inertia: 1.2 kg*m^2, label: "right wheel"}
    - {name: v, inertia: 160 kg*m^2, label: "vehicle at the driven wheels, m*r^2"}
  couplings:
    - {type: shaft, name: rotor shaft, between: [rotor, p1], stiffness: 2.0e4 N*m/rad}
    - type: mesh
      name: first stage
      between: [p1, g1]
      radii: [17 mm, 41 mm]
      stiffness: 4.0e8 N/m
      backlash: 0.08 mm
    - {type: shaft, name: intermediate shaft, between: [g1, p2], stiffness: 1.5e5 N*m/rad}
    - type: mesh
      name: second stage
      between: [p2, d]
      radii: [23 mm, 69 mm]
      stiffness: 6.0e8 N/m
      backlash: 0.12 mm
    - {type: shaft, name: left half-shaft, between: [d, wl], stiffness: 7000 N*m/rad}
    - {type: shaft, name: right half-shaft, between: [d, wr], stiffness: 11000 N*m/rad}
    - {type: shaft, name: left tire, between: [wl, v], stiffness: 4.0e4 N*m/rad}
    - {type: shaft, name: right tire, between: [wr, v], stiffness: 4.0e4 N*m/rad}
  roles:
    engine: rotor
    vehicle: v

damping:
  modal: 0.05

engine:                 # the e-machine: its order-24 torque ripple drives the model
  cylinders: 24
  strokes: 2
  idle_rpm: 100
  max_rpm: 12000
  operating_rpm: [1681]
  harmonics:
    - {order: 24, amplitude: 4 N*m}

simulate:
  settle: 0.05
  scenarios:
    drive: {kind: steady, rpm: 1681, mean_torque: 150 N*m}

# The e-axle of e_axle.yaml (its network copied unchanged below: backlash in both reduction
# meshes, in the power path) driven by two motor sources instead of an engine table: the main
# machine at the rotor (150 N*m mean, order-24 ripple of 2.1-4.1 N*m
# from 1000 to 3000 rpm at that mean) and a second machine on the
# intermediate shaft g1 (50 N*m mean, drive-positive, its order-12 ripple of 0.5 N*m counted of
# g1's speed). Statics of the gear train: the half-shafts together carry
# (150*(41/17) + 50)*(69/23) = 1235.29 N*m. The ripple is small against the mean torques, so no
# mesh separates under them: the time model's linear limit. With no mean torque (the scenario's
# 0 at the engine role alone) the meshes rattle.
name: e_axle_two_motors
description: rear e-axle with backlash in both meshes, two motors, each with its mean torque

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
    gearbox: g1
    vehicle: v

damping:
  modal: 0.05


sources:
  - name: main machine
    kind: motor
    dof: rotor
    mean_torque: 150 N*m
    orders:
      - order: 24
        table:                 # 0-peak [N*m]: rows 1000, 3000 rpm; columns 0, 300 N*m
          rpm: [1000 rpm, 3000 rpm]
          torque: [0 N*m, 300 N*m]
          amplitude: [[0.2, 4], [0.2, 8]]
  - name: second machine
    kind: motor
    dof: g1
    mean_torque: 50 N*m
    orders:
      - {order: 12, amplitude: 0.5 N*m, phase: 30 deg}

simulate:
  settle: 0.05
  scenarios:
    drive: {kind: steady}
    runup: {kind: runup, rpm_range: [1400 rpm, 2000 rpm], ramp: 1000, bins: 4}

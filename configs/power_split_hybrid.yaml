# A power-split hybrid (the layout of Toyota's THS: engine on the carrier, generator MG1 on the
# sun, ring to the wheels with the traction motor MG2 on it), with an open differential. The
# planetary has Z_s = 30 and Z_r = 78 teeth and four planets, as described for the second-
# generation Prius (Liu & Peng, Modeling and control of a power-split hybrid vehicle, IEEE Trans.
# Control Syst. Technol. 16(6), 2008, Table I, which quotes the same ratio 78/30). The inertias,
# stiffnesses and the final drive are plausible magnitudes of the class, not one vehicle's data;
# the drive shafts differ (9000 and 12500 N·m/rad), as unequal-length front shafts do.
# Willis: (30 + 78)·ω_engine = 30·ω_MG1 + 78·ω_ring. Nothing is grounded and MG1 turns freely,
# so the driveline has two rigid-body motions: engine speed is free of vehicle speed.
name: power_split_hybrid
description: Power split - engine on the carrier, MG1 on the sun, ring + MG2 -> open diff -> wheels

network:
  inertias:
    - {name: engine, inertia: 0.18 kg*m^2, label: "crankshaft, flywheel and pistons (equivalent)"}
    - {name: carrier, inertia: 8e-3 kg*m^2, label: "planet carrier with the input damper hub"}
    - {name: mg1, inertia: 0.025 kg*m^2, label: "MG1 rotor with the sun gear"}
    - {name: ring, inertia: 0.065 kg*m^2, label: "ring gear, counter drive gear and MG2 rotor"}
    - {name: case, inertia: 0.05 kg*m^2, label: "differential case with the final drive gear"}
    - {name: side_l, inertia: 0.002 kg*m^2, label: "left side gear"}
    - {name: side_r, inertia: 0.002 kg*m^2, label: "right side gear"}
    - {name: wheel_l, inertia: 0.9 kg*m^2, label: "left front wheel"}
    - {name: wheel_r, inertia: 0.9 kg*m^2, label: "right front wheel"}
    - {type: vehicle, name: vehicle, mass: 1400 kg, wheel_radius: 0.30 m}
  couplings:
    - {type: shaft, name: input damper, between: [engine, carrier], stiffness: 1500 N*m/rad}
    - type: mesh                  # ring (counter drive) to the final drive, 4.113 overall
      name: final drive
      between: [ring, case]
      radii: [20 mm, 82.26 mm]
      stiffness: 4e8 N/m
    - {type: shaft, name: left drive shaft, between: [side_l, wheel_l], stiffness: 9000 N*m/rad, group: drive shafts}
    - {type: shaft, name: right drive shaft, between: [side_r, wheel_r], stiffness: 12500 N*m/rad, group: drive shafts}
    - {type: shaft, name: left tyre, between: [wheel_l, vehicle], stiffness: 3.5e4 N*m/rad, group: tyres}
    - {type: shaft, name: right tyre, between: [wheel_r, vehicle], stiffness: 3.5e4 N*m/rad, group: tyres}
  gearsets:
    - type: planetary
      name: psd                   # the power split device
      sun: mg1
      ring: ring
      carrier: carrier
      teeth: {sun: 30, ring: 78}
      module: 1.5 mm
      planets: {count: 4, mass: 0.12 kg, inertia: 2.0e-5 kg*m^2}
      rigid: true
    - type: differential
      name: diff
      case: case
      left: side_l
      right: side_r
      spiders: {count: 2, inertia: 1e-4 kg*m^2, ratio: 1.6}
  roles:
    engine: engine
    gearbox: ring
    output: case
    vehicle: vehicle

damping:
  modal: 0.03

# A small rear-wheel-drive driveline as a general network, with design checks for CI.
# Run:  drivetrain check configs/checks_example.yaml      (exit 1 when a check fails)
#       drivetrain batch configs --out outputs/batch      (every bundled config, with a summary)
# The values are illustrative (not from the paper); units are SI unless a string says otherwise.
name: checks_example
description: RWD driveline with a propeller shaft, soft clutch damper; design checks for CI

network:
  inertias:
    - {name: e, inertia: 0.15 kg*m^2, label: engine and flywheel}
    - {name: h, inertia: 0.005 kg*m^2, label: clutch hub}
    - {name: g, inertia: 0.004 kg*m^2, label: gearbox input shaft}
    - {name: o, inertia: 0.012 kg*m^2, label: gearbox output shaft}
    - {name: p, inertia: 0.003 kg*m^2, label: final drive pinion}
    - {name: d, inertia: 0.025 kg*m^2, label: differential}
    - {name: v, inertia: 60 kg*m^2, label: vehicle at the wheels}
  couplings:
    - {type: shaft, name: clutch, between: [e, h], stiffness: 600 N*m/rad, group: clutch spring}
    - {type: shaft, name: input shaft, between: [h, g], stiffness: 12000 N*m/rad}
    - {type: mesh, name: gear, between: [g, o], radii: [30 mm, 45 mm], stiffness: 3e8 N/m}
    - {type: shaft, name: propshaft, between: [o, p], stiffness: 9000 N*m/rad}
    - {type: mesh, name: final drive, between: [p, d], radii: [25 mm, 100 mm], stiffness: 3e8 N/m}
    - {type: shaft, name: axles, between: [d, v], stiffness: 20000 N*m/rad, group: axles / vehicle}
  roles: {engine: e, flywheel: e, clutch: clutch, gearbox: g, output: o, vehicle: v}

dmf:                                 # a dual-mass flywheel variant, for the last check
  primary_fraction: 0.7
  secondary_fraction: 0.3
  stiffness: 300 N*m/rad
  clutch_stiffness: 8000 N*m/rad

damping:
  modal: 0.05

frf:
  excite: e
  responses: [e, h, g]

analyses: [modes, frf]

checks:
  # Order 2 of a four-cylinder four-stroke engine sweeps 2*rpm/60 Hz: 50-133 Hz over 1500-4000 rpm.
  # No natural frequency may lie within ±10 % of it anywhere in that range (45-147 Hz).
  - type: order-clearance
    order: 2
    rpm: [1500, 4000]
    margin_percent: 10
  # The clutch mode (found by its description) stays below the order-2 band.
  - type: mode-frequency
    mode: clutch
    below: 45 Hz
  # Above the clutch resonance the clutch damper isolates: |TR_ge| = |θ̇g/θ̇e| (paper Eq 32) < 1.
  - type: transmissibility
    response: g
    at: 100 Hz
    below: 1
  # The 4-DOF reduced model (engine, gearbox, output, vehicle) keeps the two lowest modes to 1 %.
  - type: reduction
    within_percent: 1
    method: guyan
    modes: 2
  # With the dual-mass flywheel, nothing is amplified between 60 and 500 Hz.
  - name: DMF isolates above 60 Hz
    type: transmissibility
    response: g
    band: [60 Hz, 500 Hz]
    below: 1
    dmf: true

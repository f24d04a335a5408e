# A loose wheel for `tune` with a time-domain objective (not the paper's): an engine e on an
# input shaft to the gear g, which meshes through a 0.1 mm backlash with a loose wheel w held on
# its flank by a drag torque, and on an output shaft to a load v. The engine's order-2 torque makes w leave its flank near the
# shaft's resonance; `tune` varies the input-shaft stiffness. Plausible small-gearbox
# magnitudes, not a real part.
name: tune_loose_wheel
description: engine, input shaft, gear and a loose wheel with backlash and drag

network:
  inertias:
    - {name: e, inertia: 0.1 kg*m^2, label: "engine and flywheel"}
    - {name: g, inertia: 0.01 kg*m^2, label: "input gear"}
    - {name: w, inertia: 2.0e-3 kg*m^2, label: "loose wheel"}
    - {name: v, inertia: 5 kg*m^2, label: "load (the road, referred to the input)"}
  couplings:
    - {type: shaft, name: input, between: [e, g], stiffness: 5000 N*m/rad}
    - type: mesh
      name: loose mesh
      between: [g, w]
      radii: [30 mm, 60 mm]
      stiffness: 1.0e8 N/m
      backlash: 0.1 mm
    - {type: shaft, name: output, between: [g, v], stiffness: 2000 N*m/rad}
  roles:
    engine: e
    gearbox: g
    vehicle: v

damping:
  modal: 0.05

engine:
  cylinders: 4
  strokes: 4
  idle_rpm: 800
  max_rpm: 4000
  operating_rpm: [1500]
  harmonics:
    - {order: 2, amplitude: 200 N*m}

rattle:
  drag_torques:
    w: 2 N*m

simulate:
  duration: 0.2
  settle: 0.1
  scenarios:
    drive: {kind: steady, rpm: 1500, mean_torque: 20 N*m}

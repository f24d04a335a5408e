# Three inertias and a vehicle, not the paper's: an input on a quill shaft drives a pinion that
# meshes (2:1, counter-rotating) through a 0.1 mm backlash with a wheel on an output shaft to
# the vehicle. Two sources: a torque at the input (orders 2 and 4 of its speed) and a torque
# ripple at the wheel (order 4 of the wheel's speed, order 2 of the input's), with phases. The
# scenario's 50 N*m mean torque keeps the mesh on its drive flank (2500 N mean mesh force
# against a few N of ripple): the harmonic balance is then in its linear limit, the linear
# orders' superposition. Plausible small-gear magnitudes, not a real part.
name: two_sources_mesh
description: input, pinion, wheel with backlash and a vehicle, excited by two phased sources (nlfrf sources tests)

network:
  inertias:
    - {name: input, inertia: 0.02 kg*m^2, label: "input with its rotor"}
    - {name: pinion, inertia: 0.004 kg*m^2, label: "pinion"}
    - {name: wheel, inertia: 0.012 kg*m^2, label: "wheel on the output shaft"}
    - {type: vehicle, name: vehicle, mass: 900 kg, wheel_radius: 0.3 m}
  couplings:
    - {type: shaft, name: quill, between: [input, pinion], stiffness: 2000 N*m/rad}
    - type: mesh
      name: pair
      between: [pinion, wheel]
      radii: [20 mm, 40 mm]
      stiffness: 2.0e7 N/m
      backlash: 0.1 mm
    - {type: shaft, name: output, between: [wheel, vehicle], stiffness: 5000 N*m/rad}
  roles:
    engine: input
    gearbox: pinion
    vehicle: vehicle

damping:
  modal: 0.03

simulate:
  contact_damping: 0
  scenarios:
    loaded: {mean_torque: 50 N*m}

sources:
  - name: drive
    kind: torque
    dof: input
    harmonics:
      - {order: 2, amplitude: 1 N*m}
      - {order: 4, amplitude: 0.5 N*m, phase: 45 deg}
  - name: wheel ripple
    kind: torque
    dof: wheel
    harmonics:
      - {order: 4, amplitude: 0.6 N*m, phase: 60 deg}

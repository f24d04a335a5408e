# Two free discs joined by a damped shaft and, in parallel, a pure damper (no spring): the closed
# form of a damper's torque as a response. A harmonic torque T at J1 twists the pair by
#   Δθ/T = (J2/(J1 + J2)) / (k − ω²·μ + iω·(c_s + c_d)),  μ = J1·J2/(J1 + J2)
# (Den Hartog, Mechanical Vibrations, 1985, §2.5, the two-disc shaft, with its dashpots); the
# damper carries c_d·Δθ̇ = iω·c_d·Δθ, the shaft (k + iω·c_s)·Δθ.
name: two_disc_damper
description: two discs, a damped shaft and a pure damper in parallel (damper torque closed form)

network:
  inertias:
    - {name: J1, inertia: 1 kg*m^2, label: "driven disc"}
    - {name: J2, inertia: 2 kg*m^2, label: "free disc"}
  couplings:
    - {type: shaft, name: s, between: [J1, J2], stiffness: 1.0e4 N*m/rad, damping: 4 N*m*s/rad}
    - {type: damper, name: d, between: [J1, J2], damping: 20 N*m*s/rad}
  roles:
    engine: J1
    gearbox: J2

damping:
  modal: 0.0

engine:
  cylinders: 4
  strokes: 4
  idle_rpm: 600
  max_rpm: 3000
  operating_rpm: [1500]
  harmonics:
    - {order: 2, amplitude: 10 N*m}

# A single-DOF clearance oscillator (Kahraman & Singh, "Non-linear dynamics of a spur gear pair",
# J. Sound Vib. 142(1), 1990, in its non-dimensional form): an inertia J = 1 kg·m² held to the
# frame by a dead-zone spring of contact stiffness 1 N·m/rad and half gap 1 rad, here a gear
# mesh to ground of radius 1 m, 1 N/m and total backlash 2 m (deflection R·θ = θ), with a
# viscous damper of 0.1 N·m·s/rad (ζ = 0.05). Load: a mean torque of 0.1 N·m and a harmonic
# torque of 0.02 N·m, swept over Ω = 0.4-1.4 rad/s. The damper is a damper element, so the time
# model keeps it acting in free flight too (analysis/time/model.py: only modal damping's mesh
# share acts in contact alone), the always-damped oscillator of the literature; the mesh has no
# contact damping of its own (restitution 1). In contact the response is the linear
# 1/(1 − Ω² + 2iζΩ).
name: clearance_oscillator
description: Single-DOF clearance oscillator (Kahraman & Singh type) for the harmonic balance

network:
  inertias:
    - {name: x, inertia: 1 kg*m^2, label: "oscillator"}
  couplings:
    - type: mesh
      name: gap
      between: [x, ground]
      radii: [1 m, 1 m]
      stiffness: 1 N/m
      backlash: 2 m
    - {type: damper, name: damper, between: [x, ground], damping: 0.1 N*m*s/rad}
  roles:
    engine: x

damping:
  modal: 0

simulate:
  contact_damping: 0
  rtol: 1.0e-9
  duration: 300      # [s] about 30 forcing periods: the transient decays as e^(-ζ·t) = e^(-15) at 300 s
  settle: 220        # [s] the steady part, ~10 periods, is where the metrics and amplitudes are taken

nlfrf:
  harmonics: 15
  amplitude: 0.02 N*m
  mean_torque: 0.1 N*m
  omega: [0.4 rad/s, 1.4 rad/s]

# The output shaft at 1e30 N*m/rad: its mode at 1e15 Hz leaves the lowest elastic eigenvalue
# within round-off of zero (the solver gave 433 Hz for the 102 Hz mode). Refused at its field.
name: stiffness_ill_conditioned
description: Dynamometer rig, drive motor -> 3:1 gear stage -> absorber

network:
  inertias:
    - {name: motor, inertia: 0.12 kg*m^2, label: "drive motor rotor with coupling hub"}
    - {name: pinion, inertia: 1.5e-3 kg*m^2, label: "input shaft and pinion (25 mm pitch radius)"}
    - {name: wheel, inertia: 2.0e-2 kg*m^2, label: "gear wheel and output shaft (75 mm pitch radius)"}
    - {name: absorber, inertia: 0.40 kg*m^2, label: "absorber dynamometer rotor with flange"}
  couplings:
    - type: shaft                 # flexible coupling (rubber elements) and torque flange
      name: input coupling
      between: [motor, pinion]
      stiffness: 15 kN*m/rad
      damping: 2 N*m*s/rad        # rubber hysteresis as an equivalent viscous dashpot
      group: input coupling
    - type: mesh                  # the 3:1 helical stage, flexible mesh along the line of action
      name: gear stage
      between: [pinion, wheel]
      radii: [25 mm, 75 mm]
      stiffness: 4.0e8 N/m        # linear mesh stiffness (about 20 N/(mm*um) over 20 mm face)
      group: "mesh: gear stage"
    - type: shaft                 # output shaft and torque meter to the absorber
      name: output shaft
      between: [wheel, absorber]
      stiffness: 1e30
      group: output shaft
  roles:
    engine: motor                 # the excited DOF: motor torque ripple
    gearbox: pinion
    output: wheel

damping:
  modal: 0.02                     # 2 % modal damping on the elastic modes (steel rig)

frf:
  excite: motor                   # unit torque at the drive motor
  responses: [motor, pinion, wheel, absorber]
  fmin: 1                         # Hz
  fmax: 2000                      # Hz
  log: true

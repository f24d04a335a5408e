# Regression config for issue 8 ("a design check passes when it should fail"): a 6-speed
# transmission (the paper's 5-speed with an overdrive 6th gear and axles stiffened to 16 kN*m/rad).
# In 6th gear the surging mode holds more strain energy in the clutch spring (47 %) than in the
# axles: its description is "driveline surging (clutch spring + axles / vehicle)". Selecting modes
# by splitting descriptions took that 12.9 Hz mode for `mode: clutch` and passed 'below 30 Hz'.
# By the modes' data the clutch mode of 6th is mode 2 at 59.3 Hz (the clutch leads no mode but
# the surging one there, and holds 42 % of mode 2), so the check fails. In 5th the clutch leads
# the 59.9 Hz mode and appears in the surging mode's brackets as the second group.
name: six_speed_trap
description: 6-speed manual transmission (paper's data plus an overdrive 6th), stiff axles

transmission:
  flywheel:
    inertia: 1.38e-1 kg*m^2
  clutch:
    hub_inertia: 5.76e-3 kg*m^2
    stiffness: 1838 N*m/rad
    stages:

      - {label: "1", stiffness: 60 N*m/rad, end_angle: 1.0 deg}
      - {label: "2", stiffness: 180 N*m/rad, end_angle: 3.0 deg}
      - {label: "3", stiffness: 595.8 N*m/rad, end_angle: 6.0 deg}
      - {label: "4", stiffness: 1838 N*m/rad}
  input_shaft:
    inertia: 3.10e-3 kg*m^2
    stiffness: 10000 N*m/rad
  output_shaft:
    inertia: 5.33e-3 kg*m^2
  mesh_stiffness: 2.7e8 N/m
  gears:
    1:
      input_radius: 18.30 mm
      output_radius: 63.20 mm
      output_inertia: 2.60e-3 kg*m^2
      loose_on: output
    2:
      input_radius: 29.51 mm
      output_radius: 51.99 mm
      output_inertia: 1.39e-3 kg*m^2
      loose_on: output
    3:
      input_radius: 35.50 mm
      output_radius: 46.01 mm
      input_inertia: 5.80e-4 kg*m^2
      loose_on: input
    4:
      input_radius: 41.95 mm
      output_radius: 39.55 mm
      input_inertia: 8.73e-4 kg*m^2
      loose_on: input
    5:
      input_radius: 45.92 mm
      output_radius: 35.58 mm
      output_inertia: 5.23e-4 kg*m^2
      loose_on: output
    6:
      input_radius: 48.60 mm
      output_radius: 32.90 mm
      output_inertia: 4.10e-4 kg*m^2
      loose_on: output
  reverse:
    input_radius: 16.36 mm
    idler_radius: 40.14 mm
    output_radius: 54.95 mm
    idler_inertia: 4.35e-4 kg*m^2
    output_inertia: 1.33e-3 kg*m^2
    loose_on: output
  final_drive:
    pinion_radius: 26.63 mm
    ring_radius: 103.37 mm
    mesh_stiffness: 2.7e8 N/m
  differential:
    inertia: 2.15e-2 kg*m^2
  axles:
    left:
      joint_inertia: 3.91e-3 kg*m^2
      joint_stiffness: 16000 N*m/rad
      shaft_stiffness: 16000 N*m/rad
    right:
      joint_inertia: 4.35e-3 kg*m^2
      joint_stiffness: 16000 N*m/rad
      shaft_stiffness: 16000 N*m/rad
  vehicle:
    inertia: 48.94 kg*m^2
    tire_inertia: 2.80e-1 kg*m^2
  engaged: 3
  watch: [6]

damping:
  modal: 0.05

checks:
  - {name: clutch mode in 5th, type: mode-frequency, mode: clutch, below: 30 Hz, engaged: 5}
  - {name: clutch mode in 6th, type: mode-frequency, mode: clutch, below: 30 Hz, engaged: 6}
  - {name: nothing is a flywheel mode, type: mode-frequency, mode: flywheel, below: 30 Hz}
  - {name: surging in 6th, type: mode-frequency, mode: surging, below: 30 Hz, engaged: 6}
  - {name: mode 2 in 6th, type: mode-frequency, mode: 2, above: 50 Hz, engaged: 6}

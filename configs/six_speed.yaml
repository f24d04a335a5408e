# Rear-wheel-drive passenger car (about 1500 kg, 3.0 L six-cylinder) with a 6-speed manual gearbox,
# written with the `transmission:` template: a first use of drivetrain on a driveline of one's own.
#
# Values are plausible textbook magnitudes, not the data of one vehicle:
# - overall ratios of a longitudinal 6-speed (4.23, 2.53, 1.67, 1.23, 1.00, 0.83, reverse 3.74)
#   and a 3.46 final drive; the template's two-shaft gearbox carries them as gear pairs on an
#   80 mm centre distance (R_in + R_out = 80 mm, R_out / R_in = the ratio);
# - loose wheels of 1st, 2nd, 5th, 6th and reverse on the output shaft, of 3rd and 4th on the input
#   shaft (each wheel's inertia ~ 0.5·m·R², steel discs 20-25 mm wide);
# - the flywheel DOF lumps the crankshaft and the flywheel (0.15 kg*m^2), the engine DOF of the
#   template; the clutch damper's drive stage is the linear clutch stiffness;
# - the vehicle's translational mass at the driven wheels, m·r² = 1500 kg · (0.31 m)², and the four
#   wheels with tires and brake discs (4 · 1.1 kg*m^2) lumped with it (paper Eq 3's I_v + I_t);
# - each rear axle is differential -k_j- joint -k_v- vehicle; k_v holds the half-shaft and the
#   tire's circumferential stiffness in series.
# The driveline surging mode rises from about 3.5 Hz in 1st to about 10.6 Hz in 6th.
name: six_speed
description: RWD car, 6-speed manual in the transmission template, 4th gear engaged

transmission:
  flywheel:
    inertia: 0.15 kg*m^2           # crankshaft, pistons and rods, flywheel with clutch cover
  clutch:
    hub_inertia: 5.0e-3 kg*m^2     # clutch disc and hub
    stiffness: 1300 N*m/rad        # drive stage of the disc damper
    damping: 0.5 N*m*s/rad         # friction-pack hysteresis as an equivalent dashpot
    stages:                        # disc damper: idle pre-damper, then the drive stage
      - {label: idle, stiffness: 40 N*m/rad, end_angle: 2.0 deg}
      - {label: drive, stiffness: 1300 N*m/rad}
  input_shaft:
    inertia: 3.0e-3 kg*m^2         # input shaft with its fixed wheels
    stiffness: 9000 N*m/rad        # hub spline to the gear cluster
  output_shaft:
    inertia: 6.0e-3 kg*m^2         # output shaft with flange (and the propeller shaft's front)
  mesh_stiffness: 3.0e8 N/m        # helical spur pair, along the line of action
  gears:
    1: {input_radius: 15.30 mm, output_radius: 64.70 mm, output_inertia: 3.2e-3 kg*m^2, loose_on: output}
    2: {input_radius: 22.66 mm, output_radius: 57.34 mm, output_inertia: 2.4e-3 kg*m^2, loose_on: output}
    3: {input_radius: 29.96 mm, output_radius: 50.04 mm, input_inertia: 4.5e-4 kg*m^2, loose_on: input}
    4: {input_radius: 35.87 mm, output_radius: 44.13 mm, input_inertia: 7.5e-4 kg*m^2, loose_on: input}
    5: {input_radius: 40.00 mm, output_radius: 40.00 mm, output_inertia: 9.0e-4 kg*m^2, loose_on: output}
    6: {input_radius: 43.72 mm, output_radius: 36.28 mm, output_inertia: 6.5e-4 kg*m^2, loose_on: output}
  reverse:                         # 15.5 mm -> idler -> 58 mm: 3.74
    input_radius: 15.50 mm
    idler_radius: 30.00 mm
    output_radius: 58.00 mm
    idler_inertia: 5.0e-4 kg*m^2
    output_inertia: 2.6e-3 kg*m^2
    loose_on: output
  final_drive:                     # hypoid rear axle, 90 / 26 = 3.46
    pinion_radius: 26 mm
    ring_radius: 90 mm
    mesh_stiffness: 6.0e8 N/m
  differential:
    inertia: 6.0e-2 kg*m^2         # ring gear, case and side gears (with the rear propeller shaft)
  axles:
    left:
      joint_inertia: 1.0e-2 kg*m^2 # inner CV joint and half-shaft
      joint_stiffness: 30000 N*m/rad
      shaft_stiffness: 9500 N*m/rad
    right:
      joint_inertia: 1.0e-2 kg*m^2
      joint_stiffness: 30000 N*m/rad
      shaft_stiffness: 9500 N*m/rad
  vehicle:
    inertia: 144 kg*m^2            # 1500 kg * (0.31 m)^2
    tire_inertia: 4.4 kg*m^2       # four wheels with tires and brake discs
  engaged: 4
  watch: [5]

damping:
  modal: 0.05

engine:                            # six-cylinder four-stroke: firing order 3
  cylinders: 6
  strokes: 4
  idle_rpm: 750
  max_rpm: 6500
  operating_rpm: [1500, 3000]

checks:
  # The surging mode rises with the gear: the powertrain inertia seen at the wheels falls as the
  # square of the overall ratio (14.6 in 1st, 2.87 in 6th).
  - {type: mode-frequency, mode: surging, above: 3 Hz, below: 4 Hz, engaged: 1}
  - {type: mode-frequency, mode: surging, above: 10 Hz, below: 11.5 Hz, engaged: 6}
  # The clutch mode stays below the firing order 3 at 1500 rpm (75 Hz) in every gear.
  - {type: mode-frequency, mode: clutch, above: 45 Hz, below: 65 Hz, engaged: 1}
  - {type: mode-frequency, mode: clutch, below: 65 Hz, engaged: 6}
  # Firing order 3 of the six-cylinder from 1500 to 3000 rpm (75-150 Hz) meets no mode within 10 %.
  - {type: order-clearance, order: 3, rpm: [1500, 3000], margin_percent: 10}
  # Above the clutch resonance the clutch damper isolates the gearbox: |TR_if| = |θ̇i/θ̇f| < 1.
  - {type: transmissibility, response: i, band: [80 Hz, 200 Hz], below: 1}

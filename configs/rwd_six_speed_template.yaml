# Rear-wheel-drive passenger car (about 1500 kg, 3.0 L six-cylinder) with a longitudinal 6-speed
# manual gearbox, written with the rear-wheel-drive template (`layout: rwd`): crank, flywheel,
# staged clutch, input shaft, headset to the countershaft, gear pairs to loose wheels on the main
# shaft, 5th as the direct gear, a propeller shaft in lumped elements, a hypoid rear axle, two
# half-shafts, two driven wheels with their tyres, and the vehicle.
#
# Values are plausible textbook magnitudes, not the data of one vehicle:
# - gear sizes from tooth counts on an 80 mm centre distance, r_i = a*z_i/(z1+z2) (pitch radii of
#   a pair; Shigley ch. 13). Headset 20/31 = 1.55; overall ratios 1st 38/14*1.55 = 4.21,
#   2nd 31/19*1.55 = 2.53, 3rd 27/25*1.55 = 1.67, 4th 23/29*1.55 = 1.23, 5th direct 1.00,
#   6th 0.53*1.55 = 0.82 (given as ratio and countershaft radius); reverse 3.74 through an idler;
# - final drive 45/13 = 3.46 (hypoid: teeth and the pinion's pitch radius; no centre distance);
# - inertias from m*r^2 of the parts (each loose wheel ~ 0.5*m*R^2, steel discs 20-25 mm wide);
# - the propeller shaft: a 75 mm x 2 mm steel tube, 1.4 m, G*Jp/L = 80 GPa*6.1e-7 m^4/1.4 m =
#   35 kN*m/rad, softened to 25 kN*m/rad by its joints and flex disc; 5.5 kg, 7e-3 kg*m^2;
# - the vehicle's translational mass at the driven wheels, m*r^2 = 1500 kg * (0.31 m)^2, with the
#   two non-driven wheels (2 * 1.1 kg*m^2); each tyre's circumferential stiffness (tread and
#   sidewall) links its wheel to the vehicle.
name: rwd_six_speed_template
description: RWD car, longitudinal 6-speed (5th direct) in the rwd template, 3rd gear engaged

transmission:
  layout: rwd
  crank:
    inertia: 0.06 kg*m^2           # crankshaft, pistons and rods (equivalent)
    stiffness: 3.0e5 N*m/rad       # crank nose to flywheel flange
  flywheel:
    inertia: 0.11 kg*m^2           # flywheel with clutch cover
  clutch:
    hub_inertia: 5.0e-3 kg*m^2     # clutch disc and hub
    stiffness: 1300 N*m/rad        # drive stage of the disc damper
    damping: 0.5 N*m*s/rad         # friction-pack hysteresis as an equivalent dashpot
    stages:                        # disc damper: idle pre-damper, then the drive stage
      - {label: idle, stiffness: 40 N*m/rad, end_angle: 2.0 deg}
      - {label: drive, stiffness: 1300 N*m/rad}
  input_shaft:
    inertia: 2.5e-3 kg*m^2         # input shaft with the headset pinion
    stiffness: 9000 N*m/rad        # hub spline to the headset pinion
  headset:
    teeth: [20, 31]                # constant mesh, 31.37 mm / 48.63 mm
    centre_distance: 80 mm
  countershaft:
    inertia: 4.5e-3 kg*m^2         # countershaft with the headset gear and its fixed wheels
  main_shaft:
    inertia: 5.0e-3 kg*m^2         # main shaft, synchronizer hubs and output flange
  mesh_stiffness: 3.0e8 N/m        # helical pair, along the line of action
  gears:
    1: {teeth: [14, 38], centre_distance: 80 mm, main_inertia: 3.2e-3 kg*m^2}
    2: {teeth: [19, 31], centre_distance: 80 mm, main_inertia: 2.2e-3 kg*m^2}
    3: {teeth: [25, 27], centre_distance: 80 mm, main_inertia: 1.4e-3 kg*m^2}
    4: {teeth: [29, 23], centre_distance: 80 mm, main_inertia: 9.0e-4 kg*m^2}
    5: {direct: true}              # input shaft locked to the main shaft: 1.00
    6: {ratio: 0.5294, counter_radius: 52.31 mm, main_inertia: 5.0e-4 kg*m^2}
  reverse:                         # 15.5 mm -> idler -> 37.4 mm on the main shaft: 1.55*2.41 = 3.74
    counter_radius: 15.5 mm
    idler_radius: 22 mm
    main_radius: 37.4 mm
    idler_inertia: 3.0e-4 kg*m^2
    main_inertia: 1.8e-3 kg*m^2
  propshaft:
    stiffness: 2.5e4 N*m/rad       # flange to flange, joints included
    inertia: 7.0e-3 kg*m^2         # tube, joints and centre bearing
    segments: 4                    # four lumped elements: three inner DOFs
  final_drive:
    teeth: [13, 45]                # hypoid, 3.46
    pinion_radius: 24 mm
    mesh_stiffness: 6.0e8 N/m
    pinion_inertia: 2.5e-3 kg*m^2  # pinion with companion flange
  differential:
    inertia: 6.0e-2 kg*m^2         # ring gear, case and side gears
  half_shafts:
    left: {stiffness: 9000 N*m/rad}   # half-shaft with its two CV joints
    right: {stiffness: 9000 N*m/rad}
  wheels:
    inertia: 1.1 kg*m^2            # each driven wheel with tyre and brake disc
    tyre_stiffness: 4.0e4 N*m/rad  # each tyre, wheel to vehicle
  vehicle:
    inertia: 146.4 kg*m^2          # 1500 kg * (0.31 m)^2 + 2 * 1.1 kg*m^2 (front wheels)
  engaged: 3
  watch: [4]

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
  # square of the overall ratio (4.21 * 3.46 = 14.6 in 1st, 0.82 * 3.46 = 2.84 in 6th).
  - {type: mode-frequency, mode: surging, above: 3 Hz, below: 4 Hz, engaged: 1}
  - {type: mode-frequency, mode: surging, above: 9 Hz, below: 11 Hz, engaged: 6}
  # The direct gear sits between 4th and 6th.
  - {type: mode-frequency, mode: surging, above: 8.2 Hz, below: 9.8 Hz, engaged: 5}
  # The clutch mode stays below the firing order 3 at 1500 rpm (75 Hz).
  - {type: mode-frequency, mode: clutch, above: 45 Hz, below: 60 Hz, engaged: 1}
  # Firing order 3 from 1500 to 3000 rpm (75-150 Hz) meets no mode within 10 %.
  - {type: order-clearance, order: 3, rpm: [1500, 3000], margin_percent: 10}
  # Above the clutch resonance the clutch damper isolates the gearbox: |TR_ie| = |θ̇i/θ̇e| < 1.
  - {type: transmissibility, response: i, band: [80 Hz, 200 Hz], below: 1}

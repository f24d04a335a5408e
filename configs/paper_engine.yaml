# ILLUSTRATIVE engine-order and rattle data on top of the paper's driveline (configs/paper.yaml,
# copied unchanged above the 'engine:' section). The paper gives no engine torque harmonics and
# no loose-wheel drag torques: every value marked "illustrative" below is a plausible figure for
# a 2-litre four-cylinder gasoline engine at wide-open throttle and a warm manual gearbox, chosen
# by us to exercise `drivetrain orders` (drag-torque criterion) and the self-consistent clutch
# amplitude of `clutch-sweep --amplitude`. They are not measurements; do not cite them.
#
# Yoon & Lee (2013), "Study on the Dynamic Characteristics of a Manual Transmission Using Linear
# Models", KSNVE: the front-wheel-drive 5-speed manual transmission of Fig 1, third gear engaged,
# fifth gear unloaded, single-mass flywheel. Every value cites the paper's table and symbol.
#
# Reading of the paper (where its text and tables disagree, the tables are what was computed):
# - Fig 1 / Sec 2.1: gears 1, 2, 5 and reverse have their fixed wheels on the input shaft and their
#   loose wheels (o1, o2, o5, or) on the output shaft; gears 3 and 4 have their fixed wheels on the
#   output shaft and their loose wheels (i3, i4) on the input shaft. Fixed wheels are lumped into
#   the shafts (Table 2 gives no inertia for them), so their inertias are left at 0.
# - Eq 3 lumps I_i3 with the input shaft: the synchronizer of the engaged third gear locks i3.
# - Sec 3.3 says I_fa = I_fb = 0.7 I_f; Table 5 (7.1, 22.9, 124 Hz) is reproduced only with
#   I_fb = 0.3 I_f, the two masses summing to I_f. We read the second 0.7 as a typo for 0.3.
# - Table 6: k_c3 and k_c4 are the third and fourth stages of the clutch damper (Fig 9).
name: paper_engine
description: Yoon & Lee (2013) driveline with illustrative engine harmonics and drag torques

transmission:
  flywheel:
    inertia: 1.38e-1 kg*m^2        # Table 2, I_f
  clutch:
    hub_inertia: 5.76e-3 kg*m^2    # Table 2, I_h
    stiffness: 1838 N*m/rad        # Table 1, k_C (= k_c4, the fourth stage, Table 6)
    stages:                        # Fig 9 shape; only k_c3 and k_c4 are printed (Table 6).
      # Stage 1-2 stiffnesses and every transition angle are illustrative, not from the paper.
      - {label: "1", stiffness: 60 N*m/rad, end_angle: 1.0 deg}
      - {label: "2", stiffness: 180 N*m/rad, end_angle: 3.0 deg}
      - {label: "3", stiffness: 595.8 N*m/rad, end_angle: 6.0 deg}   # Table 6, k_c3
      - {label: "4", stiffness: 1838 N*m/rad}                        # Table 6, k_c4
    measured_hz: 60                # Hz; Sec 3.4: "The simulation result of 59.0 Hz under the
                                   # assumption of kc3:kc4=10:90 was close to the measured
                                   # frequency of 60 Hz."
  input_shaft:
    inertia: 3.10e-3 kg*m^2        # Table 2, I_i
    stiffness: 10000 N*m/rad       # Table 1, k_i
  output_shaft:
    inertia: 5.33e-3 kg*m^2        # Table 2, I_o
  mesh_stiffness: 2.7e8 N/m        # Table 1, k_g
  gears:
    1:
      input_radius: 18.30 mm       # Table 3, R_i1
      output_radius: 63.20 mm      # Table 3, R_o1
      output_inertia: 2.60e-3 kg*m^2   # Table 2, I_o1
      loose_on: output
      backlash: 0.1 mm             # assumed, not the paper's (time domain only)
    2:
      input_radius: 29.51 mm       # Table 3, R_i2
      output_radius: 51.99 mm      # Table 3, R_o2
      output_inertia: 1.39e-3 kg*m^2   # Table 2, I_o2
      loose_on: output
      backlash: 0.1 mm             # assumed, not the paper's (time domain only)
    3:
      input_radius: 35.50 mm       # Table 3, R_i3
      output_radius: 46.01 mm      # Table 3, R_o3
      input_inertia: 5.80e-4 kg*m^2    # Table 2, I_i3
      loose_on: input
      backlash: 0.1 mm             # assumed, not the paper's (time domain only)
    4:
      input_radius: 41.95 mm       # Table 3, R_i4
      output_radius: 39.55 mm      # Table 3, R_o4
      input_inertia: 8.73e-4 kg*m^2    # Table 2, I_i4
      loose_on: input
      backlash: 0.1 mm             # assumed, not the paper's (time domain only)
    5:
      input_radius: 45.92 mm       # Table 3, R_i5
      output_radius: 35.58 mm      # Table 3, R_o5
      output_inertia: 5.23e-4 kg*m^2   # Table 2, I_o5
      loose_on: output
      backlash: 0.1 mm             # assumed, not the paper's (time domain only)
  reverse:
    input_radius: 16.36 mm         # Table 3, R_ir
    idler_radius: 40.14 mm         # Table 3, R_ri
    output_radius: 54.95 mm        # Table 3, R_or
    idler_inertia: 4.35e-4 kg*m^2  # Table 2, I_ri
    output_inertia: 1.33e-3 kg*m^2 # Table 2, I_or
    loose_on: output
    backlash: 0.1 mm               # assumed, not the paper's (time domain only)
  final_drive:
    pinion_radius: 26.63 mm        # Table 3, R_od
    ring_radius: 103.37 mm         # Table 3, R_d
    mesh_stiffness: 2.7e8 N/m      # Table 1, k_d
  differential:
    inertia: 2.15e-2 kg*m^2        # Table 2, I_d
  axles:
    left:
      joint_inertia: 3.91e-3 kg*m^2    # Table 2, I_jl
      joint_stiffness: 10000 N*m/rad   # Table 1, k_jl
      shaft_stiffness: 10000 N*m/rad   # Table 1, k_v1
    right:
      joint_inertia: 4.35e-3 kg*m^2    # Table 2, I_jr
      joint_stiffness: 10000 N*m/rad   # Table 1, k_jr
      shaft_stiffness: 10000 N*m/rad   # Table 1, k_v2
  vehicle:
    inertia: 48.94 kg*m^2          # Table 2, I_v
    tire_inertia: 2.80e-1 kg*m^2   # Table 2, I_t
  engaged: 3                       # Sec 1: third gear engaged
  watch: [5]                       # Sec 1: fifth gear unloaded, kept in the 6-DOF model (Eq 20)

dmf:                               # Sec 3.3, Fig 6, Table 5
  primary_fraction: 0.7            # I_fa = 0.7 I_f
  secondary_fraction: 0.3          # I_fb: text says 0.7 I_f; Table 5 needs 0.3 I_f (see top)
  stiffness: 562.1 N*m/rad         # k_f
  clutch_stiffness: 10000 N*m/rad  # k_C with a DMF

damping:
  modal: 0.05                      # Sec 2.2: 5 % modal damping on every mode (Eq 29)

frf:
  excite: f                        # Eq 30: unit harmonic torque at the engine (flywheel)
  responses: [f, h, i]             # Fig 5: |Y_ff|, |Y_hf|, |Y_if|
  fmin: 0.5
  fmax: 500

engine:                            # Sec 3.1: WOT at 1800 rpm; 4-cylinder four-stroke assumed
  cylinders: 4
  strokes: 4
  idle_rpm: 800
  max_rpm: 6000
  operating_rpm: [1800]
  idle: {mean_torque: 15 N*m, harmonic_scale: 0.3}  # assumed: at idle 0.3 of the WOT harmonics
  harmonics:                       # illustrative, 0-peak engine torque at the flywheel, WOT
    - order: 2                     # firing order: gas torque minus the reciprocating inertia torque
      table:                       # [rpm, torque]; the inertia part grows with speed squared
        - [800, 170 N*m]
        - [1800, 180 N*m]
        - [3000, 150 N*m]
        - [4500, 110 N*m]
        - [6000, 60 N*m]
    - order: 4
      amplitude: 40 N*m            # illustrative, constant

rattle:                            # Sec 3.1 criterion: gearbox (i) against engine (f; DMF: fa)
  drag_torques:                    # illustrative drag torques of the loose wheels, warm oil
    o1: 0.5 N*m                    # (the 6-DOF model keeps only o5; the others are skipped there)
    o2: 0.4 N*m
    o5: 0.3 N*m
    or: 0.3 N*m
    ri: 0.2 N*m
    i4: 0.3 N*m

simulate:                          # ASSUMED time-domain settings, not the paper's (issue 13)
  scenarios:
    wot: {kind: steady, rpm: 1800, mean_torque: 150 N*m}   # assumed WOT mean torque
    idle: {kind: idle, drag_factor: 3}  # at engine.idle, cold oil
  duration: 0.5                    # [s] simulated, settling included
  settle: 0.2                      # [s] discarded before the metrics
  method: auto                     # DP54-numba if numba is installed, else scipy RK45
  rtol: 1.0e-6
  contact_damping: 0.05            # mesh damping ratio in contact (the paper's 5 %, assumed)

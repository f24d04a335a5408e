# eaxle_open_diff.yaml (issue 20) with its differential locked: the same data, one switch
# (`locked: true`). The lock welds the left side gear to the case, so both sides and the case turn
# as one (0.04 + 2·0.002 kg·m²) and the spiders rest: the side-gear mode disappears and the static
# torque splits by the half-shafts' stiffnesses instead of 50/50.
name: eaxle_locked_diff
description: E-axle, motor -> locked differential -> unequal half-shafts -> wheels -> vehicle

network:
  inertias:
    - {name: motor, inertia: 0.05 kg*m^2, label: "e-motor rotor (referred to the case)"}
    - {name: case, inertia: 0.04 kg*m^2, label: "differential case with ring gear"}
    - {name: side_l, inertia: 0.002 kg*m^2, label: "left side gear"}
    - {name: side_r, inertia: 0.002 kg*m^2, label: "right side gear"}
    - {name: wheel_l, inertia: 1.2 kg*m^2, label: "left wheel"}
    - {name: wheel_r, inertia: 1.2 kg*m^2, label: "right wheel"}
    - {type: vehicle, name: vehicle, mass: 2100 kg, wheel_radius: 0.345 m}
  couplings:
    - {type: shaft, name: motor shaft, between: [motor, case], stiffness: 2e4 N*m/rad}
    - {type: shaft, name: left half-shaft, between: [side_l, wheel_l], stiffness: 9440 N*m/rad, group: half-shafts}
    - {type: shaft, name: right half-shaft, between: [side_r, wheel_r], stiffness: 4980 N*m/rad, group: half-shafts}
    - {type: shaft, name: left tyre, between: [wheel_l, vehicle], stiffness: 4e4 N*m/rad, group: tyres}
    - {type: shaft, name: right tyre, between: [wheel_r, vehicle], stiffness: 4e4 N*m/rad, group: tyres}
  gearsets:
    - type: differential
      name: diff
      case: case
      left: side_l
      right: side_r
      spiders: {count: 2, inertia: 1e-4 kg*m^2, ratio: 1.6}
      locked: true                # the differential lock: both sides turn with the case
  roles:
    engine: motor
    gearbox: case
    output: case
    vehicle: vehicle

# A front-wheel-drive car as a general network in 1st gear with a 4-stage clutch damper whose
# stop stage (2e5 N*m/rad) is stiffer than the crankshaft's torsion spring: the softening clutch
# mode crosses the crankshaft mode. Plausible magnitudes, not the data of one vehicle; used by
# tests/test_clutch_mode_selection.py and tests/test_damped_modes_config.py (issue 18, items 2,
# 3 and 7).
#
# Gearbox: input shaft -> 1st (14 mm pinion, 50 mm loose wheel) and 2nd (22 mm, 44 mm) on the
# output shaft; the 1st synchro welds its wheel to the output shaft. Final drive 16/64 mm.
name: staged_first_gear
description: FWD car in 1st gear with a 4-stage clutch damper

network:
  inertias:
    - {name: e, inertia: 0.06 kg*m^2, label: "crankshaft, pistons and rods"}
    - {name: f, inertia: 0.10 kg*m^2, label: "flywheel with clutch cover"}
    - {name: h, inertia: 4.0e-3 kg*m^2, label: "clutch disc and hub"}
    - {name: gi, inertia: 2.0e-3 kg*m^2, label: "input shaft with its pinions"}
    - {name: w1, inertia: 1.5e-3 kg*m^2, label: "1st loose wheel"}
    - {name: w2, inertia: 1.2e-3 kg*m^2, label: "2nd loose wheel"}
    - {name: os, inertia: 3.0e-3 kg*m^2, label: "output shaft with final drive pinion"}
    - {name: d, inertia: 5.0e-2 kg*m^2, label: "differential with ring gear"}
    - {name: wl, inertia: 0.9 kg*m^2, label: "left front wheel and tyre"}
    - {name: wr, inertia: 0.9 kg*m^2, label: "right front wheel and tyre"}
    - {name: v, inertia: 110 kg*m^2, label: "vehicle mass at the wheels, m*r^2"}
  couplings:
    - {type: shaft, name: crankshaft, between: [e, f], stiffness: 2.5e5 N*m/rad}
    - type: staged
      name: clutch
      between: [f, h]
      stages:
        - {label: idle, stiffness: 300 N*m/rad, end_angle: 1.5 deg}
        - {label: part, stiffness: 2500 N*m/rad, end_angle: 4 deg}
        - {label: drive, stiffness: 11000 N*m/rad, end_angle: 18 deg}
        - {label: stop, stiffness: 2.0e5 N*m/rad}
      operating_torque: 1500 N*m
      damping: 0.8 N*m*s/rad           # the damper's viscous part: a damper on a coupling
      group: clutch spring
    - {type: shaft, name: input shaft, between: [h, gi], stiffness: 1.0e4 N*m/rad}
    - {type: mesh, name: 1st gear, between: [gi, w1], radii: [14 mm, 50 mm], stiffness: 2.5e8 N/m, group: "mesh: 1st"}
    - {type: mesh, name: 2nd gear, between: [gi, w2], radii: [22 mm, 44 mm], stiffness: 2.5e8 N/m, group: "mesh: 2nd"}
    - {type: weld, name: synchro 1st, between: [w1, os]}
    - {type: weld, name: synchro 2nd, between: [w2, os]}
    - {type: mesh, name: final drive, between: [os, d], radii: [16 mm, 64 mm], stiffness: 5.0e8 N/m, group: final drive}
    - {type: shaft, name: left half-shaft, between: [d, wl], stiffness: 8000 N*m/rad, group: half-shafts}
    - {type: shaft, name: right half-shaft, between: [d, wr], stiffness: 8000 N*m/rad, group: half-shafts}
    - {type: shaft, name: left tyre, between: [wl, v], stiffness: 3.0e4 N*m/rad, group: tyres}
    - {type: shaft, name: right tyre, between: [wr, v], stiffness: 3.0e4 N*m/rad, group: tyres}
  gears:
    1: {couplings: [synchro 1st], label: first}
    2: {couplings: [synchro 2nd], label: second}
  engaged: 1
  roles:
    engine: e
    flywheel: f
    clutch: clutch
    gearbox: gi
    output: os
    vehicle: v

damping:
  modal: 0.03

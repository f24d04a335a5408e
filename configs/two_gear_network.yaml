# A rear-wheel-drive car (the layout of rwd_propshaft.yaml) written as a general network with two
# gears of its gearbox, 3rd and 4th, and a staged clutch damper. Plausible magnitudes, not the data
# of one vehicle (see rwd_propshaft.yaml for where they come from).
#
# Gearbox: input shaft -> headset (30/45 mm) -> countershaft, which carries the fixed wheels of 3rd
# (43 mm) and 4th (36 mm); they mesh with loose wheels on the main shaft (39 mm, 44 mm). A gear's
# synchronizer weld locks its loose wheel to the main shaft: `gears:` lists, for each gear, the
# couplings that exist only in it. In 3rd the 4th loose wheel spins on its mesh alone, and back.
# Overall gearbox ratios (input speed / main shaft speed): 3rd (45/30)*(39/43) = 1.360,
# 4th (45/30)*(44/36) = 1.833.
name: two_gear_network
description: RWD car as a network with 3rd and 4th gears and a staged clutch damper

network:
  inertias:
    - {name: e, inertia: 0.05 kg*m^2, label: "crankshaft, pistons and rods (equivalent)"}
    - {name: f, inertia: 0.12 kg*m^2, label: "flywheel with clutch cover"}
    - {name: h, inertia: 4.5e-3 kg*m^2, label: "clutch disc and hub"}
    - {name: gi, inertia: 2.5e-3 kg*m^2, label: "gearbox input shaft with headset pinion"}
    - {name: cs, inertia: 4.0e-3 kg*m^2, label: "countershaft with its fixed gears"}
    - {name: m3, inertia: 1.2e-3 kg*m^2, label: "3rd gear loose wheel on the main shaft"}
    - {name: m4, inertia: 1.0e-3 kg*m^2, label: "4th gear loose wheel on the main shaft"}
    - {name: os, inertia: 5.0e-3 kg*m^2, label: "main (output) shaft with flange"}
    - {name: p1, inertia: 4.0e-3 kg*m^2, label: "propeller shaft tube"}
    - {name: pn, inertia: 2.5e-3 kg*m^2, label: "final drive pinion with companion flange"}
    - {name: d, inertia: 6.0e-2 kg*m^2, label: "ring gear, differential case and side gears"}
    - {name: wl, inertia: 1.1 kg*m^2, label: "left rear wheel, tire and brake disc"}
    - {name: wr, inertia: 1.1 kg*m^2, label: "right rear wheel, tire and brake disc"}
    - {name: v, inertia: 144 kg*m^2, label: "vehicle mass at the driven wheels, m*r^2"}
  couplings:
    - {type: shaft, name: crankshaft, between: [e, f], stiffness: 3.0e5 N*m/rad}
    - type: staged                       # clutch disc damper: idle, drive and stop stages
      name: clutch
      between: [f, h]
      stages:
        - {label: idle, stiffness: 600 N*m/rad, end_angle: 2 deg, friction: 1 N*m}
        - {label: drive, stiffness: 1500 N*m/rad, end_angle: 8 deg, friction: 4 N*m}
        - {label: stop, stiffness: 6000 N*m/rad}
      preload: 5 N*m
      operating_torque: 100 N*m          # part load: inside the drive stage (20.9-178 N*m)
      damping: 0.5 N*m*s/rad
      group: clutch spring
    - {type: shaft, name: input shaft, between: [h, gi], stiffness: 8000 N*m/rad}
    - type: mesh                         # headset (constant mesh): 30 mm pinion, 45 mm gear
      name: headset
      between: [gi, cs]
      radii: [30 mm, 45 mm]
      stiffness: 3.0e8 N/m
      group: "mesh: headset"
    - type: mesh                         # 3rd: 43 mm fixed on the countershaft, 39 mm loose
      name: 3rd gear
      between: [cs, m3]
      radii: [43 mm, 39 mm]
      stiffness: 3.0e8 N/m
      group: "mesh: 3rd"
    - type: mesh                         # 4th: 36 mm fixed on the countershaft, 44 mm loose
      name: 4th gear
      between: [cs, m4]
      radii: [36 mm, 44 mm]
      stiffness: 3.0e8 N/m
      group: "mesh: 4th"
    - {type: weld, name: synchro 3rd, between: [m3, os]}
    - {type: weld, name: synchro 4th, between: [m4, os]}
    - {type: shaft, name: propshaft, between: [os, p1], stiffness: 2.0e4 N*m/rad, group: propeller shaft}
    - {type: shaft, name: pinion flange, between: [p1, pn], stiffness: 1.2e5 N*m/rad, group: propeller shaft}
    - type: mesh                         # hypoid final drive: 24.4 mm pinion, 95 mm ring (3.89)
      name: final drive
      between: [pn, d]
      radii: [24.4 mm, 95 mm]
      stiffness: 6.0e8 N/m
      group: final drive
    - {type: shaft, name: left half-shaft, between: [d, wl], stiffness: 9000 N*m/rad, group: half-shafts}
    - {type: shaft, name: right half-shaft, between: [d, wr], stiffness: 9000 N*m/rad, group: half-shafts}
    - {type: shaft, name: left tire, between: [wl, v], stiffness: 4.0e4 N*m/rad, group: tires}
    - {type: shaft, name: right tire, between: [wr, v], stiffness: 4.0e4 N*m/rad, group: tires}
  gears:
    3: {couplings: [synchro 3rd], label: third}
    4: {couplings: [synchro 4th], label: fourth}
  engaged: 3
  roles:
    engine: e
    flywheel: f
    clutch: clutch
    gearbox: gi
    output: os
    vehicle: v

damping:
  modal: 0.05

engine:
  cylinders: 4
  strokes: 4
  idle_rpm: 750
  max_rpm: 6500
  operating_rpm: [1500, 3000]
  harmonics:
    - {order: 2, amplitude: 60 N*m}

# A small truck-like driveline, not the paper's: a 3-speed main box on a countershaft, then a
# two-speed range (low through a range countershaft, high direct), a propshaft and one axle.
# Plausible magnitudes, not the data of one vehicle. Written to test that which wheels are loose
# comes from the engaged gear's topology: m3 is declared BEFORE the main shaft ms it is welded to
# in 3rd, and rl before the range output ro it is welded to in low range; and the 1st-gear wheel
# m1 outweighs the main shaft (0.04 against 0.03 kg*m^2), so in 1st it is the heaviest member of
# the welded group. Neither the first-declared nor the heaviest member makes a wheel loose.
#
# Main box: input shaft gi -> headset -> countershaft cs, whose fixed wheels mesh with the loose
# wheels m1, m2, m3 on the main shaft ms; a synchro weld locks the engaged one to ms.
# Range: ms -> range headset -> range countershaft rc -> loose wheel rl on the range output ro
# (low: rl welded to ro), or ms welded straight to ro (high), when rc and rl spin loose.
name: truck_range
description: truck-like main box and range, drag torques on the loose wheels

network:
  inertias:
    - {name: e, inertia: 1.2 kg*m^2, label: "13 L six-cylinder crankshaft (equivalent)"}
    - {name: f, inertia: 2.5 kg*m^2, label: "flywheel with clutch cover"}
    - {name: h, inertia: 0.05 kg*m^2, label: "clutch disc and hub"}
    - {name: gi, inertia: 0.03 kg*m^2, label: "input shaft with headset pinion"}
    - {name: cs, inertia: 0.06 kg*m^2, label: "countershaft with its fixed wheels"}
    - {name: m1, inertia: 0.040 kg*m^2, label: "1st loose wheel on the main shaft"}
    - {name: m2, inertia: 0.030 kg*m^2, label: "2nd loose wheel on the main shaft"}
    - {name: m3, inertia: 0.020 kg*m^2, label: "3rd loose wheel, declared before ms"}
    - {name: ms, inertia: 0.03 kg*m^2, label: "main shaft with range headset pinion"}
    - {name: rc, inertia: 0.05 kg*m^2, label: "range countershaft"}
    - {name: rl, inertia: 0.06 kg*m^2, label: "low-range loose wheel, declared before ro"}
    - {name: ro, inertia: 0.10 kg*m^2, label: "range output shaft with flange"}
    - {name: pp, inertia: 0.15 kg*m^2, label: "propeller shaft"}
    - {name: ax, inertia: 0.9 kg*m^2, label: "axle: pinion, ring gear and differential"}
    - {name: v, inertia: 9000 kg*m^2, label: "vehicle at the wheels, m*r^2"}
  couplings:
    - {type: shaft, name: crankshaft, between: [e, f], stiffness: 1.5e6 N*m/rad}
    - {type: shaft, name: clutch, between: [f, h], stiffness: 2.0e4 N*m/rad, group: clutch spring}
    - {type: shaft, name: input shaft, between: [h, gi], stiffness: 1.0e5 N*m/rad}
    - {type: mesh, name: headset, between: [gi, cs], radii: [50 mm, 75 mm], stiffness: 1.0e9 N/m}
    - {type: mesh, name: 1st gear, between: [cs, m1], radii: [40 mm, 110 mm], stiffness: 1.0e9 N/m}
    - {type: mesh, name: 2nd gear, between: [cs, m2], radii: [55 mm, 95 mm], stiffness: 1.0e9 N/m}
    - {type: mesh, name: 3rd gear, between: [cs, m3], radii: [70 mm, 80 mm], stiffness: 1.0e9 N/m}
    - {type: weld, name: synchro 1st, between: [m1, ms]}
    - {type: weld, name: synchro 2nd, between: [m2, ms]}
    - {type: weld, name: synchro 3rd, between: [m3, ms]}
    - {type: mesh, name: range headset, between: [ms, rc], radii: [45 mm, 90 mm], stiffness: 1.2e9 N/m}
    - {type: mesh, name: range low, between: [rc, rl], radii: [40 mm, 100 mm], stiffness: 1.2e9 N/m}
    - {type: weld, name: range synchro low, between: [rl, ro]}
    - {type: weld, name: range direct, between: [ms, ro]}
    - {type: shaft, name: propshaft, between: [ro, pp], stiffness: 6.0e4 N*m/rad}
    - {type: shaft, name: pinion flange, between: [pp, ax], stiffness: 2.0e5 N*m/rad}
    - {type: shaft, name: half-shafts and tyres, between: [ax, v], stiffness: 8.0e4 N*m/rad}
  gears:
    1L: {couplings: [synchro 1st, range synchro low], label: "1st, low range"}
    2L: {couplings: [synchro 2nd, range synchro low], label: "2nd, low range"}
    3L: {couplings: [synchro 3rd, range synchro low], label: "3rd, low range"}
    3H: {couplings: [synchro 3rd, range direct], label: "3rd, high range"}
  engaged: 3L
  roles:
    engine: e
    flywheel: f
    clutch: clutch
    gearbox: gi
    output: ro
    vehicle: v

damping:
  modal: 0.05

engine:
  cylinders: 6
  strokes: 4
  idle_rpm: 600
  max_rpm: 2000
  operating_rpm: [1200]
  harmonics:
    - {order: 3, amplitude: 200 N*m}

rattle:
  drag_torques:
    m1: 0.5 N*m
    m2: 0.5 N*m
    m3: 0.5 N*m
    rl: 0.5 N*m

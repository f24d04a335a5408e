# A heavy truck's driveline as a general network, written for the invariance tests (not the data
# of one vehicle; plausible magnitudes). Six-cylinder engine, staged clutch damper, a twin-
# countershaft gearbox reduced to one countershaft, three gears of its main section, a range
# section as a shaft, a propeller shaft, one driven axle. The loose wheels are declared before the
# main shaft that carries them when engaged (the declaration order once decided which DOF a
# welded group was named after, and so which drag torque applied).
name: truck_loose_first
description: truck network, loose wheels declared before their main shaft, drag torques

network:
  inertias:
    - {name: m3, inertia: 6.0e-3 kg*m^2, label: "3rd loose wheel on the main shaft"}
    - {name: m1, inertia: 9.0e-3 kg*m^2, label: "1st loose wheel on the main shaft"}
    - {name: m2, inertia: 7.0e-3 kg*m^2, label: "2nd loose wheel on the main shaft"}
    - {name: e, inertia: 1.6 kg*m^2, label: "crankshaft, pistons and rods"}
    - {name: f, inertia: 2.4 kg*m^2, label: "flywheel and clutch cover"}
    - {name: h, inertia: 0.05 kg*m^2, label: "clutch disc and hub"}
    - {name: gi, inertia: 0.02 kg*m^2, label: "input shaft with headset pinion"}
    - {name: cs, inertia: 0.06 kg*m^2, label: "countershaft with its fixed gears"}
    - {name: ms, inertia: 0.12 kg*m^2, label: "main shaft"}
    - {name: rg, inertia: 0.25 kg*m^2, label: "range section and output flange"}
    - {name: p1, inertia: 0.08 kg*m^2, label: "propeller shaft"}
    - {name: pn, inertia: 0.03 kg*m^2, label: "axle pinion"}
    - {name: d, inertia: 0.9 kg*m^2, label: "crown wheel and differential"}
    - {name: wl, inertia: 30 kg*m^2, label: "left wheel pair"}
    - {name: wr, inertia: 30 kg*m^2, label: "right wheel pair"}
    - {name: v, inertia: 8000 kg*m^2, label: "vehicle, m*r^2 at the driven axle"}
  couplings:
    - {type: weld, name: synchro 3rd, between: [m3, ms]}
    - {type: weld, name: synchro 1st, between: [m1, ms]}
    - {type: weld, name: synchro 2nd, between: [m2, ms]}
    - {type: shaft, name: crankshaft, between: [e, f], stiffness: 2.0e6 N*m/rad}
    - type: staged
      name: clutch
      between: [f, h]
      stages:
        - {label: idle, stiffness: 2000 N*m/rad, end_angle: 3 deg, friction: 5 N*m}
        - {label: drive, stiffness: 12000 N*m/rad, end_angle: 10 deg, friction: 20 N*m}
        - {label: stop, stiffness: 2.0e5 N*m/rad}
      operating_torque: 1000 N*m
      group: clutch damper
    - {type: shaft, name: input shaft, between: [h, gi], stiffness: 6.0e4 N*m/rad}
    - {type: mesh, name: headset, between: [gi, cs], radii: [40 mm, 60 mm], stiffness: 1.0e9 N/m}
    - {type: mesh, name: 1st, between: [cs, m1], radii: [30 mm, 90 mm], stiffness: 1.0e9 N/m}
    - {type: mesh, name: 2nd, between: [cs, m2], radii: [42 mm, 78 mm], stiffness: 1.0e9 N/m}
    - {type: mesh, name: 3rd, between: [cs, m3], radii: [52 mm, 68 mm], stiffness: 1.0e9 N/m}
    - {type: shaft, name: range, between: [ms, rg], stiffness: 1.5e5 N*m/rad}
    - {type: shaft, name: propshaft, between: [rg, p1], stiffness: 8.0e4 N*m/rad, group: propeller shaft}
    - {type: shaft, name: pinion shaft, between: [p1, pn], stiffness: 3.0e5 N*m/rad, group: propeller shaft}
    - {type: mesh, name: axle, between: [pn, d], radii: [40 mm, 190 mm], stiffness: 2.0e9 N/m}
    - {type: shaft, name: left half-shaft, between: [d, wl], stiffness: 1.2e5 N*m/rad, group: half-shafts}
    - {type: shaft, name: right half-shaft, between: [d, wr], stiffness: 1.2e5 N*m/rad, group: half-shafts}
    - {type: shaft, name: left tyres, between: [wl, v], stiffness: 6.0e5 N*m/rad, group: tyres}
    - {type: shaft, name: right tyres, between: [wr, v], stiffness: 6.0e5 N*m/rad, group: tyres}
  gears:
    1: {couplings: [synchro 1st]}
    2: {couplings: [synchro 2nd]}
    3: {couplings: [synchro 3rd]}
  engaged: 3
  roles:
    engine: e
    flywheel: f
    clutch: clutch
    gearbox: gi
    output: rg
    vehicle: v

damping:
  modal: 0.04

engine:
  cylinders: 6
  strokes: 4
  idle_rpm: 600
  max_rpm: 2200
  operating_rpm: [900, 1800]
  harmonics:
    - {order: 3, amplitude: 900 N*m}

rattle:
  drag_torques:
    m1: 1.0 N*m
    m2: 1.0 N*m
    m3: 1.0 N*m

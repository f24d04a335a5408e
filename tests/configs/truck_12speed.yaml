# A 12-speed AMT (splitter x 3 main gears x range) as a general network, for the tests of
# neutral and every-gear variants: the main shaft `ms` is joined to the rest only through
# gear couplings (synchro welds and the range couplings), so in neutral it turns on its own.
# Plausible magnitudes of a 40 t truck, not the data of one vehicle.
name: truck_12speed
network:
  inertias:
    - {name: e, inertia: 1.2 kg*m^2, label: crankshaft}
    - {name: f, inertia: 2.0 kg*m^2, label: flywheel}
    - {name: h, inertia: 0.03 kg*m^2, label: clutch hub}
    - {name: gi, inertia: 0.05 kg*m^2, label: input shaft with splitter hub}
    - {name: sl, inertia: 0.03 kg*m^2, label: splitter low wheel}
    - {name: sh, inertia: 0.025 kg*m^2, label: splitter high wheel}
    - {name: cs, inertia: 0.08 kg*m^2, label: countershaft}
    - {name: m1, inertia: 0.06 kg*m^2, label: 1st main wheel}
    - {name: m2, inertia: 0.05 kg*m^2, label: 2nd main wheel}
    - {name: m3, inertia: 0.04 kg*m^2, label: 3rd main wheel}
    - {name: ms, inertia: 0.12 kg*m^2, label: main shaft}
    - {name: rc, inertia: 0.05 kg*m^2, label: range countershaft}
    - {name: out, inertia: 0.06 kg*m^2, label: output flange}
    - {name: p, inertia: 0.1 kg*m^2, label: propshaft}
    - {name: d, inertia: 0.4 kg*m^2, label: axle differential}
    - {name: v, inertia: 6000.0 kg*m^2, label: vehicle}
  couplings:
    - {type: shaft, name: crankshaft, between: [e, f], stiffness: 1.5e6 N*m/rad}
    - {type: shaft, name: clutch, between: [f, h], stiffness: 2.0e4 N*m/rad}
    - {type: shaft, name: input shaft, between: [h, gi], stiffness: 1.0e5 N*m/rad}
    - {type: weld, name: split low, between: [gi, sl]}
    - {type: weld, name: split high, between: [gi, sh]}
    - {type: mesh, name: split low mesh, between: [sl, cs], radii: [40 mm, 70 mm], stiffness: 8e8 N/m}
    - {type: mesh, name: split high mesh, between: [sh, cs], radii: [48 mm, 62 mm], stiffness: 8e8 N/m}
    - {type: mesh, name: main 1, between: [cs, m1], radii: [30 mm, 95 mm], stiffness: 8e8 N/m}
    - {type: mesh, name: main 2, between: [cs, m2], radii: [45 mm, 80 mm], stiffness: 8e8 N/m}
    - {type: mesh, name: main 3, between: [cs, m3], radii: [60 mm, 65 mm], stiffness: 8e8 N/m}
    - {type: weld, name: synchro 1, between: [m1, ms]}
    - {type: weld, name: synchro 2, between: [m2, ms]}
    - {type: weld, name: synchro 3, between: [m3, ms]}
    - {type: mesh, name: range low, between: [ms, rc], radii: [30 mm, 90 mm], stiffness: 9e8 N/m}
    - {type: mesh, name: range out, between: [rc, out], radii: [40 mm, 40 mm], stiffness: 9e8 N/m}
    - {type: weld, name: range high, between: [ms, out]}
    - {type: shaft, name: propshaft, between: [out, p], stiffness: 3.0e4 N*m/rad}
    - {type: shaft, name: pinion, between: [p, d], stiffness: 6.0e4 N*m/rad}
    - {type: shaft, name: axles, between: [d, v], stiffness: 8.0e4 N*m/rad}
  gears:
    1: {couplings: [split low, synchro 1, range low]}
    2: {couplings: [split high, synchro 1, range low]}
    3: {couplings: [split low, synchro 2, range low]}
    4: {couplings: [split high, synchro 2, range low]}
    5: {couplings: [split low, synchro 3, range low]}
    6: {couplings: [split high, synchro 3, range low]}
    7: {couplings: [split low, synchro 1, range high]}
    8: {couplings: [split high, synchro 1, range high]}
    9: {couplings: [split low, synchro 2, range high]}
    10: {couplings: [split high, synchro 2, range high]}
    11: {couplings: [split low, synchro 3, range high]}
    12: {couplings: [split high, synchro 3, range high]}
  engaged: 1
  roles: {engine: e, flywheel: f, clutch: clutch, gearbox: gi, output: out, vehicle: v}
engine: {cylinders: 6, strokes: 4, idle_rpm: 600, max_rpm: 2000}

# A P2 hybrid: engine, flywheel, K0 clutch, e-machine rotor, and a 4-speed automatic whose
# gear stages are written as meshes and clutch welds. The intermediate member `pl1` is joined to
# the rest only through shift elements (gear couplings), so in neutral it turns
# on its own. Plausible magnitudes, not the data of one vehicle.
name: hybrid_p2
network:
  inertias:
    - {name: e, inertia: 0.15 kg*m^2, label: crankshaft}
    - {name: f, inertia: 0.10 kg*m^2, label: flywheel}
    - {name: k0, inertia: 0.01 kg*m^2, label: K0 clutch hub}
    - {name: em, inertia: 0.05 kg*m^2, label: e-machine rotor}
    - {name: ti, inertia: 0.01 kg*m^2, label: transmission input}
    - {name: pl1, inertia: 0.02 kg*m^2, label: first gearset member}
    - {name: to, inertia: 0.015 kg*m^2, label: transmission output}
    - {name: d, inertia: 0.05 kg*m^2, label: differential}
    - {name: v, inertia: 120 kg*m^2, label: vehicle}
  couplings:
    - {type: shaft, name: crankshaft, between: [e, f], stiffness: 4.0e5 N*m/rad}
    - {type: shaft, name: damper, between: [f, k0], stiffness: 1500 N*m/rad}
    - {type: weld, name: K0, between: [k0, em]}
    - {type: shaft, name: rotor shaft, between: [em, ti], stiffness: 3.0e4 N*m/rad}
    - {type: mesh, name: stage 1, between: [ti, pl1], radii: [25 mm, 75 mm], stiffness: 5e8 N/m}
    - {type: mesh, name: stage 2, between: [ti, pl1], radii: [35 mm, 60 mm], stiffness: 5e8 N/m}
    - {type: weld, name: C1, between: [pl1, to]}
    - {type: weld, name: C2, between: [pl1, ti]}
    - {type: mesh, name: stage 3, between: [ti, to], radii: [45 mm, 45 mm], stiffness: 5e8 N/m}
    - {type: mesh, name: stage 4, between: [ti, to], radii: [55 mm, 40 mm], stiffness: 5e8 N/m}
    - {type: mesh, name: final drive, between: [to, d], radii: [20 mm, 70 mm], stiffness: 6e8 N/m}
    - {type: shaft, name: half-shafts, between: [d, v], stiffness: 1.8e4 N*m/rad}
  gears:
    1: {couplings: [stage 1, C1]}
    2: {couplings: [stage 2, C1]}
    3: {couplings: [stage 3, C2]}
    4: {couplings: [stage 4, C2]}
  engaged: 2
  roles: {engine: e, flywheel: f, clutch: damper, gearbox: ti, output: to, vehicle: v}
engine: {cylinders: 4, strokes: 4, idle_rpm: 750, max_rpm: 6000}

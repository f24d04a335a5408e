# Test config for the DMF mode-shape figure (issue 18, item 4): not the paper's layout.
# The engine torque acts on a crank (kw) that is a DOF of its own, the DMF replaces the flywheel
# (sw) behind it, a loose gear (lg) hangs off the input shaft, a reduction (22/61 mm) and an
# axle with two wheels follow. Names are none of the paper's, and the inertias and couplings are
# declared in no order along the power path (the vehicle first, the flywheel last), so that a
# figure laid out by name or by declaration order shows it. Plausible magnitudes, no real car.
name: dmf_crank_branch
description: crank, DMF, a loose gear and a reduction, declared out of order

network:
  inertias:
    - {name: fz, inertia: 120 kg*m^2, label: vehicle at the wheels}
    - {name: rr, inertia: 0.9 kg*m^2, label: right wheel}
    - {name: lg, inertia: 8.0e-4 kg*m^2, label: loose gear meshing with the input shaft}
    - {name: aw, inertia: 6.0e-3 kg*m^2, label: output shaft}
    - {name: kw, inertia: 0.04 kg*m^2, label: crank}
    - {name: nb, inertia: 4.0e-3 kg*m^2, label: clutch hub}
    - {name: rl, inertia: 0.9 kg*m^2, label: left wheel}
    - {name: ew, inertia: 3.0e-3 kg*m^2, label: input shaft}
    - {name: dg, inertia: 0.05 kg*m^2, label: differential}
    - {name: sw, inertia: 0.11 kg*m^2, label: flywheel}
  couplings:
    - {type: shaft, name: tyre r, between: [rr, fz], stiffness: 3.5e4 N*m/rad, group: tyres}
    - {type: shaft, name: half r, between: [dg, rr], stiffness: 8000 N*m/rad, group: half-shafts}
    - type: mesh
      name: rattler
      between: [ew, lg]
      radii: [25 mm, 40 mm]
      stiffness: 2.0e8 N/m
      group: "mesh: loose"
    - {type: shaft, name: disc, between: [sw, nb], stiffness: 1400 N*m/rad, group: clutch spring}
    - {type: shaft, name: final, between: [aw, dg], stiffness: 2.5e4 N*m/rad, group: final drive}
    - {type: shaft, name: crank, between: [kw, sw], stiffness: 2.5e5 N*m/rad}
    - {type: shaft, name: half l, between: [dg, rl], stiffness: 8000 N*m/rad, group: half-shafts}
    - type: mesh
      name: reduction
      between: [ew, aw]
      radii: [22 mm, 61 mm]
      stiffness: 3.0e8 N/m
      group: "mesh: reduction"
    - {type: shaft, name: spline, between: [nb, ew], stiffness: 9000 N*m/rad}
    - {type: shaft, name: tyre l, between: [rl, fz], stiffness: 3.5e4 N*m/rad, group: tyres}
  roles:
    engine: kw
    flywheel: sw
    clutch: disc
    gearbox: ew
    vehicle: fz

dmf:
  replaces: sw
  clutch: disc
  primary_fraction: 0.55
  secondary_fraction: 0.45
  stiffness: 300 N*m/rad
  damping: 1 N*m*s/rad
  clutch_stiffness: 9000 N*m/rad

damping:
  modal: 0.05

frf:
  excite: kw
  responses: [kw, ew, dg]
  fmin: 0.5
  fmax: 500

engine:
  cylinders: 4
  strokes: 4
  idle_rpm: 800
  max_rpm: 6000
  operating_rpm: [2000]

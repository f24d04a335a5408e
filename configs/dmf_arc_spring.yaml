# A dual-mass flywheel with a two-stage arc spring on the rear-wheel-drive car of rwd_propshaft.yaml
# (the same network; see that file for where its values come from). The arc spring is soft for
# low torque (the first stage, to 30 deg) and stiffer beyond, where the inner springs engage; its
# preload and the friction of the springs in their channel are the hysteresis the time domain uses.
# The linear analyses (`drivetrain dmf`, `modes --dmf`, `orders --dmf`) take the tangent at the
# operating mean torque, and `clutch-sweep --dmf --clutch "dmf spring"` sweeps its two stages.
name: dmf_arc_spring
description: RWD car with a dual-mass flywheel whose arc spring has two stages

network:
  inertias:
    - {name: e, inertia: 0.05 kg*m^2, label: "crankshaft, pistons and rods (equivalent)"}
    - {name: f, inertia: 0.12 kg*m^2, label: "flywheel with clutch cover"}
    - {name: h, inertia: 4.5e-3 kg*m^2, label: "clutch disc and hub"}
    - {name: gi, inertia: 2.5e-3 kg*m^2, label: "gearbox input shaft with headset pinion"}
    - {name: cs, inertia: 4.0e-3 kg*m^2, label: "countershaft with its fixed gears"}
    - {name: c3, inertia: 6.0e-4 kg*m^2, label: "3rd gear on the countershaft"}
    - {name: m3, inertia: 1.2e-3 kg*m^2, label: "3rd gear on the main shaft (synchronized)"}
    - {name: os, inertia: 5.0e-3 kg*m^2, label: "main (output) shaft with flange"}
    - {name: p1, inertia: 4.0e-3 kg*m^2, label: "front propeller shaft tube and centre joint"}
    - {name: p2, inertia: 3.5e-3 kg*m^2, label: "rear propeller shaft tube and rear joint"}
    - {name: pn, inertia: 2.5e-3 kg*m^2, label: "final drive pinion with companion flange"}
    - {name: d, inertia: 6.0e-2 kg*m^2, label: "ring gear, differential case and side gears"}
    - {name: wl, inertia: 1.1 kg*m^2, label: "left rear wheel, tire and brake disc"}
    - {name: wr, inertia: 1.1 kg*m^2, label: "right rear wheel, tire and brake disc"}
    - {name: v, inertia: 144 kg*m^2, label: "vehicle mass at the driven wheels, m*r^2"}
  couplings:
    - type: shaft                        # crankshaft torsion, crank nose to flywheel flange
      name: crankshaft
      between: [e, f]
      stiffness: 3.0e5 N*m/rad
    - type: shaft                        # clutch disc damper springs (linearised main stage)
      name: clutch
      between: [f, h]
      stiffness: 1500 N*m/rad
      damping: 0.5 N*m*s/rad             # friction-pack hysteresis as an equivalent dashpot
      group: clutch spring
    - type: shaft                        # input shaft spline to headset pinion
      name: input shaft
      between: [h, gi]
      stiffness: 8000 N*m/rad
    - type: mesh                         # headset (constant mesh): 30 mm pinion, 45 mm gear
      name: headset
      between: [gi, cs]
      radii: [30 mm, 45 mm]
      stiffness: 3.0e8 N/m               # linear mesh stiffness along the line of action
      group: "mesh: headset"
    - type: weld                         # 3rd gear is fixed to the countershaft
      name: countershaft 3rd
      between: [cs, c3]
    - type: mesh                         # 3rd gear pair: 43 mm on the countershaft, 39 mm on the main shaft
      name: 3rd gear
      between: [c3, m3]
      radii: [43 mm, 39 mm]
      rigid: true                        # mesh far stiffer than the shafts below 500 Hz
    - type: weld                         # synchronizer locks 3rd gear to the main shaft
      name: synchro 3rd
      between: [m3, os]
    - type: shaft                        # front propeller shaft section (flex disc + tube)
      name: propshaft front
      between: [os, p1]
      stiffness: 4.0e4 N*m/rad
      group: propeller shaft
    - type: shaft                        # rear propeller shaft section (tube + universal joint)
      name: propshaft rear
      between: [p1, p2]
      stiffness: 4.0e4 N*m/rad
      group: propeller shaft
    - type: shaft                        # rear joint to pinion companion flange
      name: pinion flange
      between: [p2, pn]
      stiffness: 1.2e5 N*m/rad
      group: propeller shaft
    - type: mesh                         # hypoid final drive: 24.4 mm pinion, 95 mm ring (3.89)
      name: final drive
      between: [pn, d]
      radii: [24.4 mm, 95 mm]
      stiffness: 6.0e8 N/m
      group: final drive
    - type: shaft                        # left half-shaft with its two CV joints
      name: left half-shaft
      between: [d, wl]
      stiffness: 9000 N*m/rad
      group: half-shafts
    - type: shaft                        # right half-shaft with its two CV joints
      name: right half-shaft
      between: [d, wr]
      stiffness: 9000 N*m/rad
      group: half-shafts
    - type: shaft                        # left tire, circumferential stiffness to the road/vehicle
      name: left tire
      between: [wl, v]
      stiffness: 4.0e4 N*m/rad
      group: tires
    - type: shaft                        # right tire
      name: right tire
      between: [wr, v]
      stiffness: 4.0e4 N*m/rad
      group: tires
  roles:
    engine: e                            # excited by the engine torque
    flywheel: f                          # the inertia a dual-mass flywheel replaces
    clutch: clutch                       # the clutch spring (the coupling named clutch)
    gearbox: gi                          # gearbox side of rattle criteria
    output: os
    vehicle: v

dmf:                                     # dual-mass flywheel variant (`--dmf`, `drivetrain dmf`)
  replaces: f                            # the flywheel splits; the crank e keeps the engine torque
  clutch: clutch                         # with a DMF the clutch disc has no damper springs
  primary_fraction: 0.6                  # I_fa = 0.6 I_f, bolted to the crank (side of e)
  secondary_fraction: 0.4                # I_fb = 0.4 I_f, carries the clutch (side of h)
  stages:                                # two-stage arc spring, symmetric in drive and coast
    - {label: outer, stiffness: 250 N*m/rad, end_angle: 30 deg, friction: 3 N*m}
    - {label: inner, stiffness: 900 N*m/rad, friction: 8 N*m}
  preload: 2 N*m                         # spring preload in the channel
  operating_torque: 100 N*m              # part load: the outer stage (it ends at 130.9 N*m)
  damping: 1 N*m*s/rad                   # arc-spring friction as an equivalent dashpot
  clutch_stiffness: 10000 N*m/rad        # rigid clutch disc: only the hub splines and facings

damping:
  modal: 0.05                            # 5 % modal damping on the elastic modes (paper Eq 29)

frf:
  excite: e                              # unit torque at the crankshaft
  responses: [e, f, h, os, d]            # engine, flywheel, clutch hub, gearbox output, differential
  fmin: 0.5                              # Hz
  fmax: 500                              # Hz

engine:                                  # four-cylinder four-stroke: firing order 2
  cylinders: 4
  strokes: 4
  idle_rpm: 750
  max_rpm: 6500
  operating_rpm: [1500, 3000]

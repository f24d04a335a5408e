# A four-speed planetary automatic: a Simpson three-speed gear train (two simple sets on one sun:
# H. W. Simpson, US patent 2,856,794, 1958; the layout of the Chrysler TorqueFlite and GM
# Turbo-Hydramatic) behind an overdrive set (the layout of the Aisin-Warner A40D/A43D family).
# Teeth Z_s = 30, Z_r = 72 in all three sets (planets of 21 teeth); plausible inertias, not one
# transmission's data. Each gear is the set of shift elements engaged (Müller, Epicyclic Drive
# Trains, 1982; Naunheimer et al., Automotive Transmissions, 2nd ed., 2011, §6.4):
#   C0  overdrive direct clutch: OD sun to OD carrier      B0  overdrive brake: OD sun held
#   C1  forward clutch: intermediate shaft to front ring   C2  direct clutch: intermediate to sun
#   B2  second brake: sun held                             B3  low/reverse brake: rear carrier held
# Speed ratios (input/output), from Willis' relation in each set:
#   1st (C0 C1 B3)  (Z_s + 2·Z_r)/Z_r = 174/72 = 2.4167     2nd (C0 C1 B2) (Z_s + Z_r)/Z_r = 1.4167
#   3rd (C0 C1 C2)  1                                       4th (B0 C1 C2) Z_r/(Z_s + Z_r) = 0.7059
#   R   (C0 C2 B3)  −Z_r/Z_s = −2.4
name: simpson_4speed
description: Four-speed automatic - overdrive set + Simpson gear train, gears as shift elements

network:
  inertias:
    - {name: turbine, inertia: 0.06 kg*m^2, label: "torque converter turbine (lock-up closed)"}
    - {name: od_carrier, inertia: 4e-3 kg*m^2, label: "overdrive carrier on the input shaft"}
    - {name: od_sun, inertia: 1e-3 kg*m^2, label: "overdrive sun with C0 and B0 hubs"}
    - {name: intermediate, inertia: 8e-3 kg*m^2, label: "OD ring, intermediate shaft, C1/C2 drums"}
    - {name: front_ring, inertia: 6e-3 kg*m^2, label: "front ring gear (C1 hub)"}
    - {name: sun, inertia: 2.5e-3 kg*m^2, label: "common sun gear with the C2 drum"}
    - {name: output, inertia: 0.012 kg*m^2, label: "front carrier, rear ring and output shaft"}
    - {name: rear_carrier, inertia: 5e-3 kg*m^2, label: "rear carrier (B3 hub)"}
    - {name: load, inertia: 1.5 kg*m^2, label: "propshaft, axle and vehicle, referred to the output"}
  couplings:
    - {type: shaft, name: input shaft, between: [turbine, od_carrier], stiffness: 1.2e4 N*m/rad}
    - {type: shaft, name: output shaft, between: [output, load], stiffness: 3e4 N*m/rad}
    - {type: weld, name: C0, between: [od_sun, od_carrier]}
    - {type: weld, name: B0, between: [od_sun, ground]}
    - {type: weld, name: C1, between: [intermediate, front_ring]}
    - {type: weld, name: C2, between: [intermediate, sun]}
    - {type: weld, name: B2, between: [sun, ground]}
    - {type: weld, name: B3, between: [rear_carrier, ground]}
  gears:
    1: {couplings: [C0, C1, B3], label: first}
    2: {couplings: [C0, C1, B2], label: second}
    3: {couplings: [C0, C1, C2], label: third}
    4: {couplings: [B0, C1, C2], label: fourth (overdrive)}
    R: {couplings: [C0, C2, B3], label: reverse}
  engaged: 1
  gearsets:
    - type: planetary
      name: od
      sun: od_sun
      ring: intermediate
      carrier: od_carrier
      teeth: {sun: 30, ring: 72}
      module: 1.75 mm
      planets: {count: 3, mass: 0.08 kg, inertia: 1.2e-5 kg*m^2}
      rigid: true
    - type: planetary
      name: front
      sun: sun
      ring: front_ring
      carrier: output
      teeth: {sun: 30, ring: 72}
      module: 1.75 mm
      planets: {count: 3, mass: 0.08 kg, inertia: 1.2e-5 kg*m^2}
      rigid: true
    - type: planetary
      name: rear
      sun: sun
      ring: output
      carrier: rear_carrier
      teeth: {sun: 30, ring: 72}
      module: 1.75 mm
      planets: {count: 3, mass: 0.08 kg, inertia: 1.2e-5 kg*m^2}
      rigid: true
  roles:
    engine: turbine
    gearbox: output              # the gear train is rigid: output carries it in every gear
    output: output

# planetary_braked.yaml (issue 20) with flexible meshes: sun-planet and ring-planet stiffnesses
# of 5e8 N/m each, along the line of action at the pitch radii (pressure angle 0; with a pressure
# angle α the meshes act on the base radii r·cos α). Each planet's spin is a DOF of its own
# (the purely torsional model of Lin & Parker, J. Vib. Acoust. 121, 1999), so the planet mode
# appears with multiplicity N − 1 = 2 for the three planets.
name: planetary_flexible
description: Input -> sun of a ring-braked planetary with flexible meshes -> carrier -> output

network:
  inertias:
    - {name: input, inertia: 0.05 kg*m^2, label: "input (drive) inertia"}
    - {name: sun, inertia: 0.002 kg*m^2, label: "sun gear"}
    - {name: carrier, inertia: 0.02 kg*m^2, label: "planet carrier"}
    - {name: output, inertia: 0.5 kg*m^2, label: "output inertia"}
  couplings:
    - {type: shaft, name: input shaft, between: [input, sun], stiffness: 5000 N*m/rad}
    - {type: shaft, name: output shaft, between: [carrier, output], stiffness: 20000 N*m/rad}
  gearsets:
    - type: planetary
      name: ps
      sun: sun
      ring: ground                # braked
      carrier: carrier
      teeth: {sun: 30, ring: 90}
      module: 2 mm
      planets: {count: 3, mass: 0.5 kg, inertia: 3e-4 kg*m^2}
      sun_mesh: 5e8 N/m
      ring_mesh: 5e8 N/m
      pressure_angle: 0 deg
  roles:
    engine: input
    gearbox: sun
    output: output

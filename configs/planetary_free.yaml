# A free-ring planetary: the data of planetary_braked.yaml (issue 20), with the ring free
# (0.03 kg·m²) and a shaft of 8000 N·m/rad from the ring to a load of 0.2 kg·m². Nothing is
# grounded and the set has two degrees of freedom of its own (Willis,
# (Z_s + Z_r)·ω_c = Z_s·ω_s + Z_r·ω_r with Z_s = 30, Z_r = 90), so the driveline has two
# rigid-body motions: a power split. Rigid meshes.
name: planetary_free
description: Power split - input -> sun; carrier -> output; ring -> ring load

network:
  inertias:
    - {name: input, inertia: 0.05 kg*m^2, label: "input (drive) inertia"}
    - {name: sun, inertia: 0.002 kg*m^2, label: "sun gear"}
    - {name: carrier, inertia: 0.02 kg*m^2, label: "planet carrier"}
    - {name: ring, inertia: 0.03 kg*m^2, label: "ring gear"}
    - {name: output, inertia: 0.5 kg*m^2, label: "output inertia on the carrier"}
    - {name: ring_load, inertia: 0.2 kg*m^2, label: "load inertia on the ring"}
  couplings:
    - {type: shaft, name: input shaft, between: [input, sun], stiffness: 5000 N*m/rad}
    - {type: shaft, name: output shaft, between: [carrier, output], stiffness: 20000 N*m/rad}
    - {type: shaft, name: ring shaft, between: [ring, ring_load], stiffness: 8000 N*m/rad}
  gearsets:
    - type: planetary
      name: ps
      sun: sun
      ring: ring
      carrier: carrier
      teeth: {sun: 30, ring: 90}
      module: 2 mm
      planets: {count: 3, mass: 0.5 kg, inertia: 3e-4 kg*m^2}
      rigid: true
  roles:
    engine: input
    gearbox: carrier             # the gear set's DOF (the sun is rigidly tied to it)
    output: output

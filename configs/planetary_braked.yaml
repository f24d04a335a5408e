# A single planetary reduction with the ring braked (issue 20, the exact data of the acceptance
# checks; all SI). Module 2 mm, Z_s = 30, Z_r = 90: pitch radii r = m·z/2, so r_s = 30 mm,
# r_r = 90 mm, planets r_p = (r_r − r_s)/2 = 30 mm on r_c = (r_s + r_r)/2 = 60 mm.
# Willis with the ring at rest: ω_sun/ω_carrier = 1 + Z_r/Z_s = 4, both turning the same way;
# the planets spin at ω_p = −(r_c/r_p)·ω_c = −2·ω_c. Three planets of 0.5 kg and 3e-4 kg·m² each:
# their orbit adds N·m_p·r_c² = 3·0.5·0.06² = 5.4e-3 kg·m² to the carrier. Rigid meshes.
name: planetary_braked
description: Input -> sun of a ring-braked planetary (4:1) -> carrier -> output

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
      rigid: true
  roles:
    engine: input
    gearbox: carrier             # the gear set's DOF (the sun is rigidly tied to it)
    output: output

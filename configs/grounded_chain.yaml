# A clamped-free two-disc chain on a test bench: a stiff hub welded to the bed plate (ground),
# a quill shaft to an intermediate disc, a second shaft to an end disc. The end disc runs in
# bearings with a viscous drag to ground, and a viscous damper joins the intermediate disc to the
# bed plate. With no rigid-body mode, the undamped frequencies are those of
# ground -k1- J1 -k2- J2: omega^2 = a/2 -+ sqrt(a^2/4 - k1·k2/(J1·J2)), a = (k1+k2)/J1 + k2/J2.
name: grounded_chain
description: Clamped-free two-disc chain with a damper and bearing drag to ground

network:
  inertias:
    - {name: hub, inertia: 0.05 kg*m^2, label: "hub welded to the bed plate"}
    - {name: disc1, inertia: 0.20 kg*m^2, label: "intermediate disc"}
    - {name: disc2, inertia: 0.10 kg*m^2, label: "end disc", damping: 0.5 N*m*s/rad}
  couplings:
    - {type: weld, name: clamp, between: [hub, ground]}        # clamped: hub does not move
    - type: shaft                                              # quill shaft from geometry
      name: quill
      between: [hub, disc1]
      length: 400 mm
      outer_diameter: 30 mm
      shear_modulus: 80 GPa                                    # k = G·pi·D^4/(32·L) = 15.9 kN·m/rad
    - {type: shaft, name: end shaft, between: [disc1, disc2], stiffness: 8 kN*m/rad}
    - {type: damper, name: bed damper, between: [disc1, ground], damping: 2 N*m*s/rad}
  roles:
    engine: disc2

damping:
  modal: 0.02

frf:
  excite: disc2
  responses: [disc1, disc2]
  fmin: 1
  fmax: 200

# A steel tube clamped at one end and free at the other: the classic fixed-free torsional rod.
# Its own inertia is distributed along it (5 elements, consistent mass matrix). The exact natural
# frequencies are f_k = (2k - 1)·c/(4L) with c = sqrt(G/rho) (Rao, Vibration of Continuous
# Systems, 2007, §5.3): c = 3192 m/s, so 532 Hz, 1596 Hz, 2660 Hz ... for L = 1.5 m.
# The free end is a node without a disk (inertia 0): the tube elements give it its inertia.
name: clamped_tube_5
description: Fixed-free steel tube, distributed mass, 5 consistent elements

network:
  inertias:
    - {name: tip, inertia: 0, label: "free end of the tube (no disk)"}
  couplings:
    - type: shaft
      name: tube
      between: [ground, tip]      # 'ground' is the fixed frame: this end is clamped
      length: 1.5 m
      outer_diameter: 60 mm
      inner_diameter: 50 mm
      shear_modulus: 80 GPa       # steel
      density: 7850 kg/m^3
      elements: 5                 # internal nodes tube.1 ... tube.4
      mass: consistent            # or lumped (half of each element at each node)
  roles:
    engine: tip                   # the unit torque of the FRF acts at the free end

damping:
  modal: 0.01

frf:
  excite: tip
  responses: [tip, tube.4]        # internal nodes are DOFs like any other
  fmin: 10
  fmax: 5000
  log: true

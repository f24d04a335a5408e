transmission:
  flywheel: {inertia: 0.138 kg*m^2}
  clutch: {hub_inertia: 5.76e-3 kg*m^2, stiffness: 1838 N*m/rad}
  input_shaft: {inertia: 3.1e-3 kg*m^2, stiffness: 10000 N*m/rad}
  output_shaft: {inertia: 5.33e-3 kg*m^2}
  mesh_stiffness: 2.7e8 N/m
  gears:
    1: {input_radius: 18.3 mm, output_radius: 63.2 mm, output_inertia: 2.6e-3 kg*m^2, loose_on: output}
    2: {input_radius: 29.51 mm, output_radius: 51.99 mm, output_inertia: 1.39e-3 kg*m^2, loose_on: output}
  final_drive: {pinion_radius: 26.63 mm, ring_radius: 103.37 mm, mesh_stiffness: 2.7e8 N/m}
  differential: {inertia: 2.15e-2 kg*m^2}
  axles:
    left: {joint_inertia: 3.91e-3 kg*m^2, joint_stiffness: 10000 N*m/rad, shaft_stiffness: 10000 N*m/rad}
    right: {joint_inertia: 4.35e-3 kg*m^2, joint_stiffness: 10000 N*m/rad, shaft_stiffness: 10000 N*m/rad}
  vehicle: {inertia: 48.94 kg*m^2}
  engaged: 2
checks:
  - {type: transmissibility, response: i, at: 10 Hz, below: 1, engaged: 7}

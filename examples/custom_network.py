"""A driveline built in code, not from YAML: engine, clutch, a one-stage gearbox, a propshaft
and the vehicle, as model.Network of Inertia, Shaft and GearMesh elements."""

import sys
from pathlib import Path

import drivetrain_cli as dt

out = Path(sys.argv[1] if len(sys.argv) > 1 else "outputs/custom_network")
out.mkdir(parents=True, exist_ok=True)

network = dt.Network(
    name="test bench",
    inertias=(
        dt.Inertia("engine", 0.20, label="engine and flywheel"),
        dt.Inertia("hub", 0.004, label="clutch hub"),
        dt.Inertia("pinion", 0.002, label="gearbox input gear"),
        dt.Inertia("wheel", 0.010, label="gearbox output gear"),
        dt.Inertia("load", 2.5, label="dynamometer"),
    ),
    couplings=(
        dt.Shaft("clutch", "engine", "hub", stiffness=900.0, group="clutch"),
        dt.Shaft("input", "hub", "pinion", stiffness=2.0e4, group="input shaft"),
        dt.GearMesh("mesh", "pinion", "wheel", radius_a=0.025, radius_b=0.060, stiffness=3.0e8),
        dt.Shaft("propshaft", "wheel", "load", stiffness=5.0e3, group="propshaft"),
    ),
    roles={"engine": "engine", "gearbox": "pinion", "vehicle": "load"},
)
bench = dt.Driveline.from_network(network, damping=0.03)  # 3 % modal damping on every mode

modes = bench.modes()
print(modes.table())
modes.save(out / "modes.json")
modes.plot().savefig(out / "mode_shapes.png")
frf = bench.frf([f / 4 for f in range(4, 2001)], responses=["hub", "load"])  # 1-500 Hz
print(frf.table())
frf.plot().savefig(out / "frf.png")
frf.save(out / "frf.npz")

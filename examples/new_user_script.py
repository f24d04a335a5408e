"""The notebook user's script of issue 9, one line per step: load a config, pick the gear, solve
the modes, take the FRF with the config's own damping, then plot, tabulate and save."""

import sys
from pathlib import Path

import drivetrain_cli as dt

out = Path(sys.argv[1] if len(sys.argv) > 1 else "outputs/new_user_script")
out.mkdir(parents=True, exist_ok=True)

third = dt.load(Path(__file__).resolve().parents[1] / "configs" / "paper.yaml").variant(engaged=3)
modes = third.modes()  # natural frequencies and mode shapes
frf = third.frf(excite="f")  # unit torque at f; the config's damping, grid and responses
frf.plot().savefig(out / "frf.png")  # the CLI's figure
print(modes.table(), frf.table(), sep="\n")  # the CLI's tables
frf.save(out / "frf.json")  # read back with dt.load_results

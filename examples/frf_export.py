"""An FRF exported for other tools: CSV (units in the headers), JSON as ``--json`` prints it,
and the whole results object, which reads back with ``drivetrain_cli.load_results``."""

import json
import sys
from pathlib import Path

import numpy as np

import drivetrain_cli as dt

out = Path(sys.argv[1] if len(sys.argv) > 1 else "outputs/frf_export")
out.mkdir(parents=True, exist_ok=True)
car = dt.load(Path(__file__).resolve().parents[1] / "configs" / "rwd_propshaft.yaml")

frf = car.frf(np.geomspace(1.0, 400.0, 600), damping=0.04)  # overrides the config's grid, ζ
frf.to_csv(out / "frf.csv")  # frequency, |Y|, phase of Y, |TR|, phase of TR per response
(out / "frf.json").write_text(json.dumps(frf.to_dict()))  # the CLI's `frf --json` document
frf.save(out / "frf.npz")  # everything, exact: dt.load_results(out / "frf.npz")
if hasattr(frf, "to_uff"):  # UFF dataset 58 for NVH tools, where that export is installed
    frf.to_uff(out / "frf.uff")
back = dt.load_results(out / "frf.npz")
print(f"{len(frf.frequencies_hz)} frequencies, responses {', '.join(frf.shown)} -> {out}")
print(back.table())

"""Yoon & Lee (2013) in 20 lines: modes, the reduced model, the FRF and the dual-mass flywheel."""

import sys
from pathlib import Path

import drivetrain_cli as dt

out = Path(sys.argv[1] if len(sys.argv) > 1 else "outputs/paper_in_20_lines")
out.mkdir(parents=True, exist_ok=True)
paper = dt.load(Path(__file__).resolve().parents[1] / "configs" / "paper.yaml")

print(paper.modes().table())  # Table 4, 14-DOF column: natural frequencies and mode names
reduction = paper.reduce()  # Table 4 and Figs 4-5: the 6-DOF model against the 14-DOF one
print(reduction.table())
reduction.plot().savefig(out / "reduction_mobility.png")
paper.frf().plot().savefig(out / "frf.png")  # Eqs 29-32: unit torque at the flywheel
dmf = paper.variant(reduced=True).dmf()  # Table 5, Figs 7-8: single vs dual-mass flywheel
print(dmf.table())
dmf.plot().savefig(out / "dmf_transmissibility.png")
dmf.save(out / "dmf.json")  # the whole results object; dt.load_results() reads it back

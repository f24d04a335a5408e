"""Every forward gear of a 6-speed car: how the driveline surging mode moves with the ratio.

One loaded config, one variant per gear (``variant(engaged=g)``, gears as int or str); the
variants share one cache, so each is assembled and solved once.
"""

import csv
import sys
from pathlib import Path

import drivetrain_cli as dt

out = Path(sys.argv[1] if len(sys.argv) > 1 else "outputs/gear_sweep")
out.mkdir(parents=True, exist_ok=True)
car = dt.load(Path(__file__).resolve().parents[1] / "configs" / "six_speed.yaml")

rows = []
for gear in car.config.transmission.gears:
    modes = car.variant(engaged=gear).modes()
    surging = modes.select("surging")  # the one mode of that kind, or an error naming candidates
    other = next(k for k in range(modes.n_rigid, len(modes.omega)) if k != surging)
    rows.append(
        {
            "gear": gear,
            "surging [Hz]": round(float(modes.frequencies_hz[surging]), 3),
            "lowest other mode [Hz]": round(float(modes.frequencies_hz[other]), 3),
            "lowest other mode": modes.descriptions[other],
        }
    )
    modes.save(out / f"modes_gear{gear}.json")

with open(out / "gear_sweep.csv", "w", newline="") as handle:
    writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
    writer.writeheader()
    writer.writerows(rows)
for row in rows:
    print(", ".join(f"{k} {v}" for k, v in row.items()))

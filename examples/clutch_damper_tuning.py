"""Tune paper_engine's clutch damper against the drag criterion, and compare with its DMF.

Singh, Xie & Comparin (J. Sound Vib. 131, 1989): a loose wheel of inertia I held on its flank
by a drag torque T_d rattles where I·|θ̈| > T_d at the firing order. This script searches the
clutch spring k_C [N·m/rad] (log scale, 300-5000: below 300 the spring winds more than 0.5 rad,
29°, under the 150 N·m WOT torque, beyond a disc damper's travel) for the least worst ratio
I·|θ̈|/T_d over every loose wheel, every forward gear and both 800 and 1800 rpm under the
full-load harmonics (a min-max: a grid, then a bounded Brent search around its best), and sets
the DMF beside it. The config's idle operating point (``engine.idle``) is left out: at idle the
pre-damper stage that its 15 N·m loads is the spring, not k_C, and ``orders`` takes it there.

    python examples/clutch_damper_tuning.py [OUT]     # writes OUT/clutch_damper_tuning.json
"""

import json
import sys
from pathlib import Path

import numpy as np
from scipy.optimize import minimize_scalar

import drivetrain_cli as dt

CONFIG = Path(__file__).resolve().parents[1] / "configs" / "paper_engine.yaml"
LINE = "    stiffness: 1838 N*m/rad        # Table 1"
SPEEDS = (800.0, 1800.0)  # idle speed and 1800 rpm, both at full load
IDLE = "  idle: {mean_torque: 15 N*m, harmonic_scale: 0.3}"


def worst_ratios(driveline):
    """{gear: [worst I·|θ̈|/T_d at 800, at 1800 rpm]} over the loose wheels."""
    out = {}
    for gear in driveline.config.transmission.gears:
        found = driveline.variant(engaged=gear).orders(rpm=SPEEDS, points=2).variants[0]
        ratios = [wheel.inertia_torque / wheel.drag_torque for wheel in found.drag]
        out[gear] = [float(r) for r in np.max(ratios, axis=0)]
    return out


def with_clutch(stiffness, folder):
    """paper_engine with the clutch spring k_C [N·m/rad] (its text rewritten), without its
    idle point: 800 rpm is then at full load."""
    path = folder / "paper_engine_tuned.yaml"
    text = CONFIG.read_text().replace(LINE, f"    stiffness: {float(stiffness)!r} N*m/rad  #")
    text = text.replace(IDLE, "  # idle point left out:")
    path.write_text(text)
    return dt.load(path)


def worst(stiffness, folder):
    return max(max(v) for v in worst_ratios(with_clutch(stiffness, folder)).values())


def main(out):
    out.mkdir(parents=True, exist_ok=True)
    grid = np.geomspace(300.0, 5000.0, 13)
    values = [worst(k, out) for k in grid]
    k = int(np.argmin(values))
    lo, hi = np.log(grid[max(k - 1, 0)]), np.log(grid[min(k + 1, grid.size - 1)])
    found = minimize_scalar(lambda x: worst(float(np.exp(x)), out), bounds=(lo, hi),
                            method="bounded", options={"xatol": 1e-3})  # fmt: skip
    best = float(np.exp(found.x))
    smf = worst_ratios(with_clutch(best, out))
    dmf = worst_ratios(with_clutch(1838.0, out).variant(dmf=True))
    result = {
        "clutch_stiffness_n_m_rad": best,
        "smf_worst_ratio": max(max(v) for v in smf.values()),
        "smf_passes": all(max(v) < 1.0 for v in smf.values()),
        "smf": smf,
        "original_worst_ratio": worst(1838.0, out),
        "dmf_worst_ratio": max(max(v) for v in dmf.values()),
        "dmf_passes": all(max(v) < 1.0 for v in dmf.values()),
        "dmf": dmf,
        "speeds_rpm": list(SPEEDS),
    }
    (out / "clutch_damper_tuning.json").write_text(json.dumps(result, indent=2))
    print(f"clutch spring {best:.0f} N·m/rad: worst I·|θ̈|/T_d {result['smf_worst_ratio']:.2f} "
          f"(1838 N·m/rad: {result['original_worst_ratio']:.2f}); DMF: "
          f"{result['dmf_worst_ratio']:.2f}")  # fmt: skip
    for gear in smf:
        print(f"  gear {gear}: SMF 800 rpm {smf[gear][0]:.2f}, 1800 rpm {smf[gear][1]:.2f}; "
              f"DMF 800 rpm {dmf[gear][0]:.2f}, 1800 rpm {dmf[gear][1]:.2f}")  # fmt: skip


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("outputs") / "clutch_damper_tuning")

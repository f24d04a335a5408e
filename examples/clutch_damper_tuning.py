"""Tune paper_engine's clutch damper against the drag criterion, and compare with its DMF.

Singh, Xie & Comparin (J. Sound Vib. 131, 1989): a loose wheel of inertia I held on its flank
by a drag torque T_d rattles where I·|θ̈| > T_d at the firing order. This script asks ``tune``
for the clutch spring k_C [N·m/rad] (300-5000: below 300 the spring winds more than 0.5 rad,
29°, under the 150 N·m WOT torque, beyond a disc damper's travel) with the least worst ratio
I·|θ̈|/T_d (the objective ``orders.drag_ratio``) over every loose wheel, every driving gear and
both idle and 1800 rpm (a min-max, by SLSQP in epigraph form), recomputes that worst ratio
through ``orders`` in each gear, and sets the DMF beside it.

    python examples/clutch_damper_tuning.py [OUT]     # writes OUT/clutch_damper_tuning.json
"""

import json
import sys
from pathlib import Path

import numpy as np

import drivetrain_cli as dt
from drivetrain_cli.config.tune import TuneObjective

CONFIG = Path(__file__).resolve().parents[1] / "configs" / "paper_engine.yaml"
LINE = "    stiffness: 1838 N*m/rad        # Table 1"
SPEEDS = (800.0, 1800.0)  # idle and 1800 rpm
CLUTCH = "transmission.clutch.stiffness"


def worst_ratios(driveline):
    """{gear: [worst I·|θ̈|/T_d at idle, at 1800 rpm]} over the loose wheels."""
    out = {}
    for gear in driveline.config.transmission.gears:
        found = driveline.variant(engaged=gear).orders(rpm=SPEEDS, points=2).variants[0]
        ratios = [wheel.inertia_torque / wheel.drag_torque for wheel in found.drag]
        out[gear] = [float(r) for r in np.max(ratios, axis=0)]
    return out


def time_ratios(driveline):
    """{gear: [worst time-domain I·max|θ̈|/T_d in the idle scenario, in the WOT one at
    1800 rpm]} over the loose wheels: ``simulate``'s severity (the idle scenario's own, lower
    torque and cold-oil drag; WOT at 150 N·m)."""
    out = {}
    for gear in driveline.config.transmission.gears:
        ratios = []
        for scenario in ("idle", "wot"):
            run = driveline.variant(engaged=gear).simulate(scenario).runs[0]
            ratios.append(max(s.drag_ratio for s in run.severity if s.drag_ratio is not None))
        out[gear] = [float(r) for r in ratios]
    return out


def with_clutch(stiffness, folder):
    """paper_engine with the clutch spring k_C [N·m/rad] (its text rewritten)."""
    path = folder / "paper_engine_tuned.yaml"
    text = CONFIG.read_text().replace(LINE, f"    stiffness: {float(stiffness)!r} N*m/rad  #")
    path.write_text(text)
    return dt.load(path)


def worst(stiffness, folder):
    return max(max(v) for v in worst_ratios(with_clutch(stiffness, folder)).values())


def main(out):
    out.mkdir(parents=True, exist_ok=True)
    objective = TuneObjective(quantity="orders.drag_ratio", gears="all", speeds=list(SPEEDS))
    tuned = dt.load(CONFIG).tune({CLUTCH: (300.0, 5000.0)}, objective=objective)
    best = tuned.optimum[CLUTCH]
    smf = worst_ratios(with_clutch(best, out))
    dmf = worst_ratios(dt.load(CONFIG).variant(dmf=True))
    result = {
        "clutch_stiffness_n_m_rad": best,
        "tune_objective": tuned.objective,
        "tune_sensitivity": float(tuned.sensitivity[0]),
        "tune_active": list(tuned.active),
        "smf_worst_ratio": max(max(v) for v in smf.values()),
        "smf_passes": all(max(v) < 1.0 for v in smf.values()),
        "smf": smf,
        "original_worst_ratio": worst(1838.0, out),
        "dmf_worst_ratio": max(max(v) for v in dmf.values()),
        "dmf_passes": all(max(v) < 1.0 for v in dmf.values()),
        "dmf": dmf,
        "speeds_rpm": list(SPEEDS),
        "smf_time": time_ratios(with_clutch(best, out)),
        "dmf_time": time_ratios(dt.load(CONFIG).variant(dmf=True)),
    }
    (out / "clutch_damper_tuning.json").write_text(json.dumps(result, indent=2))
    print(f"clutch spring {best:.0f} N·m/rad: worst I·|θ̈|/T_d {result['smf_worst_ratio']:.2f} "
          f"(1838 N·m/rad: {result['original_worst_ratio']:.2f}); DMF: "
          f"{result['dmf_worst_ratio']:.2f}")  # fmt: skip
    print(f"tune's objective {tuned.objective:.4f}, d(ratio)/dk_C {tuned.sensitivity[0]:.3g} "
          f"per N·m/rad (finite differences at a min-max kink), {tuned.method}")  # fmt: skip
    for gear in smf:
        print(f"  gear {gear}: SMF idle {smf[gear][0]:.2f}, 1800 rpm {smf[gear][1]:.2f}; "
              f"DMF idle {dmf[gear][0]:.2f}, 1800 rpm {dmf[gear][1]:.2f}")  # fmt: skip
    print("time domain (simulate, idle scenario and WOT at 1800 rpm):")
    for gear, (a, b) in result["smf_time"].items():
        c, d = result["dmf_time"][gear]
        print(f"  gear {gear}: SMF idle {a:.2f}, WOT {b:.1f}; DMF idle {c:.2f}, WOT {d:.1f}")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("outputs") / "clutch_damper_tuning")

"""Tune paper_engine's clutch damper against the drag criterion, and compare with its DMF.

Singh, Xie & Comparin (J. Sound Vib. 131, 1989): a loose wheel of inertia I held on its flank
by a drag torque T_d rattles where I·|θ̈| > T_d at the firing order. This script asks ``tune``
for the clutch spring k_C [N·m/rad] (300-5000: below 300 the spring winds more than 0.5 rad,
29°, under the 150 N·m WOT torque, beyond a disc damper's travel) with the least worst ratio
I·|θ̈|/T_d (the objective ``orders.drag_ratio``) over every loose wheel, every driving gear and
both 800 and 1800 rpm under the full-load harmonics (a min-max, by SLSQP in epigraph form),
recomputes that worst ratio through ``orders`` in each gear, and sets the DMF beside it. For
``orders`` the config's idle operating point (``engine.idle``) is left out: at idle the
pre-damper stage that its 15 N·m loads is the spring, not k_C (``orders`` takes it there); the
time-domain runs keep it (the idle scenario runs at it).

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
SPEEDS = (800.0, 1800.0)  # idle speed and 1800 rpm, both at full load
IDLE = "  idle: {mean_torque: 15 N*m, harmonic_scale: 0.3}"
CLUTCH = "transmission.clutch.stiffness"


def worst_ratios(driveline):
    """{gear: [worst I·|θ̈|/T_d at 800, at 1800 rpm]} over the loose wheels."""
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


def with_clutch(stiffness, folder, full_load=False):
    """paper_engine with the clutch spring k_C [N·m/rad] (its text rewritten); ``full_load``
    leaves its idle point out, so that ``orders`` at 800 rpm is at full load."""
    path = folder / ("paper_engine_full_load.yaml" if full_load else "paper_engine_tuned.yaml")
    text = CONFIG.read_text().replace(LINE, f"    stiffness: {float(stiffness)!r} N*m/rad  #")
    if full_load:
        text = text.replace(IDLE, "  # idle point left out:")
    path.write_text(text)
    return dt.load(path)


def worst(stiffness, folder):
    return max(max(v) for v in worst_ratios(with_clutch(stiffness, folder, True)).values())


def main(out):
    out.mkdir(parents=True, exist_ok=True)
    objective = TuneObjective(quantity="orders.drag_ratio", gears="all", speeds=list(SPEEDS))
    tuned = with_clutch(1838.0, out, True).tune({CLUTCH: (300.0, 5000.0)}, objective=objective)
    best = tuned.optimum[CLUTCH]
    smf = worst_ratios(with_clutch(best, out, True))
    dmf = worst_ratios(with_clutch(1838.0, out, True).variant(dmf=True))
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
        print(f"  gear {gear}: SMF 800 rpm {smf[gear][0]:.2f}, 1800 rpm {smf[gear][1]:.2f}; "
              f"DMF 800 rpm {dmf[gear][0]:.2f}, 1800 rpm {dmf[gear][1]:.2f}")  # fmt: skip
    print("time domain (simulate, idle scenario and WOT at 1800 rpm):")
    for gear, (a, b) in result["smf_time"].items():
        c, d = result["dmf_time"][gear]
        print(f"  gear {gear}: SMF idle {a:.2f}, WOT {b:.1f}; DMF idle {c:.2f}, WOT {d:.1f}")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("outputs") / "clutch_damper_tuning")

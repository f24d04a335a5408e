"""The run-up (``simulate --ramp``, ``Driveline.run_up``): its speed bins share out the run's
impacts, and a model with nothing to rattle is refused with a message, on a driveline that is
not the paper's (the RWD propshaft car with a backlash on its hypoid final drive, at zero mean
torque so that the final drive rattles on both flanks)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from rwd_configs import rwd_config
from typer.testing import CliRunner

import drivetrain_cli as dt
from drivetrain_cli.cli import app

CONFIGS = Path(__file__).resolve().parents[1] / "configs"


def rwd_rattling(tmp_path: Path, backlash: bool = True) -> Path:
    """The RWD car with a 0.1 mm final-drive backlash, an order-2 torque and a 1000-1800 rpm
    run-up at 1000 rpm/s and zero mean torque, in 8 bins."""
    scenarios = (
        "    up: {kind: runup, rpm_range: [1000, 1800], ramp: 1000, mean_torque: 0 N*m, bins: 8}\n"
    )
    return rwd_config(tmp_path, scenarios, backlash=backlash, tail="  settle: 0.1\n")


def test_the_bins_share_out_the_impacts_of_the_run(tmp_path: Path) -> None:
    """Each bin counts the located impacts inside its own time window, so the bins' counts add
    up to the impacts of the whole steady part (counting every later impact in each bin, as a
    window that kept the whole run's events did, gives the first bin all of them)."""
    result = dt.load(rwd_rattling(tmp_path)).run_up()
    h = result.history
    assert h is not None and h.events is not None
    ev = h.events.after(h.settle)
    total = int(np.count_nonzero(ev.impact))
    assert total > 50  # the final drive rattles
    edges = np.linspace(*result.span, len(result.bins) + 1)
    times = h.settle + (edges - result.span[0]) / result.ramp
    counted = []
    for k, b in enumerate(result.bins):
        t0, t1 = times[k], times[k + 1]
        steps = h.t[(h.t >= t0) & (h.t <= t1)]
        in_bin = int(np.count_nonzero(ev.impact & (ev.times >= t0) & (ev.times < t1)))
        (w,) = b.wheels
        count = (w.impacts_per_s + w.coast_impacts_per_s) * (steps[-1] - steps[0])
        assert count == pytest.approx(in_bin, abs=1e-6)
        counted.append(in_bin)
    assert sum(counted) == total


def test_a_run_up_without_backlash_is_refused_with_a_message(tmp_path: Path) -> None:
    path = rwd_rattling(tmp_path, backlash=False)
    result = CliRunner().invoke(app, ["simulate", str(path), "--json", "--out", str(tmp_path)])
    assert result.exit_code == 2, result.output
    assert "has none: give the gears' backlash" in result.stderr
    assert not list(tmp_path.glob("*.csv")) and not (tmp_path / "runup.csv").exists()


def test_a_run_down_is_the_api_run_up_with_falling_speeds(tmp_path: Path) -> None:
    """``--ramp --rpm HI:LO`` runs down (the README's run-down): a negative ramp, bins from the
    high speed down, the JSON the API's (wall clock aside)."""
    path = rwd_rattling(tmp_path)
    args = ["simulate", str(path), "--ramp", "--rpm", "1800:1000", "--json", "--no-plots"]
    done = CliRunner().invoke(app, [*args, "--out", str(tmp_path / "o")])
    assert done.exit_code == 0, done.output
    cli = json.loads(done.stdout)
    api = json.loads(json.dumps(dt.load(path).run_up(rpm=(1800.0, 1000.0)).to_dict()))
    assert cli["ramp_rpm_per_s"] == -1000.0 and cli["rpm"] == sorted(cli["rpm"], reverse=True)
    assert cli["rpm"][0] == pytest.approx(1750.0)
    clock = ("real_time_factor", "timing_s")
    assert {k: v for k, v in cli.items() if k not in clock} == {
        k: v for k, v in api.items() if k not in clock
    }

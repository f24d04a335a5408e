"""Design checks on the user's drivelines of issue 8 (six_speed.yaml, rwd_propshaft.yaml): the
committed checks hold in `batch`, and a check that must fail does fail, naming the clutch mode."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from drivetrain_cli.analysis import solve_modes
from drivetrain_cli.cli import app
from drivetrain_cli.config import load
from drivetrain_cli.model import assemble

SIX, RWD = "configs/six_speed.yaml", "configs/rwd_propshaft.yaml"
runner = CliRunner()


def clutch_mode_of(path: str, engaged: str | None = None, dmf: bool = False) -> tuple[int, float]:
    """Index and frequency [Hz] of the clutch mode, computed here, not by the check: of the
    elastic modes above the surging mode (the lowest; in 6th gear it holds much clutch energy
    too), the one holding the largest share of its strain energy in the clutch shaft (the clutch
    role), as issue 8 reads the user's 6th gear."""
    network = load(path).network(engaged=engaged, dmf=dmf)
    modal = solve_modes(assemble(network))
    row = [s.name for s in modal.system.springs].index(network.roles["clutch"])
    above = modal.n_rigid + 1
    k = above + int(np.argmax(modal.energy_fractions[row, above:]))
    return k, float(modal.frequencies_hz[k])


def with_checks(tmp_path: Path, path: str, checks: str) -> Path:
    """``path`` with its checks: section replaced by ``checks``."""
    source = Path(path).read_text()
    config = tmp_path / Path(path).name
    config.write_text(source[: source.index("\nchecks:")] + "\nchecks:\n" + checks)
    return config


def run_check(config: Path) -> tuple[int, dict]:
    result = runner.invoke(app, ["check", str(config), "--json"])
    return result.exit_code, json.loads(result.stdout)


def test_the_committed_checks_hold_in_batch(tmp_path) -> None:
    junit = tmp_path / "checks.xml"
    result = runner.invoke(app, ["batch", "configs", "--junit", str(junit), "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    text = junit.read_text()
    for name in ("six_speed", "rwd_propshaft"):
        assert name in text
    assert "<failure" not in text and "<error" not in text


def test_surging_rises_from_first_to_sixth_gear() -> None:
    """The user's numbers: about 3.5 Hz in 1st, 10.6 Hz in 6th (issue 8)."""
    f = [solve_modes(assemble(load(SIX).network(engaged=g))).frequencies_hz[1] for g in "16"]
    assert f[0] == pytest.approx(3.51, abs=0.01) and f[1] == pytest.approx(10.63, abs=0.01)


def test_clutch_mode_below_30_hz_fails_in_first_gear(tmp_path) -> None:
    k, hz = clutch_mode_of(SIX, "1")
    config = with_checks(
        tmp_path, SIX, "  - {type: mode-frequency, mode: clutch, below: 30 Hz, engaged: 1}\n"
    )
    code, data = run_check(config)
    assert code == 1
    (check,) = data["checks"]
    assert check["status"] == "failed" and check["value"] == pytest.approx(hz, rel=1e-9)
    assert k == 2 and hz > 50.0


def test_clutch_mode_below_30_hz_fails_in_sixth_gear(tmp_path) -> None:
    """The user's check from the issue, on the user's kind of gearbox: the clutch mode of 6th
    gear is mode 2 near 50 Hz, not the 10.6 Hz surging mode."""
    k, hz = clutch_mode_of(SIX, "6")
    assert k == 2 and 45.0 < hz < 55.0
    config = with_checks(
        tmp_path, SIX, "  - {type: mode-frequency, mode: clutch, below: 30 Hz, engaged: 6}\n"
    )
    code, data = run_check(config)
    assert code == 1
    (check,) = data["checks"]
    assert check["status"] == "failed" and check["value"] == pytest.approx(hz, rel=1e-9)


def test_dmf_flywheel_mode_above_idle_firing_fails_on_rwd(tmp_path) -> None:
    """With the DMF on the flywheel f (not the crank), the DMF mode lies near 18 Hz."""
    config = with_checks(
        tmp_path, RWD, "  - {type: mode-frequency, mode: flywheel, above: 25 Hz, dmf: true}\n"
    )
    code, data = run_check(config)
    assert code == 1 and data["checks"][0]["status"] == "failed"
    assert data["checks"][0]["value"] < 25.0

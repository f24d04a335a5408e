"""`engaged: all` in `checks:`: the check runs in every gear and each gear reports on its own."""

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

runner = CliRunner()
SIX = "configs/six_speed.yaml"
GEARS = ["1", "2", "3", "4", "5", "6", "R"]  # 'all': the driving gears, not N


def clutch_mode_hz(gear: str) -> float:
    """The clutch mode computed here: of the elastic modes above the lowest, the one holding
    the largest share of its strain energy in the clutch coupling (as test_user_checks)."""
    network = load(SIX).network(engaged=gear)
    modal = solve_modes(assemble(network))
    row = [s.name for s in modal.system.springs].index(network.roles["clutch"])
    above = modal.n_rigid + 1
    return float(modal.frequencies_hz[above + int(np.argmax(modal.energy_fractions[row, above:]))])


def with_checks(tmp_path: Path, path: str, checks: str) -> Path:
    source = Path(path).read_text()
    config = tmp_path / Path(path).name
    config.write_text(source[: source.index("\nchecks:")] + "\nchecks:\n" + checks)
    return config


def test_every_gear_is_a_check_of_its_own(tmp_path: Path) -> None:
    config = with_checks(
        tmp_path, SIX, "  - {type: mode-frequency, mode: clutch, below: 53 Hz, engaged: all}\n"
    )
    result = runner.invoke(app, ["check", str(config), "--json"])
    checks = json.loads(result.stdout)["checks"]
    assert [c["name"][-9:] for c in checks] == [f"(gear {g})".rjust(9) for g in GEARS]
    for gear in ("1", "6"):  # the clutch mode computed here, not by the check
        (check,) = [c for c in checks if c["name"].endswith(f"(gear {gear})")]
        assert check["value"] == pytest.approx(clutch_mode_hz(gear), rel=1e-9)
    status = {c["name"][-2:-1]: c["status"] for c in checks}
    assert status["1"] == "failed" and status["6"] == "passed"  # 55.5 Hz and 49.7 Hz
    assert result.exit_code == 1
    junit = tmp_path / "checks.xml"
    runner.invoke(app, ["check", str(config), "--junit", str(junit)])
    text = junit.read_text()
    assert 'tests="7"' in text and text.count("<failure") == sum(
        c["status"] == "failed" for c in checks
    )


def test_engaged_all_needs_a_transmission(tmp_path: Path) -> None:
    path = tmp_path / "rig.yaml"
    source = Path("configs/test_rig.yaml").read_text()
    head = source[: source.index("\nchecks:")] if "\nchecks:" in source else source
    path.write_text(head + "\nchecks:\n  - {type: order-clearance, order: 2, rpm: [1000, 3000],"
                    " engaged: all}\n")  # fmt: skip
    result = runner.invoke(app, ["check", str(path)])
    assert result.exit_code == 2 and "transmission" in result.stderr
    assert "Traceback" not in result.stderr

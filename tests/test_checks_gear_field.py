"""`engaged: all` in `checks:` (issue 18): the driving gears (forward and R), never N, so that a
check of the driven driveline cannot turn into an error in neutral and hide a failing check;
each gear's row has its own name (also with `name:`) and a `gear` field in the table, the CSV
and the JSON. On configs/six_speed.yaml, not the paper's driveline."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from drivetrain_cli.cli import app
from drivetrain_cli.config import load
from drivetrain_cli.studies.gears import gear_table

SIX = "configs/six_speed.yaml"
runner = CliRunner()
CHECKS = """\
  - {type: mode-frequency, mode: surging, above: 1 Hz, engaged: all, name: surging above 1 Hz}
  - {type: mode-frequency, mode: clutch, below: 10 Hz, name: must fail}
"""


def six_speed_with(tmp_path: Path, checks: str) -> Path:
    source = Path(SIX).read_text()
    path = tmp_path / "six.yaml"
    path.write_text(source[: source.index("\nchecks:")] + "\nchecks:\n" + checks)
    return path


def test_all_means_the_driving_gears_and_the_failure_shows(tmp_path: Path) -> None:
    """Before: exit 2, "no mode is of kind 'surging'" in N, and eight rows all named
    'surging above 1 Hz'."""
    path = six_speed_with(tmp_path, CHECKS)
    result = runner.invoke(app, ["check", str(path), "--json"])
    assert result.exit_code == 1, result.output  # the failing check decides, no error
    checks = json.loads(result.stdout)["checks"]
    gears = ["1", "2", "3", "4", "5", "6", "R"]
    rows = checks[: len(gears)]
    assert [c["gear"] for c in rows] == gears
    assert [c["name"] for c in rows] == [f"surging above 1 Hz (gear {g})" for g in gears]
    assert all(c["status"] == "passed" for c in rows)
    # each row's value is that gear's surging mode, as `gears` finds it
    table = {r.gear: r for r in gear_table(load(path)).rows}
    for c in rows:
        assert c["value"] == pytest.approx(table[c["gear"]].hz(table[c["gear"]].surging), rel=1e-12)
    (last,) = checks[len(gears) :]
    own = load(path).config.transmission.engaged
    assert last["status"] == "failed" and last["gear"] == own  # the config's own gear
    assert len({c["name"] for c in checks}) == len(checks)


def test_the_gear_is_a_column_of_the_table_and_the_csv(tmp_path: Path) -> None:
    path = six_speed_with(tmp_path, CHECKS)
    result = runner.invoke(app, ["check", str(path)])
    assert result.exit_code == 1
    header = next(
        line for line in result.stdout.splitlines() if "check" in line and "status" in line
    )
    assert "gear" in header
    from drivetrain_cli.studies.checks import check_report

    loaded = load(path)
    columns = check_report(loaded).columns()
    own = loaded.config.transmission.engaged
    assert columns["gear"] == ["1", "2", "3", "4", "5", "6", "R", own]


def test_neutral_is_checked_only_when_asked(tmp_path: Path) -> None:
    """engaged: N still runs in neutral, and there the surging mode does not exist: an error
    at the check's line, as before."""
    checks = "  - {type: mode-frequency, mode: surging, above: 1 Hz, engaged: N}\n"
    path = six_speed_with(tmp_path, checks)
    result = runner.invoke(app, ["check", str(path), "--json"])
    assert result.exit_code == 2
    (check,) = json.loads(result.stdout)["checks"]
    assert check["status"] == "error" and check["gear"] == "N" and "surging" in check["message"]

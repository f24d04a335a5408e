"""Gears in general networks (issue 10, item 5): `gears:` names the couplings of each gear,
`engaged:` (or --engaged) picks one, neutral has none; every per-gear feature works as on the
template. Checked against a separately written network and the hand-computed ratio."""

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

TWO_GEAR = "configs/two_gear_network.yaml"
runner = CliRunner()


def single_gear(tmp_path: Path, keep: str, drop: str) -> Path:
    """The two-gear config written out by hand for one gear: no `gears:`, one synchro weld."""
    text = Path(TWO_GEAR).read_text()
    head, gears = text.split("  gears:\n", 1)
    rest = gears.split("  engaged: 3\n", 1)[1]
    lines = [ln for ln in head.splitlines() if f"name: {drop}," not in ln]
    assert len(lines) == len(head.splitlines()) - 1 and f"name: {keep}," in head
    path = tmp_path / f"only_{keep.replace(' ', '_')}.yaml"
    path.write_text("\n".join(lines) + "\n" + rest)
    return path


@pytest.mark.parametrize(
    ("gear", "keep", "drop"), [(3, "synchro 3rd", "synchro 4th"), (4, "synchro 4th", "synchro 3rd")]
)
def test_each_gear_is_the_separately_written_network(
    tmp_path: Path, gear: int, keep: str, drop: str
) -> None:
    geared = load(TWO_GEAR).network(engaged=gear)
    alone = load(single_gear(tmp_path, keep, drop)).network()
    a, b = assemble(geared), assemble(alone)
    assert a.dofs == b.dofs
    np.testing.assert_array_equal(a.M, b.M)
    np.testing.assert_array_equal(a.K, b.K)
    np.testing.assert_allclose(
        solve_modes(a).frequencies_hz, solve_modes(b).frequencies_hz, rtol=1e-12, atol=1e-9
    )
    assert f"engaged: {gear}" in geared.notes


@pytest.mark.parametrize(
    ("gear", "ratio"), [(3, (30 / 45) * (43 / 39)), (4, (30 / 45) * (36 / 44))]
)
def test_rigid_body_speed_ratio_of_each_gear(gear: int, ratio: float) -> None:
    """Main shaft / input shaft speed in the rigid-body mode: two counter-rotating meshes,
    (R_pinion/R_gear)·(R_fixed/R_loose), by hand from the radii."""
    system = assemble(load(TWO_GEAR).network(engaged=gear))
    modal = solve_modes(system)
    assert modal.n_rigid == 1
    phi = modal.shapes[:, 0]
    got = (system.selector("os") @ phi) / (system.selector("gi") @ phi)
    assert got == pytest.approx(ratio, rel=1e-12)


def test_neutral_has_no_gear_coupling() -> None:
    network = load(TWO_GEAR).network(engaged="N")
    names = {c.name for c in network.couplings}
    assert "synchro 3rd" not in names and "synchro 4th" not in names
    assert solve_modes(assemble(network)).n_rigid == 2


def test_gears_command_on_a_network() -> None:
    result = runner.invoke(app, ["gears", TWO_GEAR, "--json", "--no-plots"])
    assert result.exit_code == 0, result.output
    payload = json.loads(result.output)
    gears = [g["gear"] for g in payload["gears"]] if "gears" in payload else list(payload)
    assert gears[:3] == ["3", "4", "N"]


def test_bad_engaged_gear_lists_the_gears() -> None:
    result = runner.invoke(app, ["modes", TWO_GEAR, "--engaged", "5"])
    assert result.exit_code == 2
    assert "--engaged 5" in result.output and "allowed: 3, 4, N" in result.output


def test_gear_naming_an_unknown_coupling(tmp_path: Path) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(Path(TWO_GEAR).read_text().replace("[synchro 4th]", "[synchro 5th]"))
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 2
    assert "synchro 5th" in result.output and "network.gears.4.couplings.0" in result.output


def test_gears_without_engaged_are_refused(tmp_path: Path) -> None:
    path = tmp_path / "which.yaml"
    path.write_text(Path(TWO_GEAR).read_text().replace("  engaged: 3\n", ""))
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 2
    assert "say which is engaged: one of 3, 4, N" in result.output


def test_a_check_in_another_gear(tmp_path: Path) -> None:
    """checks' `engaged:` works on network gears; a DOF of that gear is accepted."""
    text = Path(TWO_GEAR).read_text() + (
        "checks:\n  - {type: mode-frequency, mode: surging, below: 20 Hz, engaged: 4}\n"
        "  - {type: mode-frequency, mode: surging, below: 20 Hz, engaged: 7}\n"
    )
    path = tmp_path / "checks.yaml"
    path.write_text(text)
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 2
    assert "checks.1.engaged" in result.output or "gear '7'" in result.output
    assert "checks.0" not in result.output

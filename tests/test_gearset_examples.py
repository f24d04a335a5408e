"""The example drivelines of issue 20 (not the acceptance data): a four-speed Simpson automatic
whose gears are sets of shift elements, and a power-split hybrid with an open differential.
Speed ratios against Willis' relation worked by hand, and the commands that run on them."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from drivetrain_cli.analysis.modal import kinematic_ratios, motion_basis
from drivetrain_cli.cli import app
from drivetrain_cli.config import load
from drivetrain_cli.model import assemble

runner = CliRunner()
SIMPSON = "configs/simpson_4speed.yaml"
HYBRID = "configs/power_split_hybrid.yaml"
ZS, ZR = 30, 72  # every set of the Simpson example


def _simpson_ratio(gear: str) -> float:
    """Input/output speed of each gear, by hand. Overdrive set (carrier in, ring out): C0 locks
    it 1:1, B0 holds its sun: ω_ring = (Z_s + Z_r)/Z_r·ω_c. Simpson train (sun common, front
    carrier = rear ring = output): 1st, C1 drives the front ring, B3 holds the rear carrier, so
    ω_s = −(Z_r/Z_s)·ω_out and (Z_s + Z_r)·ω_out = Z_s·ω_s + Z_r·ω_in; 2nd, B2 holds the sun;
    3rd, C1 + C2 lock it; R, C2 drives the sun against the held rear carrier."""
    overdrive = ZR / (ZS + ZR) if gear == "4" else 1.0  # input speed / intermediate speed
    simpson = {
        "1": (ZS + 2 * ZR) / ZR,
        "2": (ZS + ZR) / ZR,
        "3": 1.0,
        "4": 1.0,
        "R": -ZR / ZS,
    }[gear]
    return overdrive * simpson


@pytest.mark.parametrize("gear", ["1", "2", "3", "4", "R"])
def test_simpson_speed_ratios(gear: str) -> None:
    system = assemble(load(SIMPSON).network(engaged=gear))
    ratios = kinematic_ratios(system, "turbine")
    out = system.selector("output") @ ratios
    assert 1.0 / out == pytest.approx(_simpson_ratio(gear), rel=1e-12)
    assert system.rigid_modes.shape[1] == 1


def test_simpson_neutral_frees_the_train() -> None:
    """No shift element: the turbine's part keeps its own rigid-body motion and the gear train
    turns freely (two more motions), so there are more rigid-body modes than in any gear."""
    system = assemble(load(SIMPSON).network(engaged="N"))
    assert system.rigid_modes.shape[1] > 1


def test_hybrid_motions_follow_willis_and_the_final_drive() -> None:
    system = assemble(load(HYBRID).network())
    basis = motion_basis(system, "engine")
    assert basis.shape[1] == 2
    for motion in basis.T:
        node = dict(zip(system.nodes, system.T @ motion, strict=True))
        assert (30 + 78) * node["carrier"] == pytest.approx(
            30 * node["mg1"] + 78 * node["ring"], abs=1e-12
        )
        assert node["ring"] == pytest.approx(-node["case"] * 82.26 / 20, abs=1e-12)
        assert node["side_l"] + node["side_r"] == pytest.approx(2 * node["case"], abs=1e-12)
    engine_only = basis[:, 0]
    assert engine_only[system.index("vehicle")] == 0.0  # engine turns at standstill
    assert engine_only[system.index("mg1")] == pytest.approx((30 + 78) / 30, rel=1e-12)


@pytest.mark.parametrize("path", [SIMPSON, HYBRID])
@pytest.mark.parametrize(
    "command",
    [
        ["validate"],
        ["modes", "--no-plots"],
        ["frf", "--no-plots"],
        ["campbell", "--no-plots"],
        ["orders", "--no-plots", "--order", "2"],
        ["sensitivity"],
        ["export", "--state-space"],
    ],
    ids=lambda c: c[0],
)
def test_commands_run_on_the_examples(tmp_path: Path, path: str, command: list[str]) -> None:
    args = [command[0], path, *command[1:]]
    if command[0] != "validate":
        args += ["--out", str(tmp_path / "out")]
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.output


def test_a_tie_up_gear_is_refused_naming_the_smallest_loop(tmp_path: Path) -> None:
    """B2 (sun held) with B3 (rear carrier held) stops the output through the rear set and then
    the front ring through the front set: exit 2, naming those brakes and one planet's meshes of
    each set, not every constraint of the train."""
    text = Path(SIMPSON).read_text()
    text = text.replace(
        "    R: {couplings: [C0, C2, B3], label: reverse}\n",
        "    R: {couplings: [C0, C2, B3], label: reverse}\n"
        "    X: {couplings: [C0, C1, B2, B3], label: tie-up}\n",
    )
    path = tmp_path / "tie_up.yaml"
    path.write_text(text)
    result = runner.invoke(
        app, ["modes", str(path), "--engaged", "X", "--out", str(tmp_path / "o")]
    )
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    assert (
        "the constraints of 'B2', 'B3', 'front ring-planet 1', 'front sun-planet 1', "
        "'rear ring-planet 1', 'rear sun-planet 1' hold it at rest"
    ) in result.output
    assert not (tmp_path / "o").exists()

"""Negative mean torques (issue 18, regeneration): a coast-side or regenerating mean torque is
accepted wherever a mean torque is given, and every consumer winds the staged spring the other
way: the stage is picked by |T| with its sign, so the tangent at −T is the one at +T and the
operating angle is odd. On configs/two_gear_network.yaml (a staged clutch damper, not the
paper's driveline)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from drivetrain_cli.cli import app
from drivetrain_cli.config import loaded_from_data
from drivetrain_cli.config.simulate import Scenario
from drivetrain_cli.errors import ConfigError
from drivetrain_cli.model.variants import staged_curve

TWO_GEAR = "configs/two_gear_network.yaml"
runner = CliRunner()
# the clutch damper of TWO_GEAR by hand: idle 600 N·m/rad to 2°, drive 1500 to 8°, stop 6000,
# preload 5 N·m: the drive stage carries P + 600·2° = 25.9 to P + 600·2° + 1500·6° = 183 N·m
EDGES = (5.0 + 600 * math.radians(2), 5.0 + 600 * math.radians(2) + 1500 * math.radians(6))


def two_gear(operating: str | float, scenario: str | None = None) -> object:
    data = yaml.safe_load(Path(TWO_GEAR).read_text())
    (clutch,) = [c for c in data["network"]["couplings"] if c.get("name") == "clutch"]
    clutch["operating_torque"] = operating
    if scenario is not None:
        data["simulate"] = {"scenarios": {"coast": {"kind": "steady", "mean_torque": scenario}}}
    return loaded_from_data(data, "two_gear")


def test_a_scenario_takes_a_negative_mean_torque() -> None:
    """Before: "must be >= 0 N*m, got -30", while step_torque -30 was accepted."""
    assert Scenario(mean_torque="-30 N*m").mean_torque == -30.0
    assert Scenario(kind="tip", step_torque="-30 N*m").step_torque == -30.0
    with pytest.raises(ValueError, match="finite"):
        Scenario(mean_torque=-math.inf)


@pytest.mark.parametrize(("torque", "stiffness"), [(15.0, 600.0), (100.0, 1500.0), (200.0, 6000.0)])
def test_the_coast_side_picks_the_stage_by_magnitude(torque: float, stiffness: float) -> None:
    assert 5.0 < 15.0 < EDGES[0] < 100.0 < EDGES[1] < 200.0  # one torque in each stage
    drive = two_gear(f"{torque} N*m").network()
    coast = two_gear(f"{-torque} N*m").network()
    k = {c.name: getattr(c, "stiffness", None) for c in drive.couplings}
    k_coast = {c.name: getattr(c, "stiffness", None) for c in coast.couplings}
    assert k["clutch"] == k_coast["clutch"] == stiffness
    curve = staged_curve(coast)
    assert curve.operating_angle(-torque) == -curve.operating_angle(torque) != 0.0
    (note,) = [n for n in coast.notes if n.startswith("staged spring 'clutch'")]
    assert f"{-torque:g} N·m" in note and "coast side" in note
    assert not any("coast side" in n for n in drive.notes)


def test_the_time_model_winds_the_clutch_the_other_way() -> None:
    """The time model's tangent at the negative mean is the drive side's, taken at −δ_m."""
    from drivetrain_cli.studies.simulate import time_model

    models = {}
    for sign in (1.0, -1.0):
        loaded = two_gear("100 N*m", f"{sign * 100.0} N*m")
        scenario = loaded.config.simulate.scenarios["coast"]
        models[sign], _ = time_model(loaded, scenario)
    np.testing.assert_array_equal(models[1.0].K_tangent, models[-1.0].K_tangent)
    curve = staged_curve(two_gear("100 N*m").network())
    assert curve.operating_angle(-100.0) < 0.0


def test_validate_accepts_a_regenerating_config(tmp_path: Path) -> None:
    data = yaml.safe_load(Path(TWO_GEAR).read_text())
    (clutch,) = [c for c in data["network"]["couplings"] if c.get("name") == "clutch"]
    clutch["operating_torque"] = "-30 N*m"
    data["simulate"] = {"scenarios": {"regen": {"kind": "steady", "mean_torque": "-30 N*m"}}}
    path = tmp_path / "regen.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 0, result.output
    assert "coast side" in " ".join(result.stdout.split())


def test_an_infinite_operating_torque_is_still_refused() -> None:
    with pytest.raises(ConfigError, match="operating_torque"):
        two_gear(-math.inf)

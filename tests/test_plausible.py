"""Plausibility warnings: allowed values that are probably unit slips, naming the unit meant."""

from __future__ import annotations

import warnings
from pathlib import Path

import pytest
from typer.testing import CliRunner

from drivetrain_cli.cli import app
from drivetrain_cli.config import load

ROOT = Path(__file__).parents[1]
runner = CliRunner()
NET = """network:
  inertias:
    - {name: e, inertia: 0.1 kg*m^2}
    - {name: g, inertia: 0.01}
    - {name: w, inertia: 0.02}
    - {name: v, inertia: 100}
  couplings:
    - {type: shaft, between: [e, g], stiffness: 1000}
    - {type: mesh, between: [g, w], radii: [15 mm, 30 mm], stiffness: 3e8}
    - {type: shaft, between: [w, v], stiffness: 1000}
  roles: {engine: e, vehicle: v}
"""


def said(tmp_path: Path, text: str) -> list[str]:
    path = tmp_path / "p.yaml"
    path.write_text(text)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        load(path)
    return [str(w.message).removeprefix(f"{tmp_path}/") for w in caught]


def test_the_base_network_is_plausible(tmp_path: Path) -> None:
    assert said(tmp_path, NET) == []


def test_bare_gear_radius_in_mm(tmp_path: Path) -> None:
    """A radius of 15.3 written bare is 15.3 m: the warning says 15.3 mm, and the mesh ratio."""
    found = said(tmp_path, NET.replace("radii: [15 mm, 30 mm]", "radii: [15.3, 30 mm]"))
    assert len(found) == 2
    assert found[0].startswith("p.yaml:9: network.couplings.1.radii.0: 15.3 (a bare number, so ")
    assert "probably 15.3 mm?" in found[0]
    assert found[1].startswith("p.yaml:9: network.couplings.1.radii: mesh 'mesh g-w' has a speed")
    assert "1:510" in found[1] and "(15.3 mm?)" in found[1]


def test_mesh_ratio_beyond_one_to_twenty(tmp_path: Path) -> None:
    found = said(tmp_path, NET.replace("radii: [15 mm, 30 mm]", "radii: [10 mm, 210 mm]"))
    assert len(found) == 1 and "speed ratio of 1:21 " in found[0]
    assert said(tmp_path, NET.replace("radii: [15 mm, 30 mm]", "radii: [10 mm, 200 mm]")) == []


def test_template_gear_radius_bare(tmp_path: Path) -> None:
    text = (
        (ROOT / "configs" / "paper.yaml")
        .read_text()
        .replace("input_radius: 18.30 mm", "input_radius: 18.30")
    )
    found = said(tmp_path, text)
    assert any(
        "transmission.gears.1.input_radius: 18.3 (a bare number, so 18.3 m)" in f
        and "probably 18.3 mm?" in f
        for f in found
    )
    assert any("mesh 'mesh 1' has a speed ratio" in f for f in found)


@pytest.mark.parametrize(
    ("inertia", "says"),
    [
        (
            "15000",
            "15000 kg*m^2 is above 10000 kg*m^2, implausible for a driveline part; "
            "probably 15000 kg*mm^2?",
        ),
        ("2e-8", "2e-08 kg*m^2 is below 1e-06 kg*m^2"),
        (
            "'20000 kg*m^2'",
            "20000 kg*m^2 is above 10000 kg*m^2, implausible for a driveline part; check the unit",
        ),
    ],
)
def test_inertia_outside_range(tmp_path: Path, inertia: str, says: str) -> None:
    found = said(tmp_path, NET.replace("inertia: 0.02}", f"inertia: {inertia}}}"))
    assert len(found) == 1
    assert found[0].startswith(f"p.yaml:5: network.inertias.2.inertia: {says}")


def test_vehicle_sized_inertia_on_the_vehicle_role(tmp_path: Path) -> None:
    assert said(tmp_path, NET.replace("inertia: 100}", "inertia: 20000}")) == []
    no_role = NET.replace("inertia: 100}", "inertia: 20000}").replace(", vehicle: v", "")
    assert len(said(tmp_path, no_role)) == 1


def test_bare_angle_in_degrees(tmp_path: Path) -> None:
    text = (
        (ROOT / "configs" / "paper.yaml")
        .read_text()
        .replace("end_angle: 6.0 deg", "end_angle: 6.0")
    )
    found = said(tmp_path, text)
    assert len(found) == 1
    assert "transmission.clutch.stages.2.end_angle: 6 (a bare number, so 6 rad)" in found[0]
    assert "probably 6 deg?" in found[0]


def test_warnings_never_fail_a_run_and_json_stays_clean(tmp_path: Path) -> None:
    path = tmp_path / "p.yaml"
    path.write_text(NET.replace("radii: [15 mm, 30 mm]", "radii: [15.3, 30 mm]"))
    result = runner.invoke(
        app, ["frf", str(path), "--json", "--no-plots", "--out", str(tmp_path / "o")]
    )
    assert result.exit_code == 0
    import json

    json.loads(result.stdout)
    assert "warning: " + str(path) + ":9: network.couplings.1.radii.0: 15.3" in result.stderr
    check = runner.invoke(app, ["validate", str(path)])
    assert check.exit_code == 0
    assert "valid, with 2 warning(s) on stderr" in check.stdout


@pytest.mark.parametrize("name", ["paper_engine", "rwd_propshaft", "checks_example", "test_rig"])
def test_the_walk_finds_every_quantity_written_with_a_unit(name: str) -> None:
    """Every '<number> <unit>' string of a committed config is a field the warnings look at."""
    import re

    import yaml

    from drivetrain_cli.config.plausible import quantity_leaves

    data = yaml.safe_load((ROOT / "configs" / f"{name}.yaml").read_text())

    def strings(node: object, path: tuple[str, ...]) -> list[tuple[str, ...]]:
        if isinstance(node, dict):
            return [p for k, v in node.items() for p in strings(v, (*path, str(k)))]
        if isinstance(node, list):
            return [p for k, v in enumerate(node) for p in strings(v, (*path, str(k)))]
        number_unit = isinstance(node, str) and re.fullmatch(r"[-+0-9.eE]+ ?[A-Za-z*/^0-9]+", node)
        return [path] if number_unit and path[0] not in ("name", "description") else []

    config = load(ROOT / "configs" / f"{name}.yaml").config
    found = set(quantity_leaves(config))
    written = strings(data, ())
    assert written and set(written) <= found, set(written) - found

"""Neutral and every-gear variants of networks (issue 18, "Failures that stop the user").

A range-splitter 12-speed whose main shaft is joined only through gear couplings, and a P2
hybrid whose gearset member `pl1` is joined only through shift elements: in neutral those DOFs
turn on their own (a rigid-body mode each), and every command runs. A gear that cannot be built
is reported for that gear, naming it, and never breaks the others. Non-paper drivelines only.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from drivetrain_cli.analysis import solve_modes
from drivetrain_cli.api import Driveline
from drivetrain_cli.cli import app
from drivetrain_cli.config import build, load, loaded_from_data, references
from drivetrain_cli.errors import ConfigError, ConfigWarning
from drivetrain_cli.model import assemble
from drivetrain_cli.studies.gears import gear_table

TRUCK = "tests/configs/truck_12speed.yaml"
HYBRID = "tests/configs/hybrid_p2.yaml"
runner = CliRunner()


def with_drag(tmp_path: Path) -> Path:
    """The truck with a drag torque on the 1st-gear wheel: in 1st it is welded to the main
    shaft, so the load looks for the gears where it turns on its own, building them all."""
    path = tmp_path / "truck_drag.yaml"
    path.write_text(Path(TRUCK).read_text() + "rattle:\n  drag_torques: {m1: 1 N*m}\n")
    return path


def test_truck_load_looks_at_every_gear(tmp_path: Path) -> None:
    """Before: the load stopped with "DOF 'ms' is not connected to anything" (neutral)."""
    with pytest.warns(ConfigWarning) as caught:
        loaded = load(with_drag(tmp_path))
    assert [w.message.field for w in caught] == ["rattle.drag_torques.m1"]
    loose = [f"gear {k}" for k in range(1, 13) if k not in (1, 2, 7, 8)] + ["neutral"]
    assert str(caught[0].message).endswith(f"it turns on its own in: {', '.join(loose)}")
    assert loaded.warnings[0].line is not None


def parts_by_hand(network) -> list[set[str]]:
    """Connected parts of a network's DOF graph by a union-find written here (dampers do not
    join), for counting rigid-body modes independently of the assembly."""
    parent = {n: n for n in network.names}

    def root(n: str) -> str:
        while parent[n] != n:
            n = parent[n]
        return n

    for c in network.couplings:
        if "ground" not in (c.a, c.b) and type(c).__name__ != "Damper":
            parent[root(c.a)] = root(c.b)
    groups: dict[str, set[str]] = {}
    for n in network.names:
        groups.setdefault(root(n), set()).add(n)
    return list(groups.values())


def test_truck_neutral_main_shaft_turns_on_its_own() -> None:
    network = load(TRUCK).network(engaged="N")
    assert network.isolated == ("ms",)
    parts = parts_by_hand(network)
    assert {"ms"} in parts and len(parts) == 4  # engine+input, countershaft group, ms, output
    modal = solve_modes(assemble(network))
    assert modal.n_rigid == len(parts)
    # the main shaft's own rigid-body mode moves it alone, mass-normalised: 1/sqrt(J_ms)
    k = modal.system.dofs.index("ms")
    alone = [j for j in range(modal.n_rigid) if abs(modal.shapes[k, j]) > 1e-12]
    assert len(alone) == 1
    shape = modal.shapes[:, alone[0]]
    assert abs(shape[k]) == pytest.approx(1.0 / np.sqrt(0.12), rel=1e-12)
    assert np.count_nonzero(np.abs(shape) > 1e-12) == 1
    assert any("ms turn(s) on their own" in n for n in network.notes)


@pytest.mark.filterwarnings(
    "ignore:.*'m1' is welded to its shaft:drivetrain_cli.errors.ConfigWarning"
)
@pytest.mark.parametrize("command", ["modes", "frf", "campbell", "gears"])
def test_truck_commands_run(command: str, tmp_path: Path) -> None:
    """Before: every command stopped with "DOF 'ms' is not connected to anything" (file and
    line null), because a drag torque's reference check built the neutral variant."""
    path = with_drag(tmp_path)
    result = runner.invoke(
        app, [command, str(path), "--json", "--no-plots", "--out", str(tmp_path)]
    )
    assert result.exit_code == 0, result.output
    assert "error" not in json.loads(result.stdout)


def test_truck_gears_every_row_solved() -> None:
    table = gear_table(load(TRUCK))
    assert [r.gear for r in table.rows] == [*(str(k) for k in range(1, 13)), "N"]
    assert all(r.problem is None for r in table.rows)
    assert [r.n_rigid for r in table.rows] == [1] * 12 + [4]
    # the 12 overall ratios give 12 different surging modes
    surging = [r.hz(r.surging) for r in table.rows[:12]]
    assert len(set(np.round(surging, 9))) == 12


def test_hybrid_gears_runs_and_matches_each_gear() -> None:
    """Before: `gears` stopped on 'pl1' while every --engaged 1..4 ran."""
    loaded = load(HYBRID)
    table = gear_table(loaded)
    assert [r.gear for r in table.rows] == ["1", "2", "3", "4", "N"]
    for row in table.rows:
        alone = solve_modes(assemble(loaded.network(engaged=row.gear)))
        np.testing.assert_allclose(row.frequencies_hz, alone.frequencies_hz, rtol=1e-12, atol=0)
    neutral = loaded.network(engaged="N")
    assert neutral.isolated == ("pl1",)
    assert table.rows[-1].n_rigid == len(parts_by_hand(neutral)) == 3


def test_neutral_is_invariant_under_order_and_names() -> None:
    """Permuting the inertias and couplings and renaming every DOF changes no frequency."""
    data = yaml.safe_load(Path(TRUCK).read_text())
    base = solve_modes(assemble(loaded_from_data(data, "a").network(engaged="N")))
    net = data["network"]
    names = [i["name"] for i in net["inertias"]]
    rename = {n: f"x{k}_{n[::-1]}" for k, n in enumerate(names)}
    net["inertias"] = [{**i, "name": rename[i["name"]]} for i in net["inertias"]][::-1]
    net["couplings"] = [
        {**c, "between": [rename[e] for e in c["between"]]} for c in net["couplings"]
    ][::-1]
    net["roles"] = {k: rename.get(v, v) for k, v in net["roles"].items()}
    other = loaded_from_data(data, "b").network(engaged="N")
    assert other.isolated == (rename["ms"],)
    moved = solve_modes(assemble(other))
    assert moved.n_rigid == base.n_rigid == 4
    np.testing.assert_allclose(moved.frequencies_hz, base.frequencies_hz, rtol=1e-10, atol=1e-9)


def test_a_dof_with_no_coupling_in_any_gear_is_still_refused(tmp_path: Path) -> None:
    text = (
        Path(HYBRID)
        .read_text()
        .replace("    - {name: v,", "    - {name: lost, inertia: 0.01 kg*m^2}\n    - {name: v,")
    )
    path = tmp_path / "lost.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError, match="'lost' is not connected to anything") as caught:
        load(path)
    assert caught.value.line is not None and caught.value.field == "network.inertias.8"


def locked_gear_5(tmp_path: Path) -> Path:
    """The hybrid with a 5th gear whose rigid 1:1 mesh and two shift elements lock."""
    text = Path(HYBRID).read_text()
    text = text.replace(
        "    4: {couplings: [stage 4, C2]}\n",
        "    4: {couplings: [stage 4, C2]}\n    5: {couplings: [stage 5, C1, C2]}\n",
    )
    text = text.replace(
        "    - {type: mesh, name: final drive,",
        "    - {type: mesh, name: stage 5, between: [ti, to], radii: [50 mm, 50 mm], rigid: true}\n"
        "    - {type: mesh, name: final drive,",
    )
    path = tmp_path / "hybrid_5.yaml"
    path.write_text(text)
    return path


def test_a_gear_that_cannot_be_built_is_its_own_row(tmp_path: Path) -> None:
    path = locked_gear_5(tmp_path)
    result = runner.invoke(
        app, ["gears", str(path), "--json", "--no-plots", "--out", str(tmp_path)]
    )
    assert result.exit_code == 0, result.output
    rows = {g["gear"]: g for g in json.loads(result.stdout)["gears"]}
    assert list(rows) == ["1", "2", "3", "4", "5", "N"]
    problem = rows["5"]["problem"]
    assert problem.startswith(f"{path}:") and "gear 5:" in problem
    for name in ("stage 5", "C1", "C2", "ti", "pl1", "to"):
        assert f"-{name}-" in problem or f" {name} " in problem
    assert rows["5"]["modes"] == [] and rows["5"]["n_rigid"] is None
    good = {r.gear: r for r in gear_table(load(HYBRID)).rows}
    for gear in ("1", "2", "3", "4", "N"):
        assert rows[gear]["problem"] is None
        got = [m["frequency_hz"] for m in rows[gear]["modes"]]
        want = good[gear].frequencies_hz[good[gear].n_rigid :]
        np.testing.assert_allclose(got, want, rtol=1e-12)
    table = runner.invoke(app, ["gears", str(path), "--no-plots", "--out", str(tmp_path)])
    assert table.exit_code == 0 and "gear 5 could not be built" in table.output


def test_the_locked_gear_alone_is_a_located_error(tmp_path: Path) -> None:
    path = locked_gear_5(tmp_path)
    result = runner.invoke(
        app, ["modes", str(path), "--engaged", "5", "--json", "--out", str(tmp_path)]
    )
    assert result.exit_code == 2 and "Traceback" not in result.output
    error = json.loads(result.stdout)["error"]
    assert error["file"] == str(path) and error["line"] is not None
    assert error["field"].startswith("network.couplings.")
    assert error["message"].startswith("gear 5: the rigid couplings around the loop")
    assert "multiply to -1, not 1" in error["message"]


def test_other_commands_never_build_the_locked_gear(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    built: list[str | None] = []
    original = build.general_network

    def spy(spec, name):
        built.append(spec.engaged)
        return original(spec, name)

    monkeypatch.setattr(build, "general_network", spy)
    monkeypatch.setattr(references, "general_network", spy)
    loaded = load(locked_gear_5(tmp_path))
    modal = Driveline(loaded).modes()
    assert modal.n_rigid == 1 and "5" not in built and "N" not in built


def test_a_massless_dof_free_in_neutral_is_a_located_error(tmp_path: Path) -> None:
    """A node of no inertia joined only by gear couplings has no equation of motion in
    neutral: the neutral variant says so at the inertia's line; the gears still run."""
    text = (
        Path(HYBRID)
        .read_text()
        .replace("{name: pl1, inertia: 0.02 kg*m^2,", "{name: pl1, inertia: 0 kg*m^2,")
    )
    path = tmp_path / "massless.yaml"
    path.write_text(text)
    loaded = load(path)
    with pytest.raises(ConfigError, match="neutral: DOF 'pl1' turns on its own") as caught:
        loaded.network(engaged="N")
    assert caught.value.field == "network.inertias.5.inertia" and caught.value.line is not None
    rows = {r.gear: r for r in gear_table(loaded).rows}
    assert rows["N"].problem is not None and "'pl1'" in rows["N"].problem
    assert all(rows[g].problem is None for g in ("1", "2", "3", "4"))

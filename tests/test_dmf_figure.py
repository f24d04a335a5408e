"""The SMF vs DMF mode-shape figure (`dmf`, `report`, Fig 7 of `reproduce`): one DOF a tick,
laid out along each model's power path, and each model's point at a tick is that DOF's value in
the model's mode shapes, as `modes --refer-to` writes them to mode_shapes.csv (issue 18, item 4:
a tick "e / fb" held two DOFs, the tick "e" none, and the SMF flywheel came after the vehicle).
"""

from __future__ import annotations

import copy
import csv
import math
from pathlib import Path

import matplotlib
import pytest
import yaml
from typer.testing import CliRunner

from drivetrain_cli.api import Driveline, load
from drivetrain_cli.cli import app
from drivetrain_cli.report.plots import pyplot
from drivetrain_cli.report.plots.paper import dmf_axis, dmf_shapes_figure

matplotlib.use("Agg")

ROOT = Path(__file__).resolve().parents[1]
RWD = ROOT / "configs" / "rwd_propshaft.yaml"
OWN = ROOT / "tests" / "configs" / "dmf_crank_branch.yaml"  # a crank DOF, a loose gear


def _points(cmp: object) -> dict[tuple[str, str], dict[str, float]]:
    """(mode name, 'SMF' or 'DMF') -> {tick label: plotted y} of every line of the figure."""
    fig = dmf_shapes_figure(cmp)
    try:
        axes = fig.axes
        ticks = [t.get_text() for t in axes[-1].get_xticklabels()]
        found: dict[tuple[str, str], dict[str, float]] = {}
        for ax in axes:
            mode = ax.get_title(loc="left").split(":")[0]
            for line in ax.get_lines():
                model = line.get_label().split(" ")[0]
                if model not in ("SMF", "DMF"):
                    continue  # the zero line
                xs, ys = line.get_xdata(), line.get_ydata()
                points = {ticks[round(x)]: float(y) for x, y in zip(xs, ys, strict=True)}
                assert len(points) == len(xs)  # one point a tick
                found[mode, model] = points
        return found
    finally:
        pyplot().close(fig)


def _expected(cmp: object) -> dict[tuple[str, str], dict[str, float]]:
    """The same from the results: each model's scaled shapes referred to its engine DOF."""
    expected = {}
    for named in cmp.named:
        for model, modal, index, ref in (
            ("SMF", cmp.smf, named.smf_index, cmp.reference_smf),
            ("DMF", cmp.dmf, named.dmf_index, cmp.reference_dmf),
        ):
            if index is not None:
                shapes = modal.scaled_shapes(ref)[:, index]
                expected[named.name, model] = dict(zip(modal.dofs, map(float, shapes), strict=True))
    return expected


@pytest.mark.parametrize("path", [RWD, OWN], ids=lambda p: p.stem)
def test_each_tick_shows_the_models_value_of_that_dof(path: Path) -> None:
    cmp = load(path).dmf()
    ticks = dmf_axis(cmp)
    assert len(ticks) == len(set(ticks)) == len(set(cmp.smf.dofs) | set(cmp.dmf.dofs))
    assert _points(cmp) == _expected(cmp)


def _csv_shapes(args: list[str], out: Path) -> dict[str, dict[str, float]]:
    """mode_shapes.csv of `drivetrain modes ARGS`: column header -> {DOF: value}."""
    result = CliRunner().invoke(app, ["modes", *args, "--out", str(out), "--no-plots"])
    assert result.exit_code == 0, result.output
    with (out / "mode_shapes.csv").open(newline="") as handle:
        rows = list(csv.DictReader(handle))
    return {k: {r["dof"]: float(r[k]) for r in rows} for k in rows[0] if k != "dof"}


@pytest.mark.parametrize("path", [RWD, OWN], ids=lambda p: p.stem)
def test_the_figure_holds_the_csv_values(path: Path, tmp_path: Path) -> None:
    """Each point equals the mode_shapes.csv of `modes --refer-to ENGINE` ([--dmf])."""
    cmp = load(path).dmf()
    points = _points(cmp)
    for model, flag, modal, ref, pick in (
        ("SMF", [], cmp.smf, cmp.reference_smf, "smf_index"),
        ("DMF", ["--dmf"], cmp.dmf, cmp.reference_dmf, "dmf_index"),
    ):
        csv_shapes = _csv_shapes([str(path), *flag, "--refer-to", ref], tmp_path / model)
        columns = list(csv_shapes)
        compared = 0
        for named in cmp.named:
            index = getattr(named, pick)
            if index is None:
                continue
            column = csv_shapes[columns[index]]
            assert columns[index].startswith(f"mode_{index} ({modal.frequencies_hz[index]:.3f}")
            plotted = points[named.name, model]
            assert plotted.keys() == column.keys()
            for dof, value in column.items():
                assert math.isclose(plotted[dof], value, rel_tol=1e-12, abs_tol=1e-15), dof
            compared += 1
        assert compared >= 2


def test_the_axis_follows_the_power_path_with_the_dmf_in_place_of_the_flywheel() -> None:
    """The DMF's primary and secondary flank the flywheel they replace; the crank leads; the
    loose gear sits after the shaft it meshes with; the two wheels side by side; the vehicle
    last (RWD: the same with its own names)."""
    own = dmf_axis(load(OWN).dmf())
    assert own[:9] == ["kw", "swa", "sw", "swb", "nb", "ew", "lg", "aw", "dg"]
    assert set(own[9:11]) == {"rl", "rr"} and own[11:] == ["fz"]
    rwd = dmf_axis(load(RWD).dmf())
    # the countershaft group of 3rd is carried by the main shaft os (model/rigid_groups._carriers)
    assert rwd[:11] == ["e", "fa", "f", "fb", "h", "gi", "os", "p1", "p2", "pn", "d"]
    assert set(rwd[11:13]) == {"wl", "wr"} and rwd[13:] == ["v"]


def _renamed(data: dict, new: dict[str, str]) -> dict:
    """The config with every DOF renamed and every list of the network reversed."""
    data = copy.deepcopy(data)
    net = data["network"]
    for inertia in net["inertias"]:
        inertia["name"] = new[inertia["name"]]
    for coupling in net["couplings"]:
        coupling["between"] = [new[d] for d in coupling["between"]]
        coupling["name"] = f"c_{coupling['name']}"
    net["inertias"].reverse()
    net["couplings"].reverse()
    net["roles"] = {k: (f"c_{v}" if k == "clutch" else new[v]) for k, v in net["roles"].items()}
    data["dmf"]["replaces"] = new[data["dmf"]["replaces"]]
    data["dmf"]["clutch"] = f"c_{data['dmf']['clutch']}"
    data["frf"]["excite"] = new[data["frf"]["excite"]]
    data["frf"]["responses"] = [new[d] for d in data["frf"]["responses"]]
    return data


def test_renaming_and_reordering_change_no_point() -> None:
    data = yaml.safe_load(OWN.read_text())
    names = [i["name"] for i in data["network"]["inertias"]]
    new = {d: f"x{k}" for k, d in enumerate(reversed(names))}
    cmp = load(OWN).dmf()
    other = Driveline.from_dict(_renamed(data, new), "renamed").dmf()
    split, split2 = cmp.split, other.split
    assert split is not None and split2 is not None
    new[split["primary"]], new[split["secondary"]] = split2["primary"], split2["secondary"]
    before = _points(cmp)
    after = _points(other)
    assert after.keys() == before.keys()
    for key, points in before.items():
        renamed = {new[d]: v for d, v in points.items()}  # another order of the eigensolver
        assert after[key] == pytest.approx(renamed, rel=1e-9, abs=1e-12), key
    axis, axis2 = dmf_axis(cmp), dmf_axis(other)
    assert [new[d] for d in axis[:9]] == axis2[:9] and axis2[-1] == new[axis[-1]]

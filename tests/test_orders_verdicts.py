"""`orders`: the JSON carries every verdict its table prints (issue 18, item 8), and each row of
orders.csv flags rattle exactly where its own columns say so: I·|θ̈| against T_drag, the
acceleration ratio against 1 (issue 18, "tests that let wrong physics through")."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from drivetrain_cli.analysis.order_rattle import ranges_text
from drivetrain_cli.api import Driveline
from drivetrain_cli.cli import app

ROOT = Path(__file__).resolve().parents[1]
ENGINE = ROOT / "configs" / "paper_engine.yaml"
TRUCK = ROOT / "tests" / "configs" / "truck_range.yaml"
POINTS = 120
CASES = [(ENGINE, None), (TRUCK, "3H"), (TRUCK, "1L")]

pytestmark = pytest.mark.filterwarnings("ignore::drivetrain_cli.errors.ConfigWarning")


def run_orders(path: Path, gear: str | None, out: Path, *extra: str) -> dict:
    args = ["orders", str(path), "--points", str(POINTS), "--no-plots", "--out", str(out)]
    args += ["--engaged", gear] if gear else []
    result = CliRunner().invoke(app, [*args, *extra, "--json"])
    assert result.exit_code == 0, result.stderr
    return json.loads(result.stdout)


def read_csv(path: Path) -> dict[str, np.ndarray]:
    with path.open() as f:
        rows = list(csv.reader(f))
    return {name: np.array([float(r[k]) for r in rows[1:]]) for k, name in enumerate(rows[0])}


@pytest.mark.parametrize(("path", "gear"), CASES, ids=["paper_engine", "truck 3H", "truck 1L"])
def test_json_verdicts_are_the_table_rows(path: Path, gear: str | None, tmp_path: Path) -> None:
    document = run_orders(path, gear, tmp_path)
    driveline = Driveline.from_yaml(path)
    table = driveline.variant(engaged=gear).orders(points=POINTS).table()
    rows = list(zip(table.columns["criterion"], table.columns["rattle ranges"], strict=True))
    in_json = [(v["criterion"], ranges_text(v["ranges"])) for v in document["verdicts"]]
    assert in_json == rows
    drags = [v for v in document["verdicts"] if v["kind"] == "drag"]
    assert drags and any(v["ranges"] for v in drags)  # the case the JSON used to drop
    ratio = [v for v in document["verdicts"] if v["kind"] == "ratio"]
    assert [v["ranges"] for v in ratio] == [document["rattle_ranges"]]


def inside(rpm: np.ndarray, ranges: list[list[float]]) -> np.ndarray:
    return np.array([any(lo <= r <= hi for lo, hi in ranges) for r in rpm])


@pytest.mark.parametrize(("path", "gear"), CASES, ids=["paper_engine", "truck 3H", "truck 1L"])
def test_each_csv_row_flags_rattle_by_its_own_columns(
    path: Path, gear: str | None, tmp_path: Path
) -> None:
    """Flag = [I·|θ̈| > T_drag] row by row, I·|θ̈| = I × the wheel's |θ̈| column, and the flags
    are 1 exactly inside the JSON's ranges (off the grid points at a range's edge)."""
    document = run_orders(path, gear, tmp_path)
    columns = read_csv(tmp_path / "orders.csv")
    rpm = columns["rpm"]
    np.testing.assert_allclose(rpm, document["rpm"], rtol=1e-12)
    flagged = 0
    for v in document["verdicts"]:
        if v["kind"] == "drag":
            g = v["wheel"]
            torque = columns[f"inertia_torque_{g} [N*m]"]
            drag = columns[f"drag_torque_{g} [N*m]"]
            flag = columns[f"rattle_drag_{g}"]
            np.testing.assert_allclose(drag, v["drag_torque_Nm"], rtol=1e-12)
            accel = columns[f"accel_{g} [rad/s^2 0-pk]"]
            np.testing.assert_allclose(torque, v["inertia_kgm2"] * accel, rtol=1e-10)
            np.testing.assert_array_equal(flag, (torque > drag).astype(float))
        else:
            flag = columns["rattle_ratio"]
            ratio = columns[f"ratio_{v['dof']}/{v['reference']} [-]"]
            accel = columns[f"accel_{v['dof']} [rad/s^2 0-pk]"]
            reference = columns[f"accel_{v['reference']} [rad/s^2 0-pk]"]
            np.testing.assert_allclose(ratio, accel / reference, rtol=1e-10)
            np.testing.assert_array_equal(flag, (ratio > 1.0).astype(float))
        edges = np.array([e for r in v["ranges"] for e in r if rpm[0] < e < rpm[-1]])
        clear = np.all(np.abs(rpm[:, None] - edges[None, :]) > 1e-6, axis=1) if edges.size else True
        np.testing.assert_array_equal(flag[clear], inside(rpm, v["ranges"])[clear])
        flagged += int(flag.sum())
        assert flag.sum() > 0 or not v["ranges"]
    assert flagged  # some rattle, so an inverted flag is seen


def test_compare_dmf_carries_each_variants_verdicts(tmp_path: Path) -> None:
    document = run_orders(ENGINE, None, tmp_path, "--compare-dmf")
    result = Driveline.from_yaml(ENGINE).orders(points=POINTS, compare_dmf=True)
    table = result.table()
    c = table.columns
    rows = list(zip(c["model"], c["criterion"], c["rattle ranges"], strict=True))
    in_json = [
        (name.upper(), v["criterion"], ranges_text(v["ranges"]))
        for name in ("smf", "dmf")
        for v in document[name]["verdicts"]
    ]
    assert in_json == rows


def test_the_readme_states_the_ranges_orders_prints() -> None:
    """README (Time domain) quotes `orders --compare-dmf` on paper_engine: every range it states
    is one the tool computes (issue 18, item 11)."""
    readme = " ".join((ROOT / "README.md").read_text().split())
    smf, dmf = Driveline.from_yaml(ENGINE).orders(compare_dmf=True).variants
    (ratio,) = smf.ratio.ranges
    ends = {d.gear: d.ranges[-1][1] for d in smf.drag}
    first, last = min(ends, key=ends.get), max(ends, key=ends.get)
    said = (
        f"|θ̈_i| > |θ̈_f| at {ratio[0]:.0f}-{ratio[1]:.0f} rpm, and I·|θ̈| > T_drag on each "
        f"loose wheel from idle to between {ends[first]:.0f} rpm ({first}) and "
        f"{ends[last]:.0f} rpm ({last}); with the dual-mass flywheel no ratio range, and drag "
        f"ranges that end by {max(d.ranges[-1][1] for d in dmf.drag):.0f} rpm"
    )
    assert dmf.ratio.ranges == ()
    assert said in readme

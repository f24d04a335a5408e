"""`drivetrain campbell`, `orders` and `clutch-sweep --amplitude` end to end."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from drivetrain_cli.cli import app

CONFIGS = Path(__file__).resolve().parents[1] / "configs"
PAPER = str(CONFIGS / "paper.yaml")
ENGINE = str(CONFIGS / "paper_engine.yaml")
HEAD = {"kind", "schema_version"}  # every results document starts with these


def run(*args: str) -> tuple[int, str, str]:
    result = CliRunner().invoke(app, list(args))
    return result.exit_code, result.stdout, result.stderr


def run_json(*args: str) -> dict:
    code, out, err = run(*args, "--json")
    assert code == 0, err
    return json.loads(out)


def test_campbell_paper_reduced_clutch_meets_firing_order(tmp_path: Path) -> None:
    code, out, err = run("campbell", PAPER, "--reduced", "--orders", "2", "--out", str(tmp_path))
    assert code == 0, err
    assert "1818" in out and "clutch" in out
    assert (tmp_path / "campbell.csv").is_file() and (tmp_path / "campbell.png").is_file()
    payload = run_json("campbell", PAPER, "--reduced", "--orders", "2", "--out", str(tmp_path))
    assert set(payload) == {*HEAD, "orders", "rpm_range", "critical_speeds"}
    assert payload["orders"] == [2.0] and payload["rpm_range"] == [0.0, 6000.0]
    for c in payload["critical_speeds"]:
        assert set(c) == {"mode", "description", "frequency_hz", "order", "rpm"}
        assert c["rpm"] == pytest.approx(60.0 * c["frequency_hz"] / c["order"], rel=1e-15)
    clutch = [c for c in payload["critical_speeds"] if c["description"].startswith("clutch")]
    assert len(clutch) == 1 and clutch[0]["rpm"] == pytest.approx(60.603 * 30.0, abs=0.1)


def test_campbell_dmf_flywheel_mode_below_idle(tmp_path: Path) -> None:
    payload = run_json(
        "campbell", PAPER, "--reduced", "--dmf", "--orders", "2", "--out", str(tmp_path),
        "--no-plots",
    )  # fmt: skip
    flywheel = [c for c in payload["critical_speeds"] if "flywheel" in c["description"]]
    assert len(flywheel) == 1
    assert flywheel[0]["rpm"] == pytest.approx(22.839 * 30.0, abs=0.1)
    assert flywheel[0]["rpm"] < 800.0


def test_campbell_default_orders_and_rpm_window(tmp_path: Path) -> None:
    payload = run_json(
        "campbell", PAPER, "--rpm", "1000:3000", "--no-plots", "--out", str(tmp_path)
    )
    assert payload["orders"] == [1.0, 2.0, 4.0]
    assert payload["rpm_range"] == [1000.0, 3000.0]
    assert all(1000.0 <= c["rpm"] <= 3000.0 for c in payload["critical_speeds"])


def test_orders_smf_rattles_at_1800_and_dmf_not_above_idle(tmp_path: Path) -> None:
    smf = run_json(
        "orders", PAPER, "--reduced", "--order", "2", "--no-plots", "--out", str(tmp_path)
    )
    assert set(smf) == {*HEAD, "order", "rpm", "acceleration", "rattle_ranges", "verdicts", "notes"}
    assert smf["order"] == 2.0 and len(smf["rpm"]) == 400
    assert set(smf["acceleration"]) == {"f", "h", "i", "o5", "o", "v"}
    assert all(len(v) == 400 for v in smf["acceleration"].values())
    assert any(lo <= 1800.0 <= hi for lo, hi in smf["rattle_ranges"])
    dmf = run_json(
        "orders", PAPER, "--reduced", "--dmf", "--order", "2", "--no-plots", "--out", str(tmp_path)
    )
    assert dmf["rattle_ranges"] == []
    assert "fa" in dmf["acceleration"]


def test_orders_unit_torque_is_said_and_files_written(tmp_path: Path) -> None:
    code, out, err = run("orders", PAPER, "--reduced", "--points", "60", "--out", str(tmp_path))
    assert code == 0, err
    assert "unit torque 1 N·m" in out and "ratio criterion only" in out
    assert (tmp_path / "orders.csv").is_file() and (tmp_path / "orders.png").is_file()
    header = (tmp_path / "orders.csv").read_text().splitlines()[0]
    assert header.startswith("rpm,frequency_hz,torque_Nm_0pk,accel_f [rad/s^2 0-pk]")


def test_orders_compare_dmf_with_drag_torques(tmp_path: Path) -> None:
    payload = run_json(
        "orders", ENGINE, "--compare-dmf", "--points", "80", "--no-plots", "--out", str(tmp_path)
    )
    assert set(payload) == {*HEAD, "smf", "dmf"}
    for part in (payload["smf"], payload["dmf"]):
        assert set(part) == {"order", "rpm", "acceleration", "rattle_ranges", "verdicts", "notes"}
    header = (tmp_path / "orders_smf.csv").read_text().splitlines()[0]
    for gear in ("o1", "o2", "o5", "or", "ri", "i4"):
        assert f"inertia_torque_{gear} [N*m]" in header
    assert (tmp_path / "orders_dmf.csv").is_file()


def test_orders_rpm_keeps_the_operating_points_inside_and_says_the_table_is_held(
    tmp_path: Path,
) -> None:
    args = ("orders", ENGINE, "--reduced", "--points", "40", "--no-plots", "--out", str(tmp_path))
    code, out, err = run(*args, "--rpm", "600:1200")
    assert code == 0, err
    text = " ".join(out.split())
    assert "at the operating points" not in text  # 1800 rpm is outside 600-1200 rpm
    assert "operating points outside 600-1200 rpm, not shown: 1800 rpm" in text
    assert "the table starts at 800 rpm; below it the torque is held at 170 N·m" in text
    notes = run_json(*args, "--rpm", "600:1200")["notes"]
    assert any("held at 170 N·m (600-800 rpm)" in n for n in notes)
    above = run_json(*args, "--rpm", "5000:7000")["notes"]
    assert any(
        "the table ends at 6000 rpm; above it the torque is held at 60 N·m" in n for n in above
    )
    inside = run(*args, "--rpm", "1000:2000")[1]
    assert "at the operating points" in inside and "held" not in inside
    kept = run_json(*args, "--rpm", "1000:2000")["notes"]
    assert not any("held" in n or "outside" in n for n in kept)


def test_orders_figure_and_campbell_get_only_the_points_in_range(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import inspect

    from drivetrain_cli.report.plots import orders as plots

    seen = {}

    def spy(name):
        real = getattr(plots, name)

        def record(*args, **kwargs):
            bound = inspect.signature(real).bind(*args, **kwargs)
            seen[name] = bound.arguments["operating_points"]
            return real(*args, **kwargs)

        monkeypatch.setattr(plots, name, record)

    spy("order_response_figure")
    spy("campbell_figure")
    code, _, err = run(
        "orders", ENGINE, "--reduced", "--points", "40", "--rpm", "600:1200", "--out", str(tmp_path)
    )
    assert code == 0, err
    code, _, err = run(
        "campbell", ENGINE, "--reduced", "--rpm", "2000:5000", "--out", str(tmp_path)
    )
    assert code == 0, err
    assert seen == {"order_response_figure": [], "campbell_figure": []}


def test_held_flat_and_operating_points() -> None:
    import numpy as np

    from drivetrain_cli.analysis.orders import TorqueHarmonic
    from drivetrain_cli.config.schema import Engine
    from drivetrain_cli.studies.orders import held_flat, operating_points

    table = TorqueHarmonic(2.0, np.array([1000.0, 3000.0]), np.array([100.0, 50.0]))
    assert held_flat(table, (1000.0, 3000.0)) == []
    assert len(held_flat(table, (900.0, 3100.0))) == 2
    assert held_flat(TorqueHarmonic.constant(2.0, 80.0), (100.0, 9000.0)) == []
    engine = Engine(operating_rpm=[1200.0, 1500.0, 2500.0])
    assert operating_points(engine, (600.0, 1500.0)) == ([1200.0, 1500.0], [2500.0])


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("campbell", PAPER, "--orders", "two"), "--orders"),
        (("orders", PAPER, "--dmf", "--compare-dmf"), "--compare-dmf runs the SMF and the DMF"),
        (("campbell", PAPER, "--rpm", "3000:1000"), "--rpm"),
        (("orders", PAPER, "--rpm", "0:1000"), "--rpm"),
        (("orders", PAPER, "--order", "-2"), "--order"),
    ],
)
def test_bad_options_exit_2(tmp_path: Path, args: tuple[str, ...], message: str) -> None:
    code, _, err = run(*args, "--out", str(tmp_path / "x"), "--no-plots")
    assert code == 2 and message in err and "Traceback" not in err
    assert not (tmp_path / "x").exists()


def engine_config(tmp_path: Path, extra: str) -> str:
    text = Path(PAPER).read_text() + extra
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    return str(path)


def test_bad_rattle_and_harmonic_sections_exit_2(tmp_path: Path) -> None:
    bad = engine_config(tmp_path, "rattle:\n  gearbox: nowhere\n")
    code, _, err = run("orders", bad, "--no-plots", "--out", str(tmp_path / "o"))
    assert code == 2 and "rattle.gearbox" in err and "nowhere" in err
    text = (
        Path(PAPER)
        .read_text()
        .replace(
            "  operating_rpm: [1800]",
            "  operating_rpm: [1800]\n  harmonics:\n"
            "    - {order: 2, amplitude: 5 N*m, table: [[1, 2]]}",
        )
    )
    path = tmp_path / "both.yaml"
    path.write_text(text)
    code, _, err = run("orders", str(path), "--no-plots")
    assert code == 2 and "engine.harmonics.0" in err and "exactly one" in err
    code, _, err = run("orders", engine_config(tmp_path, "rattle:\n  drag_torques: {o5: 0}\n"))
    assert code == 2 and "drag torque" in err


def test_clutch_sweep_amplitude(tmp_path: Path) -> None:
    payload = run_json(
        "clutch-sweep", ENGINE, "--reduced", "--amplitude", "0.1deg:8deg:24",
        "--mean-torque", "160 N*m", "--no-plots", "--out", str(tmp_path),
    )  # fmt: skip
    keys = {"mean_torque", "mean_angle", "amplitude", "shares", "stiffness_share"}
    assert keys <= set(payload)
    assert len(payload["amplitude"]) == 24 and set(payload["shares"]) == {"1", "2", "3", "4"}
    assert payload["measured_hz"] == 60.0
    methods = {p["method"] for p in payload["fixed_points"]}
    assert methods == {"describing function", "time share"}
    for p in payload["fixed_points"]:
        assert 40.5 < p["frequency_hz"] < 60.7
        assert sum(p["share_by_stage"].values()) == pytest.approx(1.0)
    assert (tmp_path / "clutch_amplitude.csv").is_file()
    assert (tmp_path / "clutch_fixed_points.csv").is_file()


def test_clutch_sweep_amplitude_needs_stages_and_units(tmp_path: Path) -> None:
    code, _, err = run(
        "clutch-sweep", PAPER, "--amplitude", "1kg:2kg", "--mean-torque", "10", "--out",
        str(tmp_path / "o"),
    )  # fmt: skip
    assert code == 2 and "--amplitude" in err
    code, _, err = run("clutch-sweep", PAPER, "--amplitude", "0.1deg:1deg", "--dmf")
    assert code == 2 and "--dmf" in err

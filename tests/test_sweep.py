"""Clutch stage / time-share sweep (paper Sec 3.4, Table 6)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from drivetrain_cli.analysis.sweep import (
    Stage,
    clutch_sweep,
    effective_stiffness,
    share_readings,
    stiffness_for,
)
from drivetrain_cli.cli import app
from drivetrain_cli.config import load
from drivetrain_cli.model import Inertia, Network, Shaft

PAPER = "configs/paper.yaml"
K3, K4 = Stage("3", 595.8), Stage("4", 1838.0)


@pytest.fixture(scope="module")
def network():
    return load(PAPER).network()


@pytest.fixture(scope="module")
def table6(network):
    return clutch_sweep(network, K3, K4, [0.3, 0.2, 0.1], measured_hz=60.0, reduced=True)


@settings(max_examples=30, deadline=None)
@given(st.floats(1.0, 1e4), st.floats(1.0, 1e4), st.floats(0.0, 1.0))
def test_effective_stiffness_lies_between_the_stages(a: float, b: float, x: float) -> None:
    k = effective_stiffness(a, b, x)
    assert min(a, b) - 1e-9 <= k <= max(a, b) + 1e-9
    assert math.isclose(effective_stiffness(a, b, 1.0), a)
    assert math.isclose(effective_stiffness(a, b, 0.0), b)


def test_table6_to_the_printed_digits(table6) -> None:
    hz = [r.clutch_hz for r in table6.rows]
    stiffness = [r.stiffness for r in table6.rows]
    np.testing.assert_allclose(stiffness, [595.8, 1838.0, 1465.34, 1589.56, 1713.78], rtol=1e-12)
    # Table 6 prints 40.6, 60.6, 55.6, 57.3, 59.0; 55.54 is the traced difference (paper_tables)
    assert [f"{f:.1f}" for f in hz] == ["40.6", "60.6", "55.5", "57.3", "59.0"]
    np.testing.assert_allclose(hz, [40.57198, 60.60265, 55.54197, 57.29591, 58.98089], rtol=1e-6)
    for row in table6.rows:
        assert "clutch spring" in row.descriptions[row.clutch_mode]
        assert not row.veering
        assert list(row.frequencies_hz) == sorted(row.frequencies_hz)


def test_matching_share_reproduces_the_measurement(network, table6) -> None:
    x = table6.matching_share
    assert x is not None and 0.037 < x < 0.038
    check = clutch_sweep(network, K3, K4, [x], reduced=True).rows[-1]
    assert check.clutch_hz == pytest.approx(60.0, abs=1e-8)
    assert table6.matching_stiffness == pytest.approx(effective_stiffness(595.8, 1838.0, x))
    assert np.all(np.diff(table6.curve_hz) < 0.0)  # softer clutch, lower clutch mode


def test_two_inertias_on_a_clutch_spring_closed_form() -> None:
    J1, J2 = 0.1, 0.02
    net = Network(
        "two",
        (Inertia("f", J1), Inertia("h", J2)),
        (Shaft("clutch", "f", "h", 1000.0, group="clutch spring"),),
        {"engine": "f", "clutch": "clutch"},
    )
    soft, stiff = Stage("a", 400.0), Stage("b", 1600.0)
    target = 25.0
    result = clutch_sweep(net, soft, stiff, [0.5], measured_hz=target, reduced=False)
    k_mid = effective_stiffness(400.0, 1600.0, 0.5)
    omega = math.sqrt(k_mid * (1 / J1 + 1 / J2))  # ω² = k·(1/J1 + 1/J2)
    assert result.rows[-1].clutch_hz == pytest.approx(omega / (2 * math.pi), rel=1e-12)
    k_target = (2 * math.pi * target) ** 2 / (1 / J1 + 1 / J2)
    assert result.matching_share == pytest.approx((1600.0 - k_target) / 1200.0, rel=1e-9)


def test_unreachable_measurement_gives_no_share(network) -> None:
    result = clutch_sweep(network, K3, K4, [0.3], measured_hz=80.0, reduced=True)
    assert result.matching_share is None and result.matching_stiffness is None


def test_the_printed_55_6_needs_a_stiffer_clutch(network) -> None:
    """The numbers quoted by the traced explanation of Table 6's 30:70 column."""
    k = stiffness_for(network, 55.55, 595.8, 1838.0, reduced=True)
    assert k == pytest.approx(1465.90, abs=0.01)
    assert 100 * (1838.0 - k) / (1838.0 - 595.8) == pytest.approx(29.955, abs=0.001)
    readings = {(r.reading, r.share): r.clutch_hz for r in share_readings(network, K3, K4, [0.3])}
    assert readings[("compliance average, reduced", 0.3)] == pytest.approx(50.42, abs=0.005)
    assert readings[("frequency average, reduced", 0.3)] == pytest.approx(54.59, abs=0.005)
    assert readings[("period average, reduced", 0.3)] == pytest.approx(52.78, abs=0.005)
    assert readings[("stiffness average, full", 0.3)] == pytest.approx(55.67, abs=0.005)


runner = CliRunner()


def test_cli_json_has_exactly_the_documented_keys(tmp_path) -> None:
    result = runner.invoke(
        app, ["clutch-sweep", PAPER, "--reduced", "--json", "--out", str(tmp_path)]
    )
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert list(data) == [
        "kind",
        "schema_version",
        "rows",
        "veering_shares",
        "ambiguous",
        "measured_hz",
        "matching_share",
    ]
    keys = [
        "label",
        "share",
        "stiffness",
        "frequency_hz",
        "clutch_mode",
        "clutch_share",
        "veering",
        "ambiguous",
        "by_mac",
        "candidates",
    ]
    assert [list(r) for r in data["rows"]] == [keys] * 5
    assert [r["clutch_mode"] for r in data["rows"]] == [2] * 5
    assert data["veering_shares"] == [] and not any(r["veering"] for r in data["rows"])
    assert data["ambiguous"] == [] and not any(r["ambiguous"] for r in data["rows"])
    assert [r["share"] for r in data["rows"]] == [1.0, 0.0, 0.3, 0.2, 0.1]
    assert [f"{r['frequency_hz'][2]:.1f}" for r in data["rows"]] == [
        "40.6",
        "60.6",
        "55.5",
        "57.3",
        "59.0",
    ]
    assert data["measured_hz"] == 60.0
    assert data["matching_share"] == pytest.approx(0.037597, abs=1e-6)
    assert (tmp_path / "clutch_sweep.csv").exists() and (tmp_path / "clutch_sweep.png").exists()


def test_cli_stage_order_and_shares(tmp_path) -> None:
    """--stages 4 3 with 70:30 is the same row as 3 4 with 30:70 (share in the softer stage)."""
    args = ["clutch-sweep", PAPER, "--reduced", "--json", "--no-plots", "--out", str(tmp_path)]
    a = json.loads(runner.invoke(app, [*args, "--stages", "3", "4", "--shares", "30:70"]).stdout)
    b = json.loads(runner.invoke(app, [*args, "--stages", "4", "3", "--shares", "70:30"]).stdout)
    assert a["rows"][-1]["share"] == pytest.approx(b["rows"][-1]["share"]) == pytest.approx(0.3)
    assert a["rows"][-1]["stiffness"] == pytest.approx(b["rows"][-1]["stiffness"])


@pytest.mark.parametrize(
    "extra",
    [["--stages", "3", "9"], ["--shares", "30-70"], ["--shares", "0:0"]],
)
def test_cli_bad_input_exits_2(tmp_path, extra) -> None:
    result = runner.invoke(
        app, ["clutch-sweep", PAPER, "--no-plots", "--out", str(tmp_path), *extra]
    )
    assert result.exit_code == 2
    assert "Traceback" not in result.output


def test_stiffness_for_an_unreachable_frequency_is_a_model_error(network) -> None:
    """The clutch mode spans about 40.6-60.6 Hz over [k_c3, k_c4]: 80 Hz is out of reach, which
    used to surface as scipy's 'f(a) and f(b) must have different signs'."""
    from drivetrain_cli.errors import ModelError

    with pytest.raises(ModelError, match=r"no stiffness in \[595.8, 1838\] N·m/rad"):
        stiffness_for(network, 80.0, 595.8, 1838.0, reduced=True)


SIX = "configs/six_speed.yaml"


def test_measured_frequency_comes_from_the_config_or_the_option(tmp_path) -> None:
    """six_speed.yaml measured nothing: no matching share is printed or written (the paper's 60 Hz
    used to be assumed for every config); --measured gives one."""
    args = ["clutch-sweep", SIX, "--no-plots", "--out", str(tmp_path)]
    data = json.loads(runner.invoke(app, [*args, "--json"]).stdout)
    assert data["measured_hz"] is None and data["matching_share"] is None
    text = runner.invoke(app, args).output
    assert "Hz: share in" not in " ".join(text.split())
    data = json.loads(runner.invoke(app, [*args, "--json", "--measured", "50"]).stdout)
    assert data["measured_hz"] == 50.0
    share = data["matching_share"]
    assert 0.0 < share < 1.0
    # the share reproduces 50 Hz: k_eff = x·k_idle + (1 − x)·k_drive, then the clutch mode
    from drivetrain_cli.analysis import solve_modes
    from drivetrain_cli.analysis.sweep import clutch_mode
    from drivetrain_cli.model import assemble
    from drivetrain_cli.model.variants import with_stiffness

    k = share * 40.0 + (1.0 - share) * 1300.0
    modal = solve_modes(assemble(with_stiffness(load(SIX).network(), "clutch spring", k)))
    assert modal.frequencies_hz[clutch_mode(modal)] == pytest.approx(50.0, abs=1e-6)


def test_paper_measured_frequency_is_in_its_config(tmp_path) -> None:
    """paper.yaml carries Sec 3.4's measured 60 Hz; without it, no matching share."""
    assert load(PAPER).config.transmission.clutch.measured_hz == 60.0
    source = Path(PAPER).read_text()
    start = source.index("    measured_hz:")
    end = source.index("  input_shaft:")
    config = tmp_path / "p.yaml"
    config.write_text(source[:start] + source[end:])
    args = ["clutch-sweep", str(config), "--reduced", "--json", "--no-plots"]
    args += ["--out", str(tmp_path)]
    data = json.loads(runner.invoke(app, args).stdout)
    assert data["measured_hz"] is None and data["matching_share"] is None


def test_stage_labels_render_as_symbols(tmp_path) -> None:
    """Named stages print as k_c[idle], not glued on (k_cidle); numbered ones stay k_c3."""
    assert (Stage("3", 1.0).symbol, Stage("idle", 1.0).symbol) == ("k_c3", "k_c[idle]")
    args = ["clutch-sweep", SIX, "--no-plots", "--out", str(tmp_path), "--shares", "30:70"]
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.output
    assert "k_cidle" not in result.output and "k_cdrive" not in result.output
    flat = " ".join(result.output.split())
    assert "k_c[idle]" in flat and "k_c[drive]" in flat
    header = (tmp_path / "clutch_sweep.csv").read_text().splitlines()[0]
    assert "share_in_k_c[idle] [-]" in header
    labels = [r["label"] for r in json.loads(runner.invoke(app, [*args, "--json"]).stdout)["rows"]]
    assert labels == ["k_c[idle]", "k_c[drive]", "k_c[idle]:k_c[drive] = 30:70"]

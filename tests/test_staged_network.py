"""Staged, hysteretic springs in a general network (issue 10, item 4): the one ClutchCurve with
preload and friction, its tangent at the operating mean torque, clutch-sweep on any staged spring
(a network's clutch, the DMF's arc spring), and the backlash note."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from drivetrain_cli.analysis import solve_modes
from drivetrain_cli.analysis.clutch import describing_stiffness
from drivetrain_cli.cli import app
from drivetrain_cli.config import load
from drivetrain_cli.model import Shaft, assemble
from drivetrain_cli.model.clutch import ClutchCurve
from drivetrain_cli.model.variants import staged_curve, with_coupling_stiffness

TWO_GEAR = "configs/two_gear_network.yaml"
DMF = "configs/dmf_arc_spring.yaml"
runner = CliRunner()
A1, A2 = math.radians(2.0), math.radians(8.0)


def curve(preload: float = 5.0) -> ClutchCurve:
    return ClutchCurve(
        np.array([600.0, 1500.0, 6000.0]),
        np.array([A1, A2]),
        ("idle", "drive", "stop"),
        preload,
        np.array([1.0, 4.0, 0.0]),
    )


def test_tangent_at_the_operating_torque_closed_form() -> None:
    c = curve()
    # 100 N·m: 95 N·m beyond the preload, 600·a1 = 20.9 N·m of it in the idle stage
    assert c.operating_angle(100.0) == pytest.approx(A1 + (95.0 - 600.0 * A1) / 1500.0, rel=1e-14)
    assert c.tangent_at(100.0) == 1500.0
    assert c.tangent_at(-100.0) == 1500.0
    edge = 5.0 + 600.0 * A1 + 1500.0 * (A2 - A1)  # torque where the stop stage starts
    assert c.tangent_at(edge + 1.0) == 6000.0 and c.tangent_at(edge - 1.0) == 1500.0
    assert c.tangent_at(3.0) == 600.0 and c.operating_angle(3.0) == 0.0  # held by the preload


def test_describing_function_of_the_preload_is_the_relay() -> None:
    """k_eq = k + 4P/(πA) for one stage with preload P about δ_m = 0 (an ideal relay),
    against the first-harmonic integral (1/(πA))∫T(A sinψ) sinψ dψ by quadrature."""
    c = ClutchCurve(np.array([800.0]), np.zeros(0), ("1",), preload=7.0)
    A = np.array([0.01, 0.1, 0.5])
    psi = np.linspace(0.0, 2.0 * np.pi, 200_001)
    for a, k in zip(A, describing_stiffness(c, 0.0, A), strict=True):
        d = a * np.sin(psi)
        t = c.torque(d) + c.preload * np.sign(d)
        quad = np.trapezoid(t * np.sin(psi), psi) / (np.pi * a)
        assert k == pytest.approx(800.0 + 4.0 * 7.0 / (np.pi * a), rel=1e-12)
        assert k == pytest.approx(quad, rel=1e-6)


def test_network_staged_coupling_is_a_shaft_at_its_tangent() -> None:
    loaded = load(TWO_GEAR)
    network = loaded.network()
    clutch = next(c for c in network.couplings if c.name == "clutch")
    assert isinstance(clutch, Shaft) and clutch.stiffness == 1500.0
    c = staged_curve(network)
    assert c.labels == ("idle", "drive", "stop") and c.preload == 5.0
    np.testing.assert_array_equal(c.friction, [1.0, 4.0, 0.0])
    assert np.allclose(c.transitions, [A1, A2], rtol=1e-14)
    assert any("tangent 1500 N·m/rad (stage drive)" in n for n in network.notes)
    # the same model as a plain shaft of that stiffness
    plain = with_coupling_stiffness(network, "clutch", 1500.0)
    np.testing.assert_array_equal(assemble(network).K, assemble(plain).K)


def test_operating_torque_moves_the_tangent(tmp_path: Path) -> None:
    text = (
        Path(TWO_GEAR).read_text().replace("operating_torque: 100 N*m", "operating_torque: 10 N*m")
    )
    path = tmp_path / "idle.yaml"
    path.write_text(text)
    soft, drive = load(path).network(), load(TWO_GEAR).network()
    f_soft = solve_modes(assemble(soft)).frequencies_hz
    f_drive = solve_modes(assemble(drive)).frequencies_hz
    clutch = next(c for c in soft.couplings if c.name == "clutch")
    assert clutch.stiffness == 600.0
    assert f_soft[2] < f_drive[2]  # a softer clutch lowers the clutch-side modes


def test_clutch_sweep_on_a_network_staged_spring() -> None:
    result = runner.invoke(
        app, ["clutch-sweep", TWO_GEAR, "--stages", "drive", "stop", "--json", "--no-plots"]
    )
    assert result.exit_code == 0, result.output
    rows = json.loads(result.output)["rows"]
    by_label = {r["label"]: r for r in rows}
    assert by_label["k_c[drive]"]["stiffness"] == 1500.0
    assert by_label["k_c[stop]"]["stiffness"] == 6000.0
    assert rows[2]["stiffness"] == pytest.approx(0.3 * 1500.0 + 0.7 * 6000.0, rel=1e-14)
    # the drive stage alone is the config's own model (the tangent at 100 N·m is that stage)
    modal = solve_modes(assemble(load(TWO_GEAR).network()))
    drive = by_label["k_c[drive]"]
    assert drive["frequency_hz"][drive["clutch_mode"]] == pytest.approx(
        modal.frequencies_hz[modal.select("clutch")], rel=1e-10
    )


def test_clutch_amplitude_on_a_network_staged_spring() -> None:
    args = ["clutch-sweep", TWO_GEAR, "--amplitude", "0.5deg:8deg:5", "--mean-torque", "100"]
    result = runner.invoke(app, [*args, "--json", "--no-plots"])
    assert result.exit_code == 0, result.output
    payload = json.loads(result.output)
    assert payload["mean_angle"] == pytest.approx(curve().operating_angle(100.0), rel=1e-14)
    assert set(payload["shares"]) == {"idle", "drive", "stop"}
    assert payload["stiffness_df"][0] == pytest.approx(1500.0, rel=1e-12)  # inside the stage


def test_dmf_arc_spring_stages() -> None:
    network = load(DMF).network(dmf=True)
    spring = next(c for c in network.couplings if c.name == "dmf spring")
    assert spring.stiffness == 250.0  # 100 N·m lies in the outer stage (it ends at 130.9 N·m)
    assert staged_curve(network, "dmf spring").labels == ("outer", "inner")
    assert any("staged spring 'dmf spring'" in n for n in network.notes)
    result = runner.invoke(
        app, ["clutch-sweep", DMF, "--dmf", "--clutch", "dmf spring", "--json", "--no-plots"]
    )
    assert result.exit_code == 0, result.output
    rows = json.loads(result.output)["rows"]
    outer = rows[0]
    # the mode swept is the DMF's flywheel mode, not the clutch mode
    modal = solve_modes(assemble(network))
    assert outer["frequency_hz"][outer["clutch_mode"]] == pytest.approx(
        modal.frequencies_hz[modal.select("flywheel")], rel=1e-10
    )


def test_clutch_option_refuses_a_linear_shaft() -> None:
    result = runner.invoke(app, ["clutch-sweep", TWO_GEAR, "--clutch", "crankshaft"])
    assert result.exit_code == 2
    assert "not a staged spring" in result.output and "clutch" in result.output


def test_dmf_takes_stiffness_or_stages(tmp_path: Path) -> None:
    text = (
        Path(DMF)
        .read_text()
        .replace("  preload: 2 N*m", "  stiffness: 300 N*m/rad\n  preload: 2 N*m")
    )
    path = tmp_path / "both.yaml"
    path.write_text(text)
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 2
    assert "exactly one of 'stiffness' and 'stages'" in result.output


def test_bad_stage_angles_name_the_field(tmp_path: Path) -> None:
    text = Path(TWO_GEAR).read_text().replace("end_angle: 8 deg", "end_angle: 1 deg")
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 2
    assert "stage end angles must increase" in result.output and "stages" in result.output
    assert "Traceback" not in result.output


def test_backlash_is_noted_once(tmp_path: Path) -> None:
    text = (
        Path(TWO_GEAR)
        .read_text()
        .replace('      group: "mesh: 4th"', '      group: "mesh: 4th"\n      backlash: 0.1 mm')
    )
    path = tmp_path / "lash.yaml"
    path.write_text(text)
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 0, result.output
    assert result.output.count("the linear analyses ignore it") == 1
    assert "backlash on 4th gear" in result.output

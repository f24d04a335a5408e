"""One idle operating point, ``engine.idle`` (mean torque and harmonic scale at idle_rpm), read by
``orders`` at and below idle_rpm and by the ``idle`` scenario of ``simulate``: in its linear
limit (every mesh on its flank, the clutch inside one stage) the idle run equals ``orders`` at
idle at every DOF. Before, ``orders`` took the full harmonics table and the staged springs at
their operating_torque there, the idle scenario 0.3 of it at the idle stage: paper_engine's
orders/simulate at idle was 3.19-3.33 at every DOF."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import drivetrain_cli as dt
from drivetrain_cli.analysis.damping import damping_ratios
from drivetrain_cli.analysis.modal import solve_modes
from drivetrain_cli.analysis.time import kernel
from drivetrain_cli.analysis.time.integrate import COMPILED, simulate
from drivetrain_cli.analysis.time.metrics import harmonic_fit, wheel_rattle
from drivetrain_cli.config.simulate import Scenario
from drivetrain_cli.errors import ConfigError
from drivetrain_cli.studies.simulate import excitation, pick_scenario, time_model

ROOT = Path(__file__).resolve().parents[1]
FAST = COMPILED if kernel.available() else "DOP853"


def _truck(tmp_path: Path, idle: str | None = "{mean_torque: 60 N*m, harmonic_scale: 0.1}") -> Path:
    """tests/configs/truck_loose_first.yaml (a network with a staged clutch: idle stage to 3°,
    2000 N·m/rad; drive stage 12000 at its operating_torque 1000 N·m) with an idle point, an
    idle scenario, and no clutch friction (its hysteresis would not be linear)."""
    text = (ROOT / "tests/configs/truck_loose_first.yaml").read_text()
    text = text.replace(", friction: 5 N*m}", "}").replace(", friction: 20 N*m}", "}")
    text = text.replace("    m3: 1.0 N*m\n", "")  # engaged in 3rd: no drag of its own
    if idle is not None:
        text = text.replace(
            "  operating_rpm: [900, 1800]\n", f"  operating_rpm: [900, 1800]\n  idle: {idle}\n"
        )
        text += "\nsimulate:\n  scenarios:\n    idle: {kind: idle, drag_factor: 2}\n"
    path = tmp_path / "truck_idle.yaml"
    path.write_text(text)
    return path


def _idle_run(d: dt.Driveline, periods: int = 40):
    """The idle scenario's steady run and its harmonic fit at the engine's orders."""
    loaded = d.loaded
    _, scenario = pick_scenario(loaded, loaded.config.simulate, "idle")
    rpm = loaded.config.engine.idle_rpm
    model, _ = time_model(loaded, scenario)
    ex = excitation(loaded, model, scenario, rpm)
    period = 60.0 / rpm
    h = simulate(model, ex, periods * period, periods / 2 * period, method=FAST, rtol=1e-9)
    keep = h.steady
    fit = harmonic_fit(h.t[keep], h.theta[:, keep], ex.orders * ex.speed)
    return model, ex, h, fit


@pytest.mark.parametrize(
    "path", ["configs/paper_engine.yaml", "truck"], ids=["paper_engine", "truck"]
)
def test_orders_at_idle_equal_the_idle_run(path: str, tmp_path: Path) -> None:
    d = dt.load(_truck(tmp_path) if path == "truck" else ROOT / path)
    model, ex, h, fit = _idle_run(d)
    for w in wheel_rattle(h):  # the linear limit: every loose wheel stays on its flank
        assert w.contact_fraction == pytest.approx(1.0, abs=1e-12)
    idle = d.loaded.config.engine.idle_rpm
    for j, order in enumerate(ex.orders):
        found = d.orders(float(order), (idle, idle + 100.0), points=2).variants[0]
        expected = np.array([found.magnitude[dof][0] for dof in model.system.dofs])
        simulated = np.abs(fit[:, j]) * (order * ex.speed) ** 2
        np.testing.assert_allclose(simulated, expected, rtol=1e-6, atol=1e-9 * expected.max())
        assert found.torque[0] == pytest.approx(ex.amplitudes[j], rel=1e-12)  # the same torque
        assert found.torque[1] > found.torque[0]  # above idle: the full-load table
    assert any("engine idles" in n for n in d.orders().notes)


def test_the_idle_scenario_takes_engine_idle(tmp_path: Path) -> None:
    d = dt.load(_truck(tmp_path))
    _, scenario = pick_scenario(d.loaded, d.loaded.config.simulate, "idle")
    assert (scenario.mean_torque, scenario.harmonic_scale, scenario.drag_factor) == (60, 0.1, 2)
    model, _ = time_model(d.loaded, scenario)
    ex = excitation(d.loaded, model, scenario, 600.0)
    assert ex.amplitudes == pytest.approx([90.0])  # 0.1 × 900 N·m
    assert ex.mean_torque == 60.0


def test_idle_in_a_scenario_is_refused_naming_engine_idle(tmp_path: Path) -> None:
    path = _truck(tmp_path)
    path.write_text(
        path.read_text().replace("{kind: idle, drag_factor: 2}", "{kind: idle, mean_torque: 5}")
    )
    with pytest.raises(ConfigError, match=r"give mean_torque in engine\.idle"):
        dt.load(path)


def test_idle_mean_given_twice_with_an_operating_map_is_refused(tmp_path: Path) -> None:
    path = _truck(tmp_path)
    path.write_text(path.read_text() + "operating:\n  mean_torque: [[600, 60], [2200, 900]]\n")
    with pytest.raises(ConfigError, match="idle mean torque is given twice"):
        dt.load(path).orders()


def test_engine_idle_with_sources_is_refused(tmp_path: Path) -> None:
    text = (ROOT / "configs/p2_hybrid.yaml").read_text()
    text = text.replace("  operating_rpm: [1800]\n", "  operating_rpm: [1800]\n  idle: {}\n")
    path = tmp_path / "p2_idle.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError, match=r"leave engine\.idle out"):
        dt.load(path)


def test_time_model_damping_is_the_tangent_models(tmp_path: Path) -> None:
    """The time model's modal damping at the idle stage is M·Φ·diag(2ζω)·Φᵀ·M of the tangent
    model's own modes (ζ = 0.04 of every elastic mode): before, the modes' ω came from the
    network's drive-stage spring (solve_modes' Rayleigh quotients read the springs): ζ of the
    tangent model's modes at 2.51 and 19.52 Hz were 0.073 and 0.069 instead of 0.04."""
    d = dt.load(_truck(tmp_path, idle=None))
    model, _ = time_model(d.loaded, Scenario(mean_torque=60.0))
    k = 2000.0  # the idle stage
    springs = tuple(
        replace(s, stiffness=k) if s.name == "clutch" else s for s in model.system.springs
    )
    tangent = solve_modes(replace(model.system, K=model.K_tangent, springs=springs))
    phi, w = tangent.shapes, tangent.omega
    C = model.C + model.C_contact - model.system.C  # the modal part
    zeta = np.diag(phi.T @ C @ phi)[tangent.n_rigid :] / (2.0 * w[tangent.n_rigid :])
    expected = damping_ratios(tangent, d.damping)[tangent.n_rigid :]
    np.testing.assert_allclose(zeta, expected, rtol=1e-9)
    assert np.allclose(expected, 0.04)


def test_a_dumped_config_with_an_idle_scenario_validates_again() -> None:
    """tune, sweep and tolerance re-validate the config with every field written out: the idle
    scenario's default mean torque and harmonic scale are not 'given' there."""
    from drivetrain_cli.config.schema import DrivetrainConfig

    config = dt.load(ROOT / "configs/paper_engine.yaml").config
    again = DrivetrainConfig.model_validate(config.model_dump())
    assert again.simulate.scenarios["idle"].harmonic_scale == 1.0
    assert again.engine.idle.harmonic_scale == 0.3

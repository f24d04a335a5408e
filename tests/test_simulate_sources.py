"""`simulate` takes its torques from ``sources:`` (issue 21): each source at its own DOF, its
orders of its own speed, its phases. In the linear limit (the P2 hybrid has no backlash and no
staged spring) the steady response equals `orders`' superposition at every DOF, with two
sources at order 2 (engine at the crank, motor in anti-phase at the rotor)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import drivetrain_cli as dt
from drivetrain_cli.analysis.time import kernel
from drivetrain_cli.analysis.time.integrate import COMPILED, linear_steady, simulate
from drivetrain_cli.analysis.time.metrics import harmonic_fit
from drivetrain_cli.config.simulate import Scenario
from drivetrain_cli.studies.simulate import excitation, time_model

ROOT = Path(__file__).resolve().parents[1]
P2 = ROOT / "configs" / "p2_hybrid.yaml"
RPM = 1800.0
BOUND = 2e-3  # as tests/test_time_linear_limit.py: the harmonic fit of ~20 periods
FAST = COMPILED if kernel.available() else "DOP853"


def _run():
    d = dt.load(P2)
    scenario = Scenario()
    model, _ = time_model(d.loaded, scenario)
    ex = excitation(d.loaded, model, scenario, RPM)
    period = 3 * 60.0 / RPM  # the wheel's order 1/3 of the crank repeats every 3 turns
    h = simulate(model, ex, 40 * period, 20 * period, method=FAST, rtol=1e-9)
    return d, model, ex, h


def test_simulate_excites_every_source_at_its_dof() -> None:
    d = dt.load(P2)
    scenario = Scenario()
    model, _ = time_model(d.loaded, scenario)
    ex = excitation(d.loaded, model, scenario, RPM)
    assert set(ex.sites) == {"crank", "rotor", "wheels"}
    k = [j for j, (o, s) in enumerate(zip(ex.orders, ex.sites, strict=True)) if o == 2.0]
    assert sorted(ex.sites[j] for j in k) == ["crank", "rotor"]
    assert {round(float(np.degrees(ex.phases[j]))) for j in k} == {0, 180}
    wheel = ex.sites.index("wheels")
    assert ex.orders[wheel] == pytest.approx(1.0 / 3.0, rel=1e-12)  # 1 per wheel turn, 3:1


@pytest.mark.parametrize("order", [2.0, 24.0, 1.0 / 3.0])
def test_linear_limit_equals_orders_with_two_sources(order: float) -> None:
    d, model, ex, h = _run()
    keep = h.steady
    omegas = np.unique(np.round(ex.orders, 12)) * ex.speed
    fit = harmonic_fit(h.t[keep], h.theta[:, keep], omegas)
    j = int(np.argmin(np.abs(omegas - order * ex.speed)))
    simulated = np.abs(fit[:, j]) * (order * ex.speed) ** 2
    result = d.orders(order, (RPM, RPM + 100.0), points=2).variants[0]
    expected = np.array([result.magnitude[dof][0] for dof in model.system.dofs])
    np.testing.assert_allclose(simulated, expected, rtol=BOUND, atol=1e-4 * expected.max())


def test_linear_start_is_the_superposition() -> None:
    """The run starts from Σ_k Re(A_k·e^{iψ_k}·H·b_k): the two order-2 torques' start equals
    the engine's alone plus the motor's alone."""
    d = dt.load(P2)
    scenario = Scenario()
    model, _ = time_model(d.loaded, scenario)
    ex = excitation(d.loaded, model, scenario, RPM)
    both, _ = linear_steady(model, ex, 0.01)
    parts = [
        replace(ex, amplitudes=np.where(np.array(ex.sites) == s, ex.amplitudes, 0.0))
        for s in sorted(set(ex.sites))
    ]
    total = sum(linear_steady(model, p, 0.01)[0] for p in parts)
    np.testing.assert_allclose(both, total, rtol=1e-12, atol=1e-15)

"""Harmonic balance through a staged (piecewise-linear) spring, the clutch damper's law: one
inertia J = 1 kg·m² on a two-stage spring to ground (1 N·m/rad to 0.5 rad, then 4 N·m/rad),
a damper of 0.1 N·m·s/rad, a mean torque of 0.3 N·m (inside the first stage) and a harmonic
torque. Small forcing: the linear FRF of the first stage; forcing that reaches the second
stage: the stable solutions equal long time integrations (scipy, the stage edges as events)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from drivetrain_cli.analysis.hb.condensed import Condensed
from drivetrain_cli.analysis.hb.continuation import newton
from drivetrain_cli.analysis.hb.fourier import fourier
from drivetrain_cli.analysis.hb.response import branch
from drivetrain_cli.analysis.hb.system import HBSystem
from drivetrain_cli.model.clutch import ClutchCurve
from drivetrain_cli.model.nonlinear import BacklashMeshes, StagedSprings

EDGE, K1, K2, C, TM = 0.5, 1.0, 4.0, 0.1, 0.3
CURVE = ClutchCurve(np.array([K1, K2]), np.array([EDGE]), ("1", "2"))


def spring(amplitude: float, H: int = 15) -> HBSystem:
    basis = fourier(H)

    def forcing(w: float) -> np.ndarray:
        F = np.zeros((basis.m, 1))
        F[0, 0], F[1, 0] = TM, amplitude
        return F

    none = BacklashMeshes(np.zeros(0), np.zeros(0), np.zeros(0))
    return HBSystem(
        np.eye(1), C * np.eye(1), np.zeros((1, 1)), np.zeros((1, 0)), np.zeros((0, 1)), none,
        np.eye(1), StagedSprings.plain((CURVE,)), forcing, basis, ("x",), ("clutch",),
    )  # fmt: skip


def first_stage(system: HBSystem, amplitude: float, w: float) -> np.ndarray:
    Q = np.zeros((system.basis.m, 1))
    h = amplitude / (K1 - w**2 + 1j * C * w)
    Q[0], Q[1], Q[2] = TM / K1, h.real, -h.imag
    return Q


def test_inside_one_stage_it_is_the_linear_frf() -> None:
    system = spring(0.01)
    found = branch(system, first_stage(system, 0.01, 0.3), 0.3, 2.0)
    t = found.trace
    h = 0.01 / np.abs(K1 - t.w**2 + 1j * C * t.w)
    np.testing.assert_allclose(np.hypot(found.Q[:, 1, 0], found.Q[:, 2, 0]), h, rtol=1e-9)
    assert not found.events and found.stable.all()


def test_reaching_the_second_stage_matches_time_integration() -> None:
    """At 0.1 N·m the resonance of the first stage (1 rad/s) drives it past 0.5 rad: the
    entry into stage 2 is located, the response hardens (the peak moves above 1 rad/s), and
    stable points equal 300 periods of integration within 0.5 %."""
    system = spring(0.1)
    found = branch(system, first_stage(system, 0.1, 0.3), 0.3, 2.0)
    t = found.trace
    assert any(e.kind == "stage 2 entered" for e in found.events)
    amp = np.hypot(found.Q[:, 1, 0], found.Q[:, 2, 0])
    assert t.w[np.argmax(amp)] > 1.02  # hardening: the peak above the first stage's 1 rad/s
    compared = 0
    for w in (0.8, 1.1, 1.5):
        i = int(np.argmin(np.abs(t.w - w)))
        if not found.stable[i]:
            continue
        compared += 1
        problem = Condensed.of(system)
        Q = problem.recover(newton(problem, t.X[i], w), w)
        k = np.arange(1, system.basis.H + 1)
        y0 = [Q[0, 0] + Q[1::2, 0].sum(), w * (k * Q[2::2, 0]).sum()]

        def rhs(time: float, y: np.ndarray, w: float = w) -> np.ndarray:
            torque = float(CURVE.torque(y[0]))
            return np.array([y[1], TM + 0.1 * np.cos(w * time) - C * y[1] - torque])

        T = 2.0 * np.pi / w
        sol = solve_ivp(rhs, (0.0, 300 * T), y0, rtol=1e-10, atol=1e-12, dense_output=True,
                        max_step=T / 50)  # fmt: skip
        grid = 280 * T + np.arange(20 * 256) * T / 256
        got = 2.0 * abs(np.mean(sol.sol(grid)[0] * np.exp(-1j * w * grid)))
        assert got == pytest.approx(float(np.hypot(Q[1, 0], Q[2, 0])), rel=5e-3), w
    assert compared >= 2

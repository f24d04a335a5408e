"""The harmonic balance condensed to the nonlinear rows (analysis/hb/condensed.py) solves the
full balance of every DOF: on a small shaft-and-wheel model with a backlash mesh whose contact
damper jumps at each entry, and a staged spring, the recovered coefficients satisfy the full
residual and equal an independent full-DOF solve to 1e-10; the AFT Jacobian with the located
contact entries is the derivative of the coefficients; the forcing homotopy lands on the
separating branch of the clearance oscillator that the frequency continuation finds."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import root

from drivetrain_cli.analysis.hb.condensed import Condensed
from drivetrain_cli.analysis.hb.continuation import newton
from drivetrain_cli.analysis.hb.fourier import fourier
from drivetrain_cli.analysis.hb.homotopy import forcing_homotopy
from drivetrain_cli.analysis.hb.response import branch
from drivetrain_cli.analysis.hb.system import HBSystem, entries
from drivetrain_cli.model.clutch import ClutchCurve
from drivetrain_cli.model.nonlinear import BacklashMeshes, StagedSprings

HALF = 0.05


def shaft_and_wheel(H: int, amplitude: float = 0.3) -> HBSystem:
    """DOFs: a hub on a staged spring to ground (two stages), a shaft on a spring from the hub,
    a loose wheel on the shaft through a backlash mesh (stiffness 200, contact damper 0.4),
    a drag torque 0.02 on the wheel balanced at the hub, a harmonic torque at the shaft."""
    basis = fourier(H)
    M = np.diag([1.0, 0.5, 0.05])
    K = np.array([[2.0, -2.0, 0.0], [-2.0, 2.0, 0.0], [0.0, 0.0, 0.0]])
    C = 0.02 * np.eye(3)

    def forcing(w: float) -> np.ndarray:
        F = np.zeros((basis.m, 3))
        F[0] = [0.02, 0.0, -0.02]
        F[1, 1] = amplitude
        return F

    law = BacklashMeshes(np.array([2 * HALF]), np.array([200.0]), np.array([0.4]))
    curve = ClutchCurve(np.array([1.0, 4.0]), np.array([0.2]), ("1", "2"))
    return HBSystem(
        M, C, K, np.zeros((3, 0)), np.array([[0.0, 1.0, -1.0]]), law, np.array([[1.0, 0.0, 0.0]]),
        StagedSprings.plain((curve,)), forcing, basis, ("hub", "shaft", "wheel"), ("mesh", "hub"),
    )  # fmt: skip


@pytest.fixture(scope="module")
def rattling():
    """A branch over 0.5-2.5 rad/s and a point on it where the wheel enters contact."""
    system = shaft_and_wheel(12)
    Q0 = np.zeros((system.basis.m, 3))
    Q0[0] = [0.0, -0.01, -0.01 - HALF - 1e-4]  # the static state: the drag on the drive flank
    found = branch(system, Q0, 0.5, 2.5)
    hits = [i for i, X in enumerate(found.trace.X)
            if entries(system, X, system.laws(X, found.trace.w[i])[1])]  # fmt: skip
    assert hits, "the wheel never leaves and re-enters contact: the test would not test"
    return system, found, hits[len(hits) // 2]


def test_condensed_solution_is_the_full_one(rattling) -> None:
    system, found, i = rattling
    w, Q = found.trace.w[i], found.Q[i]
    scale = np.abs(system.forcing(w)).max()
    assert np.abs(system.residual(Q, w)).max() <= 1e-10 * scale
    full = root(lambda q: system.residual(q.reshape(Q.shape), w).ravel(), Q.ravel() * (1 + 1e-6),
                method="hybr", options={"xtol": 1e-13})  # fmt: skip
    assert full.success
    np.testing.assert_allclose(full.x.reshape(Q.shape), Q, atol=1e-10 * np.abs(Q).max())


def test_jacobian_is_the_derivative_through_the_entries(rattling) -> None:
    """Central differences of the residual along a random direction converge to J·d (the
    contact entries, where the damper's force jumps, included)."""
    system, found, i = rattling
    problem, w, X = Condensed.of(system), found.trace.w[i], found.trace.X[i]
    _, J, Rw = problem.jacobian(X, w)
    d = np.random.default_rng(3).normal(size=X.shape) * np.abs(X).max()
    for eps in (1e-6, 1e-7):
        fd = (problem.residual(X + eps * d, w) - problem.residual(X - eps * d, w)) / (2 * eps)
        np.testing.assert_allclose(
            fd.ravel(), J @ d.ravel(), atol=1e-6 * np.abs(J @ d.ravel()).max()
        )
    dw = 1e-6 * w
    fd = (problem.residual(X, w + dw) - problem.residual(X, w - dw)).ravel() / (2 * dw)
    np.testing.assert_allclose(fd, Rw, atol=1e-6 * np.abs(Rw).max())


def test_forcing_homotopy_reaches_the_separating_branch() -> None:
    """Clearance oscillator (J = k = b = 1, ζ = 0.05, F_m = 0.1, F_a = 0.02) at Ω = 0.95,
    past the up-sweep jump (0.909): continued in the forcing from 10⁻³ of it, contact is lost
    on the way and the end is the separating solution of the frequency continuation."""
    basis = fourier(15)

    def forcing(w: float) -> np.ndarray:
        F = np.zeros((basis.m, 1))
        F[0, 0], F[1, 0] = 0.1, 0.02
        return F

    law = BacklashMeshes(np.array([2.0]), np.array([1.0]), np.array([0.0]))
    system = HBSystem(
        np.eye(1), 0.1 * np.eye(1), np.zeros((1, 1)), np.zeros((1, 0)), np.eye(1), law,
        np.zeros((0, 1)), StagedSprings.plain(()), forcing, basis, ("x",), ("gap",),
    )  # fmt: skip
    w = 0.95

    def linear(lam: float) -> np.ndarray:
        X = np.zeros((basis.m, 1))
        h = lam * 0.02 / (1.0 - w**2 + 0.1j * w)
        X[0], X[1], X[2] = 1.1, h.real, -h.imag
        return X

    X = forcing_homotopy(system, linear, w)
    assert (basis.samples(X)[:, 0] < 1.0).any()  # contact lost: x enters the gap
    Q = np.zeros((basis.m, 1))
    Q[0], Q[1] = 1.1, 0.02 / (1.0 - 0.4**2)
    found = branch(system, Q, 0.4, 1.4)
    t = found.trace
    i = int(np.flatnonzero(np.sign(t.w[1:] - w) * np.sign(t.w[:-1] - w) <= 0.0)[-1])
    u = (w - t.w[i]) / (t.w[i + 1] - t.w[i])
    on_branch = newton(Condensed.of(system), (1 - u) * t.X[i] + u * t.X[i + 1], w)
    np.testing.assert_allclose(X, on_branch, atol=1e-8)

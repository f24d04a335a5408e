"""Validation of the time-domain integrator against closed forms and the linear model (issue 13)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from drivetrain_cli.analysis import ModalDamping, frequency_response, solve_modes
from drivetrain_cli.analysis.time import kernel
from drivetrain_cli.analysis.time.integrate import COMPILED, Excitation, simulate
from drivetrain_cli.analysis.time.metrics import harmonic_fit
from drivetrain_cli.analysis.time.model import build_time_model
from drivetrain_cli.config import load
from drivetrain_cli.model import GearMesh, Inertia, Network, Shaft
from drivetrain_cli.model.clutch import ClutchCurve

UNDAMPED = ModalDamping((0.0,))
FAST = COMPILED if kernel.available() else "DOP853"  # the same error control, compiled or not
IW, IG, RA, RB, KG, GAP = 2.0e-3, 5.0e-3, 0.03, 0.05, 1.0e6, 2.0e-4  # SI; GAP total clearance


def pair(extra_shaft: bool = False) -> Network:
    """A wheel w meshed through a clearance with a gear g (and g on a shaft to a hub h)."""
    inertias = [Inertia("w", IW), Inertia("g", IG)]
    couplings: list = [GearMesh("mesh", "w", "g", RA, RB, KG, backlash=GAP)]
    if extra_shaft:
        inertias.append(Inertia("h", 4.0e-3))
        couplings.append(Shaft("shaft", "g", "h", 300.0))
    return Network(
        "clearance", tuple(inertias), tuple(couplings), {"engine": "h" if extra_shaft else "g"}
    )


def free(model, theta0: np.ndarray, duration: float, **kw):
    ex = Excitation(model.system.roles["engine"], 600.0, 0.0, np.zeros(0), np.zeros(0))
    start = (theta0, np.zeros(model.n))
    return simulate(model, ex, duration, 0.0, start=start, **kw)


def clearance_period(m_e: float, k: float, b: float, X: float) -> float:
    """Free period [s] of m_e·ẍ + k·g(x) = 0, g the dead zone of half width b, amplitude X > b.

    A quarter period is the free flight from x = 0 to b at the contact speed v = ω·(X − b),
    t₁ = b/(ω(X − b)), plus a quarter of the contact oscillation about x = b, t₂ = π/(2ω),
    ω = √(k/m_e): T = (2π/ω)·[1 + 2b/(π(X − b))] (matching the piecewise-linear solutions at the
    switching points: Den Hartog, Mechanical Vibrations, 4th ed., 1956, §8.2, a spring with
    clearance; Shaw & Holmes, J. Sound Vib. 90, 1983).
    """
    w = np.sqrt(k / m_e)
    return 2 * np.pi / w * (1 + 2 * b / (np.pi * (X - b)))


@pytest.mark.parametrize("ratio", [1.2, 3.0, 20.0])
def test_clearance_oscillator_free_period(ratio):
    """Simulated free period of the single relative DOF matches the closed form to 0.1 %."""
    model = build_time_model(pair(), damping=UNDAMPED, contact_damping=0.0)
    b = GAP / 2
    X = ratio * b
    theta0 = np.array([X / RA, 0.0])  # x = Ra·θw + Rb·θg = X, at rest
    m_e = 1.0 / (RA**2 / IW + RB**2 / IG)  # the relative coordinate's effective mass
    expected = clearance_period(m_e, KG, b, X)
    h = free(model, theta0, 6.5 * expected, method="DOP853", rtol=1e-10)
    x = model.D_b[0] @ h.theta
    up = np.flatnonzero((x[:-1] < 0.0) & (x[1:] >= 0.0))
    crossings = h.t[up] - x[up] * (h.t[up + 1] - h.t[up]) / (x[up + 1] - x[up])
    periods = np.diff(crossings)
    assert periods.size >= 5
    np.testing.assert_allclose(periods, expected, rtol=1e-3)
    # and the amplitude is kept: no damping anywhere
    assert np.max(np.abs(x[h.t > 5 * expected])) == pytest.approx(X, rel=1e-3)


def test_undamped_free_vibration_conserves_energy():
    """Kinetic + strain energy (the backlash's included) is constant over 1000 periods."""
    model = build_time_model(pair(extra_shaft=True), damping=UNDAMPED, contact_damping=0.0)
    linear = tuple(s for s in model.system.springs if s.name != "mesh")
    modal = solve_modes(replace(model.system, K=model.K, springs=linear))  # the linear part
    lowest = modal.omega[modal.omega > 0.0].min()
    theta0 = np.array([4 * GAP / RA, 0.0, -2.0e-3])
    duration = 1000 * 2 * np.pi / lowest
    rtol = 1e-11
    h = free(model, theta0, duration, method=FAST, rtol=rtol)
    e = model.energy(h.theta, h.omega)
    # An explicit Runge-Kutta pair is not symplectic: its energy error accumulates. Each smooth
    # period of the motion and each located contact switch (a state taken from the order-4
    # continuous extension) adds at most about the relative local error rtol to the state, 2·rtol
    # to the quadratic energy. Measured: 0.57·rtol·(events + periods) at rtol 1e-9, 1e-10 and
    # 1e-11 (DP54), 0.2-0.3 with DOP853; before the switches were located, DOP853 drifted
    # 1.04e-6 here, over this bound (2.2e-7).
    events = h.events.times.size
    assert events > 1000  # the clearance is crossed about ten times a period
    assert np.max(np.abs(e / e[0] - 1.0)) <= 2.0 * rtol * (events + 1000)
    x = model.D_b[0] @ h.theta
    assert np.any(np.abs(x) < GAP / 2) and np.any(np.abs(x) > GAP / 2)  # it does cross the gap


def linear_model(path: str):
    """The config's driveline with every backlash removed and the clutch as a one-stage curve."""
    loaded = load(path)
    net = loaded.network()
    couplings = tuple(
        replace(c, backlash=0.0) if isinstance(c, GearMesh) else c for c in net.couplings
    )
    net = replace(net, couplings=couplings)
    clutch = next(c for c in net.couplings if c.name == net.roles["clutch"])
    assert isinstance(clutch, Shaft)
    model = build_time_model(
        net,
        clutch=clutch.name,
        clutch_curve=ClutchCurve.linear(clutch.stiffness),
        damping=ModalDamping((0.05,)),
    )
    return model


@pytest.mark.parametrize("path", ["configs/paper_engine.yaml", "configs/rwd_propshaft.yaml"])
def test_linear_limit_matches_frf_times_harmonic(path):
    """No backlash, a one-stage clutch without friction (through the nonlinear law), two orders:
    the steady amplitude and phase at every DOF equal FRF × harmonic to 0.5 %."""
    model = linear_model(path)
    assert model.D_s.shape[0] == 1 and model.D_b.shape[0] == 0
    system = model.system
    engine = system.roles["engine"]
    rpm, orders, amps = 1800.0, np.array([2.0, 4.0]), np.array([180.0, 40.0])
    ex = Excitation(engine, rpm, 0.0, orders, amps, system.roles.get("vehicle"))
    period = 60.0 / rpm
    h = simulate(model, ex, 12 * period, 2 * period, rtol=1e-8)
    keep = h.steady
    omegas = orders * ex.speed
    fit = harmonic_fit(h.t[keep], h.theta[:, keep], omegas)
    modal = solve_modes(system)
    for k, (w, a) in enumerate(zip(omegas, amps, strict=True)):
        frf = frequency_response(modal, np.array([w / 2 / np.pi]), engine, ModalDamping((0.05,)))
        expected = frf.receptance[:, 0] * a
        np.testing.assert_allclose(np.abs(fit[:, k]), np.abs(expected), rtol=5e-3)
        phase = np.angle(fit[:, k] / expected)
        np.testing.assert_allclose(phase, 0.0, atol=5e-3)

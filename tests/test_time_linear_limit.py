"""The time model in its linear limit (no separation, linear clutch) is the linear model.

Its damping must be the C that ``frf`` and ``orders`` use (modal damping of the modes with every
mesh in contact, issue 18 item 6), so that the steady response equals FRF × harmonic at every
DOF: on every bundled config (its backlash removed, its clutch through the staged law as one
stage), and on an e-axle whose two backlash meshes sit in the power path and never separate
under the mean torque (tests/configs/e_axle.yaml). The old time model formed its modal damping
from the modes with the backlash meshes removed: 0.37 × the orders result at the e-axle's
first pinion.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from drivetrain_cli.analysis import frequency_response, solve_modes
from drivetrain_cli.analysis.time import kernel
from drivetrain_cli.analysis.time.integrate import COMPILED, Excitation, simulate
from drivetrain_cli.analysis.time.metrics import harmonic_fit, wheel_rattle
from drivetrain_cli.analysis.time.model import build_time_model
from drivetrain_cli.analysis.time.study import linear_order_acceleration
from drivetrain_cli.api import config_damping
from drivetrain_cli.config import load
from drivetrain_cli.model import GearMesh
from drivetrain_cli.model.clutch import ClutchCurve
from drivetrain_cli.model.elements import Shaft
from drivetrain_cli.studies.engine import engine_of, torque_harmonic

FAST = COMPILED if kernel.available() else "DOP853"
CONFIGS = sorted(str(p) for p in Path("configs").glob("*.yaml"))
E_AXLE = "tests/configs/e_axle.yaml"
# rtol 1e-8 on ~20 periods: the harmonic fit of the steady part is good to ~1e-5; the bound
# leaves room for the start transient (decaying with the lowest damped mode) only
BOUND = 2e-3


def steady_fit(model, ex, periods: int = 40, settle: int = 25):
    period = 60.0 / ex.rpm
    h = simulate(model, ex, periods * period, settle * period, method=FAST, rtol=1e-9)
    keep = h.steady
    return h, harmonic_fit(h.t[keep], h.theta[:, keep], ex.orders * ex.speed)


def assert_receptance(model, ex, fit, damping):
    system = model.system
    modal = solve_modes(system)
    for k, (order, amp) in enumerate(zip(ex.orders, ex.amplitudes, strict=True)):
        f = order * ex.speed / (2.0 * np.pi)
        frf = frequency_response(modal, np.array([f]), ex.at, damping)
        expected = frf.receptance[:, 0] * amp
        scale = np.abs(expected).max()
        np.testing.assert_allclose(fit[:, k], expected, rtol=BOUND, atol=BOUND * 1e-2 * scale)


def linear_network(path: str):
    """The config's network, every backlash removed, and its clutch spring's name (or None)."""
    loaded = load(path)
    net = loaded.network()
    couplings = tuple(
        replace(c, backlash=0.0) if isinstance(c, GearMesh) else c for c in net.couplings
    )
    net = replace(net, couplings=couplings)
    clutch = next((c for c in net.couplings if c.name == net.roles.get("clutch")), None)
    return loaded, net, clutch if isinstance(clutch, Shaft) else None


@pytest.mark.parametrize("path", CONFIGS)
def test_every_bundled_config_in_its_linear_limit_is_the_frf(path):
    """Backlash removed, a Shaft clutch through the staged law as one stage: θ = H·T at every
    DOF, amplitude and phase, with the config's own damping."""
    loaded, net, clutch = linear_network(path)
    damping = config_damping(loaded)
    model = build_time_model(
        net,
        clutch=clutch.name if clutch else None,
        clutch_curve=ClutchCurve.linear(clutch.stiffness) if clutch else None,
        damping=damping,
    )
    system = model.system
    engine = system.roles.get("engine", system.dofs[0])
    ex = Excitation(
        engine, 1800.0, 0.0, np.array([2.0, 4.0]), np.array([180.0, 40.0]),
        system.roles.get("vehicle"),
    )  # fmt: skip
    _, fit = steady_fit(model, ex)
    assert_receptance(model, ex, fit, damping)


def e_axle_model(contact_damping: float = 0.0):
    loaded = load(E_AXLE)
    model = build_time_model(
        loaded.network(), damping=config_damping(loaded), contact_damping=contact_damping
    )
    engine, _ = engine_of(loaded)
    harmonic = torque_harmonic(engine, 24.0)
    ex = Excitation("rotor", 1681.0, 150.0, np.array([24.0]), np.array([4.0]), "v")
    return loaded, model, ex, harmonic


def test_e_axle_backlash_in_the_power_path_is_the_linear_model():
    """Both meshes stay in contact (0 impacts, contact fraction 1): the order-24 response at
    every DOF equals the FRF and the ``orders`` acceleration (before: 0.37 at p1)."""
    loaded, model, ex, harmonic = e_axle_model()
    assert len(model.names_b) == 2
    h, fit = steady_fit(model, ex, periods=200, settle=120)
    for w in wheel_rattle(h):
        assert w.impacts_per_s + w.coast_impacts_per_s == 0.0
        assert w.contact_fraction == 1.0
    assert_receptance(model, ex, fit, config_damping(loaded))
    system = model.system
    w = 24.0 * ex.speed
    orders = linear_order_acceleration(
        system, config_damping(loaded), "rotor", harmonic, system.dofs, np.array([1681.0, 1700])
    )[:, 0]
    simulated = np.abs(fit[:, 0]) * w**2
    np.testing.assert_allclose(simulated, orders, rtol=BOUND, atol=1e-5 * orders.max())


def test_e_axle_contact_damper_is_added_to_the_linear_damping():
    """With ζ_c > 0 the time model is the linear model plus the contact dampers in contact:
    the response equals (K − ω²M + iω(C_lin + Σ c·d·dᵀ))⁻¹·T, not the plain FRF."""
    _, model, ex, _ = e_axle_model(contact_damping=0.05)
    _, fit = steady_fit(model, ex, periods=200, settle=120)
    system = model.system
    w = 24.0 * ex.speed
    plain = build_time_model(load(E_AXLE).network(), contact_damping=0.0)
    C = plain.C + model.C_contact
    Z = system.K - w**2 * system.M + 1j * w * C
    expected = np.linalg.solve(Z, system.selector("rotor")) * 4.0
    np.testing.assert_allclose(fit[:, 0], expected, rtol=BOUND, atol=1e-5 * abs(expected).max())
    Z_lin = Z - 1j * w * model.C_contact
    frf = np.linalg.solve(Z_lin, system.selector("rotor")) * 4.0
    assert abs(fit[1, 0]) > 1.03 * abs(frf[1])  # the damper is seen at the first pinion


@pytest.mark.parametrize("path", ["configs/paper_engine.yaml", E_AXLE])
def test_contact_recovers_the_linear_damping_and_flight_damping_is_passive(path):
    """With every mesh in contact C + Σ c·d·dᵀ is the linear model's C (modes with the meshes
    in contact, as frf uses); with any set of meshes free the damping left is positive
    semi-definite (no mesh gives up more than C has across it)."""
    from drivetrain_cli.analysis.damping import damping_ratios, modal_damping_matrix

    loaded = load(path)
    damping = config_damping(loaded)
    model = build_time_model(loaded.network(), damping=damping, contact_damping=0.0)
    system = model.system
    modal = solve_modes(system)
    C_lin = system.C + modal_damping_matrix(modal, damping_ratios(modal, damping))
    np.testing.assert_allclose(model.C + model.C_contact, C_lin, atol=1e-9 * np.abs(C_lin).max())
    L = np.linalg.inv(np.linalg.cholesky(system.M))
    c, D = model.backlash.damping, model.D_b
    assert np.all(c > 0.0)
    for free in range(2 ** len(c)):  # every subset of free meshes
        on = np.array([(free >> j) & 1 == 0 for j in range(len(c))])
        C = model.C + D[on].T @ (c[on][:, None] * D[on])
        assert np.linalg.eigvalsh(L @ C @ L.T).min() >= -1e-9 * np.abs(C_lin).max()

"""The time model in its linear limit (no separation, linear clutch) is the linear model.

Its damping must be the C that ``frf`` and ``orders`` use (modal damping of the modes with every
mesh in contact, issue 18 item 6, and each backlash mesh's contact damper, which the config's
network carries in every analysis: model/contact.py), so that the steady response equals FRF ×
harmonic at every DOF: on every bundled config (its backlash removed, its clutch through the
staged law as one stage; and with its backlash, where no mesh separates), and on an e-axle whose
two backlash meshes sit in the power path and never separate under the mean torque
(tests/configs/e_axle.yaml). The old time model formed its modal damping from the modes with
the backlash meshes removed: 0.37 × the orders result at the e-axle's first pinion; then, with
the default contact damper in the time model only, 1.062 ×.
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
from drivetrain_cli.api import load as load_driveline
from drivetrain_cli.config import load
from drivetrain_cli.config.simulate import Scenario
from drivetrain_cli.model import GearMesh
from drivetrain_cli.model.assembly import assemble
from drivetrain_cli.model.clutch import ClutchCurve
from drivetrain_cli.model.elements import Shaft
from drivetrain_cli.studies.engine import engine_of, torque_harmonic
from drivetrain_cli.studies.simulate import excitation, time_model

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


def has_backlash(path: str) -> bool:
    """A config with backlash and an engine whose orders excite it (the clearance oscillator of
    the harmonic balance has neither engine nor orders: tests/test_hb_acceptance.py)."""
    loaded = load(path)
    lash = any(isinstance(c, GearMesh) and c.backlash > 0.0 for c in loaded.network().couplings)
    return lash and loaded.config.engine is not None


#: every bundled config with backlash, run with it, and the e-axle (backlash in the power path)
#: with (speed [rpm], harmonic scale [-], periods, settle periods) where no mesh separates:
#: paper_engine's loose wheels rest on a flank under their drag torques at 1/1000 of the harmonics
LASHED = {p: (1800.0, 1e-3, 40, 25) for p in CONFIGS if has_backlash(p)} | {
    E_AXLE: (1681.0, 1.0, 200, 120)
}


@pytest.mark.parametrize("path", sorted(LASHED))
def test_backlash_in_contact_with_the_default_contact_damper_is_the_api_frf(path):
    """The config's own time model (its backlash, its simulate.contact_damping: default
    ζ_c = 0.05, drag torques and clutch), where no mesh separates, is the linear model: its
    response equals the API's FRF × harmonic at every DOF, amplitude and phase. Before, the
    contact damper was only in the time model: 1.062 × the ``orders`` result at the e-axle's
    first pinion."""
    rpm, scale, periods, settle = LASHED[path]
    driveline = load_driveline(path)
    loaded = driveline.loaded
    scenario = Scenario(mean_torque=150.0, harmonic_scale=scale)
    model, _ = time_model(loaded, scenario)
    assert model.names_b and np.all(model.backlash.damping > 0.0)
    ex = excitation(loaded, model, scenario, rpm)
    h, fit = steady_fit(model, ex, periods=periods, settle=settle)
    for w in wheel_rattle(h):
        assert w.impacts_per_s + w.coast_impacts_per_s == 0.0
        assert w.contact_fraction == 1.0
    frf = driveline.frf(frequencies_hz=ex.orders * rpm / 60.0, excite=ex.at)
    assert frf.dofs == model.system.dofs
    expected = frf.receptance * ex.amplitudes[None, :]
    # the start is the linear steady state: the fit is good to ~1e-7 (paper_engine's damper-less
    # old linear model was 6e-6 off at its loose wheels, the e-axle's 6e-2)
    np.testing.assert_allclose(fit, expected, rtol=1e-6, atol=1e-6 * np.abs(expected).max())


def test_e_axle_simulate_equals_orders_at_every_dof():
    """``simulate``'s order-24 acceleration at 1681 rpm and 150 N·m equals ``orders`` (the API's
    linear model, its contact dampers in C) at every DOF; before 1.0616 × at p1."""
    driveline = load_driveline(E_AXLE)
    loaded = driveline.loaded
    scenario = Scenario(mean_torque=150.0)
    model, _ = time_model(loaded, scenario)
    ex = excitation(loaded, model, scenario, 1681.0)
    _, fit = steady_fit(model, ex, periods=200, settle=120)
    engine, _ = engine_of(loaded)
    system = driveline.system
    orders = linear_order_acceleration(
        system, driveline.damping, "rotor", torque_harmonic(engine, 24.0), system.dofs,
        np.array([1681.0, 1700.0]),
    )[:, 0]  # fmt: skip
    simulated = np.abs(fit[:, 0]) * (24.0 * ex.speed) ** 2
    np.testing.assert_allclose(simulated, orders, rtol=BOUND, atol=1e-5 * orders.max())


def test_contact_damper_is_the_kahraman_singh_value_in_the_linear_model():
    """The damper the e-axle's network carries on each backlash mesh is 2·ζ_c·√(k·m_e),
    m_e = 1/(d·M⁻¹·d) (Kahraman & Singh 1990), ζ_c = simulate.contact_damping; the linear C
    has it, and the contact law applies it in contact (its own damping plus its share)."""
    from drivetrain_cli.model.contact import with_contact_dampers

    loaded = load(E_AXLE)
    network = loaded.network()
    system = assemble(network)
    plain = build_time_model(network, damping=config_damping(loaded), contact_damping=0.0)
    for name in ("first stage", "second stage"):
        spring = next(s for s in system.springs if s.name == name)
        d = spring.deflection
        m_e = 1.0 / (d @ np.linalg.solve(system.M, d))
        assert spring.damping == pytest.approx(2.0 * 0.05 * np.sqrt(spring.stiffness * m_e))
        j = plain.names_b.index(name)
        assert plain.backlash.damping[j] >= spring.damping
    assert with_contact_dampers(network, 0.1) == network  # a damped mesh keeps its damper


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

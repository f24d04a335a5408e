"""Vibration absorbers (issue 10, item 7): the tuned absorber holds its host still at its tuning
frequency (Den Hartog 1956, ch. 3); the centrifugal pendulum absorber is an order-dependent
inertia J_eff(n) = m(r+l)²·n_t²/(n_t² − n²), applied order by order in `orders` and `campbell`."""

from __future__ import annotations

import json
import math
from dataclasses import replace

import numpy as np
import pytest
from typer.testing import CliRunner

from drivetrain_cli.analysis import solve_modes
from drivetrain_cli.analysis.absorbers import order_modes, order_receptance
from drivetrain_cli.analysis.damping import ModalDamping
from drivetrain_cli.analysis.frf import frequency_response
from drivetrain_cli.analysis.orders import OrderProblem, TorqueHarmonic, critical_speeds
from drivetrain_cli.cli import app
from drivetrain_cli.config import load
from drivetrain_cli.config.network_staged import pendulum_absorbers
from drivetrain_cli.model import Inertia, Network, Shaft, assemble
from drivetrain_cli.model.absorbers import PendulumAbsorber, tuned_absorber

CPVA = "configs/engine_cpva.yaml"
UNDAMPED = ModalDamping(0.0)
runner = CliRunner()


def host_chain(absorber: bool) -> Network:
    """Host J1 = 0.2 -k = 5e4- J2 = 0.5 (kg·m², N·m/rad), with a tuned absorber on J1."""
    inertias = [Inertia("j1", 0.2), Inertia("j2", 0.5)]
    couplings = [Shaft("k", "j1", "j2", 5.0e4)]
    if absorber:
        disk, spring = tuned_absorber("ta", "j1", 0.01, 0.01 * (2 * math.pi * 40.0) ** 2)
        inertias.append(disk)
        couplings.append(spring)
    return Network("chain", tuple(inertias), tuple(couplings), {"engine": "j1"})


@pytest.mark.parametrize("excite", ["j1", "j2"])
def test_tuned_absorber_holds_its_host_still(excite: str) -> None:
    """Undamped, tuned to 40 Hz: the host j1 does not move at 40 Hz whatever is excited; with the
    torque on the host, the absorber's spring carries it all, θ_a = −T/k_a (Den Hartog)."""
    f = np.array([40.0])
    with_ta = solve_modes(assemble(host_chain(True)))
    without = solve_modes(assemble(host_chain(False)))
    h = frequency_response(with_ta, f, excite, UNDAMPED).receptance
    h0 = frequency_response(without, f, excite, UNDAMPED).receptance
    s = with_ta.system
    assert abs(s.selector("j1") @ h[:, 0]) < 1e-9 * abs(without.system.selector("j1") @ h0[:, 0])
    if excite == "j1":
        k_a = 0.01 * (2 * math.pi * 40.0) ** 2
        assert (s.selector("ta") @ h[:, 0]).real == pytest.approx(-1.0 / k_a, rel=1e-9)
    off = frequency_response(with_ta, np.array([30.0]), excite, UNDAMPED).receptance
    assert abs(s.selector("j1") @ off[:, 0]) > 1e-3 * abs(s.selector("j2") @ off[:, 0])


def test_pendulum_closed_forms() -> None:
    p = PendulumAbsorber("p", "f", mass=1.2, pivot_radius=0.09, length=0.0225)
    assert p.tuned_order == pytest.approx(2.0, rel=1e-15)
    assert p.inertia == pytest.approx(1.2 * 0.1125**2, rel=1e-15)
    assert p.effective_inertia(0.0) == pytest.approx(p.inertia, rel=1e-15)
    assert p.effective_inertia(1.0) == pytest.approx(p.inertia * 4.0 / 3.0, rel=1e-15)
    assert p.effective_inertia(4.0) == pytest.approx(-p.inertia / 3.0, rel=1e-15)
    assert math.isinf(p.effective_inertia(2.0))


@pytest.mark.parametrize("order", [1.0, 1.5, 3.0])
def test_pendulum_inertia_matches_the_explicit_pendulum_dof(order: float) -> None:
    """The linearised pendulum as its own DOF φ (mass matrix [[m(r+l)², ml(l+r)], [ml(l+r),
    ml²]], stiffness m·r·l·Ω² on φ), solved directly at ω = nΩ, gives the host the response of
    J_eff(n)."""
    m, r, ln = 0.8, 0.08, 0.02  # n_t = 2
    p = PendulumAbsorber("p", "j1", m, r, ln)
    base = host_chain(False)
    modal = solve_modes(assemble(base))
    speeds = np.array([900.0, 2100.0, 4000.0])  # rpm
    f = order * speeds / 60.0
    h = order_receptance(modal, f, "j1", UNDAMPED, (p,), order)
    for k, (rpm, hz) in enumerate(zip(speeds, f, strict=True)):
        w, big_omega = 2 * math.pi * hz, 2 * math.pi * rpm / 60.0
        M = np.diag([0.2, 0.5, 0.0])
        c = m * ln * (ln + r)
        M[np.ix_([0, 2], [0, 2])] += [[m * (r + ln) ** 2, c], [c, m * ln * ln]]
        K = np.zeros((3, 3))
        K[:2, :2] = 5.0e4 * np.array([[1.0, -1.0], [-1.0, 1.0]])
        K[2, 2] = m * r * ln * big_omega**2
        x = np.linalg.solve(K - w * w * M, np.array([1.0, 0.0, 0.0]))
        assert h[0, k].real == pytest.approx(x[0], rel=1e-9)
        assert h[1, k].real == pytest.approx(x[1], rel=1e-9)


def cpva_problem(pendulums: tuple, inertia_added: float = 0.0) -> OrderProblem:
    network = load(CPVA).network()
    if inertia_added:
        network = replace(
            network,
            inertias=tuple(
                replace(i, inertia=i.inertia + inertia_added) if i.name == "f" else i
                for i in network.inertias
            ),
        )
    modal = solve_modes(assemble(network))
    return OrderProblem(modal, TorqueHarmonic.constant(2.0, 80.0), "e", UNDAMPED, pendulums)


def test_pendulum_cancels_its_order_at_every_speed() -> None:
    """Tuned to order 2, undamped: the order-2 response of the flywheel is zero at every speed;
    the same pendulums taken as a constant inertia J_p leave it as large as without them."""
    (p,) = pendulum_absorbers(load(CPVA).config.network)
    assert p.tuned_order == pytest.approx(2.0, rel=1e-14) and p.host == "f"
    rpm = np.linspace(800.0, 6400.0, 57)
    rpm = rpm[np.all(np.abs(rpm[:, None] - [1008.0, 1552.0]) > 5.0, axis=1)]  # not at resonances
    bare = cpva_problem(())
    s = bare.modal.system.selector("f")
    a_bare = np.abs(s @ bare.acceleration(rpm))
    a_cpva = np.abs(s @ cpva_problem((p,)).acceleration(rpm))
    a_const = np.abs(s @ cpva_problem((), p.inertia).acceleration(rpm))
    assert np.all(a_cpva < 1e-9 * a_bare)
    assert np.all(a_const > 0.05 * a_bare)


def test_campbell_applies_the_pendulum_per_order() -> None:
    loaded = load(CPVA)
    (p,) = pendulum_absorbers(loaded.config.network)
    network = loaded.network()
    system = assemble(network)
    # order 1: the flywheel's inertia is J_f + J_eff(1) = J_f + 4/3·J_p, a separately built model
    heavier = replace(
        network,
        inertias=tuple(
            replace(i, inertia=i.inertia + p.effective_inertia(1.0)) if i.name == "f" else i
            for i in network.inertias
        ),
    )
    ref = solve_modes(assemble(heavier))
    _, hz, _ = order_modes(system, (p,), 1.0)
    np.testing.assert_allclose(hz, ref.frequencies_hz[ref.n_rigid :], rtol=1e-10)
    # order 2: the flywheel held still, the limit of a huge flywheel inertia
    pinned = replace(
        network,
        inertias=tuple(
            replace(i, inertia=i.inertia * 1e9) if i.name == "f" else i for i in network.inertias
        ),
    )
    lim = solve_modes(assemble(pinned)).frequencies_hz
    _, hz2, text = order_modes(system, (p,), 2.0)
    np.testing.assert_allclose(hz2, lim[lim > 1e-2], rtol=1e-6)
    assert "held still" in text[0]
    found = critical_speeds(solve_modes(system), [1.0, 2.0], (0.0, 6500.0), (p,))
    assert {c.order for c in found} == {1.0, 2.0}
    crossing = next(c for c in found if c.order == 2.0)
    assert crossing.rpm == pytest.approx(60.0 * crossing.frequency_hz / 2.0, rel=1e-14)
    assert any(abs(crossing.frequency_hz - f) < 1e-6 * f for f in hz2)


def test_orders_and_campbell_commands_on_the_cpva_config() -> None:
    result = runner.invoke(app, ["campbell", CPVA, "--orders", "2", "--json", "--no-plots"])
    assert result.exit_code == 0, result.output
    speeds = json.loads(result.output)["critical_speeds"]
    assert speeds and all("held still" in c["description"] for c in speeds)
    result = runner.invoke(app, ["orders", CPVA, "--json", "--no-plots"])
    assert result.exit_code == 0, result.output
    accel = json.loads(result.output)["acceleration"]
    assert max(accel["f"]) < 1e-6 * max(accel["e"])  # order 2 holds the flywheel still
    result = runner.invoke(app, ["validate", CPVA])
    assert "pendulum absorber 'cpva' on 'f', tuned to order 2" in result.output
    assert "tuned absorber 'crank_damper' on 'e': tuned to 250 Hz" in result.output


def test_a_reduction_that_removes_the_host_is_refused() -> None:
    from drivetrain_cli.analysis.reduction import reduce_network
    from drivetrain_cli.errors import ModelError

    loaded = load(CPVA)
    (p,) = pendulum_absorbers(loaded.config.network)
    reduced = reduce_network(loaded.network(), keep=["e", "gi", "os", "v"], method="guyan").reduced
    with pytest.raises(ModelError, match="its host 'f' is not in"):
        order_modes(reduced, (p,), 1.0)
    kept = reduce_network(loaded.network(), keep=["e", "f", "gi", "os", "v"], method="guyan")
    _, hz, _ = order_modes(kept.reduced, (p,), 2.0)
    # the flywheel held still grounds the driveline: one mode fewer, and no rigid-body mode
    assert hz.size == kept.reduced.size - 1 and hz[0] > 0.5

"""Rattle criteria: the paper's acceleration ratio (Sec. 3.1) and loose-wheel drag torque."""

from __future__ import annotations

import numpy as np
import pytest

from drivetrain_cli.analysis import ModalDamping, solve_modes
from drivetrain_cli.analysis.orders import OrderProblem, TorqueHarmonic, order_response
from drivetrain_cli.analysis.rattle import drag_rattle, exceedance_ranges, ratio_rattle
from drivetrain_cli.errors import ModelError
from drivetrain_cli.model import GearMesh, Inertia, Network, Shaft, assemble

I_F, I_H, K = 0.1, 0.01, 1000.0


def test_ranges_of_a_sine_with_and_without_refinement() -> None:
    x = np.linspace(0.1, 10.0, 200)
    coarse = exceedance_ranges(x, np.sin(x))
    exact = exceedance_ranges(x, np.sin(x), lambda v: float(np.sin(v)))
    assert len(exact) == 2
    assert exact[0] == pytest.approx((0.1, np.pi), abs=1e-10)
    assert exact[1] == pytest.approx((2 * np.pi, 3 * np.pi), abs=1e-10)
    assert np.allclose(np.array(coarse), np.array(exact), atol=2e-3)


def test_ranges_open_at_both_ends_and_none() -> None:
    x = np.linspace(0.0, 1.0, 11)
    tent = exceedance_ranges(x, 0.5 - np.abs(x - 0.5) - 0.25)
    assert np.allclose(tent, [[0.25, 0.75]])
    assert exceedance_ranges(x, x - 2.0) == ()
    assert np.allclose(exceedance_ranges(x, np.cos(3.0 * x)), [[0.0, np.pi / 6.0]], atol=2e-2)
    assert np.allclose(exceedance_ranges(x, x - 0.55), [[0.55, 1.0]])
    assert np.allclose(exceedance_ranges(x, x + 1.0), [[0.0, 1.0]])
    with pytest.raises(ModelError):
        exceedance_ranges(x[::-1], x)


def two_mass_problem(torque: float = 1.0, zeta: float = 0.05) -> OrderProblem:
    network = Network(
        "two",
        (Inertia("f", I_F), Inertia("h", I_H)),
        (Shaft("clutch", "f", "h", K, group="clutch spring"),),
        {"engine": "f", "gearbox": "h"},
    )
    modal = solve_modes(assemble(network))
    return OrderProblem(modal, TorqueHarmonic.constant(2.0, torque), "f", ModalDamping((zeta,)))


@pytest.mark.parametrize("zeta", [0.01, 0.05, 0.2])
def test_ratio_rattle_of_two_masses_ends_where_transmissibility_is_one(zeta: float) -> None:
    """Driven at f, the only elastic mode's modal damping is a dashpot c across the clutch, so
    θ_h/θ_f = (k + iωc)/(k − ω²I_h + iωc), whose modulus is 1 at ω² = 2k/I_h for any c."""
    response = order_response(two_mass_problem(zeta=zeta), np.linspace(100.0, 9000.0, 300))
    result = ratio_rattle(response, "f", "h")
    end = 60.0 * np.sqrt(2.0 * K / I_H) / (2.0 * np.pi) / 2.0
    assert len(result.ranges) == 1
    assert result.ranges[0] == pytest.approx((100.0, end), rel=1e-9)
    inside = response.rpm < end
    assert np.all(result.ratio[inside] > 1.0) and np.all(result.ratio[~inside] < 1.0)


def test_drag_rattle_boundaries_balance_inertia_and_drag_torque() -> None:
    drag = 0.5
    problem = two_mass_problem(torque=10.0)
    response = order_response(problem, np.linspace(100.0, 9000.0, 300))
    (result,) = drag_rattle(response, {"h": drag})
    assert result.inertia == pytest.approx(I_H)
    assert result.ranges
    for lo, hi in result.ranges:
        for edge in (lo, hi):
            if edge not in (100.0, 9000.0):
                a = abs(problem.acceleration(edge)[1, 0])
                assert I_H * a == pytest.approx(drag, rel=1e-8)
        mid = 0.5 * (lo + hi)
        assert I_H * abs(problem.acceleration(mid)[1, 0]) > drag
    outside = [r for r in response.rpm if not any(lo <= r <= hi for lo, hi in result.ranges)]
    assert np.all(I_H * np.abs(problem.acceleration(np.array(outside))[1]) < drag)


def test_drag_torque_must_be_positive() -> None:
    response = order_response(two_mass_problem(), np.linspace(100.0, 200.0, 3))
    with pytest.raises(ModelError):
        drag_rattle(response, {"h": 0.0})


def geared_problem(torque: float = 10.0) -> tuple[OrderProblem, float]:
    """Engine f -k- gear a, rigidly meshed to loose-ish wheel w (θw = −(Ra/Rb)·θa), -k- load."""
    Ra, Rb = 0.02, 0.05
    network = Network(
        "geared",
        (Inertia("f", I_F), Inertia("a", 1e-3), Inertia("w", 4e-3), Inertia("l", 0.5)),
        (
            Shaft("clutch", "f", "a", K, group="clutch spring"),
            GearMesh("g", "a", "w", Ra, Rb, None),
            Shaft("out", "w", "l", 5 * K),
        ),
        {"engine": "f", "gearbox": "a"},
    )
    modal = solve_modes(assemble(network))
    return OrderProblem(modal, TorqueHarmonic.constant(2.0, torque), "f"), -Ra / Rb


def test_rattle_reads_a_rigidly_geared_node_at_its_own_acceleration() -> None:
    """A node folded into DOF a by a rigid mesh moves as θw = r·θa: its own acceleration is
    |r|·|θ̈a|, not |θ̈a| (the old code read the DOF row), and its own inertia is not M[a, a]."""
    problem, r = geared_problem()
    response = order_response(problem, np.linspace(500.0, 6000.0, 60))
    a = np.abs(response.acceleration[problem.modal.system.index("a")])
    np.testing.assert_allclose(response.magnitude("w"), abs(r) * a, rtol=1e-12)
    ratio = ratio_rattle(response, "f", "w")
    np.testing.assert_allclose(ratio.ratio, ratio_rattle(response, "f", "a").ratio * abs(r))
    with pytest.raises(ModelError, match="give it in 'inertias'"):
        drag_rattle(response, {"w": 0.1})
    (result,) = drag_rattle(response, {"w": 0.1}, {"w": 4e-3})
    np.testing.assert_allclose(result.inertia_torque, 4e-3 * abs(r) * a, rtol=1e-12)


def test_rattle_of_a_wheel_the_torque_does_not_reach() -> None:
    """A part cut off from the engine (neutral) has θ̈ = 0: no drag-torque range and no
    warning; the ratio criterion against it is refused with a message."""
    network = Network(
        "neutral",
        (Inertia("f", I_F), Inertia("h", I_H), Inertia("o", 0.01), Inertia("w", 1e-3)),
        (Shaft("clutch", "f", "h", K), Shaft("k", "o", "w", K)),
        {"engine": "f", "gearbox": "h"},
    )
    problem = OrderProblem(solve_modes(assemble(network)), TorqueHarmonic.constant(2.0, 10.0), "f")
    response = order_response(problem, np.linspace(500.0, 6000.0, 30))
    (result,) = drag_rattle(response, {"w": 0.1})
    assert result.ranges == () and np.all(result.inertia_torque == 0.0)
    with pytest.raises(ModelError, match="stands still"):
        ratio_rattle(response, "f", "w")

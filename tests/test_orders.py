"""Engine orders: firing order, Campbell crossings, forced response to an order."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from drivetrain_cli.analysis import ModalDamping, frequency_response, solve_modes
from drivetrain_cli.analysis.orders import (
    OrderProblem,
    TorqueHarmonic,
    bracketed_root,
    critical_speeds,
    firing_order,
    order_frequency,
    order_response,
)
from drivetrain_cli.config import load
from drivetrain_cli.errors import ModelError
from drivetrain_cli.model import assemble


@pytest.fixture(scope="module")
def paper_modal():
    path = Path(__file__).resolve().parents[1] / "configs" / "paper.yaml"
    return solve_modes(assemble(load(path).network()))


@pytest.mark.parametrize(
    ("cylinders", "strokes", "order"), [(4, 4, 2.0), (6, 4, 3.0), (3, 4, 1.5), (3, 2, 3.0)]
)
def test_firing_order(cylinders: int, strokes: int, order: float) -> None:
    assert firing_order(cylinders, strokes) == order


def test_firing_order_refuses_nonsense() -> None:
    with pytest.raises(ModelError):
        firing_order(4, 3)


def test_paper_firing_frequency() -> None:
    """Sec. 3.1: a 4-cylinder four-stroke engine at 1800 rpm fires at 60 Hz."""
    assert order_frequency(firing_order(4, 4), 1800.0) == pytest.approx(60.0)


def test_critical_speeds_are_60_fn_over_order(paper_modal) -> None:
    orders = [0.5, 1.0, 2.0, 4.0, 6.0]
    found = critical_speeds(paper_modal, orders, (0.0, 6000.0))
    expected = {
        (k, o)
        for o in orders
        for k in range(paper_modal.n_rigid, paper_modal.omega.size)
        if 60.0 * paper_modal.frequencies_hz[k] / o <= 6000.0
    }
    assert {(c.mode, c.order) for c in found} == expected
    for c in found:
        assert c.rpm == 60.0 * paper_modal.frequencies_hz[c.mode] / c.order
        assert c.frequency_hz == paper_modal.frequencies_hz[c.mode]
    assert [c.rpm for c in found] == sorted(c.rpm for c in found)
    clutch = [c for c in found if c.order == 2.0 and "clutch" in c.description]
    assert [round(c.rpm, 1) for c in clutch] == [round(paper_modal.frequencies_hz[2] * 30.0, 1)]


def test_critical_speeds_skip_rigid_modes_and_check_range(paper_modal) -> None:
    assert all(c.frequency_hz > 0.0 for c in critical_speeds(paper_modal, [1e-3], (0.0, 1e9)))
    with pytest.raises(ModelError):
        critical_speeds(paper_modal, [2.0], (100.0, 50.0))


def test_torque_table_interpolates_and_holds_its_ends() -> None:
    h = TorqueHarmonic(2.0, np.array([1000.0, 2000.0]), np.array([100.0, 200.0]))
    assert h.at(1500.0) == pytest.approx(150.0)
    assert h.at(np.array([500.0, 3000.0])).tolist() == [100.0, 200.0]
    assert TorqueHarmonic.constant(2.0, 7.0).at(4321.0) == 7.0


@pytest.mark.parametrize("rpm", [850.0, 1800.0, 3333.3])
def test_response_at_one_speed_is_frf_times_harmonic(paper_modal, rpm: float) -> None:
    """θ̈ = accelerance(f = order·rpm/60) × T(rpm), at every DOF."""
    harmonic = TorqueHarmonic(2.0, np.array([800.0, 6000.0]), np.array([120.0, 60.0]))
    problem = OrderProblem(paper_modal, harmonic, "f", ModalDamping((0.05,)))
    response = order_response(problem, np.array([rpm, rpm + 1.0]))
    frf = frequency_response(paper_modal, np.array([2.0 * rpm / 60.0]), "f", ModalDamping())
    torque = 120.0 + (60.0 - 120.0) * (rpm - 800.0) / 5200.0
    assert np.allclose(response.acceleration[:, 0], frf.accelerance[:, 0] * torque, rtol=1e-12)
    assert response.torque[0] == pytest.approx(torque)
    assert response.magnitude("i")[0] == pytest.approx(abs(frf.accelerance[2, 0]) * torque)


def test_order_response_needs_a_grid(paper_modal) -> None:
    problem = OrderProblem(paper_modal, TorqueHarmonic.constant(2.0, 1.0), "f")
    with pytest.raises(ModelError):
        order_response(problem, np.array([1000.0]))


@given(st.floats(-3.0, 3.0))
def test_bracketed_root_finds_cubic_roots(shift: float) -> None:
    def f(x: float) -> float:
        return (x - shift) ** 3 + (x - shift)

    root = bracketed_root(f, -10.0, 10.0, xtol=1e-13)
    assert root == pytest.approx(shift, abs=1e-9)


def test_bracketed_root_needs_a_sign_change() -> None:
    with pytest.raises(ModelError):
        bracketed_root(math.exp, 0.0, 1.0)


@pytest.mark.parametrize(
    "rpm, torque",
    [
        ([2000.0, 1000.0], [1.0, 2.0]),
        ([1000.0, 2000.0], [1.0]),
        ([1000.0], [np.nan]),
        ([0.0], [-1.0]),
    ],
)
def test_torque_tables_np_interp_cannot_read_are_refused(rpm, torque) -> None:
    """np.interp needs ascending speeds and silently returns nonsense otherwise."""
    with pytest.raises(ModelError, match="torque table"):
        TorqueHarmonic(2.0, np.array(rpm), np.array(torque))

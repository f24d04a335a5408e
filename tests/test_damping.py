"""Damping models: ModalDamping takes one ratio or one per mode (paper Eq 29)."""

from __future__ import annotations

import numpy as np
import pytest

from drivetrain_cli.analysis import ModalDamping, frequency_response, solve_modes
from drivetrain_cli.analysis.damping import damping_ratios
from drivetrain_cli.errors import ModelError
from drivetrain_cli.model import Inertia, Network, Shaft, assemble

J1, J2, K = 0.2, 0.05, 4000.0  # kg·m², kg·m², N·m/rad


@pytest.fixture(scope="module")
def modal():
    """Two inertias on one shaft: a rigid-body mode and ω² = k (1/J1 + 1/J2)."""
    network = Network("pair", (Inertia("a", J1), Inertia("b", J2)), (Shaft("s", "a", "b", K),))
    return solve_modes(assemble(network))


def test_a_float_is_one_ratio_for_every_elastic_mode(modal) -> None:
    assert ModalDamping(0.05) == ModalDamping((0.05,)) == ModalDamping([0.05])
    assert ModalDamping(0.05).ratios == (0.05,)
    np.testing.assert_array_equal(damping_ratios(modal, ModalDamping(0.05)), [0.0, 0.05])


def test_a_float_gives_the_same_response_as_a_tuple(modal) -> None:
    wn = np.sqrt(K * (1 / J1 + 1 / J2)) / (2 * np.pi)
    assert modal.frequencies_hz[1] == pytest.approx(wn, rel=1e-12)
    grid = np.array([0.5 * wn, wn, 2.0 * wn])
    a = frequency_response(modal, grid, "a", ModalDamping(0.05)).mobility
    b = frequency_response(modal, grid, "a", ModalDamping((0.05,))).mobility
    np.testing.assert_array_equal(a, b)
    undamped = frequency_response(modal, grid[[0, 2]], "a", ModalDamping(0.0)).mobility
    assert not np.allclose(a[:, [0, 2]], undamped)  # the ratio is used, not dropped


def test_a_numpy_scalar_and_array_are_accepted() -> None:
    assert ModalDamping(np.float64(0.02)).ratios == (0.02,)
    assert ModalDamping(np.array([0.01, 0.02])).ratios == (0.01, 0.02)


@pytest.mark.parametrize("bad", ["0.05", ["a"], None])
def test_not_numbers_are_refused(bad) -> None:
    with pytest.raises(ModelError, match="modal damping ratios must be numbers"):
        ModalDamping(bad)

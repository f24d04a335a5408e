"""The general reducer (paper Eqs 20-28) on the paper model and on random chains."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from drivetrain_cli.analysis import solve_modes
from drivetrain_cli.analysis.reduction import default_keep, reduce_network
from drivetrain_cli.config import load
from drivetrain_cli.errors import ModelError
from drivetrain_cli.model import GearMesh, Inertia, Network, Shaft, assemble

PAPER = Path(__file__).resolve().parents[1] / "configs" / "paper.yaml"


@pytest.fixture(scope="module")
def paper():
    return load(PAPER)


def elastic(system, count=3):
    modal = solve_modes(system)
    return modal.frequencies_hz[modal.n_rigid : modal.n_rigid + count]


def test_paper_default_keep_is_eq_20(paper):
    assert default_keep(paper.network()) == ["f", "h", "i", "o5", "o", "v"]
    assert default_keep(paper.network(dmf=True)) == ["fa", "fb", "h", "i", "o5", "o", "v"]


def test_paper_reduced_frequencies_table_4(paper):
    # Table 4, 6-DOF column: 7.6, 60.6, 273 Hz (computed 7.609, 60.603, 272.806).
    f = elastic(reduce_network(paper.network()).reduced)
    np.testing.assert_allclose(f, [7.6093, 60.6026, 272.8060], atol=5e-4)


def test_paper_reduced_dmf_table_5(paper):
    f = elastic(reduce_network(paper.network(dmf=True)).reduced)
    np.testing.assert_allclose(f, [7.1109, 22.8386, 123.9648], atol=5e-4)


def test_vehicle_referred_to_output_shaft(paper):
    reduction = reduce_network(paper.network())
    tm = paper.config.transmission
    ratio = tm.final_drive.pinion_radius / tm.final_drive.ring_radius
    assert reduction.scale[-1] == pytest.approx(-ratio, rel=1e-15)
    np.testing.assert_array_equal(reduction.scale[:-1], 1.0)


@pytest.mark.parametrize("gear", ["1", "2", "3", "4", "5", "R", "N"])
def test_every_gear_reduces_close_to_full(paper, gear):
    reduction = reduce_network(paper.network(engaged=gear))
    full, red = solve_modes(reduction.full), solve_modes(reduction.reduced)
    assert red.n_rigid == full.n_rigid
    np.testing.assert_allclose(elastic(reduction.reduced, 3), elastic(reduction.full, 3), rtol=0.01)


def test_guyan_bounds_full_from_above(paper):
    reduction = reduce_network(paper.network(), method="guyan")
    assert np.all(elastic(reduction.reduced, 5) >= elastic(reduction.full, 5) * (1 - 1e-12))


def test_keeping_every_dof_changes_nothing(paper):
    network = paper.network()
    full = reduce_network(network, keep=list(assemble(network).dofs))
    np.testing.assert_allclose(full.reduced.M, full.full.M, rtol=1e-14, atol=0)
    np.testing.assert_allclose(full.reduced.K, full.full.K, rtol=1e-14, atol=1e-9)


def test_errors_name_the_problem(paper):
    network = paper.network()
    with pytest.raises(ModelError, match="at least two"):
        reduce_network(network, keep=["f"])
    with pytest.raises(ModelError, match="unknown reduction method"):
        reduce_network(network, method="modal")
    with pytest.raises(ModelError, match="no DOF named 'zz'"):
        reduce_network(network, keep=["f", "zz"])


def chain(inertias, stiffnesses):
    names = [f"n{i}" for i in range(len(inertias))]
    return Network(
        "chain",
        tuple(Inertia(n, j) for n, j in zip(names, inertias, strict=True)),
        tuple(Shaft(f"s{i}", names[i], names[i + 1], k) for i, k in enumerate(stiffnesses)),
    )


@settings(max_examples=40, deadline=None)
@given(
    st.integers(3, 7).flatmap(
        lambda n: st.tuples(
            st.lists(st.floats(1e-3, 1.0), min_size=n, max_size=n),
            st.lists(st.floats(1e2, 1e5), min_size=n - 1, max_size=n - 1),
        )
    )
)
def test_guyan_is_a_ritz_upper_bound(data):
    inertias, stiffnesses = data
    network = chain(inertias, stiffnesses)
    keep = [network.names[0], network.names[-1]]
    reduction = reduce_network(network, keep=keep, method="guyan")
    full = solve_modes(reduction.full).omega
    red = solve_modes(reduction.reduced).omega
    # Rayleigh-Ritz: each reduced eigenvalue bounds the full one of the same index from above.
    assert np.all(red >= full[: red.size] * (1 - 1e-9))
    # the rigid-body mode survives, and total inertia is kept by the consistent mass
    assert red[0] == 0.0
    ones = np.ones(2)
    assert ones @ reduction.reduced.M @ ones == pytest.approx(sum(inertias), rel=1e-12)


def test_lumped_series_springs_eq_28():
    # J0 -k1- J1 -k2- J2: removing J1 gives k1*k2/(k1+k2) and J1/2 on each neighbour.
    network = chain([1.0, 0.2, 3.0], [100.0, 300.0])
    red = reduce_network(network, keep=["n0", "n2"]).reduced
    np.testing.assert_allclose(np.diag(red.M), [1.1, 3.1], rtol=1e-15)
    k = 100.0 * 300.0 / 400.0
    np.testing.assert_allclose(red.K, [[k, -k], [-k, k]], rtol=1e-15)


def test_stiff_mesh_converges_to_rigid():
    # motor -k- gear a =mesh kg= gear b -k- load; removing gear b's DOF rigidizes the mesh.
    def geared(kg):
        return Network(
            "geared",
            (Inertia("m", 0.1), Inertia("a", 0.01), Inertia("b", 0.02), Inertia("l", 0.5)),
            (
                Shaft("s1", "m", "a", 1e3),
                GearMesh("g", "a", "b", 0.02, 0.05, kg),
                Shaft("s2", "b", "l", 2e3),
            ),
        )

    reduced = elastic(reduce_network(geared(1e8), keep=["m", "a", "l"]).reduced, 2)
    errors = [
        np.max(
            np.abs(elastic(reduce_network(geared(kg), keep=["m", "a", "l"]).full, 2) / reduced - 1)
        )
        for kg in (1e8, 1e10, 1e12)
    ]
    assert errors[0] > errors[1] > errors[2]
    assert errors[2] < 1e-6


@pytest.mark.parametrize("c1, c2", [(0.0, 4.0), (2.0, 0.0), (1.0, 3.0), (0.5, 1.5)])
def test_lumped_series_dampers_are_condensed_like_the_springs(c1, c2):
    """J0 -(k1, c1)- J1 -(k2, c2)- J2 without J1: the node follows the static split of the twist,
    so C = c1·(k2/(k1+k2))² + c2·(k1/(k1+k2))², the same Gᵀ·C·G as Guyan's. The dashpot series
    c1·c2/(c1+c2) used before gave 0 for c1 = 0 and missed every case but c ∝ k."""
    k1, k2 = 100.0, 300.0
    network = Network(
        "damped",
        (Inertia("n0", 1.0), Inertia("n1", 0.2), Inertia("n2", 3.0)),
        (Shaft("s0", "n0", "n1", k1, c1), Shaft("s1", "n1", "n2", k2, c2)),
    )
    lumped = reduce_network(network, keep=["n0", "n2"]).reduced
    guyan = reduce_network(network, keep=["n0", "n2"], method="guyan").reduced
    c = c1 * (k2 / (k1 + k2)) ** 2 + c2 * (k1 / (k1 + k2)) ** 2
    np.testing.assert_allclose(lumped.C, [[c, -c], [-c, c]], rtol=1e-14)
    np.testing.assert_allclose(lumped.C, guyan.C, rtol=1e-12)

"""Invariants of grounded chains and distributed shafts over random models (hypothesis)."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from drivetrain_cli.analysis import solve_modes
from drivetrain_cli.model import Inertia, Network, Shaft, assemble
from drivetrain_cli.model.elements import GROUND
from drivetrain_cli.model.shaft import distributed_shaft

values = st.floats(min_value=0.1, max_value=10.0)


@settings(max_examples=40, deadline=None)
@given(
    st.lists(
        st.tuples(values, values, st.floats(min_value=0.0, max_value=10.0)), min_size=1, max_size=6
    ),
    st.integers(min_value=0, max_value=5),
)
def test_grounded_chain_matches_hand_built_matrices(chain, held) -> None:
    """A chain with a spring to ground at one disk has no rigid-body mode, and its ω² are the
    eigenvalues of the hand-built K = Σ k·d·dᵀ (with k0 on the held disk) against M = diag(J)."""
    n = len(chain)
    held %= n
    names = [f"d{k}" for k in range(n)]
    inertias = tuple(Inertia(name, J) for name, (J, _, _) in zip(names, chain, strict=True))
    couplings = [Shaft(f"s{k}", names[k], names[k + 1], chain[k][1]) for k in range(n - 1)]
    k0 = chain[held][2] + 0.5
    couplings.append(Shaft("ground", names[held], GROUND, k0))
    system = assemble(Network("chain", inertias, tuple(couplings)))
    K = np.zeros((n, n))
    for k in range(n - 1):
        d = np.zeros(n)
        d[k], d[k + 1] = 1.0, -1.0
        K += chain[k][1] * np.outer(d, d)
    K[held, held] += k0
    np.testing.assert_array_equal(system.K, K)
    J = np.array([c[0] for c in chain])
    lam = np.linalg.eigvalsh(K / np.sqrt(np.outer(J, J)))
    modal = solve_modes(system)
    assert modal.n_rigid == 0 and system.rigid_modes.shape[1] == 0
    np.testing.assert_allclose(modal.omega**2, lam, rtol=1e-9, atol=1e-12 * lam.max())


@settings(max_examples=30, deadline=None)
@given(
    st.integers(min_value=1, max_value=30),
    values,
    values,
    st.sampled_from(["consistent", "lumped"]),
)
def test_distributed_shaft_carries_its_whole_inertia(n, own, k, mass) -> None:
    """1ᵀ·M·1 = J_a + J_b + ρJL for any element count and mass model, and the free shaft has one
    rigid-body mode at 0 Hz."""
    nodes, shafts = distributed_shaft(
        "s", "a", "b", stiffness=k, inertia=own, elements=n, mass=mass
    )
    system = assemble(Network("free", (Inertia("a", 0.2), Inertia("b", 0.3), *nodes), shafts))
    ones = np.ones(system.size)
    assert abs(ones @ system.M @ ones - (0.5 + own)) <= 1e-12 * (0.5 + own)
    assert system.diagonal_mass == (mass == "lumped")
    modal = solve_modes(system)
    assert modal.n_rigid == 1 and modal.omega[0] == 0.0

"""The O(springs + n) assembly, the closed-form rigid-body modes and the sparse eigen-solver
equal the dense reference (the code before issue 11, kept here) to round-off: on the paper model,
on configs/rwd_propshaft.yaml, and on random networks (hypothesis)."""

from __future__ import annotations

from collections import deque
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from test_properties import Case, networks

from drivetrain_cli.analysis import rigid_body_modes, solve_modes
from drivetrain_cli.config import load
from drivetrain_cli.errors import ModelError
from drivetrain_cli.model import GearMesh, Inertia, Network, Shaft, Weld, assemble
from drivetrain_cli.model.elements import is_rigid, ratio_b_over_a

ROOT = Path(__file__).resolve().parents[1]


def dense_reference(network: Network) -> dict[str, np.ndarray]:
    """M, K, C, T as the dense assembly built them: a BFS over rigid links, each group re-based to
    its carrier, k·d·dᵀ per spring."""
    names = list(network.names)
    index = {n: i for i, n in enumerate(names)}
    rigid: dict[int, list[tuple[int, float]]] = {i: [] for i in range(len(names))}
    for c in network.couplings:
        if is_rigid(c):
            r = ratio_b_over_a(c)
            rigid[index[c.a]].append((index[c.b], r))
            rigid[index[c.b]].append((index[c.a], 1.0 / r))
    ratio: dict[int, tuple[int, float]] = {}
    masters: list[int] = []
    for start in range(len(names)):
        if start in ratio:
            continue
        ratio[start] = (len(masters), 1.0)
        masters.append(start)
        queue = deque([start])
        while queue:
            i = queue.popleft()
            for j, r in rigid[i]:
                if j not in ratio:
                    ratio[j] = (ratio[i][0], ratio[i][1] * r)
                    queue.append(j)
    J = np.array([i.inertia for i in network.inertias])
    # each group measured by its carrier: largest J·r², then most flexible couplings, then the
    # first name in sort order (never the declaration order)
    degree = {n: 0 for n in names}
    for c in network.couplings:
        if not is_rigid(c):
            for end in (c.a, c.b):
                if end in degree:
                    degree[end] += 1
    groups: dict[int, list[int]] = {}
    for node, (column, _) in ratio.items():
        groups.setdefault(column, []).append(node)
    for members in groups.values():
        best = sorted(
            members, key=lambda i: (-J[i] * ratio[i][1] ** 2, -degree[names[i]], names[i])
        )[0]
        scale = ratio[best][1]
        for i in members:
            ratio[i] = (ratio[i][0], ratio[i][1] / scale)
    T = np.zeros((len(names), len(masters)))
    for node, (column, value) in ratio.items():
        T[node, column] = value
    n = len(masters)
    K, C = np.zeros((n, n)), np.zeros((n, n))
    D = []
    for c in network.couplings:
        if is_rigid(c):
            continue
        if isinstance(c, GearMesh):
            ta, tb = c.radius_a * T[index[c.a]], c.radius_b * T[index[c.b]]
        else:
            ta, tb = T[index[c.a]], -T[index[c.b]]
        d = ta + tb
        d[np.abs(d) <= 1e-12 * (np.abs(ta) + np.abs(tb))] = 0.0
        D.append(d)
        K += c.stiffness * np.outer(d, d)
        C += c.damping * np.outer(d, d)
    return {"M": T.T @ (J[:, None] * T), "K": K, "C": C, "T": T, "D": np.array(D)}


def svd_rigid_modes(system) -> np.ndarray:
    """Rigid-body modes as the null space of each part's deflection vectors (the SVD way)."""
    modes = []
    for part in system.components():
        D = np.array([s.deflection[part] for s in system.springs if np.any(s.deflection[part])])
        if D.size == 0:
            local = np.ones((len(part), 1))
        else:
            _, sv, vt = np.linalg.svd(D)
            local = vt[int(np.sum(sv > sv.max() * len(part) * 1e-12)) :].T
        for column in local.T:
            mode = np.zeros(system.size)
            mode[part] = column
            mode /= np.sqrt(mode @ system.M @ mode)
            modes.append(mode * np.sign(mode[np.abs(mode).argmax()]))
    return np.array(modes).T if modes else np.zeros((system.size, 0))


def assert_same_as_dense(network: Network) -> None:
    s = assemble(network)
    ref = dense_reference(network)
    np.testing.assert_array_equal(s.K, ref["K"])  # same products, same order of summation
    np.testing.assert_array_equal(s.C, ref["C"])
    np.testing.assert_array_equal(s.T, ref["T"])
    np.testing.assert_allclose(s.M, ref["M"], rtol=1e-15, atol=0.0)
    np.testing.assert_array_equal(s.deflection_matrix(), ref["D"].reshape(-1, s.size))
    rigid, svd = rigid_body_modes(s), svd_rigid_modes(s)
    assert rigid.shape == svd.shape
    # equal, up to the sign of a mode whose two largest entries tie (±, as across equal gears)
    flip = np.sign(np.sum(rigid * svd, axis=0))
    np.testing.assert_allclose(rigid, svd * flip, rtol=0.0, atol=1e-12)
    peak = rigid[np.abs(rigid).argmax(axis=0), np.arange(rigid.shape[1])]
    assert np.all(peak > 0.0)
    assert s.has_dampers == bool(np.any(ref["C"]))


def damped(network: Network, draw_damping: list[float]) -> Network:
    """``network`` with dampers on its shafts (values cycled from ``draw_damping``)."""
    couplings = [
        replace(c, damping=draw_damping[k % len(draw_damping)]) if isinstance(c, Shaft) else c
        for k, c in enumerate(network.couplings)
    ]
    return replace(network, couplings=tuple(couplings))


@pytest.mark.parametrize("config", ["paper.yaml", "rwd_propshaft.yaml"])
def test_configs_assemble_as_the_dense_reference(config: str) -> None:
    assert_same_as_dense(load(ROOT / "configs" / config).network())


@settings(max_examples=80, deadline=None)
@given(networks(), st.lists(st.floats(0.0, 50.0), min_size=1, max_size=3))
def test_random_networks_assemble_as_the_dense_reference(case: Case, dampings) -> None:
    assert_same_as_dense(case.network)
    assert_same_as_dense(damped(case.network, dampings))


def test_mass_conditioning_is_the_ratio_of_the_diagonal() -> None:
    """cond₂ of a diagonal M is max/min; beyond 1e14 assembly refuses, below it accepts."""
    chain = (Shaft("s", "a", "b", 1e3),)
    assemble(Network("ok", (Inertia("a", 1.0), Inertia("b", 1e-13)), chain))
    with pytest.raises(ModelError, match="numerically singular"):
        assemble(Network("bad", (Inertia("a", 1.0), Inertia("b", 1e-15)), chain))


def test_inconsistent_rigid_loop_is_refused_naming_the_node() -> None:
    net = Network(
        "loop",
        (Inertia("a", 1.0), Inertia("b", 1.0), Inertia("c", 1.0)),
        (
            GearMesh("ab", "a", "b", 0.02, 0.04, None),
            Weld("bc", "b", "c"),
            Weld("ca", "c", "a"),
            Shaft("s", "a", "b", 1.0),
        ),
    )
    with pytest.raises(ModelError, match=r"rigid links lock '(a|b|c)'"):
        assemble(net)


def chain(n: int, damping: float = 0.0) -> Network:
    """n unit-ish inertias on shafts, with a mesh halfway (a geared chain)."""
    inertias = tuple(Inertia(f"n{k}", 1.0 + 0.5 * np.sin(k)) for k in range(n))
    couplings = [
        Shaft(f"s{k}", f"n{k}", f"n{k + 1}", 1e4 * (1.0 + 0.3 * np.cos(k)), damping)
        for k in range(n - 1)
        if k != n // 2
    ]
    couplings.append(GearMesh("g", f"n{n // 2}", f"n{n // 2 + 1}", 0.03, 0.09, 1e8))
    return Network("chain", inertias, tuple(couplings))


def test_large_chain_assembles_as_the_dense_reference() -> None:
    assert_same_as_dense(chain(300, damping=2.0))


def test_sparse_modes_equal_the_dense_solution() -> None:
    """On a 600-DOF chain, the 12 lowest modes by shift-invert Lanczos equal the full eigh."""
    s = assemble(chain(600))
    few, full = solve_modes(s, 12), solve_modes(s)
    assert few.shapes.shape == (600, 12)
    np.testing.assert_allclose(few.omega, full.omega[:12], rtol=1e-10, atol=0.0)
    assert few.n_rigid == full.n_rigid == 1
    # shapes: equal to round-off (signs fixed by the largest entry)
    np.testing.assert_allclose(few.shapes, full.shapes[:, :12], atol=1e-8)
    again = solve_modes(s, 12)
    np.testing.assert_array_equal(again.shapes, few.shapes)  # a fixed start vector: repeatable

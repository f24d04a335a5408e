"""Hypothesis properties of random torsional networks.

A network is one to three random trees (shafts, flexible and rigid gear meshes, welds) plus extra
couplings between nodes of a tree that close loops. Extra couplings are made kinematically
consistent (a shaft or weld only between nodes turning at the same speed in rigid motion, a mesh
only between counter-rotating nodes, with radii that match their speed ratio), so every tree keeps
exactly one rigid-body mode. Inertias span 2 decades, stiffnesses 3.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
from hypothesis import given, settings
from hypothesis import strategies as st

from drivetrain_cli.analysis import frequency_response, solve_modes
from drivetrain_cli.errors import ModelError
from drivetrain_cli.model import GearMesh, Inertia, Network, Shaft, Weld, assemble
from drivetrain_cli.model.elements import Coupling

SETTINGS = settings(max_examples=60, deadline=None)


@dataclass(frozen=True)
class Case:
    network: Network
    parts: int


def log_uniform(draw, low: float, high: float) -> float:
    return float(10.0 ** draw(st.floats(np.log10(low), np.log10(high))))


@st.composite
def networks(draw) -> Case:
    inertias: list[Inertia] = []
    couplings: list[Coupling] = []
    parts = draw(st.integers(1, 3))
    for p in range(parts):
        size = draw(st.integers(2, 6))
        names = [f"p{p}n{k}" for k in range(size)]
        inertias += [Inertia(n, log_uniform(draw, 1e-3, 1e-1)) for n in names]
        speed = {names[0]: 1.0}  # kinematic ratio θ/θ_root in rigid motion
        for k in range(1, size):
            parent, child = names[draw(st.integers(0, k - 1))], names[k]
            kind = draw(st.sampled_from(["shaft", "shaft", "mesh", "rigid mesh", "weld"]))
            label = f"t{p}.{k}"
            if kind in ("mesh", "rigid mesh"):
                ra, rb = log_uniform(draw, 0.02, 0.08), log_uniform(draw, 0.02, 0.08)
                stiffness = log_uniform(draw, 1e7, 1e9) if kind == "mesh" else None
                couplings.append(GearMesh(label, parent, child, ra, rb, stiffness))
                speed[child] = -speed[parent] * ra / rb
            elif kind == "shaft":
                couplings.append(Shaft(label, parent, child, log_uniform(draw, 1e2, 1e5)))
                speed[child] = speed[parent]
            else:
                couplings.append(Weld(label, parent, child))
                speed[child] = speed[parent]
        for e in range(draw(st.integers(0, 3))):
            a, b = draw(st.permutations(names))[:2]
            label = f"x{p}.{e}"
            ratio = speed[b] / speed[a]
            if np.isclose(ratio, 1.0, rtol=1e-12):
                if draw(st.booleans()):
                    couplings.append(Shaft(label, a, b, log_uniform(draw, 1e2, 1e5)))
                else:
                    couplings.append(Weld(label, a, b))
            elif ratio < 0.0:
                ra = log_uniform(draw, 0.02, 0.08)
                rb = -ra / ratio  # θb/θa = −Ra/Rb
                if 0.005 < rb < 0.5:
                    stiffness = draw(st.sampled_from([None, log_uniform(draw, 1e7, 1e9)]))
                    couplings.append(GearMesh(label, a, b, ra, rb, stiffness))
    return Case(Network("random", tuple(inertias), tuple(couplings)), parts)


def generalized_eigenvalues(system) -> np.ndarray:
    """λ of K·φ = λ·M·φ by LAPACK's generalised solver (independent of solve_modes)."""
    return scipy.linalg.eigh(system.K, system.M, eigvals_only=True)


@SETTINGS
@given(networks())
def test_stiffness_symmetric_and_semidefinite(case: Case) -> None:
    s = assemble(case.network)
    np.testing.assert_array_equal(s.K, s.K.T)
    np.testing.assert_array_equal(s.M, s.M.T)
    lam_k = np.linalg.eigvalsh(s.K)
    assert lam_k.min() >= -1e-12 * max(lam_k.max(), 1.0)
    assert np.linalg.eigvalsh(s.M).min() > 0.0


@SETTINGS
@given(networks())
def test_modes_are_mass_orthonormal(case: Case) -> None:
    s = assemble(case.network)
    modal = solve_modes(s)
    phi, w = modal.shapes, modal.omega
    np.testing.assert_allclose(phi.T @ s.M @ phi, np.eye(s.size), atol=1e-9)
    scale = max(float(w.max()) ** 2, 1.0)
    np.testing.assert_allclose(phi.T @ s.K @ phi, np.diag(w**2), atol=1e-9 * scale)
    assert np.all(np.diff(w) >= 0.0)
    # frequencies agree with an independent generalised eigen-solution
    lam = generalized_eigenvalues(s)
    elastic = slice(modal.n_rigid, None)
    np.testing.assert_allclose(w[elastic] ** 2, lam[elastic], rtol=1e-7, atol=1e-10 * lam.max())


@SETTINGS
@given(networks())
def test_rigid_modes_equal_connected_parts(case: Case) -> None:
    s = assemble(case.network)
    modal = solve_modes(s)
    assert modal.n_rigid == case.parts
    assert len(s.components()) == case.parts
    # numerically: exactly `parts` eigenvalues are zero (to round-off), the rest are not
    lam = generalized_eigenvalues(s)
    top = max(float(lam.max()), 1.0)
    assert np.sum(np.abs(lam) < 1e-13 * top) == case.parts
    # the reported rigid modes carry no strain energy and sit at exactly 0 Hz
    rigid = modal.shapes[:, : modal.n_rigid]
    np.testing.assert_array_equal(modal.omega[: modal.n_rigid], 0.0)
    np.testing.assert_allclose(s.K @ rigid, 0.0, atol=1e-12 * top * np.abs(rigid).max())


@SETTINGS
@given(networks(), st.randoms(use_true_random=False))
def test_frequencies_do_not_depend_on_declaration_order(case: Case, rng) -> None:
    net = case.network
    inertias, couplings = list(net.inertias), list(net.couplings)
    rng.shuffle(inertias)
    rng.shuffle(couplings)
    shuffled = Network(net.name, tuple(inertias), tuple(couplings))
    a = solve_modes(assemble(net)).omega
    b = solve_modes(assemble(shuffled)).omega
    assert a.shape == b.shape
    np.testing.assert_allclose(a, b, rtol=1e-8, atol=1e-9 * a.max())


@SETTINGS
@given(networks())
def test_frf_reciprocity(case: Case) -> None:
    s = assemble(case.network)
    modal = solve_modes(s)
    f = np.geomspace(0.5, 2000.0, 40)
    a, b = s.dofs[0], s.dofs[-1]
    Ha = frequency_response(modal, f, a).receptance[s.dofs.index(b)]
    Hb = frequency_response(modal, f, b).receptance[s.dofs.index(a)]
    np.testing.assert_allclose(Ha, Hb, rtol=1e-8, atol=1e-12 * np.abs(Ha).max())


def test_a_locked_gear_loop_has_no_rigid_mode() -> None:
    """Shafts a-b-c closed by a flexible mesh c-a: θa = θc and θa = −(Rc/Ra)·θc cannot both hold
    in rigid motion, so the loop is elastically locked (one connected part, no rigid mode)."""
    net = Network(
        "locked",
        (Inertia("a", 0.01), Inertia("b", 0.02), Inertia("c", 0.03)),
        (
            Shaft("ab", "a", "b", 1e3),
            Shaft("bc", "b", "c", 2e3),
            GearMesh("ca", "c", "a", 0.03, 0.05, 1e8),
        ),
    )
    s = assemble(net)
    modal = solve_modes(s)
    assert len(s.components()) == 1
    assert modal.n_rigid == 0
    assert generalized_eigenvalues(s).min() > 1.0


@SETTINGS
@given(networks(), st.data())
def test_connected_parts_without_assembly_equal_the_assembled_parts(case: Case, data) -> None:
    """The load-time check's parts (no M, K, C built) are the assembled system's, with dampers
    across parts, shafts to ground and clamped nodes added."""
    from drivetrain_cli.model.assembly import connected_parts
    from drivetrain_cli.model.elements import GROUND, Damper

    names = [i.name for i in case.network.inertias]
    extra: list[Coupling] = []
    for k in range(data.draw(st.integers(0, 3))):
        a, b = data.draw(st.permutations(names))[:2]
        kind = data.draw(st.sampled_from(["damper", "to ground", "clamp"]))
        if kind == "damper":
            extra.append(Damper(f"d{k}", a, b, 1.0))
        elif kind == "to ground":
            extra.append(Shaft(f"g{k}", a, GROUND, 1e3))
        elif not any(isinstance(c, Weld) and GROUND in (c.a, c.b) for c in extra):
            extra.append(Weld(f"c{k}", a, GROUND))
    network = Network("random", case.network.inertias, (*case.network.couplings, *extra))
    try:
        system = assemble(network)
    except ModelError:  # a clamp that locks a geared loop: nothing to compare
        return
    expected = [tuple(system.dofs[i] for i in part) for part in system.components()]
    assert connected_parts(network) == expected

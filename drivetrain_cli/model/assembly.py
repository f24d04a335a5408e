"""Assembly of a network into the matrices of M·θ̈ + C·θ̇ + K·θ = T (paper Eqs 1, 29).

Rigid couplings (welds, rigid meshes) are constraints θ_node = T·θ_dof, eliminated by the
constraint transformation M = Tᵀ·J·T (Friswell et al., Dynamics of Rotating Machines, 2010, §2.4):
inertias are reflected through the gear ratio squared. Each spring contributes k·d·dᵀ with d its
deflection vector in DOF space: e_a − e_b for a shaft, Ra·e_a + Rb·e_b for a mesh (Eqs 13-19).

Every row of T has one non-zero (a node moves with one DOF at its speed ratio) or none (a node
welded to ground, clamped), so Tᵀ·J·T is diagonal and each d has at most two non-zeros: assembly
scatters them by index, O(springs + n). A shaft with its own inertia adds its element mass
matrix, whose consistent form couples the shaft's end DOFs (M is then not diagonal).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

import numpy as np

from ..errors import ModelError
from .constraint_space import general_matrices, needs_general
from .elements import Coupling, Damper, GearMesh, Shaft, Tyre, is_rigid
from .matrices import EMPTY_F, EMPTY_I, require_inertia, scatter, sum_matrix
from .network import Network
from .rigid_groups import constraint_matrix, dof_columns
from .spring import Spring
from .system import Known, System, stiffest


def connected_parts(network: Network) -> list[tuple[str, ...]]:
    """DOF names of each connected part of the network's DOF graph, ordered as
    ``assemble(network).components()`` gives them, without building M, K and C.

    Two DOFs are connected by a flexible coupling whose ends move in each (a damper does not
    connect: it does not hold a rigid-body motion); rigid couplings make one DOF of their nodes.
    """
    if needs_general(network):
        system = assemble(network)
        return [tuple(system.dofs[i] for i in part) for part in system.parts]
    dofs, column_array, _ = dof_columns(network)
    column = dict(zip(network.names, column_array.tolist(), strict=True))
    parent = list(range(len(dofs)))

    def root(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for c in network.couplings:
        if is_rigid(c) or isinstance(c, Damper):
            continue
        a, b = column.get(c.a, -1), column.get(c.b, -1)
        if a >= 0 and b >= 0 and a != b:
            a, b = root(a), root(b)
            parent[max(a, b)] = min(a, b)
    parts: dict[int, list[str]] = {}
    for i, name in enumerate(dofs):
        parts.setdefault(root(i), []).append(name)
    return [tuple(p) for p in parts.values()]


def assemble(network: Network) -> System:
    """Build M, K, C of ``network`` (paper Eqs 1-19 for the transmission template).

    M = Tᵀ·J·T + Σ Tᵀ·M_e·T: the disks' M_cc = Σ J·t² over the nodes of DOF c [kg·m²], plus each
    shaft element's own mass matrix M_e (:meth:`Shaft.mass_matrix`), which is not diagonal for the
    consistent mass. K = Σ k·d·dᵀ and C = Σ c·d·dᵀ are scattered from the entries of each d (an
    end at ground or clamped contributes nothing); C also takes the dampers and each disk's
    absolute damping c·t² (C only if some damping is non-zero). A network with a coupling of
    more than two ends (a planetary set, a differential) takes the general constraint path,
    :func:`_assemble_general`.
    """
    if needs_general(network):
        return _assemble_general(network)
    T, dofs, column, ratio = constraint_matrix(network)
    n = len(dofs)
    if n == 0:
        raise ModelError("every inertia is clamped to ground; nothing is left to move")
    free = column >= 0
    J = np.array([i.inertia for i in network.inertias])
    diagonal = np.zeros(n)
    np.add.at(diagonal, column[free], (ratio * (J * ratio))[free])
    # each moving node's (DOF column, speed ratio), as plain numbers for the scalar loop below
    moves = {
        name: (c, r)
        for name, c, r in zip(network.names, column.tolist(), ratio.tolist(), strict=True)
        if c >= 0
    }

    def free_ends(c: Coupling, ta: float, tb: float) -> list[tuple[int, float]]:
        """(DOF column, coefficient·speed ratio) of each end of ``c`` that moves."""
        out = []
        for node, t in ((c.a, ta), (c.b, tb)):
            move = moves.get(node)
            if move is not None:
                out.append((move[0], t * move[1]))
        return out

    def ends(c: Coupling, ta: float, tb: float) -> tuple[np.ndarray, np.ndarray, tuple]:
        """(index, values) of d in DOF space and (ca, cb, va, vb) for the scatter."""
        out = free_ends(c, ta, tb)
        if not out:
            return EMPTY_I, EMPTY_F, (0, 0, 0.0, 0.0)
        if len(out) == 1 or out[0][0] == out[1][0]:
            # both ends in one DOF: the terms cancel to round-off when tied rigidly
            total = sum(t for _, t in out)
            if len(out) == 2 and abs(total) <= 1e-12 * (abs(out[0][1]) + abs(out[1][1])):
                total = 0.0
            c0 = out[0][0]
            idx, val = (np.array([c0]), np.array([total])) if total else (EMPTY_I, EMPTY_F)
            return idx, val, (c0, c0, total, 0.0)
        (ca, va), (cb, vb) = out
        if ca < cb:
            return np.array([ca, cb]), np.array([va, vb]), (ca, cb, va, vb)
        return np.array([cb, ca]), np.array([vb, va]), (ca, cb, va, vb)

    springs: list[Spring] = []
    spring_entries, damper_entries, dampings = [], [], []
    mass_rows: list[int] = []
    mass_cols: list[int] = []
    mass_vals: list[float] = []
    for c in network.couplings:
        if is_rigid(c):
            continue
        if isinstance(c, Damper):
            _, _, entry = ends(c, 1.0, -1.0)
            damper_entries.append(entry)
            dampings.append(c.damping)
            continue
        assert isinstance(c, Shaft | GearMesh) and c.stiffness is not None
        mesh = isinstance(c, GearMesh)
        idx, val, entry = ends(c, c.radius_a, c.sign_b * c.radius_b) if mesh else ends(c, 1.0, -1.0)
        spring_entries.append(entry)
        element = "mesh" if mesh else "shaft"
        springs.append(
            Spring(c.name, c.group or c.name, c.stiffness, c.damping, idx, val, n, element)
        )
        if isinstance(c, Shaft) and c.inertia > 0.0:
            on, off = c.mass_matrix()
            moving = free_ends(c, 1.0, 1.0)
            for p, (i, ti) in enumerate(moving):
                for q, (j, tj) in enumerate(moving):
                    mass_rows.append(i)
                    mass_cols.append(j)
                    mass_vals.append((on if p == q else off) * ti * tj)
    if mass_rows:
        np.add.at(diagonal, mass_rows, np.where(np.equal(mass_rows, mass_cols), mass_vals, 0.0))
    masses = diagonal.tolist()
    require_inertia(dofs, masses)
    # cond₂ of a diagonal positive M is the ratio of its extreme entries (Golub & Van Loan §2.7)
    if max(masses) > 1e14 * min(masses):
        raise ModelError(
            "the mass matrix is numerically singular (condition number > 1e14)",
            field="inertia",
            reason="singular_mass",
        )
    off = [k for k in range(len(mass_rows)) if mass_rows[k] != mass_cols[k] and mass_vals[k]]
    if off:  # the consistent mass of shaft elements couples their end DOFs
        rows = np.concatenate([np.arange(n), np.take(mass_rows, off)])
        cols = np.concatenate([np.arange(n), np.take(mass_cols, off)])
        M = sum_matrix(n, n, rows, cols, np.concatenate([diagonal, np.take(mass_vals, off)]))
    else:
        M = sum_matrix(n, n, np.arange(n), np.arange(n), diagonal)

    entries = np.array(spring_entries, dtype=float).reshape(-1, 4)
    stiffness = np.array([s.stiffness for s in springs])
    K = scatter(n, entries, stiffness)
    grounded = [i.damping for i in network.inertias]
    absolute = np.array(grounded) * free if any(grounded) else None  # each disk's own damping
    dampers = (
        any(s.damping != 0.0 and s.index.size for s in springs)
        or any(d and (e[2] or e[3]) for d, e in zip(dampings, damper_entries, strict=True))
        or (absolute is not None and bool(np.any(absolute)))
    )  # C ≠ 0 exactly then
    if dampers:
        all_entries = np.array(spring_entries + damper_entries, dtype=float).reshape(-1, 4)
        coefficients = np.concatenate([[s.damping for s in springs], dampings])
        C = scatter(n, all_entries, coefficients)
        if absolute is not None and np.any(absolute):
            where = np.flatnonzero(absolute)
            C = C + sum_matrix(
                n, n, column[where], column[where], absolute[where] * ratio[where] ** 2
            )
    else:
        C = sum_matrix(n, n, EMPTY_I, EMPTY_I, EMPTY_F)
    springs = _with_series(springs, network)
    dampers = dampers or any(s.series for s in springs)
    system = _system(
        network, T, dofs, M, K, C, springs, Known(diagonal_mass=not off, dampers=dampers)
    )
    name, k, scale = stiffest(system)
    if not np.isfinite(scale):
        raise ModelError(
            f"coupling {name!r}: its stiffness {k:.3g} overflows double precision: k/J, the "
            "square of its natural frequency [rad²/s²], exceeds 1.8e308 (a coupling this stiff "
            "is rigid: make it a weld)",
            coupling=name,
            field="stiffness",
            reason="too_stiff",
        )
    return system


def _assemble_general(network: Network) -> System:
    """The system of a network on the general constraint path
    (:func:`~drivetrain_cli.model.constraint_space.general_matrices`), dense."""
    T, dofs, M, K, C, specs = general_matrices(network)
    n = len(dofs)
    springs = _with_series(
        [
            Spring(name, group, k, c, index, values, n, element)
            for name, group, k, c, index, values, element in specs
        ],
        network,
    )
    return _system(network, T, dofs, M, K, C, springs)  # System finds what it knows


def _system(
    network: Network,
    T: object,
    dofs: Sequence[str],
    M: object,
    K: object,
    C: object,
    springs: Sequence[Spring],
    known: Known | None = None,
) -> System:
    """The :class:`~drivetrain_cli.model.system.System` of ``network`` from its matrices and
    springs, either path; ``known``: what the caller found for free (None: the System finds it
    from M and C)."""
    return System(
        name=network.name,
        dofs=tuple(dofs),
        M=M,
        K=K,
        C=C,
        T=T,
        nodes=network.names,
        springs=tuple(springs),
        roles=dict(network.roles),
        renamed=dict(network.renamed),
        known=known,
    )


def _with_series(springs: Sequence[Spring], network: Network) -> tuple[Spring, ...]:
    """``springs`` with each tyre's series slip damping c = C_x·r²/v
    (:attr:`Tyre.slip_damping`) on its spring; a tyre whose ends move as one keeps none."""
    slip = {c.name: c.slip_damping for c in network.couplings if isinstance(c, Tyre)}
    if not slip:
        return tuple(springs)
    return tuple(
        replace(s, series=slip[s.name]) if s.name in slip and s.index.size else s for s in springs
    )

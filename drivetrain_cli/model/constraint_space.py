"""The general constraint path: rigid couplings over any number of nodes, Σ aᵢ·θᵢ = 0.

A network with a planetary set or a differential has constraints on three nodes (a planet mesh
joins sun or ring, planet and carrier), so a node's motion is no longer one DOF times a speed
ratio: θ_node = T·θ_dof with rows of T that hold several non-zeros (the sun of a free-ring
planetary moves with both carrier and ring). T is the exact null space of the constraint matrix A
(A·T = 0; Friswell et al., Dynamics of Rotating Machines, 2010, §2.4), found by Gauss-Jordan
elimination to reduced row echelon form in rational arithmetic (Strang, Linear Algebra and Its
Applications, 4th ed., 2006, §2.2): the free columns are the DOFs, the pivot columns the nodes they
carry. Rational ratios (teeth counts, radii in mm) are exact, so redundant meshes (N planets give
2N constraints of rank N + 1) are recognised as redundant, never as a lock.

Only networks with a multi-node coupling take this path (:func:`needs_general`); every other
network keeps the one-DOF-per-node walk of :mod:`~drivetrain_cli.model.rigid_groups`. Nothing here
depends on the declaration order: the columns are ordered by inertia, coupling count and name
before the elimination.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from ..errors import ModelError
from .elements import (
    GROUND,
    Coupling,
    Damper,
    GearMesh,
    LinearMesh,
    Linkage,
    Shaft,
    ends_of,
    is_rigid,
    multi_node,
)
from .matrices import require_inertia
from .network import Network

SpringSpec = tuple[str, str, float, float, np.ndarray, np.ndarray, str]
"""(name, group, stiffness, damping, index, values, element) of one flexible coupling."""


def needs_general(network: Network) -> bool:
    """True if some coupling has more than two ends (the general path is needed)."""
    return any(multi_node(c) for c in network.couplings)


def node_coefficients(c: Coupling) -> list[tuple[str, float]]:
    """(node, aᵢ) of a coupling's deflection or constraint Σ aᵢ·θᵢ, ground left out.

    Weld and shaft θa − θb [rad]; mesh Ra·θa ± Rb·θb [m] (+ external, − internal); a multi-node
    coupling its own coefficients [m].
    """
    if isinstance(c, Linkage | LinearMesh):
        pairs = list(zip(c.nodes, c.coefficients, strict=True))
    elif isinstance(c, GearMesh):
        pairs = [(c.a, c.radius_a), (c.b, c.sign_b * c.radius_b)]
    else:
        pairs = [(c.a, 1.0), (c.b, -1.0)]
    return [(n, v) for n, v in pairs if n != GROUND]


def _exact(x: float) -> Fraction:
    """``x`` as a fraction: the nearest one of denominator <= 10⁶ when it is ``x`` to within
    1e-15 relative (3/100 for 0.03), else the float's exact binary value."""
    q = Fraction(x).limit_denominator(10**6)
    return q if abs(float(q) - x) <= 1e-15 * abs(x) else Fraction(x)


def _rref(rows: list[list[Fraction]], width: int) -> tuple[list[list[Fraction]], list[int]]:
    """Reduced row echelon form of ``rows`` (exact) and its pivot columns, left to right."""
    R = [list(r) for r in rows]
    pivots: list[int] = []
    top = 0
    for col in range(width):
        pick = next((i for i in range(top, len(R)) if R[i][col] != 0), None)
        if pick is None:
            continue
        R[top], R[pick] = R[pick], R[top]
        lead = R[top][col]
        R[top] = [v / lead for v in R[top]]
        for i in range(len(R)):
            if i != top and R[i][col] != 0:
                f = R[i][col]
                R[i] = [a - f * b for a, b in zip(R[i], R[top], strict=True)]
        pivots.append(col)
        top += 1
        if top == len(R):
            break
    return R[:top], pivots


def _preference(network: Network) -> dict[str, tuple]:
    """Sort key of each node as a DOF, least preferred first: inertia J [kg·m²], then the
    number of flexible couplings on it, then the stiffness they hold it with, Σ k·aᵢ² (its
    diagonal of K in node space [N·m/rad]), then the reverse of its name's sort order (a
    mirror-symmetric driveline has nothing else that tells its halves apart)."""
    degree = dict.fromkeys(network.names, 0)
    held = dict.fromkeys(network.names, 0.0)
    for c in network.couplings:
        if is_rigid(c) or isinstance(c, Damper):
            continue
        for end, v in node_coefficients(c):
            degree[end] += 1
            held[end] += c.stiffness * v * v  # type: ignore[union-attr]
    return {
        i.name: (i.inertia, degree[i.name], held[i.name], (*(-ord(ch) for ch in i.name), 0))
        for i in network.inertias
    }


def general_constraints(network: Network) -> tuple[np.ndarray, list[str]]:
    """θ_node = T·θ_dof for every rigid coupling, T (n_nodes, n) the exact null space of the
    constraint rows; the DOFs (free columns) in the nodes' declaration order.

    A node that the constraints hold at rest is clamped (a zero row of T) if welds or rigid
    meshes tie it to ground (a brake), or if it is inside a gear set (a planet, a spider: every
    coupling on it has more than two ends, e.g. the spiders of a locked differential). Any other
    node held at rest is a lock: ratios around a loop that contradict each other, or a gear set
    tied up by two brakes. A ModelError names the node and the rigid couplings of its loop.
    """
    names = network.names
    rigid = [c for c in network.couplings if is_rigid(c)]
    rows_by_coupling = [node_coefficients(c) for c in rigid]
    constrained = sorted({n for row in rows_by_coupling for n, _ in row})
    key = _preference(network)
    order = sorted(constrained, key=lambda n: key[n])  # least preferred DOF first
    position = {n: k for k, n in enumerate(order)}
    width = len(order)
    rows = []
    for row in rows_by_coupling:
        dense = [Fraction(0)] * width
        for n, v in row:
            dense[position[n]] += _exact(v)
        rows.append(dense)
    R, pivots = _rref(rows, width)
    pivot_set = set(pivots)
    free = [k for k in range(width) if k not in pivot_set]
    dof_nodes = [n for n in names if n not in position] + [order[k] for k in free]
    dofs = [n for n in names if n in set(dof_nodes)]
    column = {n: j for j, n in enumerate(dofs)}
    T = np.zeros((len(names), len(dofs)))
    node_row = {n: i for i, n in enumerate(names)}
    for n in dofs:
        T[node_row[n], column[n]] = 1.0
    for r, p in zip(R, pivots, strict=True):
        for k in free:
            if r[k] != 0:
                T[node_row[order[p]], column[order[k]]] = -float(r[k])
    _check_locks(network, rigid, rows_by_coupling, T, node_row, constrained)
    return T, dofs


def _check_locks(
    network: Network,
    rigid: list[Coupling],
    rows: list[list[tuple[str, float]]],
    T: np.ndarray,
    node_row: dict[str, int],
    constrained: list[str],
) -> None:
    """ModelError for a node held at rest by constraints that contradict each other."""
    clamped = {GROUND}
    changed = True
    while changed:  # welds and rigid meshes to ground (or to what they clamp) clamp
        changed = False
        for c in rigid:
            if not multi_node(c) and ({c.a, c.b} & clamped) and not {c.a, c.b} <= clamped:
                clamped |= {c.a, c.b}
                changed = True
    two_ended = {n for c in network.couplings if not multi_node(c) for n in ends_of(c)}
    for n in constrained:
        if np.any(T[node_row[n]]) or n in clamped or n not in two_ended:
            continue
        loop = _loop(n, rigid, rows)
        raise ModelError(
            f"rigid links lock {n!r}: the constraints of {', '.join(repr(x) for x in loop)} "
            "hold it at rest (their speed ratios contradict each other, or two brakes tie up "
            "a gear set); make one of the meshes flexible or remove a weld or brake"
        )


def _loop(node: str, rigid: list[Coupling], rows: list[list[tuple[str, float]]]) -> list[str]:
    """Names of a smallest set of rigid couplings that holds ``node`` at rest: those joined to
    it through shared nodes, then each dropped in turn while the rest still hold it (a greedy
    minimal subset; ``node`` is held while its unit row lies in the constraints' row space)."""
    reach, keep, grown = {node}, [], True
    while grown:
        grown = False
        for k, row in enumerate(rows):
            nodes = {n for n, _ in row}
            if k not in keep and nodes & reach:
                keep.append(k)
                reach |= nodes
                grown = True
    for k in sorted(keep, key=lambda k: rigid[k].name, reverse=True):  # never the order given
        rest = [r for r in keep if r != k]
        if _holds(node, [rows[r] for r in rest]):
            keep = rest
    return sorted(rigid[k].name for k in keep)


def _holds(node: str, rows: list[list[tuple[str, float]]]) -> bool:
    """Whether the constraints ``rows`` hold ``node`` at rest: e_node in their row space."""
    columns = sorted({n for row in rows for n, _ in row} | {node})
    position = {n: k for k, n in enumerate(columns)}

    def dense(row: list[tuple[str, float]]) -> list[Fraction]:
        out = [Fraction(0)] * len(columns)
        for n, v in row:
            out[position[n]] += _exact(v)
        return out

    matrix = [dense(r) for r in rows]
    unit = dense([(node, 1.0)])
    return len(_rref(matrix, len(columns))[1]) == len(_rref([*matrix, unit], len(columns))[1])


def general_matrices(
    network: Network,
) -> tuple[np.ndarray, list[str], np.ndarray, np.ndarray, np.ndarray, list[SpringSpec]]:
    """T, DOF names, M, K, C and the springs of a network on the general path (dense).

    M = Tᵀ·J·T + Σ Tᵀ·M_e·T over the disks J and the shafts' element mass matrices M_e; each
    flexible coupling's deflection vector in DOF space is d = Tᵀ·a (a its node coefficients,
    :func:`node_coefficients`), K = Σ k·d·dᵀ, C = Σ c·d·dᵀ plus the dampers and each disk's
    absolute damping c·Tᵀ·e·eᵀ·T (Friswell et al. 2010, §2.4).
    """
    T, dofs = general_constraints(network)
    n = len(dofs)
    if n == 0:
        raise ModelError("every inertia is clamped to ground; nothing is left to move")
    row = {name: T[i] for i, name in enumerate(network.names)}
    J = np.array([i.inertia for i in network.inertias])
    M = T.T @ (J[:, None] * T)
    K = np.zeros((n, n))
    C = np.zeros((n, n))
    springs: list[SpringSpec] = []
    for c in network.couplings:
        if is_rigid(c):
            continue
        pairs = node_coefficients(c)
        d = np.zeros(n)
        scale = 0.0
        for node, v in pairs:
            d += v * row[node]
            scale += abs(v) * float(np.abs(row[node]).sum())
        d[np.abs(d) <= 1e-12 * scale] = 0.0  # terms that cancel in a rigid group
        if isinstance(c, Damper):
            C += c.damping * np.outer(d, d)
            continue
        assert isinstance(c, Shaft | GearMesh | LinearMesh) and c.stiffness is not None
        K += c.stiffness * np.outer(d, d)
        C += c.damping * np.outer(d, d)
        index = np.flatnonzero(d)
        element = "shaft" if isinstance(c, Shaft) else "mesh"
        springs.append(
            (c.name, c.group or c.name, c.stiffness, c.damping, index, d[index], element)
        )
        if isinstance(c, Shaft) and c.inertia > 0.0:
            on, off = c.mass_matrix()
            ta = row.get(c.a, np.zeros(n))
            tb = row.get(c.b, np.zeros(n))
            M += on * (np.outer(ta, ta) + np.outer(tb, tb)) + off * (
                np.outer(ta, tb) + np.outer(tb, ta)
            )
    for inertia in network.inertias:
        if inertia.damping:
            t = row[inertia.name]
            C += inertia.damping * np.outer(t, t)
    require_inertia(dofs, np.diag(M))
    eig = np.linalg.eigvalsh(M)
    if not eig[0] > 1e-14 * eig[-1]:
        raise ModelError(
            "the mass matrix is numerically singular (condition number > 1e14)",
            field="inertia",
            reason="singular_mass",
        )
    return T, dofs, M, K, C, springs

"""Assembly of a network into the matrices of M·θ̈ + C·θ̇ + K·θ = T (paper Eqs 1, 29).

Rigid couplings (welds, rigid meshes) are constraints θ_node = T·θ_dof, eliminated by the
constraint transformation M = Tᵀ·J·T (Friswell et al., Dynamics of Rotating Machines, 2010, §2.4):
inertias are reflected through the gear ratio squared. Each spring contributes k·d·dᵀ with d its
deflection vector in DOF space: e_a − e_b for a shaft, Ra·e_a + Rb·e_b for a mesh (Eqs 13-19).
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field

import numpy as np

from ..errors import ModelError
from .elements import Coupling, GearMesh, Shaft, is_rigid, ratio_b_over_a
from .network import Network


@dataclass(frozen=True)
class Spring:
    """A flexible coupling seen in DOF space: strain energy ½·k·(d·θ)²."""

    name: str
    group: str
    stiffness: float  # [N·m/rad] for shafts, [N/m] for meshes
    damping: float  # same basis as stiffness, per second
    deflection: np.ndarray  # d, shape (n_dofs,): [1] for shafts, [m] for meshes
    element: str = "shaft"  # "shaft" or "mesh"


@dataclass(frozen=True)
class System:
    """Assembled linear model.

    dofs : DOF names, length n. M, K, C : (n, n) inertia [kg·m²], stiffness [N·m/rad] and
    coupling-damper [N·m·s/rad] matrices. T : (n_nodes, n) constraint matrix, θ_node = T·θ_dof.
    nodes : names of the network inertias (rows of T). springs : the flexible couplings.
    renamed : DOF names of the base driveline that a variant replaced (see ``Network.renamed``).
    """

    name: str
    dofs: tuple[str, ...]
    M: np.ndarray
    K: np.ndarray
    C: np.ndarray
    T: np.ndarray
    nodes: tuple[str, ...]
    springs: tuple[Spring, ...]
    roles: dict[str, str]
    renamed: dict[str, str] = field(default_factory=dict)

    @property
    def size(self) -> int:
        return len(self.dofs)

    def resolve(self, name: str) -> str:
        """``name``, or what a variant renamed it to (the flywheel ``f`` becomes ``fa``)."""
        return self.renamed.get(name, name)

    def index(self, dof: str) -> int:
        """Position of ``dof``; a node folded into a DOF by a rigid link maps to that DOF.

        The node moves as ``T[node, index]`` times that DOF (−Ra/Rb through a rigid mesh), so
        read a node's response with :meth:`selector`, not with this index.
        """
        if dof in self.dofs:
            return self.dofs.index(dof)
        if dof in self.nodes:
            column = int(np.flatnonzero(self.T[self.nodes.index(dof)])[0])
            return column
        raise ModelError(f"no DOF named {dof!r}; known DOFs: {', '.join(self.dofs)}")

    def selector(self, name: str) -> np.ndarray:
        """(n,) row s with θ_name = s·θ [-] for a DOF or a node folded into one (a row of T).

        By virtual work the same row is the generalised force of a unit torque at ``name``
        (Tᵀ·e_node; Friswell et al., Dynamics of Rotating Machines, 2010, §2.4), and s·H the
        response of ``name`` to it, for any receptance-like H of shape (n, ...).
        """
        if name in self.nodes:
            return self.T[self.nodes.index(name)].copy()
        row = np.zeros(self.size)
        row[self.index(name)] = 1.0
        return row

    @property
    def has_dampers(self) -> bool:
        return bool(np.any(self.C != 0.0))

    def components(self) -> list[list[int]]:
        """Connected parts of the DOF graph (each moves as a rigid body at 0 Hz)."""
        adjacency: dict[int, set[int]] = {i: set() for i in range(self.size)}
        for spring in self.springs:
            ends = np.flatnonzero(spring.deflection)
            for i in ends:
                adjacency[int(i)].update(int(j) for j in ends if j != i)
        seen: set[int] = set()
        parts: list[list[int]] = []
        for start in range(self.size):
            if start in seen:
                continue
            part, queue = [], deque([start])
            seen.add(start)
            while queue:
                i = queue.popleft()
                part.append(i)
                for j in sorted(adjacency[i] - seen):
                    seen.add(j)
                    queue.append(j)
            parts.append(sorted(part))
        return parts


def _constraint_matrix(network: Network) -> tuple[np.ndarray, list[str]]:
    """θ_node = T·θ_dof for the rigid couplings; DOF names are each group's first node."""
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
        column = len(masters)
        masters.append(start)
        ratio[start] = (column, 1.0)
        queue = deque([start])
        while queue:
            i = queue.popleft()
            for j, r in rigid[i]:
                value = ratio[i][1] * r
                if j not in ratio:
                    ratio[j] = (column, value)
                    queue.append(j)
                elif not np.isclose(ratio[j][1], value, rtol=1e-9):
                    raise ModelError(
                        f"rigid links lock {names[j]!r}: two rigid paths give it different speed "
                        "ratios; make one of the meshes flexible or remove a weld"
                    )
    T = np.zeros((len(names), len(masters)))
    for node, (column, value) in ratio.items():
        T[node, column] = value
    return T, [names[m] for m in masters]


def _deflection(c: Coupling, T: np.ndarray, index: dict[str, int]) -> np.ndarray:
    """d with d·θ the spring's deflection; terms that cancel to round-off are exactly 0.

    A spring whose ends are rigidly tied through another path (both ends in one DOF, at the
    speed ratio the spring itself imposes) carries no load; without the clean-up its d would be
    ~1e-18 and hide a rigid-body mode.
    """
    if isinstance(c, GearMesh):
        ta, tb = c.radius_a * T[index[c.a]], c.radius_b * T[index[c.b]]
    else:
        ta, tb = T[index[c.a]], -T[index[c.b]]
    d = ta + tb
    d[np.abs(d) <= 1e-12 * (np.abs(ta) + np.abs(tb))] = 0.0
    return d


def assemble(network: Network) -> System:
    """Build M, K, C of ``network`` (paper Eqs 1-19 for the transmission template)."""
    T, dofs = _constraint_matrix(network)
    index = {n: i for i, n in enumerate(network.names)}
    J = np.array([i.inertia for i in network.inertias])
    M = T.T @ (J[:, None] * T)
    springs = []
    for c in network.couplings:
        if is_rigid(c):
            continue
        assert isinstance(c, Shaft | GearMesh) and c.stiffness is not None
        springs.append(
            Spring(
                c.name,
                c.group or c.name,
                c.stiffness,
                c.damping,
                _deflection(c, T, index),
                "mesh" if isinstance(c, GearMesh) else "shaft",
            )
        )
    n = len(dofs)
    K = np.zeros((n, n))
    C = np.zeros((n, n))
    for s in springs:
        outer = np.outer(s.deflection, s.deflection)
        K += s.stiffness * outer
        C += s.damping * outer
    diagonal = np.diag(M)
    for name, value in zip(dofs, diagonal, strict=True):
        if not value > 0.0:
            raise ModelError(
                f"DOF {name!r} has zero inertia, so the mass matrix is singular; give it an "
                "inertia or weld it to a neighbour"
            )
    if np.linalg.cond(M) > 1e14:
        raise ModelError("the mass matrix is numerically singular (condition number > 1e14)")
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
    )

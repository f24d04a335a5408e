"""The assembled linear model M·θ̈ + C·θ̇ + K·θ = T (paper Eqs 1, 29) and what it derives once."""

from __future__ import annotations

from dataclasses import InitVar, dataclass, field

import numpy as np

from ..errors import ModelError
from .matrices import diagonal_of
from .rigid_modes import rigid_kinematics
from .spring import Spring


@dataclass(frozen=True)
class Known:
    """What assembly knows for free, so that :class:`System` need not find it in O(n²)."""

    diagonal_mass: bool
    dampers: bool


@dataclass(frozen=True)
class System:
    """Assembled linear model.

    dofs : DOF names, length n. M, K, C : (n, n) inertia [kg·m²], stiffness [N·m/rad] and
    coupling-damper [N·m·s/rad] matrices. T : (n_nodes, n) constraint matrix, θ_node = T·θ_dof.
    All four are dense arrays, or scipy.sparse CSR arrays beyond
    :data:`~drivetrain_cli.model.matrices.DENSE_LIMIT` DOFs.
    nodes : names of the network inertias (rows of T). springs : the flexible couplings.
    renamed : DOF names of the base driveline that a variant replaced (see ``Network.renamed``).

    Derived once, at construction: ``parts``, the connected parts of the DOF graph (DOF indices,
    ascending), and ``rigid_modes``, (n, r) mass-normalised rigid-body modes, one per part that
    can turn freely (see :func:`~drivetrain_cli.model.rigid_modes.rigid_kinematics`).
    ``free_motion``, (n, p): the speed ratios of each part's rigid motion were its springs to
    ground released (a grounded geared part still has speed ratios), scaled like the rigid modes
    where those exist.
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
    known: InitVar[Known | None] = None
    parts: tuple[tuple[int, ...], ...] = field(init=False, repr=False, compare=False)
    rigid_modes: np.ndarray = field(init=False, repr=False, compare=False)
    free_motion: np.ndarray = field(init=False, repr=False, compare=False)
    diagonal_mass: bool = field(init=False, repr=False, compare=False)
    dampers: bool = field(init=False, repr=False, compare=False)
    _padded: tuple[np.ndarray, np.ndarray] = field(init=False, repr=False, compare=False)

    def __post_init__(self, known: Known | None) -> None:
        if known is None:
            M = self.M
            known = Known(
                diagonal_mass=not np.any(M - np.diag(np.diag(M))),
                dampers=bool(np.any(self.C != 0.0)) or any(s.series for s in self.springs),
            )
        object.__setattr__(self, "diagonal_mass", known.diagonal_mass)
        object.__setattr__(self, "dampers", known.dampers)
        mass = diagonal_of(self.M) if known.diagonal_mass else self.M
        parts, modes, free = rigid_kinematics(self.springs, self.size, mass, self.dofs)
        object.__setattr__(self, "parts", parts)
        object.__setattr__(self, "rigid_modes", modes)
        object.__setattr__(self, "free_motion", free)
        sizes = [sp.index.size for sp in self.springs]
        width = max(sizes, default=0)
        if width and min(sizes) == width:  # the usual case: every spring on `width` DOFs
            idx = np.array([sp.index for sp in self.springs])
            val = np.array([sp.values for sp in self.springs], dtype=float)
        else:
            idx = np.zeros((len(self.springs), width), dtype=int)
            val = np.zeros((len(self.springs), width))
            for row, sp in enumerate(self.springs):
                idx[row, : sp.index.size] = sp.index
                val[row, : sp.index.size] = sp.values
        object.__setattr__(self, "_padded", (idx, val))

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
            row = np.flatnonzero(self._node_row(dof))
            if not row.size:
                raise ModelError(f"{dof!r} is clamped to ground: it does not move")
            return int(row[0])
        raise ModelError(
            f"no DOF named {dof!r}; known DOFs: {', '.join(self.dofs)}",
            dof=dof,
            reason="unknown_dof",
        )

    def selector(self, name: str) -> np.ndarray:
        """(n,) row s with θ_name = s·θ [-] for a DOF or a node folded into one (a row of T).

        By virtual work the same row is the generalised force of a unit torque at ``name``
        (Tᵀ·e_node; Friswell et al., Dynamics of Rotating Machines, 2010, §2.4), and s·H the
        response of ``name`` to it, for any receptance-like H of shape (n, ...).
        """
        if name in self.nodes:
            return self._node_row(name)
        row = np.zeros(self.size)
        row[self.index(name)] = 1.0
        return row

    @property
    def has_dampers(self) -> bool:
        return self.dampers

    def components(self) -> list[list[int]]:
        """Connected parts of the DOF graph (each moves as a rigid body at 0 Hz)."""
        return [list(p) for p in self.parts]

    def _node_row(self, node: str) -> np.ndarray:
        """Row of T for ``node``, dense (n,)."""
        row = self.T[[self.nodes.index(node)]]
        return np.asarray(row.todense() if hasattr(row, "todense") else row)[0].copy()

    def deflect(self, X: np.ndarray) -> np.ndarray:
        """D·X for X of shape (n, m): each spring's deflection in each column, O(springs·m)."""
        idx, val = self._padded
        out = np.zeros((idx.shape[0], X.shape[1]), dtype=np.result_type(X, float))
        for k in range(idx.shape[1]):
            out += val[:, k, None] * X[idx[:, k]]
        return out

    def mass_times(self, X: np.ndarray) -> np.ndarray:
        """M·X for X of shape (n, ...) [kg·m² times X], O(n) per column when M is diagonal."""
        if self.diagonal_mass:
            d = diagonal_of(self.M)
            return d.reshape((-1,) + (1,) * (X.ndim - 1)) * X
        return self.M @ X

    @property
    def series_springs(self) -> tuple[Spring, ...]:
        """The springs with a damper in series (tyres): each adds one internal state."""
        return tuple(s for s in self.springs if s.series)

    def deflection_matrix(self) -> np.ndarray:
        """(n_springs, n) D whose rows are the springs' deflection vectors d."""
        D = np.zeros((len(self.springs), self.size))
        for row, s in enumerate(self.springs):
            D[row, s.index] = s.values
        return D


def stiffest(system: System) -> tuple[str, float, float]:
    """(name, stiffness, ω² [rad²/s²]) of the spring of largest k·Σ d_j²/m_jj, the natural
    frequency squared of that spring alone between its DOFs' diagonal masses (a massless DOF
    left out; inf where that overflows); ("", 0, 0) without springs."""
    springs = system.springs
    if not springs:
        return ("", 0.0, 0.0)
    m = system.M.diagonal() if hasattr(system.M, "toarray") else np.diagonal(system.M)
    index = np.concatenate([s.index for s in springs])
    values = np.concatenate([s.values for s in springs])
    owner = np.repeat(np.arange(len(springs)), [s.index.size for s in springs])
    stiffness = np.array([s.stiffness for s in springs], dtype=float)
    with np.errstate(over="ignore", invalid="ignore"):
        mass = m[index]
        share = np.where(mass > 0.0, values**2 / np.where(mass > 0.0, mass, 1.0), 0.0)
        scale = stiffness * np.bincount(owner, weights=share, minlength=len(springs))
    j = int(np.argmax(np.where(np.isnan(scale), np.inf, scale)))
    return springs[j].name, float(stiffness[j]), float(scale[j])

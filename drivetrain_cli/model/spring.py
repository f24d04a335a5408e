"""A flexible coupling seen in DOF space: its deflection vector d and its coefficients."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Spring:
    """A flexible coupling seen in DOF space: strain energy ½·k·(d·θ)².

    d is stored sparse: ``values`` [1 for shafts, m for meshes] at DOF positions ``index`` of a
    model of ``size`` DOFs; :attr:`deflection` is the dense (size,) vector. ``series`` > 0 puts
    a damper c in series with the spring (a :class:`~drivetrain_cli.model.elements.Tyre`): its
    force is k·(d·θ − w) with c·ẇ = k·(d·θ − w), one internal state w that the damped analyses
    carry (K holds k, C nothing of it).
    """

    name: str
    group: str
    stiffness: float  # [N·m/rad] for shafts, [N/m] for meshes
    damping: float  # same basis as stiffness, per second
    index: np.ndarray  # (p,) int, ascending
    values: np.ndarray  # (p,) non-zero entries of d
    size: int
    element: str = "shaft"  # "shaft" or "mesh": the kind of coupling it came from
    series: float = 0.0  # damping of a damper in series (a tyre's slip) [N·m·s/rad], 0: none

    @classmethod
    def dense(
        cls,
        name: str,
        group: str,
        stiffness: float,
        damping: float,
        deflection: np.ndarray,
        element: str = "shaft",
    ) -> Spring:
        """A spring from its dense deflection vector d, shape (n,)."""
        d = np.asarray(deflection, dtype=float)
        index = np.flatnonzero(d)
        return cls(name, group, stiffness, damping, index, d[index], d.size, element)

    @property
    def deflection(self) -> np.ndarray:
        """d, shape (size,): d·θ is the spring's deflection [rad for shafts, m for meshes]."""
        d = np.zeros(self.size)
        d[self.index] = self.values
        return d

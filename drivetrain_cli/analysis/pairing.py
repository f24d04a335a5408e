"""Two designs side by side: modes paired by MAC on the DOFs both models share.

The modal assurance criterion (Allemang & Brown 1982) of the elastic shapes restricted to the
shared DOFs pairs each mode of design A with the mode of design B it resembles most (greedy,
one-to-one, by descending MAC); the pair's frequency shift is f_B − f_A [Hz]. A MAC well below 1
says the shared DOFs see the two modes differently; with few shared DOFs it discriminates less.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ModelError
from .mac import mac_matrix, pair_modes
from .modal import ModalResult


@dataclass(frozen=True)
class DesignPair:
    """Elastic mode ``a`` of design A (index into its modal result) and ``b`` of design B."""

    a: int
    b: int
    a_hz: float
    b_hz: float
    mac: float

    @property
    def shift_hz(self) -> float:
        return self.b_hz - self.a_hz

    @property
    def shift_percent(self) -> float:
        return 100.0 * self.shift_hz / self.a_hz


@dataclass(frozen=True)
class DesignComparison:
    """shared : DOF names in both models. mac : (m_A, m_B) on them (elastic modes). pairs :
    one-to-one pairs. unpaired_a, unpaired_b : elastic modes (indices) left without a partner."""

    shared: tuple[str, ...]
    mac: np.ndarray
    pairs: tuple[DesignPair, ...]
    unpaired_a: tuple[int, ...]
    unpaired_b: tuple[int, ...]


def compare_designs(a: ModalResult, b: ModalResult) -> DesignComparison:
    """Pair the elastic modes of ``a`` and ``b`` by MAC on their shared DOFs."""
    shared = tuple(d for d in a.system.dofs if d in b.system.dofs)
    if len(shared) < 2:
        raise ModelError(
            f"the two models share {len(shared)} DOF name(s) ({', '.join(shared) or 'none'}); "
            "pairing modes by MAC needs at least two: name the common parts alike"
        )
    ia = [a.system.dofs.index(d) for d in shared]
    ib = [b.system.dofs.index(d) for d in shared]
    ea = np.arange(a.n_rigid, a.omega.size)
    eb = np.arange(b.n_rigid, b.omega.size)
    mac = mac_matrix(a.shapes[np.ix_(ia, ea)], b.shapes[np.ix_(ib, eb)])
    pairs = tuple(
        DesignPair(
            int(ea[r]),
            int(eb[c]),
            float(a.frequencies_hz[ea[r]]),
            float(b.frequencies_hz[eb[c]]),
            float(mac[r, c]),
        )
        for r, c in pair_modes(mac)
    )
    used_a = {p.a for p in pairs}
    used_b = {p.b for p in pairs}
    return DesignComparison(
        shared,
        mac,
        pairs,
        tuple(int(k) for k in ea if k not in used_a),
        tuple(int(k) for k in eb if k not in used_b),
    )

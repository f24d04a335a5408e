"""Coupling torques and mesh forces as responses: the force a flexible coupling carries.

A spring of stiffness k and damping c with deflection d·θ (:class:`~drivetrain_cli.model.Spring`:
d = e_a − e_b for a shaft or a tyre, Ra·e_a ± Rb·e_b for a gear mesh, paper Eqs 13-19) carries

    T = k·(d·θ) + c·(d·θ̇),   harmonically  T(ω) = (k + iω·c)·d·θ(ω)

[N·m for a shaft or tyre, N along the line of action for a mesh] (Den Hartog, Mechanical
Vibrations, 1985, §2.5: the shaft torque is the stiffness times the twist). For a receptance H
(n, f) of a unit torque this is the torque per unit input torque [N·m/(N·m)] or the mesh force
per unit input torque [N/(N·m)]. A pure damper (no spring, k = 0) carries T = c·(d·θ̇), harmonically
iω·c·d·θ [N·m] (the dashpot law, Den Hartog 1985, §2.2), with d = s_a − s_b the difference of its
ends' selector rows (a row of the constraint matrix T each; s_b = 0 for ground): the
:class:`CouplingRow` of :func:`damper_row`.

Only a coupling that deflects has a torque to read: a weld, a rigid mesh or a kinematic link is
a constraint whose reaction the linear model does not solve, and a coupling eliminated by a
reduction has no row left; :func:`coupling_rows` refuses both and names what can be asked.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import ModelError
from ..model.network import Network
from ..model.system import System


@dataclass(frozen=True)
class CouplingRow:
    """One coupling as a response: T = (k + iω·c)·d·θ.

    name : the coupling. stiffness k [N·m/rad or N/m]; damping c [N·m·s/rad or N·s/m].
    deflection : (n,) d, d·θ the deflection [rad, or m for a mesh]. unit : "N*m" or "N".
    series : damping of a damper in series [N·m·s/rad] (a tyre's slip), 0 for none: the
    torque is then k·iωc_s/(k + iωc_s)·d·θ, the carcass's torque, equal to the slip's.
    """

    name: str
    stiffness: float
    damping: float
    deflection: np.ndarray
    unit: str
    series: float = 0.0

    def response(self, receptance: np.ndarray, omega: np.ndarray) -> np.ndarray:
        """(f,) complex torque [N·m] or force [N] per unit input torque from ``receptance``
        (n, f) [rad/(N·m)] at ``omega`` (f,) [rad/s]."""
        if self.series:
            jwc = 1j * omega * self.series
            k = self.stiffness * jwc / (self.stiffness + jwc)
        else:
            k = self.stiffness + 1j * omega * self.damping
        return k * (self.deflection @ receptance)


def damper_row(system: System, name: str, a: str, b: str, damping: float) -> CouplingRow:
    """The row of a pure damper ``name`` of ``damping`` c [N·m·s/rad] between nodes ``a`` and
    ``b`` of ``system`` (:data:`~drivetrain_cli.model.elements.GROUND` for the frame):
    T = c·d·θ̇ [N·m], d = s_a − s_b (module docstring)."""
    from ..model.elements import GROUND

    d = np.zeros(system.size)
    for node, sign in ((a, 1.0), (b, -1.0)):
        if node != GROUND:
            d = d + sign * system.selector(node)
    return CouplingRow(name, 0.0, float(damping), d, "N*m")


def damper_rows(network: Network, system: System) -> dict[str, CouplingRow]:
    """The :func:`damper_row` of each pure damper of ``network`` whose ends are nodes of
    ``system`` (the assembly of ``network``, or a reduction of it) or ground, by name: a
    reduction that removed an end has none."""
    from ..model.elements import GROUND, Damper

    nodes = {*system.nodes, GROUND}
    return {
        c.name: damper_row(system, c.name, c.a, c.b, c.damping)
        for c in network.couplings
        if isinstance(c, Damper) and c.a in nodes and c.b in nodes
    }


def coupling_rows(
    system: System,
    names: Sequence[str],
    refused: Mapping[str, str] | None = None,
    dampers: Mapping[str, CouplingRow] | None = None,
) -> tuple[CouplingRow, ...]:
    """The :class:`CouplingRow` of each coupling ``names`` names among ``system``'s springs
    and the pure ``dampers`` (name → its :func:`damper_row`).

    refused : why a coupling of the model that is not a spring here cannot be a response
    (rigid, eliminated by the reduction), by name. Any other name is a ModelError that lists
    the couplings that can be asked.
    """
    springs = {s.name: s for s in system.springs}
    dampers = dampers or {}
    rows = []
    for name in names:
        if name in dampers and name not in springs:
            rows.append(dampers[name])
            continue
        spring = springs.get(name)
        if spring is None:
            allowed = ", ".join(repr(s) for s in [*springs, *dampers]) or "none"
            why = (refused or {}).get(name)
            head = (
                f"coupling {name!r} {why}"
                if why
                else f"no flexible coupling named {name!r} in {system.name}"
            )
            raise ModelError(f"{head}; couplings whose torque can be asked: {allowed}")
        unit = "N" if spring.element == "mesh" else "N*m"
        row = CouplingRow(
            name, spring.stiffness, spring.damping, spring.deflection, unit, spring.series
        )
        rows.append(row)
    return tuple(rows)


def coupling_responses(
    rows: Sequence[CouplingRow], receptance: np.ndarray, omega: np.ndarray
) -> np.ndarray:
    """(t, f) complex torques or forces per unit input torque of ``rows`` (see
    :meth:`CouplingRow.response`)."""
    out = np.empty((len(rows), np.size(omega)), dtype=complex)
    for i, row in enumerate(rows):
        out[i] = row.response(receptance, omega)
    return out

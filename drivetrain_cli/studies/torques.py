"""Which couplings of a variant can be torque responses, and why the others cannot.

A study asks :func:`torque_rows` for the rows of the couplings it reads: a spring's k·Δθ + c·Δθ̇, a
pure damper's c·Δθ̇ (:func:`~drivetrain_cli.analysis.coupling_torque.damper_row`). A coupling that is
rigid, or eliminated by the reduction (a damper with an end that is not a node of the reduced
model), is refused with the reason and the couplings that can be asked
(:func:`~drivetrain_cli.analysis.coupling_torque.coupling_rows`).
"""

from __future__ import annotations

from collections.abc import Sequence

from ..analysis.coupling_torque import CouplingRow, coupling_rows, damper_rows
from ..model import Network, System
from ..model.elements import is_rigid


def refusals(network: Network, system: System) -> dict[str, str]:
    """Why each coupling of ``network`` that is not a spring of ``system`` has no torque row."""
    springs = {s.name for s in system.springs} | set(damper_rows(network, system))
    out = {}
    for c in network.couplings:
        if c.name in springs:
            continue
        if is_rigid(c):
            out[c.name] = (
                "is rigid (a weld, a rigid mesh or a kinematic link): a constraint has no "
                "deflection, and the linear model does not solve its reaction torque"
            )
        else:
            out[c.name] = (
                f"is eliminated by the reduction of {system.name} (condensed or merged "
                "into another spring): analyse the full model to read it"
            )
    return out


def torque_rows(
    network: Network, system: System, names: Sequence[str] | None
) -> tuple[CouplingRow, ...]:
    """The rows of the couplings ``names`` (none: empty) in ``system``, the assembly (or the
    reduction) of ``network``."""
    if not names:
        return ()
    return coupling_rows(
        system, list(names), refusals(network, system), damper_rows(network, system)
    )

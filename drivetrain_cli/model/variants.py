"""Variants of a network: the dual-mass flywheel (paper Sec. 3.3, Fig 6) and a changed spring."""

from __future__ import annotations

from dataclasses import replace

from ..errors import ModelError
from .elements import Inertia, Shaft
from .network import Network, tagged


def with_dmf(
    network: Network,
    primary: float,
    secondary: float,
    stiffness: float,
    clutch_stiffness: float,
    damping: float = 0.0,
) -> Network:
    """Split the engine DOF into a primary (``fa``) and secondary (``fb``) mass.

    primary, secondary : inertias [kg·m²]. stiffness : DMF spring k_f [N·m/rad], between them.
    clutch_stiffness : replaces the stiffness of the shafts in group ``clutch spring`` [N·m/rad].
    Every coupling of the old engine DOF moves to the secondary mass; the primary takes the
    engine torque.
    """
    engine = network.role("engine")
    primary_name, secondary_name = f"{engine}a", f"{engine}b"
    inertias: list[Inertia] = []
    for item in network.inertias:
        if item.name == engine:
            inertias.append(Inertia(primary_name, primary, "DMF primary mass"))
            inertias.append(Inertia(secondary_name, secondary, "DMF secondary mass"))
        else:
            inertias.append(item)
    couplings = [
        Shaft(
            "dmf spring", primary_name, secondary_name, stiffness, damping, "flywheel (DMF spring)"
        )
    ]
    clutches = 0
    for c in network.couplings:
        moved = replace(
            c,
            a=secondary_name if c.a == engine else c.a,
            b=secondary_name if c.b == engine else c.b,
        )
        if isinstance(moved, Shaft) and moved.group == "clutch spring":
            moved = replace(moved, stiffness=clutch_stiffness)
            clutches += 1
        couplings.append(moved)
    if clutches == 0:
        raise ModelError("no coupling in group 'clutch spring' for the DMF's clutch stiffness")
    roles = dict(network.roles)
    roles["engine"] = primary_name
    roles["secondary"] = secondary_name
    return replace(
        network,
        name=tagged(network.name, "DMF"),
        inertias=tuple(inertias),
        couplings=tuple(couplings),
        roles=roles,
        notes=(*network.notes, f"dual-mass flywheel: {primary_name} -k_f- {secondary_name}"),
        renamed={**network.renamed, engine: primary_name},
    )


def with_stiffness(network: Network, group: str, stiffness: float) -> Network:
    """The same network with every shaft of ``group`` set to ``stiffness`` [N·m/rad]."""
    couplings = tuple(
        replace(c, stiffness=stiffness) if isinstance(c, Shaft) and c.group == group else c
        for c in network.couplings
    )
    if not any(isinstance(c, Shaft) and c.group == group for c in network.couplings):
        raise ModelError(f"no shaft in group {group!r}")
    return replace(network, couplings=couplings)

"""``network.gearsets`` -> model elements: planets and spiders as nodes, their meshes as
constraints or springs, the planets' orbit on the carrier (:mod:`drivetrain_cli.config.gearsets`).
"""

from __future__ import annotations

from dataclasses import replace

from ..errors import ConfigError
from ..model.elements import GROUND, Coupling, Inertia
from ..model.planetary import PlanetarySet


def gearset_elements(
    spec: object, inertias: list[Inertia], couplings: list[Coupling], used: set[str]
) -> tuple[list[Inertia], list[Coupling], list[str]]:
    """``inertias`` and ``couplings`` with each gear set's nodes and meshes added, and the notes
    that state their kinematics. ConfigError with the field path on a bad reference."""
    gearsets = getattr(spec, "gearsets", [])
    if not gearsets:
        return inertias, couplings, []
    inertias, couplings = list(inertias), list(couplings)
    names = [i.name for i in inertias]
    known = ", ".join(names)
    coupling_names = {c.name for c in couplings} | used
    notes: list[str] = []
    for k, g in enumerate(gearsets):
        where = f"network.gearsets.{k}"
        for role, node in g.members().items():
            allowed = node in names or (node == GROUND and g.type == "planetary")
            if not allowed:
                extra = " or 'ground' (braked)" if g.type == "planetary" else ""
                raise ConfigError(
                    f"unknown DOF {node!r}; known DOFs: {known}{extra}", field=f"{where}.{role}"
                )
        model = g.model()
        nodes, meshes = model.elements()
        for n in nodes:
            if n.name in names:
                raise ConfigError(
                    f"the gear set's node {n.name!r} exists already; rename the gear set",
                    field=f"{where}.name",
                )
        for c in meshes:
            if c.name in coupling_names:
                raise ConfigError(
                    f"the gear set's coupling {c.name!r} exists already; rename the gear set",
                    field=f"{where}.name",
                )
        if isinstance(model, PlanetarySet) and model.carrier != GROUND:
            at = names.index(model.carrier)
            carrier = inertias[at]
            orbit = model.orbit_inertia()
            label = f"{carrier.label or carrier.name} + planets' orbit {orbit:g} kg·m²"
            inertias[at] = replace(carrier, inertia=carrier.inertia + orbit, label=label)
        inertias += nodes
        names += [n.name for n in nodes]
        couplings += meshes
        coupling_names |= {c.name for c in meshes}
        notes += model.notes()
    return inertias, couplings, notes

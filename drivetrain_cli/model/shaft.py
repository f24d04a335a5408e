"""Shafts from their geometry, and shafts whose own inertia is distributed along them.

A uniform circular (or tubular) shaft of length L [m], outer and inner diameters Do, Di [m] and
shear modulus G [Pa] has the polar second moment of area J = π·(Do⁴ − Di⁴)/32 [m⁴] and the
torsional stiffness k = G·J/L [N·m/rad] (Roark's Formulas for Stress and Strain, 8th ed., 2012,
Table 10.1 case 1; any strength-of-materials text). With density ρ [kg/m³] its polar mass
moment of inertia is ρ·J·L [kg·m²].

A distributed shaft is n equal two-node elements (Friswell et al., Dynamics of Rotating
Machines, 2010, §5.2): element stiffness n·k, element inertia ρ·J·L/n spread over its two
nodes by the consistent mass matrix ρJL_e/6·[[2, 1], [1, 2]] or lumped (½ at each node). Its
internal nodes are named ``<name>.1 … <name>.(n−1)`` from end ``a`` to end ``b``.
"""

from __future__ import annotations

import math

from .elements import Inertia, MassModel, Shaft


def polar_moment(outer_diameter: float, inner_diameter: float = 0.0) -> float:
    """J = π·(Do⁴ − Di⁴)/32 [m⁴] of a circular tube (Roark 2012, Table 10.1 case 1)."""
    return math.pi * (outer_diameter**4 - inner_diameter**4) / 32.0


def shaft_stiffness(
    length: float, outer_diameter: float, inner_diameter: float, shear_modulus: float
) -> float:
    """k = G·J/L [N·m/rad] of a uniform circular tube (Roark 2012, Table 10.1 case 1)."""
    return shear_modulus * polar_moment(outer_diameter, inner_diameter) / length


def internal_node(name: str, k: int) -> str:
    """Name of the ``k``-th internal node of distributed shaft ``name`` (1 … n−1)."""
    return f"{name}.{k}"


def distributed_shaft(
    name: str,
    a: str,
    b: str,
    *,
    stiffness: float,
    inertia: float,
    elements: int,
    mass: MassModel = "consistent",
    damping: float = 0.0,
    group: str = "",
) -> tuple[tuple[Inertia, ...], tuple[Shaft, ...]]:
    """The internal nodes (massless disks; the elements carry the inertia) and the ``elements``
    shaft elements of a distributed shaft of total ``stiffness`` k [N·m/rad] and own ``inertia``
    ρ·J·L [kg·m²] between ``a`` and ``b``.

    Elements in series: each has stiffness n·k and inertia ρJL/n; a damping c [N·m·s/rad]
    across the whole shaft becomes n·c per element, so that the series sum is c again.
    """
    if elements < 1:
        raise ValueError(f"a distributed shaft needs at least one element, got {elements}")
    ends = [a, *(internal_node(name, k) for k in range(1, elements)), b]
    nodes = tuple(
        Inertia(node, 0.0, f"{name}, node {k} of {elements}")
        for k, node in enumerate(ends[1:-1], start=1)
    )
    shafts = tuple(
        Shaft(
            f"{name}[{k + 1}]" if elements > 1 else name,
            ends[k],
            ends[k + 1],
            elements * stiffness,
            elements * damping,
            group or name,
            inertia=inertia / elements,
            mass=mass,
        )
        for k in range(elements)
    )
    return nodes, shafts

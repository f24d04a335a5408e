"""Elements of a torsional network: inertias and the couplings between them.

Units are SI throughout: kg·m², N·m/rad, N/m, m, N·m·s/rad.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Inertia:
    """A rigid disk.

    name : DOF name, e.g. ``"f"``. label : long description for tables.
    inertia : polar mass moment of inertia [kg·m²].
    """

    name: str
    inertia: float
    label: str = ""


@dataclass(frozen=True)
class Shaft:
    """Torsional spring (and optional dashpot) between DOFs ``a`` and ``b``.

    stiffness [N·m/rad]; damping [N·m·s/rad]. Potential energy ½·k·(θa - θb)².
    curve : a staged spring's torque-angle curve
    (:class:`~drivetrain_cli.model.clutch.ClutchCurve`), or None; ``stiffness`` is then the
    tangent the linear analyses use.
    """

    name: str
    a: str
    b: str
    stiffness: float
    damping: float = 0.0
    group: str = ""
    curve: object | None = field(default=None, compare=False)


@dataclass(frozen=True)
class GearMesh:
    """Gear pair with radii ``radius_a``, ``radius_b`` [m] (base or pitch radii).

    Meshing gears counter-rotate, so the mesh deflection is Ra·θa + Rb·θb and the stiffness terms
    are kg·[Ra², Ra·Rb; Ra·Rb, Rb²] (paper Eqs 13-19). ``stiffness`` is the linear mesh stiffness
    [N/m]; ``None`` makes the mesh rigid: θb = -(Ra/Rb)·θa. ``damping`` [N·s/m] along the line of
    action. ``backlash`` [m] is the total clearance between the flanks along the line of action;
    the linear analyses ignore it, the time domain (``analysis/time``) uses it.
    """

    name: str
    a: str
    b: str
    radius_a: float
    radius_b: float
    stiffness: float | None
    damping: float = 0.0
    group: str = ""
    backlash: float = 0.0

    @property
    def rigid(self) -> bool:
        return self.stiffness is None


@dataclass(frozen=True)
class Weld:
    """Rigid link: θa = θb (a gear fixed to its shaft, a locked synchronizer)."""

    name: str
    a: str
    b: str
    group: str = ""


Coupling = Shaft | GearMesh | Weld


def is_rigid(coupling: Coupling) -> bool:
    """True for couplings that are kinematic constraints rather than springs."""
    return isinstance(coupling, Weld) or (isinstance(coupling, GearMesh) and coupling.rigid)


def ratio_b_over_a(coupling: Coupling) -> float:
    """Kinematic ratio θb/θa of a coupling taken as rigid (−Ra/Rb for a mesh, 1 otherwise)."""
    if isinstance(coupling, GearMesh):
        return -coupling.radius_a / coupling.radius_b
    return 1.0

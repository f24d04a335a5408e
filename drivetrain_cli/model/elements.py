"""Elements of a torsional network: inertias and the couplings between them.

Units are SI throughout: kg·m², N·m/rad, N/m, m, N·m·s/rad. Any coupling may end at
:data:`GROUND`, the fixed reference frame (θ = 0): a spring or damper to ground, a weld to ground
(a clamped end).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

GROUND = "ground"
"""Reserved DOF name of the fixed frame; no inertia may take it."""

MassModel = Literal["consistent", "lumped"]


@dataclass(frozen=True)
class Inertia:
    """A rigid disk.

    name : DOF name, e.g. ``"crank"``. label : long description for tables.
    inertia : polar mass moment of inertia [kg·m²].
    damping : absolute viscous damping to ground [N·m·s/rad] (bearing drag, windage): the torque
    −c·θ̇ on the disk, the term c of its own diagonal entry of C.
    """

    name: str
    inertia: float
    label: str = ""
    damping: float = 0.0


@dataclass(frozen=True)
class Shaft:
    """Torsional spring (and optional dashpot) between DOFs ``a`` and ``b``.

    stiffness [N·m/rad]; damping [N·m·s/rad]. Potential energy ½·k·(θa - θb)².
    curve : a staged spring's torque-angle curve
    (:class:`~drivetrain_cli.model.clutch.ClutchCurve`), or None; ``stiffness`` is then the
    tangent the linear analyses use.
    inertia : the shaft's own polar inertia ρ·J·L [kg·m²] (0: massless). Its kinetic energy is
    spread over the two ends by the consistent element mass matrix (ρJL/6)·[[2, 1], [1, 2]]
    (Friswell et al., Dynamics of Rotating Machines, 2010, §5.2, the linear shape functions of
    a torsional rod) or, with ``mass="lumped"``, by ½·ρJL at each end.
    """

    name: str
    a: str
    b: str
    stiffness: float
    damping: float = 0.0
    group: str = ""
    curve: object | None = field(default=None, compare=False, kw_only=True)
    inertia: float = field(default=0.0, kw_only=True)
    mass: MassModel = field(default="consistent", kw_only=True)

    def mass_matrix(self) -> tuple[float, float]:
        """(diagonal, off-diagonal) entries of the 2×2 element mass matrix [kg·m²]."""
        if self.mass == "lumped":
            return 0.5 * self.inertia, 0.0
        return self.inertia / 3.0, self.inertia / 6.0


def tyre_slip_damping(slip_stiffness: float, radius: float, speed: float) -> float:
    """Torsional damping of a rolling tyre [N·m·s/rad] from its longitudinal slip stiffness.

    The linearised longitudinal force is F_x = C_x·κ with the practical slip
    κ = (Ω·r − v)/v (Pacejka, Tire and Vehicle Dynamics, 3rd ed., 2012, §1.2 Eq 1.2 and the
    linear range of §7.2, F_x ≈ C_Fκ·κ). A change of wheel speed δΩ gives δF_x = C_x·r·δΩ/v, so
    the torque about the wheel centre is δT = −(C_x·r²/v)·δΩ: c = C_x·r²/v, with C_x [N per unit
    slip], r the rolling radius [m] and v the vehicle speed [m/s].
    """
    return slip_stiffness * radius**2 / speed


@dataclass(frozen=True)
class Tyre(Shaft):
    """A tyre between a wheel ``a`` and the vehicle ``b``: the carcass's torsional spring
    ``stiffness`` k [N·m/rad] in series with the slip damper c = C_x·r²/v [N·m·s/rad]
    (:attr:`slip_damping`, from ``slip_stiffness`` C_x [N], ``radius`` r [m], ``speed`` v [m/s]).

    The series form is the transient-slip (relaxation-length) model of Pacejka, Tire and Vehicle
    Dynamics, 3rd ed., 2012, §7.2: the contact patch is a massless point between the carcass
    (longitudinal stiffness C_Fx = k/r²) and the slip, the tyre's one internal state; the
    relaxation length is σ = C_x/C_Fx = C_x·r²/k [m] and the time constant c/k = σ/v [s]. The
    torque is k·(d·θ − w), where w (the patch's angle against the vehicle) obeys
    c·ẇ = k·(d·θ − w): the carcass spring at high frequency, a damper at low frequency.
    ``damping`` (a parallel dashpot) stays 0: no source gives the parallel form for slip.
    """

    slip_stiffness: float = 0.0
    radius: float = 0.0
    speed: float = 0.0

    @property
    def slip_damping(self) -> float:
        """c = C_x·r²/v [N·m·s/rad] of the series slip damper (:func:`tyre_slip_damping`)."""
        return tyre_slip_damping(self.slip_stiffness, self.radius, self.speed)


@dataclass(frozen=True)
class Damper:
    """A pure viscous damper between ``a`` and ``b`` (or ground): torque c·(θ̇a − θ̇b),
    damping c [N·m·s/rad]. It adds c·d·dᵀ to C and nothing to K."""

    name: str
    a: str
    b: str
    damping: float
    group: str = ""


def road_load_damping(f1: float, f2: float, speed: float, radius: float) -> float:
    """Road load linearised at the vehicle speed, referred to the wheels [N·m·s/rad].

    The coast-down road-load law F(v) = F0 + F1·v + F2·v² (SAE J2263, Road Load Measurement
    Using Onboard Anemometry and Coastdown Techniques, 2008, §3) has the slope
    dF/dv = F1 + 2·F2·v [N·s/m]; a wheel of radius r turns at Ω = v/r, so the torque −r·δF acts
    as a damper to ground c = (F1 + 2·F2·v)·r². f1 [N·s/m], f2 [N·s²/m²], speed [m/s], r [m].
    """
    return (f1 + 2.0 * f2 * speed) * radius**2


@dataclass(frozen=True)
class GearMesh:
    """Gear pair with radii ``radius_a``, ``radius_b`` [m] (base or pitch radii).

    Meshing external gears counter-rotate, so the mesh deflection is Ra·θa + Rb·θb and the
    stiffness terms are kg·[Ra², Ra·Rb; Ra·Rb, Rb²] (paper Eqs 13-19). ``stiffness`` is the linear
    mesh stiffness [N/m]; ``None`` makes the mesh rigid: θb = -(Ra/Rb)·θa. ``damping`` [N·s/m]
    along the line of action. ``backlash`` [m] is the total clearance between the flanks along the
    line of action; the linear analyses ignore it, the time domain (``analysis/time``) uses it.
    ``internal``: b is an internal (ring) gear, which turns the same way as a: the contact points
    move at Ra·θ̇a and Rb·θ̇b in the same sense, the deflection is Ra·θa − Rb·θb and the rigid
    mesh θb = +(Ra/Rb)·θa (Litvin & Fuentes, Gear Geometry and Applied Theory, 2004, §10.1).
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
    internal: bool = False

    @property
    def rigid(self) -> bool:
        return self.stiffness is None

    @property
    def sign_b(self) -> float:
        """The sign of θb in the mesh deflection: +1 external, −1 internal (co-rotating)."""
        return -1.0 if self.internal else 1.0


@dataclass(frozen=True)
class Weld:
    """Rigid link: θa = θb (a gear fixed to its shaft, a locked synchronizer)."""

    name: str
    a: str
    b: str
    group: str = ""


class _MultiNodeEnds:
    """``a`` and ``b`` of a coupling over ``nodes``: its first two nodes, for views that draw
    two-ended couplings."""

    nodes: tuple[str, ...]

    @property
    def a(self) -> str:
        return self.nodes[0]

    @property
    def b(self) -> str:
        return self.nodes[1]


@dataclass(frozen=True)
class Linkage(_MultiNodeEnds):
    """A general linear kinematic constraint Σ aᵢ·θᵢ = 0 over ``nodes`` (any number; an entry
    :data:`GROUND` is θ = 0): one mesh of a rigid planetary set or differential, whose contact
    points move with ``coefficients`` aᵢ [m] times the nodes' speeds (see
    :mod:`~drivetrain_cli.model.planetary`). ``a`` and ``b`` are the first two nodes, for views
    that draw two-ended couplings; ``nodes`` holds them all.
    """

    name: str
    nodes: tuple[str, ...]
    coefficients: tuple[float, ...]
    group: str = ""


@dataclass(frozen=True)
class LinearMesh(_MultiNodeEnds):
    """A flexible mesh whose deflection is Σ cᵢ·θᵢ [m] over ``nodes`` (three for a planet mesh:
    sun or ring, planet, carrier): strain energy ½·k·(Σ cᵢ·θᵢ)², ``stiffness`` k [N/m] and
    ``damping`` [N·s/m] along the line of action (Lin & Parker, J. Vib. Acoust. 121(3), 1999,
    Eq 1, the torsional part). ``a`` and ``b`` are
    the first two nodes, for views that draw two-ended couplings; ``nodes`` holds them all.
    ``backlash`` [m]: the total flank clearance along the line of action, as a
    :class:`GearMesh`'s (the linear analyses take the mesh in contact; the time domain uses it).
    """

    name: str
    nodes: tuple[str, ...]
    coefficients: tuple[float, ...]
    stiffness: float
    damping: float = 0.0
    group: str = ""
    backlash: float = 0.0


Coupling = Shaft | GearMesh | Weld | Damper | Linkage | LinearMesh


def is_rigid(coupling: Coupling) -> bool:
    """True for couplings that are kinematic constraints rather than springs or dampers."""
    return isinstance(coupling, Weld | Linkage) or (
        isinstance(coupling, GearMesh) and coupling.rigid
    )


def multi_node(coupling: Coupling) -> bool:
    """True for the couplings with more than two ends (planet meshes, differential meshes)."""
    return isinstance(coupling, Linkage | LinearMesh)


def ends_of(coupling: Coupling) -> tuple[str, ...]:
    """Every node a coupling joins (its two ends, or all nodes of a multi-node coupling)."""
    if isinstance(coupling, Linkage | LinearMesh):
        return coupling.nodes
    return (coupling.a, coupling.b)


def ratio_b_over_a(coupling: Coupling) -> float:
    """Kinematic ratio θb/θa of a coupling taken as rigid (∓Ra/Rb for an external/internal
    mesh, 1 otherwise)."""
    if isinstance(coupling, GearMesh):
        return -coupling.sign_b * coupling.radius_a / coupling.radius_b
    return 1.0

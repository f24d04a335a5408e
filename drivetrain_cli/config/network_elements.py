"""Config sections of the network elements beyond disks, massless shafts, meshes and welds.

Shafts from geometry and distributed shafts (:mod:`drivetrain_cli.model.shaft`), dampers, tyres
and the vehicle as an inertia m·r² with its road load (:mod:`drivetrain_cli.model.elements`).
Any coupling may end at ``ground``, the fixed frame. Each class converts itself to model
elements; :func:`~drivetrain_cli.config.build.general_network` calls them.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Discriminator, Field, Tag, model_validator

from ..errors import ConfigError
from ..model.elements import (
    GROUND,
    Damper,
    Inertia,
    Shaft,
    Tyre,
    road_load_damping,
)
from ..model.names import DOF_NAME
from ..model.shaft import distributed_shaft, polar_moment, shaft_stiffness
from .quantities import (
    Density,
    Force,
    InertiaOrZero,
    Length,
    LengthOrZero,
    LinearDamping,
    Mass,
    Pressure,
    QuadraticDamping,
    Strict,
    TorsionalDamping,
    TorsionalStiffness,
    VehicleSpeed,
)


class NetInertia(Strict):
    """A rigid disk of the network."""

    name: str = Field(pattern=DOF_NAME)
    inertia: InertiaOrZero = Field(
        description="polar inertia [kg·m²] (0: a node whose inertia comes from shaft elements only)"
    )
    label: str = ""
    damping: TorsionalDamping = Field(
        0.0,
        description="absolute viscous damping to ground [N·m·s/rad]: bearing and windage losses",
    )


class RoadLoad(Strict):
    """Coast-down road-load law F(v) = F0 + F1·v + F2·v² (SAE J2263), linearised at the
    vehicle speed: a damper to ground c = (F1 + 2·F2·v)·r² [N·m·s/rad]; F0 adds no damping."""

    f1: LinearDamping = Field(0.0, description="linear coefficient F1 of the road-load law [N·s/m]")
    f2: QuadraticDamping = Field(
        0.0, description="quadratic (aerodynamic) coefficient F2 [N·s²/m²]"
    )


class NetVehicle(Strict):
    """The vehicle as an inertia m·r² referred to the driven wheels [kg·m²]."""

    type: Literal["vehicle"]
    name: str = Field(pattern=DOF_NAME)
    mass: Mass = Field(description="vehicle mass m [kg]")
    wheel_radius: Length = Field(description="rolling radius r of the driven wheels [m]")
    label: str = "vehicle"
    damping: TorsionalDamping = Field(
        0.0, description="absolute viscous damping to ground [N·m·s/rad]"
    )
    road_load: RoadLoad | None = Field(
        None,
        description="linearised road load: a damper to ground c = (F1 + 2·F2·v)·r² "
        "(needs vehicle_speed)",
    )

    @property
    def inertia(self) -> float:
        """m·r² [kg·m²]: the vehicle's translational kinetic energy ½·m·(Ω·r)² at the wheels."""
        return self.mass * self.wheel_radius**2


def _node_kind(value: object) -> str:
    kind = value.get("type") if isinstance(value, dict) else getattr(value, "type", None)
    return "vehicle" if kind == "vehicle" else "disk"


NetNode = Annotated[
    Annotated[NetInertia, Tag("disk")] | Annotated[NetVehicle, Tag("vehicle")],
    Discriminator(_node_kind),
]


class NetShaft(Strict):
    """A torsional spring: a stiffness, or the geometry of a uniform tube (k = G·J/L); with a
    density and a number of elements, a distributed shaft whose own inertia ρ·J·L is spread
    over its internal nodes ``<name>.1 … <name>.(n−1)``."""

    type: Literal["shaft"]
    name: str | None = None
    between: tuple[str, str]
    stiffness: TorsionalStiffness | None = Field(
        None, description="torsional stiffness [N·m/rad], or give the geometry"
    )
    length: Length | None = Field(None, description="length L [m]")
    outer_diameter: Length | None = Field(
        None, description="outer diameter Do [m]; k = G·π(Do⁴ − Di⁴)/(32·L)"
    )
    inner_diameter: LengthOrZero = Field(0.0, description="inner diameter Di [m] (0: solid)")
    shear_modulus: Pressure | None = Field(None, description="shear modulus G [Pa], e.g. '80 GPa'")
    density: Density | None = Field(
        None, description="density ρ [kg/m³]: with elements, a distributed shaft of inertia ρ·J·L"
    )
    elements: Annotated[int, Field(ge=1, le=10_000)] | None = Field(
        None, description="number of elements n; internal nodes <name>.1 … <name>.(n-1)"
    )
    mass: Literal["consistent", "lumped"] = Field(
        "consistent", description="element mass matrix: consistent ρJL/6·[[2,1],[1,2]] or lumped"
    )
    damping: TorsionalDamping = Field(0.0, description="dashpot across the shaft [N·m·s/rad]")
    group: str | None = Field(None, description="name used to describe modes, e.g. 'clutch'")

    @model_validator(mode="after")
    def _one_form(self) -> NetShaft:
        geometry = {"length": self.length, "outer_diameter": self.outer_diameter}
        geometry["shear_modulus"] = self.shear_modulus
        given = [k for k, v in geometry.items() if v is not None]
        if self.stiffness is not None and given:
            raise ValueError(f"give a stiffness or the geometry, not both (also gave {given[0]})")
        if self.stiffness is None and len(given) < 3:
            missing = ", ".join(k for k, v in geometry.items() if v is None)
            raise ValueError(f"a shaft needs a stiffness, or its geometry: missing {missing}")
        if self.outer_diameter is not None and not self.inner_diameter < self.outer_diameter:
            raise ValueError("inner_diameter must be smaller than outer_diameter")
        if (self.density is None) != (self.elements is None):
            raise ValueError("a distributed shaft needs both 'density' and 'elements'")
        if self.density is not None and self.stiffness is not None:
            raise ValueError("a distributed shaft is given by its geometry, not a stiffness")
        return self

    def model(self, label: str, a: str, b: str) -> tuple[tuple[Inertia, ...], tuple[Shaft, ...]]:
        """Internal nodes and shaft elements (one massless shaft without a density)."""
        group = self.group or label
        if self.stiffness is not None:
            return (), (Shaft(label, a, b, self.stiffness, self.damping, group),)
        assert self.length and self.outer_diameter and self.shear_modulus
        do, di = self.outer_diameter, self.inner_diameter
        k = shaft_stiffness(self.length, do, di, self.shear_modulus)
        if self.density is None or self.elements is None:
            return (), (Shaft(label, a, b, k, self.damping, group),)
        own = self.density * polar_moment(self.outer_diameter, self.inner_diameter) * self.length
        return distributed_shaft(
            label,
            a,
            b,
            stiffness=k,
            inertia=own,
            elements=self.elements,
            mass=self.mass,
            damping=self.damping,
            group=group,
        )


class NetDamper(Strict):
    """A pure viscous damper [N·m·s/rad] between two DOFs or a DOF and ground."""

    type: Literal["damper"]
    name: str | None = None
    between: tuple[str, str]
    damping: TorsionalDamping = Field(
        description="viscous damping c [N·m·s/rad], torque c·(θ̇a − θ̇b)"
    )
    group: str | None = None


class NetTyre(Strict):
    """A tyre between a wheel and the vehicle: the carcass's torsional stiffness in series with
    the slip damping C_x·r²/v at the network's ``vehicle_speed`` (Pacejka 2012, §7.2)."""

    type: Literal["tyre"]
    name: str | None = None
    between: tuple[str, str]
    stiffness: TorsionalStiffness = Field(
        description="torsional stiffness of the tyre carcass [N·m/rad]"
    )
    slip_stiffness: Force = Field(
        description="longitudinal slip stiffness C_x [N per unit slip]; slip damping C_x·r²/v"
    )
    radius: Length = Field(description="rolling radius r [m]")
    group: str | None = None

    def model(self, label: str, a: str, b: str, speed: float) -> Tyre:
        """The carcass spring in series with the slip damper C_x·r²/v (:class:`Tyre`)."""
        return Tyre(
            label,
            a,
            b,
            self.stiffness,
            0.0,
            self.group or "tyres",
            slip_stiffness=self.slip_stiffness,
            radius=self.radius,
            speed=speed,
        )


class TemplateTyres(Strict):
    """Flexible tyres of the template (``transmission.vehicle.tyres``): each driven tyre's
    carcass stiffness and slip stiffness (in series); both tyres act side by side between the
    wheels ``t`` (``tire_inertia``) and the vehicle ``v``, replacing the weld of the rigid-tyre
    template."""

    stiffness: TorsionalStiffness = Field(description="torsional stiffness of one tyre [N·m/rad]")
    slip_stiffness: Force = Field(
        description="longitudinal slip stiffness C_x of one tyre [N per unit slip]"
    )
    radius: Length = Field(description="rolling radius r [m]")
    vehicle_speed: VehicleSpeed = Field(description="vehicle speed v [m/s], e.g. '50 km/h'")

    def model(self, a: str, b: str) -> Tyre:
        """Both driven tyres as one coupling: stiffness 2·k in series with the slip damping
        2·C_x·r²/v (two equal Maxwell elements in parallel are one with k and c doubled)."""
        return Tyre(
            "tyres",
            a,
            b,
            2.0 * self.stiffness,
            0.0,
            "tyres",
            slip_stiffness=2.0 * self.slip_stiffness,
            radius=self.radius,
            speed=self.vehicle_speed,
        )


def vehicle_model(node: NetVehicle, speed: float | None, where: str) -> tuple[Inertia, ...]:
    """The vehicle's inertia m·r² (its road load is a damper, :func:`road_load_coupling`)."""
    if node.road_load is not None and speed is None:
        raise ConfigError("a road load needs network.vehicle_speed", field=f"{where}.road_load")
    return (Inertia(node.name, node.inertia, node.label, node.damping),)


def road_load_coupling(node: NetVehicle, speed: float | None) -> Damper | None:
    """The linearised road load of ``node`` as a damper to ground, or None."""
    if node.road_load is None or speed is None:
        return None
    c = road_load_damping(node.road_load.f1, node.road_load.f2, speed, node.wheel_radius)
    return Damper(f"road load {node.name}", node.name, GROUND, c, "road load") if c else None

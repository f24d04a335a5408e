"""The ``sources:`` section: excitation sources, each at its own DOF with its own orders.

Each source has a ``name``, the ``dof`` it acts on, its ``kind`` (``engine``, ``motor``,
``cardan`` or ``torque``) and ``speed_of``, the DOF whose speed its orders count (default its
own DOF). The physics of each kind is :mod:`drivetrain_cli.analysis.sources`. An ``engine:``
section without ``sources:`` stands for one engine source of its harmonic table at the engine
role (:mod:`drivetrain_cli.studies.sources`).
"""

from __future__ import annotations

import itertools
import math
from typing import Annotated, Literal

from pydantic import AfterValidator, Field, model_validator

from .quantities import (
    Angle,
    GaugePressure,
    Length,
    MassOrZero,
    SignedAngle,
    SignedTorque,
    Speed,
    SpeedOrZero,
    Strict,
    Torque,
)

OrderValue = Annotated[float, Field(gt=0.0, le=1000.0, allow_inf_nan=False)]


class OrderTorque(Strict):
    """One order's 0-peak torque: a constant ``amplitude`` or a ``table`` of [rpm, torque]
    rows (held at the end values beyond it), and its ``phase`` (cos convention)."""

    order: OrderValue
    amplitude: Torque | None = Field(None, description="0-peak torque at every speed")
    table: list[tuple[Speed, Torque]] | None = Field(
        None, description="0-peak torque against rpm, as [rpm, torque] rows"
    )
    phase: SignedAngle = Field(0.0, description="phase φ of amplitude·cos(order·θ + φ)")

    @model_validator(mode="after")
    def _one_form(self) -> OrderTorque:
        if (self.amplitude is None) == (self.table is None):
            raise ValueError("give exactly one of 'amplitude' and 'table'")
        if self.table is not None and any(b[0] <= a[0] for a, b in itertools.pairwise(self.table)):
            raise ValueError("table rpm values must increase")
        return self


class _Source(Strict):
    name: str = Field(min_length=1, description="the source's name in tables and plots")
    dof: str = Field(description="the DOF the torque acts on")
    speed_of: str | None = Field(
        None, description="the DOF whose speed the orders count [default: dof]"
    )
    speed_range: tuple[Speed, Speed] | None = Field(
        None,
        description="[lo, hi] rpm of speed_of the source runs at: the default speed range of "
        "orders and campbell for a config without an engine: section",
    )

    @model_validator(mode="after")
    def _range(self) -> _Source:
        if self.speed_range is not None and not self.speed_range[0] < self.speed_range[1]:
            raise ValueError("speed_range must be [lo, hi] with lo < hi")
        return self


class EngineSpec(_Source):
    """A reciprocating engine: a crank model (crank_radius, rod_length, and a reciprocating
    mass and/or bore with a pressure trace) or a harmonic table."""

    kind: Literal["engine"]
    cylinders: Annotated[int, Field(ge=1, le=24)] = 4
    strokes: Literal[2, 4] = 4
    firing_order: list[int] | None = Field(None, description="cylinders 1..z as they fire")
    crank_angles: list[SignedAngle] | None = Field(
        None, description="each cylinder's TDC angle, '180 deg' [default: even firing]"
    )
    crank_radius: Length | None = None
    rod_length: Length | None = None
    reciprocating_mass: MassOrZero = Field(0.0, description="per cylinder [kg]")
    bore: Length | None = None
    pressure: list[tuple[SignedAngle, GaugePressure]] | None = Field(
        None, description="[angle from firing TDC, pressure above the crankcase] rows, a cycle"
    )
    pressure_csv: str | None = Field(
        None,
        description="the pressure trace as a CSV file (relative to the config): angle, pressure "
        "columns; a header 'angle [deg], pressure [kPa]' names their units (default deg, Pa)",
    )
    misfire: int | None = Field(None, description="the cylinder number that does not fire")
    harmonics: list[OrderTorque] = Field(default_factory=list)
    max_order: OrderValue = 12.0

    @model_validator(mode="after")
    def _consistent(self) -> EngineSpec:
        z = self.cylinders
        crank = self.crank_radius is not None or self.rod_length is not None
        if crank and self.harmonics:
            raise ValueError("give a crank model (crank_radius, rod_length) or harmonics, not both")
        if crank and (self.crank_radius is None or self.rod_length is None):
            raise ValueError("a crank model needs both crank_radius and rod_length")
        if crank and not self.crank_radius < self.rod_length:  # type: ignore[operator]
            raise ValueError("the rod must be longer than the crank radius")
        trace = self.pressure is not None or self.pressure_csv is not None
        if self.pressure is not None and self.pressure_csv is not None:
            raise ValueError("give the pressure trace once: pressure or pressure_csv")
        if not crank and (trace or self.reciprocating_mass or self.bore):
            raise ValueError("pressure, bore and reciprocating_mass need crank_radius, rod_length")
        if self.firing_order is not None and sorted(self.firing_order) != list(range(1, z + 1)):
            raise ValueError(f"firing_order must name each cylinder 1..{z} once")
        if self.crank_angles is not None and len(self.crank_angles) != z:
            raise ValueError(f"crank_angles needs {z} angles, one per cylinder")
        if trace != (self.bore is not None):
            raise ValueError("a gas torque needs both bore and a pressure trace")
        if self.pressure is not None:
            check_trace([a for a, _ in self.pressure], self.strokes)
        if self.misfire is not None and not 1 <= self.misfire <= z:
            raise ValueError(f"misfire must be a cylinder number 1..{z}")
        if self.misfire is not None and not trace:
            raise ValueError("misfire leaves out a cylinder's gas torque: give a pressure trace")
        return self


def check_trace(angles: list[float], strokes: int) -> None:
    """A pressure trace's angles [rad]: two or more, increasing, within one cycle."""
    cycle = 2.0 * math.pi * strokes / 2.0
    if len(angles) < 2 or any(b <= a for a, b in itertools.pairwise(angles)):
        raise ValueError("a pressure trace needs two or more rows of increasing angle")
    if angles[-1] - angles[0] >= cycle:
        raise ValueError(f"a pressure trace must span less than one cycle ({strokes}-stroke)")


class MotorTable(Strict):
    """0-peak torque [N·m] on a grid: ``amplitude[i][j]`` at ``rpm[i]`` and ``torque[j]``."""

    rpm: list[SpeedOrZero] = Field(min_length=1)
    torque: list[SignedTorque] = Field(min_length=1)
    amplitude: list[list[Torque]]

    @model_validator(mode="after")
    def _grid(self) -> MotorTable:
        for name, values in (("rpm", self.rpm), ("torque", self.torque)):
            if any(b <= a for a, b in itertools.pairwise(values)):
                raise ValueError(f"{name} values must increase")
        if len(self.amplitude) != len(self.rpm) or any(
            len(row) != len(self.torque) for row in self.amplitude
        ):
            raise ValueError(
                f"amplitude needs {len(self.rpm)} rows (one per rpm) of {len(self.torque)} "
                "values (one per torque)"
            )
        return self


class MotorOrderSpec(Strict):
    """A torque-ripple or cogging order: a constant ``amplitude`` or a ``table``."""

    order: OrderValue
    amplitude: Torque | None = None
    table: MotorTable | None = None
    phase: SignedAngle = 0.0

    @model_validator(mode="after")
    def _one_form(self) -> MotorOrderSpec:
        if (self.amplitude is None) == (self.table is None):
            raise ValueError("give exactly one of 'amplitude' and 'table'")
        return self


class MotorSpec(_Source):
    kind: Literal["motor"]
    mean_torque: SignedTorque = Field(0.0, description="the mean torque the tables are read at")
    orders: list[MotorOrderSpec] = Field(min_length=1)


class CardanSpec(_Source):
    """A Hooke joint bent by ``angle`` β; ``speed_of`` the driving shaft, ``dof`` the driven."""

    kind: Literal["cardan"]
    angle: Angle = Field(description="bend angle β, e.g. '10 deg'")
    mean_torque: SignedTorque = Field(0.0, description="the mean torque it transmits")
    max_order: OrderValue = 8.0

    @model_validator(mode="after")
    def _bend(self) -> CardanSpec:
        if not self.angle < math.pi / 2.0:
            raise ValueError("the bend angle must be below 90 deg")
        return self


class TorqueSpec(_Source):
    kind: Literal["torque"]
    harmonics: list[OrderTorque] = Field(min_length=1)


SourceSpec = Annotated[
    EngineSpec | MotorSpec | CardanSpec | TorqueSpec, Field(discriminator="kind")
]


def _unique(sources: list[SourceSpec]) -> list[SourceSpec]:
    names = [s.name for s in sources]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise ValueError(f"source names must be unique; given more than once: {', '.join(twice)}")
    return sources


Sources = Annotated[list[SourceSpec], Field(min_length=1), AfterValidator(_unique)]

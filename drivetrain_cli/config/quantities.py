"""Pydantic field types for physical quantities: one type per dimension, used by every section.

A value is a number or a string with a unit (``"18.30 mm"``, ``"500 Hz"``, ``"800 rpm"``). Bare
numbers are in SI, except engine speeds (rpm, the unit every engine map uses) and percentages.
Each type carries a :class:`Quantity` marker, so that the plausibility checks
(:mod:`drivetrain_cli.config.plausible`) know a field's dimension and whether it was written bare.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Annotated

from pydantic import AfterValidator, BaseModel, BeforeValidator, ConfigDict, Field, WithJsonSchema

from ..units import DIMENSIONS, UnitError, parse_quantity

RPM_PER_RAD_S = 60.0 / (2.0 * math.pi)  # 1 rad/s in rpm


class Strict(BaseModel):
    """Base of every schema class: unknown keys refused, values frozen and finite. Validators
    are built on first use, as one schema from the top (DrivetrainConfig), not class by class at
    import (a third less start-up)."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False, defer_build=True)


@dataclass(frozen=True)
class Quantity:
    """Marker in a field's metadata: its dimension (a key of ``DIMENSIONS``) and stored unit."""

    dimension: str
    unit: str


def _schema(description: str) -> dict:
    return {
        "anyOf": [
            {"type": "number"},
            {"type": "string", "pattern": r"^\s*[-+0-9.eE]+.*$"},
        ],
        "description": description,
    }


def _bounds(value: float, unit: str, positive: bool | None) -> float:
    """``value`` if finite and > 0 (``positive``), >= 0 (not ``positive``) or of either sign
    (``positive`` None), else a ValueError that says which."""
    if not math.isfinite(value):
        raise ValueError(f"must be a finite number in {unit}, got {value}")
    if positive is None:
        return value
    if positive and value <= 0.0:
        raise ValueError(f"must be > 0 {unit}, got {value:g}")
    if not positive and value < 0.0:
        raise ValueError(f"must be >= 0 {unit}, got {value:g}")
    return value


def _quantity(dimension: str, *, positive: bool | None) -> object:
    si = DIMENSIONS[dimension][1]

    def before(value: object) -> float:
        try:
            return parse_quantity(value, dimension)
        except UnitError as exc:
            raise ValueError(str(exc)) from None

    return Annotated[
        float,
        BeforeValidator(before),
        AfterValidator(lambda v: _bounds(v, si, positive)),
        WithJsonSchema(_schema(f"{dimension.replace('_', ' ')} in {si}, or a string with a unit")),
        Quantity(dimension, si),
    ]


def _speed(value: object) -> float:
    """rpm from a number (rpm) or a string with an angular-speed unit (``'800 rpm'``, rad/s,
    or ``'800 1/min'`` as engine maps write it)."""
    if isinstance(value, str):
        value = re.sub(r"(?<=[0-9.])\s*(?:rpm|1/min)\s*$", "", value)  # as written, no round trip
    if isinstance(value, str) and re.fullmatch(r"\s*[-+0-9.eE]+\s*", value) is None:
        try:
            return parse_quantity(value, "angular_speed") * RPM_PER_RAD_S
        except UnitError as exc:
            raise ValueError(str(exc).replace("rad/s", "rpm")) from None
    try:
        return parse_quantity(value, "angular_speed")  # a bare number: already rpm
    except UnitError as exc:
        raise ValueError(str(exc).replace("rad/s", "rpm")) from None


def _percent(value: object) -> float:
    """A percentage from a number or a string such as ``"10 %"``."""
    if isinstance(value, str):
        match = re.fullmatch(r"\s*([-+0-9.eE]+)\s*%?\s*", value)
        if not match:
            raise ValueError(f"expected a percentage, e.g. '10 %', got {value!r}")
        value = match.group(1)
    if isinstance(value, bool) or not isinstance(value, int | float | str):
        raise ValueError(f"expected a number in %, got {value!r}")
    try:
        return float(value)
    except (ValueError, OverflowError):
        raise ValueError(f"expected a number in %, got {value!r}") from None


InertiaQ = _quantity("inertia", positive=True)
InertiaOrZero = _quantity("inertia", positive=False)
Length = _quantity("length", positive=True)
TorsionalStiffness = _quantity("torsional_stiffness", positive=True)
LinearStiffness = _quantity("linear_stiffness", positive=True)
TorsionalDamping = _quantity("torsional_damping", positive=False)
LinearDamping = _quantity("linear_damping", positive=False)
Torque = _quantity("torque", positive=False)
SignedTorque = _quantity("torque", positive=None)
"""A torque of either sign [N·m]: a mean torque is negative on the coast side (engine braking,
regeneration), where it winds a staged spring the other way."""
Angle = _quantity("angle", positive=True)
Frequency = _quantity("frequency", positive=True)
Force = _quantity("force", positive=True)
Mass = _quantity("mass", positive=True)
MassOrZero = _quantity("mass", positive=False)
Pressure = _quantity("pressure", positive=True)
GaugePressure = _quantity("pressure", positive=None)
Density = _quantity("density", positive=True)
VehicleSpeed = _quantity("speed", positive=True)
QuadraticDamping = _quantity("quadratic_damping", positive=False)
LengthOrZero = _quantity("length", positive=False)
SignedAngle = _quantity("angle", positive=None)
AngleOrZero = _quantity("angle", positive=False)
AngularFrequency = _quantity("angular_speed", positive=True)


def _rpm(positive: bool, description: str) -> object:
    """A speed in rpm (:func:`_speed`), > 0 when ``positive``, else >= 0."""
    return Annotated[
        float,
        BeforeValidator(_speed),
        AfterValidator(lambda v: _bounds(v, "rpm", positive)),
        WithJsonSchema(_schema(description)),
        Quantity("angular_speed", "rpm"),
    ]


Speed = _rpm(True, "engine speed in rpm, or a string with a unit ('800 rpm')")
SpeedOrZero = _rpm(False, "speed in rpm (>= 0), or a string with a unit ('0 rpm')")
Percent = Annotated[
    float,
    BeforeValidator(_percent),
    AfterValidator(lambda v: _bounds(v, "%", True)),
    WithJsonSchema(_schema("percent, e.g. 10 or '10 %'")),
]
Fraction = Annotated[float, Field(gt=0.0, le=1.0, allow_inf_nan=False)]
Ratio = Annotated[float, Field(ge=0.0, lt=1.0, allow_inf_nan=False)]

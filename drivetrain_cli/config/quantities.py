"""Pydantic field types for physical quantities: a number in SI, or a string with a unit."""

from __future__ import annotations

import math
from typing import Annotated

from pydantic import AfterValidator, BeforeValidator, Field, WithJsonSchema

from ..units import DIMENSIONS, UnitError, parse_quantity


def _quantity(dimension: str, *, positive: bool) -> object:
    si = DIMENSIONS[dimension][1]

    def before(value: object) -> float:
        try:
            return parse_quantity(value, dimension)
        except UnitError as exc:
            raise ValueError(str(exc)) from None

    def after(value: float) -> float:
        if not math.isfinite(value):
            raise ValueError(f"must be a finite number in {si}, got {value}")
        if positive and value <= 0.0:
            raise ValueError(f"must be > 0 {si}, got {value:g}")
        if not positive and value < 0.0:
            raise ValueError(f"must be >= 0 {si}, got {value:g}")
        return value

    schema = {
        "anyOf": [
            {"type": "number"},
            {"type": "string", "pattern": r"^\s*[-+0-9.eE]+\s*\S.*$"},
        ],
        "description": f"{dimension.replace('_', ' ')} in {si}, or a string with a unit",
    }
    return Annotated[float, BeforeValidator(before), AfterValidator(after), WithJsonSchema(schema)]


InertiaQ = _quantity("inertia", positive=True)
InertiaOrZero = _quantity("inertia", positive=False)
Length = _quantity("length", positive=True)
TorsionalStiffness = _quantity("torsional_stiffness", positive=True)
LinearStiffness = _quantity("linear_stiffness", positive=True)
TorsionalDamping = _quantity("torsional_damping", positive=False)
LinearDamping = _quantity("linear_damping", positive=False)
Torque = _quantity("torque", positive=False)
Angle = _quantity("angle", positive=True)
Fraction = Annotated[float, Field(gt=0.0, le=1.0, allow_inf_nan=False)]
Ratio = Annotated[float, Field(ge=0.0, lt=1.0, allow_inf_nan=False)]
Rpm = Annotated[float, Field(gt=0.0, allow_inf_nan=False)]
Hz = Annotated[float, Field(gt=0.0, allow_inf_nan=False)]

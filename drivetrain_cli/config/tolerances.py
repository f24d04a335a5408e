"""The ``tolerances:`` section: a distribution per numeric model field, for Monte Carlo studies.

::

    tolerances:
      - path: transmission.clutch.stiffness   # a numeric field, as `drivetrain sweep --set` takes
        normal: 10 %                          # standard deviation σ, in % of the nominal value
      - path: transmission.flywheel.inertia
        uniform: 0.002 kg*m^2                 # half-width ±, in the field's units

Exactly one of ``normal`` (σ) and ``uniform`` (±) per entry; a percentage is of the nominal value,
anything else is read with the units of the field the path names (checked when the study runs).
"""

from __future__ import annotations

from typing import Annotated

from pydantic import Field, WithJsonSchema, model_validator

from .quantities import Strict

Spread = Annotated[
    float | str,
    WithJsonSchema(
        {
            "anyOf": [{"type": "number"}, {"type": "string"}],
            "description": "'<number> %' of the nominal value, or a value in the field's units",
        }
    ),
]


class Tolerance(Strict):
    path: str = Field(description="numeric model field, e.g. transmission.clutch.stiffness")
    normal: Spread | None = Field(None, description="standard deviation σ")
    uniform: Spread | None = Field(None, description="half-width ± of a uniform distribution")

    @model_validator(mode="after")
    def _one_distribution(self) -> Tolerance:
        if (self.normal is None) == (self.uniform is None):
            raise ValueError("give exactly one of 'normal' (σ) and 'uniform' (±)")
        return self

    @property
    def distribution(self) -> str:
        return "normal" if self.normal is not None else "uniform"

    @property
    def spread(self) -> float | str:
        value = self.normal if self.normal is not None else self.uniform
        assert value is not None
        return value

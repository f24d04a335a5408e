"""The ``nlfrf:`` section: the harmonic balance's sweep, harmonics and forcing (issue 22).

A frequency sweep applies ``amplitude`` (0-peak) at ``excite`` at the base frequency over
``omega``; an rpm sweep applies the engine's orders over ``rpm``. ``mean_torque`` is the
constant torque at ``excite`` in a frequency sweep (an rpm sweep takes the simulate scenario's).
"""

from __future__ import annotations

from typing import Annotated

from pydantic import Field, model_validator

from .quantities import AngularFrequency, SignedTorque, Speed, Strict, Torque


class Nlfrf(Strict):
    """Harmonic-balance settings; every field has a CLI option that overrides it."""

    harmonics: Annotated[int, Field(ge=1, le=60)] = Field(
        10, description="harmonics H of the base frequency (mean included as the 0th)"
    )
    excite: str | None = Field(None, description="DOF of the harmonic torque (default: engine)")
    amplitude: Torque | None = Field(None, description="0-peak harmonic torque (frequency sweep)")
    mean_torque: SignedTorque = Field(0.0, description="constant torque at excite [N·m]")
    omega: tuple[AngularFrequency, AngularFrequency] | None = Field(  # type: ignore[valid-type]
        None, description="frequency sweep [from, to], e.g. ['0.4 rad/s', '1.4 rad/s']"
    )
    rpm: tuple[Speed, Speed] | None = Field(None, description="rpm sweep [from, to]")

    @model_validator(mode="after")
    def _ranges(self) -> Nlfrf:
        for name in ("omega", "rpm"):
            span = getattr(self, name)
            if span is not None and not span[0] < span[1]:
                raise ValueError(f"{name} needs [from, to] with from < to, got {list(span)}")
        return self

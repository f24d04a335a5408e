"""The ``rattle:`` section: which DOFs the rattle criteria compare, and loose-wheel drag torques.

The engine itself (cylinders, strokes, speeds, torque harmonics) is the ``engine:`` section of
:mod:`drivetrain_cli.config.schema`.
"""

from __future__ import annotations

from pydantic import Field, field_validator

from .quantities import Strict, Torque


class Rattle(Strict):
    """Rattle criteria (paper Sec. 3.1, and the drag-torque threshold of loose wheels)."""

    engine: str | None = Field(
        None, description="engine-side DOF [default: the engine role; the primary mass with DMF]"
    )
    gearbox: str | None = Field(None, description="gearbox-side DOF [default: the gearbox role]")
    drag_torques: dict[str, Torque] = Field(
        default_factory=dict, description="loose-wheel DOF -> drag torque, e.g. {o5: 0.3 N*m}"
    )

    @field_validator("drag_torques")
    @classmethod
    def _positive(cls, value: dict[str, float]) -> dict[str, float]:
        for gear, torque in value.items():
            if not torque > 0.0:
                raise ValueError(f"drag torque of {gear!r} must be > 0 N*m, got {torque:g}")
        return value

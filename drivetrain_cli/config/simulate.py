"""The ``simulate:`` section: time-domain scenarios, integrator and the nonlinear-law settings.

Durations are in seconds (plain numbers). The loose wheels' constant drag torques come from
``rattle.drag_torques``; their viscous parts are given here.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from .quantities import Length, Speed, Torque, TorsionalDamping

Backlash = Annotated[
    Length | None,
    Field(description="total flank clearance along the line of action (time domain only)"),
]
Seconds = Annotated[float, Field(gt=0.0, le=3600.0, allow_inf_nan=False)]


class Scenario(BaseModel):
    """One excitation from the ``engine:`` section.

    steady: constant speed ``rpm`` (default: the first operating speed), mean torque plus the
    engine's order harmonics. idle: the engine's idle speed, a low mean torque and the drag
    torques multiplied by ``drag_factor`` (a cold gearbox).
    """

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    kind: Literal["steady", "idle"] = "steady"
    rpm: Speed | None = Field(None, description="crank speed (steady; default operating_rpm[0])")
    mean_torque: Torque = Field(0.0, description="mean engine torque at the engine DOF")
    drag_factor: Annotated[float, Field(gt=0.0, le=100.0)] = Field(
        1.0, description="multiplies every drag torque (idle: cold oil, e.g. 3)"
    )
    harmonic_scale: Annotated[float, Field(ge=0.0, le=10.0)] = Field(
        1.0, description="multiplies every engine-order harmonic (part load, idle)"
    )

    @model_validator(mode="after")
    def _idle_speed(self) -> Scenario:
        if self.kind == "idle" and self.rpm is not None:
            raise ValueError("an idle scenario runs at engine.idle_rpm; leave 'rpm' out")
        return self


class Simulate(BaseModel):
    """Time-domain simulation settings (``drivetrain simulate``)."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    scenarios: dict[str, Scenario] = Field(
        default_factory=dict, description="named scenarios; the first is the default"
    )
    duration: Seconds = Field(0.5, description="simulated time [s], settling included")
    settle: Annotated[float, Field(ge=0.0, allow_inf_nan=False)] = Field(
        0.2, description="start discarded by the metrics [s]"
    )
    method: Literal["auto", "DP54-numba", "RK45", "DOP853", "Radau", "LSODA"] = Field(
        "auto", description="integrator; auto: DP54-numba if numba is installed, else RK45"
    )
    rtol: Annotated[float, Field(ge=1e-12, le=1e-2)] = 1e-6
    contact_damping: Annotated[float, Field(ge=0.0, lt=1.0)] = Field(
        0.05, description="damping ratio of a backlash mesh in contact without its own damping"
    )
    slip_speed: Annotated[float, Field(gt=0.0, le=100.0)] = Field(
        0.5, description="regularisation speed of drag and dry friction [rad/s]"
    )
    drag_viscous: dict[str, TorsionalDamping] = Field(
        default_factory=dict, description="loose wheel -> viscous drag c_v [N*m*s/rad]"
    )
    clutch_friction: list[Torque] | None = Field(
        None, description="half hysteresis height per clutch stage [N*m] (dry friction)"
    )
    clutch_preload: Torque = Field(0.0, description="clutch spring preload [N*m]")

    @model_validator(mode="after")
    def _settle_inside(self) -> Simulate:
        if self.settle >= self.duration:
            raise ValueError("settle must be shorter than duration")
        return self

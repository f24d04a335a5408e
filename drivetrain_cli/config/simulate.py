"""The ``simulate:`` section: time-domain scenarios, integrator and the nonlinear-law settings.

Durations are in seconds (plain numbers). The loose wheels' constant drag torques come from
``rattle.drag_torques``; their viscous parts are given here.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from .quantities import Length, SignedTorque, Speed, Strict, Torque, TorsionalDamping

Backlash = Annotated[
    Length | None,
    Field(description="total flank clearance along the line of action (time domain only)"),
]
Seconds = Annotated[float, Field(gt=0.0, le=3600.0, allow_inf_nan=False)]


class Scenario(Strict):
    """One excitation from the ``engine:`` section.

    steady: constant speed ``rpm`` (default: the first operating speed), mean torque plus the
    engine's order harmonics. idle: the engine's idle operating point (``engine.idle``: idle
    speed, mean torque and harmonic scale, which ``orders`` reads too) and the drag torques
    multiplied by ``drag_factor`` (a cold gearbox). runup: one run through
    ``rpm_range`` [from, to] (a run-down if it falls) at ``ramp`` rpm/s, the harmonics following
    the engine's torque table, metrics per speed bin. tip: steady at ``rpm``, the mean torque
    stepped by ``step_torque`` at ``t_on`` over ``rise`` s (tip-in; negative: tip-out) and
    back at ``t_off`` over ``fall`` s.
    """

    kind: Literal["steady", "idle", "runup", "tip"] = "steady"
    rpm: Speed | None = Field(None, description="crank speed (steady; default operating_rpm[0])")
    mean_torque: SignedTorque = Field(
        0.0,
        description="mean engine torque at the engine DOF [N·m]; negative on the coast side "
        "(engine braking, regeneration); a motor source's own mean acts at its DOF besides",
    )
    drag_factor: Annotated[float, Field(gt=0.0, le=100.0)] = Field(
        1.0, description="multiplies every drag torque (idle: cold oil, e.g. 3)"
    )
    harmonic_scale: Annotated[float, Field(ge=0.0, le=10.0)] = Field(
        1.0, description="multiplies every engine-order harmonic (part load; idle: engine.idle's)"
    )

    rpm_range: tuple[Speed, Speed] | None = Field(
        None, description="runup: [from, to] speeds; a run-down if to < from"
    )
    ramp: Annotated[float, Field(gt=0.0, le=1.0e4)] = Field(
        500.0, description="runup: speed change per second [rpm/s]"
    )
    bins: Annotated[int, Field(ge=2, le=200)] = Field(12, description="runup: speed bins")
    step_torque: SignedTorque = Field(0.0, description="tip: the step of the mean engine torque")
    t_on: Annotated[float, Field(ge=0.0, le=3600.0)] = Field(0.25, description="tip: start [s]")
    rise: Annotated[float, Field(ge=0.0, le=60.0)] = Field(0.02, description="tip: ramp [s]")
    t_off: Annotated[float, Field(gt=0.0, le=3600.0)] | None = Field(
        None, description="tip: when the step is taken back [s] (never if absent)"
    )
    fall: Annotated[float, Field(ge=0.0, le=60.0)] = Field(0.02, description="tip: ramp [s]")

    @model_validator(mode="after")
    def _idle_speed(self) -> Scenario:
        if self.kind == "idle" and self.rpm is not None:
            raise ValueError("an idle scenario runs at engine.idle_rpm; leave 'rpm' out")
        given = [
            name
            for name, default in (("mean_torque", 0.0), ("harmonic_scale", 1.0))
            if getattr(self, name) != default  # a default written out (a dumped config) is none
        ]
        if self.kind == "idle" and given:
            raise ValueError(
                "an idle scenario runs at the engine's idle operating point: give "
                f"{' and '.join(given)} in engine.idle (where orders reads them too), not in "
                "the scenario"
            )
        if self.kind == "runup":
            if self.rpm is not None:
                raise ValueError("a runup scenario gives 'rpm_range', not 'rpm'")
            if self.rpm_range is not None and self.rpm_range[0] == self.rpm_range[1]:
                raise ValueError("rpm_range needs two different speeds")
        elif self.rpm_range is not None:
            raise ValueError("'rpm_range' belongs to a runup scenario")
        if self.kind == "tip":
            if self.step_torque == 0.0:
                raise ValueError("a tip scenario needs a step_torque other than 0")
            if self.t_off is not None and self.t_off < self.t_on + self.rise:
                raise ValueError("t_off must come after t_on + rise")
        return self


class Simulate(Strict):
    """Time-domain simulation settings (``drivetrain simulate``)."""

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
    contact_law: Literal["penalty", "restitution"] = Field(
        "penalty",
        description="backlash impacts: penalty (mesh stiffness and damper, compiled) or "
        "restitution (event-driven, coefficient of restitution and capture speed)",
    )
    restitution: Annotated[float, Field(ge=0.0, le=1.0)] = Field(
        0.6, description="restitution law: coefficient of restitution e [-]"
    )
    capture_speed: Annotated[float, Field(gt=0.0, le=10.0)] = Field(
        0.01, description="restitution law: below this approach speed the wheel sticks [m/s]"
    )
    contact_restitution: Annotated[float, Field(gt=0.0, le=1.0)] | None = Field(
        None,
        description="penalty law: set each backlash mesh's contact damper by its coefficient "
        "of restitution e [-] instead of contact_damping (e = 0.86 is contact_damping 0.05)",
    )
    impact_threshold: Annotated[float, Field(gt=0.0, le=10.0)] = Field(
        0.01,
        description="rattle severity: entries slower than this [m/s] are bounces of a wheel "
        "settling on its flank, counted apart from the impacts; the default is the restitution "
        "law's capture speed, below which that law makes the wheel stick, so that both contact "
        "laws count the same impacts",
    )

    standard_error: Annotated[float, Field(gt=0.0, le=1.0)] = Field(
        0.05,
        description="rattle severity: the relative batch-means standard error [-] the impact, "
        "energy and impulse rates should reach; the default 5 %: a chaotic run's rates scatter "
        "±8 % between 0.3 s windows (issue 23), and 5 % puts a rate's 95 % interval (2.26 SE "
        "with 10 batches) at ±11 %, so that a 25 % change of a design stands out",
    )
    max_duration: Seconds | None = Field(
        None,
        description="simulated time [s] up to which a steady run is integrated on until "
        "standard_error is met; absent, the window stays at duration (growth costs run time, "
        "so it is asked for) and the result says whether the level was met",
    )

    @model_validator(mode="after")
    def _settle_inside(self) -> Simulate:
        if self.settle >= self.duration:
            raise ValueError("settle must be shorter than duration")
        if self.max_duration is not None and self.max_duration < self.duration:
            raise ValueError("max_duration must be at least duration")
        if self.contact_restitution is not None and "contact_damping" in self.model_fields_set:
            raise ValueError(
                "give the contact damper either as contact_damping or as contact_restitution"
            )
        return self

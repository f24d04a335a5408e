"""Network elements beyond springs and meshes: staged hysteretic springs, gears, absorbers.

* ``type: staged`` coupling: the multi-stage torque-angle curve of the template's clutch
  (:class:`~drivetrain_cli.model.clutch.ClutchCurve`, paper Sec. 3.4, Fig 9) with a preload and a
  friction torque per stage, between any two DOFs. The linear analyses use its tangent stiffness
  at ``operating_torque`` (:meth:`ClutchCurve.tangent_at`), and the network's notes say so.
* ``gears:``: each gear names the couplings that exist only while it is engaged (synchronizer
  welds, the meshes of a shifted layshaft); ``engaged:`` picks one, ``N`` none (neutral).
* ``absorbers:``: a tuned torsional vibration absorber (an inertia on a spring and a damper, Den
  Hartog, Mechanical Vibrations, 4th ed. 1956, ch. 3, the dynamic vibration absorber), and a
  centrifugal pendulum absorber tuned to an engine order
  (:class:`~drivetrain_cli.analysis.absorbers.PendulumAbsorber`).
"""

from __future__ import annotations

import itertools
from typing import Annotated, Literal

import numpy as np
from pydantic import Field, field_validator, model_validator

from ..model.absorbers import PendulumAbsorber
from ..model.clutch import ClutchCurve
from .quantities import (
    Angle,
    InertiaQ,
    Length,
    SignedTorque,
    Strict,
    Torque,
    TorsionalDamping,
    TorsionalStiffness,
)

NEUTRAL_GEARS = {"N", "n", "neutral"}


class StagedStage(Strict):
    """One stage of a staged spring, symmetric about δ = 0."""

    label: str = Field(description="stage name, e.g. '1'")
    stiffness: TorsionalStiffness = Field(description="stage stiffness k_j [N·m/rad]")
    end_angle: Angle | None = Field(
        None, description="relative angle [rad or deg] where this stage ends (None: the last)"
    )
    friction: Torque = Field(
        0.0, description="friction torque H_j [N·m], half the hysteresis height in this stage"
    )


def check_stages(stages: list[StagedStage]) -> list[StagedStage]:
    """Every stage but the last ends at an angle, the angles increase, labels are unique."""
    ends = [s.end_angle for s in stages]
    if any(e is None for e in ends[:-1]):
        raise ValueError("every stage but the last needs an end_angle")
    inner = [e for e in ends[:-1] if e is not None]
    if any(b <= a for a, b in itertools.pairwise(inner)):
        raise ValueError("stage end angles must increase")
    if inner and ends[-1] is not None and ends[-1] <= inner[-1]:
        raise ValueError("stage end angles must increase")
    labels = [s.label for s in stages]
    if len(set(labels)) != len(labels):
        raise ValueError("stage labels must be unique")
    if any(s.friction < 0.0 for s in stages):
        raise ValueError("stage friction torques must be >= 0 N·m")
    return stages


def stage_curve(stages: list[StagedStage], preload: float = 0.0) -> ClutchCurve:
    """The stages as the one curve object every clutch analysis uses."""
    return ClutchCurve(
        np.array([s.stiffness for s in stages]),
        np.array([s.end_angle for s in stages[:-1]]),
        tuple(s.label for s in stages),
        preload,
        np.array([s.friction for s in stages]),
    )


class NetStaged(Strict):
    """A staged, hysteretic spring between two DOFs (a clutch damper, a DMF arc spring)."""

    type: Literal["staged"]
    name: str | None = None
    between: tuple[str, str]
    stages: list[StagedStage] = Field(min_length=1, description="softest (innermost) stage first")
    preload: Torque = Field(0.0, description="preload P [N·m]: torque to start compressing")
    operating_torque: SignedTorque = Field(
        0.0,
        description="mean torque [N·m] through the spring, negative on the coast side "
        "(regeneration, engine braking); the linear analyses use the tangent stiffness there",
    )
    damping: TorsionalDamping = 0.0
    group: str | None = Field(None, description="name used to describe modes, e.g. 'clutch'")

    @field_validator("stages")
    @classmethod
    def _stages(cls, stages: list[StagedStage]) -> list[StagedStage]:
        return check_stages(stages)

    @model_validator(mode="after")
    def _preload(self) -> NetStaged:
        if self.preload < 0.0:
            raise ValueError("the preload must be >= 0 N·m")
        return self

    @property
    def curve(self) -> ClutchCurve:
        return stage_curve(self.stages, self.preload)


def staged_note(name: str, curve: ClutchCurve, torque: float) -> str:
    """The line that says which stiffness the linear analyses took for a staged spring."""
    dm = curve.operating_angle(torque)
    stage = curve.labels[int(curve.stage(dm))]
    held = " (inside the preload: first stage)" if abs(torque) <= curve.preload else ""
    held += " (coast side: the curve is wound the other way)" if torque < 0.0 else ""
    return (
        f"staged spring {name!r}: linear analyses use its tangent {curve.tangent_at(torque):g} "
        f"N·m/rad (stage {stage}) at the operating mean torque {torque:g} N·m{held}; preload "
        "and friction hysteresis act in the time domain only"
    )


class NetGear(Strict):
    """A gear of a network: the couplings that exist only while it is engaged."""

    couplings: list[str] = Field(
        min_length=1, description="coupling names (welds or meshes) present only in this gear"
    )
    label: str = ""


class TunedAbsorber(Strict):
    """Tuned torsional vibration absorber: inertia J_a on a spring k_a and damper c_a to the host
    (Den Hartog 1956, ch. 3). Tuned to f_a = √(k_a/J_a)/(2π) [Hz]; undamped, the host does not
    move at f_a whatever excites it."""

    type: Literal["tuned"]
    name: str = Field(pattern=r"^[A-Za-z_][A-Za-z0-9_.-]*$", description="the absorber's DOF")
    host: str = Field(description="DOF the absorber is attached to")
    inertia: InertiaQ = Field(description="absorber inertia J_a [kg·m²]")
    stiffness: TorsionalStiffness = Field(description="absorber spring k_a [N·m/rad]")
    damping: TorsionalDamping = Field(0.0, description="absorber damper c_a [N·m·s/rad]")


class PendulumSpec(Strict):
    """Centrifugal pendulum absorber: pendulums of total mass m [kg] on pivots at radius r [m]
    from the axis, of length l [m]; tuned order n_t = √(r/l). Give ``length`` or
    ``tuned_order`` (then l = r/n_t²)."""

    type: Literal["pendulum"]
    name: str = Field(pattern=r"^[A-Za-z_][A-Za-z0-9_.-]*$")
    host: str = Field(description="DOF whose inertia the pendulums modify, order by order")
    mass: Annotated[float, Field(gt=0.0, allow_inf_nan=False)] = Field(
        description="total pendulum mass m [kg]"
    )
    pivot_radius: Length = Field(description="pivot radius r from the axis [m]")
    length: Length | None = Field(None, description="pendulum length l [m], pivot to centre")
    tuned_order: Annotated[float, Field(gt=0.0, allow_inf_nan=False)] | None = Field(
        None, description="tuned engine order n_t = √(r/l) [-]"
    )

    @model_validator(mode="after")
    def _one_tuning(self) -> PendulumSpec:
        if (self.length is None) == (self.tuned_order is None):
            raise ValueError("give exactly one of 'length' and 'tuned_order'")
        return self

    @property
    def pendulum_length(self) -> float:
        if self.length is not None:
            return self.length
        assert self.tuned_order is not None
        return self.pivot_radius / self.tuned_order**2


Absorber = Annotated[TunedAbsorber | PendulumSpec, Field(discriminator="type")]


def pendulum_absorbers(network: object) -> tuple[PendulumAbsorber, ...]:
    """The pendulum absorbers of a ``network:`` section (none for a template or no section)."""
    specs = getattr(network, "absorbers", None) or []
    return tuple(
        PendulumAbsorber(a.name, a.host, a.mass, a.pivot_radius, a.pendulum_length)
        for a in specs
        if a.type == "pendulum"
    )

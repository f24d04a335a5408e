"""Operating points per speed: each staged spring's tangent and each tyre's slip damping at the
mean torque and vehicle speed of every engine speed.

A mean torque T_m(N) [N·m] at the excitation DOF against engine speed N [rpm] loads each staged
spring with the quasi-static torque t_c·T_m, where t_c is the torque the spring carries per unit
torque at the excitation when the free driveline accelerates as a rigid body (inertia relief:
θ = Φ_e·Ω_e⁻²·Φ_eᵀ·b over the elastic modes, Géradin & Rixen, Mechanical Vibrations, 2015, §2.7;
on a grounded model the plain static deflection). The spring's tangent is the slope of the stage
holding that torque (:meth:`~drivetrain_cli.model.clutch.ClutchCurve.tangent_at`). A tyre's slip
damping is C_x·r²/v at the vehicle speed v = Ω_wheel·r that the engine speed and the engaged
gear give (Ω_wheel from the rigid-body speed ratio of the wheel to the engine).

:class:`OperatingProblem` is an :class:`~.orders.OrderProblem` whose receptance at each speed is
that of the model at that speed's operating point: one modal solution per combination of loaded
stages, and the damped modes at each speed when tyres are in series.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace

import numpy as np

from ..errors import ModelError
from ..model.elements import tyre_slip_damping
from .modal import ModalResult
from .orders import CampbellDiagram, OrderProblem, critical_speeds


@dataclass(frozen=True)
class StagedSite:
    """A staged spring as the map loads it: ``name``, its ``curve``
    (:class:`~drivetrain_cli.model.clutch.ClutchCurve`) and ``ratio`` t_c [N·m per N·m]."""

    name: str
    curve: object
    ratio: float

    def stage(self, mean_torque: np.ndarray) -> np.ndarray:
        """(r,) index of the stage that holds the torque t_c·T_m [N·m] at each speed."""
        curve = self.curve
        angles = np.array([abs(curve.operating_angle(t)) for t in self.ratio * mean_torque])  # type: ignore[attr-defined]
        return np.searchsorted(curve.transitions, angles, side="right")  # type: ignore[attr-defined]


@dataclass(frozen=True)
class TyreSite:
    """A tyre: ``name``; ``speed_ratio`` Ω_wheel/Ω_engine [-]; C_x [N] and r [m]."""

    name: str
    speed_ratio: float
    slip_stiffness: float
    radius: float

    def damping(self, rpm: np.ndarray) -> np.ndarray:
        """(r,) slip damping C_x·r²/v [N·m·s/rad] at v = |Ω_wheel|·r [m/s]."""
        v = np.abs(self.speed_ratio) * np.asarray(rpm) * (2.0 * np.pi / 60.0) * self.radius
        return tyre_slip_damping(self.slip_stiffness, self.radius, v)


def static_torque_ratio(modal: ModalResult, spring: str, excitation: str) -> float:
    """Torque [N·m] (mesh force [N]) in ``spring`` per N·m of mean torque at ``excitation``:
    k·d·Φ_e·Ω_e⁻²·Φ_eᵀ·b over the elastic modes (inertia relief; see the module docstring)."""
    system = modal.system
    match = [s for s in system.springs if s.name == spring]
    if not match:
        raise ModelError(f"no flexible coupling named {spring!r} in {system.name}")
    b = system.selector(excitation)
    r = modal.n_rigid
    phi, w = modal.shapes[:, r:], modal.omega[r:]
    theta = phi @ ((phi.T @ b) / w**2)
    return float(match[0].stiffness * (match[0].deflection @ theta))


def wheel_speed_ratio(modal: ModalResult, wheel: str, engine: str) -> float:
    """Ω_wheel/Ω_engine [-] of the rigid-body motion of the engine's part (0: not moved)."""
    system = modal.system
    motion = system.free_motion
    e, w = system.selector(engine) @ motion, system.selector(wheel) @ motion
    k = int(np.argmax(np.abs(e)))
    return float(w[k] / e[k]) if e[k] else 0.0


@dataclass(frozen=True)
class OperatingProblem(OrderProblem):
    """An order problem whose model follows the operating point of each speed.

    rpm_map, torque_map : the mean-torque table [rpm], [N·m] (held flat beyond its ends).
    staged : the staged springs; tyres : the series tyres. modal_of : the modal solution of the
    model with each staged spring at the stage of the given indices (cached by the caller).
    """

    rpm_map: np.ndarray = field(default_factory=lambda: np.zeros(1))
    torque_map: np.ndarray = field(default_factory=lambda: np.zeros(1))
    staged: tuple[StagedSite, ...] = ()
    tyres: tuple[TyreSite, ...] = ()
    modal_of: Callable[[tuple[int, ...]], ModalResult] | None = None

    def mean_torque(self, rpm: np.ndarray) -> np.ndarray:
        """(r,) T_m [N·m] at the excitation at each speed."""
        return np.interp(np.asarray(rpm, dtype=float), self.rpm_map, self.torque_map)

    def stages(self, rpm: np.ndarray) -> np.ndarray:
        """(k, r) the loaded stage index of each staged spring at each speed."""
        t = self.mean_torque(rpm)
        return np.array([s.stage(t) for s in self.staged], dtype=int).reshape(-1, np.size(rpm))

    def receptance(self, rpm: np.ndarray) -> np.ndarray:
        """(n, r) θ/T [rad/(N·m)] at f = order·rpm/60, each speed's model at its point."""
        rpm = np.atleast_1d(np.asarray(rpm, dtype=float))
        stages = self.stages(rpm)
        out = np.empty((self.modal.system.size, rpm.size), dtype=complex)
        for combo in {tuple(int(i) for i in col) for col in stages.T}:
            where = np.flatnonzero(np.all(np.array(combo, dtype=int) == stages.T, axis=1))
            modal = self.modal if self.modal_of is None else self.modal_of(combo)
            if not self.tyres:
                plain = OrderProblem(
                    modal, self.harmonic, self.excitation, self.damping, self.absorbers
                )
                out[:, where] = plain.receptance(rpm[where])
                continue
            for k in where:  # the slip damping follows the vehicle speed: one model per speed
                tuned = with_tyre_damping(
                    modal, {t.name: float(t.damping(rpm[k])) for t in self.tyres}
                )
                one = OrderProblem(
                    tuned, self.harmonic, self.excitation, self.damping, self.absorbers
                )
                out[:, k] = one.receptance(rpm[k : k + 1])[:, 0]
        return out


@dataclass(frozen=True)
class IdleProblem(OrderProblem):
    """An order problem that idles at and below ``idle_rpm`` [rpm]: those speeds take the
    model of ``idle`` (each staged spring at the stage the idle mean torque loads, an
    :class:`OperatingProblem` of that one torque), the faster ones ``running``'s; the torque is
    ``harmonic`` (an :class:`~.orders.IdleHarmonic`)."""

    idle_rpm: float = 0.0
    running: OrderProblem | None = None
    idle: OrderProblem | None = None

    def receptance(self, rpm: np.ndarray) -> np.ndarray:
        """(n, r) θ/T [rad/(N·m)]: ``idle``'s at the idle speeds, ``running``'s above."""
        assert self.running is not None and self.idle is not None
        rpm = np.atleast_1d(np.asarray(rpm, dtype=float))
        slow = rpm <= self.idle_rpm
        out = np.empty((self.modal.system.size, rpm.size), dtype=complex)
        if (~slow).any():
            out[:, ~slow] = self.running.receptance(rpm[~slow])
        if slow.any():
            out[:, slow] = self.idle.receptance(rpm[slow])
        return out


def with_tyre_damping(modal: ModalResult, damping: dict[str, float]) -> ModalResult:
    """``modal`` whose system has the series slip damping ``damping`` [N·m·s/rad] by tyre."""
    system = modal.system
    springs = tuple(
        replace(s, series=damping[s.name]) if s.name in damping and s.series else s
        for s in system.springs
    )
    return replace(modal, system=replace(system, springs=springs))


CAMPBELL_GRID = 2001
"""Speeds [-] on which :func:`staged_campbell` finds the stage combinations of a speed range."""


def staged_campbell(diagram: CampbellDiagram, problem: OperatingProblem, absorbers: tuple = ()):
    """``diagram`` with each critical speed taken from the model whose staged springs hold the
    stage loaded at that speed (``operating``: each spring's stages and their speed ranges)."""
    if not problem.staged or problem.modal_of is None:
        return diagram
    lo, hi = diagram.rpm_range
    grid = np.linspace(lo, hi, CAMPBELL_GRID)
    stages = problem.stages(grid)
    found = []
    for combo in {tuple(int(i) for i in col) for col in stages.T}:
        speeds = critical_speeds(problem.modal_of(combo), diagram.orders, (lo, hi), absorbers)
        for c in speeds:
            at = problem.stages(np.array([c.rpm]))[:, 0]
            if tuple(int(i) for i in at) == combo:
                found.append(c)
    ranges = {}
    for site, index in zip(problem.staged, stages, strict=True):
        labels = [site.curve.labels[int(i)] for i in index]  # type: ignore[attr-defined]
        runs: list[dict] = []
        for r, label in zip(grid, labels, strict=True):
            if runs and runs[-1]["stage"] == label:
                runs[-1]["to_rpm"] = float(r)
            else:
                runs.append({"stage": label, "from_rpm": float(r), "to_rpm": float(r)})
        ranges[site.name] = runs
    speeds = tuple(sorted(found, key=lambda c: (c.rpm, c.order)))
    return replace(diagram, speeds=speeds, operating={"stages": ranges})

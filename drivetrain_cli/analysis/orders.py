"""Engine orders: firing order, Campbell crossings and the steady forced response to an order.

An engine order n excites at f = n·N/60 [Hz] at crankshaft speed N [rpm]. A four-stroke engine
fires each of its z cylinders once every two revolutions, a two-stroke once a revolution, so the
firing order is z/2 or z (Heywood, Internal Combustion Engine Fundamentals, 1988, ch. 1; the
paper's Sec. 3.1: 4 cylinders, four-stroke, 1800 rpm → 60 Hz). A mode of natural frequency f_n
meets order n at the critical speed N = 60·f_n/n [rpm] (the Campbell diagram: Campbell, "The
protection of steam-turbine disk wheels from axial vibration", Trans. ASME 46, 1924). The linear
model's frequencies do not depend on speed, so the modes are horizontal lines on the diagram.
A centrifugal pendulum absorber changes its host's inertia with the order, J_host + J_eff(n)
(:mod:`~drivetrain_cli.model.absorbers`): each order then has its own lines and its own response
(:mod:`.absorbers`), never a constant inertia.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import ModelError
from .damping import Damping, ModalDamping
from .frf import frequency_response
from .modal import ModalResult
from .results import Results, ResultTable, serializable

if TYPE_CHECKING:
    from ..model.absorbers import PendulumAbsorber


def bracketed_root(
    f: Callable[[float], float], a: float, b: float, xtol: float = 1e-10, maxiter: int = 200
) -> float:
    """Root of ``f`` in [a, b] where f(a), f(b) differ in sign: the Illinois variant of regula
    falsi (Dowell & Jarratt, BIT 11, 1971), superlinear and always bracketed. Stops when the
    bracket is narrower than ``xtol``·max(1, |x|). Kept here so that no scipy import is needed.
    """
    fa, fb = f(a), f(b)
    if fa == 0.0:
        return a
    if fb == 0.0:
        return b
    if (fa > 0.0) == (fb > 0.0):
        raise ModelError(f"no sign change of the function between {a} and {b}")
    side = 0
    for _ in range(maxiter):
        c = (a * fb - b * fa) / (fb - fa)
        fc = f(c)
        if fc == 0.0 or abs(b - a) <= xtol * max(1.0, abs(c)):
            return c
        if (fc > 0.0) == (fb > 0.0):
            b, fb = c, fc
            if side == -1:
                fa *= 0.5
            side = -1
        else:
            a, fa = c, fc
            if side == 1:
                fb *= 0.5
            side = 1
    return c


DEFAULT_DAMPING = ModalDamping()  # paper Eq 29: 5 % on every elastic mode


def firing_order(cylinders: int, strokes: int) -> float:
    """Firing order [per rev]: cylinders/2 for a four-stroke engine, cylinders for a two-stroke."""
    if cylinders < 1 or strokes not in (2, 4):
        raise ModelError(f"need cylinders >= 1 and 2 or 4 strokes, got {cylinders}, {strokes}")
    return cylinders / 2.0 if strokes == 4 else float(cylinders)


def order_frequency(order: float, rpm: np.ndarray | float) -> np.ndarray:
    """Excitation frequency f = order·rpm/60 [Hz]."""
    return order * np.asarray(rpm, dtype=float) / 60.0


@serializable
@dataclass(frozen=True)
class CriticalSpeed:
    """Elastic mode ``mode`` (index into the modal result) meets ``order`` at ``rpm``."""

    mode: int
    description: str
    frequency_hz: float
    order: float
    rpm: float


def critical_speeds(
    modal: ModalResult,
    orders: list[float] | tuple[float, ...],
    rpm_range: tuple[float, float],
    absorbers: Sequence[PendulumAbsorber] = (),
) -> tuple[CriticalSpeed, ...]:
    """Every crossing N = 60·f_n/order inside ``rpm_range`` [rpm], elastic modes only.

    With pendulum ``absorbers``, f_n are the natural frequencies of the model at that order
    (:func:`~.absorbers.order_modes`; ``mode`` indexes that order's elastic modes). Sorted by rpm,
    then order.
    """
    lo, hi = rpm_range
    if not 0.0 <= lo < hi:
        raise ModelError(f"need 0 <= lo < hi for the rpm range, got {lo}:{hi}")
    found = []
    for order in orders:
        if order <= 0.0:
            raise ModelError(f"engine orders must be > 0, got {order}")
        if absorbers:
            from .absorbers import order_modes

            index, hz, text = order_modes(modal.system, absorbers, float(order))
            lines = [(int(k), ft) for k, ft in zip(index, zip(hz, text, strict=True), strict=True)]
        else:
            lines = [
                (int(k), (modal.frequencies_hz[k], modal.descriptions[k]))
                for k in np.flatnonzero(modal.omega > 0.0)
            ]
        for k, (f, description) in lines:
            rpm = 60.0 * float(f) / order
            if lo <= rpm <= hi:
                found.append(CriticalSpeed(k, description, float(f), float(order), rpm))
    return tuple(sorted(found, key=lambda c: (c.rpm, c.order)))


@dataclass(frozen=True, repr=False, eq=False)
class CampbellDiagram(Results):
    """The elastic modes against engine orders, and the critical speeds inside a speed range.

    name : the model's name. orders : engine orders [per rev]. rpm_range : (lo, hi) [rpm].
    idle_rpm, max_rpm : the engine's operating range [rpm]; operating_rpm : its operating points
    [rpm]; firing : its firing order [per rev]; engine : a note naming the engine.
    modes_hz : (m,) elastic natural frequencies [Hz], with their ``descriptions``.
    speeds : every crossing N = 60·f_n/order inside ``rpm_range`` (:func:`critical_speeds`).
    operating : with a mean-torque map, ``stages``: each staged spring's loaded stages and their
    speed ranges (:func:`~.operating.staged_campbell`); empty without.
    """

    kind = "campbell"

    name: str
    orders: tuple[float, ...]
    rpm_range: tuple[float, float]
    idle_rpm: float
    max_rpm: float
    operating_rpm: tuple[float, ...]
    firing: float
    engine: str
    modes_hz: np.ndarray
    descriptions: tuple[str, ...]
    speeds: tuple[CriticalSpeed, ...]
    operating: Mapping[str, Any] = field(default_factory=dict)
    sources: str = ""
    reference: str = ""

    def region(self, rpm: float) -> str:
        """Where ``rpm`` [rpm] lies against the engine's idle and maximum speeds (without an
        engine, ``engine`` empty: against the sources' speed range)."""
        if not self.engine:
            if rpm < self.idle_rpm:
                return "below the speed range"
            return "above the speed range" if rpm > self.max_rpm else "speed range"
        if rpm < self.idle_rpm:
            return "below idle"
        return "above max" if rpm > self.max_rpm else "operating range"

    @property
    def title(self) -> str:
        lo, hi = self.rpm_range
        return f"{self.name}: critical speeds in {lo:g}-{hi:g} rpm (elastic modes)"

    @property
    def summary(self) -> str:
        """The line printed above the table: engine, firing order, speeds and orders (or, for
        a config with ``sources:``, the sources and the DOF whose speed the orders count)."""
        if self.sources:
            return (
                f"{self.sources}; orders of the speed of {self.reference}: "
                f"{', '.join(f'{o:g}' for o in self.orders)}"
            )
        return (
            f"{self.engine}; firing engine order {self.firing:g}; idle {self.idle_rpm:g} rpm, "
            f"max {self.max_rpm:g} rpm; orders {', '.join(f'{o:g}' for o in self.orders)}"
        )

    def columns(self) -> dict[str, Any]:
        return {
            "mode": [c.mode for c in self.speeds],
            "description": [c.description for c in self.speeds],
            "frequency_hz": [c.frequency_hz for c in self.speeds],
            "order": [c.order for c in self.speeds],
            "rpm": [c.rpm for c in self.speeds],
            "region": [self.region(c.rpm) for c in self.speeds],
        }

    def table(self) -> ResultTable:
        c = self.columns()
        view = {
            "mode": c["mode"],
            "description": c["description"],
            "frequency [Hz]": c["frequency_hz"],
            "order": [f"{o:g}" for o in c["order"]],
            "speed [rpm]": [f"{r:.0f}" for r in c["rpm"]],
            "region": c["region"],
        }
        return ResultTable(self.title, view)

    def payload(self) -> dict[str, Any]:
        return {
            "orders": list(self.orders),
            "rpm_range": list(self.rpm_range),
            "critical_speeds": [
                {
                    "mode": c.mode,
                    "description": c.description,
                    "frequency_hz": c.frequency_hz,
                    "order": c.order,
                    "rpm": c.rpm,
                }
                for c in self.speeds
            ],
            **({"operating": dict(self.operating)} if self.operating else {}),
        }

    def _figure(self) -> Any:
        from ..report.plots.orders import Crossing, campbell_figure

        lo, hi = self.rpm_range
        return campbell_figure(
            [(float(f), d) for f, d in zip(self.modes_hz, self.descriptions, strict=True)],
            list(self.orders),
            (lo, hi),
            (self.idle_rpm, self.max_rpm),
            [r for r in self.operating_rpm if lo <= r <= hi],  # the axis spans lo-hi
            [Crossing(c.rpm, c.frequency_hz, f"{c.rpm:.0f}") for c in self.speeds],
            f"{self.name}: Campbell diagram (orders of {self.reference})"
            if self.sources
            else f"{self.name}: Campbell diagram (firing engine order {self.firing:g})",
            xlabel=f"{self.reference} speed [rpm]" if self.sources else "engine speed [rpm]",
        )


def campbell(
    modal: ModalResult,
    orders: list[float] | tuple[float, ...],
    rpm_range: tuple[float, float],
    *,
    idle_rpm: float,
    max_rpm: float,
    firing: float,
    operating_rpm: tuple[float, ...] = (),
    engine: str = "",
    absorbers: Sequence[PendulumAbsorber] = (),
    sources: str = "",
    reference: str = "",
) -> CampbellDiagram:
    """The :class:`CampbellDiagram` of ``modal`` for ``orders`` over ``rpm_range`` [rpm];
    pendulum ``absorbers`` act per order (:func:`critical_speeds`). ``sources`` : a note
    naming the excitation sources the orders come from, and ``reference`` the DOF whose speed
    they count (empty: the engine's orders)."""
    elastic = range(modal.n_rigid, modal.omega.size)
    return CampbellDiagram(
        modal.system.name,
        tuple(float(o) for o in orders),
        (float(rpm_range[0]), float(rpm_range[1])),
        float(idle_rpm),
        float(max_rpm),
        tuple(float(r) for r in operating_rpm),
        float(firing),
        engine,
        np.array([float(modal.frequencies_hz[k]) for k in elastic]),
        tuple(modal.descriptions[k] for k in elastic),
        critical_speeds(modal, orders, rpm_range, absorbers),
        sources=sources,
        reference=reference,
    )


@dataclass(frozen=True)
class TorqueHarmonic:
    """0-peak torque [N·m] of one order against speed; a single row is a constant.

    rpm : (p,) ascending [rpm]; torque : (p,) [N·m]. Between rows it is interpolated linearly,
    beyond the table held at the end values. ``given`` is False for the unit 1 N·m stand-in.
    """

    order: float
    rpm: np.ndarray
    torque: np.ndarray
    given: bool = True

    def __post_init__(self) -> None:
        rpm = np.atleast_1d(np.asarray(self.rpm, dtype=float))
        torque = np.atleast_1d(np.asarray(self.torque, dtype=float))
        if (
            rpm.ndim != 1
            or rpm.shape != torque.shape
            or not np.all(np.isfinite(rpm))
            or not np.all(np.isfinite(torque))
            or np.any(np.diff(rpm) <= 0.0)
            or np.any(torque < 0.0)
        ):
            raise ModelError(
                f"order {self.order:g} torque table: need one finite torque >= 0 N·m per speed "
                "and strictly ascending speeds [rpm]"
            )
        object.__setattr__(self, "rpm", rpm)
        object.__setattr__(self, "torque", torque)

    @classmethod
    def constant(cls, order: float, torque: float, given: bool = True) -> TorqueHarmonic:
        return cls(order, np.array([0.0]), np.array([float(torque)]), given)

    def at(self, rpm: np.ndarray | float) -> np.ndarray:
        """Torque amplitude [N·m, 0-peak] at ``rpm``."""
        return np.interp(np.asarray(rpm, dtype=float), self.rpm, self.torque)


@dataclass(frozen=True)
class IdleHarmonic(TorqueHarmonic):
    """A harmonic whose torque at and below ``idle_rpm`` [rpm] is ``scale`` [-] times the
    table's: the engine idles there (its idle operating point), a small charge burning, and
    the table above is its full-load torque (Heywood, Internal Combustion Engine Fundamentals,
    1988, §2.3: the gas torque scales with the indicated mean effective pressure)."""

    idle_rpm: float = 0.0
    scale: float = 1.0

    def at(self, rpm: np.ndarray | float) -> np.ndarray:
        """Torque amplitude [N·m, 0-peak] at ``rpm``: the table's, times ``scale`` at idle."""
        rpm = np.asarray(rpm, dtype=float)
        table = np.interp(rpm, self.rpm, self.torque)
        return np.where(rpm <= self.idle_rpm, self.scale * table, table)


@dataclass(frozen=True)
class OrderProblem:
    """A harmonic engine-order torque at one DOF of a model with given damping; pendulum
    ``absorbers`` act at this order (:func:`~.absorbers.order_receptance`)."""

    modal: ModalResult
    harmonic: TorqueHarmonic
    excitation: str
    damping: Damping = DEFAULT_DAMPING
    absorbers: tuple[PendulumAbsorber, ...] = ()

    @property
    def dofs(self) -> tuple[str, ...]:
        return self.modal.dofs

    def receptance(self, rpm: np.ndarray) -> np.ndarray:
        """(n, r) θ/T [rad/(N·m)] at f = order·rpm/60."""
        f = order_frequency(self.harmonic.order, rpm)
        if self.absorbers:
            from .absorbers import order_receptance

            order = self.harmonic.order
            return order_receptance(
                self.modal, f, self.excitation, self.damping, self.absorbers, order
            )
        return frequency_response(self.modal, f, self.excitation, self.damping).receptance

    def acceleration(self, rpm: np.ndarray | float) -> np.ndarray:
        """(n, r) complex angular acceleration [rad/s², 0-peak]: −ω²·H(ω)·T(rpm)."""
        rpm = np.atleast_1d(np.asarray(rpm, dtype=float))
        w = 2.0 * np.pi * order_frequency(self.harmonic.order, rpm)
        return -(w**2) * self.receptance(rpm) * self.harmonic.at(rpm)


@dataclass(frozen=True)
class OrderResponse:
    """Steady response to an engine order across speed.

    rpm, frequency_hz, torque : (r,) [rpm], [Hz], [N·m 0-peak]; acceleration : (n, r) complex
    [rad/s², 0-peak], one row per DOF of ``problem.dofs``.
    """

    problem: OrderProblem
    rpm: np.ndarray
    frequency_hz: np.ndarray
    torque: np.ndarray
    acceleration: np.ndarray

    def magnitude(self, dof: str) -> np.ndarray:
        """(r,) |θ̈| [rad/s², 0-peak] of DOF or node ``dof`` against rpm."""
        return np.abs(self.problem.modal.system.selector(dof) @ self.acceleration)


def order_response(problem: OrderProblem, rpm: np.ndarray) -> OrderResponse:
    """The forced response of ``problem`` on the speed grid ``rpm`` [rpm] (one batched FRF)."""
    rpm = np.asarray(rpm, dtype=float)
    if rpm.ndim != 1 or rpm.size < 2 or np.any(rpm <= 0.0):
        raise ModelError("the speed grid needs at least two speeds > 0 rpm")
    return OrderResponse(
        problem,
        rpm,
        order_frequency(problem.harmonic.order, rpm),
        problem.harmonic.at(rpm),
        problem.acceleration(rpm),
    )

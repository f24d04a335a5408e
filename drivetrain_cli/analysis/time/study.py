"""A steady-speed rattle run: integrate, take the metrics, and set the linear criterion beside them.

The linear criterion (Singh, Xie & Comparin 1989; :mod:`drivetrain_cli.analysis.rattle`) is the
ratio I·|θ̈_w|/T_d of a loose wheel's inertia torque to its drag torque at the firing order, from
the linear steady state of the same tangent model (every mesh in contact): > 1 predicts rattle.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field, replace
from functools import partial
from itertools import pairwise
from typing import Any

import numpy as np

from ...errors import ModelError
from ...model.assembly import System
from ..damping import Damping
from ..orders import TorqueHarmonic
from ..results import ResultTable, serializable
from .clunk import Reversal
from .impact import ImpactLaw, simulate_impacts
from .integrate import Excitation, TimeHistory, simulate
from .metrics import WheelRattle, wheel_dof, wheel_rattle
from .model import TimeModel
from .severity import MeshSeverity
from .timing import RunTiming
from .window import Window, WindowSpec

serializable(WheelRattle)
serializable(Window)
serializable(MeshSeverity)
serializable(Reversal)
serializable(RunTiming)


@serializable
@dataclass(frozen=True)
class RunMetrics:
    """The metrics of one steady run, without its history (what results keep and save).

    duration, settle : simulated and discarded time [s]; rpm : engine speed [rpm];
    real_time_factor : simulated time / wall time of the integration [-] (its steps and
    located events; not the start, the kernel load or the metrics: ``timing`` has those).
    ratio : mesh → linear I·|θ̈|/T_d [-]. severity : per mesh, impacts above the threshold,
    energy and impulse rates (:mod:`.severity`). clunk : per torque reversal of a tip scenario
    (:mod:`.clunk`). timing : where the run's wall-clock time went [s] (measured). window :
    how far the steady window grew for the severity's standard errors and why it stopped
    (:mod:`.window`; None for a tip run, whose window is its duration).
    """

    scenario: str
    integrator: str
    duration: float
    settle: float
    rpm: float
    real_time_factor: float
    wheels: tuple[WheelRattle, ...]
    ratio: dict[str, float]
    firing_order: float
    severity: tuple[MeshSeverity, ...] = ()
    clunk: tuple[Reversal, ...] = ()
    timing: RunTiming = field(default_factory=RunTiming)
    window: Window | None = None

    def impacts_per_cycle(self, wheel: WheelRattle) -> float:
        """Impacts on both flanks per firing cycle [-] (:meth:`WheelRattle.impacts_per_cycle`)."""
        return wheel.impacts_per_cycle(self.firing_order, self.rpm)

    @property
    def impacts_per_cycle_total(self) -> float:
        """Impacts per firing cycle of all wheels together [-]."""
        return sum(self.impacts_per_cycle(w) for w in self.wheels)

    def columns(self) -> dict[str, list[Any]]:
        """The tabular view (CSV and table), one row per backlash mesh, units in the names."""
        w = self.wheels
        return {
            "mesh": [r.mesh for r in w],
            "dof": [r.dof for r in w],
            "impacts_per_s": [r.impacts_per_s for r in w],
            "coast_impacts_per_s": [r.coast_impacts_per_s for r in w],
            "impacts_per_cycle": [self.impacts_per_cycle(r) for r in w],
            "impact_velocity_rms_m_s": [r.impact_velocity_rms for r in w],
            "impact_velocity_max_m_s": [r.impact_velocity_max for r in w],
            "contact_fraction": [r.contact_fraction for r in w],
            "back_flank_fraction": [r.back_flank_fraction for r in w],
            "free_fraction": [r.free_fraction for r in w],
            "mesh_force_std_n": [r.mesh_force_std for r in w],
            "linear_inertia_drag_ratio": [self.ratio.get(r.mesh, float("nan")) for r in w],
            **self._severity_columns(),
        }

    def _severity_columns(self) -> dict[str, list[Any]]:
        """The severity metrics per mesh, in the rows of :meth:`columns` (empty without)."""
        if len(self.severity) != len(self.wheels):
            return {}
        keys = [k for k in MeshSeverity.__dataclass_fields__ if k not in ("mesh", "dof")]
        return {f"severity_{k}": [getattr(r, k) for r in self.severity] for k in keys}

    def table(self) -> ResultTable:
        """The main metrics as printed (the CSV and JSON hold them all)."""
        c = self.columns()
        view = {
            "mesh": c["mesh"],
            "wheel": c["dof"],
            "drive/s": [f"{v:.0f}" for v in c["impacts_per_s"]],
            "coast/s": [f"{v:.0f}" for v in c["coast_impacts_per_s"]],
            "/cycle": [f"{v:.1f}" for v in c["impacts_per_cycle"]],
            "v rms m/s": [f"{v:.3f}" for v in c["impact_velocity_rms_m_s"]],
            "contact": [f"{v:.2f}" for v in c["contact_fraction"]],
            "free": [f"{v:.2f}" for v in c["free_fraction"]],
            "F std N": [f"{v:.0f}" for v in c["mesh_force_std_n"]],
            "Iθ̈/T_d": [f"{v:.2f}" for v in c["linear_inertia_drag_ratio"]],
        }
        if self.severity:
            view["≥v_t /cycle"] = [f"{r.impacts_per_cycle:.1f}" for r in self.severity]
            view["E rate W"] = [f"{r.energy_rate_w:.3g}" for r in self.severity]
            view["SE %"] = [f"{100.0 * v:.3g}" for v in self.worst_relative_se()]
        return ResultTable(f"rattle at {self.rpm:g} rpm (steady part)", view)

    def worst_relative_se(self) -> list[float]:
        """Per mesh of ``severity``, the largest relative batch-means SE of its rates [-]
        (:func:`.window.relative_se`)."""
        from .window import relative_se

        return [max(relative_se((r,)).values()) for r in self.severity]

    def clunk_table(self) -> ResultTable:
        """One row per reversal of the mean torque and mesh that changes flank (:mod:`.clunk`)."""
        view: dict[str, list[str]] = {"reversal s": [], "torque N·m": [], "mesh": [],
                                      "lash crossed s": [], "v m/s": [], "E J": [],
                                      "peak torque N·m": [], "jerk rad/s³": [],
                                      "shuffle Hz, ζ": []}  # fmt: skip
        for r in self.clunk:
            peak = max(zip(r.peak_torque_nm, r.couplings, strict=True),
                       key=lambda p: abs(p[0]), default=(float("nan"), "-"))  # fmt: skip
            for j, mesh in enumerate(r.meshes or ("-",)):
                view["reversal s"].append(f"{r.time_s:.4g}")
                view["torque N·m"].append(f"{r.torque_before_nm:g} → {r.torque_after_nm:g}")
                view["mesh"].append(mesh)
                has = bool(r.meshes)
                view["lash crossed s"].append(f"{r.crossing_time_s[j]:.4g}" if has else "-")
                view["v m/s"].append(f"{r.impact_speed_m_s[j]:.3g}" if has else "-")
                view["E J"].append(f"{r.impact_energy_j[j]:.3g}" if has else "-")
                view["peak torque N·m"].append(f"{peak[0]:.0f} ({peak[1]})")
                view["jerk rad/s³"].append(f"{r.peak_jerk_rad_s3:.3g}")
                view["shuffle Hz, ζ"].append(f"{r.shuffle_hz:.3g}, {r.shuffle_zeta:.3g}")
        return ResultTable(f"clunk at {self.rpm:g} rpm (each reversal of the mean torque)", view)

    def to_dict(self) -> dict[str, Any]:
        """The JSON of one run: scenario, integrator, durations and the per-wheel metrics."""
        return {
            "scenario": self.scenario,
            "integrator": self.integrator,
            "duration_s": self.duration,
            "settle_s": self.settle,
            "rpm": self.rpm,
            "real_time_factor": self.real_time_factor,
            "timing_s": self.timing.to_dict(),
            "wheels": [
                {
                    **r.to_dict(),
                    "impacts_per_cycle": self.impacts_per_cycle(r),
                    "linear_inertia_drag_ratio": self.ratio.get(r.mesh),
                }
                for r in self.wheels
            ],
            "severity": [r.to_dict() for r in self.severity],
            "clunk": [r.to_dict() for r in self.clunk],
            "window": None if self.window is None else self.window.to_dict(),
        }


@dataclass(frozen=True)
class RattleRun:
    """One steady run: its history and its metrics (severity and clunk: :class:`RunMetrics`)."""

    scenario: str
    history: TimeHistory
    wheels: tuple[WheelRattle, ...]
    ratio: dict[str, float]
    firing_order: float
    severity: tuple[MeshSeverity, ...] = ()
    clunk: tuple[Reversal, ...] = ()
    metrics_s: float = 0.0
    severity_s: float = 0.0
    window: Window | None = None

    @property
    def rpm(self) -> float:
        return self.history.excitation.rpm

    @property
    def metrics(self) -> RunMetrics:
        h = self.history
        return RunMetrics(
            self.scenario,
            h.integrator,
            h.duration,
            h.settle,
            self.rpm,
            h.real_time_factor,
            self.wheels,
            dict(self.ratio),
            self.firing_order,
            self.severity,
            self.clunk,
            self.timing,
            self.window,
        )

    @property
    def timing(self) -> RunTiming:
        """Where this run's wall-clock time went [s] (:class:`.timing.RunTiming`)."""
        h = self.history
        return RunTiming(h.start_s, h.load_s, h.wall_s, self.metrics_s, self.severity_s)

    def impacts_per_cycle(self, wheel: WheelRattle) -> float:
        """Impacts on both flanks per firing cycle [-]."""
        return self.metrics.impacts_per_cycle(wheel)

    def columns(self) -> dict[str, list[Any]]:
        """The tabular view (CSV and table), one row per backlash mesh, units in the names."""
        return self.metrics.columns()

    def to_dict(self) -> dict[str, Any]:
        """The JSON of one run: scenario, integrator, durations and the per-wheel metrics."""
        return self.metrics.to_dict()


def linear_ratio(model: TimeModel, ex: Excitation, firing_order: float) -> dict[str, float]:
    """Mesh → I·|θ̈_w|/T_d at the firing order, linear steady state, for meshes with drag."""
    system = model.system
    out: dict[str, float] = {}
    k = np.flatnonzero(np.isclose(ex.orders, firing_order))
    if k.size == 0:
        return out
    w = firing_order * ex.speed
    C = model.C + model.C_contact
    Z = model.K_tangent - w**2 * system.M + 1j * w * C
    rows, group = ex.force_rows(system)  # every harmonic of the order, at its DOF, phased
    phases = ex.phase_array()
    H = sum(
        np.linalg.solve(Z, rows[int(group[j])]) * ex.amplitudes[j] * np.exp(1j * phases[j])
        for j in (k if ex.sites is not None else k[:1])
    )
    wheels = dict(zip(model.names_w, model.drag.constant, strict=True))
    for name, ends in zip(model.names_b, model.ends_b, strict=True):
        dof = wheel_dof(ends, model.names_w)
        if dof in wheels and wheels[dof] > 0.0 and dof in system.dofs:
            j = system.dofs.index(dof)
            out[name] = float(system.M[j, j] * w**2 * abs(H[j]) / wheels[dof])
    return out


def rattle_run(
    model: TimeModel,
    ex: Excitation,
    scenario: str,
    firing_order: float,
    duration: float,
    settle: float,
    method: str = "RK45",
    rtol: float = 1e-6,
    impact: ImpactLaw | None = None,
) -> RattleRun:
    """Integrate one steady scenario and take its rattle metrics; ``impact`` chooses the
    event-driven restitution law (:mod:`.impact`) instead of the penalty law."""
    history = _integrate(model, ex, duration, settle, method, rtol, impact)
    began = time.perf_counter()
    wheels, ratio = wheel_rattle(history), linear_ratio(model, ex, firing_order)
    metrics_s = time.perf_counter() - began
    return RattleRun(scenario, history, wheels, ratio, firing_order, metrics_s=metrics_s)


def _integrate(
    model: TimeModel,
    ex: Excitation,
    duration: float,
    settle: float,
    method: str,
    rtol: float,
    impact: ImpactLaw | None,
    start: tuple[np.ndarray, np.ndarray] | None = None,
) -> TimeHistory:
    if impact is None:
        return simulate(model, ex, duration, settle, method=method, rtol=rtol, start=start)
    return simulate_impacts(model, ex, duration, settle, impact, rtol=rtol, start=start)[0]


def _steady(
    ex: Excitation,
    model: TimeModel,
    scenario: str,
    firing_order: float,
    duration: float,
    settle: float,
    method: str,
    rtol: float,
    impact: ImpactLaw | None = None,
    window: WindowSpec | None = None,
) -> RattleRun:
    run = rattle_run(model, ex, scenario, firing_order, duration, settle, method, rtol, impact)
    return run if window is None else grown(run, model, method, rtol, impact, window)


def grown(
    run: RattleRun,
    model: TimeModel,
    method: str,
    rtol: float,
    impact: ImpactLaw | None,
    spec: WindowSpec,
) -> RattleRun:
    """``run`` with its window grown until its severity's relative standard errors meet
    ``spec`` (:mod:`.window`), integrated on with the same integrator; its wheel metrics and
    severity are those of the whole grown window."""
    from .severity import severity
    from .window import grow

    began = time.perf_counter()

    def measure(history: TimeHistory) -> tuple[MeshSeverity, ...]:
        return severity(history, run.firing_order, spec.threshold, spec.law_restitution)

    def integrate(ex: Excitation, length: float, start: tuple) -> TimeHistory:
        return _integrate(model, ex, length, 0.0, method, rtol, impact, start)

    history, found, window = grow(run.history, measure, integrate, spec.level, spec.limit)
    taken = time.perf_counter() - began - (history.wall_s - run.history.wall_s)
    return replace(
        run, history=history, wheels=wheel_rattle(history), severity=found, window=window,
        severity_s=taken,
    )  # fmt: skip


def rattle_runs(
    model: TimeModel,
    excitations: Sequence[Excitation],
    scenario: str,
    firing_order: float,
    duration: float,
    settle: float,
    method: str = "RK45",
    rtol: float = 1e-6,
    mapper: Callable[[Callable, list], Iterable[RattleRun]] | None = None,
    impact: ImpactLaw | None = None,
    window: WindowSpec | None = None,
) -> list[RattleRun]:
    """:func:`rattle_run` at every excitation (an rpm sweep of steady runs), each run a task on
    its own: ``mapper(task, items)`` maps them (a process pool, a Dask cluster; the builtin
    ``map`` by default), chosen by the caller. The runs are deterministic, so every mapper
    gives the same numbers. ``window``: grow each run's window until its standard errors
    meet it (:func:`grown`)."""
    task = partial(
        _steady, model=model, scenario=scenario, firing_order=firing_order, duration=duration,
        settle=settle, method=method, rtol=rtol, impact=impact, window=window,
    )  # fmt: skip
    return list((mapper or map)(task, list(excitations)))


@dataclass(frozen=True)
class OrderMap:
    """Order spectra per speed bin (computed order tracking): rpm (b,) bin centres [rpm],
    orders (m,) [per rev], amplitude (k, b, m) [rad/s², 0-peak] of the DOFs ``dofs``."""

    rpm: np.ndarray
    orders: np.ndarray
    amplitude: np.ndarray
    dofs: tuple[str, ...]


@dataclass(frozen=True)
class RunUpBin:
    """The rattle metrics of one speed bin of a run-up: rpm the centre, [lo, hi] its edges."""

    rpm: float
    lo: float
    hi: float
    wheels: tuple[WheelRattle, ...]


@dataclass(frozen=True)
class RunUp:
    """One continuous run through a speed ramp, binned by speed, with its order-tracking map
    (its views: :class:`~.runup.RunUpResult`)."""

    scenario: str
    history: TimeHistory
    bins: tuple[RunUpBin, ...]
    order_map: OrderMap
    firing_order: float
    metrics_s: float = 0.0

    @property
    def timing(self) -> RunTiming:
        """Where the run's wall-clock time went [s] (:class:`.timing.RunTiming`); metrics_s:
        the bins' rattle metrics and the order map (no severity is taken of a run-up)."""
        h = self.history
        return RunTiming(h.start_s, h.load_s, h.wall_s, self.metrics_s)


def _window(history: TimeHistory, t0: float, t1: float) -> TimeHistory:
    """The part of ``history`` between t0 and t1 [s], its steps and its contact events (those
    at t0 <= t < t1, so that the bins of a run share out its impacts), all of it 'steady' for
    the metrics."""
    keep = (history.t >= t0) & (history.t <= t1)
    if not keep.any():
        raise ModelError(
            f"the run-up's speed bin at {t0:g}-{t1:g} s holds no integration step: fewer bins "
            "or a slower ramp"
        )
    events = None if history.events is None else history.events.between(t0, t1)
    return replace(
        history, t=history.t[keep], theta=history.theta[:, keep], omega=history.omega[:, keep],
        settle=float(history.t[keep][0]), events=events,
    )  # fmt: skip


def crank_time(ex: Excitation, angle: np.ndarray) -> np.ndarray:
    """Times t [s] at which the crank angle φ(t) = Ω₀·t + ½·α·t² reaches ``angle`` [rad]."""
    a, w0 = ex.acceleration, ex.speed
    if a == 0.0:
        return angle / w0
    return (np.sqrt(w0**2 + 2.0 * a * angle) - w0) / a


def order_map(
    history: TimeHistory, dofs: tuple[str, ...], edges: np.ndarray, points_per_rev: int = 64
) -> OrderMap:
    """Computed order tracking of the DOFs' angular accelerations θ̈ [rad/s²] in speed bins.

    The acceleration (the derivative of the integrator's θ̇ on its own steps) is resampled at
    uniform crank-angle increments (angular resampling, Fyfe & Munck, Mech. Syst. Signal
    Process. 11(2), 1997), so that each order is periodic in the angle even while the speed
    ramps; each bin's whole revolutions are transformed by FFT with a rectangular window (exact
    for integer orders over whole revolutions), 0-peak amplitudes, order resolution 1/revs.
    """
    ex = history.excitation
    system = history.model.system
    rows = np.array([system.selector(d) for d in dofs]).reshape(-1, system.size)
    acc = rows @ np.gradient(history.omega, history.t, axis=1)
    spectra, centres, turns = [], [], []
    times = (edges - ex.rpm) / ex.ramp
    for t0, t1 in pairwise(times):
        a0, a1 = ex.angle(t0), ex.angle(t1)
        revs = int(np.floor((a1 - a0) / (2.0 * np.pi)))
        if revs < 1:
            raise ModelError("a speed bin of the run-up holds less than one revolution")
        turns.append(revs)
        m = revs * points_per_rev
        grid = crank_time(ex, a0 + np.arange(m) * (2.0 * np.pi / points_per_rev))
        u = np.array([np.interp(grid, history.t, r) for r in acc])
        spectra.append(np.fft.rfft(u - u.mean(axis=1, keepdims=True), axis=1) * (2.0 / m))
        centres.append(float(ex.rpm_at(0.5 * (t0 + t1))))
    # one order axis for every bin: the coarsest resolution, each spectrum taken at its orders
    coarsest = min(turns)
    orders = np.arange(points_per_rev // 2 * coarsest + 1) / coarsest
    amp = np.empty((rows.shape[0], len(spectra), orders.size))
    for b, (spec, revs) in enumerate(zip(spectra, turns, strict=True)):
        own = np.arange(spec.shape[1]) / revs
        for k in range(rows.shape[0]):
            amp[k, b] = np.interp(orders, own, np.abs(spec[k]))
    return OrderMap(np.array(centres), orders, amp, tuple(dofs))


def run_up(
    model: TimeModel,
    ex: Excitation,
    scenario: str,
    firing_order: float,
    rpm_range: tuple[float, float],
    settle: float,
    bins: int = 12,
    method: str = "RK45",
    rtol: float = 1e-6,
    impact: ImpactLaw | None = None,
) -> RunUp:
    """One run through ``rpm_range`` (a run-up, or a run-down if it falls) at ``ex.ramp`` rpm/s.

    ``ex.rpm`` is the speed at t = 0, ``settle`` [s] before the range begins; the range is cut
    into ``bins`` equal speed bins, each with the rattle metrics of its part of the run and an
    order spectrum of the loose wheels' accelerations (:func:`order_map`).
    """
    lo, hi = rpm_range
    if ex.ramp == 0.0 or np.sign(hi - lo) != np.sign(ex.ramp):
        raise ModelError(
            "a run-up needs a ramp whose sign takes the speed from the first to the second end"
        )
    duration = settle + (hi - lo) / ex.ramp
    history = _integrate(model, ex, duration, settle, method, rtol, impact)
    began = time.perf_counter()
    edges = np.linspace(lo, hi, bins + 1)
    times = settle + (edges - lo) / ex.ramp
    found = []
    for k in range(bins):
        part = _window(history, times[k], times[k + 1])
        a, b = sorted((float(edges[k]), float(edges[k + 1])))
        found.append(RunUpBin(0.5 * (a + b), a, b, wheel_rattle(part)))
    dofs = model.names_w or tuple(dict.fromkeys(wheel_dof(e, model.names_w) for e in model.ends_b))
    omap = order_map(history, dofs, edges)
    metrics_s = time.perf_counter() - began
    return RunUp(scenario, history, tuple(found), omap, firing_order, metrics_s)


def linear_order_acceleration(
    system: System,
    damping: Damping,
    at: str,
    harmonic: TorqueHarmonic,
    dofs: tuple[str, ...],
    rpm: np.ndarray,
) -> np.ndarray:
    """(k, r) |θ̈| [rad/s², 0-peak] of ``dofs`` at the harmonic's order against ``rpm``: the
    linear ``orders`` result (every mesh in contact, :func:`..orders.order_response`)."""
    from ..modal import solve_modes
    from ..orders import OrderProblem, order_response

    response = order_response(OrderProblem(solve_modes(system), harmonic, at, damping), rpm)
    return np.array([response.magnitude(d) for d in dofs])

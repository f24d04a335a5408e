"""The ``operating:`` map of a config made into the order problem of a variant: which staged
springs and tyres follow the speed, and the model at each combination of loaded stages; and the
engine's idle operating point (``engine.idle``) at and below idle_rpm."""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING, Any

import numpy as np

from ..analysis import solve_modes
from ..analysis.operating import (
    OperatingProblem,
    StagedSite,
    TyreSite,
    static_torque_ratio,
    wheel_speed_ratio,
)
from ..model import Network, Shaft
from ..model.clutch import ClutchCurve
from ..model.elements import Tyre
from .variant import Variant, solve_network

if TYPE_CHECKING:
    from ..analysis.orders import OrderProblem
    from ..config import LoadedConfig


def operating_problem(loaded: LoadedConfig | None, network: Network, reduced: bool) -> Any:
    """A function OrderProblem → OperatingProblem for the variant ``network`` (reduced or not),
    or None when the config has no ``operating:`` map."""
    spec = loaded.config.operating if loaded is not None else None
    if spec is None:
        return None
    return _builder(loaded, network, reduced, np.array(spec.table, dtype=float))


def template_clutch_curve(loaded: LoadedConfig | None, dmf: bool) -> ClutchCurve | None:
    """The curve of ``transmission.clutch.stages`` (a template's staged clutch, which its
    network carries as the linear ``stiffness``), or None (no stages, or the DMF's linear
    clutch)."""
    tm = loaded.config.transmission if loaded is not None else None
    if tm is None or tm.clutch.stages is None or dmf:
        return None
    stages = tm.clutch.stages
    return ClutchCurve(
        np.array([s.stiffness for s in stages]),
        np.array([s.end_angle for s in stages[:-1]]),
        tuple(s.label for s in stages),
    )


def _builder(
    loaded: LoadedConfig | None,
    network: Network,
    reduced: bool,
    table: np.ndarray,
    clutch: ClutchCurve | None = None,
):
    """OrderProblem → OperatingProblem of the mean-torque ``table`` (p, 2) [rpm, N·m]; a
    template's ``clutch`` curve makes the clutch role's shaft staged too."""
    staged = [c for c in network.couplings if isinstance(c, Shaft) and c.curve is not None]
    name = network.roles.get("clutch")
    if clutch is not None:
        staged += [
            replace(c, curve=clutch)
            for c in network.couplings
            if isinstance(c, Shaft) and c.name == name and c.curve is None
        ]
    tyres = [c for c in network.couplings if isinstance(c, Tyre)]
    cache: dict[tuple[int, ...], Any] = {}

    def modal_of(combo: tuple[int, ...]) -> Any:
        if combo not in cache:
            tangent = {
                c.name: float(c.curve.stiffness[j])  # type: ignore[union-attr]
                for c, j in zip(staged, combo, strict=True)
            }
            couplings = [
                replace(c, stiffness=tangent[c.name]) if c.name in tangent else c
                for c in network.couplings
            ]
            system = solve_network(loaded, replace(network, couplings=tuple(couplings)), reduced)
            cache[combo] = solve_modes(system)
        return cache[combo]

    def build(problem: OrderProblem) -> OperatingProblem:
        modal = problem.modal
        springs = {s.name for s in modal.system.springs}
        sites = tuple(
            StagedSite(c.name, c.curve, static_torque_ratio(modal, c.name, problem.excitation))
            for c in staged
            if c.name in springs
        )
        series = {s.name for s in modal.system.series_springs}
        tyre_sites = tuple(
            TyreSite(
                t.name,
                wheel_speed_ratio(modal, t.a, problem.excitation),
                t.slip_stiffness,
                t.radius,
            )
            for t in tyres
            if t.name in series
        )
        return OperatingProblem(
            modal,
            problem.harmonic,
            problem.excitation,
            problem.damping,
            problem.absorbers,
            table[:, 0],
            table[:, 1],
            sites,
            tyre_sites,
            modal_of if len(sites) == len(staged) else None,
        )

    return build


def idle_problem(
    loaded: LoadedConfig | None, network: Network, variant: Variant, operating: Any
) -> Any:
    """``operating`` (the :func:`operating_problem` builder, or None) with the engine's idle
    operating point at and below ``engine.idle_rpm``: the order torque times
    ``engine.idle.harmonic_scale`` (:class:`~..analysis.orders.IdleHarmonic`) and the model at
    the stage ``engine.idle.mean_torque`` loads (:class:`~..analysis.operating.IdleProblem`),
    as the ``idle`` scenario of ``simulate`` takes them (a template's clutch stages too,
    :func:`template_clutch_curve`, unless ``variant`` has the DMF's linear clutch);
    ``operating`` itself when the engine gives no ``idle``. With an ``operating:`` map the
    map's torque at idle sets the stage, and a non-zero ``engine.idle.mean_torque`` as well is
    refused (the idle mean torque given twice)."""
    from ..analysis.operating import IdleProblem
    from ..analysis.orders import IdleHarmonic
    from ..errors import ConfigError

    engine = loaded.config.engine if loaded is not None else None
    if engine is None or engine.idle is None:
        return operating
    assert loaded is not None
    idle, at = engine.idle, float(engine.idle_rpm)
    if operating is not None and idle.mean_torque != 0.0:
        raise loaded.locate(
            ConfigError(
                "the idle mean torque is given twice: engine.idle.mean_torque and the "
                f"operating: map at idle_rpm {at:g} rpm; give one",
                field="engine.idle.mean_torque",
            )
        )
    clutch = template_clutch_curve(loaded, variant.dmf)
    table = np.array([[at, idle.mean_torque]])
    fixed = _builder(loaded, network, variant.reduced, table, clutch)

    def build(problem: OrderProblem) -> Any:
        h = problem.harmonic
        harmonic = IdleHarmonic(h.order, h.rpm, h.torque, h.given, at, idle.harmonic_scale)
        problem = replace(problem, harmonic=harmonic)
        if operating is not None:
            return operating(problem)
        return IdleProblem(
            problem.modal, harmonic, problem.excitation, problem.damping, problem.absorbers,
            at, problem, fixed(problem),
        )  # fmt: skip

    return build

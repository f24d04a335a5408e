"""Forced response to one engine order across speed, and rattle risk (paper Sec 3.1)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from ..config import LoadedConfig
from ..config.schema import Engine
from ..errors import ConfigError
from ..model.network import engine_dof
from .engine import check_order, engine_or_default, firing, torque_harmonic
from .orders_sources import default_order, has_sources, sources_note, superposed
from .variant import config_damping

if TYPE_CHECKING:
    from ..analysis.order_rattle import OrderRattle
    from ..analysis.orders import OrderResponse, TorqueHarmonic
    from ..model import System


def rattle_dofs(loaded: LoadedConfig | None, system: System) -> tuple[str, str]:
    """Engine and gearbox DOFs of the ratio criterion: ``rattle:`` or the model's roles. Either
    may be a node welded into another DOF (its acceleration is its row of T times θ̈)."""
    spec = loaded.config.rattle if loaded is not None else None
    chosen = {}
    for role in ("engine", "gearbox"):
        name = getattr(spec, role) if spec is not None else None
        field = f"rattle.{role}"
        if name is None:
            name = system.roles.get(role)
            field = f"network.roles.{role}"
        if not name:
            raise _located(
                loaded, ConfigError(f"no {role} DOF for the rattle criterion; set rattle.{role}")
            )
        if name not in system.nodes:  # a node welded into another DOF is read at its own row
            raise _located(
                loaded,
                ConfigError(
                    f"{name!r} is not a DOF of {system.name}; DOFs: {', '.join(system.nodes)}",
                    field=field,
                ),
            )
        chosen[role] = name
    return chosen["engine"], chosen["gearbox"]


def _located(loaded: LoadedConfig | None, error: ConfigError) -> ConfigError:
    return loaded.locate(error) if loaded is not None else error


def _one_variant(
    loaded: LoadedConfig | None,
    modal: Any,
    damping: Any,
    harmonic: TorqueHarmonic,
    rpm_range: tuple[float, float],
    points: int,
    operating: Any = None,
) -> tuple[OrderResponse, Any, tuple, list[str]]:
    from ..analysis.orders import OrderProblem, order_response
    from ..analysis.rattle import loose_drag_sites, ratio_rattle, site_rattle
    from ..config.network_staged import pendulum_absorbers

    system = modal.system
    excitation = engine_dof(system.roles, system.dofs)
    pendulums = pendulum_absorbers(loaded.config.network) if loaded is not None else ()
    problem: Any = OrderProblem(modal, harmonic, excitation, damping, pendulums)
    if has_sources(loaded):  # every source at its DOF, superposed at the reference order
        assert loaded is not None
        problem = superposed(loaded, modal, harmonic.order, damping, pendulums, operating)
    elif operating is not None:  # the model follows each speed's operating point
        problem = operating(problem)
    response = order_response(problem, np.linspace(*rpm_range, points))
    engine, gearbox = rattle_dofs(loaded, system)
    ratio = ratio_rattle(response, engine, gearbox)
    notes: list[str] = []
    rattle = loaded.config.rattle if loaded is not None else None
    drags = rattle.drag_torques if rattle else {}
    drag: tuple = ()
    if not drags:
        notes.append("no drag torques in 'rattle:': acceleration-ratio criterion only")
    elif not harmonic.given:
        notes.append(
            "the drag-torque criterion needs the order's torque amplitude (engine.harmonics); "
            "acceleration-ratio criterion only"
        )
    else:
        sites, skipped = loose_drag_sites(system, drags, _loose(loaded, system))
        notes.extend(skipped)
        drag = site_rattle(response, sites)
    return response, ratio, drag, notes


LINEAR_DRAG_NOTE = (
    "the drag-torque criterion is linear and per wheel: impacts of one wheel that spread to the "
    "others through shared shafts are not in it; `simulate` counts the impacts"
)


def _loose(loaded: LoadedConfig | None, system: System) -> frozenset[str]:
    """The nodes off the drive torque's path (:func:`..model.topology.loose_nodes`); a config
    that does not say where the drive torque goes is refused at ``rattle.drag_torques``."""
    from ..errors import ModelError
    from ..model.topology import loose_nodes

    try:
        return loose_nodes(system)
    except ModelError as exc:
        raise _located(
            loaded,
            ConfigError(
                f"the drag-torque criterion needs the loose wheels: {exc}",
                field="rattle.drag_torques",
            ),
        ) from None


def order_result(
    loaded: LoadedConfig | None,
    modals: list[Any],
    dmf_flags: list[bool],
    order: float | None,
    rpm_range: tuple[float, float],
    points: int = 400,
    damping: Any = None,
    couplings: Sequence[Sequence[Any]] | None = None,
    operating: Sequence[Any] | None = None,
) -> OrderRattle:
    """Accelerations, rattle ranges and drag-torque margins for one order, per model variant
    (one solved ``modal`` each); ``damping`` defaults to the config's. ``couplings``: per
    variant, the coupling rows (:mod:`..analysis.coupling_torque`) whose torques are kept.
    ``operating``: per variant, None or the builder of its operating-point problem
    (:func:`.operating.operating_problem`)."""
    from ..analysis.order_rattle import OrderRattle, order_variant

    engine, note = engine_or_default(loaded)
    if has_sources(loaded):
        assert loaded is not None
        system = modals[0].system
        if order is None:
            order = default_order(loaded, system, rpm_range[1])
        order = check_order(order, "order")
        from ..analysis.orders import TorqueHarmonic as Harmonic

        harmonic = Harmonic.constant(order, 1.0)
        note = sources_note(loaded, system, order)
        torque_note = f"order {order:g}: every source's torque with its phase, at its own DOF"
        notes = []
        if loaded.config.engine is None:  # no engine: no idle, no operating points
            engine = engine.model_copy(update={"operating_rpm": []})
    else:
        order = check_order(order, "order") if order is not None else firing(engine)
        harmonic = torque_harmonic(engine, order)
        torque_note = (
            f"order {order:g} torque from engine.harmonics"
            if harmonic.given
            else f"no engine.harmonics entry for order {order:g}: unit torque 1 N·m (0-peak)"
        )
        notes = held_flat(harmonic, rpm_range) + idle_note(engine, rpm_range)
    inside, outside = operating_points(engine, rpm_range)
    if outside:
        notes.append(
            f"operating points outside {rpm_range[0]:g}-{rpm_range[1]:g} rpm, not shown: "
            f"{', '.join(f'{r:g}' for r in outside)} rpm"
        )
    if damping is None:
        from ..analysis.orders import DEFAULT_DAMPING

        damping = config_damping(loaded) if loaded is not None else DEFAULT_DAMPING
    variants = []
    rows = couplings or [()] * len(modals)
    builders = operating or [None] * len(modals)
    for modal, dmf, read, build in zip(modals, dmf_flags, rows, builders, strict=True):
        response, ratio, drag, variant_notes = _one_variant(
            loaded, modal, damping, harmonic, rpm_range, points, build
        )
        name = variant_name(loaded, dmf)
        variants.append(order_variant(name, response, ratio, drag, inside, variant_notes, read))
    if any(v.drag for v in variants):
        notes.append(LINEAR_DRAG_NOTE)
    system = modals[0].system
    plain = has_sources(loaded) and loaded.config.engine is None  # type: ignore[union-attr]
    return OrderRattle(
        system.name,
        dict(system.roles),
        float(order),
        0.0 if has_sources(loaded) else firing(engine),
        note,
        torque_note,
        None if plain else engine.idle_rpm,
        tuple(inside),
        tuple(notes),
        tuple(variants),
    )


def variant_name(loaded: LoadedConfig | None, dmf: bool) -> str:
    """'DMF' or 'SMF' (the flywheel variants); a config with ``sources:`` and no ``dmf:``
    section has one model, named 'model'."""
    if dmf:
        return "DMF"
    if has_sources(loaded) and loaded.config.dmf is None:  # type: ignore[union-attr]
        return "model"
    return "SMF"


def idle_note(engine: Engine, rpm_range: tuple[float, float]) -> list[str]:
    """The note on the idle operating point when ``engine.idle`` applies inside ``rpm_range``
    (:func:`.operating.idle_problem`)."""
    idle = engine.idle
    if idle is None or rpm_range[0] > engine.idle_rpm:
        return []
    return [
        f"at and below idle_rpm {engine.idle_rpm:g} rpm the engine idles (engine.idle, as the "
        f"idle scenario of simulate): order torque × {idle.harmonic_scale:g}, staged springs at "
        f"the stage of {idle.mean_torque:g} N·m"
    ]


def held_flat(harmonic: TorqueHarmonic, rpm_range: tuple[float, float]) -> list[str]:
    """Notes for the parts of ``rpm_range`` [rpm] where a harmonic's torque table is held at
    its end values (:meth:`TorqueHarmonic.at` extrapolates flat); none for a constant."""
    if not harmonic.given or harmonic.rpm.size < 2:
        return []
    lo, hi = rpm_range
    first, last = float(harmonic.rpm[0]), float(harmonic.rpm[-1])
    name = f"engine.harmonics order {harmonic.order:g}"
    notes = []
    if lo < first:
        notes.append(
            f"{name}: the table starts at {first:g} rpm; below it the torque is held at "
            f"{harmonic.torque[0]:g} N·m ({lo:g}-{first:g} rpm)"
        )
    if hi > last:
        notes.append(
            f"{name}: the table ends at {last:g} rpm; above it the torque is held at "
            f"{harmonic.torque[-1]:g} N·m ({last:g}-{hi:g} rpm)"
        )
    return notes


def operating_points(
    engine: Engine, rpm_range: tuple[float, float]
) -> tuple[list[float], list[float]]:
    """The engine's operating speeds [rpm] inside ``rpm_range`` (ends included), and outside."""
    lo, hi = rpm_range
    inside = [r for r in engine.operating_rpm if lo <= r <= hi]
    return inside, [r for r in engine.operating_rpm if not lo <= r <= hi]

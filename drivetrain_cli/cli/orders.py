"""`orders`: forced response to an engine order across speed, and rattle risk (paper Sec 3.1)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated, Any

import numpy as np
import typer

from ..config import LoadedConfig, load
from ..config.schema import Engine
from ..errors import ConfigError
from ..report.export import Outputs, csv_bytes, figure_bytes
from .common import (
    ConfigArg,
    DmfOpt,
    EngagedOpt,
    JsonOpt,
    NoPlotsOpt,
    OptionError,
    OutOpt,
    ReducedOpt,
    Run,
    check_points,
    damping_model,
    finish,
    guarded,
    output_folder,
    prepare,
    rich_console,
    variant_tags,
)
from .engine import RpmOpt, check_order, engine_of, firing, parse_rpm, torque_harmonic

if TYPE_CHECKING:
    from ..analysis.orders import OrderResponse, TorqueHarmonic
    from ..model import System


def orders(
    config: ConfigArg,
    order: Annotated[
        float | None,
        typer.Option(
            "--order", help="engine order (default: the firing order, cylinders/2 for 4-stroke)"
        ),
    ] = None,
    rpm: RpmOpt = None,
    points: Annotated[int, typer.Option("--points", help="speeds on the grid")] = 400,
    engaged: EngagedOpt = None,
    dmf: DmfOpt = False,
    reduced: ReducedOpt = False,
    compare_dmf: Annotated[
        bool, typer.Option("--compare-dmf", help="SMF and DMF on one plot (JSON: smf, dmf)")
    ] = False,
    out: OutOpt = None,
    as_json: JsonOpt = False,
    no_plots: NoPlotsOpt = False,
) -> None:
    """Forced response to an engine order across speed, and rattle risk (paper Sec. 3.1, Fig 3)."""
    with guarded():
        if compare_dmf and dmf:
            raise OptionError(
                "--compare-dmf runs the SMF and the DMF side by side; drop --dmf", option="--dmf"
            )
        loaded = load(config)
        engine, _ = engine_of(loaded)
        span = (engine.idle_rpm, engine.max_rpm) if rpm is None else parse_rpm(rpm, positive=True)
        check_points(points)
        variants = [False, True] if compare_dmf else [dmf]
        systems = [prepare(config, engaged=engaged, dmf=d, reduced=reduced)[1] for d in variants]
        run = orders_run(loaded, systems, variants, order, span, points, plots=not no_plots)
        tags = variant_tags(engaged, dmf and not compare_dmf, reduced)
        folder = output_folder(out, loaded.name, *tags, "smf-vs-dmf" if compare_dmf else "")
        finish(run.outputs, folder, run.payload, as_json, run.show)


def rattle_dofs(loaded: LoadedConfig, system: System) -> tuple[str, str]:
    """Engine and gearbox DOFs of the ratio criterion: ``rattle:`` or the model's roles."""
    spec = loaded.config.rattle
    chosen = {}
    for role in ("engine", "gearbox"):
        name = getattr(spec, role) if spec is not None else None
        field = f"rattle.{role}"
        if name is None:
            name = system.roles.get(role)
            field = f"network.roles.{role}"
        if not name:
            raise loaded.locate(
                ConfigError(f"no {role} DOF for the rattle criterion; set rattle.{role}")
            )
        if name not in system.dofs:
            raise loaded.locate(
                ConfigError(
                    f"{name!r} is not a DOF of {system.name}; DOFs: {', '.join(system.dofs)}",
                    field=field,
                )
            )
        chosen[role] = name
    return chosen["engine"], chosen["gearbox"]


def _one_variant(
    loaded: LoadedConfig, system: System, harmonic: TorqueHarmonic, rpm_range, points
) -> tuple[OrderResponse, Any, tuple, list[str]]:
    from ..analysis import solve_modes
    from ..analysis.orders import OrderProblem, order_response
    from ..analysis.rattle import drag_rattle, ratio_rattle
    from ..config.network_staged import pendulum_absorbers

    excitation = system.roles.get("engine") or system.dofs[0]
    pendulums = pendulum_absorbers(loaded.config.network)
    damping = damping_model(loaded, None)
    problem = OrderProblem(solve_modes(system), harmonic, excitation, damping, pendulums)
    response = order_response(problem, np.linspace(*rpm_range, points))
    engine, gearbox = rattle_dofs(loaded, system)
    ratio = ratio_rattle(response, engine, gearbox)
    notes: list[str] = []
    drags = loaded.config.rattle.drag_torques if loaded.config.rattle else {}
    usable = {g: t for g, t in drags.items() if g in system.dofs}
    skipped = [g for g in drags if g not in system.dofs]
    if skipped:
        notes.append(f"drag torques of {', '.join(skipped)} skipped: not DOFs of {system.name}")
    drag: tuple = ()
    if not drags:
        notes.append("no drag torques in 'rattle:': acceleration-ratio criterion only")
    elif not harmonic.given:
        notes.append(
            "the drag-torque criterion needs the order's torque amplitude (engine.harmonics); "
            "acceleration-ratio criterion only"
        )
    elif usable:
        drag = drag_rattle(response, usable)
    return response, ratio, drag, notes


def orders_run(
    loaded: LoadedConfig,
    systems: list[System],
    dmf_flags: list[bool],
    order: float | None,
    rpm_range: tuple[float, float],
    points: int = 400,
    plots: bool = True,
) -> Run:
    """Accelerations, rattle ranges and drag-torque margins for one order, per model variant."""
    engine, note = engine_of(loaded)
    order = check_order(order, "--order") if order is not None else firing(engine)
    harmonic = torque_harmonic(engine, order)
    torque_note = (
        f"order {order:g} torque from engine.harmonics"
        if harmonic.given
        else f"no engine.harmonics entry for order {order:g}: unit torque 1 N·m (0-peak)"
    )
    notes = held_flat(harmonic, rpm_range)
    inside, outside = operating_points(engine, rpm_range)
    if outside:
        notes.append(
            f"operating points outside {rpm_range[0]:g}-{rpm_range[1]:g} rpm, not shown: "
            f"{', '.join(f'{r:g}' for r in outside)} rpm"
        )
    shown = engine.model_copy(update={"operating_rpm": inside})  # the points the run covers
    results = [_one_variant(loaded, s, harmonic, rpm_range, points) for s in systems]
    names = ["DMF" if d else "SMF" for d in dmf_flags]
    outputs = Outputs()
    payloads = {}
    for name, system, (response, ratio, drag, variant_notes) in zip(
        names, systems, results, strict=True
    ):
        columns: dict[str, Any] = {
            "rpm": response.rpm,
            "frequency_hz": response.frequency_hz,
            "torque_Nm_0pk": response.torque,
        }
        for dof in system.dofs:
            columns[f"accel_{dof} [rad/s^2 0-pk]"] = response.magnitude(dof)
        columns[f"ratio_{ratio.gearbox}/{ratio.engine} [-]"] = ratio.ratio
        columns["rattle_ratio"] = [int(r > 1.0) for r in ratio.ratio]
        for d in drag:
            columns[f"inertia_torque_{d.gear} [N*m]"] = d.inertia_torque
            columns[f"rattle_drag_{d.gear}"] = [int(t > d.drag_torque) for t in d.inertia_torque]
        suffix = f"_{name.lower()}" if len(systems) > 1 else ""
        outputs.add(f"orders{suffix}.csv", csv_bytes(columns))
        payloads[name.lower()] = {
            "order": float(order),
            "rpm": response.rpm,
            "acceleration": {dof: response.magnitude(dof) for dof in system.dofs},
            "rattle_ranges": [[lo, hi] for lo, hi in ratio.ranges],
            "notes": [*notes, *variant_notes],
        }
    if plots:
        from ..report.plots.orders import orders_figure

        variants = [(n, r[0], r[1], r[2]) for n, r in zip(names, results, strict=True)]
        figure = orders_figure(
            systems[0].name,
            systems[0].roles,
            engine.idle_rpm,
            shown.operating_rpm,
            variants,
            torque_note,
        )
        outputs.add("orders.png", figure_bytes(figure))
    payload = payloads[names[0].lower()] if len(systems) == 1 else payloads

    def show() -> None:
        _show_orders(loaded, shown, note, torque_note, names, systems, results, order)
        for line in notes:
            rich_console().print(f"note: {line}")

    return Run(outputs, payload, show)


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


def _ranges_text(ranges) -> str:
    return ", ".join(f"{lo:.0f}-{hi:.0f} rpm" for lo, hi in ranges) or "none"


def _show_orders(loaded, engine, note, torque_note, names, systems, results, order) -> None:
    from ..report.tables import table

    console = rich_console()
    firing_order = firing(engine)
    console.print(f"{note}; order {order:g} (firing engine order {firing_order:g}); {torque_note}")
    rows: dict[str, list] = {"model": [], "criterion": [], "rattle ranges": []}
    for name, (_, ratio, drag, notes) in zip(names, results, strict=True):
        rows["model"].append(name)
        rows["criterion"].append(f"|θ̈_{ratio.gearbox}| > |θ̈_{ratio.engine}| (paper Sec. 3.1)")
        rows["rattle ranges"].append(_ranges_text(ratio.ranges))
        for d in drag:
            rows["model"].append(name)
            rows["criterion"].append(f"I·|θ̈_{d.gear}| > T_drag = {d.drag_torque:g} N·m")
            rows["rattle ranges"].append(_ranges_text(d.ranges))
        for line in notes:
            console.print(f"[dim]{name}: {line}[/dim]")
    console.print(table(f"{systems[0].name}: rattle risk, order {order:g}", rows))
    points = list(engine.operating_rpm)  # those inside the speed range
    for name, system, (response, ratio, _, _) in zip(names, systems, results, strict=True):
        if not points:
            break
        at = {r: response.problem.acceleration(r)[:, 0] for r in points}
        view: dict[str, list] = {"rpm": points, "f [Hz]": [order * r / 60.0 for r in points]}
        for dof in (ratio.engine, ratio.gearbox):
            j = system.index(dof)
            view[f"|θ̈_{dof}| [rad/s²]"] = [float(np.abs(at[r][j])) for r in points]
        view["ratio [-]"] = [
            float(abs(at[r][system.index(ratio.gearbox)]) / abs(at[r][system.index(ratio.engine)]))
            for r in points
        ]
        console.print(table(f"{name}: at the operating points", view))

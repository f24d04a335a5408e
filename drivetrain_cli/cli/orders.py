"""`campbell` and `orders`: engine orders against the driveline's modes, and rattle risk.

Also the amplitude mode of `clutch-sweep` (:func:`clutch_amplitude`): the clutch's effective
stiffness from its vibration amplitude, and the self-consistent amplitude at the operating point.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from ..config import LoadedConfig, load
from ..config.schema import Engine
from ..errors import ConfigError
from ..report.export import Outputs, csv_bytes
from .common import (
    ConfigArg,
    DmfOpt,
    EngagedOpt,
    JsonOpt,
    NoPlotsOpt,
    OutOpt,
    ReducedOpt,
    Run,
    finish,
    guarded,
    output_folder,
    prepare,
    variant_tags,
)

if TYPE_CHECKING:
    from ..analysis.orders import OrderResponse, TorqueHarmonic
    from ..model import System

OrdersOpt = Annotated[
    str | None,
    typer.Option(
        "--orders",
        help="engine orders, e.g. 1,2,4 (default: 1, firing, 2x firing, harmonics' orders)",
    ),
]
RpmOpt = Annotated[
    str | None,
    typer.Option("--rpm", help="speed range LO:HI in rpm (campbell: 0:max, orders: idle:max)"),
]


def parse_orders(text: str) -> list[float]:
    """'1,2,4' → [1.0, 2.0, 4.0]; every order > 0."""
    try:
        values = [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise ConfigError(f"--orders must be numbers separated by commas, got {text!r}") from None
    if not values or any(not (math.isfinite(v) and v > 0.0) for v in values):
        raise ConfigError(f"--orders must be finite numbers > 0, got {text!r}")
    return values


def parse_span(text: str, option: str, unit: str | None = None) -> tuple[float, float, int | None]:
    """'LO:HI' or 'LO:HI:N' → (lo, hi, n); with ``unit`` (a dimension) values may carry units."""
    from ..units import UnitError, parse_quantity

    parts = text.split(":")
    if len(parts) not in (2, 3):
        raise ConfigError(f"{option} must be LO:HI or LO:HI:N, got {text!r}")
    try:
        lo, hi = (parse_quantity(p, unit) if unit else float(p) for p in parts[:2])
        n = int(parts[2]) if len(parts) == 3 else None
    except (UnitError, ValueError) as exc:
        raise ConfigError(f"{option}: cannot read {text!r} ({exc})") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and 0.0 <= lo < hi) or (
        n is not None and n < 2
    ):
        raise ConfigError(f"{option} needs 0 <= LO < HI (and N >= 2), got {text!r}")
    return lo, hi, n


def engine_of(loaded: LoadedConfig) -> tuple[Engine, str]:
    """The config's engine, or the schema's default one, and a note saying which."""
    if loaded.config.engine is not None:
        e = loaded.config.engine
        return e, f"{e.cylinders}-cylinder {e.strokes}-stroke engine"
    return Engine(), "no 'engine:' section: assuming a 4-cylinder four-stroke, 800-6000 rpm"


def firing(engine: Engine) -> float:
    from ..analysis.orders import firing_order

    return firing_order(engine.cylinders, engine.strokes)


def default_orders(engine: Engine) -> list[float]:
    """Order 1 (unbalance, cylinder-to-cylinder scatter), the firing order and twice it, plus
    every order the config gives a torque harmonic for."""
    fo = firing(engine)
    return sorted({1.0, fo, 2.0 * fo, *(h.order for h in engine.harmonics)})


def torque_harmonic(engine: Engine, order: float) -> TorqueHarmonic:
    """The config's 0-peak torque of ``order`` [N·m], or a unit 1 N·m marked as not given."""
    import numpy as np

    from ..analysis.orders import TorqueHarmonic

    for h in engine.harmonics:
        if math.isclose(h.order, order, rel_tol=1e-9):
            if h.table is not None:
                rows = np.array(h.table, dtype=float)
                return TorqueHarmonic(order, rows[:, 0], rows[:, 1])
            assert h.amplitude is not None
            return TorqueHarmonic.constant(order, h.amplitude)
    return TorqueHarmonic.constant(order, 1.0, given=False)


def campbell(
    config: ConfigArg,
    orders: OrdersOpt = None,
    rpm: RpmOpt = None,
    engaged: EngagedOpt = None,
    dmf: DmfOpt = False,
    reduced: ReducedOpt = False,
    out: OutOpt = None,
    as_json: JsonOpt = False,
    no_plots: NoPlotsOpt = False,
) -> None:
    """Campbell diagram: modes against engine orders, and the critical speeds (rpm)."""
    with guarded():
        loaded, system = prepare(config, engaged=engaged, dmf=dmf, reduced=reduced)
        engine, _ = engine_of(loaded)
        span = parse_span(rpm, "--rpm") if rpm else (0.0, engine.max_rpm, None)
        chosen = parse_orders(orders) if orders else None
        run = campbell_run(loaded, system, chosen, (span[0], span[1]), plots=not no_plots)
        folder = output_folder(out, loaded.name, *variant_tags(engaged, dmf, reduced))
        finish(run.outputs, folder, run.payload, as_json, run.show)


def region(engine: Engine, rpm: float) -> str:
    if rpm < engine.idle_rpm:
        return "below idle"
    return "above max" if rpm > engine.max_rpm else "operating range"


def campbell_run(
    loaded: LoadedConfig,
    system: System,
    orders: list[float] | None = None,
    rpm_range: tuple[float, float] | None = None,
    plots: bool = True,
) -> Run:
    """Critical speeds N = 60·f_n/order of every elastic mode inside ``rpm_range`` [rpm]."""
    from ..analysis import solve_modes
    from ..analysis.orders import critical_speeds

    engine, note = engine_of(loaded)
    orders = orders or default_orders(engine)
    lo, hi = rpm_range or (0.0, engine.max_rpm)
    modal = solve_modes(system)
    found = critical_speeds(modal, orders, (lo, hi))
    columns: dict[str, Any] = {
        "mode": [c.mode for c in found],
        "description": [c.description for c in found],
        "frequency_hz": [c.frequency_hz for c in found],
        "order": [c.order for c in found],
        "rpm": [c.rpm for c in found],
        "region": [region(engine, c.rpm) for c in found],
    }
    outputs = Outputs()
    outputs.add("campbell.csv", csv_bytes(columns))
    if plots:
        from ..report.export import figure_bytes
        from ..report.plots.orders import Crossing, campbell_figure

        elastic = [
            (float(modal.frequencies_hz[k]), modal.descriptions[k])
            for k in range(modal.n_rigid, modal.omega.size)
        ]
        marks = [Crossing(c.rpm, c.frequency_hz, f"{c.rpm:.0f}") for c in found]
        figure = campbell_figure(
            elastic,
            orders,
            (lo, hi),
            (engine.idle_rpm, engine.max_rpm),
            list(engine.operating_rpm),
            marks,
            f"{system.name}: Campbell diagram (firing order {firing(engine):g})",
        )
        outputs.add("campbell.png", figure_bytes(figure))
    payload = {
        "orders": orders,
        "rpm_range": [lo, hi],
        "critical_speeds": [
            {
                "mode": c.mode,
                "description": c.description,
                "frequency_hz": c.frequency_hz,
                "order": c.order,
                "rpm": c.rpm,
            }
            for c in found
        ],
    }

    def show() -> None:
        from rich.console import Console

        from ..report.tables import table

        console = Console()
        console.print(
            f"{note}; firing order {firing(engine):g}; idle {engine.idle_rpm:g} rpm, "
            f"max {engine.max_rpm:g} rpm; orders {', '.join(f'{o:g}' for o in orders)}"
        )
        view = dict(columns)
        view["rpm"] = [round(r, 1) for r in columns["rpm"]]
        console.print(
            table(f"{system.name}: critical speeds in {lo:g}-{hi:g} rpm (elastic modes)", view)
        )

    return Run(outputs, payload, show)


def orders(
    config: ConfigArg,
    order: Annotated[
        float | None, typer.Option("--order", help="engine order (default: the firing order)")
    ] = None,
    rpm: RpmOpt = None,
    points: Annotated[int, typer.Option("--points", min=2, help="speeds on the grid")] = 400,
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
        loaded = load(config)
        engine, _ = engine_of(loaded)
        span = parse_span(rpm, "--rpm") if rpm else (engine.idle_rpm, engine.max_rpm, None)
        if span[0] <= 0.0:
            raise ConfigError("--rpm needs LO > 0 for a forced response")
        variants = [False, True] if compare_dmf else [dmf]
        systems = [prepare(config, engaged=engaged, dmf=d, reduced=reduced)[1] for d in variants]
        run = orders_run(
            loaded, systems, variants, order, (span[0], span[1]), points, plots=not no_plots
        )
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
    import numpy as np

    from ..analysis import solve_modes
    from ..analysis.orders import OrderProblem, order_response
    from ..analysis.rattle import drag_rattle, ratio_rattle
    from .core import damping_model

    excitation = system.roles.get("engine") or system.dofs[0]
    problem = OrderProblem(solve_modes(system), harmonic, excitation, damping_model(loaded, None))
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
    order = order if order is not None else firing(engine)
    if not (math.isfinite(order) and order > 0.0):
        raise ConfigError(f"--order must be > 0, got {order}")
    harmonic = torque_harmonic(engine, order)
    torque_note = (
        f"order {order:g} torque from engine.harmonics"
        if harmonic.given
        else f"no engine.harmonics entry for order {order:g}: unit torque 1 N·m (0-peak)"
    )
    results = [_one_variant(loaded, s, harmonic, rpm_range, points) for s in systems]
    names = ["DMF" if d else "SMF" for d in dmf_flags]
    outputs = Outputs()
    payloads = {}
    for name, system, (response, ratio, drag, _) in zip(names, systems, results, strict=True):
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
        }
    if plots:
        outputs.add("orders.png", _orders_figure(loaded, engine, names, results, torque_note))
    payload = payloads[names[0].lower()] if len(systems) == 1 else payloads

    def show() -> None:
        _show_orders(loaded, engine, note, torque_note, names, systems, results, order)

    return Run(outputs, payload, show)


def _orders_figure(loaded, engine, names, results, torque_note) -> bytes:
    from ..report.export import figure_bytes
    from ..report.plots.orders import AccelCurve, Band, order_response_figure

    curves, ratios, bands, drags = [], [], [], []
    styles = {"SMF": "-", "DMF": "--"}
    colors = {"SMF": "tab:red", "DMF": "tab:blue"}
    compare = len(names) > 1
    for name, (response, ratio, drag, _) in zip(names, results, strict=True):
        tag = f"{name} " if compare else ""
        for dof in response.problem.dofs:
            main = dof in (ratio.engine, ratio.gearbox)
            if compare and not main:
                continue
            label = f"{tag}{dof}" + (
                " (engine)" if dof == ratio.engine else " (gearbox)" if dof == ratio.gearbox else ""
            )
            role = "tab:blue" if dof == ratio.engine else "tab:orange"
            curves.append(
                AccelCurve(
                    label,
                    response.rpm,
                    response.magnitude(dof),
                    styles[name],
                    main,
                    role if main else None,
                )
            )
        ratios.append(
            AccelCurve(
                f"{tag}{ratio.gearbox}/{ratio.engine}",
                response.rpm,
                ratio.ratio,
                styles[name],
                color=colors[name],
            )
        )
        bands += [Band(lo, hi, f"{tag}rattle (ratio > 1)", colors[name]) for lo, hi in ratio.ranges]
        drags += [
            (
                AccelCurve(f"{tag}{d.gear}: I·|θ̈|", response.rpm, d.inertia_torque, styles[name]),
                d.drag_torque,
            )
            for d in drag
        ]
    order = results[0][0].problem.harmonic.order
    title = f"{loaded.name}: order {order:g} response" + (", SMF vs DMF" if compare else "")
    figure = order_response_figure(
        curves,
        ratios,
        bands,
        engine.idle_rpm,
        list(engine.operating_rpm),
        title,
        torque_note,
        drags or None,
    )
    return figure_bytes(figure)


def _ranges_text(ranges) -> str:
    return ", ".join(f"{lo:.0f}-{hi:.0f} rpm" for lo, hi in ranges) or "none"


def _show_orders(loaded, engine, note, torque_note, names, systems, results, order) -> None:
    import numpy as np
    from rich.console import Console

    from ..report.tables import table

    console = Console()
    console.print(f"{note}; order {order:g} (firing order {firing(engine):g}); {torque_note}")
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
    console.print(table(f"{loaded.name}: rattle risk, order {order:g}", rows))
    points = list(engine.operating_rpm)
    for name, system, (response, ratio, _, _) in zip(names, systems, results, strict=True):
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


# --- clutch effective stiffness from amplitude ----------------------------------------------


def clutch_amplitude(
    config: Path,
    amplitude: str,
    mean_torque: str,
    *,
    reduced: bool = False,
    engaged: str | None = None,
    dmf: bool = False,
    measured: float | None = None,
    out: Path | None = None,
    as_json: bool = False,
    no_plots: bool = False,
) -> None:
    """`clutch-sweep --amplitude A1:A2[:N] --mean-torque T`: k_share(A), k_eq(A), frequencies,
    and the self-consistent amplitude at the operating point. Call inside ``guarded()``."""
    from ..units import UnitError, parse_quantity

    loaded = load(config)
    if dmf:
        raise ConfigError(
            "--amplitude sweeps the multi-stage clutch of the SMF driveline; drop --dmf"
        )
    lo, hi, n = parse_span(amplitude, "--amplitude", "angle")
    if lo <= 0.0:
        raise ConfigError("--amplitude needs LO > 0 (the grid is logarithmic)")
    try:
        tm = parse_quantity(mean_torque, "torque")
    except UnitError as exc:
        raise ConfigError(f"--mean-torque: {exc}") from None
    if not math.isfinite(tm):
        raise ConfigError(f"--mean-torque must be finite, got {mean_torque!r}")
    run = clutch_amplitude_run(
        loaded, (lo, hi, n or 60), tm, reduced, engaged, measured, plots=not no_plots
    )
    folder = output_folder(out, loaded.name, *variant_tags(engaged, False, reduced), "clutch-sweep")
    finish(run.outputs, folder, run.payload, as_json, run.show)


def clutch_curve_of(loaded: LoadedConfig):
    """The config's multi-stage clutch (paper Fig 9) as a :class:`ClutchCurve`."""
    import numpy as np

    from ..model.clutch import ClutchCurve

    tm = loaded.config.transmission
    if tm is None or tm.clutch.stages is None:
        raise loaded.locate(
            ConfigError(
                "the amplitude sweep needs a multi-stage clutch: transmission.clutch.stages",
                field="transmission.clutch",
            )
        )
    stages = tm.clutch.stages
    return ClutchCurve(
        np.array([s.stiffness for s in stages]),
        np.array([s.end_angle for s in stages[:-1]]),
        tuple(s.label for s in stages),
    )


def clutch_system_factory(loaded: LoadedConfig, engaged: str | None, reduced: bool):
    """k [N·m/rad] → the model with that clutch stiffness; and the clutch's two DOF names."""
    from ..model import Shaft, assemble
    from ..model.variants import with_stiffness

    network = loaded.network(engaged=engaged)
    clutch = [c for c in network.couplings if isinstance(c, Shaft) and c.group == "clutch spring"]
    if len(clutch) != 1:
        raise ConfigError("the model needs exactly one shaft in group 'clutch spring'")
    ends = (clutch[0].a, clutch[0].b)

    def system_for(k: float) -> System:
        changed = with_stiffness(network, "clutch spring", k)
        if not reduced:
            return assemble(changed)
        from ..analysis.reduction import reduce_network

        return reduce_network(changed).reduced

    return system_for, ends


def clutch_amplitude_run(
    loaded: LoadedConfig,
    grid: tuple[float, float, int],
    mean_torque: float,
    reduced: bool = False,
    engaged: str | None = None,
    measured: float | None = None,
    plots: bool = True,
) -> Run:
    """Stage the amplitude sweep (CSV, PNG) and the self-consistent fixed points."""
    import numpy as np

    from ..analysis.clutch import amplitude_sweep, self_consistent_amplitude
    from .core import damping_model

    curve = clutch_curve_of(loaded)
    system_for, ends = clutch_system_factory(loaded, engaged, reduced)
    A = np.geomspace(grid[0], grid[1], grid[2])
    sweep = amplitude_sweep(curve, mean_torque, A, system_for, ends)
    engine, _ = engine_of(loaded)
    fo = firing(engine)
    harmonic = torque_harmonic(engine, fo)
    operating = engine.operating_rpm[0] if engine.operating_rpm else None
    fixed: tuple = ()
    point_note = ""
    if operating is None or not harmonic.given:
        point_note = (
            f"no torque harmonic for the firing order {fo:g} in engine.harmonics: "
            "no self-consistent amplitude"
        )
    else:
        torque = float(harmonic.at(operating))
        f_exc = fo * operating / 60.0
        excitation = system_for(float(curve.stiffness[-1])).roles.get("engine", ends[0])
        fixed = self_consistent_amplitude(
            curve,
            mean_torque,
            torque,
            f_exc,
            system_for,
            ends,
            excitation,
            damping_model(loaded, None),
        )
        point_note = (
            f"operating point {operating:g} rpm: order {fo:g} at {f_exc:g} Hz, "
            f"{torque:g} N·m 0-peak at {excitation}"
        )
    labels = list(curve.labels)
    columns: dict[str, Any] = {"amplitude_rad": A, "amplitude_deg": np.degrees(A)}
    for j, lab in enumerate(labels):
        columns[f"share_stage_{lab} [-]"] = sweep.shares[j]
    columns["k_share [N*m/rad]"] = sweep.stiffness_share
    columns["k_df [N*m/rad]"] = sweep.stiffness_df
    columns["f_clutch_share_hz"] = sweep.frequency_share_hz
    columns["f_clutch_df_hz"] = sweep.frequency_df_hz
    outputs = Outputs()
    outputs.add("clutch_amplitude.csv", csv_bytes(columns))
    fp_rows = [_fixed_row(p, labels, measured) for p in fixed]
    if fp_rows:
        outputs.add("clutch_fixed_points.csv", csv_bytes(_fixed_view(fp_rows)))
    if plots:
        from ..report.export import figure_bytes
        from ..report.plots.clutch import amplitude_figure

        bounds = np.concatenate([curve.transitions, -curve.transitions])
        edges = sorted({float(abs(b - sweep.mean_angle)) for b in bounds})
        figure = amplitude_figure(
            A,
            {
                "time share Σx_j·k_j": sweep.stiffness_share,
                "describing function": sweep.stiffness_df,
            },
            {"time share": sweep.frequency_share_hz, "describing function": sweep.frequency_df_hz},
            [(lab, float(k)) for lab, k in zip(labels, curve.stiffness, strict=True)],
            edges,
            measured,
            [(p.method, p.amplitude, p.frequency_hz) for p in fixed],
            f"{loaded.name}: clutch at mean torque {mean_torque:g} N·m "
            f"(δ_m = {np.degrees(sweep.mean_angle):.3g}°)",
        )
        outputs.add("clutch_amplitude.png", figure_bytes(figure))
    payload = {
        "mean_torque": mean_torque,
        "mean_angle": sweep.mean_angle,
        "amplitude": A,
        "shares": {lab: sweep.shares[j] for j, lab in enumerate(labels)},
        "stiffness_share": sweep.stiffness_share,
        "stiffness_df": sweep.stiffness_df,
        "frequency_share_hz": sweep.frequency_share_hz,
        "frequency_df_hz": sweep.frequency_df_hz,
        "measured_hz": measured,
        "fixed_points": fp_rows,
    }

    def show() -> None:
        from rich.console import Console

        from ..report.tables import table

        console = Console()
        pick = np.unique(np.linspace(0, A.size - 1, min(A.size, 12)).round().astype(int))
        view: dict[str, list] = {"A [deg]": [float(np.degrees(A[i])) for i in pick]}
        for j, lab in enumerate(labels):
            view[f"x_{lab}"] = [float(sweep.shares[j, i]) for i in pick]
        view["k_share"] = [float(sweep.stiffness_share[i]) for i in pick]
        view["k_df"] = [float(sweep.stiffness_df[i]) for i in pick]
        view["f_share [Hz]"] = [float(sweep.frequency_share_hz[i]) for i in pick]
        view["f_df [Hz]"] = [float(sweep.frequency_df_hz[i]) for i in pick]
        console.print(
            table(
                f"{loaded.name}: clutch stiffness [N·m/rad] against amplitude A (0-peak), "
                f"T_m = {mean_torque:g} N·m, δ_m = {np.degrees(sweep.mean_angle):.4g}°; "
                "x_j: time share of stage j",
                view,
            )
        )
        console.print(point_note)
        if fp_rows:
            console.print(
                table(
                    "self-consistent amplitudes (every branch)"
                    + (f", beside measured {measured:g} Hz" if measured else ""),
                    dict(zip(_FIXED_HEADS, _fixed_view(fp_rows).values(), strict=True)),
                )
            )

    return Run(outputs, payload, show)


_FIXED_KEYS = (
    "method",
    "amplitude_deg",
    "stiffness",
    "frequency_hz",
    "minus_measured_hz",
    "stable",
    "shares",
)
_FIXED_HEADS = (
    "method",
    "A [deg]",
    "k [N·m/rad]",
    "f_clutch [Hz]",
    "f - measured [Hz]",
    "branch",
    "stage shares",
)


def _fixed_view(rows: list[dict[str, Any]]) -> dict[str, list]:
    """Columns of the fixed-point table (CSV and terminal)."""
    view = {k: [r[k] for r in rows] for k in _FIXED_KEYS}
    view["stable"] = ["stable" if s else "unstable" for s in view["stable"]]
    view["minus_measured_hz"] = [
        float("nan") if v is None else v for v in view["minus_measured_hz"]
    ]
    return view


def _fixed_row(p, labels: list[str], measured: float | None) -> dict[str, Any]:
    return {
        "method": p.method,
        "amplitude_rad": p.amplitude,
        "amplitude_deg": math.degrees(p.amplitude),
        "stiffness": p.stiffness,
        "frequency_hz": p.frequency_hz,
        "minus_measured_hz": p.frequency_hz - measured if measured is not None else None,
        "stable": p.stable,
        "shares": " ".join(
            f"{lab}:{x:.3f}" for lab, x in zip(labels, p.shares, strict=True) if x > 0.0
        ),
        "share_by_stage": dict(zip(labels, p.shares.tolist(), strict=True)),
    }


def register(app: typer.Typer) -> None:
    """Add this module's commands to ``app``."""
    app.command()(campbell)
    app.command()(orders)

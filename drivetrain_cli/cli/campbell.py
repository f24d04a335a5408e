"""`campbell`: the driveline's modes against engine orders, and the critical speeds."""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated, Any

import typer

from ..config import LoadedConfig
from ..config.schema import Engine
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
    finish,
    guarded,
    output_folder,
    prepare,
    rich_console,
    variant_tags,
)
from .engine import RpmOpt, check_order, default_orders, engine_of, firing, parse_rpm

if TYPE_CHECKING:
    from ..model import System

OrdersOpt = Annotated[
    list[str] | None,
    typer.Option(
        "--orders",
        help="engine orders, e.g. 1,2,4 or --orders 1 --orders 2 (repeat to add; default: 1, "
        "firing, 2x firing, the harmonics' orders)",
    ),
]


def parse_orders(texts: list[str]) -> list[float]:
    """['1,2', '4'] → [1.0, 2.0, 4.0]: every ``--orders`` given, in order, each in
    (0, MAX_ORDER]; an order named twice is kept once."""
    values: list[float] = []
    for text in texts:
        try:
            items = [float(v) for v in text.split(",") if v.strip()]
        except ValueError:
            raise OptionError(
                f"--orders must be numbers separated by commas, got {text!r}", option="--orders"
            ) from None
        if not items:
            raise OptionError(
                f"--orders needs at least one order, e.g. 1,2,4; got {text!r}", option="--orders"
            )
        for v in items:
            if check_order(v, "--orders") not in values:
                values.append(v)
    return values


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
        span = parse_rpm(rpm) if rpm is not None else (0.0, engine.max_rpm)
        chosen = parse_orders(orders) if orders else None
        run = campbell_run(loaded, system, chosen, span, plots=not no_plots)
        folder = output_folder(out, loaded.name, *variant_tags(engaged, dmf, reduced))
        finish(run.outputs, folder, run.payload, as_json, run.show)


def region(engine: Engine, rpm: float) -> str:
    """Where ``rpm`` [rpm] lies against the engine's idle and maximum speeds."""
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
    from ..config.network_staged import pendulum_absorbers

    found = critical_speeds(modal, orders, (lo, hi), pendulum_absorbers(loaded.config.network))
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
            [r for r in engine.operating_rpm if lo <= r <= hi],  # the axis spans lo-hi
            marks,
            f"{system.name}: Campbell diagram (firing engine order {firing(engine):g})",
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
        from ..report.tables import table

        console = rich_console()
        console.print(
            f"{note}; firing engine order {firing(engine):g}; idle {engine.idle_rpm:g} rpm, "
            f"max {engine.max_rpm:g} rpm; orders {', '.join(f'{o:g}' for o in orders)}"
        )
        view = {
            "mode": columns["mode"],
            "description": columns["description"],
            "frequency [Hz]": columns["frequency_hz"],
            "order": [f"{o:g}" for o in columns["order"]],
            "speed [rpm]": [f"{r:.0f}" for r in columns["rpm"]],
            "region": columns["region"],
        }
        console.print(
            table(f"{system.name}: critical speeds in {lo:g}-{hi:g} rpm (elastic modes)", view)
        )

    return Run(outputs, payload, show)

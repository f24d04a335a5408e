"""`orders`: forced response to an engine order across speed, and rattle risk (paper Sec 3.1)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated

import typer

from ..api import Driveline
from ..errors import OptionError
from ..report.export import csv_bytes
from ..studies.spans import check_points
from .common import Run, driveline, finish, guarded, output_folder, rich_console, variant_tags
from .engine import RpmOpt, parse_rpm
from .options import ConfigArg, DmfOpt, EngagedOpt, JsonOpt, NoPlotsOpt, OutOpt, ReducedOpt
from .views import results_run

if TYPE_CHECKING:
    from ..analysis.order_rattle import OrderRattle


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
    response_coupling: Annotated[
        list[str] | None,
        typer.Option(
            "--response-coupling",
            help="coupling whose torque [N·m] or mesh force [N] amplitude is read (repeat)",
        ),
    ] = None,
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
        d = driveline(config, engaged=engaged, dmf=dmf, reduced=reduced, check=False)
        span = None if rpm is None else parse_rpm(rpm, positive=True)
        check_points(points)
        run = orders_run(
            d,
            order,
            span,
            points,
            compare_dmf,
            plots=not no_plots,
            response_coupling=response_coupling,
        )
        tags = variant_tags(engaged, dmf and not compare_dmf, reduced)
        folder = output_folder(out, d.name, *tags, "smf-vs-dmf" if compare_dmf else "")
        finish(run.outputs, folder, run.payload, as_json, run.show)


def orders_run(
    d: Driveline,
    order: float | None,
    rpm_range: tuple[float, float] | None,
    points: int = 400,
    compare_dmf: bool = False,
    plots: bool = True,
    response_coupling: list[str] | None = None,
) -> Run:
    """``orders.csv`` (``orders_smf/_dmf.csv`` side by side), ``orders.png``, the JSON document
    and the tables of :meth:`Driveline.orders`."""
    return orders_staged(d.orders(order, rpm_range, compare_dmf, points, response_coupling), plots)


def orders_staged(result: OrderRattle, plots: bool = True) -> Run:
    """``orders.csv`` (``orders_smf/_dmf.csv`` side by side), ``orders.png``, the JSON document
    and the tables of ``result``."""
    before = [result.summary] + [
        f"[dim]{v.name}: {line}[/dim]" for v in result.variants for line in v.notes
    ]

    def extra() -> None:
        console = rich_console()
        for v in result.variants if result.operating_rpm else ():
            console.print(v.operating_table(result.order))

    run = results_run(
        result,
        None,
        "orders.png",
        plots,
        before=before,
        after=[f"note: {line}" for line in result.notes],
        extra=extra,
    )
    for v in result.variants:
        suffix = f"_{v.name.lower()}" if len(result.variants) > 1 else ""
        run.outputs.add(f"orders{suffix}.csv", csv_bytes(v.columns()))
    return run

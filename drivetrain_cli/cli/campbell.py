"""`campbell`: the driveline's modes against engine orders, and the critical speeds."""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated

import typer

from ..api import Driveline
from ..errors import OptionError
from ..studies.engine import check_order
from .common import Run, driveline, finish, guarded, output_folder, variant_tags
from .engine import RpmOpt, parse_rpm
from .options import ConfigArg, DmfOpt, EngagedOpt, JsonOpt, NoPlotsOpt, OutOpt, ReducedOpt
from .views import results_run

if TYPE_CHECKING:
    from ..analysis.orders import CampbellDiagram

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
            if check_order(v, "orders") not in values:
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
        d = driveline(config, engaged=engaged, dmf=dmf, reduced=reduced)
        span = parse_rpm(rpm) if rpm is not None else None
        chosen = parse_orders(orders) if orders else None
        run = campbell_run(d, chosen, span, plots=not no_plots)
        folder = output_folder(out, d.name, *variant_tags(engaged, dmf, reduced))
        finish(run.outputs, folder, run.payload, as_json, run.show)


def campbell_run(
    d: Driveline,
    orders: list[float] | None = None,
    rpm_range: tuple[float, float] | None = None,
    plots: bool = True,
) -> Run:
    """``campbell.csv``/``.png``, the JSON document and the table of :meth:`Driveline.campbell`."""
    return campbell_staged(d.campbell(orders, rpm_range), plots)


def campbell_staged(result: CampbellDiagram, plots: bool = True) -> Run:
    """``campbell.csv``/``.png``, the JSON document and the table of ``result``."""
    return results_run(result, "campbell.csv", "campbell.png", plots, before=[result.summary])

"""`gears`: the modes of every gear (forward, R, N) in one table, figure and Campbell grid."""

from __future__ import annotations

from typing import Annotated

import typer

from ..api import Driveline
from ..report.export import figure_bytes
from .common import Run, driveline, finish, guarded, output_folder, variant_tags
from .options import ConfigArg, DmfOpt, JsonOpt, NoPlotsOpt, OutOpt, ReducedOpt
from .views import results_run

ModesOpt = Annotated[int, typer.Option("--modes", help="elastic modes listed per gear")]


def gears_run(
    d: Driveline,
    *,
    n_modes: int = 4,
    plots: bool = True,
) -> Run:
    """Every gear's modes, staged as gears.csv/png and campbell_gears.png with JSON and table."""
    result = d.gears(n_modes)
    run = results_run(result, "gears.csv", "gears.png", plots, before=[result.summary])
    if plots:
        run.outputs.add("campbell_gears.png", figure_bytes(result.campbell_plot()))
    return run


def gears(
    config: ConfigArg,
    n_modes: ModesOpt = 4,
    dmf: DmfOpt = False,
    reduced: ReducedOpt = False,
    out: OutOpt = None,
    as_json: JsonOpt = False,
    no_plots: NoPlotsOpt = False,
) -> None:
    """Modes of every gear (forward, R, N): surging and clutch modes, critical speeds."""
    with guarded():
        d = driveline(config, dmf=dmf, reduced=reduced, check=False)
        run = gears_run(d, n_modes=n_modes, plots=not no_plots)
        folder = output_folder(out, d.name, *variant_tags(None, dmf, reduced), "gears")
        finish(run.outputs, folder, run.payload, as_json, run.show)

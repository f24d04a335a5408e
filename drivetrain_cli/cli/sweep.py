"""`sweep`: natural frequencies over a 1-D or 2-D grid of any numeric config field.

The study (batched eigenproblems, modes tracked by MAC) is
:func:`drivetrain_cli.studies.sweep.parameter_sweep`; here are its options and its outputs.
"""

from __future__ import annotations

from typing import Annotated

import typer

from ..api import Driveline
from .common import Run, driveline, finish, guarded, output_folder, variant_tags
from .options import ConfigArg, DaskOpt, DmfOpt, EngagedOpt, JsonOpt, NoPlotsOpt, OutOpt, ReducedOpt
from .progress_bar import terminal_progress
from .spans import parse_sets
from .views import results_run

SetOpt = Annotated[
    list[str],
    typer.Option(
        "--set",
        help="PATH=LO:HI:N, a numeric config field as in the YAML with its range, e.g. "
        "transmission.clutch.stiffness=500:2000:100; values may carry units; repeat (twice) "
        "for a 2-D grid",
    ),
]


def sweep_run(
    d: Driveline,
    sets: list[str],
    *,
    log: bool = False,
    track: bool = True,
    plots: bool = True,
    dask: str | None = None,
) -> Run:
    """The sweep of 'PATH=LO:HI:N' texts ``sets``, staged as sweep.csv/png with its JSON
    document and table."""
    typed = parse_sets(d.loaded, sets, log)
    with terminal_progress():
        result = d.sweep(typed, log=log, track=track, dask=dask)
    return results_run(result, "sweep.csv", "sweep.png", plots, before=result.notes)


def sweep(
    config: ConfigArg,
    set_: SetOpt,
    log: Annotated[bool, typer.Option("--log", help="geometric spacing of every --set")] = False,
    no_track: Annotated[
        bool, typer.Option("--no-track", help="ascending frequencies, no tracking by MAC")
    ] = False,
    engaged: EngagedOpt = None,
    dmf: DmfOpt = False,
    reduced: ReducedOpt = False,
    dask: DaskOpt = None,
    out: OutOpt = None,
    as_json: JsonOpt = False,
    no_plots: NoPlotsOpt = False,
) -> None:
    """Natural frequencies over a 1-D or 2-D grid of config fields (batched, modes tracked)."""
    with guarded():
        d = driveline(config, engaged=engaged, dmf=dmf, reduced=reduced, check=False)
        run = sweep_run(
            d,
            set_,
            log=log,
            track=not no_track,
            plots=not no_plots,
            dask=dask,
        )
        folder = output_folder(out, d.name, *variant_tags(engaged, dmf, reduced), "sweep")
        finish(run.outputs, folder, run.payload, as_json, run.show)

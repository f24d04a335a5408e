"""`tolerance`: Monte Carlo spread of the natural frequencies from the ``tolerances:`` section."""

from __future__ import annotations

from typing import Annotated

import typer

from ..api import Driveline
from .common import Run, driveline, finish, guarded, output_folder, variant_tags
from .options import ConfigArg, DaskOpt, DmfOpt, EngagedOpt, JsonOpt, NoPlotsOpt, OutOpt, ReducedOpt
from .progress_bar import terminal_progress
from .views import results_run


def tolerance_run(
    d: Driveline,
    samples: int,
    seed: int,
    *,
    plots: bool = True,
    dask: str | None = None,
) -> Run:
    """The Monte Carlo study, staged as tolerance.csv/png with its JSON document and table."""
    with terminal_progress():
        result = d.tolerance(samples, seed, dask=dask)
    before = [s.text for s in result.spreads]
    return results_run(result, "tolerance.csv", "tolerance.png", plots, before=before)


def tolerance(
    config: ConfigArg,
    samples: Annotated[int, typer.Option("--samples", help="Monte Carlo samples")] = 10_000,
    seed: Annotated[int, typer.Option("--seed", help="random seed (same seed, same result)")] = 0,
    engaged: EngagedOpt = None,
    dmf: DmfOpt = False,
    reduced: ReducedOpt = False,
    dask: DaskOpt = None,
    out: OutOpt = None,
    as_json: JsonOpt = False,
    no_plots: NoPlotsOpt = False,
) -> None:
    """Monte Carlo spread of the natural frequencies under the config's tolerances."""
    with guarded():
        d = driveline(config, engaged=engaged, dmf=dmf, reduced=reduced, check=False)
        run = tolerance_run(
            d,
            samples,
            seed,
            plots=not no_plots,
            dask=dask,
        )
        folder = output_folder(out, d.name, *variant_tags(engaged, dmf, reduced), "tolerance")
        finish(run.outputs, folder, run.payload, as_json, run.show)

"""`sensitivity`: which stiffness or inertia moves each natural frequency (Fox & Kapoor 1968)."""

from __future__ import annotations

from typing import Annotated

import typer

from ..api import Driveline
from .common import Run, driveline, finish, guarded, output_folder, variant_tags
from .options import ConfigArg, DmfOpt, EngagedOpt, JsonOpt, NoPlotsOpt, OutOpt, ReducedOpt
from .views import results_run

ModesOpt = Annotated[
    int | None, typer.Option("--modes", help="lowest elastic modes to show (default: all)")
]


def sensitivity_run(
    d: Driveline,
    *,
    n_modes: int | None = None,
    plots: bool = True,
) -> Run:
    """Elasticities of every elastic mode, staged as sensitivity.csv/png with JSON and table."""
    result = d.sensitivity(n_modes)
    return results_run(result, "sensitivity.csv", "sensitivity.png", plots, after=result.summary)


def sensitivity(
    config: ConfigArg,
    n_modes: ModesOpt = None,
    engaged: EngagedOpt = None,
    dmf: DmfOpt = False,
    reduced: ReducedOpt = False,
    out: OutOpt = None,
    as_json: JsonOpt = False,
    no_plots: NoPlotsOpt = False,
) -> None:
    """Sensitivity of every natural frequency to every stiffness and inertia (elasticities)."""
    with guarded():
        d = driveline(config, engaged=engaged, dmf=dmf, reduced=reduced, check=False)
        run = sensitivity_run(d, n_modes=n_modes, plots=not no_plots)
        folder = output_folder(out, d.name, *variant_tags(engaged, dmf, reduced), "sensitivity")
        finish(run.outputs, folder, run.payload, as_json, run.show)

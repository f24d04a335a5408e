"""`sensitivity`: which stiffness or inertia moves each natural frequency (Fox & Kapoor 1968)."""

from __future__ import annotations

from typing import Annotated

import typer

from ..config import LoadedConfig, load
from ..studies.sensitivity import elasticities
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
    variant_tags,
)
from .views import results_run

ModesOpt = Annotated[
    int | None, typer.Option("--modes", help="lowest elastic modes to show (default: all)")
]


def sensitivity_run(
    loaded: LoadedConfig,
    *,
    engaged: str | None = None,
    dmf: bool = False,
    reduced: bool = False,
    n_modes: int | None = None,
    plots: bool = True,
) -> Run:
    """Elasticities of every elastic mode, staged as sensitivity.csv/png with JSON and table."""
    result = elasticities(loaded, engaged=engaged, dmf=dmf, reduced=reduced, n_modes=n_modes)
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
        loaded = load(config)
        run = sensitivity_run(
            loaded, engaged=engaged, dmf=dmf, reduced=reduced, n_modes=n_modes, plots=not no_plots
        )
        folder = output_folder(
            out, loaded.name, *variant_tags(engaged, dmf, reduced), "sensitivity"
        )
        finish(run.outputs, folder, run.payload, as_json, run.show)

"""`dmf`: single- against dual-mass flywheel (paper Sec 3.3, Table 5, Figs 7-8).

:func:`dmf_run` computes and stages everything the command writes, and `batch` runs it too;
`reproduce` calls :func:`dmf_results`, the computation alone.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated

import numpy as np
import typer

from ..api import Driveline
from ..config import LoadedConfig
from .common import (
    ConfigArg,
    EngagedOpt,
    FmaxOpt,
    FminOpt,
    JsonOpt,
    NoPlotsOpt,
    OutOpt,
    PointsOpt,
    ReducedOpt,
    Run,
    check_hz,
    driveline,
    finish,
    frf_grid,
    guarded,
    output_folder,
    results_run,
    variant_tags,
)
from .engine import firing_hz

if TYPE_CHECKING:
    from ..analysis.compare import DmfComparison


def dmf_results(
    loaded: LoadedConfig, engaged: str | None, reduced: bool, at_hz: float, grid: np.ndarray
) -> DmfComparison:
    """SMF and DMF models of the config, their named modes and TR_if (Table 5, Figs 7-8)."""
    return Driveline(loaded).variant(engaged=engaged, reduced=reduced).dmf(at_hz, grid)


def dmf(
    config: ConfigArg,
    reduced: ReducedOpt = False,
    at: Annotated[
        float | None,
        typer.Option("--at", help="summary frequency [Hz] (default: firing frequency)"),
    ] = None,
    engaged: EngagedOpt = None,
    fmin: FminOpt = None,
    fmax: FmaxOpt = None,
    points: PointsOpt = None,
    out: OutOpt = None,
    as_json: JsonOpt = False,
    no_plots: NoPlotsOpt = False,
) -> None:
    """Single- vs dual-mass flywheel: named modes, shapes and transmissibility (paper Sec 3.3)."""
    with guarded():
        d = driveline(config, engaged=engaged, reduced=reduced)
        loaded = d.loaded
        at_hz = firing_hz(loaded) if at is None else check_hz(at, "--at")  # type: ignore[arg-type]
        grid = frf_grid(loaded, fmin, fmax, points)  # type: ignore[arg-type]
        run = dmf_run(d, at_hz, grid, plots=not no_plots)
        folder = output_folder(out, d.name, *variant_tags(engaged, False, reduced), "dmf")
        finish(run.outputs, folder, run.payload, as_json, run.show)


def dmf_run(d: Driveline, at_hz: float, grid: np.ndarray, plots: bool = True) -> Run:
    """Compare SMF and DMF of ``d``'s gear and model; stage ``dmf.csv``, ``dmf_modes.csv`` and
    the Figs 7-8 plots."""
    cmp = d.dmf(at_hz, grid)
    figures = {"dmf.png": cmp.plot, "dmf_shapes.png": cmp.plot_shapes} if plots else {}
    return results_run(cmp, figures)

"""`dmf`: single- against dual-mass flywheel (paper Sec 3.3, Table 5, Figs 7-8).

:func:`dmf_run` stages what :meth:`Driveline.dmf` computes, for the command and `batch`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated

import numpy as np
import typer

from ..api import Driveline
from ..studies.engine import firing_hz
from .common import Run, check_hz, driveline, finish, frf_grid, guarded, output_folder, variant_tags
from .options import (
    ConfigArg,
    EngagedOpt,
    FmaxOpt,
    FminOpt,
    JsonOpt,
    NoPlotsOpt,
    OutOpt,
    PointsOpt,
    ReducedOpt,
)
from .views import results_run

if TYPE_CHECKING:
    from ..analysis.model_compare import DmfComparison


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
    return dmf_staged(d.dmf(at_hz, grid), plots)


def dmf_staged(cmp: DmfComparison, plots: bool = True) -> Run:
    """Stage ``dmf.csv``, ``dmf_modes.csv`` and the Figs 7-8 plots of ``cmp``."""
    figures = {"dmf.png": cmp.plot, "dmf_shapes.png": cmp.plot_shapes} if plots else {}
    return results_run(cmp, tables="csv", figures=figures)

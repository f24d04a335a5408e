"""`reduce`: the full model against its reduction (paper Sec 2.2, Eqs 20-28, Table 4, Figs 4-5).

:func:`reduce_staged` stages what :meth:`Driveline.reduce` computes, for the command and `batch`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated

import numpy as np
import typer

from ..api import Driveline
from .common import Run, driveline, finish, frf_grid, guarded, output_folder, variant_tags
from .options import (
    ConfigArg,
    DmfOpt,
    EngagedOpt,
    FmaxOpt,
    FminOpt,
    JsonOpt,
    NoPlotsOpt,
    OutOpt,
    PointsOpt,
)
from .views import results_run

if TYPE_CHECKING:
    from ..analysis.model_compare import ReductionComparison


def reduce(
    config: ConfigArg,
    keep: Annotated[
        list[str] | None, typer.Option("--keep", help="DOF to keep (repeat; default: roles)")
    ] = None,
    method: Annotated[
        str, typer.Option("--method", help="lumped (paper Eqs 25-28) or guyan")
    ] = "lumped",
    engaged: EngagedOpt = None,
    dmf: DmfOpt = False,
    fmin: FminOpt = None,
    fmax: FmaxOpt = None,
    points: PointsOpt = None,
    out: OutOpt = None,
    as_json: JsonOpt = False,
    no_plots: NoPlotsOpt = False,
) -> None:
    """Full vs reduced model: frequencies, MAC, mobilities (paper Eqs 20-28, Table 4, Figs 4-5)."""
    with guarded():
        d = driveline(config, engaged=engaged, dmf=dmf)
        grid = frf_grid(d.loaded, fmin, fmax, points)  # type: ignore[arg-type]
        run = reduce_run(d, keep, method, grid, plots=not no_plots)
        folder = output_folder(out, d.name, *variant_tags(engaged, dmf), "reduce")
        finish(run.outputs, folder, run.payload, as_json, run.show)


def reduce_run(
    d: Driveline,
    keep: list[str] | None,
    method: str,
    grid: np.ndarray,
    plots: bool = True,
) -> Run:
    """Reduce ``d`` and stage ``reduce.csv``, ``mac.csv`` and the Figs 4-5 plots."""
    return reduce_staged(d.reduce(keep, method, grid), plots)


def reduce_staged(cmp: ReductionComparison, plots: bool = True) -> Run:
    """Stage ``reduce.csv``, ``mac.csv`` and the Figs 4-5 plots of ``cmp``."""
    figures = {"reduce.png": cmp.plot, "reduce_shapes.png": cmp.plot_shapes} if plots else {}
    return results_run(cmp, tables="csv", figures=figures)

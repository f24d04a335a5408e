"""`reduce`: the full model against its reduction (paper Sec 2.2, Eqs 20-28, Table 4, Figs 4-5).

:func:`reduce_run` computes and stages everything the command writes, and `batch` runs it too;
`reproduce` calls :func:`reduce_results`, the computation alone.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated

import numpy as np
import typer

from ..api import Driveline, config_damping, kept_responses
from ..config import LoadedConfig
from .common import (
    ConfigArg,
    DmfOpt,
    EngagedOpt,
    FmaxOpt,
    FminOpt,
    JsonOpt,
    NoPlotsOpt,
    OutOpt,
    PointsOpt,
    Run,
    driveline,
    finish,
    frf_grid,
    guarded,
    output_folder,
    results_run,
    variant_tags,
)

if TYPE_CHECKING:
    from ..analysis.compare import ReductionComparison
    from ..model import Network, System


def shown_responses(loaded: LoadedConfig, system: System) -> list[str]:
    """Fig 5's responses: the config's FRF responses that ``system`` keeps (names resolved
    through the variant, so the flywheel f is the DMF primary fa)."""
    return kept_responses(loaded.config.frf, system)


def reduce_results(
    loaded: LoadedConfig,
    network: Network,
    keep: list[str] | None,
    method: str,
    grid: np.ndarray,
) -> ReductionComparison:
    """The full model ``network``, its reduction and their comparison (Table 4, Figs 4-5)."""
    from ..analysis.compare import compare_reduction
    from ..analysis.reduction import reduce_network

    reduction = reduce_network(network, keep, method)
    shown = kept_responses(loaded.config.frf, reduction.reduced)
    return compare_reduction(reduction, grid, config_damping(loaded), responses=shown)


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
    cmp = d.reduce(keep, method, grid)
    figures = {"reduce.png": cmp.plot, "reduce_shapes.png": cmp.plot_shapes} if plots else {}
    return results_run(cmp, figures)

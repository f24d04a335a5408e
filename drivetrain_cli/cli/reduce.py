"""`reduce`: the full model against its reduction (paper Sec 2.2, Eqs 20-28, Table 4, Figs 4-5).

:func:`reduce_run` computes and stages everything the command writes, and `batch` runs it too;
`reproduce` calls :func:`reduce_results`, the computation alone.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated, Any

import numpy as np
import typer

from ..config import LoadedConfig, load
from ..report.export import Outputs, csv_bytes, figure_bytes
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
    damping_model,
    finish,
    frf_grid,
    guarded,
    output_folder,
    rich_console,
    variant_tags,
)

if TYPE_CHECKING:
    from ..analysis.compare import ReductionComparison
    from ..model import Network, System


def shown_responses(loaded: LoadedConfig, system: System) -> list[str]:
    """Fig 5's responses: the config's FRF responses that ``system`` keeps (names resolved
    through the variant, so the flywheel f is the DMF primary fa)."""
    kept = system.dofs
    wanted = [system.resolve(r) for r in loaded.config.frf.responses or kept[:3]]
    return [r for r in wanted if r in kept] or list(kept[:3])


def reduce_results(
    loaded: LoadedConfig,
    network: Network,
    keep: list[str] | None,
    method: str,
    grid: np.ndarray,
) -> ReductionComparison:
    """The full model, its reduction and their comparison (Table 4, Figs 4-5)."""
    from ..analysis.compare import compare_reduction
    from ..analysis.reduction import reduce_network

    return compare_reduction(
        reduce_network(network, keep, method), grid, damping_model(loaded, None)
    )


def reduce_payload(cmp: ReductionComparison) -> dict[str, Any]:
    """The `reduce --json` document."""
    return {
        "model": cmp.reduction.full.name,
        "method": cmp.reduction.method,
        "kept": list(cmp.kept),
        "scale": cmp.reduction.scale,
        "excitation": cmp.excitation,
        "band_hz": [float(cmp.frequencies_hz[0]), float(cmp.frequencies_hz[-1])],
        "full_hz": cmp.full_modes.frequencies_hz,
        "reduced_hz": cmp.reduced_modes.frequencies_hz,
        "modes": [
            {
                "reduced_index": p.reduced_index,
                "full_index": p.full_index,
                "description": p.description,
                "reduced_hz": p.reduced_hz,
                "full_hz": p.full_hz,
                "relative_error": p.relative_error,
                "mac": p.mac,
            }
            for p in cmp.pairs
        ],
        "mac": cmp.mac,
        "max_db_difference": dict(zip(cmp.kept, cmp.max_db_difference.tolist(), strict=True)),
    }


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
        loaded = load(config)
        network = loaded.network(dmf=dmf, engaged=engaged)
        grid = frf_grid(loaded, fmin, fmax, points)
        run = reduce_run(loaded, network, keep, method, grid, plots=not no_plots)
        folder = output_folder(out, loaded.name, *variant_tags(engaged, dmf), "reduce")
        finish(run.outputs, folder, run.payload, as_json, run.show)


def reduce_run(
    loaded: LoadedConfig,
    network: Network,
    keep: list[str] | None,
    method: str,
    grid: np.ndarray,
    plots: bool = True,
) -> Run:
    """Reduce ``network`` and stage ``reduce.csv``, ``mac.csv`` and the Figs 4-5 plots."""
    cmp = reduce_results(loaded, network, keep, method, grid)
    full_hz = cmp.full_modes.frequencies_hz
    outputs = Outputs()
    outputs.add(
        "reduce.csv",
        csv_bytes(
            {
                "reduced_mode": [p.reduced_index for p in cmp.pairs],
                "description": [p.description for p in cmp.pairs],
                "reduced_hz": [p.reduced_hz for p in cmp.pairs],
                "full_mode": [p.full_index for p in cmp.pairs],
                "full_hz": [p.full_hz for p in cmp.pairs],
                "relative_error [-]": [p.relative_error for p in cmp.pairs],
                "mac [-]": [p.mac for p in cmp.pairs],
            }
        ),
    )
    outputs.add(
        "mac.csv",
        csv_bytes(
            {
                "reduced_mode": [
                    f"{k} ({f:.3f} Hz)" for k, f in enumerate(cmp.reduced_modes.frequencies_hz)
                ],
                **{f"full_{c} ({full_hz[c]:.3f} Hz)": cmp.mac[:, c] for c in range(full_hz.size)},
            }
        ),
    )
    if plots:
        from ..report.plots import paper as figures

        shown = shown_responses(loaded, cmp.reduction.reduced)
        outputs.add("reduce.png", figure_bytes(figures.reduction_mobility_figure(cmp, shown)))
        outputs.add("reduce_shapes.png", figure_bytes(figures.reduction_shapes_figure(cmp)))

    def show() -> None:
        from ..report.tables import table

        console = rich_console()
        console.print(
            table(
                f"{cmp.reduction.full.name}: {cmp.reduction.full.size} -> "
                f"{len(cmp.kept)} DOFs ({cmp.reduction.method}), kept {', '.join(cmp.kept)}",
                {
                    "mode": [p.reduced_index for p in cmp.pairs],
                    "description": [p.description for p in cmp.pairs],
                    "reduced [Hz]": [p.reduced_hz for p in cmp.pairs],
                    "full [Hz]": [p.full_hz for p in cmp.pairs],
                    "error [%]": [f"{100.0 * p.relative_error:+.3f}" for p in cmp.pairs],
                    "MAC": [f"{p.mac:.4f}" for p in cmp.pairs],
                },
            )
        )
        band = f"{cmp.frequencies_hz[0]:g}-{cmp.frequencies_hz[-1]:g} Hz"
        console.print(
            table(
                f"largest mobility difference, unit torque at {cmp.excitation}, {band}",
                {
                    "DOF": list(cmp.kept),
                    "max |dB difference|": cmp.max_db_difference,
                },
                digits=3,
            )
        )

    return Run(outputs, reduce_payload(cmp), show)

"""`modes`, `frf` and `validate`: the paper's Sections 2.1-2.2 (Eqs 1-19, 29-32) from a terminal."""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated

import typer

from ..analysis import ModalResult
from ..analysis.modal import SHAPE_PANELS
from ..api import Driveline
from ..errors import OptionError
from ..report.export import shared_floats
from .common import (
    Run,
    check_damping,
    driveline,
    finish,
    frf_grid,
    guarded,
    literal,
    output_folder,
    rich_console,
    variant_tags,
)
from .export import FrfExportOpt, ModesExportOpt, stage_frf_exports, stage_modes_exports
from .options import (
    ConfigArg,
    DampingOpt,
    DmfOpt,
    EngagedOpt,
    JsonOpt,
    NoPlotsOpt,
    OutOpt,
    ReducedOpt,
)
from .views import results_run

if TYPE_CHECKING:
    from ..analysis.frf import FrequencyResponse
    from ..report.plots.frf import Scale


#: panels of the mode-shape plot with --modes, at most (one panel per mode); without it
#: the first SHAPE_PANELS elastic modes
MAX_SHAPE_PANELS = 8


def shape_plot_modes(modal: ModalResult, shown: int | None = None) -> list[int]:
    """Indices of the elastic modes the mode-shape plot draws: those among the first ``shown``
    modes listed (``--modes``), else the first :data:`SHAPE_PANELS`; at most
    :data:`MAX_SHAPE_PANELS`, lowest first."""
    stop = len(modal.omega) if shown is None else min(shown, len(modal.omega))
    elastic = list(range(modal.n_rigid, stop)) or list(range(stop))  # rigid only if nothing else
    return elastic[: SHAPE_PANELS if shown is None else MAX_SHAPE_PANELS]


def modes(
    config: ConfigArg,
    engaged: EngagedOpt = None,
    n_modes: Annotated[int | None, typer.Option("--modes", min=1, help="modes to list")] = None,
    refer_to: Annotated[
        str | None, typer.Option("--refer-to", help="refer shapes to this DOF's shaft speed")
    ] = None,
    torques: Annotated[
        bool, typer.Option("--torques", help="each mode's coupling torques k·d·φ (max |φ| = 1)")
    ] = False,
    dmf: DmfOpt = False,
    reduced: ReducedOpt = False,
    out: OutOpt = None,
    as_json: JsonOpt = False,
    no_plots: NoPlotsOpt = False,
    export: ModesExportOpt = None,
) -> None:
    """Natural frequencies and mode shapes (paper Eqs 1-19, Table 4, Fig 4)."""
    with guarded(), shared_floats(as_json):
        d = driveline(config, engaged=engaged, dmf=dmf, reduced=reduced)
        run = modes_run(d, n_modes=n_modes, refer_to=refer_to, plots=not no_plots, torques=torques)
        stage_modes_exports(run.outputs, d.system, n_modes, export)
        folder = output_folder(out, d.name, *variant_tags(engaged, dmf, reduced))
        finish(run.outputs, folder, run.payload, as_json, run.show)


def modes_run(
    d: Driveline,
    *,
    n_modes: int | None = None,
    refer_to: str | None = None,
    plots: bool = True,
    torques: bool = False,
) -> Run:
    """Solve the modes of ``d`` and stage ``modes.csv``, ``mode_shapes.csv`` and the plot."""
    modal = d.modes(n_modes, refer_to, torques)  # a large model solves only the modes listed
    return modes_staged(modal, n_modes, plots)


def modes_staged(modal: ModalResult, n_modes: int | None = None, plots: bool = True) -> Run:
    """Stage ``modes.csv``, ``mode_shapes.csv`` and the plot of ``modal`` (``--modes n_modes``)."""
    system = modal.system
    plotted = shape_plot_modes(modal, n_modes)
    capped = n_modes is not None and len(plotted) < len(range(modal.n_rigid, len(modal.omega)))
    notes = []
    if n_modes is not None and n_modes > system.size:
        notes.append(
            f"note: --modes {n_modes}: {system.name} has {system.size} modes; all are listed"
        )
    if plots and capped:
        notes.append(
            f"note: mode_shapes.png draws modes {plotted[0]}-{plotted[-1]}, at most "
            f"{MAX_SHAPE_PANELS} panels; mode_shapes.csv holds every mode"
        )
    figures = {"mode_shapes.png": lambda: modal.plot(modes=plotted)} if plots else {}
    return results_run(modal, tables="csv", figures=figures, after=notes)


def frf(
    config: ConfigArg,
    excite: Annotated[
        str | None, typer.Option("--excite", help="DOF taking the unit torque")
    ] = None,
    response: Annotated[
        list[str] | None, typer.Option("--response", help="response DOF (repeat for more)")
    ] = None,
    response_coupling: Annotated[
        list[str] | None,
        typer.Option(
            "--response-coupling",
            help="coupling whose torque [N·m] or mesh force [N] per N·m is read (repeat for more)",
        ),
    ] = None,
    fmin: Annotated[float | None, typer.Option("--fmin", help="lowest frequency [Hz]")] = None,
    fmax: Annotated[float | None, typer.Option("--fmax", help="highest frequency [Hz]")] = None,
    points: Annotated[int | None, typer.Option("--points", help="number of frequencies")] = None,
    log: Annotated[bool, typer.Option("--log", help="logarithmic frequency grid")] = False,
    resonances: Annotated[
        bool,
        typer.Option(
            "--resonances", help="add the natural frequencies in the band to the grid (exact peaks)"
        ),
    ] = False,
    linear_axis: Annotated[
        bool, typer.Option("--linear-axis", help="plot a linear frequency axis (default: log)")
    ] = False,
    damping: DampingOpt = None,
    engaged: EngagedOpt = None,
    dmf: DmfOpt = False,
    reduced: ReducedOpt = False,
    out: OutOpt = None,
    as_json: JsonOpt = False,
    no_plots: NoPlotsOpt = False,
    table_format: Annotated[
        str, typer.Option("--format", help="frf table as csv, or npz (numpy, exact, large grids)")
    ] = "csv",
    export: FrfExportOpt = None,
) -> None:
    """Mobility and transmissibility for a unit harmonic torque (paper Eqs 29-32, Fig 5)."""
    with guarded(), shared_floats(as_json):
        d = driveline(config, engaged=engaged, dmf=dmf, reduced=reduced)
        run = frf_run(
            d,
            excite=excite,
            response=response,
            response_coupling=response_coupling,
            fmin=fmin,
            fmax=fmax,
            points=points,
            log=log,
            resonances=resonances,
            damping=damping,
            plots=not no_plots,
            axis="linear" if linear_axis else "log",
            table_format=table_format,
            export=export,
        )
        folder = output_folder(out, d.name, *variant_tags(engaged, dmf, reduced))
        finish(run.outputs, folder, run.payload, as_json, run.show)


def frf_run(
    d: Driveline,
    *,
    excite: str | None = None,
    response: list[str] | None = None,
    response_coupling: list[str] | None = None,
    fmin: float | None = None,
    fmax: float | None = None,
    points: int | None = None,
    log: bool = False,
    resonances: bool = False,
    damping: float | None = None,
    plots: bool = True,
    axis: Scale = "log",
    table_format: str = "csv",
    export: list[str] | None = None,
) -> Run:
    """:meth:`Driveline.frf` of the config's ``frf:`` section and the overrides; stage it.

    ``resonances`` merges the elastic natural frequencies inside the band into the grid, so a
    lightly damped peak is not under-read between two samples (at 5 % damping and 0.25 Hz
    spacing the 7.6 Hz surging peak of the paper model reads ~4 % low without it). ``axis``
    is the plot's frequency axis, whatever the grid's spacing (``log`` is the grid's).
    """
    if table_format not in ("csv", "npz"):
        raise OptionError(f"--format {table_format!r} is not known; allowed: csv, npz")
    check_damping(damping)
    grid = frf_grid(d.loaded, fmin, fmax, points, log)  # type: ignore[arg-type]
    result = d.frf(grid, excite, response, damping, resonances, response_coupling)
    run = frf_staged(result, plots, axis, table_format)
    stage_frf_exports(run.outputs, result, list(result.responses), export)
    return run


def frf_staged(
    result: FrequencyResponse, plots: bool = True, axis: Scale = "log", table_format: str = "csv"
) -> Run:
    """Stage ``frf.csv`` (or ``.npz``) and ``frf.png`` (frequency axis ``axis``) of ``result``."""
    figures = {"frf.png": lambda: result.plot(scale=axis)} if plots else {}
    return results_run(result, tables=table_format, figures=figures)


def validate(config: ConfigArg, engaged: EngagedOpt = None, dmf: DmfOpt = False) -> None:
    """Check a config and print the model: DOFs, couplings, power path, loose gears."""
    with guarded():
        result = driveline(config, engaged=engaged, dmf=dmf).validate()
        console = rich_console()
        console.print(result.table())
        for note in result.notes:
            console.print(literal(note))

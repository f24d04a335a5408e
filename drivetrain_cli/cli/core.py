"""`modes`, `frf` and `validate`: the paper's Sections 2.1-2.2 (Eqs 1-19, 29-32) from a terminal."""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated

import numpy as np
import typer

from ..analysis import ModalResult, frequency_response, kinematic_ratios, solve_modes
from ..analysis.complex_modes import damped_modes
from ..analysis.peaks import resonance_peaks
from ..config import LoadedConfig
from ..model import System
from ..model.elements import GearMesh, Shaft, Weld
from ..report.export import Outputs, csv_bytes, figure_bytes, npz_bytes
from .common import (
    ConfigArg,
    DmfOpt,
    EngagedOpt,
    JsonOpt,
    NoPlotsOpt,
    OptionError,
    OutOpt,
    ReducedOpt,
    Run,
    damping_model,
    finish,
    frf_grid,
    guarded,
    output_folder,
    prepare,
    rich_console,
    variant_tags,
)
from .export import FrfExportOpt, ModesExportOpt, stage_frf_exports, stage_modes_exports

if TYPE_CHECKING:
    from ..report.plots.frf import Scale


def modes_payload(modal: ModalResult, shown: int, refer_to: str | None) -> dict:
    shapes = modal.scaled_shapes(refer_to)
    return {
        "model": modal.system.name,
        "dofs": list(modal.dofs),
        "modes": [
            {
                "index": k,
                "frequency_hz": float(modal.frequencies_hz[k]),
                "description": modal.descriptions[k],
                "character": modal.characters[k].to_dict(),
                "shape": shapes[:, k].tolist(),
            }
            for k in range(shown)
        ],
    }


#: panels of the mode-shape plot without --modes, and at most (one panel per mode)
SHAPE_PANELS, MAX_SHAPE_PANELS = 4, 8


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
    dmf: DmfOpt = False,
    reduced: ReducedOpt = False,
    out: OutOpt = None,
    as_json: JsonOpt = False,
    no_plots: NoPlotsOpt = False,
    export: ModesExportOpt = None,
) -> None:
    """Natural frequencies and mode shapes (paper Eqs 1-19, Table 4, Fig 4)."""
    with guarded():
        loaded, system = prepare(config, engaged=engaged, dmf=dmf, reduced=reduced)
        run = modes_run(system, n_modes=n_modes, refer_to=refer_to, plots=not no_plots)
        stage_modes_exports(run.outputs, system, n_modes, export)
        folder = output_folder(out, loaded.name, *variant_tags(engaged, dmf, reduced))
        finish(run.outputs, folder, run.payload, as_json, run.show)


def modes_run(
    system: System,
    *,
    n_modes: int | None = None,
    refer_to: str | None = None,
    plots: bool = True,
) -> Run:
    """Solve the modes of ``system`` and stage ``modes.csv``, ``mode_shapes.csv`` and the plot."""
    modal = solve_modes(system, n_modes)  # a large model solves only the modes listed
    if refer_to is not None:
        system.index(refer_to)
    shown = min(n_modes or system.size, system.size)
    plotted = shape_plot_modes(modal, n_modes)
    capped = n_modes is not None and len(plotted) < len(range(modal.n_rigid, shown))
    shapes = modal.scaled_shapes(refer_to)
    outputs = Outputs()
    outputs.add(
        "modes.csv",
        csv_bytes(
            {
                "mode": list(range(len(modal.omega))),
                "frequency_hz": modal.frequencies_hz,
                "omega_rad_s": modal.omega,
                "description": list(modal.descriptions),
            }
        ),
    )
    outputs.add(
        "mode_shapes.csv",
        csv_bytes(
            {
                "dof": list(system.dofs),
                **{
                    f"mode_{k} ({modal.frequencies_hz[k]:.3f} Hz)": shapes[:, k]
                    for k in range(len(modal.omega))
                },
            }
        ),
    )
    if plots:
        from ..report.plots.modes import ShapeSet, mode_shapes_figure

        # referred to a shaft, a geared mode shape reads like a chain (rigid motion is flat)
        plot_ref = refer_to or system.roles.get("engine")
        shape_set = ShapeSet(
            system.name,
            system.dofs,
            modal.frequencies_hz,
            modal.scaled_shapes(plot_ref),
            modal.descriptions,
        )
        ref = f", referred to {plot_ref} (each DOF over its speed ratio)" if plot_ref else ""
        figure = mode_shapes_figure([shape_set], plotted, f"{system.name}: mode shapes{ref}")
        outputs.add("mode_shapes.png", figure_bytes(figure))

    def show() -> None:
        from ..report.tables import table

        rich_console().print(
            table(
                f"{system.name}: {system.size} DOFs, {modal.n_rigid} rigid-body mode(s)",
                {
                    "mode": list(range(shown)),
                    "frequency [Hz]": modal.frequencies_hz[:shown],
                    "description": list(modal.descriptions[:shown]),
                },
            )
        )
        if n_modes is not None and n_modes > system.size:
            rich_console().print(
                f"note: --modes {n_modes}: {system.name} has {system.size} modes; all are listed"
            )
        if plots and capped:
            rich_console().print(
                f"note: mode_shapes.png draws modes {plotted[0]}-{plotted[-1]}, at most "
                f"{MAX_SHAPE_PANELS} panels; mode_shapes.csv holds every mode"
            )

    payload = modes_payload(modal, shown, refer_to)
    full = system.has_dampers and len(modal.omega) == system.size
    damped = damped_modes(modal).columns() if full else {}
    if damped:
        rows = zip(*damped.values(), strict=True)
        payload["damped_modes"] = [dict(zip(damped, row, strict=True)) for row in rows]

    def show_all() -> None:
        show()
        if damped:
            from ..report.tables import table

            rich_console().print(
                table(f"{system.name}: damped modes (dampers on couplings)", damped)
            )

    return Run(outputs, payload, show_all)


def frf(
    config: ConfigArg,
    excite: Annotated[
        str | None, typer.Option("--excite", help="DOF taking the unit torque")
    ] = None,
    response: Annotated[
        list[str] | None, typer.Option("--response", help="response DOF (repeat for more)")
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
    damping: Annotated[
        float | None, typer.Option("--damping", help="modal damping ratio for every mode")
    ] = None,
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
    with guarded():
        loaded, system = prepare(config, engaged=engaged, dmf=dmf, reduced=reduced)
        run = frf_run(
            loaded,
            system,
            excite=excite,
            response=response,
            fmin=fmin,
            fmax=fmax,
            points=points,
            log=log,
            resonances=resonances,
            damping=damping,
            dmf=dmf,
            plots=not no_plots,
            axis="linear" if linear_axis else "log",
            table_format=table_format,
            export=export,
        )
        folder = output_folder(out, loaded.name, *variant_tags(engaged, dmf, reduced))
        finish(run.outputs, folder, run.payload, as_json, run.show)


def frf_run(
    loaded: LoadedConfig,
    system: System,
    *,
    excite: str | None = None,
    response: list[str] | None = None,
    fmin: float | None = None,
    fmax: float | None = None,
    points: int | None = None,
    log: bool = False,
    resonances: bool = False,
    damping: float | None = None,
    dmf: bool = False,
    plots: bool = True,
    axis: Scale = "log",
    table_format: str = "csv",
    export: list[str] | None = None,
) -> Run:
    """Compute the FRF the config's ``frf:`` section (and the overrides) asks for; stage it.

    ``resonances`` merges the elastic natural frequencies inside the band into the grid, so a
    lightly damped peak is not under-read between two samples (at 5 % damping and 0.25 Hz
    spacing the 7.6 Hz surging peak of the paper model reads ~4 % low without it). ``axis``
    is the plot's frequency axis, whatever the grid's spacing (``log`` is the grid's).
    """
    if table_format not in ("csv", "npz"):
        raise OptionError(f"--format {table_format!r} is not known; allowed: csv, npz")
    spec = loaded.config.frf
    default = spec.excite or system.roles.get("engine") or system.dofs[0]
    # the config's names were written for the base driveline: they follow a variant (the
    # flywheel f is fa with a DMF); names given on the command line are taken as they are
    exc = system.resolve(default) if excite is None else excite
    responses = response or [system.resolve(r) for r in spec.responses or system.dofs]
    for r in [exc, *responses]:
        system.index(r)
    grid = frf_grid(loaded, fmin, fmax, points, log)
    model = damping_model(loaded, damping)
    modal = solve_modes(system)
    if resonances:
        f_n = modal.frequencies_hz[modal.n_rigid :]
        grid = np.union1d(grid, f_n[(f_n > grid[0]) & (f_n < grid[-1])])
    result = frequency_response(modal, grid, exc, model)
    # responses may be nodes folded into a DOF: FrequencyResponse.response reads them exactly
    mobility, transmissibility = result.mobility, result.transmissibility()
    Y = {r: result.response(mobility, r) for r in responses}
    TR = {r: result.response(transmissibility, r) for r in responses}
    columns: dict[str, object] = {"frequency_hz": grid}
    for r, y in Y.items():
        columns[f"Y_{r}{exc}_abs [rad/s/(N*m)]"] = np.abs(y)
        columns[f"Y_{r}{exc}_deg [deg]"] = np.degrees(np.angle(y))
    for r, tr in TR.items():
        columns[f"TR_{r}{exc}_abs [-]"] = np.abs(tr)
        columns[f"TR_{r}{exc}_deg [deg]"] = np.degrees(np.angle(tr))
    outputs = Outputs()
    if table_format == "npz":
        outputs.add("frf.npz", npz_bytes(columns))  # type: ignore[arg-type]
    else:
        outputs.add("frf.csv", csv_bytes(columns))  # type: ignore[arg-type]
    stage_frf_exports(outputs, result, responses, export)
    if plots:
        from ..report.plots.frf import frf_figure

        title = f"{system.name}: frequency response to a unit torque at {exc}"
        figure = frf_figure(grid, exc, Y, TR, scale=axis, title=title)
        outputs.add("frf.png", figure_bytes(figure))
    payload = {
        "excitation": exc,
        "frequency_hz": grid,
        "mobility": {r: {"abs": np.abs(y), "deg": np.degrees(np.angle(y))} for r, y in Y.items()},
        "transmissibility": {
            r: {"abs": np.abs(tr), "deg": np.degrees(np.angle(tr))} for r, tr in TR.items()
        },
    }

    def show() -> None:
        from ..report.tables import table

        peaks = {r: resonance_peaks(grid, np.abs(y)) for r, y in Y.items()}
        rich_console().print(
            table(
                f"{system.name}: mobility peaks, unit torque at {exc} ({result.method})",
                {
                    "response": [f"Y_{r}{exc}" for r in Y],
                    "peaks [Hz]": [", ".join(f"{f:.1f}" for f in p) or "-" for p in peaks.values()],
                    "max |Y| [rad/s/(N·m)]": [float(np.abs(y).max()) for y in Y.values()],
                },
            )
        )

    return Run(outputs, payload, show)


def validate(config: ConfigArg, engaged: EngagedOpt = None, dmf: DmfOpt = False) -> None:
    """Check a config and print the model: DOFs, couplings, power path, loose gears."""
    with guarded():
        loaded, system = prepare(config, engaged=engaged, dmf=dmf)
        network = loaded.network(dmf=dmf, engaged=engaged)
        from ..report.tables import table

        console = rich_console()
        members = {d: [] for d in system.dofs}
        for node, row in zip(system.nodes, system.T, strict=True):
            members[system.dofs[int(np.flatnonzero(row)[0])]].append(node)
        labels = {i.name: i.label for i in network.inertias}
        engine = system.roles.get("engine", system.dofs[0])
        parts = len(system.components())
        count = len(loaded.warnings)
        warned = f", with {count} warning(s) on stderr" if count else ""
        console.print(
            table(
                f"{loaded.path}: valid{warned}. {system.size} DOFs in {parts} connected part(s)",
                {
                    "DOF": list(system.dofs),
                    "label": [labels[d] for d in system.dofs],
                    "inertia [kg·m²]": np.diag(system.M),
                    f"speed ratio to {engine} [-]": kinematic_ratios(system, engine),
                    "rigidly carries": [
                        ", ".join(m for m in members[d] if m != d) or "-" for d in system.dofs
                    ],
                },
            )
        )
        kinds, values = [], []
        for c in network.couplings:
            if isinstance(c, Shaft):
                kinds.append("staged" if c.curve is not None else "shaft")
                staged = f" (tangent; {c.curve.size} stages)" if c.curve is not None else ""
                values.append(f"k = {c.stiffness:g} N·m/rad{staged}")
            elif isinstance(c, GearMesh):
                kinds.append("mesh")
                stiff = "rigid" if c.rigid else f"k = {c.stiffness:g} N/m"
                values.append(f"R = {c.radius_a * 1e3:g}/{c.radius_b * 1e3:g} mm, {stiff}")
            else:
                assert isinstance(c, Weld)
                kinds.append("weld")
                values.append("rigid")
        console.print(
            table(
                "couplings",
                {
                    "name": [c.name for c in network.couplings],
                    "type": kinds,
                    "between": [f"{c.a} - {c.b}" for c in network.couplings],
                    "value": values,
                },
            )
        )
        roles = ", ".join(f"{k} = {v}" for k, v in network.roles.items() if v)
        for note in (*network.notes, f"roles: {roles}"):
            console.print(note)

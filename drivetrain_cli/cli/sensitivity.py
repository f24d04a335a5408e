"""`sensitivity`: which stiffness or inertia moves each natural frequency (Fox & Kapoor 1968)."""

from __future__ import annotations

from typing import Annotated, Any

import numpy as np
import typer

from ..config import LoadedConfig, load
from ..report.export import Outputs, csv_bytes, figure_bytes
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
    finish,
    guarded,
    output_folder,
    rich_console,
    solver,
    variant_tags,
)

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
    """Elasticities of every elastic mode, staged as sensitivity.csv/png with JSON and table.

    Full model: every spring and every network inertia (through T). Reduced model: its springs
    and the lumped inertias of its DOFs (the reduction's M is diagonal).
    """
    from ..analysis import solve_modes
    from ..analysis.sensitivity import sensitivities

    network = loaded.network(dmf=dmf, engaged=engaged)
    system = solver(loaded, reduced)(network)
    modal = solve_modes(system)
    if modal.n_rigid == modal.omega.size:
        raise OptionError(f"{system.name} has no elastic mode to take sensitivities of")
    if reduced:
        inertias = dict(zip(system.nodes, np.diag(system.M), strict=True))
    else:
        inertias = {i.name: i.inertia for i in network.inertias}
    result = sensitivities(modal, inertias)
    m = result.modes.size if n_modes is None else n_modes
    if m < 1:
        raise OptionError(f"--modes must be at least 1, got {m}")
    m = min(m, result.modes.size)
    e = result.elasticity[:, :m]
    names = [p.name for p in result.parameters]
    kinds = [p.kind for p in result.parameters]
    payload = {
        "parameters": [
            {"name": p.name, "kind": p.kind, "value": p.value} for p in result.parameters
        ],
        "modes": [
            {
                "description": result.descriptions[k],
                "frequency_hz": result.frequencies_hz[k],
                "elasticity": e[:, k],
                "df_dp": result.dfreq[:, k],
                "most_sensitive": names[int(np.abs(e[:, k]).argmax())],
            }
            for k in range(m)
        ],
    }
    columns: dict[str, Any] = {
        "parameter": names,
        "kind": kinds,
        "value [SI]": [p.value for p in result.parameters],
    }
    for k in range(m):
        columns[f"mode {k + 1} {result.frequencies_hz[k]:.6g} Hz elasticity [-]"] = e[:, k]
        columns[f"mode {k + 1} df/dp [Hz/SI]"] = result.dfreq[:, k]
    outputs = Outputs()
    outputs.add("sensitivity.csv", csv_bytes(columns))
    if plots:
        from ..report.plots.studies import elasticity_bars

        titles = [f"{result.frequencies_hz[k]:.2f} Hz: {result.descriptions[k]}" for k in range(m)]
        figure = elasticity_bars(names, e, titles, f"{system.name}: elasticities (p/f)·∂f/∂p")
        outputs.add("sensitivity.png", figure_bytes(figure))

    def show() -> None:
        from ..report.tables import table

        console = rich_console()
        view: dict[str, Any] = {"parameter": names, "kind": kinds}
        for k in range(m):
            view[f"{result.frequencies_hz[k]:.2f} Hz"] = [f"{v:+.3f}" for v in e[:, k]]
        console.print(
            table(f"{system.name}: elasticities (p/f)·∂f/∂p [-] (Fox & Kapoor 1968)", view)
        )
        for mode in payload["modes"]:
            console.print(
                f"{mode['frequency_hz']:.2f} Hz ({mode['description']}): most sensitive to "
                f"{mode['most_sensitive']}"
            )

    return Run(outputs, payload, show)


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

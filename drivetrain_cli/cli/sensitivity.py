"""`sensitivity`: which stiffness or inertia moves each natural frequency (Fox & Kapoor 1968)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated

import numpy as np
import typer

from ..config import LoadedConfig, load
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
    solver,
    variant_tags,
)
from .views import results_run

if TYPE_CHECKING:
    from ..analysis.study_results import Elasticities
    from ..model import Network, System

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


def elasticities(
    loaded: LoadedConfig,
    *,
    engaged: str | None = None,
    dmf: bool = False,
    reduced: bool = False,
    n_modes: int | None = None,
) -> Elasticities:
    """Elasticities of the ``n_modes`` lowest elastic modes (default all).

    Full model: every spring and every network inertia (through T). Reduced model: its springs
    and the lumped inertias of its DOFs (the reduction's M is diagonal).
    """
    network = loaded.network(dmf=dmf, engaged=engaged)
    return elasticities_of(network, solver(loaded, reduced)(network), reduced, n_modes)


def elasticities_of(
    network: Network, system: System, reduced: bool, n_modes: int | None = None
) -> Elasticities:
    """Elasticities of ``system`` (``network`` assembled, or reduced when ``reduced``)."""
    from ..analysis import solve_modes
    from ..analysis.sensitivity import sensitivities
    from ..analysis.study_results import Elasticities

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
    return Elasticities(
        system.name,
        tuple(p.name for p in result.parameters),
        tuple(p.kind for p in result.parameters),
        np.array([p.value for p in result.parameters], dtype=float),
        np.asarray(result.frequencies_hz[:m], dtype=float),
        tuple(result.descriptions[:m]),
        result.elasticity[:, :m],
        result.dfreq[:, :m],
    )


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

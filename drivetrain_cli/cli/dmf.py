"""`dmf`: single- against dual-mass flywheel (paper Sec 3.3, Table 5, Figs 7-8).

:func:`dmf_run` computes and stages everything the command writes, and `batch` runs it too;
`reproduce` calls :func:`dmf_results`, the computation alone.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated, Any

import numpy as np
import typer

from ..config import LoadedConfig, load
from ..report.export import Outputs, csv_bytes, figure_bytes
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
    damping_model,
    finish,
    frf_grid,
    guarded,
    output_folder,
    rich_console,
    solver,
    variant_tags,
)
from .engine import firing_hz

if TYPE_CHECKING:
    from ..analysis.compare import DmfComparison


def dmf_results(
    loaded: LoadedConfig, engaged: str | None, reduced: bool, at_hz: float, grid: np.ndarray
) -> DmfComparison:
    """SMF and DMF models of the config, their named modes and TR_if (Table 5, Figs 7-8)."""
    from ..analysis import solve_modes
    from ..analysis.compare import compare_dmf

    solve = solver(loaded, reduced)
    networks = loaded.network(engaged=engaged), loaded.network(dmf=True, engaged=engaged)
    smf, dmf_ = (solve_modes(solve(n)) for n in networks)
    return compare_dmf(smf, dmf_, grid, at_hz, damping=damping_model(loaded, None))


def dmf_split(loaded: LoadedConfig, engaged: str | None) -> dict[str, Any]:
    """Which DOF the config's DMF replaces, its two masses [kg·m²], the clutch and the excited
    DOF, from the DMF network's roles (no names assumed)."""
    smf, dmf_ = loaded.network(engaged=engaged), loaded.network(dmf=True, engaged=engaged)
    primary, secondary = dmf_.roles["primary"], dmf_.roles["secondary"]
    replaced = next(old for old, new in dmf_.renamed.items() if new == primary)
    return {
        "replaces": replaced,
        "inertia": smf.inertia(replaced).inertia,
        "primary": primary,
        "primary_inertia": dmf_.inertia(primary).inertia,
        "secondary": secondary,
        "secondary_inertia": dmf_.inertia(secondary).inertia,
        "clutch": dmf_.roles["clutch"],
        "excitation": dmf_.roles["engine"],
    }


def _hz(value: float | None) -> str:
    """A Table 5 cell [Hz]: three decimals, or '-' where the model has no such mode."""
    return "-" if value is None else f"{value:.3f}"


def dmf_payload(cmp: DmfComparison, reduced: bool, split: dict[str, Any]) -> dict[str, Any]:
    """The `dmf --json` document."""

    def model(modal: Any) -> dict[str, Any]:
        return {
            "model": modal.system.name,
            "dofs": list(modal.dofs),
            "frequency_hz": modal.frequencies_hz,
            "descriptions": list(modal.descriptions),
        }

    return {
        "reduced": reduced,
        "split": split,
        "modes": [
            {
                "name": n.name,
                "smf_index": n.smf_index,
                "smf_hz": n.smf_hz,
                "dmf_index": n.dmf_index,
                "dmf_hz": n.dmf_hz,
            }
            for n in cmp.named
        ],
        "smf": model(cmp.smf),
        "dmf": model(cmp.dmf),
        "response": cmp.response,
        "reference": {"smf": cmp.reference_smf, "dmf": cmp.reference_dmf},
        "at_hz": cmp.at_hz,
        "transmissibility_at": {"smf": abs(cmp.at("smf")), "dmf": abs(cmp.at("dmf"))},
        "frequency_hz": cmp.frequencies_hz,
        "transmissibility": {
            key: {"abs": np.abs(tr), "deg": np.degrees(np.angle(tr))}
            for key, tr in (("smf", cmp.transmissibility_smf), ("dmf", cmp.transmissibility_dmf))
        },
    }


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
        loaded = load(config)
        at_hz = firing_hz(loaded) if at is None else check_hz(at, "--at")
        grid = frf_grid(loaded, fmin, fmax, points)
        run = dmf_run(loaded, engaged, reduced, at_hz, grid, plots=not no_plots)
        folder = output_folder(out, loaded.name, *variant_tags(engaged, False, reduced), "dmf")
        finish(run.outputs, folder, run.payload, as_json, run.show)


def dmf_run(
    loaded: LoadedConfig,
    engaged: str | None,
    reduced: bool,
    at_hz: float,
    grid: np.ndarray,
    plots: bool = True,
) -> Run:
    """Compare SMF and DMF; stage ``dmf.csv``, ``dmf_modes.csv`` and the Figs 7-8 plots."""
    cmp = dmf_results(loaded, engaged, reduced, at_hz, grid)
    split = dmf_split(loaded, engaged)
    r = cmp.response
    outputs = Outputs()
    outputs.add(
        "dmf.csv",
        csv_bytes(
            {
                "frequency_hz": cmp.frequencies_hz,
                f"TR_{r}{cmp.reference_smf}_smf_abs [-]": np.abs(cmp.transmissibility_smf),
                f"TR_{r}{cmp.reference_smf}_smf_deg [deg]": np.degrees(
                    np.angle(cmp.transmissibility_smf)
                ),
                f"TR_{r}{cmp.reference_dmf}_dmf_abs [-]": np.abs(cmp.transmissibility_dmf),
                f"TR_{r}{cmp.reference_dmf}_dmf_deg [deg]": np.degrees(
                    np.angle(cmp.transmissibility_dmf)
                ),
            }
        ),
    )
    outputs.add(
        "dmf_modes.csv",
        csv_bytes(
            {
                "mode": [n.name for n in cmp.named],
                "smf_hz": [np.nan if n.smf_hz is None else n.smf_hz for n in cmp.named],
                "dmf_hz": [np.nan if n.dmf_hz is None else n.dmf_hz for n in cmp.named],
            }
        ),
    )
    if plots:
        from ..report.plots import paper as figures

        outputs.add("dmf.png", figure_bytes(figures.dmf_transmissibility_figure(cmp)))
        outputs.add("dmf_shapes.png", figure_bytes(figures.dmf_shapes_figure(cmp)))

    def show() -> None:
        from ..report.tables import table

        console = rich_console()
        console.print(
            table(
                f"{cmp.smf.system.name}: SMF vs DMF ({'reduced' if reduced else 'full'} model)",
                {
                    "mode": [n.name for n in cmp.named],
                    "SMF [Hz]": [_hz(n.smf_hz) for n in cmp.named],
                    "DMF [Hz]": [_hz(n.dmf_hz) for n in cmp.named],
                },
            )
        )
        console.print(
            f"DMF: {split['replaces']} ({split['inertia']:.4g} kg·m²) split into "
            f"{split['primary']} (primary, {split['primary_inertia']:.4g} kg·m²) -k_f- "
            f"{split['secondary']} (secondary, {split['secondary_inertia']:.4g} kg·m²); "
            f"clutch {split['clutch']!r}; engine torque at {split['excitation']}"
        )
        smf_at, dmf_at = abs(cmp.at("smf")), abs(cmp.at("dmf"))
        console.print(
            f"TR at {cmp.at_hz:g} Hz (Eq 32): SMF |θ̇_{r}/θ̇_{cmp.reference_smf}| = {smf_at:.4g}, "
            f"DMF |θ̇_{r}/θ̇_{cmp.reference_dmf}| = {dmf_at:.4g}, "
            f"{20 * np.log10(dmf_at / smf_at):+.1f} dB"
        )

    return Run(outputs, dmf_payload(cmp, reduced, split), show)

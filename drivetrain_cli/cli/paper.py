"""`reduce`, `dmf`, `clutch-sweep` and `reproduce`: the paper's studies (Secs 2.2, 3.2-3.4).

Each command has a builder (``*_results``) that computes, and a thin command that stages files,
prints and exits; `reproduce` calls the same builders as the single-study commands.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import numpy as np
import typer

from ..config import LoadedConfig, load
from ..errors import ConfigError
from ..report.export import Outputs, csv_bytes
from .common import (
    ConfigArg,
    DmfOpt,
    EngagedOpt,
    JsonOpt,
    NoPlotsOpt,
    OutOpt,
    ReducedOpt,
    Run,
    finish,
    guarded,
    output_folder,
    variant_tags,
)

if TYPE_CHECKING:
    from ..analysis.compare import DmfComparison, ReductionComparison
    from ..analysis.sweep import ClutchSweep, Stage
    from ..model import Network

FminOpt = Annotated[float | None, typer.Option("--fmin", help="band: lowest frequency [Hz]")]
FmaxOpt = Annotated[float | None, typer.Option("--fmax", help="band: highest frequency [Hz]")]
PointsOpt = Annotated[int | None, typer.Option("--points", help="frequencies in the band")]
DEFAULT_SHARES = "30:70,20:80,10:90"


def register(app: typer.Typer) -> None:
    """Add this module's commands to ``app``."""
    app.command()(reduce)
    app.command()(dmf)
    app.command("clutch-sweep")(clutch_sweep)
    app.command()(reproduce)


# --- shared pieces ----------------------------------------------------------------------------


def _grid(loaded: LoadedConfig, fmin: float | None, fmax: float | None, points: int | None):
    from ..analysis import frequency_grid

    spec = loaded.config.frf
    return frequency_grid(fmin or spec.fmin, fmax or spec.fmax, points or spec.points, spec.log)


def _damping(loaded: LoadedConfig):
    from .core import damping_model

    return damping_model(loaded, None)


def _shown_responses(loaded: LoadedConfig, kept: tuple[str, ...], engine: str) -> list[str]:
    """Fig 5's responses: the config's FRF responses that are kept (f read as the engine DOF)."""
    wanted = loaded.config.frf.responses or list(kept[:3])
    mapped = [engine if r == "f" and "f" not in kept else r for r in wanted]
    return [r for r in mapped if r in kept] or list(kept[:3])


def _png(figure: Any) -> bytes:
    from ..report.export import figure_bytes

    return figure_bytes(figure)


def _hz(value: float | None) -> str:
    return "-" if value is None else f"{value:.3f}"


def _console():
    from rich.console import Console

    return Console()


# --- reduce -----------------------------------------------------------------------------------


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

    return compare_reduction(reduce_network(network, keep, method), grid, _damping(loaded))


def reduce_payload(cmp: ReductionComparison) -> dict[str, Any]:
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
        cmp = reduce_results(loaded, network, keep, method, _grid(loaded, fmin, fmax, points))
        folder = output_folder(out, loaded.name, *variant_tags(engaged, dmf), "reduce")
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
                    **{
                        f"full_{c} ({full_hz[c]:.3f} Hz)": cmp.mac[:, c]
                        for c in range(full_hz.size)
                    },
                }
            ),
        )
        engine = network.role("engine")
        if not no_plots:
            from ..report.plots import paper as plots

            shown = _shown_responses(loaded, cmp.kept, engine)
            outputs.add("reduce.png", _png(plots.reduction_mobility_figure(cmp, shown)))
            outputs.add("reduce_shapes.png", _png(plots.reduction_shapes_figure(cmp)))

        def show() -> None:
            from ..report.tables import table

            console = _console()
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

        finish(outputs, folder, reduce_payload(cmp), as_json, show)


# --- dmf --------------------------------------------------------------------------------------


def firing_hz(loaded: LoadedConfig) -> float:
    """Firing frequency [Hz] at the config's first operating speed (paper Sec 3.1)."""
    from ..analysis.compare import firing_frequency_hz

    engine = loaded.config.engine
    if engine is None or not engine.operating_rpm:
        raise ConfigError(
            "no 'engine:' section with operating_rpm to take the firing frequency from; "
            "give --at HZ",
            file=loaded.path,
            field="engine",
        )
    return firing_frequency_hz(engine.cylinders, engine.strokes, engine.operating_rpm[0])


def dmf_results(
    loaded: LoadedConfig, engaged: str | None, reduced: bool, at_hz: float, grid: np.ndarray
) -> DmfComparison:
    """SMF and DMF models of the config, their named modes and TR_if (Table 5, Figs 7-8)."""
    from ..analysis import solve_modes
    from ..analysis.compare import compare_dmf
    from ..analysis.sweep import model_solver

    solve = model_solver(reduced)
    smf = solve_modes(solve(loaded.network(engaged=engaged)))
    dmf_ = solve_modes(solve(loaded.network(dmf=True, engaged=engaged)))
    return compare_dmf(smf, dmf_, grid, at_hz, damping=_damping(loaded))


def dmf_payload(cmp: DmfComparison, reduced: bool) -> dict[str, Any]:
    def model(modal: Any) -> dict[str, Any]:
        return {
            "model": modal.system.name,
            "dofs": list(modal.dofs),
            "frequency_hz": modal.frequencies_hz,
            "descriptions": list(modal.descriptions),
        }

    return {
        "reduced": reduced,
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
    """Single- vs dual-mass flywheel: Table 5 modes, Fig 7 shapes, Fig 8 TR_if (paper Sec 3.3)."""
    with guarded():
        loaded = load(config)
        at_hz = firing_hz(loaded) if at is None else at
        if not at_hz > 0.0:
            raise ConfigError(f"--at must be a positive frequency in Hz, got {at_hz}")
        cmp = dmf_results(loaded, engaged, reduced, at_hz, _grid(loaded, fmin, fmax, points))
        folder = output_folder(out, loaded.name, *variant_tags(engaged, False, reduced), "dmf")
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
        if not no_plots:
            from ..report.plots import paper as plots

            outputs.add("dmf.png", _png(plots.dmf_transmissibility_figure(cmp)))
            outputs.add("dmf_shapes.png", _png(plots.dmf_shapes_figure(cmp)))

        def show() -> None:
            from ..report.tables import table

            console = _console()
            console.print(
                table(
                    f"{cmp.smf.system.name}: SMF vs DMF ({'reduced' if reduced else 'full'} model)",
                    {
                        "mode (Table 5)": [n.name for n in cmp.named],
                        "SMF [Hz]": [
                            "-" if n.smf_hz is None else f"{n.smf_hz:.3f}" for n in cmp.named
                        ],
                        "DMF [Hz]": [
                            "-" if n.dmf_hz is None else f"{n.dmf_hz:.3f}" for n in cmp.named
                        ],
                    },
                )
            )
            smf_at, dmf_at = abs(cmp.at("smf")), abs(cmp.at("dmf"))
            console.print(
                f"|TR_{r}f| at {cmp.at_hz:g} Hz: SMF {smf_at:.4g} (rel. {cmp.reference_smf}), "
                f"DMF {dmf_at:.4g} (rel. {cmp.reference_dmf}), "
                f"{20 * np.log10(dmf_at / smf_at):+.1f} dB"
            )

        finish(outputs, folder, dmf_payload(cmp, reduced), as_json, show)


# --- clutch-sweep -----------------------------------------------------------------------------


def clutch_stages(loaded: LoadedConfig, names: tuple[str, str] | None) -> tuple[Stage, Stage]:
    """The two stages to combine: ``names`` from transmission.clutch.stages (default: last two)."""
    from ..analysis.sweep import Stage

    tm = loaded.config.transmission
    stages = tm.clutch.stages if tm is not None else None
    if not stages:
        raise ConfigError(
            "clutch-sweep needs the clutch's stages (transmission.clutch.stages)",
            file=loaded.path,
            field="transmission.clutch.stages",
        )
    by_label = {s.label: s for s in stages}
    chosen = names or (stages[-2].label, stages[-1].label)
    for name in chosen:
        if name not in by_label:
            raise ConfigError(
                f"no clutch stage {name!r}; stages: {', '.join(by_label)}",
                file=loaded.path,
                field="transmission.clutch.stages",
            )
    a, b = (Stage(n, by_label[n].stiffness) for n in chosen)
    return a, b


def parse_shares(text: str, first: Stage, second: Stage) -> tuple[list[float], list[str]]:
    """'30:70,20:80' -> shares in the softer stage and labels; numbers go with first:second."""
    shares, labels = [], []
    for item in filter(None, (t.strip() for t in text.split(","))):
        try:
            a, b = (float(v) for v in item.split(":"))
        except ValueError:
            raise ConfigError(
                f"--shares item {item!r} is not 'a:b' (time in k_c{first.label} : time in "
                f"k_c{second.label}), e.g. 30:70"
            ) from None
        if a < 0.0 or b < 0.0 or a + b <= 0.0:
            raise ConfigError(f"--shares item {item!r} needs two non-negative parts, not both 0")
        x_first = a / (a + b)
        shares.append(x_first if first.stiffness <= second.stiffness else 1.0 - x_first)
        labels.append(f"k_c{first.label}:k_c{second.label} = {item}")
    return shares, labels


def sweep_results(
    network: Network,
    stages: tuple[Stage, Stage],
    shares: list[float],
    labels: list[str],
    measured: float | None,
    reduced: bool,
) -> ClutchSweep:
    """Table 6: each stage alone and each share, and the share matching ``measured``."""
    from ..analysis.sweep import clutch_sweep as sweep

    return sweep(network, stages[0], stages[1], shares, labels, measured, reduced)


def sweep_payload(result: ClutchSweep) -> dict[str, Any]:
    return {
        "rows": [
            {
                "label": r.label,
                "share": r.share,
                "stiffness": r.stiffness,
                "frequency_hz": r.frequencies_hz,
            }
            for r in result.rows
        ],
        "measured_hz": result.measured_hz,
        "matching_share": result.matching_share,
    }


def clutch_sweep_run(
    loaded: LoadedConfig,
    *,
    stages: tuple[str, str] | None = None,
    shares: str = DEFAULT_SHARES,
    measured: float | None = 60.0,
    engaged: str | None = None,
    dmf: bool = False,
    reduced: bool = False,
    plots: bool = True,
) -> Run:
    """Table 6's sweep, staged as clutch_sweep.csv/png with its JSON document and table."""
    pair = clutch_stages(loaded, stages)
    xs, labels = parse_shares(shares, *pair)
    network = loaded.network(dmf=dmf, engaged=engaged)
    result = sweep_results(network, pair, xs, labels, measured, reduced)
    if measured is not None and result.matching_share is None:
        import warnings

        warnings.warn(
            f"no time share between k_c{pair[0].label} and k_c{pair[1].label} gives a clutch "
            f"mode at {measured:g} Hz",
            stacklevel=1,
        )
    n = max(r.frequencies_hz.size for r in result.rows)
    outputs = Outputs()
    outputs.add(
        "clutch_sweep.csv",
        csv_bytes(
            {
                "label": [r.label for r in result.rows],
                f"share_in_k_c{result.soft.label} [-]": [r.share for r in result.rows],
                "stiffness [N*m/rad]": [r.stiffness for r in result.rows],
                "clutch_mode_hz": [r.clutch_hz for r in result.rows],
                **{f"f{k}_hz": [r.frequencies_hz[k] for r in result.rows] for k in range(n)},
            }
        ),
    )
    if plots:
        from ..report.plots import paper as plots

        outputs.add("clutch_sweep.png", _png(plots.sweep_figure(result)))

    def show() -> None:
        from ..report.tables import table

        console = _console()
        console.print(
            table(
                f"{network.name}: clutch stages k_c{pair[0].label}, k_c{pair[1].label} "
                f"({'reduced' if reduced else 'full'} model)",
                {
                    "column": [r.label for r in result.rows],
                    f"in k_c{result.soft.label} [%]": [f"{100.0 * r.share:g}" for r in result.rows],
                    "k_eff [N·m/rad]": [f"{r.stiffness:.2f}" for r in result.rows],
                    "clutch mode [Hz]": [r.clutch_hz for r in result.rows],
                    "lowest modes [Hz]": [
                        ", ".join(f"{f:.1f}" for f in r.frequencies_hz[:4]) + ", ..."
                        for r in result.rows
                    ],
                },
            )
        )
        if result.matching_share is not None:
            console.print(
                f"measured {result.measured_hz:g} Hz: share in k_c{result.soft.label} = "
                f"{100 * result.matching_share:.2f} % (k_eff = "
                f"{result.matching_stiffness:.1f} N·m/rad)"
            )

    return Run(outputs, sweep_payload(result), show)


def clutch_sweep(
    config: ConfigArg,
    reduced: ReducedOpt = False,
    stages: Annotated[
        tuple[str, str] | None,
        typer.Option("--stages", help="two clutch stage labels, e.g. --stages 3 4"),
    ] = None,
    shares: Annotated[
        str, typer.Option("--shares", help="time shares first:second stage, comma-separated")
    ] = DEFAULT_SHARES,
    measured: Annotated[
        float | None,
        typer.Option("--measured", help="measured clutch-mode frequency [Hz] (paper Table 6)"),
    ] = 60.0,
    engaged: EngagedOpt = None,
    dmf: DmfOpt = False,
    out: OutOpt = None,
    as_json: JsonOpt = False,
    no_plots: NoPlotsOpt = False,
    amplitude: Annotated[
        str | None,
        typer.Option("--amplitude", help="clutch angle amplitudes A1:A2[:N], e.g. 0.1deg:8deg"),
    ] = None,
    mean_torque: Annotated[
        str, typer.Option("--mean-torque", help="mean clutch torque for --amplitude, N*m")
    ] = "0",
) -> None:
    """Clutch stages and time shares: k_eff and natural frequencies (paper Sec 3.4, Table 6)."""
    with guarded():
        if amplitude is not None:  # stiffness from amplitude: cli/orders.py (issue 5)
            from .orders import clutch_amplitude

            clutch_amplitude(
                config,
                amplitude,
                mean_torque,
                reduced=reduced,
                engaged=engaged,
                dmf=dmf,
                measured=measured,
                out=out,
                as_json=as_json,
                no_plots=no_plots,
            )
            return
        loaded = load(config)
        run = clutch_sweep_run(
            loaded,
            stages=stages,
            shares=shares,
            measured=measured,
            engaged=engaged,
            dmf=dmf,
            reduced=reduced,
            plots=not no_plots,
        )
        folder = output_folder(
            out, loaded.name, *variant_tags(engaged, dmf, reduced), "clutch-sweep"
        )
        finish(run.outputs, folder, run.payload, as_json, run.show)


# --- reproduce --------------------------------------------------------------------------------


def reproduce(
    config: Annotated[
        Path | None,
        typer.Argument(help="driveline YAML config (default: the bundled paper config)"),
    ] = None,
    out: Annotated[
        Path | None, typer.Option("--out", help="output folder (default: outputs/reproduce/)")
    ] = None,
) -> None:
    """Run the whole paper and write report.md: Tables 4-6, Figs 4, 5, 7, 8 and the sweep.

    Exits 0 only if every printed value of Tables 4-6 is reproduced or its difference is traced.
    """
    from importlib.resources import as_file, files

    from .reproduce import run_reproduce

    with guarded():
        if config is not None:
            code = run_reproduce(config, out)
        else:
            with as_file(files("drivetrain_cli") / "data" / "paper.yaml") as bundled:
                code = run_reproduce(bundled, out, shown="drivetrain_cli/data/paper.yaml")
    if code:
        raise typer.Exit(code)

"""`clutch-sweep`: clutch stages and time shares, k_eff and natural frequencies (Sec 3.4, Table 6).

:func:`clutch_sweep_run` stages the sweep for the command and for `batch`; `reproduce` calls
:func:`clutch_stages` and :func:`sweep_results`. With ``--amplitude`` the command hands over to
:mod:`.clutch_amplitude`.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Annotated, Any

import typer

from ..config import LoadedConfig, load
from ..errors import ConfigError
from ..report.export import Outputs, csv_bytes, figure_bytes
from .clutch_amplitude import clutch_amplitude, measured_frequency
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
    check_hz,
    finish,
    guarded,
    output_folder,
    reduced_system,
    rich_console,
    variant_tags,
)

if TYPE_CHECKING:
    from ..analysis.sweep import ClutchSweep, Stage
    from ..model import Network

DEFAULT_SHARES = "30:70,20:80,10:90"


def clutch_stages(
    loaded: LoadedConfig,
    names: tuple[str, str] | None,
    clutch: str | None = None,
    *,
    dmf: bool = False,
    engaged: str | None = None,
) -> tuple[Stage, Stage]:
    """The two stages to combine: ``names`` from transmission.clutch.stages, or from the staged
    spring ``clutch`` of a network (default: the ``clutch`` role); default the last two."""
    from ..analysis.sweep import Stage

    tm = loaded.config.transmission
    stages = tm.clutch.stages if tm is not None and clutch is None else None
    if not stages and (clutch is not None or tm is None):
        from .clutch_amplitude import clutch_curve_of

        curve = clutch_curve_of(loaded, clutch, dmf=dmf, engaged=engaged)
        if curve.size < 2:
            raise OptionError(
                f"the staged spring has one stage ({curve.labels[0]}); nothing to sweep"
            )
        stages = [
            Stage(lab, float(k)) for lab, k in zip(curve.labels, curve.stiffness, strict=True)
        ]
    if not stages:
        raise ConfigError(
            "clutch-sweep needs the clutch's stages (transmission.clutch.stages)",
            file=loaded.path,
            field="transmission.clutch.stages",
        )
    by_label = {s.label: s for s in stages}
    chosen = names or (stages[-2].label, stages[-1].label)
    if chosen[0] == chosen[1]:
        raise OptionError(
            f"--stages names stage {chosen[0]!r} twice; give two different stages of "
            f"{', '.join(by_label)}"
        )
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
            raise OptionError(
                f"--shares item {item!r} is not 'a:b' (time in {first.symbol} : time in "
                f"{second.symbol}), e.g. 30:70"
            ) from None
        if not (math.isfinite(a + b) and a >= 0.0 and b >= 0.0 and a + b > 0.0):
            raise OptionError(
                f"--shares item {item!r} needs two finite, non-negative parts, not both 0"
            )
        x_first = a / (a + b)
        shares.append(x_first if first.stiffness <= second.stiffness else 1.0 - x_first)
        labels.append(f"{first.symbol}:{second.symbol} = {item}")
    if not shares:
        raise OptionError(f"--shares needs at least one item a:b, e.g. {DEFAULT_SHARES}")
    return shares, labels


def sweep_results(
    network: Network,
    stages: tuple[Stage, Stage],
    shares: list[float],
    labels: list[str],
    measured: float | None,
    reduced: bool,
    clutch: str | None = None,
) -> ClutchSweep:
    """Table 6: each stage alone and each share, and the share matching ``measured``."""
    from ..analysis.sweep import clutch_sweep as sweep

    return sweep(network, stages[0], stages[1], shares, labels, measured, reduced, clutch=clutch)


def sweep_payload(result: ClutchSweep) -> dict[str, Any]:
    """The `clutch-sweep --json` document."""
    return {
        "rows": [
            {
                "label": r.label,
                "share": r.share,
                "stiffness": r.stiffness,
                "frequency_hz": r.frequencies_hz,
                "clutch_mode": r.clutch_mode,
                "veering": r.veering,
            }
            for r in result.rows
        ],
        "veering_shares": result.veering_shares,
        "measured_hz": result.measured_hz,
        "matching_share": result.matching_share,
    }


def clutch_sweep_run(
    loaded: LoadedConfig,
    *,
    stages: tuple[str, str] | None = None,
    shares: str = DEFAULT_SHARES,
    measured: float | None = None,
    engaged: str | None = None,
    dmf: bool = False,
    reduced: bool = False,
    plots: bool = True,
    clutch: str | None = None,
) -> Run:
    """Table 6's sweep, staged as clutch_sweep.csv/png with its JSON document and table.

    measured : clutch-mode frequency [Hz] to match (default: transmission.clutch.measured_hz;
    with neither, no matching share).
    """
    pair = clutch_stages(loaded, stages, clutch, dmf=dmf, engaged=engaged)
    measured = measured_frequency(loaded, measured)
    xs, labels = parse_shares(shares, *pair)
    network = loaded.network(dmf=dmf, engaged=engaged)
    if reduced:  # the sweep reduces each row; say once, in terms of the roles, why it cannot
        reduced_system(loaded, network)
    result = sweep_results(network, pair, xs, labels, measured, reduced, clutch)
    if measured is not None and result.matching_share is None:
        import warnings

        warnings.warn(
            f"no time share between {pair[0].symbol} and {pair[1].symbol} gives a clutch "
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
                f"share_in_{result.soft.symbol} [-]": [r.share for r in result.rows],
                "stiffness [N*m/rad]": [r.stiffness for r in result.rows],
                "clutch_mode_hz": [r.clutch_hz for r in result.rows],
                **{f"f{k}_hz": [r.frequencies_hz[k] for r in result.rows] for k in range(n)},
            }
        ),
    )
    if plots:
        from ..report.plots import clutch as plots

        outputs.add("clutch_sweep.png", figure_bytes(plots.sweep_figure(result, name=loaded.name)))

    def show() -> None:
        from ..report.tables import table

        console = rich_console()
        console.print(
            table(
                f"{network.name}: clutch stages {pair[0].symbol}, {pair[1].symbol} "
                f"({'reduced' if reduced else 'full'} model)",
                {
                    "column": [r.label for r in result.rows],
                    f"in {result.soft.symbol} [%]": [f"{100.0 * r.share:g}" for r in result.rows],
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
                f"measured {result.measured_hz:g} Hz: share in {result.soft.symbol} = "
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
        list[str] | None,
        typer.Option(
            "--shares",
            help=f"time shares first:second stage, comma-separated or repeated [{DEFAULT_SHARES}]",
        ),
    ] = None,
    measured: Annotated[
        float | None,
        typer.Option(
            "--measured",
            help="measured clutch-mode frequency [Hz] to match with a time share "
            "[transmission.clutch.measured_hz; none: no matching share]",
        ),
    ] = None,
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
        str | None,
        typer.Option("--mean-torque", help="mean clutch torque for --amplitude, N*m [0]"),
    ] = None,
    clutch: Annotated[
        str | None,
        typer.Option(
            "--clutch", help="the staged spring to sweep: a coupling name [the clutch role]"
        ),
    ] = None,
) -> None:
    """Clutch stages and time shares: k_eff and natural frequencies (paper Sec 3.4, Table 6)."""
    with guarded():
        if measured is not None:
            check_hz(measured, "--measured")
        if amplitude is not None:  # stiffness from amplitude (issue 5)
            if stages is not None or shares is not None:
                raise OptionError(
                    "--stages and --shares choose the time-share sweep; --amplitude sweeps "
                    "every stage by amplitude: drop them, or drop --amplitude"
                )
            clutch_amplitude(
                config,
                amplitude,
                "0" if mean_torque is None else mean_torque,
                reduced=reduced,
                engaged=engaged,
                dmf=dmf,
                measured=measured,
                out=out,
                as_json=as_json,
                no_plots=no_plots,
                clutch=clutch,
            )
            return
        if mean_torque is not None:
            raise OptionError(
                "--mean-torque is the mean clutch torque of the amplitude sweep: add "
                "--amplitude A1:A2, or drop --mean-torque"
            )
        loaded = load(config)
        run = clutch_sweep_run(
            loaded,
            stages=stages,
            shares=DEFAULT_SHARES if shares is None else ",".join(shares),
            measured=measured,
            engaged=engaged,
            dmf=dmf,
            reduced=reduced,
            plots=not no_plots,
            clutch=clutch,
        )
        folder = output_folder(
            out, loaded.name, *variant_tags(engaged, dmf, reduced), "clutch-sweep"
        )
        finish(run.outputs, folder, run.payload, as_json, run.show)

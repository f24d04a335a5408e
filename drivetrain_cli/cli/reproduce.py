"""`reproduce`: the whole paper from one config, written to report.md.

It runs the builders of `reduce`, `dmf` and `clutch-sweep` on the config, checks every printed
value of Tables 4-6 (analysis.paper_tables), computes the evidence the traced explanations quote,
and writes the report, its figures and checks.csv.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from ..config import LoadedConfig, load
from ..errors import ConfigError, ConfigErrors
from ..report.export import Outputs, csv_bytes, figure_bytes
from .common import commit, frf_grid, guarded, output_folder, rich_console
from .dmf import dmf_results
from .engine import firing_hz
from .reduce import reduce_results, shown_responses
from .sweep import clutch_stages, sweep_results

if TYPE_CHECKING:
    from ..analysis.compare import DmfComparison, ReductionComparison
    from ..analysis.paper_tables import Check
    from ..analysis.sweep import ClutchSweep

FIGURES = {
    "fig4": "fig4_mode_shapes.png",
    "fig5": "fig5_mobility.png",
    "fig7": "fig7_dmf_mode_shapes.png",
    "fig8": "fig8_transmissibility.png",
    "sweep": "table6_clutch_sweep.png",
}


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

    with guarded():
        if config is not None:
            code = run_reproduce(config, out)
        else:
            with as_file(files("drivetrain_cli") / "data" / "paper.yaml") as bundled:
                code = run_reproduce(bundled, out, shown="drivetrain_cli/data/paper.yaml")
    if code:
        raise typer.Exit(code)


@dataclass(frozen=True)
class PaperRun:
    """What reproducing the paper from one config computed, before anything is written."""

    reduction: ReductionComparison
    dmf: DmfComparison
    sweep: ClutchSweep
    readings: list
    evidence: dict[str, object]
    checks: tuple[Check, ...]


def paper_run(loaded: LoadedConfig) -> PaperRun:
    """Compute Tables 4-6 from ``loaded`` and check every printed value (no figures, no files)."""
    from ..analysis.paper_tables import TABLE6_MEASURED_HZ, TABLE6_SHARES, check, computed_values
    from ..analysis.sweep import share_readings

    _require_paper_sections(loaded)
    grid = frf_grid(loaded, log=True)  # the 7.6 and 23 Hz modes stay legible beside 273 Hz
    network = loaded.network()
    reduction = reduce_results(loaded, network, None, "lumped", grid)
    dmf = dmf_results(loaded, None, True, firing_hz(loaded), grid)
    first, second = clutch_stages(loaded, None)
    shares = [x for _, x in TABLE6_SHARES]
    labels = [f"k_c{first.label}:k_c{second.label} = {name}" for name, _ in TABLE6_SHARES]
    sweep = sweep_results(network, (first, second), shares, labels, TABLE6_MEASURED_HZ, True)
    values = computed_values(reduction, dmf, sweep)
    readings = share_readings(network, sweep.soft, sweep.stiff, shares)
    evidence = _evidence(loaded, network, values, sweep, readings)
    return PaperRun(reduction, dmf, sweep, readings, evidence, check(values, evidence))


def run_reproduce(config: Path, out: Path | None, shown: str | None = None) -> int:
    """Reproduce the paper from ``config`` into ``out``; returns the exit code (0 or 1)."""
    from ..analysis.paper_tables import EVIDENCE, READINGS, rounded
    from ..report.markdown import reproduce_report
    from ..report.plots import paper as plots

    loaded = load(config)
    run = paper_run(loaded)
    folder = output_folder(out, "reproduce")
    reduction, dmf, sweep, readings = run.reduction, run.dmf, run.sweep, run.readings
    evidence, checks = run.evidence, run.checks

    report = reproduce_report(
        config=shown or str(config),
        checks=checks,
        reduction=reduction,
        dmf=dmf,
        sweep=sweep,
        readings=readings,
        print_limits={label: evidence[key] for key, label in EVIDENCE.items()},
        input_readings=[(name, text.format_map(evidence)) for name, text in READINGS],
        figures=FIGURES,
    )
    outputs = Outputs()
    outputs.add("report.md", report)
    outputs.add(FIGURES["fig4"], figure_bytes(plots.reduction_shapes_figure(reduction, "Fig 4")))
    outputs.add(
        FIGURES["fig5"],
        figure_bytes(
            plots.reduction_mobility_figure(
                reduction, shown_responses(loaded, reduction.reduction.reduced), "Fig 5"
            )
        ),
    )
    outputs.add(FIGURES["fig7"], figure_bytes(plots.dmf_shapes_figure(dmf, "Fig 7")))
    outputs.add(FIGURES["fig8"], figure_bytes(plots.dmf_transmissibility_figure(dmf, "Fig 8")))
    outputs.add(FIGURES["sweep"], figure_bytes(plots.sweep_figure(sweep, loaded.name, "Table 6")))
    outputs.add(
        "checks.csv",
        csv_bytes(
            {
                "table": [c.printed.table for c in checks],
                "row": [c.printed.row for c in checks],
                "column": [c.printed.column for c in checks],
                "paper_hz": [rounded(c.printed.value, c.printed.decimals) for c in checks],
                "computed_hz": [float("nan") if c.computed is None else c.computed for c in checks],
                "status": [c.status for c in checks],
            }
        ),
    )
    written = commit(outputs, folder)
    _summary(checks, folder / "report.md", written)
    return 0 if all(c.ok for c in checks) else 1


def _require_paper_sections(loaded: LoadedConfig) -> None:
    """ConfigErrors for every section of the paper's driveline that the config lacks."""
    config = loaded.config
    if config.transmission is None:
        raise loaded.locate(
            ConfigError(
                "reproduce needs the paper's driveline, a 'transmission:' config (as "
                "drivetrain_cli/data/paper.yaml), not a 'network:'; run this config's analyses "
                "with modes, frf, reduce, dmf and clutch-sweep",
                field="network",
            )
        )
    missing = []
    if config.dmf is None:
        missing.append(("dmf", "a 'dmf:' section (Table 5, Figs 7-8: SMF against DMF)"))
    if config.engine is None or not config.engine.operating_rpm:
        missing.append(("engine", "engine.operating_rpm (Fig 8 is read at the firing frequency)"))
    if not config.transmission.clutch.stages:
        missing.append(("transmission.clutch", "transmission.clutch.stages (Table 6)"))
    if missing:
        raise ConfigErrors(
            [loaded.locate(ConfigError(f"reproduce needs {what}", field=f)) for f, what in missing]
        )


def _evidence(loaded, network, values, sweep, share_readings) -> dict[str, object]:
    """The computed quantities that the traced explanations and readings quote (EVIDENCE)."""
    from ..analysis import solve_modes
    from ..analysis.compare import TABLE5_MODES
    from ..analysis.paper_tables import PRINTED, twice_rounded
    from ..analysis.sweep import model_solver, stiffness_for

    soft, stiff = sweep.soft, sweep.stiff
    readings = {(r.reading, r.share): r.clutch_hz for r in share_readings}
    shares = sorted({r.share for r in share_readings}, reverse=True)
    k_needed = stiffness_for(network, 55.55, soft.stiffness, stiff.stiffness, True)
    dmf_network = loaded.network(dmf=True)
    t4 = [p for p in PRINTED if p.table == "Table 4" and p.key != "table4.14dof.f2"]
    evidence: dict[str, object] = {
        "t4_f2": values["table4.14dof.f2"],
        "t4_f2_twice": twice_rounded(values["table4.14dof.f2"], 1),
        "t4_twice_others": ", ".join(
            f"{values[p.key]:.3f} -> {values[p.key]:.2f} -> "
            f"{twice_rounded(values[p.key], p.decimals):.{p.decimals}f}"
            for p in t4
        ),
        "t5_fly": values["table5.dmf.flywheel"],
        "t5_fly_twice": twice_rounded(values["table5.dmf.flywheel"], 1),
        "t5_fly_full": _mode_hz(solve_modes(model_solver(False)(dmf_network)), "flywheel"),
        "t5_kf_needed": stiffness_for(
            dmf_network, 22.85, 100.0, 2000.0, True, group="flywheel (DMF spring)"
        ),
        "dmf_surging": values["table5.dmf.surging"],
        "dmf_clutch": values["table5.dmf.clutch"],
        "t6_k30": sweep.rows[2].stiffness,
        "t6_f30": values["table6.30:70"],
        "t6_f20": values["table6.20:80"],
        "t6_f10": values["table6.10:90"],
        "t6_full": ", ".join(f"{readings[('stiffness average, full', x)]:.2f}" for x in shares)
        + " Hz",
        "t6_compliance30": readings[("compliance average, reduced", shares[0])],
        "t6_frequency30": readings[("frequency average, reduced", shares[0])],
        "t6_period30": readings[("period average, reduced", shares[0])],
        "t6_k_needed": k_needed,
        "t6_share_needed": 100.0
        * (stiff.stiffness - k_needed)
        / (stiff.stiffness - soft.stiffness),
    }
    text = _dmf_with_text_reading(loaded) or {}
    for key, (title, _) in zip(
        ("text_surging", "text_flywheel", "text_clutch"), TABLE5_MODES, strict=True
    ):
        evidence[key] = text.get(title, float("nan"))
    return evidence


def _mode_hz(modal, name: str) -> float:
    from ..analysis.compare import find_mode

    index = find_mode(modal, name)
    return float("nan") if index is None else float(modal.frequencies_hz[index])


def _dmf_with_text_reading(loaded) -> dict[str, float] | None:
    """Table 5's DMF modes with the text's I_fb = 0.7 I_f (reduced model), None without a DMF."""
    from ..analysis import solve_modes
    from ..analysis.compare import TABLE5_MODES
    from ..analysis.sweep import model_solver

    spec = loaded.config.dmf
    if spec is None or spec.secondary_fraction is None:
        return None
    text = loaded.config.model_copy(
        update={"dmf": spec.model_copy(update={"secondary_fraction": 0.7})}
    )
    modal = solve_modes(model_solver(True)(replace(loaded, config=text).network(dmf=True)))
    return {title: _mode_hz(modal, key) for title, key in TABLE5_MODES}


def _summary(checks, report: Path, written: list[Path]) -> None:
    from rich.table import Table

    from ..analysis.paper_tables import rounded, tally

    colour = {"match": "green", "traced": "yellow", "unexplained": "red", "stale": "red"}
    view = Table(title="Yoon & Lee (2013): printed vs computed", title_justify="left")
    for name in ("table", "cell", "paper [Hz]", "computed [Hz]", "status"):
        view.add_column(name, justify="right" if "Hz" in name else "left")
    for c in checks:
        p = c.printed
        view.add_row(
            p.table,
            f"{p.row}, {p.column}",
            rounded(p.value, p.decimals),
            "-" if c.computed is None else f"{c.computed:.3f}",
            f"[{colour[c.status]}]{c.status}[/]",
        )
    console = rich_console()
    console.print(view)
    failed = [c for c in checks if not c.ok]
    if failed:
        console.print(f"[red]FAIL[/]: {len(failed)} printed value(s) not reproduced, unexplained")
    else:
        count = tally(checks)
        absent = f"; the {count.absent} cell(s) printed '-' have no such mode here either"
        console.print(
            f"[green]reproduced[/]: {count.sentence()}, for reasons traced to the paper (see the "
            f"report){absent if count.absent else ''}"
        )
    console.print(f"report: {report}")
    console.print(f"[dim]wrote {', '.join(str(p) for p in written)}[/dim]")

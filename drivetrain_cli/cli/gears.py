"""`gears`: the modes of every gear (forward, R, N) in one table, figure and Campbell grid."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Annotated, Any

import typer

from ..config import LoadedConfig, load
from ..errors import ConfigError, ModelError
from ..report.export import Outputs, csv_bytes, figure_bytes
from .common import (
    ConfigArg,
    DmfOpt,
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
from .engine import default_orders, engine_of

if TYPE_CHECKING:
    from ..analysis import ModalResult
    from ..analysis.orders import CriticalSpeed

ModesOpt = Annotated[int, typer.Option("--modes", help="elastic modes listed per gear")]


@dataclass(frozen=True)
class GearModes:
    """The modes of one engaged gear and the critical speeds inside the operating range."""

    gear: str
    modal: ModalResult
    surging: int | None  # index into modal: the lowest elastic mode of a connected driveline
    clutch: int | None
    crossings: tuple[CriticalSpeed, ...]


def gear_names(loaded: LoadedConfig) -> list[str]:
    """Forward gears as the config lists them, then R (if the config has one) and N."""
    tm, net = loaded.config.transmission, loaded.config.network
    if tm is None:
        if net is not None and net.gears:
            return [*net.gears, "N"]
        raise ConfigError(
            "gears needs a 'transmission:' config or a network with 'gears:' (this network has "
            "a single, fixed path)",
            file=loaded.path,
        )
    return [*tm.gears, *(["R"] if tm.reverse is not None else []), "N"]


def gear_modes(
    loaded: LoadedConfig, gear: str, *, dmf: bool, reduced: bool, orders: list[float]
) -> GearModes:
    """Solve one gear; the surging mode is the lowest elastic mode when the driveline is one
    connected part with a vehicle (describe.py's definition), none in neutral."""
    from ..analysis import solve_modes
    from ..analysis.orders import critical_speeds
    from ..analysis.sweep import clutch_mode

    system = solver(loaded, reduced)(loaded.network(engaged=gear, dmf=dmf))
    modal = solve_modes(system)
    connected = modal.n_rigid == 1 and "vehicle" in system.roles
    surging = modal.n_rigid if connected and modal.omega.size > 1 else None
    try:
        clutch: int | None = clutch_mode(modal)
    except ModelError:
        clutch = None
    engine, _ = engine_of(loaded)
    from ..config.network_staged import pendulum_absorbers

    pendulums = pendulum_absorbers(loaded.config.network)
    found = critical_speeds(modal, orders, (engine.idle_rpm, engine.max_rpm), pendulums)
    return GearModes(gear, modal, surging, clutch, found)


def gears_run(
    loaded: LoadedConfig,
    *,
    dmf: bool = False,
    reduced: bool = False,
    n_modes: int = 4,
    plots: bool = True,
) -> Run:
    """Every gear's modes, staged as gears.csv/png and campbell_gears.png with JSON and table."""
    if n_modes < 1:
        raise OptionError(f"--modes must be at least 1, got {n_modes}")
    engine, note = engine_of(loaded)
    orders = default_orders(engine)
    results = [
        gear_modes(loaded, g, dmf=dmf, reduced=reduced, orders=orders) for g in gear_names(loaded)
    ]

    def hz(modal: ModalResult, k: int | None) -> float | None:
        return None if k is None else float(modal.frequencies_hz[k])

    payload = {
        "orders": orders,
        "rpm_range": [engine.idle_rpm, engine.max_rpm],
        "gears": [
            {
                "gear": g.gear,
                "n_rigid": g.modal.n_rigid,
                "surging_hz": hz(g.modal, g.surging),
                "clutch_hz": hz(g.modal, g.clutch),
                "modes": [
                    {"description": g.modal.descriptions[k], "frequency_hz": hz(g.modal, k)}
                    for k in range(g.modal.n_rigid, g.modal.omega.size)
                ],
                "critical_speeds": [_crossing(c) for c in g.crossings],
            }
            for g in results
        ],
    }
    columns: dict[str, Any] = {
        "gear": [g.gear for g in results],
        "rigid_body_modes": [g.modal.n_rigid for g in results],
        "surging_hz": [hz(g.modal, g.surging) or float("nan") for g in results],
        "clutch_hz": [hz(g.modal, g.clutch) or float("nan") for g in results],
    }
    for j in range(n_modes):
        columns[f"mode{j + 1}_hz"] = [
            hz(g.modal, g.modal.n_rigid + j) if g.modal.n_rigid + j < g.modal.omega.size
            else float("nan")
            for g in results
        ]  # fmt: skip
    outputs = Outputs()
    outputs.add("gears.csv", csv_bytes(columns))
    if plots:
        from ..report.plots import studies

        elastic = [list(g.modal.frequencies_hz[g.modal.n_rigid :]) for g in results]
        name = results[0].modal.system.name.split(" (")[0]
        outputs.add(
            "gears.png",
            figure_bytes(
                studies.gears_figure(
                    [g.gear for g in results],
                    [e[:n_modes] for e in elastic],
                    f"{name}: natural frequencies per gear",
                )
            ),
        )
        outputs.add(
            "campbell_gears.png",
            figure_bytes(
                studies.campbell_multiples(
                    [g.gear for g in results],
                    elastic,
                    orders,
                    (0.0, engine.max_rpm),
                    (engine.idle_rpm, engine.max_rpm),
                    f"{name}: Campbell diagram per gear",
                )
            ),
        )

    def show() -> None:
        from ..report.tables import table

        console = rich_console()
        console.print(
            f"{note}; orders {', '.join(f'{o:g}' for o in orders)}; critical speeds inside "
            f"{engine.idle_rpm:g}-{engine.max_rpm:g} rpm"
        )
        view: dict[str, Any] = {
            "gear": [g.gear for g in results],
            "rigid": [g.modal.n_rigid for g in results],
            "surging [Hz]": [_cell(hz(g.modal, g.surging)) for g in results],
            "clutch mode [Hz]": [_cell(hz(g.modal, g.clutch)) for g in results],
        }
        for j in range(n_modes):
            view[f"mode {j + 1} [Hz]"] = [
                f"{g.modal.frequencies_hz[g.modal.n_rigid + j]:.2f} "
                f"{g.modal.descriptions[g.modal.n_rigid + j]}"
                if g.modal.n_rigid + j < g.modal.omega.size
                else "-"
                for g in results
            ]
        view["critical speeds [rpm] (order)"] = [
            ", ".join(f"{c.rpm:.0f} ({c.order:g})" for c in g.crossings) or "-" for g in results
        ]
        title = f"{results[0].modal.system.name.split(' (gear')[0]}: modes in every gear"
        console.print(table(title, view))

    return Run(outputs, payload, show)


def _crossing(c: CriticalSpeed) -> dict[str, Any]:
    return {
        "mode": c.mode,
        "description": c.description,
        "frequency_hz": c.frequency_hz,
        "order": c.order,
        "rpm": c.rpm,
    }


def _crossing(c: CriticalSpeed) -> dict[str, Any]:
    return {
        "mode": c.mode,
        "description": c.description,
        "frequency_hz": c.frequency_hz,
        "order": c.order,
        "rpm": c.rpm,
    }


def _cell(value: float | None) -> str:
    return "-" if value is None else f"{value:.2f}"


def gears(
    config: ConfigArg,
    n_modes: ModesOpt = 4,
    dmf: DmfOpt = False,
    reduced: ReducedOpt = False,
    out: OutOpt = None,
    as_json: JsonOpt = False,
    no_plots: NoPlotsOpt = False,
) -> None:
    """Modes of every gear (forward, R, N): surging and clutch modes, critical speeds."""
    with guarded():
        loaded = load(config)
        run = gears_run(loaded, dmf=dmf, reduced=reduced, n_modes=n_modes, plots=not no_plots)
        folder = output_folder(out, loaded.name, *variant_tags(None, dmf, reduced), "gears")
        finish(run.outputs, folder, run.payload, as_json, run.show)

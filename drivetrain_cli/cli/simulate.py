"""`simulate`: nonlinear time-domain runs (backlash, staged clutch, drag) and rattle metrics."""

from __future__ import annotations

import io
import math
from typing import TYPE_CHECKING, Annotated, Any

import numpy as np
import typer

from ..config import LoadedConfig, load
from ..config.simulate import Scenario, Simulate
from ..errors import ConfigError
from ..report.export import Outputs, csv_bytes, figure_bytes
from .common import (
    ConfigArg,
    DmfOpt,
    EngagedOpt,
    JsonOpt,
    NoPlotsOpt,
    OptionError,
    OutOpt,
    Run,
    check_points,
    damping_model,
    finish,
    guarded,
    output_folder,
    parse_span,
    rich_console,
    variant_tags,
)
from .engine import MAX_RPM, engine_of, firing, torque_harmonic
from .views import results_run

if TYPE_CHECKING:
    from ..analysis.time.model import TimeModel
    from ..analysis.time.simulation import Simulation
    from ..analysis.time.study import RattleRun

CSV_ROWS = 2000  # rows of the decimated time-history CSV
SimRpmOpt = Annotated[
    str | None,
    typer.Option("--rpm", help="one speed R, or LO:HI for a sweep of steady runs [rpm]"),
]


def simulate(
    config: ConfigArg,
    scenario: Annotated[
        str | None, typer.Option("--scenario", help="a scenario of simulate.scenarios")
    ] = None,
    rpm: SimRpmOpt = None,
    duration: Annotated[
        float | None, typer.Option("--duration", help="simulated time [s], settling included")
    ] = None,
    points: Annotated[int, typer.Option("--points", help="speeds of an --rpm LO:HI sweep")] = 6,
    engaged: EngagedOpt = None,
    dmf: DmfOpt = False,
    compare_dmf: Annotated[
        bool, typer.Option("--compare-dmf", help="SMF and DMF at every speed (JSON: smf, dmf)")
    ] = False,
    out: OutOpt = None,
    as_json: JsonOpt = False,
    no_plots: NoPlotsOpt = False,
) -> None:
    """Time-domain simulation about the mean rotation, and rattle metrics per loose wheel."""
    with guarded():
        loaded = load(config)
        spec = loaded.config.simulate or Simulate()
        name, chosen = pick_scenario(loaded, spec, scenario)
        speeds = parse_speeds(rpm, loaded, chosen, points)
        length = spec.duration if duration is None else check_duration(duration, spec.settle)
        if compare_dmf:
            if dmf:
                raise OptionError("--compare-dmf runs both flywheels; drop --dmf")
            run = compare_run(loaded, spec, name, chosen, speeds, length, engaged, not no_plots)
            folder = output_folder(
                out, loaded.name, *variant_tags(engaged, False), "simulate-smf-vs-dmf"
            )
        else:
            model, notes = time_model(loaded, chosen, speeds[0], engaged, dmf)
            run = simulate_run(
                loaded, model, spec, name, chosen, speeds, length, notes, not no_plots
            )
            folder = output_folder(out, loaded.name, *variant_tags(engaged, dmf), "simulate")
        finish(run.outputs, folder, run.payload, as_json, run.show)


def compare_run(
    loaded: LoadedConfig,
    spec: Simulate,
    name: str,
    scenario: Scenario,
    speeds: list[float],
    duration: float,
    engaged: str | None,
    plots: bool = True,
) -> Run:
    """SMF and DMF over ``speeds``: impacts per firing cycle of all wheels, CSV, figure, JSON."""
    from ..analysis.time.simulation import SimulationPair

    sides = []
    for dmf in (False, True):
        model, notes = time_model(loaded, scenario, speeds[0], engaged, dmf)
        sides.append(simulation_of(loaded, model, spec, name, scenario, speeds, duration, notes))
    result = SimulationPair(loaded.name, name, *sides)
    run = results_run(result, "rattle_smf_vs_dmf.csv", "rattle_smf_vs_dmf.png", plots)

    def show() -> None:
        for side in sides:
            _show(side)

    return Run(run.outputs, run.payload, show)


def pick_scenario(loaded: LoadedConfig, spec: Simulate, name: str | None) -> tuple[str, Scenario]:
    """The named scenario, the first of ``simulate.scenarios``, or a plain steady one."""
    if not spec.scenarios:
        if name is not None:
            raise OptionError(
                f"--scenario {name!r}: the config has no simulate.scenarios; leave --scenario out"
            )
        return "steady", Scenario()
    if name is None:
        return next(iter(spec.scenarios.items()))
    if name not in spec.scenarios:
        raise OptionError(
            f"--scenario {name!r} is not in simulate.scenarios; candidates: "
            + ", ".join(spec.scenarios)
        )
    return name, spec.scenarios[name]


def parse_speeds(
    text: str | None, loaded: LoadedConfig, scenario: Scenario, points: int
) -> list[float]:
    """Speeds [rpm] to run: --rpm R, --rpm LO:HI (``points`` of them), or the scenario's."""
    engine, _ = engine_of(loaded)
    if text is None:
        if scenario.kind == "idle":
            return [engine.idle_rpm]
        if scenario.rpm is not None:
            return [scenario.rpm]
        if not engine.operating_rpm:
            raise OptionError("no speed: give --rpm, a scenario rpm or engine.operating_rpm")
        return [engine.operating_rpm[0]]
    if ":" in text:
        lo, hi, _ = parse_span(text, "--rpm")
        if lo <= 0.0 or hi > MAX_RPM:
            raise OptionError(f"--rpm {text!r}: need 0 < LO < HI <= {MAX_RPM:g} rpm")
        return list(np.linspace(lo, hi, check_points(points)))
    try:
        value = float(text)
    except ValueError:
        raise OptionError(f"--rpm must be R or LO:HI in rpm, got {text!r}") from None
    if not (math.isfinite(value) and 0.0 < value <= MAX_RPM):
        raise OptionError(f"--rpm must be a speed > 0 and <= {MAX_RPM:g} rpm, got {text!r}")
    return [value]


def check_duration(value: float, settle: float) -> float:
    """``--duration`` [s] if it is finite, at most an hour and longer than the settling time."""
    if not (math.isfinite(value) and settle < value <= 3600.0):
        raise OptionError(
            f"--duration must exceed the settling time simulate.settle = {settle:g} s and be at "
            f"most 3600 s, got {value:g}"
        )
    return value


def _staged_clutch(network):
    """The curve of the network's ``clutch`` role if that coupling is a staged spring."""
    from ..model.clutch import ClutchCurve

    name = network.roles.get("clutch")
    for c in network.couplings:
        if c.name == name and isinstance(getattr(c, "curve", None), ClutchCurve):
            return c.curve
    return None


def time_model(
    loaded: LoadedConfig, scenario: Scenario, rpm: float, engaged: str | None, dmf: bool
) -> tuple[TimeModel, list[str]]:
    """The time-domain model of the config variant, and notes on what it holds."""
    from ..analysis.time.model import LINEAR_NOTE, build_time_model
    from ..model.clutch import ClutchCurve

    spec = loaded.config.simulate or Simulate()
    network = loaded.network(dmf=dmf, engaged=engaged)
    notes = [LINEAR_NOTE + " (here the backlash is simulated)"]
    curve = None
    tm = loaded.config.transmission
    if tm is not None and tm.clutch.stages is not None and not dmf:
        stages = tm.clutch.stages
        curve = ClutchCurve(
            np.array([s.stiffness for s in stages]),
            np.array([s.end_angle for s in stages[:-1]]),
            tuple(s.label for s in stages),
        )
        notes.append(f"clutch: the {curve.size}-stage curve of transmission.clutch.stages")
    elif dmf:
        notes.append("DMF: its spring and the clutch are linear (dmf.stiffness, clutch_stiffness)")
    staged = _staged_clutch(network) if tm is None else None
    preload = spec.clutch_preload
    friction = None
    if staged is not None:  # a network's staged clutch carries its own preload and friction
        curve, preload, friction = staged, staged.preload, staged.friction
        notes.append(f"clutch: the {curve.size}-stage staged spring {network.roles['clutch']!r}")
    if spec.clutch_friction is not None:
        if curve is None or len(spec.clutch_friction) != curve.size:
            raise loaded.locate(
                ConfigError(
                    "simulate.clutch_friction needs one value per clutch stage of "
                    "transmission.clutch.stages (and no --dmf)",
                    field="simulate.clutch_friction",
                )
            )
        friction = np.array(spec.clutch_friction)
    nodes = set(network.names)
    drags = loaded.config.rattle.drag_torques if loaded.config.rattle else {}
    drag = {
        g: (t * scenario.drag_factor, spec.drag_viscous.get(g, 0.0))
        for g, t in drags.items()
        if g in nodes
    }
    skipped = [g for g in drags if g not in nodes]
    if skipped:
        notes.append(f"drag torques of {', '.join(skipped)} skipped: not in the model")
    mean_angle = curve.operating_angle(scenario.mean_torque) if curve is not None else 0.0
    model = build_time_model(
        network,
        clutch=network.roles.get("clutch") if curve is not None else None,
        clutch_curve=curve,
        clutch_preload=preload,
        clutch_friction=friction,
        drag=drag,
        damping=damping_model(loaded, None),
        contact_damping=spec.contact_damping,
        mean_clutch_angle=mean_angle,
        slip_speed=spec.slip_speed,
    )
    if not model.names_b:
        notes.append("no gear mesh has a backlash: no rattle metrics (give gears' backlash)")
    return model, notes


def excitation(loaded: LoadedConfig, model: TimeModel, scenario: Scenario, rpm: float):
    """The engine torque of ``scenario`` at ``rpm``: mean plus every order harmonic given."""
    from ..analysis.time.integrate import Excitation

    engine, _ = engine_of(loaded)
    orders = [h.order for h in engine.harmonics]
    amps = [float(torque_harmonic(engine, o).at(rpm)) * scenario.harmonic_scale for o in orders]
    system = model.system
    return Excitation(
        system.roles.get("engine", system.dofs[0]),
        float(rpm),
        scenario.mean_torque,
        np.array(orders, dtype=float),
        np.array(amps, dtype=float),
        system.roles.get("vehicle"),
    )


def simulation_of(
    loaded: LoadedConfig,
    model: TimeModel,
    spec: Simulate,
    name: str,
    scenario: Scenario,
    speeds: list[float],
    duration: float,
    notes: list[str],
) -> Simulation:
    """Run ``scenario`` at every speed [rpm] for ``duration`` [s] and take the rattle metrics."""
    from ..analysis.time.integrate import COMPILED
    from ..analysis.time.kernel import available
    from ..analysis.time.simulation import simulation
    from ..analysis.time.study import rattle_run

    engine, _ = engine_of(loaded)
    fo = firing(engine)
    notes = list(notes)
    method = spec.method
    if method == "auto":
        method = COMPILED if available() else "RK45"
        if method == "RK45":
            notes.append("numba is not installed: scipy RK45 (slow; pip install numba)")
    elif method == COMPILED and not available():
        raise OptionError("simulate.method DP54-numba needs numba: pip install numba")
    runs = []
    for rpm in speeds:
        ex = excitation(loaded, model, scenario, rpm)
        runs.append(rattle_run(model, ex, name, fo, duration, spec.settle, method, spec.rtol))
    return simulation(model.system.name, notes, spec.settle, runs)


def simulate_run(
    loaded: LoadedConfig,
    model: TimeModel,
    spec: Simulate,
    name: str,
    scenario: Scenario,
    speeds: list[float],
    duration: float,
    notes: list[str],
    plots: bool = True,
) -> Run:
    """Run every speed; stage the histories (one speed), metrics, plots and the JSON."""
    result = simulation_of(loaded, model, spec, name, scenario, speeds, duration, notes)
    outputs = Outputs()
    if len(result.runs) == 1:
        run = result.histories[0]
        outputs.add("rattle.csv", csv_bytes(result.columns()))
        outputs.add("simulate.npz", history_npz(run))
        outputs.add("simulate.csv", csv_bytes(decimated(run)))
        if plots and result.backlash:
            for file, figure in result.figures():
                outputs.add(file, figure_bytes(figure))
    else:
        outputs.add("rattle_sweep.csv", csv_bytes(result.columns()))
        if plots:
            outputs.add("rattle_sweep.png", figure_bytes(result.plot()))
    return Run(outputs, result.to_dict(), lambda: _show(result))


def _show(result: Simulation) -> None:
    """The summary line, the notes and one table per speed."""
    console = rich_console()
    console.print(result.summary)
    for note in result.notes:
        console.print(f"[dim]{note}[/dim]")
    for r in result.runs:
        console.print(r.table())


def history_npz(run: RattleRun) -> bytes:
    """The whole history: t [s], theta [rad], omega [rad/s], DOF names, mesh deflections [m]."""
    h = run.history
    buffer = io.BytesIO()
    np.savez_compressed(
        buffer,
        t=h.t,
        theta=h.theta,
        omega=h.omega,
        dofs=np.array(h.model.system.dofs),
        mesh_deflection=h.model.D_b @ h.theta,
        meshes=np.array(h.model.names_b),
        half_backlash=h.model.backlash.half,
        settle=np.array(h.settle),
    )
    return buffer.getvalue()


def decimated(run: RattleRun) -> dict[str, Any]:
    """The history on a uniform grid of at most :data:`CSV_ROWS` rows (linear interpolation)."""
    h = run.history
    grid = np.linspace(h.t[0], h.t[-1], min(CSV_ROWS, h.t.size))
    columns: dict[str, Any] = {"t_s": grid}
    for k, dof in enumerate(h.model.system.dofs):
        columns[f"{dof}_rad"] = np.interp(grid, h.t, h.theta[k])
    x = h.model.D_b @ h.theta
    for k, mesh in enumerate(h.model.names_b):
        columns[f"{mesh}_deflection_m"] = np.interp(grid, h.t, x[k])
    return columns

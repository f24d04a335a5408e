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

if TYPE_CHECKING:
    from ..analysis.time.model import TimeModel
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
    payload: dict[str, Any] = {}
    rates: dict[str, np.ndarray] = {}
    shows = []
    for variant in ("smf", "dmf"):
        model, notes = time_model(loaded, scenario, speeds[0], engaged, variant == "dmf")
        run = simulate_run(loaded, model, spec, name, scenario, speeds, duration, notes, False)
        runs = run.payload.get("runs", [run.payload])
        payload[variant] = run.payload
        rates[f"{variant.upper()}: {model.system.name}"] = np.array(
            [sum(w["impacts_per_cycle"] for w in r["wheels"]) for r in runs]
        )
        shows.append(run.show)
    outputs = Outputs()
    columns = {"rpm": speeds} | {f"impacts_per_cycle {k}": list(v) for k, v in rates.items()}
    outputs.add("rattle_smf_vs_dmf.csv", csv_bytes(columns))
    if plots:
        from ..report.plots.time import contrast_figure

        title = f"{loaded.name}: rattle in time, scenario {name!r}"
        figure = contrast_figure(np.array(speeds), rates, title)
        outputs.add("rattle_smf_vs_dmf.png", figure_bytes(figure))

    def show() -> None:
        for item in shows:
            item()

    return Run(outputs, payload, show)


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
    from ..analysis.time.integrate import COMPILED
    from ..analysis.time.kernel import available
    from ..analysis.time.study import rattle_run

    engine, _ = engine_of(loaded)
    fo = firing(engine)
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
    outputs = Outputs()
    if len(runs) == 1:
        run = runs[0]
        payload: dict[str, Any] = {**run.to_dict(), "model": model.system.name, "notes": notes}
        outputs.add("rattle.csv", csv_bytes(run.columns()))
        outputs.add("simulate.npz", history_npz(run))
        outputs.add("simulate.csv", csv_bytes(decimated(run)))
        if plots and model.names_b:
            for file, figure in run_figures(run):
                outputs.add(file, figure_bytes(figure))
    else:
        payload = {
            "scenario": name,
            "model": model.system.name,
            "integrator": runs[0].history.integrator,
            "duration_s": runs[0].history.duration,
            "settle_s": spec.settle,
            "rpm": [r.rpm for r in runs],
            "runs": [r.to_dict() for r in runs],
            "notes": notes,
        }
        columns: dict[str, list[Any]] = {"rpm": []}
        for r in runs:
            view = r.columns()
            columns["rpm"] += [r.rpm] * len(view["mesh"])
            for key, values in view.items():
                columns.setdefault(key, []).extend(values)
        outputs.add("rattle_sweep.csv", csv_bytes(columns))
        if plots:
            from ..report.plots.time import contrast_figure

            rate = np.array([sum(r.impacts_per_cycle(w) for w in r.wheels) for r in runs])
            figure = contrast_figure(
                np.array(speeds), {model.system.name: rate}, f"{model.system.name}: rattle"
            )
            outputs.add("rattle_sweep.png", figure_bytes(figure))

    def show() -> None:
        from ..report.tables import table

        console = rich_console()
        h = runs[0].history
        console.print(
            f"{model.system.name}: scenario {name!r}, {h.integrator}; {h.duration:g} s simulated, "
            f"first {h.settle:g} s discarded; real-time factor {h.real_time_factor:.3g}"
        )
        for note in notes:
            console.print(f"[dim]{note}[/dim]")
        for r in runs:
            c = r.columns()
            view = {  # the CSV and JSON hold every metric; the table the main ones
                "mesh": c["mesh"],
                "wheel": c["dof"],
                "drive/s": [f"{v:.0f}" for v in c["impacts_per_s"]],
                "coast/s": [f"{v:.0f}" for v in c["coast_impacts_per_s"]],
                "/cycle": [f"{v:.1f}" for v in c["impacts_per_cycle"]],
                "v rms m/s": [f"{v:.3f}" for v in c["impact_velocity_rms_m_s"]],
                "contact": [f"{v:.2f}" for v in c["contact_fraction"]],
                "free": [f"{v:.2f}" for v in c["free_fraction"]],
                "F std N": [f"{v:.0f}" for v in c["mesh_force_std_n"]],
                "Iθ̈/T_d": [f"{v:.2f}" for v in c["linear_inertia_drag_ratio"]],
            }
            console.print(table(f"rattle at {r.rpm:g} rpm (steady part)", view))

    return Run(outputs, payload, show)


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


def run_figures(run: RattleRun) -> list[tuple[str, Any]]:
    """The four figures of one run (steady part)."""
    from ..analysis.time.metrics import impacts, mesh_states, order_spectrum
    from ..report.plots.time import (
        backlash_figure,
        impact_figure,
        phase_figure,
        spectrum_figure,
    )

    model = run.history.model
    t, x, v, _, side = mesh_states(run.history)
    b = model.backlash.half[:, None]
    ratio = side[:, None] * x / b
    names = [f"{m} ({w.dof})" for m, w in zip(model.names_b, run.wheels, strict=True)]
    title = f"{model.system.name}, {run.rpm:g} rpm"
    cycle = 2.0 * np.pi / (run.firing_order * run.history.excitation.speed)
    last = t >= t[-1] - 4.0 * cycle
    hits = []
    for j in range(len(names)):
        found = impacts(t, ratio[j] * b[j], side[j] * v[j], float(b[j, 0]))
        hits.append((360.0 * ((found.times / cycle) % 1.0), found.speeds, found.drive))
    orders, amps = order_spectrum(run.history, model.D_b)
    return [
        ("backlash.png", backlash_figure(t[last], ratio[:, last], names, title)),
        ("phase.png", phase_figure(ratio[:, last], side[:, None] * v[:, last], names, title)),
        ("impacts.png", impact_figure(hits, names, title)),
        ("spectrum.png", spectrum_figure(orders, amps, names, title)),
    ]

"""`sweep`: natural frequencies over a 1-D or 2-D grid of any numeric config field.

The model is assembled (or reduced) once; each ``--set`` parameter becomes its effect on M and K
(:func:`drivetrain_cli.analysis.batched.linearise`) and the grid is solved as stacked
eigenproblems, with the modes tracked by MAC from one grid point to its neighbour.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from typing import TYPE_CHECKING, Annotated, Any

import numpy as np
import typer

from ..config import LoadedConfig, load
from ..config.paths import PathError, numeric_fields, parse_value, with_values
from ..errors import ModelError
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
    from ..analysis import ModalResult
    from ..analysis.batched import Builder, Mapper
    from ..analysis.study_results import ParameterSweep
    from ..model import System

MAX_VARIANTS = 10_000_000  # grid points of one sweep
SetOpt = Annotated[
    list[str],
    typer.Option(
        "--set",
        help="PATH=LO:HI:N, a numeric config field as in the YAML with its range, e.g. "
        "transmission.clutch.stiffness=500:2000:100; values may carry units; repeat (twice) "
        "for a 2-D grid",
    ),
]


DaskOpt = Annotated[
    str | None,
    typer.Option(
        "--dask",
        envvar="DRIVETRAIN_DASK",
        help="dask.distributed scheduler address (tcp://host:8786) to solve the chunks on; "
        "needs pip install 'drivetrain[dask]'",
    ),
]


@contextmanager
def chunk_mapper(address: str | None) -> Iterator[Mapper | None]:
    """None (chunks solved here, one at a time) or a mapper that sends them to the Dask
    scheduler at ``address``; dask is imported only when asked for."""
    if not address:
        yield None
        return
    try:
        from distributed import Client
    except ImportError:
        raise OptionError(
            "--dask needs dask.distributed: pip install 'drivetrain[dask]' (or unset "
            "DRIVETRAIN_DASK)"
        ) from None
    try:
        client = Client(address)  # connect timeout: distributed.comm.timeouts.connect
    except (OSError, TimeoutError, ValueError) as exc:
        raise OptionError(f"--dask {address}: cannot reach the scheduler ({exc})") from None

    def mapper(task: Any, blocks: list[np.ndarray]) -> Iterator[Any]:
        for future in client.map(task, blocks, pure=False):
            yield future.result()

    try:
        yield mapper
    finally:
        client.close()


@dataclasses.dataclass(frozen=True)
class Axis:
    """One swept parameter: its config path and its values (SI)."""

    path: str
    values: np.ndarray


def builder(
    loaded: LoadedConfig, *, engaged: str | None, dmf: bool, reduced: bool
) -> tuple[Builder, System]:
    """The variant builder (config values -> System) of a model variant, and its base system."""
    solve = solver(loaded, reduced)

    def build(values: Mapping[str, float]) -> System:
        config = with_values(loaded.config, values) if values else loaded.config
        return solve(dataclasses.replace(loaded, config=config).network(dmf=dmf, engaged=engaged))

    return build, build({})


def parse_set(loaded: LoadedConfig, text: str, log: bool) -> Axis:
    """'PATH=LO:HI:N' -> the axis, LO and HI read with the field's units; geometric if ``log``."""
    path, sep, span = text.partition("=")
    parts = span.split(":")
    if not sep or len(parts) != 3:
        raise OptionError(f"--set must be PATH=LO:HI:N, got {text!r}")
    path = path.strip()
    try:
        lo, hi = (parse_value(loaded.config, path, p) for p in parts[:2])
    except PathError as exc:
        raise OptionError(f"--set {text!r}: {exc}") from None
    try:
        n = int(parts[2])
    except ValueError:
        raise OptionError(f"--set {text!r}: N must be a whole number, got {parts[2]!r}") from None
    if not 2 <= n <= MAX_VARIANTS:
        raise OptionError(f"--set {text!r}: N must be from 2 to {MAX_VARIANTS}")
    if not lo < hi:
        raise OptionError(f"--set {text!r}: needs LO < HI")
    if log and lo <= 0.0:
        raise OptionError(f"--set {text!r}: --log needs LO > 0")
    values = np.geomspace(lo, hi, n) if log else np.linspace(lo, hi, n)
    return Axis(path, values)


def mode_labels(modal: ModalResult) -> tuple[list[str], int | None]:
    """Display text of each elastic mode, and the index (among them) of the clutch mode."""
    from ..analysis.sweep import clutch_mode

    r = modal.n_rigid
    labels = list(modal.descriptions[r:])
    try:
        clutch: int | None = clutch_mode(modal) - r
    except ModelError:
        clutch = None
    return labels, clutch


def sweep_run(
    loaded: LoadedConfig,
    sets: list[str],
    *,
    log: bool = False,
    engaged: str | None = None,
    dmf: bool = False,
    reduced: bool = False,
    track: bool = True,
    plots: bool = True,
    dask: str | None = None,
) -> Run:
    """The sweep, staged as sweep.csv/png with its JSON document and table."""
    result = parameter_sweep(
        loaded, sets, log=log, engaged=engaged, dmf=dmf, reduced=reduced, track=track, dask=dask
    )
    return results_run(result, "sweep.csv", "sweep.png", plots, before=result.notes)


def parameter_sweep(
    loaded: LoadedConfig,
    sets: list[str],
    *,
    log: bool = False,
    engaged: str | None = None,
    dmf: bool = False,
    reduced: bool = False,
    track: bool = True,
    dask: str | None = None,
) -> ParameterSweep:
    """Natural frequencies over the grid of ``sets`` ('PATH=LO:HI:N', one or two)."""
    from ..analysis import solve_modes
    from ..analysis.batched import grid_values, linearise, solve_variants
    from ..analysis.study_results import ParameterSweep

    if not 1 <= len(sets) <= 2:
        raise OptionError("give one --set for a 1-D sweep or two for a 2-D grid")
    axes = [parse_set(loaded, s, log) for s in sets]
    if len({a.path for a in axes}) != len(axes):
        raise OptionError(f"--set names {axes[0].path} twice; give two different fields")
    if math.prod(a.values.size for a in axes) > MAX_VARIANTS:
        raise OptionError(f"the grid has more than {MAX_VARIANTS} points; use fewer")
    build, base = builder(loaded, engaged=engaged, dmf=dmf, reduced=reduced)
    fields = numeric_fields(loaded.config)
    params = []
    for a in axes:
        p0 = fields[a.path]
        probes = [
            v for v in (a.values[0], a.values[-1], 0.5 * (a.values[0] + a.values[1])) if v != p0
        ]
        try:
            params.append(linearise(build, base, a.path, p0, probes[:2]))
        except (PathError, ModelError) as exc:
            raise OptionError(f"--set {a.path}: {exc}") from None
    values, order = grid_values([a.values for a in axes])
    first = solve_modes(build({a.path: float(v) for a, v in zip(axes, values[0], strict=True)}))
    with chunk_mapper(dask) as mapper:
        result = solve_variants(
            base, params, values, track=track, build=build, n_rigid=first.n_rigid, mapper=mapper
        )
    shape = tuple(a.values.size for a in axes)
    r = result.n_rigid
    freqs = result.frequencies_hz[order][:, r:].reshape(*shape, -1)
    labels, clutch = mode_labels(first)
    if not track:
        labels = [f"mode {k + 1} (by order)" for k in range(len(labels))]
        clutch = None
    engine = loaded.config.engine
    firing = None
    if engine is not None:
        from ..analysis.orders import firing_order

        firing = firing_order(engine.cylinders, engine.strokes)
    notes = tuple(
        f"{p.name}: "
        + (p.note or {"spring": "k·d·dᵀ", "inertia": "through T", "affine": "affine"}[p.how])
        for p in params
    )
    return ParameterSweep(
        base.name,
        tuple(a.path for a in axes),
        tuple(a.values for a in axes),
        freqs,
        tuple(labels),
        clutch,
        track,
        tuple(result.rebuilt),
        {p.name: p.how for p in params},
        notes,
        firing,
        log,
    )


def sweep(
    config: ConfigArg,
    set_: SetOpt,
    log: Annotated[bool, typer.Option("--log", help="geometric spacing of every --set")] = False,
    no_track: Annotated[
        bool, typer.Option("--no-track", help="ascending frequencies, no tracking by MAC")
    ] = False,
    engaged: EngagedOpt = None,
    dmf: DmfOpt = False,
    reduced: ReducedOpt = False,
    dask: DaskOpt = None,
    out: OutOpt = None,
    as_json: JsonOpt = False,
    no_plots: NoPlotsOpt = False,
) -> None:
    """Natural frequencies over a 1-D or 2-D grid of config fields (batched, modes tracked)."""
    with guarded():
        loaded = load(config)
        run = sweep_run(
            loaded,
            set_,
            log=log,
            engaged=engaged,
            dmf=dmf,
            reduced=reduced,
            track=not no_track,
            plots=not no_plots,
            dask=dask,
        )
        folder = output_folder(out, loaded.name, *variant_tags(engaged, dmf, reduced), "sweep")
        finish(run.outputs, folder, run.payload, as_json, run.show)

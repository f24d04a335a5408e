"""Natural frequencies over a 1-D or 2-D grid of any numeric config field.

The model is assembled (or reduced) once; each swept field becomes its effect on M and K
(:func:`drivetrain_cli.analysis.batched.linearise`) and the grid is solved as stacked
eigenproblems, with the modes tracked by MAC from one grid point to its neighbour.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np

from ..config import LoadedConfig
from ..config.paths import PathError, numeric_fields, parse_value, with_values
from ..errors import ModelError, OptionError
from .mappers import chunk_mapper
from .variant import solver

if TYPE_CHECKING:
    from ..analysis import ModalResult
    from ..analysis.batched import Builder
    from ..analysis.study_results import ParameterSweep
    from ..model import System

MAX_VARIANTS = 10_000_000  # grid points of one sweep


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


def axis_of(
    loaded: LoadedConfig, path: str, lo: float, hi: float, n: int, log: bool = False
) -> Axis:
    """The axis of the numeric config field ``path`` from ``lo`` to ``hi`` (SI), ``n`` values,
    geometric if ``log``: the typed form of one ``sets`` entry of :func:`parameter_sweep`."""
    if path not in numeric_fields(loaded.config):
        try:
            parse_value(loaded.config, path, "1")
        except PathError as exc:
            raise OptionError(f"sets: {exc}", option="sets") from None
        raise OptionError(f"sets: {path} is not a numeric config field", option="sets")
    lo, hi = float(lo), float(hi)
    if isinstance(n, bool) or int(n) != n or not 2 <= n <= MAX_VARIANTS:
        raise OptionError(f"sets: {path}: n must be from 2 to {MAX_VARIANTS}, got {n}")
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
        raise OptionError(f"sets: {path}: needs finite lo < hi, got ({lo:g}, {hi:g})")
    if log and lo <= 0.0:
        raise OptionError(f"sets: {path}: log needs lo > 0, got {lo:g}")
    n = int(n)
    return Axis(path, np.geomspace(lo, hi, n) if log else np.linspace(lo, hi, n))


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


def parameter_sweep(
    loaded: LoadedConfig,
    sets: Sequence[str | Axis],
    *,
    log: bool = False,
    engaged: str | None = None,
    dmf: bool = False,
    reduced: bool = False,
    track: bool = True,
    dask: str | None = None,
) -> ParameterSweep:
    """Natural frequencies over the grid of ``sets`` (one or two: 'PATH=LO:HI:N' texts, or
    :class:`Axis` of :func:`axis_of`)."""
    from ..analysis import solve_modes
    from ..analysis.batched import grid_values, linearise, solve_variants
    from ..analysis.study_results import ParameterSweep

    if not 1 <= len(sets) <= 2:
        raise OptionError("give one --set for a 1-D sweep or two for a 2-D grid")
    axes = [s if isinstance(s, Axis) else parse_set(loaded, s, log) for s in sets]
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

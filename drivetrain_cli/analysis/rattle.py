"""Rattle risk from the steady response to an engine order.

Two criteria:

* **acceleration ratio** (paper Sec. 3.1, from its measurements in Fig 3): rattle is assumed
  where the gearbox (input shaft) acceleration exceeds the engine (flywheel; with a DMF the
  primary mass) acceleration, |θ̈_gearbox| > |θ̈_engine|, both 0-peak at the same order. Both
  scale with the torque amplitude, so the criterion does not need it.
* **drag-torque threshold** for each loose (unloaded) wheel: the drag torque T_d [N·m] (oil
  churning, bearings) holds the wheel against one flank; the mesh must supply its inertia torque
  I·θ̈, and the wheel leaves the flank — it rattles — where I·|θ̈| > T_d (Singh, Xie & Comparin,
  "Analysis of automotive neutral gear rattle", J. Sound Vib. 131, 1989, the paper's ref. 11).
  This needs the real torque amplitude of the order.

Ranges are intervals of speed where a margin m(rpm) is > 0; crossings found on the grid are
refined on the exact margin (regula falsi, Illinois variant).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import ModelError
from ..model import System
from .orders import OrderResponse, bracketed_root
from .results import serializable

Range = tuple[float, float]


def exceedance_ranges(
    x: np.ndarray, margin: np.ndarray, exact: Callable[[float], float] | None = None
) -> tuple[Range, ...]:
    """Intervals of ``x`` (ascending) where ``margin`` > 0.

    Each crossing between two samples is found by linear interpolation, or by a bracketed root
    search on ``exact(x)`` (the margin as a function) when given, strictly between them. A
    range open at an end of the grid is closed there.
    """
    x, m = np.asarray(x, dtype=float), np.asarray(margin, dtype=float)
    if x.shape != m.shape or x.ndim != 1 or x.size < 2 or np.any(np.diff(x) <= 0.0):
        raise ModelError("need an ascending grid and one margin value per grid point")
    positive = m > 0.0

    def crossing(i: int) -> float:
        lo, hi = x[i], x[i + 1]
        if exact is not None:
            a, b = exact(lo), exact(hi)
            if (a > 0.0) != (b > 0.0) and a != 0.0 and b != 0.0:
                # strictly between the samples, whose margins differ in sign: a margin that
                # jumps at a sample (the idle point, :class:`~.orders.IdleHarmonic`) must not
                # put a range's end on the sample outside it
                at = bracketed_root(exact, lo, hi, xtol=1e-12)
                return float(np.clip(at, np.nextafter(lo, hi), np.nextafter(hi, lo)))
        return float(lo + (hi - lo) * m[i] / (m[i] - m[i + 1]))

    ranges: list[Range] = []
    start = float(x[0]) if positive[0] else None
    for i in np.flatnonzero(positive[:-1] != positive[1:]):
        at = crossing(int(i))
        if positive[i + 1]:
            start = at
        else:
            assert start is not None
            ranges.append((start, at))
            start = None
    if start is not None:
        ranges.append((start, float(x[-1])))
    return tuple(ranges)


@serializable
@dataclass(frozen=True)
class RatioRattle:
    """Paper Sec. 3.1: rattle where |θ̈_gearbox|/|θ̈_engine| > 1.

    ratio : (r,) acceleration ratio [-]; ranges : speed intervals [rpm].
    """

    engine: str
    gearbox: str
    ratio: np.ndarray
    ranges: tuple[Range, ...]


def ratio_rattle(response: OrderResponse, engine: str, gearbox: str) -> RatioRattle:
    """Rattle ranges [rpm] by the acceleration-ratio criterion of paper Sec. 3.1."""
    system = response.problem.modal.system
    se, sg = system.selector(engine), system.selector(gearbox)
    a_engine, a_gearbox = np.abs(se @ response.acceleration), np.abs(sg @ response.acceleration)
    if np.any(a_engine == 0.0) or np.any(a_gearbox == 0.0):
        raise ModelError(
            f"the acceleration ratio needs {engine!r} and {gearbox!r} both to move under the "
            "engine torque; one of them stands still (is it cut off, as in neutral?)"
        )
    ratio = a_gearbox / a_engine

    def exact(rpm: float) -> float:
        a = response.problem.acceleration(rpm)[:, 0]
        return float(np.log(abs(sg @ a)) - np.log(abs(se @ a)))

    return RatioRattle(
        engine, gearbox, ratio, exceedance_ranges(response.rpm, np.log(ratio), exact)
    )


@serializable
@dataclass(frozen=True)
class DragRattle:
    """One loose wheel: inertia [kg·m²], drag torque [N·m], inertia torque I·|θ̈| (r,) [N·m]."""

    gear: str
    inertia: float
    drag_torque: float
    inertia_torque: np.ndarray
    ranges: tuple[Range, ...]


@dataclass(frozen=True, eq=False)
class DragSite:
    """Where a drag torque holds a loose wheel on its flank.

    gear : the wheel's name ('a+b' for loose wheels rigidly joined, which leave the flank
    together). row : (n,) selector s, θ_site = s·θ [-]. inertia : I [kg·m²] and drag : T_d [N·m],
    both referred to that coordinate.
    """

    gear: str
    row: np.ndarray
    inertia: float
    drag: float


def _positive_drag(gear: str, drag: float) -> float:
    if not drag > 0.0:
        raise ModelError(f"drag torque of {gear!r} must be > 0 N·m, got {drag}")
    return float(drag)


def drag_sites(
    system: System,
    drag_torques: Mapping[str, float],
    inertias: Mapping[str, float] | None = None,
) -> tuple[DragSite, ...]:
    """One site per named wheel, read at the wheel's own coordinate (``system.selector``).

    drag_torques : DOF or node name → T_d [N·m] > 0. inertias : name → I [kg·m²]. By default I
    is the model's inertia matrix at that DOF, M[j, j], which is the wheel's own inertia when the
    wheel is a DOF of its own, as every loose wheel of the transmission template is. It is not
    for a node folded into another DOF (M[j, j] holds every inertia welded or rigidly meshed
    there, reflected), so such a node needs its inertia in ``inertias``; and in a reduced model
    it holds only where the wheel keeps its own coordinate (scale 1; a loose wheel does, being
    joined by its flexible mesh alone). Which wheels are loose is not judged here: see
    :func:`loose_drag_sites`.
    """
    sites = []
    for gear, drag in drag_torques.items():
        drag = _positive_drag(gear, drag)
        given = (inertias or {}).get(gear)
        if given is None and gear not in system.dofs:
            folded = system.dofs[system.index(gear)]
            raise ModelError(
                f"{gear!r} is folded into DOF {folded!r} by a rigid "
                "link, so its own inertia is not in the model's matrix; give it in 'inertias'",
                dof=folded,
                field="inertia",
            )
        j = system.index(gear)
        inertia = float(system.M[j, j]) if given is None else float(given)
        if not inertia > 0.0:
            raise ModelError(f"inertia of {gear!r} must be > 0 kg·m², got {inertia}")
        sites.append(DragSite(gear, system.selector(gear), inertia, drag))
    return tuple(sites)


def loose_drag_sites(
    system: System, drag_torques: Mapping[str, float], loose: frozenset[str]
) -> tuple[tuple[DragSite, ...], tuple[str, ...]]:
    """The drag torques that apply in this variant, and a note for each one that does not.

    ``loose`` : the nodes off the drive torque's path (:func:`..model.topology.loose_nodes`). A
    wheel on the path (welded by its synchro, or rigidly geared, to a loaded shaft) is held by
    the drive torque, so its drag is not a rattle criterion; a wheel not in the model (a reduced
    one) is skipped. Loose wheels that share one DOF (rigidly joined) leave the flank together:
    the site is the coordinate of the first of them named in ``drag_torques``, θ_0 = t_0·θ_j,
    with I = M[j, j]/t_0² (their inertias referred to it) and T_d = Σ |t/t_0|·T_d over them
    (each drag referred by its speed ratio, virtual work; Friswell et al. 2010, §2.4). A wheel
    alone in its DOF has t = 1 and its own inertia. Nothing depends on the network's names or
    declaration order.
    """
    rows, columns = system.T.nonzero()
    where = {system.nodes[int(r)]: (int(c), int(r)) for r, c in zip(rows, columns, strict=True)}
    groups: dict[int, list[str]] = {}
    missing, loaded = [], []
    for gear, drag in drag_torques.items():
        _positive_drag(gear, drag)
        if gear not in where:
            missing.append(gear)
        elif gear not in loose:
            loaded.append(gear)
        else:
            groups.setdefault(where[gear][0], []).append(gear)
    notes = []
    if missing:
        notes.append(f"drag torques of {', '.join(missing)} skipped: not in the model")
    if loaded:
        notes.append(
            f"drag torques of {', '.join(loaded)} skipped: on the drive torque's path in this "
            "variant (held by the drive torque, not by their drag)"
        )
    sites = []
    for j, gears in groups.items():
        ratio = {g: float(system.T[where[g][1], j]) for g in gears}
        t0 = ratio[gears[0]]  # referred to the first named wheel's own coordinate θ_0 = t0·θ_j
        drag = sum(abs(ratio[g] / t0) * float(drag_torques[g]) for g in gears)
        row = np.zeros(system.size)
        row[j] = t0
        sites.append(DragSite("+".join(gears), row, float(system.M[j, j]) / t0**2, drag))
    return tuple(sites), tuple(notes)


def drag_rattle(
    response: OrderResponse,
    drag_torques: Mapping[str, float],
    inertias: Mapping[str, float] | None = None,
) -> tuple[DragRattle, ...]:
    """:func:`site_rattle` at the named wheels (:func:`drag_sites`)."""
    system = response.problem.modal.system
    return site_rattle(response, drag_sites(system, drag_torques, inertias))


def site_rattle(response: OrderResponse, sites: Sequence[DragSite]) -> tuple[DragRattle, ...]:
    """Speed ranges [rpm] where a loose wheel's inertia torque I·|θ̈| exceeds its drag torque.

    The wheel's own inertia I and its own absolute acceleration θ̈ (0-peak) count: the mesh must
    supply I·θ̈ to keep the wheel on its drive flank against T_d (Singh et al. 1989).
    """
    found = []
    for site in sites:
        s, inertia, drag = site.row, site.inertia, site.drag
        torque = inertia * np.abs(s @ response.acceleration)
        with np.errstate(divide="ignore"):  # a wheel the torque does not reach: log 0 = −inf
            margin = np.log(torque) - np.log(drag)

        def exact(
            rpm: float, s: np.ndarray = s, inertia: float = inertia, drag: float = drag
        ) -> float:
            a = response.problem.acceleration(rpm)[:, 0]
            return float(np.log(inertia * abs(s @ a)) - np.log(drag))

        ranges = exceedance_ranges(response.rpm, margin, exact)
        found.append(DragRattle(site.gear, inertia, drag, torque, ranges))
    return tuple(found)

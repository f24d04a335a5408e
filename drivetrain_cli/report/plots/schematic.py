"""A drawn schematic of a driveline network: engineers read a driveline from its schematic first.

Inertias are boxes whose width grows with log inertia, shafts are zig-zag springs, gear meshes are
a pair of touching circles (radii in the ratio Ra : Rb; filled when the mesh is rigid), welds are
solid bars and an end that is not an inertia (``ground``) is hatched. The layout comes from the
graph alone: the power path (engine role to vehicle role, or to the farthest DOF) runs along one
row; every other DOF hangs above or below the DOF it is reached from, and a DOF reached from two
placed DOFs (a second axle, a loop) sits between them.
"""

from __future__ import annotations

import itertools
from collections import deque
from dataclasses import dataclass
from typing import Any

import numpy as np

from ...model.elements import GearMesh, Shaft, Weld
from ...model.network import Network

#: horizontal distance between neighbouring DOFs of a row [layout units]
STEP = 1.0
#: box height and the range of box widths [layout units]
BOX_H, BOX_W_MIN, BOX_W_MAX = 0.34, 0.16, 0.5
#: size of the DOF names [pt]
FONT_PT = 9.0


@dataclass(frozen=True)
class Layout:
    """Positions [layout units] of the DOFs (and ground ends) and the power path, in order."""

    positions: dict[str, tuple[float, float]]
    path: tuple[str, ...]
    grounds: tuple[str, ...]


def coupling_ends(network: Network) -> list[tuple[Any, str, str]]:
    """(coupling, end a, end b) with every end that is not an inertia (ground) made unique, so
    each grounded coupling gets a hatched end of its own: ``ground`` -> ``ground#k``."""
    names = set(network.names)
    ends = []
    for k, c in enumerate(network.couplings):
        a, b = (e if e in names else f"{e}#{k}" for e in (c.a, c.b))
        ends.append((c, a, b))
    return ends


def _neighbours(network: Network) -> dict[str, list[str]]:
    adjacent: dict[str, list[str]] = {}
    for _, a, b in coupling_ends(network):
        adjacent.setdefault(a, []).append(b)
        adjacent.setdefault(b, []).append(a)
    for name in network.names:
        adjacent.setdefault(name, [])
    return adjacent


def _bfs(adjacent: dict[str, list[str]], start: str) -> dict[str, str | None]:
    parent: dict[str, str | None] = {start: None}
    queue = deque([start])
    while queue:
        node = queue.popleft()
        for other in adjacent[node]:
            if other not in parent:
                parent[other] = node
                queue.append(other)
    return parent


def power_path(network: Network) -> tuple[str, ...]:
    """The DOFs from the ``engine`` role (or the first DOF) to the ``vehicle`` role (or the DOF
    farthest from it), by fewest couplings; ground ends are never on it."""
    inertias = set(network.names)
    adjacent = {
        k: [v for v in vs if v in inertias]
        for k, vs in _neighbours(network).items()
        if k in inertias
    }
    start = network.roles.get("engine") or network.names[0]
    parent = _bfs(adjacent, start)
    end = network.roles.get("vehicle")
    if end not in parent:
        end = list(parent)[-1]  # BFS order: the last reached is the farthest
    path = [end]
    while parent[path[-1]] is not None:
        path.append(parent[path[-1]])  # type: ignore[arg-type]
    return tuple(reversed(path))


def schematic_layout(network: Network) -> Layout:
    """Place the power path on row 0 and every other DOF on rows ±1, ±2, ... (see module doc)."""
    adjacent = _neighbours(network)
    inertias = set(network.names)
    path = power_path(network)
    # a DOF that hangs off the path: reached from the placed DOF it was found from (BFS)
    children: dict[str, list[str]] = {n: [] for n in adjacent}
    placed = set(path)
    queue = deque(path)
    while queue:
        node = queue.popleft()
        for other in adjacent[node]:
            if other not in placed:
                placed.add(other)
                children[node].append(other)
                queue.append(other)
    for name in adjacent:  # parts not connected to the path: hang them off its first DOF
        if name not in placed:
            placed.add(name)
            children[path[0]].append(name)
    # directions alternate above (+1) and below (-1) per path DOF; descendants keep theirs
    side: dict[str, int] = {}
    for node in path:
        for k, child in enumerate(children[node]):
            side[child] = 1 if k % 2 == 0 else -1
    half = {n: _half_width(children[n], side, inertias) for n in path}
    x = {path[0]: 0.0}
    for a, b in itertools.pairwise(path):
        x[b] = x[a] + STEP + max(half[a]) + max(half[b])
    positions: dict[str, tuple[float, float]] = {n: (x[n], 0.0) for n in path}
    taken: set[tuple[float, int]] = set()

    def place(node: str, at_x: float, row: int, direction: int) -> None:
        while (round(at_x, 3), row) in taken:
            at_x += 0.5 * STEP
        taken.add((round(at_x, 3), row))
        positions[node] = (at_x, float(row))
        kids = children[node]
        for j, kid in enumerate(kids):
            place(kid, at_x + (j - (len(kids) - 1) / 2) * STEP, row + direction, direction)

    for node in path:
        for direction in (1, -1):
            kids = [c for c in children[node] if side[c] == direction]
            loops = [c for c in kids if _placed_neighbours(c, adjacent, path) > 1]
            plain = [c for c in kids if c not in loops]
            for j, kid in enumerate(plain):
                place(kid, x[node] + (j - (len(plain) - 1) / 2) * STEP, direction, direction)
            for kid in loops:  # between the path DOFs it joins
                xs = [x[n] for n in adjacent[kid] if n in x]
                place(kid, float(np.mean(xs)), direction, direction)
    grounds = tuple(n for n in adjacent if n not in inertias)
    return Layout(positions, path, grounds)


def _placed_neighbours(node: str, adjacent: dict[str, list[str]], path: tuple[str, ...]) -> int:
    return sum(1 for n in set(adjacent[node]) if n in path)


def _half_width(kids: list[str], side: dict[str, int], inertias: set[str]) -> tuple[float, ...]:
    """Half the width [layout units] the children of a path DOF take, above and below."""
    counts = [sum(1 for c in kids if side[c] == d) for d in (1, -1)]
    return tuple(max(0, n - 1) * STEP / 2 for n in counts)


def _box_widths(network: Network, char: float) -> dict[str, float]:
    """Box width [layout units] growing with log10 of the inertia [kg·m²] from BOX_W_MIN to
    BOX_W_MAX, and at least the width of the DOF's name (``char`` per character, at most
    0.8·STEP); 0 for a massless node (drawn as a dot)."""
    values = {i.name: i.inertia for i in network.inertias if i.inertia > 0.0}
    logs = {n: np.log10(v) for n, v in values.items()}
    lo, hi = min(logs.values(), default=0.0), max(logs.values(), default=0.0)
    span = hi - lo or 1.0
    return {
        n: max(
            BOX_W_MIN + (BOX_W_MAX - BOX_W_MIN) * (logs[n] - lo) / span,
            min(0.8 * STEP, char * (len(n) + 1)),
        )
        if n in logs
        else 0.0
        for n in network.names
    }


def schematic_figure(network: Network, title: str | None = None) -> Any:
    """The schematic of ``network`` as a matplotlib Figure (see the module docstring)."""
    from matplotlib.patches import Circle, Rectangle

    from . import pyplot
    from .gearset_glyphs import SetLink, display_network, draw_gear_set, gear_sets, link_point

    plt = pyplot()
    sets = gear_sets(network)
    glyphs = {s.node: s for s in sets}
    network = display_network(network, sets) if sets else network
    layout = schematic_layout(network)
    adjacent = _neighbours(network)
    pos = layout.positions
    xs = [p[0] for p in pos.values()]
    ys = [p[1] for p in pos.values()]
    x0, x1 = min(xs) - 0.7, max(xs) + 0.7
    y0, y1 = min(ys) - 0.6, max(ys) + 0.75
    scale = min(1.1, 10.0 / (x1 - x0))  # inches per layout unit: at most 10 in wide
    width = max(6.0, (x1 - x0) * scale)
    ncol = 4 if width >= 9.5 else 3 if width >= 7.5 else 2  # legend columns that fit [in]
    ncol -= 1 if sets and ncol > 2 else 0  # the gear sets' entries are longer
    entries = len(_legend_handles(network, layout, sets))
    top, bottom = 0.45, 0.2 + 0.2 * -(-entries // ncol)  # title and legend strips [in]
    height = (y1 - y0) * scale + top + bottom
    fig = plt.figure(figsize=(width, height))
    ax = fig.add_axes((0.0, bottom / height, 1.0, 1.0 - (top + bottom) / height))
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.axis("off")
    widths = _box_widths(network, FONT_PT * 0.62 / (72.0 * scale))

    def end_point(name: str, towards: tuple[float, float]) -> np.ndarray:
        """Where a coupling leaves the box of ``name`` towards ``towards``."""
        p = np.array(pos[name])
        d = np.array(towards) - p
        if name in layout.grounds or not np.any(d):
            return p
        w, h = widths[name] / 2, BOX_H / 2
        t = min(w / abs(d[0]) if d[0] else np.inf, h / abs(d[1]) if d[1] else np.inf)
        return p + d * t

    for c, end_a, end_b in coupling_ends(network):
        a, b = end_point(end_a, pos[end_b]), end_point(end_b, pos[end_a])
        if isinstance(c, SetLink):  # glyph -> member: a plain line, named by its role
            a = link_point(glyphs[c.a], c.role, pos[end_a], b)
            ax.plot(*zip(a, b, strict=True), color="0.15", lw=1.2, zorder=3)
            edge = link_point(glyphs[c.a], "outline", pos[end_a], b)  # label off the glyph
            mid = edge + 0.5 * (b - edge)
            ax.text(
                *mid,
                c.role,
                ha="center",
                va="center",
                fontsize=7,
                zorder=6,
                color="0.2",
                bbox={"fc": "white", "ec": "none", "pad": 0.2, "alpha": 0.9},
            )
        elif isinstance(c, Shaft):
            ax.plot(*_zigzag(a, b), color="0.15", lw=1.0, zorder=2)
        elif isinstance(c, Weld):
            ax.plot(*zip(a, b, strict=True), color="0.15", lw=4.0, solid_capstyle="butt", zorder=2)
        elif isinstance(c, GearMesh):
            (ca, ra), (cb, rb) = _mesh_circles(a, b, c.radius_a, c.radius_b)
            ax.plot(*zip(a, ca, strict=True), color="0.15", lw=1.0, zorder=2)
            ax.plot(*zip(cb, b, strict=True), color="0.15", lw=1.0, zorder=2)
            face = "0.35" if c.rigid else "white"
            for centre, radius in ((ca, ra), (cb, rb)):
                ax.add_patch(Circle(centre, radius, facecolor=face, edgecolor="0.15", zorder=3))
        else:  # a coupling type this schematic has no symbol for: a dashed link
            ax.plot(*zip(a, b, strict=True), color="0.15", lw=1.0, ls="--", zorder=2)
    for name in layout.grounds:
        gx, gy = pos[name]
        ax.add_patch(
            Rectangle((gx - 0.2, gy - 0.08), 0.4, 0.16, hatch="////", fill=False, lw=0.8, zorder=3)
        )
    path = set(layout.path)
    for view in sets:
        draw_gear_set(ax, view, pos[view.node])
    for inertia in network.inertias:
        if inertia.name in glyphs:
            continue
        px, py = pos[inertia.name]
        w = widths[inertia.name]
        color = "#c6dbef" if inertia.name in path else "#fdd0a2"
        if w > 0.0:
            ax.add_patch(
                Rectangle(
                    (px - w / 2, py - BOX_H / 2),
                    w,
                    BOX_H,
                    facecolor=color,
                    edgecolor="0.1",
                    lw=0.9,
                    zorder=4,
                )
            )
        else:
            ax.plot([px], [py], "o", color="0.1", ms=4, zorder=4)
        if w > 0.0:  # inside its box, which is at least as wide as the name
            ax.text(px, py, inertia.name, ha="center", va="center", fontsize=FONT_PT, zorder=5)
        else:  # a massless node: beside its dot, away from its couplings, on a white ground
            dx, dy = _away(np.array(pos[inertia.name]), [pos[n] for n in adjacent[inertia.name]])
            ax.annotate(
                inertia.name,
                (px, py),
                xytext=(3 * dx, 3 * dy),
                textcoords="offset points",
                ha="left" if dx > 0 else "right",
                va="bottom" if dy > 0 else "top",
                fontsize=FONT_PT,
                zorder=5,
                bbox={"fc": "white", "ec": "none", "pad": 0.4, "alpha": 0.9},
            )
    handles = _legend_handles(network, layout, sets)
    labels = [getattr(h, "get_label", lambda: "shaft (spring)")() for h in handles]
    fig.legend(
        handles=handles,
        labels=labels,
        loc="lower center",
        ncol=ncol,
        fontsize=8,
        handler_map={_SpringKey: _SpringHandler()},
    )
    fig.suptitle(title or f"{network.name}: schematic", y=1.0 - 0.12 / height, va="top")
    return fig


def _kind(c: Any) -> str:
    """The symbol a coupling is drawn with: shaft, weld, mesh True (rigid), mesh False, link
    (of a gear set's glyph), other."""
    from .gearset_glyphs import SetLink

    if isinstance(c, SetLink):
        return "link"
    if isinstance(c, GearMesh):
        return f"mesh {c.rigid}"
    return "shaft" if isinstance(c, Shaft) else "weld" if isinstance(c, Weld) else "other"


def _legend_handles(network: Network, layout: Layout, sets: Any = ()) -> list[Any]:
    """One legend entry per kind of element the schematic draws (``sets``: its gear sets)."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    def gear_set(marker: str, label: str) -> Any:
        """The symbol of a gear set: a hollow ``marker``."""
        return Line2D(
            [], [], marker=marker, ms=9, mfc="white", mec="0.1", mew=2.0, ls="none", label=label
        )

    kinds = {_kind(c) for c in network.couplings}
    entries = [
        (True, Patch(facecolor="#c6dbef", edgecolor="0.1", label="power path (box width ∝ log I)")),
        (
            len(layout.path) < len(network.names),
            Patch(facecolor="#fdd0a2", edgecolor="0.1", label="inertia off the power path"),
        ),
        ("shaft" in kinds, _SpringKey()),
        (
            "mesh False" in kinds,
            Patch(facecolor="white", edgecolor="0.15", label="gear mesh (elastic), radii ∝ R"),
        ),
        (
            "mesh True" in kinds,
            Patch(facecolor="0.35", edgecolor="0.15", label="gear mesh (rigid)"),
        ),
        ("weld" in kinds, Patch(facecolor="0.15", label="weld (rigid)")),
        (bool(layout.grounds), Patch(fill=False, hatch="////", label="ground")),
        ("other" in kinds, Line2D([], [], color="0.15", lw=1.0, ls="--", label="other coupling")),
        (
            any(s.kind == "planetary" for s in sets),
            gear_set("o", "planetary: ring, sun, planets, carrier"),
        ),
        (
            any(s.kind == "differential" for s in sets),
            gear_set("s", "differential: case, sides, spiders"),
        ),
    ]
    return [handle for shown, handle in entries if shown]


class _SpringKey:
    """The legend entry of a shaft, drawn by :class:`_SpringHandler` as a small zig-zag."""


class _SpringHandler:
    def legend_artist(self, legend: Any, handle: Any, fontsize: float, box: Any) -> Any:
        from matplotlib.lines import Line2D

        w, h = box.width, box.height
        x, y = _zigzag(np.array([0.0, h / 2]), np.array([w, h / 2]), teeth=3, amp=h / 2.5)
        line = Line2D(x + box.xdescent, y + box.ydescent, color="0.15", lw=1.0)
        line.set_transform(box.get_transform())
        box.add_artist(line)
        return line


def _away(at: np.ndarray, others: list[tuple[float, float]]) -> tuple[int, int]:
    """The quadrant (±1, ±1) facing away from the mean direction towards ``others``."""
    mean = sum((np.array(o) - at for o in others), np.zeros(2))
    return (-1 if mean[0] > 1e-9 else 1), (-1 if mean[1] > 1e-9 else 1)


def _zigzag(
    a: np.ndarray, b: np.ndarray, teeth: int = 6, amp: float | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """A spring from ``a`` to ``b``: straight leads, then ``teeth`` zig-zags across the middle."""
    d = b - a
    length = float(np.hypot(*d))
    if length == 0.0:
        return np.array([a[0]]), np.array([a[1]])
    u = d / length
    n = np.array([-u[1], u[0]])
    lead = 0.2 * length
    amp = min(0.07, 0.12 * length) if amp is None else amp
    s = np.linspace(lead, length - lead, 2 * teeth + 1)
    offsets = amp * np.array([0.0] + [(-1.0) ** k for k in range(2 * teeth - 1)] + [0.0])
    pts = [a] + [a + u * si + n * oi for si, oi in zip(s, offsets, strict=True)] + [b]
    arr = np.array(pts)
    return arr[:, 0], arr[:, 1]


def _mesh_circles(
    a: np.ndarray, b: np.ndarray, radius_a: float, radius_b: float
) -> tuple[tuple[np.ndarray, float], tuple[np.ndarray, float]]:
    """Two touching circles on the segment a-b, radii in the ratio Ra : Rb, touching mid-way."""
    d = b - a
    length = float(np.hypot(*d))
    u = d / length if length else np.array([1.0, 0.0])
    total = min(0.35 * length, 0.3)  # sum of the drawn radii [layout units]
    ra = total * radius_a / (radius_a + radius_b)
    rb = total - ra
    start = a + u * (length / 2 - total)  # the pair centred on the segment
    return (start + u * ra, ra), (start + u * (2 * ra + rb), rb)

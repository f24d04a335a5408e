"""All figures. matplotlib is imported here only, and only when a figure is drawn.

Each function takes computed arrays and returns a matplotlib Figure; rendering to bytes is
:func:`drivetrain_cli.report.export.figure_bytes`. House conventions: units in brackets on every
axis, amplitudes 0-peak, log axes labelled with plain numbers, and every curve that must be told
from another has its own line style as well as its colour (figures are often printed in grey).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

#: line styles cycled with the colours, so that curves stay apart in greyscale
LINESTYLES: tuple[Any, ...] = ("-", "--", "-.", ":", (0, (6, 1.5, 1, 1.5, 1, 1.5)), (0, (9, 3)))


def pyplot() -> Any:
    """matplotlib.pyplot on the non-interactive Agg backend, with drivetrain's house style.

    Math parsing is off (``text.parse_math``): every text is drawn as given, so a name holding
    ``$`` (``$\\sqrt[$``) is shown, not parsed as mathtext (which fails on it)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams.update(
        {
            "figure.dpi": 120,
            "axes.grid": True,
            "grid.alpha": 0.3,
            "axes.spines.top": False,
            "axes.spines.right": False,
            "axes.titlesize": 10,
            "figure.titlesize": 10,
            "legend.frameon": True,
            "legend.framealpha": 0.85,
            "legend.edgecolor": "none",
            "font.size": 9,
            "text.parse_math": False,
        }
    )
    return plt


_SUPERSCRIPT = str.maketrans(
    "-0123456789", "\u207b\u2070\u00b9\u00b2\u00b3\u2074\u2075\u2076\u2077\u2078\u2079"
)
"""Digits and minus as Unicode superscripts: a power of ten without mathtext."""


def literal_texts(fig: Any) -> Any:
    """``fig`` with the control characters of every text removed (a tab or CR of a label
    becomes a space, a line break stays one): no font has glyphs for them. Called before a
    layout measures the texts; returns ``fig``."""
    from matplotlib.text import Text

    from ..text import printable

    for text in fig.findobj(Text):
        shown = text.get_text()
        if not shown.isprintable() and printable(shown, newlines=True) != shown:
            text.set_text(printable(shown, newlines=True))
    return fig


def plain_log_ticks(axis: Any) -> None:
    """Label a log ``axis`` with plain numbers (0.01, 1, 100) while its view lies within
    [1e-3, 1e5], powers of ten beyond; when it spans less than two decades the 2 and 5 minor
    ticks are labelled too."""
    from matplotlib.ticker import FuncFormatter, LogLocator

    def view() -> tuple[float, float]:
        lo, hi = sorted(abs(float(v)) for v in axis.get_view_interval())
        return lo, hi

    def plain() -> bool:
        lo, hi = view()
        return lo >= 0.999e-3 and hi <= 1.001e5

    def major(value: float, _pos: int) -> str:
        if plain():
            return f"{value:.10g}"
        return "10" + str(round(np.log10(value))).translate(_SUPERSCRIPT)

    def minor(value: float, _pos: int) -> str:
        lo, hi = view()
        narrow = lo > 0.0 and np.log10(hi / lo) < 2.0
        lead = round(value / 10.0 ** np.floor(np.log10(value) + 1e-9))
        return f"{value:.10g}" if narrow and lead in (2, 5) else ""

    axis.set_minor_locator(LogLocator(subs=np.arange(2, 10)))
    axis.set_major_formatter(FuncFormatter(major))
    axis.set_minor_formatter(FuncFormatter(minor))


def spread(positions: Sequence[float], gap: float, lo: float, hi: float) -> list[float]:
    """Label positions moved apart to at least ``gap`` (same units), kept in order within
    [lo, hi]; used to keep stacked text labels from overlapping."""
    order = sorted(range(len(positions)), key=lambda k: positions[k])
    placed = [float(positions[k]) for k in order]
    for k in range(1, len(placed)):
        placed[k] = max(placed[k], placed[k - 1] + gap)
    overflow = placed[-1] - hi if placed else 0.0
    if overflow > 0.0:
        placed[-1] -= overflow
        for k in range(len(placed) - 2, -1, -1):
            placed[k] = min(placed[k], placed[k + 1] - gap)
    placed = [max(p, lo) for p in placed]
    out = [0.0] * len(placed)
    for k, p in zip(order, placed, strict=True):
        out[k] = p
    return out


#: offsets [points] and alignments tried, in order, for a label beside a marked point
AROUND: tuple[tuple[float, float, str, str], ...] = (
    (4.0, -2.0, "left", "top"),
    (-4.0, -2.0, "right", "top"),
    (4.0, 2.0, "left", "bottom"),
    (-4.0, 2.0, "right", "bottom"),
    (4.0, -11.0, "left", "top"),
    (-4.0, -11.0, "right", "top"),
    (4.0, 11.0, "left", "bottom"),
    (-4.0, 11.0, "right", "bottom"),
    (4.0, -20.0, "left", "top"),
    (-4.0, -20.0, "right", "top"),
    (4.0, 20.0, "left", "bottom"),
    (-4.0, 20.0, "right", "bottom"),
)


def place_labels(
    fig: Any,
    labels: Sequence[tuple[Any, Sequence[tuple[float, float, str, str]]]],
    within: Any = None,
    avoid: Sequence[Any] = (),
) -> list[Any]:
    """Move each annotation (made with ``textcoords="offset points"``) to the first of its
    candidate (dx [pt], dy [pt], ha, va) that lies inside ``within`` (a display-space Bbox; the
    figure's by default) and overlaps neither a label placed before it nor an item of ``avoid``
    (texts, or display-space Bboxes such as markers);
    where none is free, to the candidate with the least overlap. Call after the layout is final.
    Returns the labels that found no free place.
    """
    renderer = fig.canvas.get_renderer()
    box = within if within is not None else fig.bbox
    taken = [
        t.get_window_extent(renderer) if hasattr(t, "get_text") else t
        for t in avoid
        if not hasattr(t, "get_text") or (t.get_visible() and t.get_text())
    ]

    def cost(extent: Any) -> float:
        outside = (
            max(0.0, box.x0 - extent.x0)
            + max(0.0, extent.x1 - box.x1)
            + max(0.0, box.y0 - extent.y0)
            + max(0.0, extent.y1 - box.y1)
        )
        overlap = sum(
            max(0.0, min(extent.x1, o.x1) - max(extent.x0, o.x0))
            * max(0.0, min(extent.y1, o.y1) - max(extent.y0, o.y0))
            for o in taken
        )
        return 1e3 * outside + overlap

    crowded = []
    for text, candidates in labels:
        best: tuple[float, int] | None = None
        for k, (dx, dy, ha, va) in enumerate(candidates):
            text.set_position((dx, dy))
            text.set_ha(ha)
            text.set_va(va)
            c = cost(text.get_window_extent(renderer))
            if best is None or c < best[0]:
                best = (c, k)
            if c == 0.0:
                break
        assert best is not None
        dx, dy, ha, va = candidates[best[1]]
        text.set_position((dx, dy))
        text.set_ha(ha)
        text.set_va(va)
        if best[0] > 0.0:
            crowded.append(text)
        else:
            taken.append(text.get_window_extent(renderer))
    return crowded


def legend_outside(ax: Any, **kwargs: Any) -> Any:
    """A legend to the right of ``ax``, outside its frame, so that it covers no curve."""
    return ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, **kwargs)


def wrapped(title: str, fig: Any, fontsize: float = 10.0) -> str:
    """``title`` broken into lines that fit 85 % of the width of ``fig`` (about 0.6 em a
    character), so that the layout, which measures the text as given, keeps it inside the
    figure even when centred over axes that sit right of the y labels."""
    import textwrap

    width = max(20, int(0.85 * fig.get_figwidth() * 72.0 / (0.6 * fontsize)))
    return "\n".join(textwrap.fill(line, width) for line in title.split("\n"))

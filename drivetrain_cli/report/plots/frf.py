"""Frequency-response figures (paper Figs 5 and 8)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from . import LINESTYLES, plain_log_ticks, pyplot


@dataclass(frozen=True)
class Curve:
    """One magnitude curve: frequencies [Hz] and |value| in ``unit``; style is a matplotlib fmt.

    An empty style takes the next colour and line style of the house cycle.
    """

    label: str
    frequencies_hz: np.ndarray
    magnitude: np.ndarray
    style: str = ""


def is_log_grid(frequencies_hz: np.ndarray) -> bool:
    """True when the frequencies [Hz] are spaced geometrically (a ``--log`` grid)."""
    f = np.asarray(frequencies_hz, dtype=float)
    if f.size < 3 or f[0] <= 0.0:
        return False
    ratio = np.diff(np.log(f))
    return bool(np.allclose(ratio, ratio[0], rtol=1e-6)) and not np.allclose(
        np.diff(f), f[1] - f[0], rtol=1e-6
    )


def magnitude_figure(
    curves: list[Curve],
    ylabel: str,
    title: str = "",
    marks_hz: tuple[float, ...] = (),
    mark_labels: tuple[str, ...] = (),
) -> Any:
    """Log-magnitude against frequency [Hz], with optional vertical marks.

    The frequency axis is logarithmic when the curves' grid is (``--log``), linear otherwise, and
    spans the grid exactly. A mark with a label in ``mark_labels`` is named in the legend; one
    without is annotated with its frequency at the foot of the axes, away from the peaks.
    """
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7.0, 4.2))
    for k, c in enumerate(curves):
        y = c.magnitude
        if c.style:
            ax.plot(c.frequencies_hz, y, c.style, lw=1.2, label=c.label)
        else:
            ax.plot(
                c.frequencies_hz,
                y,
                f"C{k % 10}",
                ls=LINESTYLES[k % len(LINESTYLES)],
                lw=1.2,
                label=c.label,
            )
    ax.set_yscale("log")
    plain_log_ticks(ax.yaxis)
    if curves:
        f = curves[0].frequencies_hz
        lo, hi = float(np.min(f)), float(np.max(f))
        if is_log_grid(f):
            ax.set_xscale("log")
            plain_log_ticks(ax.xaxis)
        elif lo < 0.05 * hi:
            lo = 0.0  # a linear axis that nearly starts at 0 Hz starts there
        ax.set_xlim(lo, hi)
    for k, f in enumerate(marks_hz):
        label = mark_labels[k] if k < len(mark_labels) else ""
        ax.axvline(f, color="0.3", lw=0.8, ls=(0, (1, 2)), label=label or None)
        if not label:
            ax.annotate(
                f"{f:.1f} Hz",
                (f, 0.02),
                xycoords=("data", "axes fraction"),
                xytext=(-2, 0),
                textcoords="offset points",
                rotation=90,
                va="bottom",
                ha="right",
                fontsize=7,
                color="0.3",
            )
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=8, loc="best")
    if title:
        ax.set_title(title)
    fig.tight_layout()
    return fig

"""Frequency-response figures (paper Figs 5 and 8)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from . import pyplot


@dataclass(frozen=True)
class Curve:
    """One magnitude curve: frequencies [Hz] and |value| in ``unit``; style is a matplotlib fmt."""

    label: str
    frequencies_hz: np.ndarray
    magnitude: np.ndarray
    style: str = "-"


def magnitude_figure(
    curves: list[Curve],
    ylabel: str,
    title: str = "",
    db: bool = False,
    marks_hz: tuple[float, ...] = (),
) -> Any:
    """Log-magnitude (or dB) against linear frequency, with optional vertical marks."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7.0, 4.2))
    for c in curves:
        y = 20.0 * np.log10(c.magnitude) if db else c.magnitude
        ax.plot(c.frequencies_hz, y, c.style, lw=1.2, label=c.label)
    if not db:
        ax.set_yscale("log")
    for f in marks_hz:
        ax.axvline(f, color="0.4", lw=0.7, ls=":")
        ax.annotate(
            f"{f:.1f} Hz",
            (f, 1.0),
            xycoords=("data", "axes fraction"),
            rotation=90,
            va="top",
            ha="right",
            fontsize=7,
            color="0.3",
        )
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel(f"{ylabel} [dB]" if db else ylabel)
    ax.legend(fontsize=8)
    if title:
        ax.set_title(title)
    fig.tight_layout()
    return fig

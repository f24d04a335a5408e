"""Mode-shape figures (paper Figs 4 and 7)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from . import literal_texts, pyplot


@dataclass(frozen=True)
class ShapeSet:
    """Scaled mode shapes of one model, for plotting.

    dofs : (n,) names. frequencies_hz : (m,). shapes : (n, m), max |φ| = 1. descriptions : (m,).
    """

    label: str
    dofs: tuple[str, ...]
    frequencies_hz: np.ndarray
    shapes: np.ndarray
    descriptions: tuple[str, ...]


def mode_shapes_figure(
    sets: list[ShapeSet], modes: list[int], title: str = "", axes: Any = None
) -> Any:
    """One panel per mode index, every set overlaid on a common axis of DOF names.

    Each panel is titled with the mode's number, frequency [Hz] and name; with several sets the
    legend tells them apart (line style and marker as well as colour). DOFs missing from a set
    (a reduced model) are left out of its line. ``axes``: draw into these instead of a new
    figure, one Axes per mode, or a single Axes holding every mode of one set overlaid.
    """
    order: list[str] = []
    for s in sets:
        order += [d for d in s.dofs if d not in order]
    x = {d: i for i, d in enumerate(order)}
    into = axes is not None
    if into:
        given = list(np.ravel(np.asarray(axes, dtype=object)))
        if len(given) == 1 and len(modes) != 1:
            return _overlaid(given[0], sets[0], modes, order, title)
        if len(given) != len(modes):
            raise ValueError(f"the mode shapes need 1 or {len(modes)} axes, got {len(given)}")
        fig, axes = given[0].figure, np.array(given, dtype=object)[:, None]
    else:
        fig, axes = pyplot().subplots(
            len(modes), 1, figsize=(7.0, 1.9 * len(modes) + 0.7), sharex=True, squeeze=False
        )
    styles = ["-o", "--s", ":^", "-.d"]
    single = len(sets) == 1
    for ax, mode in zip(axes[:, 0], modes, strict=True):
        for k, s in enumerate(sets):
            if mode >= s.shapes.shape[1]:
                continue
            ax.plot(
                [x[d] for d in s.dofs],
                s.shapes[:, mode],
                styles[k % len(styles)],
                ms=4 if k == 0 else 6,
                mfc=None if k == 0 else "none",
                lw=1.2,
                label=f"{s.label}: {s.frequencies_hz[mode]:.2f} Hz, {s.descriptions[mode]}",
            )
        ax.axhline(0.0, color="0.5", lw=0.6)
        ax.set_ylim(-1.15, 1.15)
        if single and mode < sets[0].shapes.shape[1]:
            s = sets[0]
            ax.set_title(
                f"mode {mode}: {s.frequencies_hz[mode]:.2f} Hz, {s.descriptions[mode]}",
                loc="left",
                fontsize=9,
            )
        else:
            ax.set_title(f"mode {mode}", loc="left", fontsize=9)
            ax.legend(loc="best", fontsize=7)
    axes[-1, 0].set_xticks(range(len(order)), order)
    sizes = " / ".join(f"{len(s.dofs)}" for s in sets)
    axes[-1, 0].set_xlabel(f"degree of freedom ({sizes} DOFs)")
    if into:
        return fig  # the caller's figure: no figure-wide labels or layout
    fig.supylabel("mode shape [-], max |φ| = 1", fontsize=9)
    if title:
        fig.suptitle(title)
    literal_texts(fig)
    fig.tight_layout()
    return fig


def _overlaid(ax: Any, s: ShapeSet, modes: list[int], order: list[str], title: str) -> Any:
    """Every mode of ``modes`` of one set on the one Axes ``ax``; returns its Figure."""
    x = {d: i for i, d in enumerate(order)}
    for k, mode in enumerate(modes):
        ax.plot(
            [x[d] for d in s.dofs],
            s.shapes[:, mode],
            "-o",
            ms=4,
            lw=1.2,
            color=f"C{k % 10}",
            label=f"mode {mode}: {s.frequencies_hz[mode]:.2f} Hz, {s.descriptions[mode]}",
        )
    ax.axhline(0.0, color="0.5", lw=0.6)
    ax.set_ylim(-1.15, 1.15)
    ax.set_xticks(range(len(order)), order)
    ax.set_xlabel(f"degree of freedom ({len(s.dofs)} DOFs)")
    ax.set_ylabel("mode shape [-], max |φ| = 1")
    ax.legend(loc="best", fontsize=7)
    if title:
        ax.set_title(title, fontsize=9)
    return ax.figure

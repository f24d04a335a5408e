"""Mode-shape figures (paper Figs 4 and 7)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from . import pyplot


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


def mode_shapes_figure(sets: list[ShapeSet], modes: list[int], title: str = "") -> Any:
    """One panel per mode index, every set overlaid on a common axis of DOF names.

    Each panel is titled with the mode's number, frequency [Hz] and name; with several sets the
    legend tells them apart (line style and marker as well as colour). DOFs missing from a set
    (a reduced model) are left out of its line.
    """
    plt = pyplot()
    order: list[str] = []
    for s in sets:
        order += [d for d in s.dofs if d not in order]
    x = {d: i for i, d in enumerate(order)}
    fig, axes = plt.subplots(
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
    fig.supylabel("mode shape [-], max |φ| = 1", fontsize=9)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig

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

    DOFs missing from a set (a reduced model) are left out of its line.
    """
    plt = pyplot()
    order: list[str] = []
    for s in sets:
        order += [d for d in s.dofs if d not in order]
    x = {d: i for i, d in enumerate(order)}
    fig, axes = plt.subplots(
        len(modes), 1, figsize=(7.0, 1.9 * len(modes) + 0.6), sharex=True, squeeze=False
    )
    styles = ["-o", "--s", ":^", "-.d"]
    for ax, mode in zip(axes[:, 0], modes, strict=True):
        for k, s in enumerate(sets):
            if mode >= s.shapes.shape[1]:
                continue
            xs = [x[d] for d in s.dofs]
            ax.plot(
                xs,
                s.shapes[:, mode],
                styles[k % len(styles)],
                ms=4,
                lw=1.2,
                label=f"{s.label}: {s.frequencies_hz[mode]:.1f} Hz, {s.descriptions[mode]}",
            )
        ax.axhline(0.0, color="0.5", lw=0.6)
        ax.set_ylim(-1.15, 1.15)
        ax.set_ylabel("shape (max |φ| = 1)")
        ax.legend(loc="lower left", fontsize=7)
        ax.set_title(f"mode {mode}", fontsize=8, loc="right")
    axes[-1, 0].set_xticks(range(len(order)), order)
    axes[-1, 0].set_xlabel("degree of freedom")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig

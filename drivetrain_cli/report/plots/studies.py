"""Figures of studies over many variants: sweeps, gears, sensitivities."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from . import LINESTYLES, literal_texts, pyplot


def sweep_lines(
    path: str,
    values: np.ndarray,
    freqs: np.ndarray,
    labels: Sequence[str],
    highlight: int | None = None,
    log: bool = False,
    title: str = "",
) -> Any:
    """Tracked natural frequencies [Hz] (p, m) against one swept parameter (SI values)."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 5.0))
    for k, label in enumerate(labels):
        ax.plot(
            values,
            freqs[:, k],
            ls=LINESTYLES[k % len(LINESTYLES)],
            lw=2.2 if k == highlight else 1.2,
            label=f"{k + 1}: {label}",
        )
    if log:
        ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(f"{path} [SI]")
    ax.set_ylabel("natural frequency [Hz]")
    ax.set_title(title)
    ax.legend(fontsize=7, loc="best")
    literal_texts(fig)
    fig.tight_layout()
    return fig


def _grid(count: int) -> tuple[int, int]:
    cols = min(count, 3)
    return math.ceil(count / cols), cols


def _panels(count: int, width: float, height: float, **shared: bool) -> tuple[Any, list[Any]]:
    """A figure of ``count`` panels, three a row, each ``width`` × ``height`` [in], the grid's
    spare axes hidden: (figure, the ``count`` axes). ``shared``: sharex, sharey."""
    rows, cols = _grid(count)
    fig, axes = pyplot().subplots(
        rows, cols, figsize=(width * cols, height * rows), squeeze=False, **shared
    )
    for ax in axes.flat[count:]:
        ax.set_visible(False)
    return fig, list(axes.flat[:count])


def sweep_contours(
    paths: tuple[str, str],
    x: np.ndarray,
    y: np.ndarray,
    freqs: np.ndarray,
    labels: Sequence[str],
    title: str = "",
) -> Any:
    """A contour map of each tracked mode's frequency [Hz] (nx, ny, m) over a 2-D grid."""
    fig, axes = _panels(len(labels), 3.6, 3.0)
    for k, ax in enumerate(axes):
        cs = ax.contourf(x, y, freqs[:, :, k].T, levels=12, cmap="viridis")
        ax.contour(x, y, freqs[:, :, k].T, levels=12, colors="k", linewidths=0.3)
        fig.colorbar(cs, ax=ax, label="[Hz]")
        ax.set_title(f"{k + 1}: {labels[k]}", fontsize=8)
        ax.set_xlabel(f"{paths[0]} [SI]", fontsize=7)
        ax.set_ylabel(f"{paths[1]} [SI]", fontsize=7)
    fig.suptitle(title)
    literal_texts(fig)
    fig.tight_layout()
    return fig


def gears_figure(gears: Sequence[str], freqs: Sequence[Sequence[float]], title: str = "") -> Any:
    """Each elastic mode's frequency [Hz] against the engaged gear; mode k of each gear by rank."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 5.0))
    n = max(len(f) for f in freqs)
    xs = np.arange(len(gears))
    for k in range(n):
        ys = [f[k] if k < len(f) else np.nan for f in freqs]
        ax.plot(
            xs, ys, marker="o", ls=LINESTYLES[k % len(LINESTYLES)], lw=1.0, label=f"mode {k + 1}"
        )
    ax.set_xticks(xs, list(gears))
    ax.set_yscale("log")
    ax.set_xlabel("engaged gear")
    ax.set_ylabel("natural frequency [Hz]")
    ax.set_title(title)
    ax.legend(fontsize=7, ncol=2)
    literal_texts(fig)
    fig.tight_layout()
    return fig


def campbell_multiples(
    gears: Sequence[str],
    freqs: Sequence[Sequence[float]],
    orders: Sequence[float],
    rpm_range: tuple[float, float],
    operating: tuple[float, float],
    title: str = "",
) -> Any:
    """One small Campbell diagram per gear: modes [Hz] as horizontal lines, orders f = n·rpm/60."""
    fig, axes = _panels(len(gears), 3.4, 2.8, sharex=True, sharey=True)
    lo, hi = rpm_range
    top = 1.1 * max(orders) * hi / 60.0
    rpm = np.array([lo, hi])
    for g, ax in enumerate(axes):
        ax.axvspan(*operating, color="tab:green", alpha=0.08)
        for f in freqs[g]:
            if f <= top:
                ax.axhline(f, color="0.4", lw=0.7, ls=":")
        for j, order in enumerate(orders):
            ax.plot(
                rpm,
                order * rpm / 60.0,
                color=f"C{j}",
                lw=1.0,
                ls=LINESTYLES[j % len(LINESTYLES)],
                label=f"order {order:g}",
            )
            for f in freqs[g]:
                n = 60.0 * f / order
                if operating[0] <= n <= operating[1]:
                    ax.plot(n, f, "o", mfc="none", mec="tab:red", ms=5)
        ax.set_xlim(lo, hi)
        ax.set_ylim(0.0, top)
        ax.set_title(f"gear {gears[g]}", fontsize=8)
        ax.set_xlabel("engine speed [rpm]", fontsize=7)
        ax.set_ylabel("frequency [Hz]", fontsize=7)
    axes[0].legend(fontsize=6)
    fig.suptitle(title)
    literal_texts(fig)
    fig.tight_layout()
    return fig


def elasticity_bars(
    names: Sequence[str],
    elasticities: np.ndarray,
    modes: Sequence[str],
    title: str = "",
) -> Any:
    """Horizontal bars of the normalised elasticities (p/f)·∂f/∂p [-] (n_params, m), one panel
    per mode."""
    fig, axes = _panels(len(modes), 4.2, max(2.5, 0.22 * len(names) + 1.0))
    ys = np.arange(len(names))
    for k, ax in enumerate(axes):
        e = elasticities[:, k]
        ax.barh(ys, e, color=["tab:blue" if v >= 0 else "tab:orange" for v in e])
        ax.set_yticks(ys, list(names), fontsize=6)
        ax.invert_yaxis()
        ax.axvline(0.0, color="k", lw=0.6)
        ax.set_xlabel("(p/f)·∂f/∂p [-]", fontsize=7)
        ax.set_title(modes[k], fontsize=8)
    fig.suptitle(title)
    literal_texts(fig)
    fig.tight_layout()
    return fig


def histograms(
    data: Sequence[tuple[np.ndarray, np.ndarray]], labels: Sequence[str], title: str = ""
) -> Any:
    """One histogram per mode: (edges [Hz], counts) each."""
    fig, axes = _panels(len(labels), 3.6, 2.8)
    for k, ax in enumerate(axes):
        edges, counts = data[k]
        ax.stairs(counts, edges, fill=True, alpha=0.6)
        ax.set_title(labels[k], fontsize=8)
        ax.set_xlabel("natural frequency [Hz]", fontsize=7)
        ax.set_ylabel("samples", fontsize=7)
    fig.suptitle(title)
    literal_texts(fig)
    fig.tight_layout()
    return fig

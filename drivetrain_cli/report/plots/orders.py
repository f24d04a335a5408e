"""Engine-order figures: the Campbell diagram and the forced response to an order (paper Fig 3)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from . import pyplot


@dataclass(frozen=True)
class Crossing:
    """A marked crossing: ``rpm`` [rpm], ``frequency_hz`` [Hz] and its label."""

    rpm: float
    frequency_hz: float
    label: str


def campbell_figure(
    modes_hz: list[tuple[float, str]],
    orders: list[float],
    rpm_range: tuple[float, float],
    operating: tuple[float, float],
    operating_points: list[float],
    crossings: list[Crossing],
    title: str = "",
) -> Any:
    """Natural frequencies (horizontal), order lines f = n·rpm/60, operating range shaded,
    crossings circled with their label (the critical speed)."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 4.8))
    lo, hi = rpm_range
    fmax = max([n * hi / 60.0 for n in orders] + [f for f, _ in modes_hz])
    shown = [(f, d) for f, d in modes_hz if f <= 1.15 * max(n * hi / 60.0 for n in orders)]
    ax.axvspan(*operating, color="tab:green", alpha=0.08, label="operating range")
    for rpm in operating_points:
        ax.axvline(rpm, color="tab:green", lw=0.9, ls="--")
        ax.annotate(
            f"{rpm:g} rpm",
            (rpm, 1.0),
            xycoords=("data", "axes fraction"),
            rotation=90,
            va="top",
            ha="right",
            fontsize=7,
            color="tab:green",
        )
    rpm = np.array([lo, hi])
    for n in orders:
        ax.plot(rpm, n * rpm / 60.0, lw=1.1, label=f"order {n:g}")
    for f, text in shown:
        ax.axhline(f, color="0.35", lw=0.9, ls=":")
        ax.annotate(
            f"{f:.1f} Hz {text}",
            (1.0, f),
            xycoords=("axes fraction", "data"),
            va="bottom",
            ha="right",
            fontsize=7,
            color="0.25",
        )
    for c in crossings:
        ax.plot(c.rpm, c.frequency_hz, "o", ms=5, mfc="none", color="tab:red")
        ax.annotate(
            c.label,
            (c.rpm, c.frequency_hz),
            xytext=(3, 3),
            textcoords="offset points",
            rotation=45,
            fontsize=7,
            color="tab:red",
        )
    ax.set_xlim(lo, hi)
    top = max([f for f, _ in shown] + [n * hi / 60.0 for n in orders])
    ax.set_ylim(0.0, 1.08 * min(top, fmax))
    ax.set_xlabel("engine speed [rpm]")
    ax.set_ylabel("frequency [Hz]")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(0.0, 0.93))
    if title:
        ax.set_title(title)
    fig.tight_layout()
    return fig


@dataclass(frozen=True)
class AccelCurve:
    """|θ̈| [rad/s², 0-peak] against rpm; ``style`` is a matplotlib fmt, ``bold`` a thick line."""

    label: str
    rpm: np.ndarray
    magnitude: np.ndarray
    style: str = "-"
    bold: bool = False
    color: str | None = None


@dataclass(frozen=True)
class Band:
    """A shaded speed range [rpm], e.g. a rattle range."""

    lo: float
    hi: float
    label: str
    color: str = "tab:red"


def order_response_figure(
    curves: list[AccelCurve],
    ratios: list[AccelCurve],
    bands: list[Band],
    idle_rpm: float | None,
    operating_points: list[float],
    title: str = "",
    torque_note: str = "",
    drag: list[tuple[AccelCurve, float]] | None = None,
) -> Any:
    """Accelerations against speed (top), gearbox/engine ratio (middle), loose-wheel inertia
    torque against drag torque (bottom, when given)."""
    plt = pyplot()
    panels = 3 if drag else 2
    fig, axes = plt.subplots(
        panels,
        1,
        figsize=(7.5, 2.6 * panels + 0.8),
        sharex=True,
        gridspec_kw={"height_ratios": [2.0] + [1.0] * (panels - 1)},
    )
    for ax in axes:
        for b in bands:
            ax.axvspan(b.lo, b.hi, color=b.color, alpha=0.1)
        if idle_rpm is not None:
            ax.axvline(idle_rpm, color="0.4", lw=0.8, ls="-.")
        for rpm in operating_points:
            ax.axvline(rpm, color="tab:green", lw=0.8, ls="--")
    top = axes[0]
    for c in curves:
        top.plot(
            c.rpm,
            c.magnitude,
            c.style,
            lw=1.8 if c.bold else 0.8,
            label=c.label,
            alpha=1.0 if c.bold else 0.7,
            color=c.color,
        )
    top.set_yscale("log")
    top.set_ylabel("|θ̈| [rad/s², 0-peak]")
    top.legend(fontsize=7, ncol=2)
    if torque_note:
        top.annotate(
            torque_note, (0.99, 0.02), xycoords="axes fraction", ha="right", fontsize=7, color="0.3"
        )
    mid = axes[1]
    for c in ratios:
        mid.plot(c.rpm, c.magnitude, c.style, lw=1.4, label=c.label, color=c.color)
    mid.axhline(1.0, color="k", lw=0.8)
    mid.set_yscale("log")
    mid.set_ylabel("gearbox / engine [-]")
    seen: set[str] = set()
    for b in bands:
        if b.label not in seen:
            mid.axvspan(b.lo, b.lo, color=b.color, alpha=0.3, label=b.label)
            seen.add(b.label)
    mid.legend(fontsize=7)
    if drag:
        bottom = axes[2]
        for c, threshold in drag:
            line = bottom.plot(c.rpm, c.magnitude, c.style, lw=1.2, label=c.label, color=c.color)[0]
            bottom.axhline(threshold, color=line.get_color(), lw=0.8, ls=":")
        bottom.set_yscale("log")
        bottom.set_ylabel("I·|θ̈| [N·m] vs drag (dotted)")
        bottom.legend(fontsize=7)
    axes[-1].set_xlabel("engine speed [rpm]")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig

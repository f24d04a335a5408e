"""Engine-order figures: the Campbell diagram and the forced response to an order (paper Fig 3)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from . import LINESTYLES, plain_log_ticks, pyplot, spread

#: order-line colours: green is the operating range's, red the critical speeds'
ORDER_COLORS = ("C0", "C1", "C4", "C5", "C9", "C8", "C6", "C7")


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
    """Campbell diagram: engine speed [rpm] across, frequency [Hz] up.

    Natural frequencies are horizontal dotted lines, each named where no order line runs (left
    of the steepest order, above every line, or right of the flattest one, below every line);
    order lines f = n·rpm/60 are named at their ends; the operating range (idle to maximum
    speed) is shaded; crossings (critical speeds) inside it are circled in red with their label,
    those outside in grey.
    """
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 5.0))
    lo, hi = rpm_range
    line_top = max(n * hi / 60.0 for n in orders)
    shown = [(f, d) for f, d in modes_hz if f <= 1.15 * line_top]
    ymax = 1.08 * max([f for f, _ in shown] + [line_top])
    ax.set_xlim(lo, hi)
    ax.set_ylim(0.0, ymax)
    ax.axvspan(*operating, color="tab:green", alpha=0.08, label="operating range")
    for rpm in operating_points:
        ax.axvline(rpm, color="tab:green", lw=0.9, ls="--")
        ax.annotate(
            f"{rpm:g} rpm",
            (rpm, 1.0),
            xycoords=("data", "axes fraction"),
            xytext=(-2, -2),
            textcoords="offset points",
            rotation=90,
            va="top",
            ha="right",
            fontsize=7,
            color="tab:green",
        )
    speed = np.array([lo, hi])
    for k, n in enumerate(orders):
        color = ORDER_COLORS[k % len(ORDER_COLORS)]
        ax.plot(speed, n * speed / 60.0, color=color, ls=LINESTYLES[k % len(LINESTYLES)], lw=1.1)
        end = (hi, n * hi / 60.0) if n * hi / 60.0 <= ymax else (60.0 * ymax / n, ymax)
        ax.annotate(
            f"order {n:g}",
            end,
            xytext=(-4, 3 if end[0] == hi else -3),
            textcoords="offset points",
            ha="right",
            va="bottom" if end[0] == hi else "top",
            fontsize=7,
            color=color,
        )
    ax.set_xlabel("engine speed [rpm]")
    ax.set_ylabel("frequency [Hz]")
    if title:
        ax.set_title(title)
    fig.tight_layout(rect=(0.0, 0.06, 1.0, 1.0))
    box = ax.get_window_extent()
    hz_per_px, rpm_per_px = ymax / box.height, (hi - lo) / box.width
    gap = 11.0 * hz_per_px  # one 7 pt line of text at 120 dpi, in Hz

    def crossed(f: float, x0: float, x1: float) -> int:
        """How many order lines run through a label's box [x0, x1] × [f, f + gap]."""
        return sum(n * x0 / 60.0 <= f + gap and n * x1 / 60.0 >= f for n in orders)

    steep, flat = max(orders), min(orders)
    sides: dict[str, list[tuple[float, str]]] = {"left": [], "right": []}
    for f, text in shown:
        ax.axhline(f, color="0.35", lw=0.9, ls=":")
        label = f"{f:.1f} Hz: {text}"
        width = 5.8 * len(label) * rpm_per_px  # 7 pt characters at 120 dpi, in rpm
        left = (crossed(f, lo, lo + width), -(min(60.0 * f / steep, hi) - lo))
        right = (crossed(f, hi - width, hi), -(hi - max(60.0 * f / flat, lo)))
        sides["left" if left < right else "right"].append((f, label))
    for side, labels in sides.items():
        heights = spread([f + 2.0 * hz_per_px for f, _ in labels], gap, 0.0, ymax - gap)
        for (_, text), y in zip(labels, heights, strict=True):
            ax.annotate(
                text,
                (lo + 4.0 * rpm_per_px if side == "left" else hi - 4.0 * rpm_per_px, y),
                ha=side,
                va="bottom",
                fontsize=7,
                color="0.2",
                bbox={"boxstyle": "square,pad=0.1", "fc": "white", "ec": "none", "alpha": 0.8},
            )
    inside = [c for c in crossings if operating[0] <= c.rpm <= operating[1]]
    outside = [c for c in crossings if not operating[0] <= c.rpm <= operating[1]]
    if inside:
        ax.plot(
            [c.rpm for c in inside],
            [c.frequency_hz for c in inside],
            "o",
            ms=5,
            mfc="none",
            color="tab:red",
            label="critical speed in the operating range [rpm]",
        )
    for c in inside:
        # below right: between the mode's line and the next lower order line
        ax.annotate(
            c.label,
            (c.rpm, c.frequency_hz),
            xytext=(4, -2),
            textcoords="offset points",
            ha="left",
            va="top",
            fontsize=7,
            color="tab:red",
        )
    if outside:
        ax.plot(
            [c.rpm for c in outside],
            [c.frequency_hz for c in outside],
            "o",
            ms=4,
            mfc="none",
            color="0.45",
            label="critical speed outside it",
        )
    fig.legend(loc="lower center", ncol=3, fontsize=8)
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
    torque against drag torque (bottom, when given); the speed axis spans the curves, idle and
    operating speeds are named above the frame."""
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
    # named above the frame: inside, the names would sit on the resonance peaks
    marks = [(idle_rpm, f"idle {idle_rpm:g} rpm", "0.3")] if idle_rpm is not None else []
    marks += [(rpm, f"{rpm:g} rpm", "tab:green") for rpm in operating_points]
    for rpm, text, color in marks:
        top.annotate(
            text,
            (rpm, 1.0),
            xycoords=("data", "axes fraction"),
            xytext=(0, 2),
            textcoords="offset points",
            va="bottom",
            ha="center",
            fontsize=7,
            color=color,
            annotation_clip=False,
        )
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
    plain_log_ticks(top.yaxis)
    top.set_ylabel("|θ̈| [rad/s², 0-peak]")
    top.legend(fontsize=7, ncol=2, loc="best")
    if torque_note:
        top.annotate(
            torque_note, (0.99, 0.02), xycoords="axes fraction", ha="right", fontsize=7, color="0.3"
        )
    mid = axes[1]
    for c in ratios:
        mid.plot(c.rpm, c.magnitude, c.style, lw=1.4, label=c.label, color=c.color)
    mid.axhline(1.0, color="k", lw=0.8)
    mid.set_yscale("log")
    plain_log_ticks(mid.yaxis)
    mid.set_ylabel("gearbox / engine [-]")
    seen: set[str] = set()
    for b in bands:
        if b.label not in seen:
            mid.axvspan(b.lo, b.lo, color=b.color, alpha=0.3, label=b.label)
            seen.add(b.label)
    mid.legend(fontsize=7, loc="best")
    if drag:
        bottom = axes[2]
        owners: dict[float, list[str]] = {}
        for c, threshold in drag:
            line = bottom.plot(c.rpm, c.magnitude, c.style, lw=1.2, label=c.label, color=c.color)[0]
            owners.setdefault(threshold, []).append(line.get_color())
        for threshold, colors in owners.items():
            bottom.axhline(
                threshold,
                color=colors[0] if len(colors) == 1 else "0.3",
                lw=0.9,
                ls=":",
                label=f"drag torque {threshold:.3g} N·m",
            )
        bottom.set_yscale("log")
        plain_log_ticks(bottom.yaxis)
        bottom.set_ylabel("I·|θ̈| [N·m, 0-peak]")
        bottom.legend(fontsize=7, loc="best")
    speeds = [np.asarray(c.rpm, dtype=float) for c in [*curves, *ratios] if len(c.rpm)]
    if speeds:
        axes[-1].set_xlim(min(float(r.min()) for r in speeds), max(float(r.max()) for r in speeds))
    axes[-1].set_xlabel("engine speed [rpm]")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig

"""Engine-order figures: the Campbell diagram and the forced response to an order across speed."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import (
    AROUND,
    LINESTYLES,
    legend_outside,
    literal_texts,
    place_labels,
    plain_log_ticks,
    pyplot,
    spread,
)

#: order-line colours: green is the operating range's, red the critical speeds'
ORDER_COLORS = ("C0", "C1", "C4", "C5", "C9", "C8", "C6", "C7")

#: legend entry of the critical speeds inside the operating range
INSIDE = "critical speed in the operating range [rpm]"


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
    xlabel: str = "engine speed [rpm]",
) -> Any:
    """Campbell diagram: engine speed [rpm] (or ``xlabel``) across, frequency [Hz] up.

    Natural frequencies are horizontal dotted lines, each named where no order line runs (left
    of the steepest order, above every line, or right of the flattest one, below every line);
    order lines f = n·rpm/60 are named at their ends; the operating range (idle to maximum
    speed) is shaded and the operating points named above the frame; crossings (critical
    speeds) inside it are circled in red with their label, set beside the circle where it meets
    no other text and stays inside the axes; those outside are grey.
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
    points = []
    for rpm in operating_points:
        ax.axvline(rpm, color="tab:green", lw=0.9, ls="--")
        points.append(_top_label(ax, rpm, f"{rpm:g} rpm", "tab:green"))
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
    ax.set_xlabel(xlabel)
    ax.set_ylabel("frequency [Hz]")
    if title:
        # two rows of operating-point names fit between the frame and the title
        ax.set_title(title, pad=24.0 if operating_points else 6.0)
    literal_texts(fig)
    fig.tight_layout(rect=(0.0, 0.06, 1.0, 1.0))
    box = ax.get_window_extent()
    hz_per_px, rpm_per_px = ymax / box.height, (hi - lo) / box.width
    gap = 13.0 * hz_per_px  # one 7 pt line of text at 120 dpi (11.7 px) and its box, in Hz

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
    # labels of both sides may meet in the middle: then they are spread as one stack
    widest = {side: max((5.8 * len(t) for _, t in v), default=0.0) for side, v in sides.items()}
    stacks = [[(side, f, t) for side, v in sides.items() for f, t in v]]
    if (widest["left"] + widest["right"] + 12.0) * rpm_per_px < hi - lo:
        stacks = [[(side, f, t) for f, t in v] for side, v in sides.items()]
    for stack in stacks:
        heights = spread([f + 2.0 * hz_per_px for _, f, _ in stack], gap, 0.0, ymax - gap)
        for (side, _, text), y in zip(stack, heights, strict=True):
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
        _mark(ax, inside, 5, "tab:red", INSIDE)
    # first choice below right: between the mode's line and the next lower order line
    marks = [
        ax.annotate(
            ", ".join(c.label for c in group),
            (group[0].rpm, group[0].frequency_hz),
            xytext=(4, -2),
            textcoords="offset points",
            ha="left",
            va="top",
            fontsize=7,
            color="tab:red",
        )
        for group in _clusters(ax, inside, 16.0)
    ]
    if outside:
        _mark(ax, outside, 4, "0.45", "critical speed outside it")
    stagger = [(0.0, 2.0, "center", "bottom"), (0.0, 11.0, "center", "bottom")]
    stagger += [(3.0, 2.0, "left", "bottom"), (-3.0, 2.0, "right", "bottom")]
    literal_texts(fig)
    place_labels(fig, [(t, stagger) for t in points], avoid=[ax.title])
    fixed = [t for t in ax.texts if t not in marks and t not in points]
    box = ax.get_window_extent()
    from matplotlib.transforms import Bbox

    circles = [
        Bbox.from_bounds(x - 4.0, y - 4.0, 8.0, 8.0)
        for x, y in ax.transData.transform([(c.rpm, c.frequency_hz) for c in inside] or [(0, 0)])
    ]
    literal_texts(fig)
    crowded = place_labels(
        fig, [(t, AROUND) for t in marks], within=box, avoid=[*fixed, *circles[: len(inside)]]
    )
    for text in crowded:  # no room beside its circle: the speed is in the table and CSV
        text.set_visible(False)
    handles, names = ax.get_legend_handles_labels()
    if crowded:
        names = [
            f"{INSIDE},\n{len(crowded)} unlabelled (too close; in the CSV)" if n == INSIDE else n
            for n in names
        ]
    fig.legend(handles, names, loc="lower center", ncol=3, fontsize=8)
    return fig


def _top_label(ax: Any, rpm: float, text: str, color: str) -> Any:
    """``text`` just above the top edge of ``ax`` at ``rpm`` (not clipped); the annotation."""
    return ax.annotate(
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


def _mark(ax: Any, crossings: Sequence[Crossing], size: float, color: str, label: str) -> None:
    """Hollow circles of ``size`` [pt] at each crossing's (rpm, frequency [Hz])."""
    ax.plot(
        [c.rpm for c in crossings],
        [c.frequency_hz for c in crossings],
        "o",
        ms=size,
        mfc="none",
        color=color,
        label=label,
    )


def _clusters(ax: Any, crossings: Sequence[Crossing], radius_px: float) -> list[list[Crossing]]:
    """Crossings in rpm order, those within ``radius_px`` of the one before them (on screen)
    in one group, so that circles too close for a label each share one label."""
    groups: list[list[Crossing]] = []
    last = None
    for c in sorted(crossings, key=lambda c: (c.rpm, c.frequency_hz)):
        x, y = ax.transData.transform((c.rpm, c.frequency_hz))
        if last is not None and np.hypot(x - last[0], y - last[1]) < radius_px:
            groups[-1].append(c)
        else:
            groups.append([c])
        last = (x, y)
    return groups


@dataclass(frozen=True)
class AccelCurve:
    """|θ̈| [rad/s², 0-peak] against rpm; ``style`` is a matplotlib line style, ``bold`` a
    thick line."""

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
    speed: tuple[str, str, str] = ("engine", "gearbox", "engine"),
) -> Any:
    """Accelerations against speed (top), gearbox/engine ratio (middle), loose-wheel inertia
    torque against drag torque (bottom, when given); the speed axis spans the curves, idle and
    operating speeds are named above the frame (staggered where they would meet), legends stand
    right of the axes and ``torque_note`` under the speed axis."""
    plt = pyplot()
    panels = 3 if drag else 2
    fig, axes = plt.subplots(
        panels,
        1,
        figsize=(9.0, 2.6 * panels + 1.0),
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
    names = []
    for rpm, text, color in marks:
        names.append(_top_label(top, rpm, text, color))
    for c in curves:
        top.plot(
            c.rpm,
            c.magnitude,
            ls=c.style,
            lw=1.8 if c.bold else 1.0,
            label=c.label,
            alpha=1.0 if c.bold else 0.85,
            color=c.color,
        )
    top.set_yscale("log")
    plain_log_ticks(top.yaxis)
    top.set_ylabel("|θ̈| [rad/s², 0-peak]")
    legend_outside(top, fontsize=7, ncol=1 if len(curves) <= 12 else 2)
    mid = axes[1]
    for c in ratios:
        mid.plot(c.rpm, c.magnitude, ls=c.style, lw=1.4, label=c.label, color=c.color)
    mid.axhline(1.0, color="k", lw=0.8)
    mid.set_yscale("log")
    plain_log_ticks(mid.yaxis)
    mid.set_ylabel(f"|θ̈_{speed[1]}| / |θ̈_{speed[2]}| [-]")
    seen: set[str] = set()
    for b in bands:
        if b.label not in seen:
            mid.axvspan(b.lo, b.lo, color=b.color, alpha=0.3, label=b.label)
            seen.add(b.label)
    legend_outside(mid, fontsize=7)
    if drag:
        bottom = axes[2]
        owners: dict[float, list[str]] = {}
        for c, threshold in drag:
            line = bottom.plot(
                c.rpm, c.magnitude, ls=c.style, lw=1.2, label=c.label, color=c.color
            )[0]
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
        legend_outside(bottom, fontsize=7)
    speeds = [np.asarray(c.rpm, dtype=float) for c in [*curves, *ratios] if len(c.rpm)]
    if speeds:
        axes[-1].set_xlim(min(float(r.min()) for r in speeds), max(float(r.max()) for r in speeds))
    axes[-1].set_xlabel(f"{speed[0]} speed [rpm]" + (f"\n{torque_note}" if torque_note else ""))
    if title:
        fig.suptitle(title)
    stagger = [(0.0, 2.0, "center", "bottom"), (0.0, 11.0, "center", "bottom")]
    stagger += [(3.0, 2.0, "left", "bottom"), (-3.0, 2.0, "right", "bottom")]
    for _ in range(2):  # the layout makes room for the names, the names follow the layout
        literal_texts(fig)
        place_labels(fig, [(t, stagger) for t in names])
        literal_texts(fig)
        fig.tight_layout()
    return fig


#: most acceleration curves drawn before only the DOFs with a role (and the drag gears) are
MAX_CURVES = 8

#: roles named in the legend, in this order, and the watched loose gears after them
ROLE_ORDER = ("engine", "flywheel", "secondary", "gearbox", "output", "vehicle")


def shown_dofs(
    dofs: Sequence[str],
    roles: Mapping[str, str],
    extra: Sequence[str] = (),
    nodes: Sequence[str] = (),
) -> dict[str, str]:
    """Name → legend tag of the acceleration curves to draw: every DOF up to
    :data:`MAX_CURVES`, beyond that those with a role, the watched loose gears (role ``watch``)
    and ``extra`` (the drag-torque gears). A role may name a node folded into a DOF (one of
    ``nodes``, e.g. an output shaft welded to its gear): it is drawn under its own name."""
    known = [*dofs, *(n for n in nodes if n not in dofs)]
    tags = {dof: role for role in reversed(ROLE_ORDER) if (dof := roles.get(role)) in known}
    for gear in [w for w in roles.get("watch", "").split(",") if w] + list(extra):
        if gear in known:
            tags.setdefault(gear, "loose gear")
    if len(dofs) <= MAX_CURVES:
        return {d: tags.get(d, "") for d in known if d in dofs or d in tags}
    return {d: tags[d] for d in known if d in tags}


def orders_figure(
    model: str,
    roles: Mapping[str, str],
    idle_rpm: float | None,
    operating_rpm: Sequence[float],
    variants: Sequence[tuple[str, Any, Any, Sequence[Any]]],
    torque_note: str = "",
    engine: bool = True,
) -> Any:
    """The ``orders`` figure of one or two variants (name, OrderResponse, RatioRattle,
    DragRattles): accelerations of the DOFs that matter (:func:`shown_dofs`), the gearbox /
    engine ratio with its rattle ranges, and the drag-torque criterion. Two variants (SMF and
    DMF) are told apart by line style (solid, dashed) and show the ratio's two DOFs only."""
    compare = len(variants) > 1
    styles = ("-", "--")
    # engine and gearbox of each variant: four looks that stay apart in greyscale too
    main_styles = {("engine", 0): "-", ("gearbox", 0): "--"}
    if compare:
        main_styles = {("engine", 0): "-", ("gearbox", 0): "-.", ("engine", 1): "--"}
        main_styles[("gearbox", 1)] = ":"
    ratio_colors = ("tab:red", "tab:blue")
    curves, ratios, bands, drags = [], [], [], []
    hidden = 0
    for v, (name, response, ratio, drag) in enumerate(variants):
        tag = f"{name} " if compare else ""
        main = (ratio.engine, ratio.gearbox)
        if compare:
            chosen = {ratio.engine: "engine", ratio.gearbox: "gearbox"}
        else:
            system = response.problem.modal.system
            chosen = shown_dofs(system.dofs, roles, [d.gear for d in drag], system.nodes)
            for dof in main:
                chosen.setdefault(dof, "engine" if dof == ratio.engine else "gearbox")
            hidden = len([d for d in response.problem.dofs if d not in chosen])
        others = 0
        for dof in chosen:
            if dof in main:
                role = "engine" if dof == ratio.engine else "gearbox"
                color, style = ("C0" if role == "engine" else "C1"), main_styles[(role, v)]
            else:
                color = f"C{2 + others % 8}"
                style = LINESTYLES[(others + 2) % len(LINESTYLES)]
                others += 1
            # the 'engine' role of a config without an engine is the speed reference
            shown = chosen[dof] if engine or chosen[dof] != "engine" else "speed reference"
            label = f"{tag}{dof}" + (f" ({shown})" if shown else "")
            curves.append(
                AccelCurve(label, response.rpm, response.magnitude(dof), style, dof in main, color)
            )
        ratios.append(
            AccelCurve(
                f"{tag}{ratio.gearbox}/{ratio.engine}",
                response.rpm,
                ratio.ratio,
                styles[v],
                color=ratio_colors[v],
            )
        )
        bands += [
            Band(lo, hi, f"{tag}rattle (ratio > 1)", ratio_colors[v]) for lo, hi in ratio.ranges
        ]
        drags += [
            (
                AccelCurve(
                    f"{tag}{d.gear}: I·|θ̈|",
                    response.rpm,
                    d.inertia_torque,
                    styles[v],
                    color=f"C{2 + k % 8}",
                ),
                d.drag_torque,
            )
            for k, d in enumerate(drag)
        ]
    order = variants[0][1].problem.harmonic.order
    title = f"{model}: order {order:g} response" + (", SMF vs DMF" if compare else "")
    if hidden:
        title += f"\nshown: the DOFs with a role and the loose gears ({hidden} more in the CSV)"
    first = variants[0][2]  # without an engine (sources only) the axes name the DOFs
    speed = (
        ("engine", "gearbox", "engine") if engine else (first.engine, first.gearbox, first.engine)
    )
    return order_response_figure(
        curves,
        ratios,
        bands,
        idle_rpm,
        list(operating_rpm),
        title,
        torque_note,
        drags or None,
        speed,
    )

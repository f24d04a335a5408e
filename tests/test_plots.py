"""Figure helpers: label spreading, log-grid detection, plain log ticks, and no colliding
labels in the Campbell diagram."""

from __future__ import annotations

from itertools import pairwise

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from drivetrain_cli.report.plots import plain_log_ticks, pyplot, spread
from drivetrain_cli.report.plots.frf import Curve, is_log_grid, magnitude_figure
from drivetrain_cli.report.plots.orders import Crossing, campbell_figure


@given(
    st.lists(st.floats(0.0, 100.0), min_size=1, max_size=8),
    st.floats(0.5, 5.0),
)
def test_spread_keeps_order_and_gap(positions: list[float], gap: float) -> None:
    hi = 100.0 + gap * len(positions)
    placed = spread(positions, gap, 0.0, hi)
    order = sorted(range(len(positions)), key=lambda k: positions[k])
    ranked = [placed[k] for k in order]
    assert all(b - a >= gap - 1e-9 for a, b in pairwise(ranked))
    assert all(0.0 <= p <= hi + 1e-9 for p in placed)
    assert all(p >= q - 1e-9 for p, q in zip(placed, positions, strict=True))


def test_is_log_grid() -> None:
    assert is_log_grid(np.geomspace(0.5, 500.0, 200))
    assert not is_log_grid(np.linspace(0.5, 500.0, 200))


def test_plain_log_ticks_label_numbers() -> None:
    plt = pyplot()
    fig, ax = plt.subplots()
    ax.plot([1.0, 2.0], [0.2, 10.0])
    ax.set_yscale("log")
    plain_log_ticks(ax.yaxis)
    ax.set_ylim(0.15, 12.0)
    fig.canvas.draw()
    labels = {t.get_text() for t in ax.yaxis.get_ticklabels(which="both") if t.get_text()}
    plt.close(fig)
    assert {"0.2", "0.5", "1", "2", "5", "10"} <= labels


def test_log_grid_gives_log_frequency_axis() -> None:
    f = np.geomspace(0.5, 500.0, 300)
    fig = magnitude_figure([Curve("|Y|", f, 1.0 / f)], "mobility [rad/s/(N·m)]")
    ax = fig.axes[0]
    assert ax.get_xscale() == "log" and ax.get_xlim() == pytest.approx((0.5, 500.0))
    pyplot().close(fig)


def _overlaps(texts: list) -> list[tuple[str, str]]:
    boxes = [(t.get_text(), t.get_window_extent()) for t in texts if t.get_text()]
    return [
        (a, b)
        for k, (a, box_a) in enumerate(boxes)
        for b, box_b in boxes[k + 1 :]
        if box_a.overlaps(box_b)
    ]


def test_campbell_labels_do_not_collide() -> None:
    """The paper's DMF driveline: two low modes close together, a critical speed on each."""
    modes = [
        (7.11, "driveline surging (axles / vehicle)"),
        (22.84, "flywheel (DMF spring)"),
        (123.97, "clutch spring + input shaft"),
        (323.1, "input shaft + clutch spring"),
    ]
    orders = [1.0, 2.0, 4.0]
    crossings = [
        Crossing(60.0 * f / n, f, f"{60.0 * f / n:.0f}")
        for f, _ in modes
        for n in orders
        if 60.0 * f / n <= 6000.0
    ]
    fig = campbell_figure(modes, orders, (0.0, 6000.0), (800.0, 6000.0), [1800.0], crossings)
    fig.canvas.draw()
    ax = fig.axes[0]
    assert _overlaps(list(ax.texts)) == []
    inside = [t for t in ax.texts if t.get_color() == "tab:red"]
    in_range = sorted(c.label for c in crossings if 800.0 <= c.rpm <= 6000.0)
    assert sorted(t.get_text() for t in inside) == in_range and len(in_range) == 4
    pyplot().close(fig)

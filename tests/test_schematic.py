"""The schematic drawn from a network: layout from the graph, one symbol per element, no clutter."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import pytest
from figure_checks import figure_problems
from matplotlib.patches import Circle, Rectangle

from drivetrain_cli.config import load
from drivetrain_cli.model import Network
from drivetrain_cli.model.elements import GearMesh, Inertia, Shaft, Weld
from drivetrain_cli.report.plots.schematic import (
    BOX_H,
    power_path,
    schematic_figure,
    schematic_layout,
)

ROOT = Path(__file__).resolve().parents[1]
CONFIGS = ["paper.yaml", "rwd_propshaft.yaml", "six_speed.yaml", "test_rig.yaml"]


def network(name: str):
    return load(ROOT / "configs" / name).network()


def boxes(fig) -> list[Rectangle]:
    ax = fig.axes[0]
    return [p for p in ax.patches if isinstance(p, Rectangle) and not p.get_hatch()]


def test_power_path_runs_from_engine_to_vehicle_along_row_zero() -> None:
    net = network("rwd_propshaft.yaml")
    layout = schematic_layout(net)
    assert layout.path[0] == net.roles["engine"] == "e"
    assert layout.path[-1] == net.roles["vehicle"] == "v"
    # the driveline's chain, gearbox through propeller shaft to the axle (one of the two wheels)
    assert layout.path[:12] == ("e", "f", "h", "gi", "cs", "c3", "m3", "os", "p1", "p2", "pn", "d")
    assert {layout.path[12]} <= {"wl", "wr"}
    for name in layout.path:
        assert layout.positions[name][1] == 0.0
    xs = [layout.positions[n][0] for n in layout.path]
    assert xs == sorted(xs) and len(set(xs)) == len(xs)
    # the other wheel joins d and v: it sits between them, off the row
    other = ({"wl", "wr"} - {layout.path[12]}).pop()
    x, y = layout.positions[other]
    assert y != 0.0
    assert layout.positions["d"][0] < x < layout.positions["v"][0]


def test_loose_gears_hang_off_the_row_of_the_paper_model() -> None:
    net = network("paper.yaml")
    layout = schematic_layout(net)
    assert layout.path[0] == "f" and layout.path[-1] == "v"
    loose = ("o1", "o2", "o5", "ri", "or", "i4")  # the template's notes list them as loose
    assert all(any(g in note for note in net.notes) for g in loose)
    for gear in loose:
        assert gear not in layout.path
        assert layout.positions[gear][1] != 0.0
    # the reverse wheel hangs beyond its idler, on the same side
    assert abs(layout.positions["or"][1]) > abs(layout.positions["ri"][1])
    assert layout.positions["or"][1] * layout.positions["ri"][1] > 0


@pytest.mark.parametrize("name", CONFIGS)
def test_every_dof_has_its_own_place_and_boxes_do_not_overlap(name: str) -> None:
    net = network(name)
    layout = schematic_layout(net)
    assert set(layout.positions) == set(net.names)
    assert len(set(layout.positions.values())) == len(net.names)
    fig = schematic_figure(net)
    fig.canvas.draw()
    extents = [b.get_window_extent() for b in boxes(fig)]
    for k, a in enumerate(extents):
        for b in extents[k + 1 :]:
            assert not a.overlaps(b), name


@pytest.mark.parametrize("name", CONFIGS)
def test_schematic_is_clean(name: str) -> None:
    """No overprinted or cut-off labels, legend entries all distinct (tests/figure_checks.py)."""
    assert figure_problems(schematic_figure(network(name))) == []


def test_one_symbol_per_element_and_mesh_circles_in_the_ratio_of_the_radii() -> None:
    net = network("rwd_propshaft.yaml")
    fig = schematic_figure(net)
    ax = fig.axes[0]
    massive = [i for i in net.inertias if i.inertia > 0.0]
    assert len(boxes(fig)) == len(massive)
    circles = [p for p in ax.patches if isinstance(p, Circle)]
    meshes = [c for c in net.couplings if isinstance(c, GearMesh)]
    assert len(circles) == 2 * len(meshes)
    for k, mesh in enumerate(meshes):
        a, b = circles[2 * k], circles[2 * k + 1]
        assert a.get_radius() / b.get_radius() == pytest.approx(mesh.radius_a / mesh.radius_b)
        # touching: the centres are one sum of radii apart
        (ax_, ay), (bx, by) = a.center, b.center
        gap = ((bx - ax_) ** 2 + (by - ay) ** 2) ** 0.5
        assert gap == pytest.approx(a.get_radius() + b.get_radius())
    # box width grows with the inertia: the vehicle's box is the widest
    assert "v" in {t.get_text() for t in ax.texts}
    v_box = max(boxes(fig), key=lambda r: r.get_width())
    assert v_box.get_x() + v_box.get_width() / 2 == pytest.approx(
        schematic_layout(net).positions["v"][0]
    )
    assert v_box.get_height() == pytest.approx(BOX_H)
    texts = {t.get_text() for t in fig.legends[0].get_texts()}
    assert "gear mesh (rigid)" in texts and "weld (rigid)" in texts
    assert "ground" not in texts and "other coupling" not in texts  # none drawn


def test_a_network_built_in_code_with_a_massless_node_and_no_engine_role() -> None:
    net = Network(
        "rig",
        (
            Inertia("motor", 0.02),
            Inertia("hub", 0.0),
            Inertia("load", 0.5),
            Inertia("side", 1e-3),
        ),
        (
            Shaft("k1", "motor", "hub", 1e4),
            Weld("w", "hub", "load"),
            GearMesh("g", "load", "side", 0.05, 0.02, 1e8),
        ),
    )
    layout = schematic_layout(net)
    assert layout.path == ("motor", "hub", "load", "side")  # farthest DOF from the first
    fig = schematic_figure(net)
    assert figure_problems(fig) == []
    assert len(boxes(fig)) == 3  # the massless hub is a dot
    texts = {t.get_text() for t in fig.legends[0].get_texts()}
    assert "inertia off the power path" not in texts and "gear mesh (rigid)" not in texts


def test_grounded_couplings_each_get_a_hatched_end() -> None:
    """A coupling end that is not an inertia (the reserved ``ground``) is drawn hatched."""
    net = SimpleNamespace(
        name="clamped",
        names=("a", "b"),
        inertias=(Inertia("a", 0.1), Inertia("b", 0.2)),
        couplings=(
            Shaft("k0", "ground", "a", 1e3),
            Shaft("k1", "a", "b", 1e3),
            Shaft("k2", "b", "ground", 1e3),
        ),
        roles={},
    )
    assert power_path(net) == ("a", "b")
    layout = schematic_layout(net)
    assert len(layout.grounds) == 2
    fig = schematic_figure(net)
    hatched = [p for p in fig.axes[0].patches if p.get_hatch()]
    assert len(hatched) == 2
    assert "ground" in {t.get_text() for t in fig.legends[0].get_texts()}
    assert figure_problems(fig) == []


def test_a_coupling_type_without_a_symbol_is_a_dashed_link_named_in_the_legend() -> None:
    from dataclasses import dataclass

    @dataclass(frozen=True)
    class Clutch:  # a coupling kind the schematic does not know
        name: str
        a: str
        b: str

    net = SimpleNamespace(
        name="new",
        names=("a", "b"),
        inertias=(Inertia("a", 0.1), Inertia("b", 0.2)),
        couplings=(Clutch("c", "a", "b"),),
        roles={},
    )
    fig = schematic_figure(net)
    dashed = [line for line in fig.axes[0].lines if line.get_linestyle() == "--"]
    assert len(dashed) == 1
    texts = {t.get_text() for t in fig.legends[0].get_texts()}
    assert "other coupling" in texts and "shaft (spring)" not in texts
    assert figure_problems(fig) == []

"""The template layouts: the rear-wheel-drive gearbox (``layout: rwd``), the crank DOF, and gear
sizes by radii, by teeth and centre distance, or by ratio and one radius."""

from __future__ import annotations

import itertools
import json
import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from typer.testing import CliRunner

from drivetrain_cli.analysis import solve_modes
from drivetrain_cli.cli import app
from drivetrain_cli.config import load
from drivetrain_cli.config.gear_size import pair_radii
from drivetrain_cli.model import GearMesh, Inertia, Network, Shaft, assemble

CONFIGS = Path(__file__).parents[1] / "configs"
RWD = CONFIGS / "rwd_six_speed_template.yaml"
PAPER = CONFIGS / "paper.yaml"
runner = CliRunner()

# the committed RWD car, written out here by hand (values of configs/rwd_six_speed_template.yaml)
A = 0.080  # centre distance [m]
HEADSET = (20, 31)
PAIRS = {"1": (14, 38), "2": (19, 31), "3": (25, 27), "4": (29, 23)}
LOOSE = {"1": 3.2e-3, "2": 2.2e-3, "3": 1.4e-3, "4": 9.0e-4, "6": 5.0e-4}
SIXTH = (52.31e-3, 0.5294 * 52.31e-3)  # ratio and countershaft radius
KG = 3.0e8


def pitch(teeth: tuple[int, int]) -> tuple[float, float]:
    """r_i = a·z_i/(z1 + z2) [m] (Shigley ch. 13), written independently of gear_size."""
    z1, z2 = teeth
    return A * z1 / (z1 + z2), A * z2 / (z1 + z2)


def hand_built(gear: str) -> Network:
    """The RWD car as a general network with no welds: the fixed wheels (of zero inertia) are
    left out, the engaged loose wheel is lumped into the main shaft, and the direct gear makes
    the input shaft and the main shaft one DOF, the main shaft's."""
    prop_k, prop_j, n = 2.5e4, 7.0e-3, 4
    main = 5.0e-3 + prop_j / (2 * n) + LOOSE.get(gear, 0.0)
    direct = gear == "5"
    shaft = "m"  # the DOF that carries the main shaft (and, in the direct gear, the input shaft:
    # the heavier main shaft carries the welded pair)
    inp = "m" if direct else "i"  # the DOF that carries the input shaft
    inertias = [
        Inertia("e", 0.06),
        Inertia("f", 0.11),
        Inertia("h", 5.0e-3),
        *([] if direct else [Inertia("i", 2.5e-3)]),
        Inertia("c", 4.5e-3),
        Inertia(shaft, main + (2.5e-3 if direct else 0.0)),
        *(Inertia(f"m{k}", j) for k, j in LOOSE.items() if k != gear),
        Inertia("ri", 3.0e-4),
        Inertia("mr", 1.8e-3),
        *(Inertia(f"ps{j}", prop_j / n) for j in (1, 2, 3)),
        Inertia("pn", 2.5e-3 + prop_j / (2 * n)),
        Inertia("d", 6.0e-2),
        Inertia("wl", 1.1),
        Inertia("wr", 1.1),
        Inertia("v", 146.4),
    ]
    radii = {k: pitch(z) for k, z in PAIRS.items()} | {"6": SIXTH}
    meshes = [
        GearMesh(f"gear {k}", "c", shaft if k == gear else f"m{k}", r[0], r[1], KG)
        for k, r in radii.items()
    ]
    path = [shaft, "ps1", "ps2", "ps3", "pn"]
    couplings = [
        Shaft("crank", "e", "f", 3.0e5),
        Shaft("clutch", "f", "h", 1300.0, 0.5),
        Shaft("input", "h", inp, 9000.0),
        GearMesh("headset", inp, "c", *pitch(HEADSET), KG),
        *meshes,
        GearMesh("r1", "c", "ri", 15.5e-3, 22e-3, KG),
        GearMesh("r2", "ri", "mr", 22e-3, 37.4e-3, KG),
        *(Shaft(f"p{j}", a, b, n * prop_k) for j, (a, b) in enumerate(itertools.pairwise(path))),
        GearMesh("fd", "pn", "d", 24e-3, 24e-3 * 45 / 13, 6.0e8),
        Shaft("hl", "d", "wl", 9000.0),
        Shaft("hr", "d", "wr", 9000.0),
        Shaft("tl", "wl", "v", 4.0e4),
        Shaft("tr", "wr", "v", 4.0e4),
    ]
    return Network("hand", tuple(inertias), tuple(couplings))


@pytest.mark.parametrize("gear", ["1", "3", "5", "6"])
def test_template_equals_the_hand_built_network(gear: str) -> None:
    template = assemble(load(RWD).network(engaged=gear))
    hand = assemble(hand_built(gear))
    assert sorted(template.dofs) == sorted(hand.dofs)
    order = [hand.dofs.index(d) for d in template.dofs]
    for name in ("M", "K"):
        a = np.asarray(getattr(template, name))
        b = np.asarray(getattr(hand, name))[np.ix_(order, order)]
        scale = np.abs(b).max()
        assert np.abs(a - b).max() <= 1e-12 * scale, name


def test_direct_gear_locks_input_and_main_shaft_one_to_one() -> None:
    system = assemble(load(RWD).network(engaged=5))
    assert np.array_equal(system.selector("i"), system.selector("m"))
    (rigid,) = system.rigid_modes.T
    assert system.selector("m") @ rigid == pytest.approx(system.selector("i") @ rigid, rel=1e-15)


@pytest.mark.parametrize("gear", ["1", "2", "3", "4", "6", "R"])
def test_speed_ratio_of_each_gear_from_its_tooth_counts(gear: str) -> None:
    """θm/θi = (z_i/z_c)·(z_ck/z_mk): two meshes, so the main shaft turns with the input."""
    system = assemble(load(RWD).network(engaged=gear))
    (rigid,) = system.rigid_modes.T
    ratio = (system.selector("m") @ rigid) / (system.selector("i") @ rigid)
    headset = HEADSET[0] / HEADSET[1]
    expected = {k: headset * z[0] / z[1] for k, z in PAIRS.items()}
    expected["6"] = headset / 0.5294
    expected["R"] = -headset * 15.5 / 37.4  # a third mesh (the idler) turns it backwards
    assert ratio == pytest.approx(expected[gear], rel=1e-12)


def test_tooth_count_radii_equal_the_formula() -> None:
    tm = load(RWD).config.transmission
    assert tm.headset.radii == pytest.approx(pitch(HEADSET), rel=1e-15)
    for key, teeth in PAIRS.items():
        assert tm.gears[key].radii == pytest.approx(pitch(teeth), rel=1e-15)
    pinion, ring = tm.final_drive.radii
    assert (pinion, ring) == pytest.approx((0.024, 0.024 * 45 / 13), rel=1e-15)


@given(
    z1=st.integers(1, 200),
    z2=st.integers(1, 200),
    a=st.floats(1e-3, 1.0),
)
def test_pitch_radii_roll_and_touch(z1: int, z2: int, a: float) -> None:
    r1, r2 = pair_radii(("r1", "r2"), (None, None), (z1, z2), a, None)
    assert r1 + r2 == pytest.approx(a, rel=1e-14)
    assert r2 / r1 == pytest.approx(z2 / z1, rel=1e-14)


def test_ratio_and_one_radius() -> None:
    names = ("r1", "r2")
    assert pair_radii(names, (0.02, None), None, None, 3.0) == (0.02, pytest.approx(0.06))
    assert pair_radii(names, (None, 0.06), None, None, 3.0) == (pytest.approx(0.02), 0.06)
    assert pair_radii(names, (0.02, None), (10, 30), None, None) == (0.02, pytest.approx(0.06))
    for bad in [
        ((0.02, 0.06), None, None, 3.0),  # two forms
        ((None, None), (10, 30), None, None),  # teeth alone
        ((0.02, None), (10, 30), 0.08, None),  # two forms
        ((None, None), None, 0.08, 3.0),  # centre distance with a ratio
    ]:
        with pytest.raises(ValueError, match="exactly one form"):
            pair_radii(names, *bad)
    with pytest.raises(ValueError, match="no centre distance"):
        pair_radii(names, (None, None), (10, 30), 0.08, None, parallel=False)


def gear_3_as(tmp_path: Path, lines: list[str]) -> Network:
    """The paper's driveline with gear 3 sized by ``lines`` (YAML) instead of its radii."""
    base = PAPER.read_text()
    text = re.sub(
        r"    3:\n      input_radius: 35.50 mm .*\n      output_radius: 46.01 mm .*\n",
        "    3:\n" + "".join(f"      {line}\n" for line in lines),
        base,
    )
    assert text != base
    path = tmp_path / f"forms{len(list(tmp_path.iterdir()))}.yaml"
    path.write_text(text)
    return load(path).network()


def test_fwd_gear_forms_give_the_radii_form(tmp_path: Path) -> None:
    """Gear 3 of the paper by ratio and either radius gives the paper's K; by teeth and centre
    distance, the K of the radii a·z_i/(z1 + z2)."""
    r_i, r_o = 35.50e-3, 46.01e-3
    paper = assemble(load(PAPER).network())
    for lines in (
        [f"ratio: {r_o / r_i!r}", "input_radius: 35.50 mm"],
        [f"ratio: {r_o / r_i!r}", "output_radius: 46.01 mm"],
    ):
        system = assemble(gear_3_as(tmp_path, lines))
        assert np.allclose(system.K, paper.K, rtol=1e-12, atol=0.0)
        assert np.array_equal(system.M, paper.M)
    a, z = 0.0815, (71, 92)
    by_teeth = gear_3_as(tmp_path, [f"teeth: {list(z)}", f"centre_distance: {a * 1e3} mm"])
    radii = [f"input_radius: {a * z[0] / sum(z)!r}", f"output_radius: {a * z[1] / sum(z)!r}"]
    by_radii = gear_3_as(tmp_path, radii)
    assert by_teeth.couplings == by_radii.couplings
    assert np.array_equal(assemble(by_teeth).K, assemble(by_radii).K)


def test_fwd_is_the_default_layout_and_unchanged(tmp_path: Path) -> None:
    """``layout: fwd`` written out gives the very network of the paper config (the paper's
    numbers are pinned by test_accuracy and test_reproduce)."""
    explicit = tmp_path / "paper.yaml"
    explicit.write_text(
        PAPER.read_text().replace("transmission:\n", "transmission:\n  layout: fwd\n")
    )
    a, b = load(PAPER).network(), load(explicit).network()
    assert a.inertias == b.inertias and a.couplings == b.couplings and a.roles == b.roles
    assert a.roles["engine"] == "f" and "e" not in a.names


def test_a_stiff_crank_splits_the_flywheel_without_moving_the_modes(tmp_path: Path) -> None:
    """A crank DOF e on a spring of 1e9 N·m/rad carrying part of I_f: the elastic modes below
    500 Hz stay those of the one flywheel (the e-f mode rises far above them)."""
    path = tmp_path / "crank.yaml"
    text = PAPER.read_text().replace(
        "  flywheel:\n    inertia: 1.38e-1 kg*m^2",
        "  crank: {inertia: 0.05 kg*m^2, stiffness: 1e9 N*m/rad}\n  flywheel:\n"
        "    inertia: 0.088 kg*m^2",
    )
    path.write_text(text)
    network = load(path).network()
    assert network.roles["engine"] == "e" and network.roles["flywheel"] == "f"
    assert any(c.name == "crankshaft" and (c.a, c.b) == ("e", "f") for c in network.couplings)
    with_crank = solve_modes(assemble(network)).frequencies_hz
    without = solve_modes(assemble(load(PAPER).network())).frequencies_hz
    assert with_crank.size == without.size + 1
    low = without < 500.0
    assert with_crank[: low.sum()] == pytest.approx(without[low], rel=1e-5)
    assert with_crank[-1] > 1e4  # e against f: sqrt(k (1/Ie + 1/If)) / 2π = 28 kHz


def test_gears_command_surging_rises_from_first_to_sixth(tmp_path: Path) -> None:
    result = runner.invoke(app, ["gears", str(RWD), "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    rows = {r["gear"]: r for r in data["gears"]}
    surging = [rows[g]["surging_hz"] for g in "123456"]
    assert surging == sorted(surging)
    assert 3.0 < surging[0] < 4.0 and 9.0 < surging[-1] < 11.0
    assert rows["N"]["n_rigid"] == 2


def write(tmp_path: Path, old: str, new: str) -> Path:
    text = RWD.read_text()
    assert old in text
    path = tmp_path / "bad.yaml"
    path.write_text(text.replace(old, new, 1))
    return path


def line_of(path: Path, needle: str) -> int:
    return next(k for k, t in enumerate(path.read_text().splitlines(), 1) if needle in t)


@pytest.mark.parametrize(
    ("old", "new", "needle", "field", "says"),
    [
        (
            "  layout: rwd\n",
            "  layout: awd\n",
            "  layout:",
            "transmission.layout",
            "'fwd' or 'rwd'",
        ),
        (
            "1: {teeth: [14, 38], centre_distance: 80 mm,",
            "1: {teeth: [14, 38], centre_distance: 80 mm, counter_radius: 20 mm,",
            "    1: {",
            "transmission.gears.1",
            "exactly one form: counter_radius and main_radius; teeth and centre_distance; ratio "
            "(or teeth) with one of counter_radius and main_radius; given: counter_radius, teeth, "
            "centre_distance",
        ),
        (
            "2: {teeth: [19, 31], centre_distance: 80 mm,",
            "2: {teeth: [19, 31],",
            "    2: {",
            "transmission.gears.2",
            "given: teeth",
        ),
        (
            "5: {direct: true}",
            "5: {direct: true, ratio: 1.0}",
            "    5: {",
            "transmission.gears.5",
            "a direct gear ('direct: true') is a weld of the input shaft to the main shaft",
        ),
        (
            "4: {teeth: [29, 23], centre_distance: 80 mm, main_inertia: 9.0e-4 kg*m^2}",
            "4: {direct: true}",
            "  gears:",
            "transmission.gears",
            "only one gear can be direct, got gears 4, 5",
        ),
        (
            "    pinion_radius: 24 mm",
            "    pinion_radius: 24 mm\n    centre_distance: 81 mm",
            "centre_distance: 81 mm",
            "transmission.final_drive.centre_distance",
            "unknown key 'centre_distance'",
        ),
        ("watch: [4]", "watch: [5]", "watch:", "transmission.watch", "is the direct gear"),
        (
            "    tyre_stiffness: 4.0e4 N*m/rad",
            "    tyre_stifness: 4.0e4 N*m/rad",
            "tyre_stifness",
            "transmission.wheels.tyre_stifness",
            "did you mean 'tyre_stiffness'?",
        ),
    ],
)
def test_bad_rwd_configs_exit_2_with_file_line_field(
    tmp_path: Path, old: str, new: str, needle: str, field: str, says: str
) -> None:
    path = write(tmp_path, old, new)
    out = tmp_path / "out"
    result = runner.invoke(app, ["modes", str(path), "--out", str(out)])
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output and not out.exists()
    where = f"{path}:{line_of(path, needle)}: {field}:"
    assert where in result.output, result.output
    assert says in " ".join(result.output.split()), result.output


def test_bad_fwd_gear_form_names_the_forms(tmp_path: Path) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(
        PAPER.read_text().replace(
            "      input_radius: 35.50 mm", "      teeth: [20, 26]\n      centre_distance: 81 mm", 1
        )
    )
    result = runner.invoke(app, ["modes", str(path), "--out", str(tmp_path / "out")])
    assert result.exit_code == 2, result.output
    line = line_of(path, "    3:")
    assert f"{path}:{line}: transmission.gears.3:" in result.output
    text = " ".join(result.output.split())
    assert (
        "teeth and centre_distance" in text
        and "given: output_radius, teeth, centre_distance" in text
    )


@pytest.mark.parametrize("n", [1, 2, 5, 12])
def test_propshaft_elements_keep_its_inertia_and_stiffness(tmp_path: Path, n: int) -> None:
    """n lumped elements: the node inertias sum to J with J/(2n) at each end, and the n springs
    in series give k (Σ 1/k_j = 1/k)."""
    path = write(tmp_path, "segments: 4 ", f"segments: {n} ")
    network = load(path).network()
    springs = [
        c for c in network.couplings if isinstance(c, Shaft) and c.group == "propeller shaft"
    ]
    assert len(springs) == n
    assert sum(1.0 / s.stiffness for s in springs) == pytest.approx(1.0 / 2.5e4, rel=1e-14)
    inner = [i.inertia for i in network.inertias if i.name.startswith("ps")]
    assert len(inner) == n - 1
    ends = network.inertia("m").inertia - 5.0e-3 + network.inertia("pn").inertia - 2.5e-3
    assert ends == pytest.approx(7.0e-3 / n, rel=1e-12)
    assert sum(inner) + ends == pytest.approx(7.0e-3, rel=1e-12)


def test_names_are_checked_against_the_rwd_dofs_when_a_section_fails(tmp_path: Path) -> None:
    path = write(tmp_path, "    tyre_stiffness: 4.0e4 N*m/rad", "    tyre_stiffness: soft")
    path.write_text(path.read_text() + "\nfrf: {excite: o}\n")
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 2, result.output
    text = " ".join(result.output.split())
    assert "transmission.wheels.tyre_stiffness" in text
    known = text.split("frf.excite: unknown DOF 'o'; known DOFs: ")[1].split(", ")
    assert {"pn", "m1", "m6", "ps3", "wl", "v"} <= set(known)
    assert "m5" not in known and "ps4" not in known  # 5th is direct; four elements

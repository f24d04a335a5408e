"""The general constraint path and the gear-set elements (issue 20): invariance under order,
names and units; tie-ups refused naming the loop; internal (co-rotating) meshes; the general path
agreeing with the two-body walk on every network config; schema errors; validate's speed
ratios for a power split."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg as sl
import yaml
from typer.testing import CliRunner

from drivetrain_cli.analysis import solve_modes
from drivetrain_cli.analysis.modal import motion_basis
from drivetrain_cli.cli import app
from drivetrain_cli.config import load
from drivetrain_cli.errors import ModelError
from drivetrain_cli.model import GearMesh, Inertia, Network, Shaft, assemble
from drivetrain_cli.model.constraint_space import general_matrices
from drivetrain_cli.model.elements import GROUND, Weld
from drivetrain_cli.model.planetary import PlanetarySet

runner = CliRunner()
CONFIGS = Path("configs")


def frequencies(path: Path | str) -> np.ndarray:
    return solve_modes(assemble(load(path).network())).frequencies_hz


def write(tmp_path: Path, name: str, data: dict) -> Path:
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False, allow_unicode=True))
    return path


def renamed(data: dict, prefix: str) -> dict:
    """Every DOF and gear set renamed with ``prefix``, wherever the network refers to them."""
    net = data["network"]

    def new(n: str) -> str:
        return n if n == GROUND else prefix + n

    for i in net["inertias"]:
        i["name"] = new(i["name"])
    for c in net["couplings"]:
        c["between"] = [new(n) for n in c["between"]]
    for g in net.get("gearsets", []):
        for key in ("name", "sun", "ring", "carrier", "case", "left", "right"):
            if key in g:
                g[key] = new(g[key])
    net["roles"] = {k: new(v) for k, v in net.get("roles", {}).items()}
    return data


@pytest.mark.parametrize(
    "name", ["planetary_free", "planetary_flexible", "eaxle_open_diff", "eaxle_locked_diff"]
)
def test_invariant_under_order_and_names(tmp_path: Path, name: str) -> None:
    """Reversed inertias and couplings, every DOF renamed: the same frequencies and the same
    DOFs chosen (up to the renaming)."""
    data = yaml.safe_load((CONFIGS / f"{name}.yaml").read_text())
    base = assemble(load(CONFIGS / f"{name}.yaml").network())
    shuffled = renamed(data, "zz_")
    net = shuffled["network"]
    net["inertias"].reverse()
    net["couplings"].reverse()
    other = assemble(load(write(tmp_path, name, shuffled)).network())
    np.testing.assert_allclose(
        solve_modes(other).frequencies_hz, solve_modes(base).frequencies_hz, rtol=1e-12, atol=1e-9
    )
    assert sorted(other.dofs) == sorted(f"zz_{d}" for d in base.dofs)


def test_radii_in_mm_equal_teeth_and_module(tmp_path: Path) -> None:
    data = yaml.safe_load((CONFIGS / "planetary_free.yaml").read_text())
    g = data["network"]["gearsets"][0]
    del g["teeth"], g["module"]
    g["radii"] = {"sun": "30 mm", "ring": "0.09 m"}
    np.testing.assert_allclose(
        frequencies(write(tmp_path, "radii", data)),
        frequencies(CONFIGS / "planetary_free.yaml"),
        rtol=1e-12,
        atol=1e-9,
    )


def test_power_split_ratios_follow_willis() -> None:
    """Each rigid-body motion of the free set satisfies (Z_s + Z_r)·ω_c = Z_s·ω_s + Z_r·ω_r."""
    network = load(CONFIGS / "planetary_free.yaml").network()
    system = assemble(network)
    basis = motion_basis(system, "input")
    assert basis.shape[1] == 2
    for motion in basis.T:
        node = dict(zip(system.nodes, system.T @ motion, strict=True))
        assert (30 + 90) * node["carrier"] == pytest.approx(
            30 * node["sun"] + 90 * node["ring"], abs=1e-12
        )
        assert node["input"] == pytest.approx(node["sun"], abs=1e-12)
        assert node["output"] == pytest.approx(node["carrier"], abs=1e-12)


def test_validate_prints_both_motions_of_a_power_split() -> None:
    result = runner.invoke(app, ["validate", str(CONFIGS / "planetary_free.yaml")])
    assert result.exit_code == 0, result.output
    assert "2 rigid-body motions" in result.output
    assert "motion 1: input 1, carrier 0, ring -0.333333" in result.output
    assert "motion 2: input 0, carrier 1, ring 1.33333" in result.output
    assert "4·ω_carrier = ω_sun + 3·ω_ring" in result.output


@pytest.mark.parametrize(
    "name",
    [
        "planetary_braked",
        "planetary_free",
        "planetary_flexible",
        "eaxle_open_diff",
        "eaxle_locked_diff",
    ],
)
@pytest.mark.parametrize("command", ["validate", "modes", "frf"])
def test_commands_run(tmp_path: Path, name: str, command: str) -> None:
    args = [command, str(CONFIGS / f"{name}.yaml")]
    if command != "validate":
        args += ["--out", str(tmp_path / "out")]
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.output


def _planetary_network(brake_sun: bool) -> Network:
    ps = PlanetarySet("ps", "sun", "ring", "carrier", 0.03, 0.09, 3, 0.5, 3e-4)
    planets, meshes = ps.elements()
    inertias = (
        Inertia("input", 0.05),
        Inertia("sun", 0.002),
        Inertia("ring", 0.03),
        Inertia("carrier", 0.02),
        Inertia("output", 0.5),
        *planets,
    )
    couplings = [
        Shaft("input shaft", "input", "sun", 5000.0),
        Shaft("output shaft", "carrier", "output", 2e4),
        Weld("brake B1", "ring", GROUND),
        *meshes,
    ]
    if brake_sun:
        couplings.append(Weld("brake B2", "sun", GROUND))
    return Network("tie-up", inertias, tuple(couplings))


def test_two_brakes_tie_up_the_set() -> None:
    """Ring and sun braked: the carrier, which drives the output, is held at rest by the
    planets' constraints, not by a brake of its own: a tie-up, refused naming both brakes."""
    with pytest.raises(ModelError, match="rigid links lock 'carrier'") as info:
        assemble(_planetary_network(brake_sun=True))
    assert "'brake B1'" in str(info.value) and "'brake B2'" in str(info.value)
    assert "input" in assemble(_planetary_network(brake_sun=False)).dofs


def test_contradicting_ratios_name_the_loop() -> None:
    """A rigid external mesh sun -> carrier at a ratio Willis does not give (ring braked,
    ω_s = 4·ω_c) locks the set: the error names the node and the couplings of the loop."""
    base = _planetary_network(brake_sun=False)
    extra = GearMesh("wrong gear", "sun", "carrier", 0.03, 0.06, None)
    network = Network(base.name, base.inertias, (*base.couplings, extra))
    with pytest.raises(ModelError, match="rigid links lock") as info:
        assemble(network)
    text = str(info.value)
    assert "'wrong gear'" in text and "'ps sun-planet 1'" in text


def test_locked_differential_spiders_rest_without_error() -> None:
    system = assemble(load(CONFIGS / "eaxle_locked_diff.yaml").network())
    for spider in ("diff.s1", "diff.s2"):
        assert not np.any(system.selector(spider))
    for side in ("side_l", "side_r"):
        np.testing.assert_array_equal(system.selector(side), system.selector("case"))


def test_internal_mesh_co_rotates() -> None:
    """A pinion driving an internal ring: the rigid mesh gives θ_ring = +(Ra/Rb)·θ_pinion, the
    flexible one K = k·[Ra², −Ra·Rb; −Ra·Rb, Rb²] (deflection Ra·θa − Rb·θb)."""
    ra, rb, k = 0.02, 0.08, 3e8
    disks = (Inertia("pinion", 1e-3), Inertia("ring", 0.02))
    rigid = assemble(
        Network("r", disks, (GearMesh("m", "pinion", "ring", ra, rb, None, internal=True),))
    )
    row = rigid.selector("ring") / rigid.selector("pinion").sum()
    assert row.sum() == pytest.approx(ra / rb, rel=1e-15)
    flexible = assemble(
        Network("f", disks, (GearMesh("m", "pinion", "ring", ra, rb, k, internal=True),))
    )
    np.testing.assert_array_equal(
        flexible.K, k * np.array([[ra * ra, -ra * rb], [-rb * ra, rb * rb]])
    )
    assert flexible.rigid_modes[0, 0] * flexible.rigid_modes[1, 0] > 0  # same sense


def test_star_set_equals_its_two_meshes(tmp_path: Path) -> None:
    """Carrier braked (a star set): sun -> planets -> ring is one external and one internal
    mesh per planet; the planetary element and the meshes written as pairs agree."""
    data = yaml.safe_load((CONFIGS / "planetary_flexible.yaml").read_text())
    net = data["network"]
    g = net["gearsets"][0]
    g["carrier"], g["ring"] = GROUND, "ring"
    net["inertias"][2] = {"name": "ring", "inertia": "0.02 kg*m^2"}
    net["couplings"][1]["between"] = ["ring", "output"]
    star = frequencies(write(tmp_path, "star", data))
    del net["gearsets"]
    for p in (1, 2, 3):
        net["inertias"].append({"name": f"planet{p}", "inertia": "3e-4 kg*m^2"})
        net["couplings"] += [
            {"type": "mesh", "name": f"sp{p}", "between": ["sun", f"planet{p}"],
             "radii": ["30 mm", "30 mm"], "stiffness": "5e8 N/m"},
            {"type": "mesh", "name": f"pr{p}", "between": [f"planet{p}", "ring"],
             "radii": ["30 mm", "90 mm"], "stiffness": "5e8 N/m", "internal": True},
        ]  # fmt: skip
    pairs = frequencies(write(tmp_path, "pairs", data))
    np.testing.assert_allclose(star[1:], pairs[1:], rtol=1e-9)
    assert abs(star[0]) < 1e-6 and abs(pairs[0]) < 1e-6


NETWORK_CONFIGS = [
    p
    for p in sorted(CONFIGS.glob("*.yaml"))
    if "network:" in p.read_text() and "gearsets:" not in p.read_text()
]


@pytest.mark.parametrize("path", NETWORK_CONFIGS, ids=lambda p: p.stem)
def test_general_path_agrees_with_the_two_body_walk(path: Path) -> None:
    """The exact null space gives the walk's frequencies on every two-body network config."""
    network = load(path).network()
    _, dofs, M, K, _, _ = general_matrices(network)
    lam = sl.eigh(K, M, eigvals_only=True)
    general = np.sqrt(np.clip(lam, 0.0, None)) / (2 * np.pi)
    walk = solve_modes(assemble(network)).frequencies_hz
    assert len(dofs) == walk.size
    elastic = walk > 1e-3
    np.testing.assert_allclose(general[elastic], walk[elastic], rtol=1e-8)


BAD = {
    "small ring": (
        lambda g: g.update(teeth={"sun": 90, "ring": 30}),
        "network.gearsets.0:",
        "must be larger than the sun",
    ),
    "unknown member": (
        lambda g: g.update(carrier="karrier"),
        "network.gearsets.0.carrier:",
        "unknown DOF 'karrier'",
    ),
    "rigid and stiff": (
        lambda g: g.update(rigid=True),
        "network.gearsets.0:",
        "'rigid: true' or mesh stiffnesses, not both",
    ),
    "no mesh": (
        lambda g: g.pop("ring_mesh"),
        "network.gearsets.0:",
        "needs 'sun_mesh' and 'ring_mesh'",
    ),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_gearsets_exit_2_with_file_line_field(tmp_path: Path, case: str) -> None:
    change, where, says = BAD[case]
    data = yaml.safe_load((CONFIGS / "planetary_flexible.yaml").read_text())
    change(data["network"]["gearsets"][0])
    path = write(tmp_path, "bad", data)
    out = tmp_path / "out"
    result = runner.invoke(app, ["modes", str(path), "--out", str(out)])
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    assert re.search(rf"bad\.yaml:\d+: {re.escape(where)}", result.output), result.output
    assert says in result.output
    assert not out.exists()

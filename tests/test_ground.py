"""Ground: springs, dampers and welds to the fixed frame, absolute damping, grounded models."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from drivetrain_cli.analysis import frequency_response, solve_modes
from drivetrain_cli.analysis.complex_modes import damped_modes
from drivetrain_cli.analysis.damping import ModalDamping
from drivetrain_cli.cli import app
from drivetrain_cli.config import load
from drivetrain_cli.errors import ModelError
from drivetrain_cli.model import GearMesh, Inertia, Network, Shaft, Weld, assemble
from drivetrain_cli.model.elements import GROUND, Damper

ROOT = Path(__file__).resolve().parents[1]
CHAIN = ROOT / "configs" / "grounded_chain.yaml"
runner = CliRunner()


def test_single_inertia_on_a_spring_to_ground() -> None:
    """ω = √(k/J): the one DOF is held by ground, so there is no rigid-body mode."""
    J, k = 0.37, 2.9e4
    system = assemble(Network("one", (Inertia("a", J),), (Shaft("s", "a", GROUND, k),)))
    modal = solve_modes(system)
    assert modal.n_rigid == 0 and system.rigid_modes.shape == (1, 0)
    assert modal.omega[0] == pytest.approx(math.sqrt(k / J), rel=1e-13)


def test_clamped_free_two_disc_chain_closed_form() -> None:
    """ground -k1- J1 -k2- J2: ω² = a/2 ∓ √(a²/4 − k1·k2/(J1·J2)), a = (k1+k2)/J1 + k2/J2.

    k1 is the quill shaft from its geometry, G·π·D⁴/(32·L); its hub is welded to ground.
    """
    system = load(CHAIN).network()
    sys = assemble(system)
    assert sys.dofs == ("disc1", "disc2")  # the clamped hub is no DOF
    k1 = 80e9 * math.pi * 0.030**4 / 32.0 / 0.400
    k2, J1, J2 = 8e3, 0.20, 0.10
    a = (k1 + k2) / J1 + k2 / J2
    root = math.sqrt(a * a / 4.0 - k1 * k2 / (J1 * J2))
    expected = np.sqrt([a / 2.0 - root, a / 2.0 + root])
    modal = solve_modes(sys)
    assert modal.n_rigid == 0
    np.testing.assert_allclose(modal.omega, expected, rtol=1e-12)


def test_weld_to_ground_clamps_the_node() -> None:
    net = Network(
        "clamp",
        (Inertia("a", 1.0), Inertia("b", 2.0), Inertia("c", 3.0)),
        (Weld("w", GROUND, "a"), Shaft("ab", "a", "b", 10.0), Shaft("bc", "b", "c", 20.0)),
    )
    system = assemble(net)
    assert system.dofs == ("b", "c")
    np.testing.assert_array_equal(system.selector("a"), [0.0, 0.0])
    with pytest.raises(ModelError, match="clamped to ground"):
        system.index("a")
    np.testing.assert_array_equal(system.K, [[30.0, -20.0], [-20.0, 20.0]])


def test_rigid_mesh_to_a_clamped_gear_clamps_its_partner() -> None:
    """A gear held through a rigid mesh by a clamped gear cannot turn either."""
    net = Network(
        "locked",
        (Inertia("p", 1.0), Inertia("g", 1.0), Inertia("x", 1.0)),
        (
            Weld("w", "p", GROUND),
            GearMesh("m", "p", "g", 0.02, 0.06, None),
            Shaft("gx", "g", "x", 5.0),
        ),
    )
    system = assemble(net)
    assert system.dofs == ("x",)
    assert solve_modes(system).omega[0] == pytest.approx(math.sqrt(5.0))


def test_every_node_clamped_is_refused() -> None:
    with pytest.raises(ModelError, match="every inertia is clamped"):
        assemble(Network("none", (Inertia("a", 1.0),), (Weld("w", "a", GROUND),)))


def test_ground_is_reserved() -> None:
    with pytest.raises(ModelError, match="reserved"):
        Network("g", (Inertia(GROUND, 1.0), Inertia("a", 1.0)), (Shaft("s", "a", GROUND, 1.0),))


def test_grounded_part_loses_its_rigid_mode_and_a_free_part_keeps_it() -> None:
    """Two parts: a geared chain held by a spring to ground, and a free pair."""
    net = Network(
        "two parts",
        tuple(Inertia(n, 1.0 + k) for k, n in enumerate("abcde")),
        (
            Shaft("ground spring", GROUND, "a", 50.0),
            GearMesh("m", "a", "b", 0.03, 0.09, 1e7),
            Shaft("bc", "b", "c", 30.0),
            Shaft("de", "d", "e", 40.0),
        ),
    )
    system = assemble(net)
    assert len(system.components()) == 2
    assert system.rigid_modes.shape[1] == 1
    mode = system.rigid_modes[:, 0]
    assert np.all(mode[:3] == 0.0) and np.all(mode[3:] > 0.0)
    assert np.linalg.matrix_rank(system.K) == system.size - 1  # K's null space: one mode


def test_absolute_damping_on_an_inertia() -> None:
    """J on a spring to ground with drag c: ζ = c/(2·√(k·J)) (a single-DOF oscillator)."""
    J, k, c = 0.5, 2.0e4, 7.0
    system = assemble(Network("drag", (Inertia("a", J, damping=c),), (Shaft("s", "a", GROUND, k),)))
    assert system.has_dampers and system.C[0, 0] == c
    modes = damped_modes(solve_modes(system))
    assert modes.ratios[0] == pytest.approx(c / (2.0 * math.sqrt(k * J)), rel=1e-12)
    assert modes.natural_hz[0] == pytest.approx(math.sqrt(k / J) / (2.0 * math.pi), rel=1e-12)


def test_absolute_damping_through_a_gear_ratio() -> None:
    """A drag c on a node welded through a rigid mesh of ratio Ra/Rb acts as c·(Ra/Rb)²."""
    net = Network(
        "geared drag",
        (Inertia("a", 1.0), Inertia("b", 1.0, damping=3.0), Inertia("c", 1.0)),
        (GearMesh("m", "a", "b", 0.02, 0.05, None), Shaft("ac", "a", "c", 10.0)),
    )
    system = assemble(net)
    assert system.C[0, 0] == pytest.approx(3.0 * (0.02 / 0.05) ** 2, rel=1e-15)


def test_damper_to_ground_on_a_free_body_frf() -> None:
    """A free disk J with a damper c to ground: receptance 1/(−ω²·J + iω·c), though the
    undamped model has a rigid-body mode (the damper resists it: C·R ≠ 0)."""
    J, c = 0.8, 3.0
    system = assemble(Network("free", (Inertia("a", J),), (Damper("d", "a", GROUND, c),)))
    modal = solve_modes(system)
    assert modal.n_rigid == 1
    f = np.array([0.1, 1.0, 10.0])
    w = 2.0 * np.pi * f
    H = frequency_response(modal, f, "a", ModalDamping(0.0)).receptance[0]
    np.testing.assert_allclose(H, 1.0 / (-(w**2) * J + 1j * w * c), rtol=1e-12)


def test_spring_damper_to_ground_frf_closed_form() -> None:
    """Two disks, the second on a damper to ground and a spring between: the complex modal
    sum equals the direct solve of (K − ω²M + iωC)·θ = T."""
    net = Network(
        "pair",
        (Inertia("a", 0.3), Inertia("b", 0.7)),
        (Shaft("ab", "a", "b", 5e3), Damper("road", "b", GROUND, 4.0)),
    )
    system = assemble(net)
    f = np.linspace(0.5, 40.0, 7)
    w = 2.0 * np.pi * f
    H = frequency_response(solve_modes(system), f, "a", ModalDamping(0.0)).receptance
    for k, wk in enumerate(w):
        Z = system.K - wk**2 * system.M + 1j * wk * system.C
        np.testing.assert_allclose(H[:, k], np.linalg.solve(Z, [1.0, 0.0]), rtol=1e-10)


def test_grounded_vehicle_has_no_surging_mode() -> None:
    """The surging kind is the lowest mode of a free driveline; a grounded one has none."""
    inertias = (Inertia("e", 0.2), Inertia("v", 50.0))
    free = Network("free", inertias, (Shaft("axle", "e", "v", 1e4),), {"vehicle": "v"})
    held = Network(
        "held",
        inertias,
        (Shaft("axle", "e", "v", 1e4), Shaft("dyno", "v", GROUND, 1e5)),
        {"vehicle": "v"},
    )
    assert solve_modes(assemble(free)).characters[1].kind == "surging"
    assert all(c.kind != "surging" for c in solve_modes(assemble(held)).characters)


def test_validate_reports_ground(tmp_path: Path) -> None:
    result = runner.invoke(app, ["validate", str(CHAIN)], env={"COLUMNS": "250"})
    assert result.exit_code == 0, result.output
    text = " ".join(result.output.split())
    assert "2 DOFs in 1 connected part(s), 0 rigid-body mode(s) (held by ground)" in text
    assert "clamped to ground: hub" in text
    assert "damper" in text and "c = 2 N·m·s/rad" in text
    assert "absolute damping (to ground): disc2: c = 0.5 N·m·s/rad" in text


def test_config_refuses_an_inertia_named_ground(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text(
        "network:\n  inertias:\n    - {name: a, inertia: 1}\n    - {name: ground, inertia: 1}\n"
        "  couplings:\n    - {type: shaft, between: [a, ground], stiffness: 1000}\n"
    )
    result = runner.invoke(app, ["validate", str(bad)])
    assert result.exit_code == 2
    assert "bad.yaml:4: network.inertias.1.name" in result.output + result.stderr
    assert "reserved for the fixed frame" in result.output + result.stderr


def test_speed_ratios_of_a_grounded_geared_part() -> None:
    """A dynamometer spring to ground holds the rig, but its gear stage still has ratio −Ra/Rb
    (the free motion with ground released); before, every ratio printed as 1."""
    from drivetrain_cli.analysis import kinematic_ratios

    net = Network(
        "held rig",
        (Inertia("m", 0.1), Inertia("p", 0.01), Inertia("w", 0.05)),
        (
            Shaft("coupling", "m", "p", 1e4),
            GearMesh("stage", "p", "w", 0.025, 0.075, 4e8),
            Shaft("dyno", "w", GROUND, 1e5),
        ),
    )
    system = assemble(net)
    assert system.rigid_modes.shape[1] == 0
    np.testing.assert_allclose(kinematic_ratios(system, "m"), [1.0, 1.0, -1.0 / 3.0], rtol=1e-14)


def test_reduction_refuses_ground() -> None:
    from drivetrain_cli.analysis.reduction import reduce_network

    with pytest.raises(ModelError, match="ends at ground: the reductions do not take it"):
        reduce_network(load(CHAIN).network(), ["disc1", "disc2"])


def test_reduce_cli_on_a_grounded_chain_exits_2(tmp_path: Path) -> None:
    args = ["reduce", str(CHAIN), "--keep", "disc1", "--keep", "disc2", "--out", str(tmp_path)]
    result = runner.invoke(app, args)
    assert result.exit_code == 2
    assert "Traceback" not in result.output

"""Closed loops whose speed ratios disagree (issue 18): a rigid one is an error that names the
loop (DOFs and couplings) at its file, line and field; a flexible one, which removes the
rigid-body mode of a part that nothing grounds, is a warning naming the loop, and `validate`
says what holds the part. Consistent loops stay fine. On a tandem-axle truck and small
networks, never the paper's driveline."""

from __future__ import annotations

import itertools
import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from drivetrain_cli.analysis import solve_modes
from drivetrain_cli.cli import app
from drivetrain_cli.config import load
from drivetrain_cli.errors import ConfigError, ConfigWarning, ModelError
from drivetrain_cli.model import GearMesh, Inertia, Network, Shaft, Weld, assemble
from drivetrain_cli.model.loops import contradictory_loop

TANDEM = "tests/configs/tandem_axles.yaml"
SHAFT = "    - {type: shaft, name: through-drive, between: [p1, p2], stiffness: 5.0e4 N*m/rad}\n"
runner = CliRunner()


def triangle(r_a: float, r_b: float, couplings_order=(0, 1, 2, 3)) -> Network:
    """a -mesh(r_a, r_b)- b -mesh(40, 20 mm)- c -weld- a, and a shaft c-d: the two meshes in
    series turn c the way a turns, at (−r_a/r_b)·(−2) = 1 when r_b = 2·r_a."""
    couplings = [
        GearMesh("ab", "a", "b", r_a, r_b, None),
        GearMesh("bc", "b", "c", 0.04, 0.02, None),
        Weld("ca", "c", "a"),
        Shaft("s", "c", "d", 1.0e3),
    ]
    inertias = (Inertia("a", 1.0), Inertia("b", 0.5), Inertia("c", 0.2), Inertia("d", 2.0))
    return Network("t", inertias, tuple(couplings[k] for k in couplings_order))


def test_a_consistent_rigid_loop_is_fine() -> None:
    network = triangle(0.02, 0.04)  # b at −1/2, c at (−1/2)(−2) = 1 = a: the weld agrees
    assert contradictory_loop(network, rigid_only=True) is None
    assert contradictory_loop(network, rigid_only=False) is None
    system = assemble(network)
    assert system.size == 2 and system.rigid_modes.shape[1] == 1


def test_a_shaft_beside_a_mesh_is_a_contradictory_flexible_loop() -> None:
    """A shaft joining the two wheels of a rigid mesh is twisted by any rotation (ratio 1
    against −1/2): the part, grounded nowhere, has no rigid-body mode, and the loop says so."""
    network = Network(
        "pair",
        (Inertia("a", 1.0), Inertia("b", 0.5)),
        (GearMesh("ab", "a", "b", 0.02, 0.04, 1e8), Shaft("s", "a", "b", 1.0e3)),
    )
    loop = contradictory_loop(network, rigid_only=False)
    assert loop is not None and not loop.rigid and set(loop.couplings) == {"ab", "s"}
    assert min(abs(loop.gain + 2.0), abs(loop.gain + 0.5)) < 1e-12
    assert contradictory_loop(network, rigid_only=True) is None
    assert solve_modes(assemble(network)).n_rigid == 0


@pytest.mark.parametrize("order", list(itertools.permutations(range(4))))
def test_a_contradictory_rigid_loop_names_every_dof_and_coupling(order) -> None:
    network = triangle(0.02, 0.03, order)  # b at −2/3, c at 4/3: the weld says 1
    loop = contradictory_loop(network, rigid_only=True)
    assert loop is not None and loop.rigid
    assert set(loop.dofs) == {"a", "b", "c"} and set(loop.couplings) == {"ab", "bc", "ca"}
    # the product of the ratios around it, by hand: (−2/3)·(−2)·1 = 4/3, or its inverse
    assert min(abs(loop.gain - 4 / 3), abs(loop.gain - 3 / 4)) < 1e-12
    text = loop.text()
    assert text.startswith(loop.dofs[0]) and text.endswith(loop.dofs[0])
    with pytest.raises(ModelError, match=r"rigid links lock '.': .* \(around the loop "):
        assemble(network)


NETWORK = """\
name: rigid_loop
network:
  inertias:
    - {name: m, inertia: 0.5 kg*m^2}
    - {name: x, inertia: 0.01 kg*m^2}
    - {name: y, inertia: 0.02 kg*m^2}
    - {name: load, inertia: 2 kg*m^2}
  couplings:
    - {type: shaft, name: input, between: [m, x], stiffness: 1e4 N*m/rad}
    - {type: mesh, name: pair 1, between: [x, y], radii: [20 mm, 40 mm], rigid: true}
    - {type: mesh, name: pair 2, between: [x, y], radii: [25 mm, 35 mm], rigid: true}
    - {type: shaft, name: output, between: [y, load], stiffness: 2e4 N*m/rad}
"""


def test_a_contradictory_rigid_loop_in_a_config_is_located(tmp_path: Path) -> None:
    """Two rigid gear pairs of different ratios between the same shafts: before, the load
    passed and the commands stopped with "rigid links lock 'y'" (no file, line or field)."""
    path = tmp_path / "rigid_loop.yaml"
    path.write_text(NETWORK)
    with pytest.raises(ConfigError) as caught:
        load(path)
    error = caught.value
    assert error.file == str(path) and error.line == 11 and error.field == "network.couplings.2"
    assert "-pair 1-" in error.message and "-pair 2-" in error.message
    # around y -> x -> y: (−40/20)·(−25/35) = 10/7 (or 7/10 walked the other way)
    assert "multiply to 1.42857," in error.message or "multiply to 0.7," in error.message
    result = runner.invoke(app, ["modes", str(path), "--json", "--out", str(tmp_path)])
    assert result.exit_code == 2 and "Traceback" not in result.output
    assert json.loads(result.stdout)["error"]["line"] == 11
    consistent = NETWORK.replace("radii: [25 mm, 35 mm]", "radii: [30 mm, 60 mm]")
    path.write_text(consistent)
    assert solve_modes(assemble(load(path).network())).n_rigid == 1


def tandem_as_mesh(tmp_path: Path) -> Path:
    """The tandem with its 1:1 through-drive written as a gear mesh: the rear axle now turns
    against the forward one, and the vehicle closes the loop."""
    text = Path(TANDEM).read_text()
    assert text.count(SHAFT) == 1
    mesh = (
        "    - {type: mesh, name: through-drive, between: [p1, p2], radii: [40 mm, 40 mm], "
        "stiffness: 1e9 N/m}\n"
    )
    path = tmp_path / "tandem_mesh.yaml"
    path.write_text(text.replace(SHAFT, mesh))
    return path


def test_the_consistent_tandem_has_its_rigid_body_mode() -> None:
    loaded = load(TANDEM)
    assert loaded.warnings == ()
    modal = solve_modes(assemble(loaded.network()))
    assert modal.n_rigid == 1
    # both axles turn at the bevel ratio 40/160 against the propshaft, the same way
    phi = modal.shapes[:, 0]
    dof = modal.system.dofs.index
    assert phi[dof("a1")] / phi[dof("p1")] == pytest.approx(-0.25, rel=1e-9)
    assert phi[dof("a2")] / phi[dof("p1")] == pytest.approx(-0.25, rel=1e-9)


def test_the_counter_rotating_tandem_warns_naming_the_loop(tmp_path: Path) -> None:
    """Before: 0 rigid-body modes "(held by ground)" with nothing grounded, and no word."""
    path = tandem_as_mesh(tmp_path)
    with pytest.warns(ConfigWarning) as caught:
        loaded = load(path)
    (warning,) = [w.message for w in caught]
    assert warning.file == str(path) and warning.line is not None
    assert warning.field.startswith("network.couplings.")
    for name in ("through-drive", "forward bevel", "rear bevel", "forward tyres", "rear tyres"):
        assert f"-{name}-" in warning.message
    assert "multiply to -1, not 1" in warning.message
    modal = solve_modes(assemble(loaded.network()))
    assert modal.n_rigid == 0 and modal.frequencies_hz[0] > 0.0
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 0
    text = " ".join(result.stdout.split())
    assert "0 rigid-body mode(s) (held by the loop" in text and "held by ground" not in text


def test_what_holds_a_grounded_part_is_ground() -> None:
    from drivetrain_cli.model.loops import what_holds

    network = Network(
        "g",
        (Inertia("a", 1.0), Inertia("b", 1.0)),
        (Shaft("s", "a", "b", 1.0), Shaft("k", "a", "ground", 2.0)),
    )
    assert what_holds(network) == "held by ground"
    assert np.isclose(solve_modes(assemble(network)).n_rigid, 0)

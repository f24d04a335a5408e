"""The DMF on a driveline that is not the paper's: which inertia it replaces, which shaft is the
clutch, where the couplings of the replaced DOF go (issue 8, wrong result 2), and the names that
the `dmf` summary prints."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from drivetrain_cli.analysis import solve_modes
from drivetrain_cli.cli import app
from drivetrain_cli.config import load
from drivetrain_cli.errors import ModelError
from drivetrain_cli.model import Inertia, Network, Shaft, assemble
from drivetrain_cli.model.variants import clutch_of, plan_dmf, with_dmf

RWD = "configs/rwd_propshaft.yaml"
PAPER = "configs/paper.yaml"
runner = CliRunner()


def chain(*names_inertias: tuple[str, float], springs: list[tuple[str, str, str, float]], **roles):
    """A network from (name, J [kg·m²]) and (coupling, a, b, k [N·m/rad]) tuples."""
    return Network(
        "chain",
        tuple(Inertia(n, j) for n, j in names_inertias),
        tuple(Shaft(c, a, b, k, group=c) for c, a, b, k in springs),
        roles,
    )


def frequencies(network: Network) -> np.ndarray:
    return solve_modes(assemble(network)).frequencies_hz


def test_rwd_dmf_splits_the_flywheel_not_the_crank() -> None:
    """Before: the DOF of the engine role (the crank e) was split, the engine side grew from
    0.17 to 0.28 kg·m² and the flywheel f was kept."""
    smf, dmf = load(RWD).network(), load(RWD).network(dmf=True)
    names = set(dmf.names)
    assert {"e", "fa", "fb"} <= names and "f" not in names and "ea" not in names
    assert dmf.inertia("fa").inertia == pytest.approx(0.6 * 0.12, rel=1e-12)
    assert dmf.inertia("fb").inertia == pytest.approx(0.4 * 0.12, rel=1e-12)
    assert dmf.inertia("e").inertia == smf.inertia("e").inertia  # the crank is untouched
    assert dmf.roles["engine"] == "e"  # the engine torque stays on the crank
    assert (dmf.roles["primary"], dmf.roles["secondary"]) == ("fa", "fb")
    by_name = {c.name: c for c in dmf.couplings}
    assert {by_name["crankshaft"].a, by_name["crankshaft"].b} == {"e", "fa"}
    assert {by_name["clutch"].a, by_name["clutch"].b} == {"fb", "h"}
    assert by_name["clutch"].stiffness == 10000.0  # dmf.clutch_stiffness
    assert (by_name["dmf spring"].a, by_name["dmf spring"].b) == ("fa", "fb")
    assert assemble(dmf).resolve("f") == "fa"


def test_dmf_network_equals_the_chain_built_by_hand() -> None:
    """e -k1- f -kc- h with f split is the 4-inertia chain e -k1- fa -kf- fb -kc'- h."""
    J, k1, kf, kc, kc2 = (0.05, 0.12, 0.005), 3e5, 500.0, 1500.0, 9000.0
    base = chain(
        ("e", J[0]),
        ("f", J[1]),
        ("h", J[2]),
        springs=[("crank", "e", "f", k1), ("clutch", "f", "h", kc)],
        engine="e",
        flywheel="f",
        clutch="clutch",
    )
    dmf = with_dmf(base, 0.07, 0.05, kf, kc2)
    hand = chain(
        ("e", J[0]),
        ("fa", 0.07),
        ("fb", 0.05),
        ("h", J[2]),
        springs=[("crank", "e", "fa", k1), ("dmf", "fa", "fb", kf), ("clutch", "fb", "h", kc2)],
    )
    np.testing.assert_allclose(frequencies(dmf), frequencies(hand), rtol=1e-10, atol=1e-9)
    # replacing the crank instead (the old behaviour) gives another driveline
    wrong = with_dmf(base, 0.07, 0.05, kf, kc2, replaces="e")
    assert not np.allclose(frequencies(wrong), frequencies(hand), rtol=1e-3)


def test_couplings_on_the_path_to_the_engine_go_to_the_primary() -> None:
    """A flywheel with an accessory branch (f -belt- a) besides the crank and the clutch: only the
    crank leads to the engine, so the belt moves with the clutch to the secondary."""
    base = chain(
        ("e", 0.05),
        ("f", 0.12),
        ("a", 0.01),
        ("h", 0.005),
        springs=[("crank", "e", "f", 3e5), ("belt", "f", "a", 2e3), ("clutch", "f", "h", 1500.0)],
        engine="e",
        flywheel="f",
        clutch="clutch",
    )
    plan = plan_dmf(base)
    assert plan.primary_couplings == ("crank",)
    ends = {c.name: {c.a, c.b} for c in with_dmf(base, 0.07, 0.05, 500.0, 9e3).couplings}
    assert ends["crank"] == {"e", "fa"} and ends["belt"] == {"fb", "a"}
    assert ends["clutch"] == {"fb", "h"}


def test_replacing_the_engine_dof_puts_the_torque_on_the_primary() -> None:
    base = chain(
        ("f", 0.138),
        ("h", 0.005),
        springs=[("clutch", "f", "h", 1838.0)],
        engine="f",
        flywheel="f",
        clutch="clutch",
    )
    dmf = with_dmf(base, 0.0966, 0.0414, 562.1, 1e4)
    assert dmf.roles["engine"] == "fa" and dmf.roles["flywheel"] == "fa"
    assert {c.name: (c.a, c.b) for c in dmf.couplings}["clutch"] == ("fb", "h")


def test_paper_dmf_is_unchanged() -> None:
    from drivetrain_cli.analysis.reduction import reduce_network

    network = load(PAPER).network(dmf=True)
    assert network.roles["engine"] == "fa" and network.roles["clutch"] == "clutch"
    f = solve_modes(reduce_network(network).reduced).frequencies_hz
    np.testing.assert_allclose(f[1:4], [7.11087, 22.83868, 123.96480], rtol=1e-6)


@pytest.mark.parametrize(
    ("kwargs", "words"),
    [
        ({}, ["no 'flywheel' role", "dmf.replaces", "e, f"]),  # the engine and its neighbour
        ({"replaces": "x"}, ["no DOF named 'x'", "e, f, h"]),
        ({"replaces": "f", "clutch": "gear"}, ["'gear'", "shafts: crank, clutch, c2"]),
        ({"replaces": "f", "clutch": "pack"}, ["several couplings", "clutch, c2"]),
        ({"replaces": "h", "clutch": "clutch"}, ["lies between the engine DOF 'e' and 'h'"]),
    ],
)
def test_an_ambiguous_or_missing_choice_names_the_candidates(kwargs, words) -> None:
    base = Network(
        "n",
        (Inertia("e", 0.05), Inertia("f", 0.12), Inertia("h", 0.005), Inertia("g", 0.01)),
        (
            Shaft("crank", "e", "f", 3e5, group="crank"),
            Shaft("clutch", "f", "h", 1500.0, group="pack"),
            Shaft("c2", "h", "g", 800.0, group="pack"),
        ),
        {"engine": "e"},
    )
    with pytest.raises(ModelError) as err:
        plan_dmf(base, kwargs.get("replaces"), kwargs.get("clutch", "clutch"))
    for word in words:
        assert word in str(err.value)


def test_no_clutch_role_names_the_shafts() -> None:
    base = chain(("e", 0.1), ("h", 0.01), springs=[("k", "e", "h", 1e3)], engine="e")
    with pytest.raises(ModelError, match=r"dmf\.clutch.*shafts: k"):
        clutch_of(base)


def test_dmf_names_that_exist_already_are_refused() -> None:
    base = chain(
        ("f", 0.1),
        ("fa", 0.01),
        springs=[("clutch", "f", "fa", 1e3)],
        engine="f",
        flywheel="f",
        clutch="clutch",
    )
    with pytest.raises(ModelError, match="'fa' exists already"):
        plan_dmf(base)


def _without(text: str, pattern: str) -> str:
    """``text`` without the one line that matches ``pattern``."""
    out, n = re.subn(rf"\n{pattern}[^\n]*", "", text)
    assert n == 1
    return out


def test_a_bad_dmf_section_is_an_error_at_load_with_its_line(tmp_path) -> None:
    """validate (no --dmf) checks the dmf section too: file, line and field, exit 2."""
    source = Path(RWD).read_text()
    bad = tmp_path / "bad.yaml"
    bad.write_text(source.replace("  replaces: f ", "  replaces: q "))
    result = runner.invoke(app, ["validate", str(bad)])
    assert result.exit_code == 2 and "Traceback" not in result.output
    line = next(i for i, t in enumerate(bad.read_text().splitlines(), 1) if "replaces: q" in t)
    assert f"bad.yaml:{line}:" in result.output and "dmf.replaces" in result.output
    assert "no DOF named 'q'" in result.output


def test_a_network_without_flywheel_role_or_replaces_is_refused(tmp_path) -> None:
    source = _without(_without(Path(RWD).read_text(), "    flywheel: f "), "  replaces: f ")
    bad = tmp_path / "bad.yaml"
    bad.write_text(source)
    result = runner.invoke(app, ["dmf", str(bad), "--no-plots", "--out", str(tmp_path / "o")])
    assert result.exit_code == 2 and "Traceback" not in result.output
    assert "no 'flywheel' role" in result.output and "e, f" in result.output
    assert not (tmp_path / "o").exists()


def test_cli_dmf_on_rwd_names_the_right_dofs(tmp_path) -> None:
    result = runner.invoke(app, ["dmf", RWD, "--json", "--no-plots", "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["split"] == {
        "replaces": "f",
        "inertia": pytest.approx(0.12),
        "primary": "fa",
        "primary_inertia": pytest.approx(0.072),
        "secondary": "fb",
        "secondary_inertia": pytest.approx(0.048),
        "clutch": "clutch",
        "excitation": "e",
    }
    assert data["reference"] == {"smf": "e", "dmf": "e"} and data["response"] == "gi"
    assert "fa" in data["dmf"]["dofs"] and "ea" not in data["dmf"]["dofs"]
    text = runner.invoke(app, ["dmf", RWD, "--no-plots", "--out", str(tmp_path)]).output
    flat = " ".join(text.split())
    assert "f (0.12 kg·m²) split into fa (primary, 0.072 kg·m²)" in flat
    assert "fb (secondary, 0.048 kg·m²)" in flat and "engine torque at e" in flat
    assert "|θ̇_gi/θ̇_e|" in flat
    assert "TR_gif" not in flat and "Table 5" not in flat


def readme_rig4() -> str:
    readme = Path("README.md").read_text()
    block = readme.split("```yaml\nname: rig4\n", 1)[1].split("```", 1)[0]
    return "name: rig4\n" + block


def test_readme_rig4_runs_with_the_dmf(tmp_path) -> None:
    """The README's rig4 (group: clutch) used to fail with --dmf ('no coupling in group
    clutch spring')."""
    config = tmp_path / "rig4.yaml"
    config.write_text(readme_rig4())
    args = ["--no-plots", "--out", str(tmp_path / "o")]
    result = runner.invoke(app, ["dmf", str(config), "--json", *args])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["split"]["replaces"] == "e" and data["split"]["excitation"] == "ea"
    modes = runner.invoke(app, ["modes", str(config), "--dmf", "--json", *args])
    assert modes.exit_code == 0, modes.output
    network = load(config).network(dmf=True)
    assert {c.name: c.stiffness for c in network.couplings}["clutch"] == 8000.0


def test_an_unknown_clutch_role_is_an_error_at_load(tmp_path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text(Path(RWD).read_text().replace("    clutch: clutch ", "    clutch: clutchx ", 1))
    result = runner.invoke(app, ["validate", str(bad)])
    assert result.exit_code == 2 and "network.roles.clutch" in result.output
    assert "'clutchx' is neither a coupling name nor a shaft group" in result.output
    assert "shafts: crankshaft, clutch, input shaft" in " ".join(result.output.split())

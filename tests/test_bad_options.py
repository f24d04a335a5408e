"""Bad command-line options: each exits 2 with one message naming the option, and writes nothing.

The table holds one command line per case, with the words its message must contain. Tokens in a
line: @OUT is the --out folder (must stay absent), @TMP the test's folder, @FILE an existing file,
@ONEROLE a network config whose roles name one DOF, @EMPTY a folder without configs, @NODMF and
@NOSTAGES the paper's config without its dmf: section or its clutch stages.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from drivetrain_cli.cli import app

ROOT = Path(__file__).resolve().parents[1]
PAPER = str(ROOT / "configs" / "paper.yaml")
ENGINE = str(ROOT / "configs" / "paper_engine.yaml")
RWD = str(ROOT / "configs" / "rwd_propshaft.yaml")
RIG = str(ROOT / "configs" / "test_rig.yaml")
SIX = str(ROOT / "configs" / "six_speed.yaml")
CHECKS = str(ROOT / "configs" / "checks_example.yaml")
runner = CliRunner()

OUT = ["--out", "@OUT"]
BARE = [*OUT, "--no-plots"]  # for the cases that give their own --points: options are given once
FAST = [*BARE, "--points", "10"]
SWEEP = [*OUT, "--no-plots"]
AMP = ["clutch-sweep", PAPER, "--amplitude"]

CASES: list[tuple[list[str], str]] = [
    # modes
    (["modes", PAPER, "--modes", "0", *OUT], "--modes"),
    (["modes", PAPER, "--refer-to", "zz", *OUT], "no DOF named 'zz'"),
    (["modes", PAPER, "--engaged", "9", *OUT], "gear '9' is not defined; allowed: 1, 2, 3"),
    (["modes", PAPER, "--engaged", "", *OUT], "gear '' is not defined"),
    (["modes", RWD, "--engaged", "R", *OUT], "--engaged needs a 'transmission:' config"),
    (["modes", RIG, "--dmf", *OUT], "--dmf needs a 'dmf:' section"),
    (["modes", "@ONEROLE", "--reduced", *OUT], "roles name a, and at least two are needed"),
    (["modes", RWD, "--reduced", *OUT], "network.roles: --reduced keeps the DOFs"),
    (["modes", PAPER, "--reduced", "--engaged", "9", *OUT], "gear '9' is not defined"),
    (["modes", PAPER, "--out", "@FILE"], "names a file, not a folder"),
    (["modes", PAPER, "--out", "@FILE/sub"], "is a file, not a folder"),
    # frf: band, grid, damping, DOFs
    (["frf", PAPER, "--fmin", "-1", *FAST], "--fmin must be a frequency between"),
    (["frf", PAPER, "--fmin", "0", *FAST], "--fmin must be a frequency between"),
    (["frf", PAPER, "--fmax", "0", *FAST], "--fmax must be a frequency between"),
    (["frf", PAPER, "--fmin", "10", "--fmax", "5", *FAST], "fmin < fmax"),
    (["frf", PAPER, "--fmin", "600", *FAST], "fmax = 500 Hz (frf.fmax)"),
    (["frf", PAPER, "--fmin", "nan", *FAST], "--fmin must be a frequency"),
    (["frf", PAPER, "--fmax", "inf", *FAST], "--fmax must be a frequency"),
    (["frf", PAPER, "--fmax", "1e308", *FAST], "--fmax must be a frequency"),
    (["frf", PAPER, "--fmin", "1e-300", "--log", *FAST], "--fmin must be a frequency"),
    (["frf", PAPER, *BARE, "--points", "1"], "--points must be a whole number from 2"),
    (["frf", PAPER, *BARE, "--points", "0"], "--points must be a whole number from 2"),
    (["frf", PAPER, *BARE, "--points", "100000000"], "--points must be a whole number"),
    (["frf", PAPER, "--damping", "2", *FAST], "--damping must be a damping ratio in [0, 1)"),
    (["frf", PAPER, "--damping", "nan", *FAST], "--damping must be a damping ratio"),
    (["frf", PAPER, "--excite", "zz", *FAST], "no DOF named 'zz'; known DOFs: f, h"),
    (["frf", PAPER, "--excite", "", *FAST], "no DOF named ''"),
    (["frf", PAPER, "--response", "f", "--response", "zz", *FAST], "no DOF named 'zz'"),
    (["frf", PAPER, "--reduced", "--response", "o1", *FAST], "known DOFs: f, h, i, o5, o, v"),
    (["frf", PAPER, "--dmf", "--excite", "f", *FAST], "known DOFs: fa, fb"),
    (["frf", RWD, "--reduced", *FAST], "--reduced has no --keep or --method"),
    (["frf", PAPER, "--reduced", "--engaged", "N", "--fmax", "0", *FAST], "--fmax"),
    # validate
    (["validate", PAPER, "--engaged", "9"], "gear '9' is not defined"),
    (["validate", RIG, "--dmf"], "--dmf needs a 'dmf:' section"),
    # reduce
    (["reduce", PAPER, "--method", "foo", *FAST], "unknown reduction method 'foo'; allowed"),
    (["reduce", PAPER, "--keep", "f", *FAST], "at least two DOFs to keep"),
    (["reduce", PAPER, "--keep", "f", "--keep", "zz", *FAST], "no DOF named 'zz'"),
    (["reduce", PAPER, "--keep", "f", "--keep", "f", *FAST], "kept twice"),
    (["reduce", "@ONEROLE", *FAST], "at least two DOFs to keep"),
    (["reduce", RIG, "--dmf", *FAST], "--dmf needs a 'dmf:' section"),
    (["reduce", PAPER, "--engaged", "9", *FAST], "gear '9' is not defined"),
    (["reduce", PAPER, "--fmin", "10", "--fmax", "5", *FAST], "fmin < fmax"),
    (["reduce", PAPER, "--out", "@FILE", "--no-plots", "--points", "10"], "names a file"),
    # dmf
    (["dmf", RIG, "--at", "10", *FAST], "--dmf needs a 'dmf:' section"),
    (["dmf", PAPER, "--at", "-5", *FAST], "--at must be a frequency between"),
    (["dmf", PAPER, "--at", "inf", *FAST], "--at must be a frequency between"),
    (["dmf", PAPER, "--at", "1e-300", *FAST], "--at must be a frequency between"),
    (["dmf", PAPER, "--fmax", "0", *FAST], "--fmax must be a frequency between"),
    (["dmf", RIG, *FAST], "give --at HZ"),
    (["dmf", PAPER, "--engaged", "9", "--reduced", *FAST], "gear '9' is not defined"),
    (["dmf", RIG, "--reduced", "--at", "10", *FAST], "--dmf needs a 'dmf:' section"),
    # clutch-sweep: stages and shares
    (["clutch-sweep", PAPER, "--stages", "3", "9", *SWEEP], "no clutch stage '9'; stages: 1"),
    (["clutch-sweep", PAPER, "--stages", "4", "4", *SWEEP], "names stage '4' twice"),
    (["clutch-sweep", PAPER, "--shares", "30:70:1", *SWEEP], "is not 'a:b'"),
    (["clutch-sweep", PAPER, "--shares", "abc", *SWEEP], "is not 'a:b'"),
    (["clutch-sweep", PAPER, "--shares", "0:0", *SWEEP], "non-negative parts, not both 0"),
    (["clutch-sweep", PAPER, "--shares", "nan:1", *SWEEP], "two finite, non-negative parts"),
    (["clutch-sweep", PAPER, "--shares", "1e308:1e308", *SWEEP], "two finite"),
    (["clutch-sweep", PAPER, "--shares", "", *SWEEP], "--shares needs at least one item"),
    (["clutch-sweep", PAPER, "--measured", "-5", *SWEEP], "--measured must be a frequency"),
    (["clutch-sweep", PAPER, "--measured", "nan", *SWEEP], "--measured must be a frequency"),
    (["clutch-sweep", PAPER, "--mean-torque", "5", *SWEEP], "add --amplitude A1:A2"),
    (["clutch-sweep", RWD, *SWEEP], "clutch-sweep needs the clutch's stages"),
    (["clutch-sweep", RWD, "--reduced", *SWEEP], "clutch-sweep needs the clutch's stages"),
    (["clutch-sweep", PAPER, "--engaged", "9", *SWEEP], "gear '9' is not defined"),
    (["clutch-sweep", PAPER, "--out", "@FILE", "--no-plots"], "names a file"),
    # clutch-sweep --amplitude
    ([*AMP, "5deg:1deg", *SWEEP], "--amplitude needs finite values 0 <= LO < HI"),
    ([*AMP, "abc", *SWEEP], "--amplitude must be LO:HI or LO:HI:N"),
    ([*AMP, "0:1deg", *SWEEP], "amplitudes must lie between 1e-06 deg and 360 deg"),
    ([*AMP, "1deg:1e300deg", *SWEEP], "amplitudes must lie between"),
    ([*AMP, "1deg:2deg:1", *SWEEP], "N must be from 2 to"),
    ([*AMP, "1deg:2deg:x", *SWEEP], "N must be a whole number"),
    ([*AMP, "1deg:2deg:100000000", *SWEEP], "N must be from 2 to"),
    ([*AMP, "1kg:2kg", *SWEEP], "is not an angle"),
    ([*AMP, "1deg:2deg", "--mean-torque", "abc", *SWEEP], "--mean-torque: expected"),
    ([*AMP, "1deg:2deg", "--mean-torque", "1e9", *SWEEP], "winds the clutch beyond a full turn"),
    ([*AMP, "1deg:2deg", "--mean-torque", "-1e9", *SWEEP], "allows |T| <="),
    ([*AMP, "1deg:2deg", "--dmf", *SWEEP], "drop --dmf"),
    ([*AMP, "1deg:2deg", "--stages", "3", "4", *SWEEP], "--stages and --shares choose"),
    ([*AMP, "1deg:2deg", "--measured", "-5", *SWEEP], "--measured must be a frequency"),
    (["clutch-sweep", RWD, "--amplitude", "1deg:2deg", *SWEEP], "needs a multi-stage clutch"),
    # reproduce
    (["reproduce", RWD, *OUT], "reproduce needs the paper's driveline, a 'transmission:'"),
    (["reproduce", "@ONEROLE", *OUT], "not a 'network:'"),
    (["reproduce", "@NODMF", *OUT], "reproduce needs a 'dmf:' section"),
    (["reproduce", "@NOSTAGES", *OUT], "reproduce needs transmission.clutch.stages"),
    (["reproduce", "--out", "@FILE"], "names a file, not a folder"),
    (["reproduce", "@TMP/missing.yaml", *OUT], "no such file"),
    # campbell
    (["campbell", PAPER, "--rpm", "5000:1000", *SWEEP], "--rpm needs finite values 0 <= LO < HI"),
    (["campbell", PAPER, "--rpm", "abc", *SWEEP], "--rpm must be LO:HI"),
    (["campbell", PAPER, "--rpm", "0:0", *SWEEP], "--rpm needs finite values"),
    (["campbell", PAPER, "--rpm", "-5:100", *SWEEP], "--rpm needs finite values"),
    (["campbell", PAPER, "--rpm", "0:1000:5", *SWEEP], "--rpm must be LO:HI"),
    (["campbell", PAPER, "--rpm", "0:1e308", *SWEEP], "HI must be at most"),
    (["campbell", PAPER, "--rpm", "x:100", *SWEEP], "'x' is not a number"),
    (["campbell", PAPER, "--orders", "abc", *SWEEP], "--orders must be numbers"),
    (["campbell", PAPER, "--orders", "0", *SWEEP], "--orders must be an engine order > 0"),
    (["campbell", PAPER, "--orders", "-2", *SWEEP], "--orders must be an engine order > 0"),
    (["campbell", PAPER, "--orders", "1e308", *SWEEP], "at most 1000"),
    (["campbell", PAPER, "--orders", ",", *SWEEP], "--orders needs at least one order"),
    (["campbell", "@ONEROLE", "--reduced", *SWEEP], "at least two are needed"),
    (["campbell", PAPER, "--reduced", "--dmf", "--engaged", "9", *SWEEP], "gear '9'"),
    # orders
    (["orders", PAPER, "--order", "0", *FAST], "--order must be an engine order > 0"),
    (["orders", PAPER, "--order", "nan", *FAST], "--order must be an engine order"),
    (["orders", PAPER, "--order", "1e308", *FAST], "at most 1000"),
    (["orders", PAPER, "--rpm", "0:1000", *FAST], "a forced response needs LO > 0 rpm"),
    (["orders", PAPER, "--rpm", "5000:1000", *FAST], "--rpm needs finite values"),
    (["orders", PAPER, "--rpm", "1:1e308", *FAST], "HI must be at most"),
    (["orders", PAPER, "--rpm", "1000:2000:5", *FAST], "--rpm must be LO:HI"),
    (["orders", PAPER, *BARE, "--points", "1"], "--points must be a whole number from 2"),
    (["orders", PAPER, *BARE, "--points", "100000000"], "--points must be a whole number"),
    (["orders", SIX, "--compare-dmf", *FAST], "--dmf needs a 'dmf:' section"),
    (["orders", RWD, "--reduced", *FAST], "--reduced has no --keep or --method"),
    (["orders", "@ONEROLE", *FAST], "no gearbox DOF for the rattle criterion"),
    (["orders", PAPER, "--dmf", "--compare-dmf", *FAST], "drop --dmf"),
    # a single-valued option given twice (tests/test_cli_options.py: every option)
    (["orders", PAPER, "--order", "2", "--order", "4", *FAST], "'--order': given more than once"),
    (["frf", PAPER, "--fmax", "200", "--fmax", "300", *FAST], "'--fmax': given more than once"),
    # check
    (["check", CHECKS, "--junit", "@TMP"], "--junit"),
    (["check", CHECKS, "--junit", "@FILE/j.xml"], "is a file, not a folder"),
    (["check", "@TMP/missing.yaml"], "no such file"),
    # batch
    (["batch", "@EMPTY", *OUT, "--no-plots"], "holds no config (*.yaml, *.yml)"),
    (["batch", "@TMP/missing.yaml", *OUT, "--no-plots"], "batch found no config to run"),
    (["batch", "@TMP/none/*.yaml", *OUT, "--no-plots"], "matches no file"),
    (["batch", RIG, "--jobs", "0", *OUT, "--no-plots"], "--jobs"),
    (["batch", RIG, "--jobs", "-1", *OUT, "--no-plots"], "--jobs"),
    (["batch", RIG, "--junit", "@TMP", *OUT, "--no-plots"], "names a folder, not a file"),
    (["batch", RIG, "--junit", "@FILE/j.xml", *OUT, "--no-plots"], "is a file, not a folder"),
    (["batch", RIG, "--out", "@FILE", "--no-plots"], "names a file, not a folder"),
    # schema, and no such command
    (["schema", "--bogus"], "No such option"),
    (["nosuchcommand"], "No such command"),
]

ONE_ROLE = """\
name: one_role
network:
  inertias:
    - {name: a, inertia: 0.1 kg*m^2}
    - {name: b, inertia: 0.2 kg*m^2}
  couplings:
    - {type: shaft, name: s, between: [a, b], stiffness: 1000 N*m/rad}
  roles:
    engine: a
"""


@pytest.fixture(scope="module")
def inputs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """The configs, file and folder the tokens name, made once and only read."""
    folder = tmp_path_factory.mktemp("inputs")
    (folder / "afile.txt").write_text("not a folder\n")
    (folder / "one_role.yaml").write_text(ONE_ROLE)
    (folder / "empty").mkdir()
    paper = yaml.safe_load(Path(PAPER).read_text())
    (folder / "no_dmf.yaml").write_text(
        yaml.safe_dump({k: v for k, v in paper.items() if k != "dmf"})
    )
    del paper["transmission"]["clutch"]["stages"]
    (folder / "no_stages.yaml").write_text(yaml.safe_dump(paper))
    return {
        "@FILE": folder / "afile.txt",
        "@ONEROLE": folder / "one_role.yaml",
        "@EMPTY": folder / "empty",
        "@NODMF": folder / "no_dmf.yaml",
        "@NOSTAGES": folder / "no_stages.yaml",
    }


def expand(args: list[str], tokens: dict[str, Path]) -> list[str]:
    """The command line with its tokens replaced by paths."""
    expanded = []
    for arg in args:
        for token, path in tokens.items():
            arg = arg.replace(token, str(path))
        expanded.append(arg)
    return expanded


def run_bad(args: list[str], tmp_path: Path) -> str:
    """Run ``args`` in ``tmp_path``; assert exit 2, no traceback and nothing written."""
    before = sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*"))
    result = runner.invoke(app, args)
    text = result.output
    assert result.exit_code == 2, text
    assert result.exception is None or isinstance(result.exception, SystemExit), text
    assert "Traceback" not in text
    assert sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*")) == before, "wrote files"
    return text


@pytest.mark.parametrize(("args", "message"), CASES, ids=[" ".join(a[:4]) for a, _ in CASES])
def test_bad_option_exits_2_and_writes_nothing(
    args: list[str],
    message: str,
    inputs: dict[str, Path],
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.chdir(tmp_path)  # a default outputs/ folder would land here
    line = expand(args, {**inputs, "@OUT": tmp_path / "out", "@TMP": tmp_path})
    text = run_bad(line, tmp_path)
    assert message in " ".join(text.split()), text
    if text.startswith("error: "):
        assert text.count("error: ") == 1, "one message per bad input"


def test_an_existing_output_folder_stays_as_it_was(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    out = tmp_path / "out"
    out.mkdir()
    (out / "modes.csv").write_text("old\n")
    for args in (["frf", PAPER, "--fmin", "0"], ["reduce", PAPER, "--keep", "f"]):
        run_bad([*args, "--out", str(out), "--no-plots"], tmp_path)
    assert [p.name for p in out.iterdir()] == ["modes.csv"]
    assert (out / "modes.csv").read_text() == "old\n"


def test_an_empty_folder_beside_a_config_is_a_warning(tmp_path: Path) -> None:
    (tmp_path / "empty").mkdir()
    result = runner.invoke(
        app, ["batch", str(tmp_path / "empty"), RIG, "--out", str(tmp_path / "o"), "--no-plots"]
    )
    assert result.exit_code == 0, result.output
    assert f"warning: folder {tmp_path / 'empty'} holds no config" in result.output


@pytest.mark.parametrize(("args", "message"), [([], "Usage:"), (["nosuch"], "No such command")])
def test_python_m_without_a_command(args: list[str], message: str, tmp_path: Path) -> None:
    result = subprocess.run(
        [sys.executable, "-m", "drivetrain_cli", *args],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        check=False,
    )
    assert result.returncode == 2
    assert message in result.stdout + result.stderr
    assert "Traceback" not in result.stdout + result.stderr
    assert not list(tmp_path.iterdir())

"""How every command reads its options: repeats, --version, and errors under --json."""

from __future__ import annotations

import importlib.metadata
import json
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest
import typer
import typer.main
from typer.core import TyperOption
from typer.testing import CliRunner

from drivetrain_cli import __version__
from drivetrain_cli.cli import app
from drivetrain_cli.cli.common import OptionError, guarded
from drivetrain_cli.errors import ConfigError, ConfigErrors

ROOT = Path(__file__).resolve().parents[1]
PAPER = str(ROOT / "configs" / "paper.yaml")
RWD = str(ROOT / "configs" / "rwd_propshaft.yaml")
runner = CliRunner()

#: the options that take several values and accumulate when repeated; every other option that
#: takes a value is refused when given twice
ACCUMULATE = {
    ("frf", "--response"),
    ("reduce", "--keep"),
    ("campbell", "--orders"),
    ("clutch-sweep", "--shares"),
    ("sweep", "--set"),
    ("frf", "--export"),
    ("modes", "--export"),
    ("export", "--output"),
    ("export", "--output-coupling"),
    ("frf", "--response-coupling"),
    ("orders", "--response-coupling"),
    ("simulate", "--response-coupling"),
    ("tune", "--vary"),
    ("tune", "--objective"),
}


def commands() -> dict:
    group = typer.main.get_command(app)
    return {n: group.get_command(None, n) for n in group.list_commands(None)}  # type: ignore[attr-defined]


def value_options() -> list[tuple[str, TyperOption]]:
    """(command, option) for every option of every command that takes a value."""
    return [
        (name, p)
        for name, command in sorted(commands().items())
        for p in command.params
        if isinstance(p, TyperOption) and not p.is_flag and not p.count
    ]


def long_name(option: TyperOption) -> str:
    return max(option.opts, key=len)


def test_the_accumulating_options_are_the_list_like_ones() -> None:
    multiple = {(c, long_name(p)) for c, p in value_options() if p.multiple}
    assert multiple == ACCUMULATE
    for c, p in value_options():
        if p.multiple:  # the refusal message sends users to --help for these
            assert "repeat" in (p.help or ""), (c, long_name(p))


@pytest.mark.parametrize(
    ("command", "option"),
    [(c, p) for c, p in value_options() if not p.multiple],
    ids=[f"{c} {long_name(p)}" for c, p in value_options() if not p.multiple],
)
def test_a_single_valued_option_given_twice_is_refused(
    command: str, option: TyperOption, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    has_argument = any(not isinstance(p, TyperOption) for p in commands()[command].params)
    value = ["1"] * option.nargs
    name = long_name(option)
    args = [command, *([PAPER] if has_argument else []), name, *value, name, *value]
    result = runner.invoke(app, args)
    assert result.exit_code == 2, result.output
    text = " ".join(result.stderr.replace("│", " ").split())  # rich may box a long message
    assert f"'{name}'" in text and "given more than once" in text, text
    assert result.stdout == ""
    assert not list(tmp_path.iterdir()), "wrote files"


def test_a_repeated_option_under_json_is_a_json_error(tmp_path: Path) -> None:
    result = runner.invoke(
        app, ["frf", PAPER, "--fmax", "200", "--fmax", "300", "--json", "--out", str(tmp_path)]
    )
    assert result.exit_code == 2
    doc = json.loads(result.stdout)
    assert doc["error"]["field"] == "--fmax"
    assert "given more than once" in doc["error"]["message"]
    assert "given more than once" in result.stderr


def test_a_repeated_flag_is_harmless(tmp_path: Path) -> None:
    result = runner.invoke(
        app, ["modes", PAPER, "--no-plots", "--no-plots", "--json", "--out", str(tmp_path)]
    )
    assert result.exit_code == 0, result.stderr
    assert not list(tmp_path.glob("*.png"))


def campbell_json(tmp_path: Path, *orders: str) -> dict:
    args = ["campbell", PAPER, "--reduced", "--no-plots", "--json", "--out", str(tmp_path)]
    for o in orders:
        args += ["--orders", o]
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.stderr
    return json.loads(result.stdout)


def test_campbell_orders_accumulate(tmp_path: Path) -> None:
    repeated = campbell_json(tmp_path, "0.5", "1.5")
    assert repeated["orders"] == [0.5, 1.5]  # before: [1.5], the last one only
    assert repeated == campbell_json(tmp_path, "0.5,1.5")
    assert {c["order"] for c in repeated["critical_speeds"]} == {0.5, 1.5}
    assert campbell_json(tmp_path, "2", "1,2,4")["orders"] == [2.0, 1.0, 4.0]


def test_clutch_sweep_shares_accumulate(tmp_path: Path) -> None:
    def rows(*shares: str) -> list:
        args = ["clutch-sweep", PAPER, "--reduced", "--no-plots", "--json", "--out", str(tmp_path)]
        for s in shares:
            args += ["--shares", s]
        result = runner.invoke(app, args)
        assert result.exit_code == 0, result.stderr
        return json.loads(result.stdout)["rows"]

    repeated = rows("30:70", "10:90")
    assert repeated == rows("30:70,10:90")
    assert [r["share"] for r in repeated[2:]] == pytest.approx([0.3, 0.1])


# --- --version --------------------------------------------------------------------------------


def test_version() -> None:
    result = runner.invoke(app, ["--version"])
    assert result.exit_code == 0
    assert result.stdout == f"drivetrain {__version__}\n"


def test_the_version_has_one_source() -> None:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())
    assert "version" not in project["project"] and "version" in project["project"]["dynamic"]
    dynamic = project["tool"]["setuptools"]["dynamic"]["version"]
    assert dynamic == {"attr": "drivetrain_cli._version.__version__"}
    from drivetrain_cli import _version

    assert __version__ is _version.__version__  # the package re-exports the one definition
    assert importlib.metadata.version("drivetrain-cli") == __version__


# --- errors under --json ----------------------------------------------------------------------


def test_a_config_error_under_json(tmp_path: Path) -> None:
    config = tmp_path / "bad.yaml"
    text = Path(RWD).read_text().replace("network:", "netwrok:", 1)
    config.write_text(text)
    line = text.splitlines().index(next(s for s in text.splitlines() if "netwrok:" in s)) + 1
    result = runner.invoke(app, ["modes", str(config), "--json", "--out", str(tmp_path / "o")])
    assert result.exit_code == 2
    doc = json.loads(result.stdout)
    assert set(doc["error"]) == {"file", "line", "field", "message"}
    errors = doc["errors"]
    assert errors[0] == doc["error"]
    unknown = next(e for e in errors if e["field"] == "netwrok")
    assert unknown["file"] == str(config) and unknown["line"] == line
    assert "netwrok" in unknown["message"]
    for e in errors:  # the messages still go to stderr, one line each
        assert f"{e['field']}: {e['message']}" in result.stderr
    assert not (tmp_path / "o").exists()


def test_an_option_error_under_json_names_the_option(tmp_path: Path) -> None:
    result = runner.invoke(app, ["frf", PAPER, "--fmin", "0", "--json", "--out", str(tmp_path)])
    assert result.exit_code == 2
    doc = json.loads(result.stdout)
    assert doc["errors"] == [doc["error"]]
    assert doc["error"] == {
        "file": None,
        "line": None,
        "field": "--fmin",
        "message": "--fmin must be a frequency between 1e-06 and 1e+06 Hz, got 0",
    }
    assert "error: --fmin must be a frequency" in result.stderr


def test_without_json_an_error_leaves_stdout_empty(tmp_path: Path) -> None:
    result = runner.invoke(app, ["frf", PAPER, "--fmin", "0", "--out", str(tmp_path)])
    assert result.exit_code == 2 and result.stdout == ""


PROBLEMS = [
    ConfigError("must be > 0", file="a.yaml", line=3, field="network.inertias.0.inertia"),
    ConfigError("no DOF named 'o9'", file="a.yaml", line=9, field="rattle.drag_torques"),
]


def test_every_problem_is_in_the_json_error(capsys: pytest.CaptureFixture) -> None:
    with pytest.raises(typer.Exit) as stop, guarded(as_json=True):
        raise ConfigErrors(PROBLEMS)
    assert stop.value.exit_code == 2
    out, err = capsys.readouterr()
    doc = json.loads(out)
    assert doc["error"] == doc["errors"][0]
    assert [(e["line"], e["field"], e["message"]) for e in doc["errors"]] == [
        (3, "network.inertias.0.inertia", "must be > 0"),
        (9, "rattle.drag_torques", "no DOF named 'o9'"),
    ]
    assert err.splitlines() == [f"error: {p}" for p in PROBLEMS]


def test_a_single_problem_is_the_error_and_the_only_one_of_errors(
    capsys: pytest.CaptureFixture,
) -> None:
    with pytest.raises(typer.Exit), guarded(as_json=True):
        raise OptionError("--at must be a frequency", option="--at")
    entry = {"file": None, "line": None, "field": "--at", "message": "--at must be a frequency"}
    assert json.loads(capsys.readouterr().out) == {"error": entry, "errors": [entry]}


def test_guarded_outside_json_prints_nothing_on_stdout(capsys: pytest.CaptureFixture) -> None:
    with pytest.raises(typer.Exit), guarded():  # no command running: no --json
        raise ConfigErrors(PROBLEMS)
    out, err = capsys.readouterr()
    assert out == "" and err.count("error: ") == 2


@pytest.mark.parametrize(
    ("args", "field", "message"),
    [
        (["frf", PAPER, "--points", "abc"], "--points", "valid integer"),
        (["modes"], None, "Missing argument"),
        (["modes", PAPER, "--bogus"], None, "No such option: --bogus"),
    ],
)
def test_a_usage_error_under_json_is_a_json_error(
    args: list[str], field: str | None, message: str, tmp_path: Path
) -> None:
    result = runner.invoke(app, [*args, "--json", "--out", str(tmp_path / "o")])
    assert result.exit_code == 2
    doc = json.loads(result.stdout)
    assert doc["error"]["field"] == field and message in doc["error"]["message"]
    assert message in " ".join(result.stderr.split())
    assert not (tmp_path / "o").exists()


def test_python_m_version() -> None:
    result = subprocess.run(
        [sys.executable, "-m", "drivetrain_cli", "--version"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert (result.returncode, result.stdout) == (0, f"drivetrain {__version__}\n")

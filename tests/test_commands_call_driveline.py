"""Every analysis command is a call of one Driveline method: patch the method, run the command,
see it called (once, on the variant the options ask for). CLI/API parity is then structural."""

from __future__ import annotations

from pathlib import Path
from unittest import mock

import pytest
from typer.testing import CliRunner

from drivetrain_cli.api import Driveline
from drivetrain_cli.cli import COMMANDS, app

CONFIGS = Path(__file__).resolve().parents[1] / "configs"
PAPER = str(CONFIGS / "paper.yaml")
ENGINE = str(CONFIGS / "paper_engine.yaml")
RWD = str(CONFIGS / "rwd_propshaft.yaml")
SIX = str(CONFIGS / "six_speed.yaml")
PAIR = str(Path(__file__).resolve().parent / "configs" / "rattle_pair.yaml")

# command, its arguments (before --out), the Driveline method it calls, and the settings of the
# variant it calls it on (engaged, dmf, reduced)
CASES = [
    ("modes", [SIX, "--engaged", "2"], "modes", ("2", False, False)),
    ("frf", [RWD, "--points", "20", "--damping", "0.02"], "frf", (None, False, False)),
    ("reduce", [PAPER, "--points", "20"], "reduce", (None, False, False)),
    ("dmf", [PAPER, "--reduced", "--points", "20"], "dmf", (None, False, True)),
    ("clutch-sweep", [PAPER, "--reduced"], "clutch_sweep", (None, False, True)),
    (
        "clutch-sweep",
        [PAPER, "--amplitude", "1deg:4deg:3"],
        "clutch_amplitude",
        (None, False, False),
    ),
    ("check", [RWD], "check", (None, False, False)),
    ("campbell", [RWD, "--dmf"], "campbell", (None, True, False)),
    ("orders", [RWD, "--points", "20"], "orders", (None, False, False)),
    (
        "sweep",
        [RWD, "--set", "network.couplings.clutch.stiffness=500:900:3"],
        "sweep",
        (None, False, False),
    ),
    ("gears", [PAPER, "--reduced"], "gears", (None, False, True)),
    ("sensitivity", [PAPER, "--reduced"], "sensitivity", (None, False, True)),
    ("compare", [RWD, SIX], "compare", (None, False, False)),
    ("simulate", [ENGINE, "--duration", "0.22", "--rpm", "1800"], "simulate", (None, False, False)),
    ("export", [RWD, "--state-space"], "state_space", (None, False, False)),
    (
        "tune",
        [RWD, "--vary", "network.couplings.clutch.stiffness=500:3000", "--samples", "4"],
        "tune",
        (None, False, False),
    ),
    (
        "tune",
        [
            str(Path(__file__).resolve().parent / "configs" / "tune_loose_wheel.yaml"),
            "--vary",
            "network.couplings.input.stiffness=1000:20000",
            "--samples",
            "4",
            "--objective",
            "simulate.drag_ratio;speeds=1500",
            "--objective",
            "natural_frequency;mode=input",
            "--jobs",
            "2",
        ],
        "tune",
        (None, False, False),
    ),
    (
        "excitation",
        [str(CONFIGS / "inline4_inertia.yaml"), "--rpm", "3000"],
        "excitation",
        (None, False, False),
    ),
    ("simulate", [ENGINE, "--ramp", "--rpm", "1000:1400"], "run_up", (None, False, False)),
    ("validate", [SIX, "--engaged", "2"], "validate", ("2", False, False)),
    ("validate", [RWD, "--dmf"], "validate", (None, True, False)),
    ("report", [RWD, "--no-browser-check"], "report", (None, False, False)),
    ("report", [SIX, "--engaged", "2", "--no-browser-check"], "report", ("2", False, False)),
    ("reproduce", [PAPER], "reproduce", (None, False, False)),
    ("nlfrf", [PAIR, "--harmonics", "3"], "nlfrf", (None, False, False)),
    (
        "simulate",
        [PAIR, "--frequency", "45", "--sweep", "up"],
        "steady_states",
        (None, False, False),
    ),
]
#: the command that reads no driveline (batch: below)
NOT_ONE_DRIVELINE = {"schema"}
#: the options each command lacks of --no-plots, --json and --out
LACKS = {
    "check": {"--no-plots", "--out"},
    "export": {"--no-plots"},
    "validate": {"--no-plots", "--json", "--out"},
    "report": {"--no-plots", "--json"},
    "reproduce": {"--no-plots", "--json"},
}


def _options(command: str, out: Path) -> list[str]:
    lacks = LACKS.get(command, set())
    flags = [f for f in ("--no-plots", "--json") if f not in lacks]
    return flags + ([] if "--out" in lacks else ["--out", str(out)])


@pytest.mark.parametrize(("command", "args", "method", "settings"), CASES)
def test_command_calls_its_driveline_method(
    command: str, args: list[str], method: str, settings: tuple, tmp_path: Path
) -> None:
    original = getattr(Driveline, method)
    with mock.patch.object(Driveline, method, autospec=True, side_effect=original) as spy:
        result = CliRunner().invoke(app, [command, *args, *_options(command, tmp_path)])
    assert result.exit_code in (0, 1), result.output  # check and report exit 1 when a check fails
    assert spy.call_count == 1, f"{command} called Driveline.{method} {spy.call_count} times"
    d = spy.call_args.args[0]
    assert (d.settings.engaged, d.settings.dmf, d.settings.reduced) == settings


def test_tolerance_calls_its_driveline_method(tmp_path: Path) -> None:
    spread = tmp_path / "rwd_spread.yaml"
    spread.write_text(
        Path(RWD).read_text()
        + "tolerances:\n  - {path: network.couplings.clutch.stiffness, normal: 5 %}\n"
    )
    original = Driveline.tolerance
    with mock.patch.object(Driveline, "tolerance", autospec=True, side_effect=original) as spy:
        args = ["tolerance", str(spread), "--samples", "20", "--no-plots", "--json"]
        result = CliRunner().invoke(app, [*args, "--out", str(tmp_path / "out")])
    assert result.exit_code == 0, result.output
    assert spy.call_count == 1


def test_batch_calls_driveline_batch_once_for_all_its_configs(tmp_path: Path) -> None:
    """``batch`` is one call of the classmethod :meth:`Driveline.batch`, with every config."""
    original = Driveline.batch
    with mock.patch.object(Driveline, "batch", wraps=original) as spy:
        args = ["batch", RWD, SIX, "--jobs", "1", "--no-plots", "--json"]
        result = CliRunner().invoke(app, [*args, "--out", str(tmp_path)])
    assert result.exit_code in (0, 1), result.output
    assert spy.call_count == 1
    assert list(spy.call_args.args[0]) == sorted([RWD, SIX])


def test_every_analysis_command_is_covered() -> None:
    covered = {c for c, *_ in CASES} | {"tolerance", "batch"}
    assert covered | NOT_ONE_DRIVELINE == {name for name, _, _ in COMMANDS}

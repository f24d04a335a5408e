"""The console script's exit without interpreter teardown (cli.main, _exit_now): exit codes,
every byte of stdout and stderr, and the atexit handlers are kept; under a profiler, a tracer or
with another thread alive the process exits the usual way."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

# the console script's own call, with an atexit handler and a line after main() that only a
# normal exit (SystemExit propagating) reaches
SCRIPT = """
import atexit, sys
atexit.register(lambda: sys.stderr.write("atexit ran\\n"))
{before}
from drivetrain_cli.cli import main
sys.argv = ["drivetrain", *sys.argv[1:]]
try:
    main()
finally:
    sys.stderr.write("torn down\\n")
"""


def run(args: list[str], cwd: Path, before: str = "") -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-c", SCRIPT.format(before=before), *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=120,
    )


def test_large_stdout_is_all_written_and_atexit_runs(tmp_path: Path) -> None:
    """Megabytes of JSON to a pipe: all of it arrives, then the handlers run, no teardown."""
    config = str(ROOT / "configs" / "rwd_propshaft.yaml")
    args = ["frf", config, "--points", "20000", "--json", "--no-plots", "--out", str(tmp_path)]
    out = run(args, tmp_path)
    assert out.returncode == 0, out.stderr
    document = json.loads(out.stdout)
    assert len(document["frequency_hz"]) == 20000
    assert out.stderr.splitlines()[-1] == "atexit ran"
    assert "torn down" not in out.stderr


@pytest.mark.parametrize(
    ("check", "code"),
    [("below: 45 Hz", 0), ("below: 1 Hz", 1)],  # the clutch mode is at 7-8 Hz: 1 Hz fails
)
def test_exit_codes_are_kept(tmp_path: Path, check: str, code: int) -> None:
    text = (ROOT / "configs" / "checks_example.yaml").read_text()
    assert text.count("below: 45 Hz") == 1
    path = tmp_path / "c.yaml"
    path.write_text(text.replace("below: 45 Hz", check))
    out = run(["check", str(path)], tmp_path)
    assert out.returncode == code, out.stdout + out.stderr
    assert "atexit ran" in out.stderr and "torn down" not in out.stderr


def test_bad_input_keeps_its_message_and_code_2(tmp_path: Path) -> None:
    (tmp_path / "bad.yaml").write_text("name: x\ntransmission: 3\n")
    out = run(["modes", "bad.yaml", "--no-plots"], tmp_path)
    assert out.returncode == 2
    assert "bad.yaml:2" in out.stderr and "transmission" in out.stderr
    assert "Traceback" not in out.stderr
    assert "atexit ran" in out.stderr


@pytest.mark.parametrize(
    "before",
    [
        "sys.setprofile(lambda *a: None)",  # python -m cProfile writes its stats after main
        "sys.settrace(lambda *a: None)",  # a debugger or a line tracer
        # a thread alive for the whole run, whatever the machine's load (a timed sleep could end
        # before a slow run does): a daemon waiting on an event that is never set
        "import threading; threading.Thread(target=threading.Event().wait, daemon=True).start()",
    ],
)
def test_profiled_traced_or_threaded_runs_exit_the_usual_way(tmp_path: Path, before: str) -> None:
    out = run(["schema"], tmp_path, before)
    assert out.returncode == 0, out.stderr
    json.loads(out.stdout)
    assert "torn down" in out.stderr and "atexit ran" in out.stderr

"""Timing helpers shared by the bench scripts: interleaved medians and process wall times."""

from __future__ import annotations

import statistics
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

PEAK = (
    "import resource, subprocess, sys; subprocess.run(sys.argv[1:], check=True, "
    "capture_output=True); print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)"
)


def interleaved(cases: dict[str, Callable[[], object]], rounds: int, inner: int = 1) -> dict:
    """Median wall time [s] of each case, the cases run in turn in every round (so that a
    shared machine's load falls on all of them alike)."""
    for func in cases.values():
        func()  # warm-up
    times: dict[str, list[float]] = {name: [] for name in cases}
    for _ in range(rounds):
        for name, func in cases.items():
            start = time.perf_counter()
            for _ in range(inner):
                func()
            times[name].append((time.perf_counter() - start) / inner)
    return {name: statistics.median(t) for name, t in times.items()}


def compiled_package() -> None:
    """Byte-compile drivetrain_cli, as an installed package is: under PYTHONDONTWRITEBYTECODE
    an edited module's stale .pyc would be compiled again in every timed process (numpy and
    scipy, the baseline, are compiled at install)."""
    import compileall

    import drivetrain_cli

    compileall.compile_dir(Path(drivetrain_cli.__file__).parent, quiet=1)


def processes(commands: dict[str, list[str]], rounds: int, cwd: Path) -> dict[str, float]:
    """Median wall time [s] of each command, interleaved, after one warm-up run each (the
    package byte-compiled first, :func:`compiled_package`)."""
    compiled_package()

    def runner(command: list[str]) -> Callable[[], object]:
        return lambda: subprocess.run(command, check=True, capture_output=True, cwd=cwd)

    return interleaved({name: runner(c) for name, c in commands.items()}, rounds)


def peak_mib(command: list[str], cwd: Path) -> float:
    """Peak resident memory [MiB] of ``command`` (its largest process)."""
    out = subprocess.run(
        [sys.executable, "-c", PEAK, *command], check=True, capture_output=True, cwd=cwd, text=True
    )
    return int(out.stdout.strip()) / 1024.0


def line(label: str, value: float, baseline: float, target: str, unit: str = "ms") -> None:
    """One figure: the value, its baseline from the same run, their ratio and the target."""
    scale = {"ms": 1e3, "s": 1.0, "MiB": 1.0}[unit]
    print(
        f"{label:<58} {value * scale:10.3f} {unit:<3} baseline {baseline * scale:10.3f} {unit:<3}"
        f" ratio {value / baseline:6.2f}  (target {target})"
    )

"""Timings of the core (issue 2, section 8). A script: prints numbers, asserts nothing.

    python benchmarks/bench_core.py

1. one eigen-solution of the paper model (median of many runs);
2. the FRF of every DOF to a unit torque at the flywheel on 10,000 frequencies (median);
3. the wall time of the whole process `drivetrain modes configs/paper.yaml --json --no-plots`
   (median of 7), next to a bare `python -c "import numpy, scipy.linalg"` for scale.
Targets from the issue: FRF within 2x of ~3 ms, the `modes` process within 0.5 s.
"""

from __future__ import annotations

import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from drivetrain_cli.analysis import frequency_grid, frequency_response, solve_modes
from drivetrain_cli.config import load
from drivetrain_cli.model import assemble

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "configs" / "paper.yaml"


def timings(func: Callable[[], object], runs: int) -> tuple[float, float]:
    """(median, minimum) wall time of ``func`` [s]; the minimum shows the cost on an idle
    machine, the median what a shared one gives."""
    func()  # warm-up
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        func()
        times.append(time.perf_counter() - start)
    return statistics.median(times), min(times)


def process_seconds(command: list[str], runs: int, cwd: Path) -> float:
    subprocess.run(command, check=True, capture_output=True, cwd=cwd)  # warm the file cache
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        subprocess.run(command, check=True, capture_output=True, cwd=cwd)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main() -> None:
    system = assemble(load(PAPER).network())
    modal = solve_modes(system)
    grid = frequency_grid(0.5, 500.0, 10_000)

    eig, eig_min = timings(lambda: solve_modes(system), runs=2000)
    print(
        f"eigen-solution, paper model ({system.size} DOFs): median {eig * 1e6:7.1f} us,"
        f" min {eig_min * 1e6:7.1f} us  (2000 runs)"
    )
    frf, frf_min = timings(lambda: frequency_response(modal, grid, "f"), runs=200)
    H = frequency_response(modal, grid, "f").receptance
    print(
        f"FRF, {H.shape[0]} DOFs x {H.shape[1]} frequencies:    median {frf * 1e3:7.2f} ms,"
        f" min {frf_min * 1e3:7.2f} ms  (200 runs; target < 6 ms)"
    )

    exe = shutil.which("drivetrain")
    cli = [exe] if exe else [sys.executable, "-m", "drivetrain_cli"]
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "out"
        command = [*cli, "modes", str(PAPER), "--json", "--no-plots", "--out", str(out)]
        wall = process_seconds(command, runs=7, cwd=Path(tmp))
        bare = process_seconds(
            [sys.executable, "-c", "import numpy, scipy.linalg"], runs=7, cwd=Path(tmp)
        )
        python = process_seconds([sys.executable, "-c", "pass"], runs=7, cwd=Path(tmp))
    print(
        f"process `{' '.join(Path(c).name for c in command[:3])} ... --json --no-plots`:"
        f" {wall:6.3f} s  (median of 7; target < 0.5 s)"
    )
    print(f"  bare python -c 'import numpy, scipy.linalg':    {bare:6.3f} s")
    print(f"  bare python -c 'pass':                          {python:6.3f} s")
    print(f"numpy {np.__version__}, python {sys.version.split()[0]}")


if __name__ == "__main__":
    main()

"""Timings of the batched variant solver (issue 12, Performance). A script: prints, asserts nothing.

    python benchmarks/bench_studies.py [--quick]

Each figure is a ratio to a bare batched ``numpy.linalg.eigvalsh`` on the same stacked matrices,
measured in the same run (best of a few repeats). The clock is the process's CPU time on one BLAS
thread ("one core"): on a shared machine wall time punishes the longer of two tasks with the
other processes' time slices; ``--wall`` times by the wall clock instead.

1. 1,000 clutch stiffnesses on the reduced 6-DOF paper model: the batched solver with
   frequencies only (target ≤ 1.5×), with MAC tracking (≤ 2.5×), and the old per-variant loop;
2. 10⁶ variants of the 6-DOF model (target ≤ 10 s on one core, memory bounded by the chunk);
3. 10⁵ variants of the 14-DOF model (target ≤ 5 s);
4. the whole process `drivetrain sweep configs/paper.yaml --set
   transmission.clutch.stiffness=500:2000:1000 --json --no-plots` against a bare
   `python -c "import numpy, scipy.linalg"` (target ≤ 2×).
"""

from __future__ import annotations

import dataclasses
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")  # before numpy is imported: one core

import numpy as np  # noqa: E402

from drivetrain_cli.analysis.batched import (  # noqa: E402
    linearise,
    loop_variants,
    solve_variants,
)
from drivetrain_cli.config import load  # noqa: E402
from drivetrain_cli.config.paths import with_values  # noqa: E402
from drivetrain_cli.studies.variant import solver  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "configs" / "paper.yaml"
PATH = "transmission.clutch.stiffness"


CLOCK = time.perf_counter if "--wall" in sys.argv else time.process_time


def best(func: Callable[[], object], repeats: int = 3) -> float:
    """Shortest time of ``func`` over ``repeats`` runs [s], by :data:`CLOCK`."""
    times = []
    for _ in range(repeats):
        start = CLOCK()
        func()
        times.append(CLOCK() - start)
    return min(times)


def wall(func: Callable[[], object], repeats: int = 3) -> float:
    """Shortest wall time [s] (for whole processes, whose CPU time is not ours to read)."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        func()
        times.append(time.perf_counter() - start)
    return min(times)


def setup(reduced: bool):
    loaded = load(PAPER)
    solve = solver(loaded, reduced)

    def build(values):
        config = with_values(loaded.config, values)
        return solve(dataclasses.replace(loaded, config=config).network())

    base = build({})
    return build, base, linearise(build, base, PATH, 1838.0, (500.0, 2000.0))


def bare_eigvalsh(base, param, values: np.ndarray) -> Callable[[], object]:
    """The reference: eigvalsh on the stacked A = L⁻¹·K·L⁻ᵀ, built beforehand (not timed)."""
    Linv = np.linalg.inv(np.linalg.cholesky(base.M))
    A0, dA = Linv @ base.K @ Linv.T, Linv @ param.dK @ Linv.T
    A = A0 + (values[:, 0] - param.base)[:, None, None] * dA
    return lambda: np.linalg.eigvalsh(A)


def eigh_every_variant(base, param, values: np.ndarray) -> Callable[[], object]:
    """eigh (values and shapes) on the same stacked matrices as :func:`bare_eigvalsh`."""
    Linv = np.linalg.inv(np.linalg.cholesky(base.M))
    A0, dA = Linv @ base.K @ Linv.T, Linv @ param.dK @ Linv.T
    A = A0 + (values[:, 0] - param.base)[:, None, None] * dA
    return lambda: np.linalg.eigh(A)


def chunked_bare(base, param, values: np.ndarray, chunk: int) -> Callable[[], object]:
    def run() -> None:
        for start in range(0, values.shape[0], chunk):
            bare_eigvalsh(base, param, values[start : start + chunk])()

    return run


def main(quick: bool) -> None:
    build, base, param = setup(reduced=True)
    values = np.linspace(500.0, 2000.0, 1000)[:, None]
    ref = best(bare_eigvalsh(base, param, values), 7)
    freq = best(lambda: solve_variants(base, [param], values, track=False), 7)
    tracked = best(lambda: solve_variants(base, [param], values, track=True), 7)
    print(f"1. 1,000 variants, 6-DOF: bare eigvalsh {1e3 * ref:.2f} ms")
    print(f"   batched, frequencies only: {freq / ref:.2f}x   (target <= 1.5x)")
    print(f"   batched, MAC tracking:     {tracked / ref:.2f}x   (target <= 2.5x)")
    shapes = best(eigh_every_variant(base, param, values), 7)
    print(f"   (eigh of every variant, the floor of a MAC at every step: {shapes / ref:.2f}x; the "
          "tracking takes shapes only where two modes can swap)")  # fmt: skip
    if not quick:
        loop = best(lambda: loop_variants(build, [PATH], values), 1)
        print(f"   per-variant loop (rebuild + solve_modes): {loop / ref:.0f}x")
    n6 = 10**5 if quick else 10**6
    big = np.linspace(500.0, 2000.0, n6)[:, None]
    t6 = best(lambda: solve_variants(base, [param], big, track=False), 1)
    r6 = best(chunked_bare(base, param, big, 2**21 // 36), 1)
    print(f"2. {n6:,} variants, 6-DOF: {t6:.2f} s (target <= 10 s for 10^6); {t6 / r6:.2f}x bare")
    _, base14, param14 = setup(reduced=False)
    n14 = 10**4 if quick else 10**5
    big14 = np.linspace(500.0, 2000.0, n14)[:, None]
    t14 = best(lambda: solve_variants(base14, [param14], big14, track=False), 1)
    r14 = best(chunked_bare(base14, param14, big14, 2**21 // 196), 1)
    print(
        f"3. {n14:,} variants, 14-DOF: {t14:.2f} s (target <= 5 s for 10^5); {t14 / r14:.2f}x bare"
    )
    with tempfile.TemporaryDirectory() as out:
        command = [
            sys.executable, "-m", "drivetrain_cli", "sweep", str(PAPER), "--set",
            f"{PATH}=500:2000:1000", "--json", "--no-plots", "--out", out,
        ]  # fmt: skip
        whole = wall(lambda: subprocess.run(command, check=True, capture_output=True), 3)
    bare = wall(
        lambda: subprocess.run([sys.executable, "-c", "import numpy, scipy.linalg"], check=True), 3
    )
    print(f"4. sweep process {whole:.2f} s vs bare numpy+scipy import {bare:.2f} s: "
          f"{whole / bare:.2f}x (target <= 2x)")  # fmt: skip


if __name__ == "__main__":
    main("--quick" in sys.argv)

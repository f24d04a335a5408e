"""The first `simulate` after an install (numba compiles the kernel into the user's cache) against
a later one (the kernel loaded from that cache), each as a ratio to a bare `python -c "import
numpy"` process measured in the same round, interleaved, median of several rounds.

A cold run gets a fresh empty ``XDG_CACHE_HOME``; a warm run reuses one that a cold run filled.
``--load K`` runs K busy processes beside the measurement (a shared machine). ``--parts`` also
splits one cold run into its CPU seconds (load-proof: CPU time, not wall time): the imports,
the config load, the simulate call with numba compiling, and numba's own compile events per
function (self time, wall).

    python benchmarks/bench_first_run.py [--rounds 3] [--load 0] [--parts]

Why no ahead-of-time kernel (issue 24 asked to measure before choosing). numba's AOT
(``numba.pycc``) is deprecated upstream and would need a C compiler at build time and one wheel
per platform; a C extension would be a second implementation of the kernel's laws to keep equal
to the Python ones. What the measurement showed instead, on this 2-core machine under load:

- a cold run's CPU is nearly all numba compiling the loop (``jit.integrate`` and ``jit.rhs``
  with their callees); the imports (numpy, numba, drivetrain) are about 0.8 s CPU, as warm;
- about 30 % of the compile was numba's shape-mismatch error formatter (unicode string code)
  that every array slice assignment (``a[:] = b``, ``ys[0] = y``) compiles, and the generic
  ``np.searchsorted``: written as loops and a bisection, the cold simulate went from 11.9 s to
  8.2 s CPU (``--parts``, load average 5.7; numba library code 34 % of the compile events
  before, 4 % after), the outputs byte-identical;
- ``error_model="numpy"`` on every function changed nothing measurable (8.65 against 8.34 s);
- what is left is LLVM compiling the loop itself (``integrate`` about 55 %, ``rhs`` 23 % of the
  compile events): the first run stays slower than the second by that, once per install;
- one specialisation per function is compiled (the cache holds one ``.nbc`` each): the
  arguments are typed the same on every run (float64 arrays, a fixed tuple), so nothing is
  compiled twice, and every function has ``cache=True``.
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SIMULATE = [
    sys.executable, "-m", "drivetrain_cli", "simulate", str(ROOT / "configs/paper_engine.yaml"),
    "--rpm", "1800", "--duration", "0.25", "--no-plots", "--json",
]  # fmt: skip
BARE = [sys.executable, "-c", "import numpy"]


def _busy(stop) -> None:  # type: ignore[no-untyped-def]
    x = 0
    while not stop.is_set():
        x = (x * 1103515245 + 12345) % 2147483648


def _wall(command: list[str], cache: Path, out: Path) -> float:
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env |= {"XDG_CACHE_HOME": str(cache), "MPLBACKEND": "Agg"}
    start = time.perf_counter()
    subprocess.run([*command, "--out", str(out)] if command is SIMULATE else command,
                   env=env, check=True, capture_output=True)  # fmt: skip
    return time.perf_counter() - start


def measure(rounds: int) -> dict[str, float]:
    """Median seconds of a bare process, a cold and a warm simulate, interleaved per round."""
    times: dict[str, list[float]] = {"bare": [], "cold": [], "warm": []}
    with tempfile.TemporaryDirectory() as tmp:
        warm = Path(tmp, "warm")
        _wall(SIMULATE, warm, Path(tmp, "o"))  # fills the warm cache
        for r in range(rounds):
            times["bare"].append(_wall(BARE, warm, Path(tmp, "o")))
            times["cold"].append(_wall(SIMULATE, Path(tmp, f"cold{r}"), Path(tmp, "o")))
            times["warm"].append(_wall(SIMULATE, warm, Path(tmp, "o")))
    return {k: statistics.median(v) for k, v in times.items()}


PARTS = r"""
import sys, time
T, W = time.process_time, time.perf_counter
rows = []
def mark(label, t0):
    rows.append((label, T() - t0))
    return T()
t0 = T()
import numpy
t0 = mark("import numpy", t0)
import numba
t0 = mark("import numba", t0)
import drivetrain_cli as dt
from drivetrain_cli.studies import simulate as _  # noqa: F401
t0 = mark("import drivetrain_cli (api, simulate study)", t0)
from numba.core import event
d = dt.load(sys.argv[1])
t0 = mark("config load", t0)
with event.install_recorder("numba:compile") as rec:
    run = d.simulate(rpm=1800.0, duration=0.25).runs[0]
t0 = mark("simulate 0.25 s (numba compiling inside)", t0)
for label, cpu in rows:
    print(f"  {label:<52}{cpu:8.3f} s CPU")
print(f"  {'  of its wall time: kernel load / integration':<52}{run.timing.load_s:8.3f} / "
      f"{run.timing.integrate_s:.3f} s")
stack, own = [], {}
for ts, ev in rec.buffer:
    disp = ev.data.get("dispatcher")
    name = disp.py_func.__qualname__ if disp is not None else "?"
    if disp is not None and not disp.py_func.__module__.startswith("drivetrain"):
        name = "numba library code"
    if ev.is_start:
        stack.append([name, ts, 0.0])
        continue
    name, began, inner = stack.pop()
    own[name] = own.get(name, 0.0) + ts - began - inner
    if stack:
        stack[-1][2] += ts - began
total = sum(own.values())
print(f"  numba compile events, self time (wall {total:.2f} s):")
for name, s in sorted(own.items(), key=lambda kv: -kv[1])[:8]:
    print(f"    {name:<50}{s:8.3f} s  {s / total:5.1%}")
"""


def parts() -> None:
    """One cold simulate split into its CPU seconds (a fresh numba cache)."""
    with tempfile.TemporaryDirectory() as tmp:
        env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
        env |= {"XDG_CACHE_HOME": tmp, "MPLBACKEND": "Agg"}
        config = str(ROOT / "configs/paper_engine.yaml")
        print("one cold simulate, its parts:")
        subprocess.run([sys.executable, "-c", PARTS, config], env=env, check=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--load", type=int, default=0, help="busy processes beside the runs")
    parser.add_argument("--parts", action="store_true", help="split one cold run (CPU s)")
    args = parser.parse_args()
    if args.parts:
        parts()
    stop = multiprocessing.Event()
    busy = [multiprocessing.Process(target=_busy, args=(stop,)) for _ in range(args.load)]
    for p in busy:
        p.start()
    try:
        t = measure(args.rounds)
    finally:
        stop.set()
        for p in busy:
            p.join()
    print(f"first-run simulate, {args.rounds} rounds, {args.load} busy processes")
    print(f"  bare python+numpy   {t['bare']:7.3f} s   1.00")
    print(f"  cold (compiles)     {t['cold']:7.3f} s   {t['cold'] / t['bare']:6.1f} x bare")
    print(f"  warm (cached)       {t['warm']:7.3f} s   {t['warm'] / t['bare']:6.1f} x bare")
    print(f"  cold / warm         {t['cold'] / t['warm']:7.2f}")


if __name__ == "__main__":
    main()

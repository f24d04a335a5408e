"""The BLAS thread policy (drivetrain_cli/analysis/blas.py): one thread against the BLAS's own
thread count for the dense calls the tool makes, by matrix size, idle and under load.

For each size n it prints the median time of ``eigh`` (n×n symmetric, modes), ``eig`` (n×n
state matrix, damped modes) and a batched ``solve`` (40 complex n×n systems, the direct FRF),
each with one thread and with the BLAS's default, interleaved, and their ratio (one / default:
below 1 one thread is faster). The crossover is the smallest size from which the default is
faster at every larger size. ``--load K`` runs K busy processes beside the measurement (a
shared machine); the default runs idle, then with as many busy processes as cores.

    python benchmarks/bench_blas.py [--rounds 5] [--sizes 32,64,128,256,512]
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
import sys
from pathlib import Path

import numpy as np
from threadpoolctl import ThreadpoolController

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _timing import interleaved


def _busy(stop: multiprocessing.synchronize.Event) -> None:  # type: ignore[name-defined]
    x = 0
    while not stop.is_set():
        x = (x * 1103515245 + 12345) % 2147483648


def _cases(n: int, controller: ThreadpoolController) -> dict:
    rng = np.random.default_rng(n)
    A = rng.standard_normal((n, n))
    S = A + A.T
    Z = rng.standard_normal((40, n, n)) + 1j * rng.standard_normal((40, n, n))
    b = np.ones((40, n, 1), dtype=complex)
    calls = {"eigh": lambda: np.linalg.eigh(S), "eig": lambda: np.linalg.eig(A)}
    calls["solve"] = lambda: np.linalg.solve(Z, b)
    out = {}
    for name, call in calls.items():

        def one(call=call) -> None:
            with controller.limit(limits=1, user_api="blas"):
                call()

        out[f"{name} one"] = one
        out[f"{name} default"] = call
    return out


def _crossover(sizes: list[int], ratios: list[float]) -> int | None:
    """The smallest size from which every ratio one/default is above 1."""
    found = None
    for n, r in zip(reversed(sizes), reversed(ratios), strict=True):
        if r <= 1.0:
            break
        found = n
    return found


def measure(sizes: list[int], rounds: int, load: int) -> None:
    controller = ThreadpoolController()
    threads = [i["num_threads"] for i in controller.info() if i["user_api"] == "blas"]
    stop = multiprocessing.Event()
    workers = [multiprocessing.Process(target=_busy, args=(stop,)) for _ in range(load)]
    for w in workers:
        w.start()
    try:
        print(f"\n{load} busy processes, {os.cpu_count()} cores, BLAS default threads {threads}")
        print(
            f"{'n':>5} " + " ".join(f"{k + ' one/default':>22}" for k in ("eigh", "eig", "solve"))
        )
        ratios: dict[str, list[float]] = {"eigh": [], "eig": [], "solve": []}
        for n in sizes:
            t = interleaved(_cases(n, controller), rounds)
            cells = []
            for k in ("eigh", "eig", "solve"):
                ratio = t[f"{k} one"] / t[f"{k} default"]
                ratios[k].append(ratio)
                cells.append(
                    f"{t[k + ' one'] * 1e3:8.2f}/{t[k + ' default'] * 1e3:8.2f} {ratio:4.2f}"
                )
            print(f"{n:>5} " + " ".join(f"{c:>22}" for c in cells))
        crossover = {k: _crossover(sizes, r) for k, r in ratios.items()}
        print("crossover (the default faster from this n on; None: one thread at every n):")
        print("   ", crossover)
    finally:
        stop.set()
        for w in workers:
            w.join()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--sizes", default="32,64,128,256,512")
    parser.add_argument("--load", type=int, default=None)
    args = parser.parse_args()
    sizes = [int(s) for s in args.sizes.split(",")]
    for load in [args.load] if args.load is not None else [0, os.cpu_count() or 1]:
        measure(sizes, args.rounds, load)


if __name__ == "__main__":
    main()

"""Issue 24 in one run: a busy machine, a cold first run, and a batch at the machine's bound.

Every figure is a ratio to a baseline measured in the same run, interleaved, median of several
rounds, idle and then with ``--load K`` busy processes beside it (default K = the cores):

1. the damped FRF of a 300-DOF chain with a damper on every shaft (complex modes: ``eig`` of
   the 600×600 state matrix), with the BLAS thread policy (analysis/blas.py) against without
   it (``DRIVETRAIN_BLAS_THREADS=default``, the BLAS's own threads); target <= 1;
2. the real-time factor ``drivetrain simulate configs/paper_engine.yaml --rpm 1800 --json``
   reports (simulated s per wall s of its integration) against benchmarks/bench_time.py's for
   the same model, integrator, tolerance and duration in this process; target >= 0.8;
3. the cold and the warm first ``simulate`` (benchmarks/bench_first_run.py: numba compiling
   into a fresh cache, and loading it), each against a bare ``python -c "import numpy"``;
4. ``batch --jobs N --no-plots`` (N the cores, at least 2) on 28 and 112 configs (copies of
   configs/*.yaml) against the bound: N ``--jobs 1`` runs on a part of the folder each, side
   by side; target <= 1.05. Beside it the machine's own bound, N CPU-bound processes against
   one (1.0 on free cores).

    python benchmarks/bench_all.py [--rounds 3] [--load K] [--only frf,rtf,first,batch]
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _timing import compiled_package, interleaved

ROOT = Path(__file__).resolve().parents[1]
SECTIONS = ("frf", "rtf", "first", "batch")
SPLIT = (  # commands side by side: python -c SPLIT first ... -- second ... -- ...
    "import subprocess, sys; cs = [[]]\n"
    "for a in sys.argv[1:]: cs.append([]) if a == '--' else cs[-1].append(a)\n"
    "ps = [subprocess.Popen(c, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) "
    "for c in cs]; [p.wait() for p in ps]"
)


def _busy(stop) -> None:  # type: ignore[no-untyped-def]
    x = 0
    while not stop.is_set():
        x = (x * 1103515245 + 12345) % 2147483648


def row(label: str, value: float, base: float, target: str, unit: str = "s") -> None:
    """One figure: value, baseline, their ratio and the target."""
    print(f"  {label:<62}{value:9.3f} {unit:<4}base {base:9.3f} {unit:<4}"
          f"ratio {value / base:6.2f}  ({target})")  # fmt: skip


def cli() -> list[str]:
    exe = shutil.which("drivetrain")
    return [exe] if exe else [sys.executable, "-m", "drivetrain_cli"]


# --- 1. damped FRF with and without the BLAS thread policy ------------------------------------


def frf(rounds: int) -> None:
    from bench_scale import chain

    from drivetrain_cli.analysis import frequency_grid, frequency_response, solve_modes
    from drivetrain_cli.model import assemble

    modal = solve_modes(assemble(chain(300, damping=5.0)))
    grid = frequency_grid(0.01, 50.0, 200)

    def run(policy: bool) -> Callable[[], object]:
        def call() -> object:
            if policy:
                return frequency_response(modal, grid, "n0")
            os.environ["DRIVETRAIN_BLAS_THREADS"] = "default"
            try:
                return frequency_response(modal, grid, "n0")
            finally:
                del os.environ["DRIVETRAIN_BLAS_THREADS"]

        return call

    if any(os.environ.get(k) for k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS")):
        print("  (a BLAS thread count is set in the environment: the policy yields to it)")
    t = interleaved({"policy": run(True), "default": run(False)}, rounds)
    row("damped FRF, 300-DOF chain, 200 frequencies: policy", t["policy"], t["default"],
        "target <= 1; base: the BLAS's own threads")  # fmt: skip


# --- 2. the CLI's real-time factor against the bench's -----------------------------------------


def rtf(rounds: int, seconds: float = 0.5) -> None:
    import bench_time

    from drivetrain_cli.analysis.time.integrate import COMPILED
    from drivetrain_cli.analysis.time.kernel import available

    if not available():
        print("  numba is not installed: no compiled kernel to compare")
        return
    model = bench_time.models()["14-DOF full"][0]
    bench_time.simulate(model, bench_time.excitation(model), 1e-3, 0.0, method=COMPILED)
    command = [*cli(), "simulate", str(ROOT / "configs/paper_engine.yaml"), "--rpm", "1800",
               "--duration", f"{seconds:g}", "--json"]  # fmt: skip
    found: dict[str, list[float]] = {"cli": [], "bench": [], "process": [], "before": []}
    with tempfile.TemporaryDirectory() as tmp:
        env = os.environ | {"MPLBACKEND": "Agg"}
        for _ in range(rounds):
            began = time.perf_counter()
            done = subprocess.run([*command, "--out", tmp], capture_output=True, check=True,
                                  env=env, text=True)  # fmt: skip
            found["process"].append(time.perf_counter() - began)
            document = json.loads(done.stdout)
            found["cli"].append(document["real_time_factor"])
            timing = document["timing_s"]  # the kernel load was inside the wall time before
            found["before"].append(seconds / (timing["load_s"] + timing["integrate_s"]))
            found["bench"].append(bench_time.rate(model, seconds, COMPILED)[0])
    cli_rt, bench_rt = (statistics.median(found[k]) for k in ("cli", "bench"))
    row(f"real-time factor, simulate --rpm 1800 --json ({seconds:g} s)", cli_rt, bench_rt,
        "target >= 0.8; base: bench_time, same model, in-process", unit="x")  # fmt: skip
    row("  the same counted as before (the kernel load in its wall time)",
        statistics.median(found["before"]), bench_rt, "for the record", unit="x")  # fmt: skip
    print(f"  {'  the whole simulate process (plots, npz, csv included)':<62}"
          f"{statistics.median(found['process']):9.3f} s")  # fmt: skip


# --- 3. the cold and the warm first simulate ---------------------------------------------------


def first(rounds: int) -> None:
    import bench_first_run

    t = bench_first_run.measure(rounds)
    row("first simulate, cold (numba compiles into a fresh cache)", t["cold"], t["bare"],
        "base: bare python -c 'import numpy'")  # fmt: skip
    row("first simulate, warm (kernel read from the user's cache)", t["warm"], t["bare"],
        "base: bare python -c 'import numpy'")  # fmt: skip
    row("  cold against warm", t["cold"], t["warm"], "for the record")


# --- 4. the batch pool against the two-halves bound --------------------------------------------


def _folder(parent: Path, n: int) -> Path:
    sources = sorted((ROOT / "configs").glob("*.yaml"))
    folder = parent / f"c{n}"
    folder.mkdir()
    for k in range(n):
        path = sources[k % len(sources)]
        (folder / f"{path.stem}_{k}.yaml").write_bytes(path.read_bytes())
    return folder


def _parts(folder: Path, n: int) -> list[Path]:
    parts = [folder.with_name(f"{folder.name}_h{k}") for k in range(n)]
    for part in parts:
        part.mkdir()
    for k, path in enumerate(sorted(folder.iterdir())):
        shutil.copy(path, parts[k % n] / path.name)
    return parts


def _side_by_side(commands: list[list[str]]) -> list[str]:
    joined = [sys.executable, "-c", SPLIT]
    for k, command in enumerate(commands):
        joined += ["--", *command] if k else command
    return joined


def _runner(command: list[str]) -> Callable[[], object]:
    return lambda: subprocess.run(command, capture_output=True)  # exit 1: a check failed


def batch(rounds: int) -> None:
    from drivetrain_cli.studies.mappers import cores, default_jobs

    compiled_package()
    n = max(2, cores())  # --jobs N against N independent --jobs 1 parts side by side
    print(f"  os.cpu_count() {os.cpu_count()}, this process's affinity {cores()} cores: "
          f"batch's default --jobs {default_jobs(112, None)} for 112 configs; measured "
          f"--jobs {n}")  # fmt: skip
    base = [*cli(), "batch", "--no-plots"]
    with tempfile.TemporaryDirectory() as tmp:
        parent = Path(tmp)
        spin = [sys.executable, "-c", "s = 0\nfor i in range(6_000_000): s += i"]
        t = interleaved({"pair": _runner(_side_by_side([spin] * n)), "one": _runner(spin)},
                        rounds)  # fmt: skip
        bound = t["pair"] / t["one"]
        row(f"the machine's bound: {n} CPU-bound processes against one ({cores()} cores)",
            t["pair"], t["one"], "1.0: free cores")  # fmt: skip
        for size in (28, 112):
            folder = _folder(parent, size)
            parts = _parts(folder, n)
            pool = [*base, str(folder), "--jobs", str(n), "--out", str(parent / f"o{size}")]
            split = _side_by_side([
                [*base, str(part), "--jobs", "1", "--out", str(parent / f"o{size}h{k}")]
                for k, part in enumerate(parts)
            ])  # fmt: skip
            one = [*base, str(folder), "--jobs", "1", "--out", str(parent / f"o{size}one")]
            t = interleaved(
                {"n": _runner(pool), "split": _runner(split), "1": _runner(one)}, rounds
            )
            row(f"batch --jobs {n}, {size} configs, against {n} --jobs 1 parts", t["n"],
                t["split"], f"target <= 1.05; machine's bound {bound:.2f}")  # fmt: skip
            row(f"  the {n} parts side by side against --jobs 1, {size} configs", t["split"],
                t["1"], "the bound: the machine's parallelism")  # fmt: skip
            row(f"  batch --jobs {n} against --jobs 1, {size} configs", t["n"], t["1"],
                "for the record")  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--load", type=int, default=None, help="busy processes (default: cores)")
    parser.add_argument("--only", default=",".join(SECTIONS), help="sections, comma-separated")
    parser.add_argument("--idle-only", action="store_true", help="skip the run under load")
    args = parser.parse_args()
    chosen = [s for s in args.only.split(",") if s]
    loads = [0] if args.idle_only else [0, args.load if args.load is not None else os.cpu_count()]
    for load in loads:
        stop = multiprocessing.Event()
        busy = [multiprocessing.Process(target=_busy, args=(stop,)) for _ in range(load or 0)]
        for p in busy:
            p.start()
        try:
            print(f"\n{load} busy processes, {os.cpu_count()} cores, {args.rounds} rounds; "
                  f"load average {os.getloadavg()[0]:.1f} as it starts")  # fmt: skip
            for name in chosen:
                print(f"{name}:")
                globals()[name](args.rounds)
        finally:
            stop.set()
            for p in busy:
                p.join()


if __name__ == "__main__":
    main()
